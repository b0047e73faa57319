// Each test crate that includes this file uses a different subset of its items.
#![allow(dead_code)]
//! Shared by the IDIM tests: a load on the last link as standard parameters, the check that identified values lie
//! within 1 % of the truth, the spread over repeated identifications, and the check of an identified load (the noise they add is
//! `symdyn_control::noise::standard_normal`).

use symdyn_ident::idim::payload::Payload;
use symdyn_model::RobotModel;

/// A load of mass `m`, centre of mass `c` (last link frame) and diagonal inertia `i_c` about its centre of mass,
/// as standard parameters about the frame origin (parallel axes), written out here independently of the library.
pub fn load(m: f64, c: [f64; 3], i_c: [f64; 3]) -> [f64; 10] {
    let [x, y, z] = c;
    [
        i_c[0] + m * (y * y + z * z),
        -m * x * y,
        -m * x * z,
        i_c[1] + m * (x * x + z * z),
        -m * y * z,
        i_c[2] + m * (x * x + y * y),
        m * x,
        m * y,
        m * z,
        m,
    ]
}

/// The base parameters of the robot's standard parameters with `extra` added to the last link.
pub fn with_load<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, extra: &[f64; 10]) -> [f64; B] {
    let mut pi = model.nominal_standard_parameters().to_vec();
    let last = 10 * (N - 1);
    for (k, v) in extra.iter().enumerate() {
        pi[last + k] += v;
    }
    model.base_parameters_of(&pi).expect("standard parameter count")
}

/// Asserts every identified value within 1 % of the truth, plus 1e-6 of the largest true value for those near 0.
pub fn assert_within_one_percent(names: &[String], values: &[f64], truth: &[f64]) {
    let largest = truth.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, name) in names.iter().enumerate() {
        let (got, want) = (values[i], truth[i]);
        let tol = 0.01 * want.abs() + 1e-6 * largest;
        assert!((got - want).abs() <= tol, "{name}: got {got}, want {want} (tolerance {tol:e})");
    }
}

/// An identified load with every parameter identifiable: its mass, centre of mass and the diagonal of its inertia
/// about the centre of mass within `tolerance` (relative) of `m`, `c`, `i_c`.
pub fn assert_payload_within(p: &Payload, m: f64, c: [f64; 3], i_c: [f64; 3], tolerance: f64) {
    assert!(p.identifiable.iter().all(|&b| b), "all ten load parameters identifiable: {:?}", p.identifiable);
    let (mass, _) = p.mass.expect("mass");
    assert!((mass - m).abs() <= tolerance * m, "mass: got {mass}, want {m}");
    let (com, _) = p.com.expect("centre of mass");
    for a in 0..3 {
        assert!((com[a] - c[a]).abs() <= tolerance * c[a].abs(), "COM[{a}]: got {}, want {}", com[a], c[a]);
    }
    let inertia = p.inertia_com.expect("inertia about the centre of mass");
    for a in 0..3 {
        let got = inertia[a][a];
        assert!((got - i_c[a]).abs() <= tolerance * i_c[a], "I_c[{a}][{a}]: got {got}, want {}", i_c[a]);
    }
}

/// Over repeated identifications (`values[r]` the estimate of repetition `r`), parameter `i`'s mean and sample
/// standard deviation: the spread that reported standard deviations are checked against.
pub fn mean_and_spread(values: &[Vec<f64>], i: usize) -> (f64, f64) {
    let reps = values.len() as f64;
    let mean = values.iter().map(|v| v[i]).sum::<f64>() / reps;
    let spread = (values.iter().map(|v| (v[i] - mean).powi(2)).sum::<f64>() / (reps - 1.0)).sqrt();
    (mean, spread)
}
