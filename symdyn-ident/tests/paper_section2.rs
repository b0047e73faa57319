//! The paper's section 2 as a test (Lantos 1993): the plant of eq. 9 run in closed loop under a position
//! controller, with coloured noise, 4000 samples at 1 ms — LS is biased, GLS and the reference-driven IV recover the
//! plant, and their continuous equivalents reproduce eq. 10.
//!
//! The scenario — eq. 9, the PD controller, the work cycle and the noise — is set out in `tests/support/section2.rs`
//! (shared with `tests/iv_covariance.rs` and `examples/paper_section2.rs`); this test runs it with seed [`SEED`].
//!
//! # What is checked, and why these tolerances
//!
//! The thresholds come from a sweep of seeds 0…29 of this scenario (`cargo run --release -p symdyn-ident --example
//! paper_section2 -- --sweep 30`; this test runs seed 1993): the largest parameter error in standard deviations
//! `max |p̂ᵢ − pᵢ|/σᵢ` was 52–62 for LS and at most 3.6 for GLS and 3.3 for the reference IV; the largest relative
//! frequency-response error over 20…1500 rad/s was 8.8–11.2 % for LS and at most 1.4 % (GLS) and 2.2 % (IV). So LS
//! must be off by more than 10 σ and 6 %, GLS and IV within 5 σ and 4 %. The band starts at 20 rad/s because below
//! it the response depends on the exact place of the slow pole near `z = 1`, which closed-loop data do not fix (and
//! which eq. 10 replaces by an integrator anyway). In 24 of the 30 runs LS's model has no continuous equivalent of the
//! form of eq. 10, and where it has one its resonance is 7–9 times too damped.
//!
//! The continuous equivalents (the slow real pole taken as eq. 10's integrator) are checked for bias over 16 seeded
//! runs (seeds 0…15): the mean of each feature (`K`, `T1`, `D`, `T2`, the zeros, the pole pair) must lie within
//! `4 s/√16` of the printed eq. 10, `s` the spread of the runs — the identification error — plus 0.5 % of the value
//! for the printed rounding and the 0.15 % by which the paper's `K` and `T1` differ from the exact conversion of
//! eq. 9 (`tests/linear_tools.rs` checks eq. 9 → eq. 10 itself); `K` and `T1` must moreover be within 5 % in every
//! run. The spread is measured rather than propagated from the estimates' covariances, so that this check does not
//! depend on them (the example's `--sweep` compares both: the spread of the estimates about the truth over the mean
//! reported σ is 0.9–1.25 for every parameter of GLS and of the reference IV with its sandwich covariance, 0.75–1.2
//! for `K` and `D`; the white-noise IV formula `σ̂² (ZᵀH)⁻¹ZᵀZ(HᵀZ)⁻¹` would overstate most parameters' spread 2–4
//! times and understate that of `K` about 3 times).

#[path = "support/section2.rs"]
mod section2;

use std::sync::OnceLock;

use nalgebra::Complex;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use section2::{EQ10, INTEGRATOR_RATE, N, NOISE_POLE, closed_loop, closed_loop_poles, eq9, work_cycle};
use symdyn_ident::joint::arx::gls::{self, GlsOptions};
use symdyn_ident::joint::arx::iv::{self, Instruments, IvOptions};
use symdyn_ident::joint::arx::{ArxModel, Estimate, Series, ls};
use symdyn_ident::joint::linear::d2c;

/// Seed of the run.
const SEED: u64 = 1993;

/// `G(e^{jωts})` of an ARX model.
fn frequency_response(m: &ArxModel, omega: f64) -> Complex<f64> {
    let zinv = Complex::from_polar(1.0, -omega * m.ts);
    let horner = |c: &[f64]| c.iter().rev().fold(Complex::new(0.0, 0.0), |acc, v| (acc + v) * zinv);
    let delay = zinv.powu(m.delay as u32);
    horner(&m.b) * delay / (Complex::new(1.0, 0.0) + horner(&m.a))
}

/// The largest `|Ĝ − G| / |G|` over 40 log-spaced frequencies in 20…1500 rad/s.
fn frequency_response_error(m: &ArxModel) -> f64 {
    let truth = eq9();
    (0..40)
        .map(|k| 20.0 * (1500.0f64 / 20.0).powf(k as f64 / 39.0))
        .map(|w| {
            let g = frequency_response(&truth, w);
            ((frequency_response(m, w) - g) / g).norm()
        })
        .fold(0.0, f64::max)
}

/// The largest parameter error in standard deviations of the estimate, and its index.
fn max_standardized_error(e: &Estimate) -> (f64, usize) {
    let truth = eq9().parameters();
    e.model
        .parameters()
        .iter()
        .zip(&truth)
        .enumerate()
        .map(|(i, (p, t))| ((p - t).abs() / e.covariance[(i, i)].sqrt(), i))
        .fold((0.0, 0), |best, c| if c.0 > best.0 { c } else { best })
}

/// The features of eq. 10 (in the order of [`EQ10`]) of a model's continuous equivalent, with the slow real pole
/// taken as the integrator.
fn eq10_features(m: &ArxModel) -> Result<[f64; 9], String> {
    let g = d2c(m).map_err(|e| e.to_string())?;
    let (gi, replaced) = g.with_integrators(INTEGRATOR_RATE);
    let f = gi.factorized();
    let shape = (
        replaced.len(),
        f.integrators,
        f.time_constants.len(),
        f.second_order.len(),
        f.zero_time_constants.len(),
        f.zero_second_order.len(),
    );
    if shape != (1, 1, 1, 1, 1, 1) {
        return Err(format!(
            "not the form of eq. 10: (slow poles, integrators, real poles, pole pairs, real zeros, zero pairs) = \
             {shape:?}, want (1, 1, 1, 1, 1, 1); poles {:?}, zeros {:?}",
            g.poles(),
            g.zeros()
        ));
    }
    let (pair, zpair) = (f.second_order[0], f.zero_second_order[0]);
    Ok([
        f.gain,
        f.time_constants[0].t,
        pair.damping,
        pair.t,
        f.zero_time_constants[0].root,
        pair.root.re,
        pair.root.im,
        zpair.root.re,
        zpair.root.im,
    ])
}

/// The simulated run and the three estimates, computed once for all the tests.
struct Identified {
    series: Series,
    ls: Estimate,
    iv: Estimate,
    gls: Estimate,
}

fn identified() -> &'static Identified {
    static CELL: OnceLock<Identified> = OnceLock::new();
    CELL.get_or_init(|| {
        let mut rng = ChaCha8Rng::seed_from_u64(SEED);
        let r = work_cycle(&mut rng, N);
        let series = closed_loop(&r, &mut rng);
        let ls = ls::estimate(&series, 4, 0).expect("LS estimate");
        let iv_options = IvOptions { instruments: Instruments::Reference, ..IvOptions::default() };
        let iv = iv::estimate(&series, 4, 0, &iv_options).expect("reference-driven IV estimate");
        let gls = gls::estimate(&series, 4, 0, &GlsOptions::default()).expect("GLS estimate");
        Identified { series, ls, iv, gls }
    })
}

#[test]
fn the_pd_controller_stabilizes_eq9() {
    let poles = closed_loop_poles();
    let largest = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    println!("closed-loop poles: {poles:?} (largest |z| = {largest:.4})");
    assert!(largest < 0.9, "closed-loop poles: got largest |z| = {largest:.4}, want < 0.9 (stable, well damped)");

    let s = &identified().series;
    let spread = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err: Vec<f64> = s.reference.as_ref().unwrap().iter().zip(&s.output).map(|(r, y)| r - y).collect();
    let rms = (err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt();
    println!("run: |x| ≤ {:.2}, |y| ≤ {:.2}, rms tracking error {rms:.3}", spread(&s.input), spread(&s.output));
    assert!(spread(&s.output) < 30.0, "the output stays bounded: got max |y| = {:.2}, want < 30", spread(&s.output));
}

#[test]
fn least_squares_is_biased_on_closed_loop_coloured_noise() {
    let id = identified();
    let (z, i) = max_standardized_error(&id.ls);
    let fr = frequency_response_error(&id.ls.model);
    println!(
        "LS: {:?}\n    max |p̂ − p|/σ = {z:.1} (parameter {i}), frequency-response error {:.1} %",
        id.ls.model,
        100.0 * fr
    );
    match eq10_features(&id.ls.model) {
        Ok(f) => println!("    continuous equivalent: {f:?}"),
        Err(e) => println!("    continuous equivalent: {e}"),
    }
    assert!(z > 10.0, "LS bias: got max |p̂ − p|/σ = {z:.1}, want > 10 (a bias far beyond the noise)");
    assert!(fr > 0.06, "LS bias: got a frequency-response error of {:.1} %, want > 6 %", 100.0 * fr);
}

/// The checks shared by the consistent estimators.
fn assert_recovers_the_plant(name: &str, e: &Estimate, max_fr: f64) {
    let (z, i) = max_standardized_error(e);
    let fr = frequency_response_error(&e.model);
    println!(
        "{name}: {:?}\n    {} iterations (converged: {}), max |p̂ − p|/σ = {z:.2} (parameter {i}), frequency-response \
         error {:.2} %",
        e.model,
        e.iterations,
        e.converged,
        100.0 * fr
    );
    assert!(e.converged, "{name}: got no convergence in {} iterations, want convergence", e.iterations);
    assert!(z < 5.0, "{name}: got max |p̂ − p|/σ = {z:.2} (parameter {i}), want < 5 (consistent)");
    assert!(
        fr < max_fr,
        "{name}: got a frequency-response error of {:.2} %, want < {:.0} %",
        100.0 * fr,
        100.0 * max_fr
    );
}

#[test]
fn gls_recovers_the_plant() {
    let e = &identified().gls;
    assert_recovers_the_plant("GLS", e, 0.04);
    println!("    noise filter F: {:?} (the truth: [-0.9], padded with zeros)", e.noise_filter);
    assert!(
        (e.noise_filter[0] + NOISE_POLE).abs() < 0.1,
        "GLS noise filter: got f₁ = {:.3}, want −0.9 ± 0.1",
        e.noise_filter[0]
    );
}

#[test]
fn reference_driven_iv_recovers_the_plant() {
    assert_recovers_the_plant("IV (reference)", &identified().iv, 0.04);
}

/// Runs of the Monte Carlo check of the continuous equivalents (seeds `0 … MC_RUNS − 1`).
const MC_RUNS: u64 = 16;

/// Per method (name), the eq. 10 features of each Monte Carlo run.
type FeatureRuns = Vec<(&'static str, Vec<[f64; 9]>)>;

/// The eq. 10 features of GLS and of the reference IV for each Monte Carlo run.
fn monte_carlo() -> &'static FeatureRuns {
    static CELL: OnceLock<FeatureRuns> = OnceLock::new();
    CELL.get_or_init(|| {
        let mut gls_runs = Vec::new();
        let mut iv_runs = Vec::new();
        for seed in 0..MC_RUNS {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let r = work_cycle(&mut rng, N);
            let series = closed_loop(&r, &mut rng);
            let features = |name: &str, e: Estimate| {
                eq10_features(&e.model)
                    .unwrap_or_else(|err| panic!("seed {seed}, {name}: continuous equivalent: {err}"))
            };
            let g = gls::estimate(&series, 4, 0, &GlsOptions::default()).expect("GLS estimate");
            gls_runs.push(features("GLS", g));
            let iv_options = IvOptions { instruments: Instruments::Reference, ..IvOptions::default() };
            let v = iv::estimate(&series, 4, 0, &iv_options).expect("reference-driven IV estimate");
            iv_runs.push(features("IV (reference)", v));
        }
        vec![("GLS", gls_runs), ("IV (reference)", iv_runs)]
    })
}

#[test]
fn continuous_equivalents_of_gls_and_reference_iv_match_eq10() {
    let truth = eq10_features(&eq9()).expect("eq. 9 has the form of eq. 10");
    let n = MC_RUNS as f64;
    let mut failures = Vec::new();
    for (name, runs) in monte_carlo() {
        println!("{name}: continuous equivalents over {MC_RUNS} runs against eq. 10");
        println!(
            "    {:<18} {:>13} {:>13} {:>11} {:>11} {:>13}",
            "", "mean", "eq. 10", "std", "tolerance", "d2c(eq. 9)"
        );
        for (k, (label, want)) in EQ10.iter().enumerate() {
            let mean = runs.iter().map(|f| f[k]).sum::<f64>() / n;
            let std = (runs.iter().map(|f| (f[k] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let tol = 4.0 * std / n.sqrt() + 0.005 * want.abs();
            println!("    {label:<18} {mean:>13.6e} {want:>13.6e} {std:>11.3e} {tol:>11.3e} {:>13.6e}", truth[k]);
            let err = (mean - want).abs();
            if err.is_nan() || err > tol {
                failures.push(format!(
                    "{name} {label}: got a mean of {mean:.6e}, want {want:.6e} ± {tol:.3e} (4 std/√{MC_RUNS} = {:.3e})",
                    4.0 * std / n.sqrt()
                ));
            }
        }
        // "A few percent" in every single run for the gain and the time constant.
        for (seed, f) in runs.iter().enumerate() {
            for (k, label) in [(0, "K"), (1, "T1")] {
                let rel = (f[k] / EQ10[k].1 - 1.0).abs();
                if rel.is_nan() || rel >= 0.05 {
                    failures.push(format!(
                        "{name} seed {seed} {label}: got {:.6e}, want {:.6e} within 5 % (off by {:.1} %)",
                        f[k],
                        EQ10[k].1,
                        100.0 * rel
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "continuous equivalents differ from eq. 10:\n{}", failures.join("\n"));
}
