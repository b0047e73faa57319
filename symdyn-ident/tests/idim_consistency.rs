//! Physical consistency: a consistent estimate is recognized (some completion to standard parameters is
//! realizable), an inconsistent one is detected and corrected, and the correction is checked independently
//! (its standard parameters reproduce it and have positive definite pseudo-inertias); the identification carries
//! the check and the consistent estimate's validation, computed again here on their own.

use generated::{Emps, Puma5603Dof};
use nalgebra::{DVector, SymmetricEigen};
use symdyn_ident::idim::consistency::{Violation, base_map, pseudo_inertia};
use symdyn_ident::idim::{
    ConsistencyOptions, ExcitationOptions, FrictionTerms, IdentifyOptions, Layout, Record, check_consistency,
    design_excitation, identify, prepare, simulate, validate,
};
use symdyn_model::RobotModel;

/// Identifies the 3-DOF PUMA from noise-free data made with base parameters `truth`.
fn puma_identification(truth: &[f64]) -> symdyn_ident::idim::Identification<3> {
    let model = Puma5603Dof;
    let options = ExcitationOptions { iterations: 40, seed: 6, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&model, &options).expect("designed").trajectory;
    let layout = Layout::new(&model, &FrictionTerms::default());
    let record = simulate(&model, &layout, truth, &trajectory, 200.0).expect("simulated");
    identify(&model, &record, None, &IdentifyOptions::default()).expect("identified")
}

/// Checks independently that `standard` is physically consistent and maps to `beta`.
fn assert_realizable<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, standard: &[f64], beta: &[f64]) {
    let k = base_map(model);
    let mapped = &k * DVector::from_column_slice(standard);
    for i in 0..B {
        assert!(
            (mapped[i] - beta[i]).abs() <= 1e-9 * (1.0 + beta[i].abs()),
            "β{i}: K·π = {}, want {}",
            mapped[i],
            beta[i]
        );
    }
    let names = model.standard_parameter_names();
    let links = (0..N).take_while(|i| names.get(10 * i + 9).is_some_and(|n| *n == format!("M{}", i + 1))).count();
    assert_eq!(links, N, "one link per joint");
    for link in 0..links {
        let j = pseudo_inertia(&standard[10 * link..10 * link + 10]);
        let min = SymmetricEigen::new(j).eigenvalues.min();
        assert!(min > 0.0, "link {}: pseudo-inertia eigenvalue {min}", link + 1);
    }
}

/// Base parameters of a physically consistent 3-DOF PUMA: the description's consensus values are not quite
/// (link 1 has only YY1, link 3's pseudo-inertia has an eigenvalue of −0.003), so link 1 gets XX1 = ZZ1 = 0.2 and
/// a mass, and link 3 0.01 more on each diagonal inertia.
fn consistent_truth() -> Vec<f64> {
    let model = Puma5603Dof;
    let mut pi = model.nominal_standard_parameters().to_vec();
    pi[0] = 0.2;
    pi[5] = 0.2;
    pi[9] = 1.0;
    for k in [20, 23, 25] {
        pi[k] += 0.01;
    }
    for link in 0..3 {
        let min = SymmetricEigen::new(pseudo_inertia(&pi[10 * link..10 * link + 10])).eigenvalues.min();
        assert!(min > 0.0, "link {}: eigenvalue {min}", link + 1);
    }
    model.base_parameters_of(&pi).expect("42 standard parameters").to_vec()
}

#[test]
fn a_consistent_robot_identified_back_is_consistent() {
    let model = Puma5603Dof;
    let truth = consistent_truth();
    let id = puma_identification(&truth);
    let c = check_consistency(&model, &id.layout, &id.estimate, &ConsistencyOptions::default()).expect("checked");
    assert!(c.consistent, "consistent: moved {:?}, increase {} σ²", c.moved, c.increase_in_variances);
    assert!(c.moved.is_empty());
    assert_realizable(&model, &c.standard, &c.corrected[..25]);
}

#[test]
fn a_negative_inertia_is_detected_and_projected() {
    let model = Puma5603Dof;
    let mut truth = consistent_truth();
    let zzr3 = model.base_parameter_names().iter().position(|n| *n == "ZZR3").expect("ZZR3");
    truth[zzr3] = -0.3;
    let id = puma_identification(&truth);
    let c = check_consistency(&model, &id.layout, &id.estimate, &ConsistencyOptions::default()).expect("checked");
    assert!(!c.consistent, "ZZR3 = −0.3 cannot be realized");
    assert!(!c.violations.is_empty());
    assert!(c.moved.iter().any(|m| m.name == "ZZR3" && m.consistent > m.estimate), "ZZR3 moves up: {:?}", c.moved);
    assert_realizable(&model, &c.standard, &c.corrected[..25]);
    assert!(c.increase_in_variances > 1.0, "a significant change: {} σ²", c.increase_in_variances);
}

#[test]
fn a_negative_mass_is_named_and_raised_to_the_floor() {
    let model = Emps;
    let layout = Layout::new(&model, &FrictionTerms::default());
    let rate = 1000.0;
    let time: Vec<f64> = (0..4000).map(|k| k as f64 / rate).collect();
    let truth = [-5.0, 200.0, 20.0, -3.0];
    let mut q = Vec::new();
    let mut tau = Vec::new();
    for &t in &time {
        let w = 2.0 * std::f64::consts::PI;
        let (x, v, a) = (0.1 * (w * t).sin(), 0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
        q.push([x]);
        tau.push(layout.torque(&model, &[x], &[v], &[a], &truth));
    }
    let record = symdyn_ident::idim::Record::from_samples("negative mass", &time, &q, None, &tau).expect("valid");
    let id = identify(&model, &record, None, &IdentifyOptions::default()).expect("identified");
    let c = check_consistency(&model, &id.layout, &id.estimate, &ConsistencyOptions::default()).expect("checked");
    assert!(!c.consistent);
    assert!(
        c.violations.iter().any(|v| matches!(v, Violation::Mass { link: 1, mass } if *mass < 0.0)),
        "{:?}",
        c.violations
    );
    let m = c.corrected[0];
    let floor = 1e-4 * 95.0;
    assert!((m - floor).abs() < 1e-3 * floor + 1e-9, "M1 raised to the floor {floor}: got {m}");
    assert_eq!(c.moved[0].name, "M1", "M1 moves most: {:?}", c.moved);
}

#[test]
fn the_identification_carries_the_consistency_check_and_the_consistent_estimates_validation() {
    let model = Emps;
    let layout = Layout::new(&model, &FrictionTerms::default());
    let rate = 1000.0;
    let time: Vec<f64> = (0..4000).map(|k| k as f64 / rate).collect();
    let truth = [-5.0, 200.0, 20.0, -3.0];
    let mut q = Vec::new();
    let mut tau = Vec::new();
    for &t in &time {
        let w = 2.0 * std::f64::consts::PI;
        let (x, v, a) = (0.1 * (w * t).sin(), 0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
        q.push([x]);
        tau.push(layout.torque(&model, &[x], &[v], &[a], &truth));
    }
    let record = Record::from_samples("negative mass", &time, &q, None, &tau).expect("valid");
    let options = IdentifyOptions::default();
    let id = identify(&model, &record, None, &options).expect("identified");
    let report = id.consistency.as_ref().expect("checked by default");
    // The same check made on its own.
    let check = check_consistency(&model, &id.layout, &id.estimate, &ConsistencyOptions::default()).expect("checked");
    assert_eq!(report.check, check);
    assert!(!check.consistent);
    // The consistent estimate's torques on the held-out end, preprocessed on its own with the estimation's cutoff.
    let held_out = record.split(0.8).expect("split").1;
    let same = options.preprocess.with_cutoff(&id.preprocessing.cutoff_choice);
    let prepared = prepare::<1>(&held_out, &same).expect("prepared").every_sample();
    let want = validate(&model, &id.layout, &check.corrected, &prepared);
    let got = report.validation.as_ref().expect("a held-out part and an inconsistent estimate");
    assert_eq!(got.time, want.time);
    let (g, w) = (got.relative_error_percent, want.relative_error_percent);
    assert!((g - w).abs() <= 1e-9 * w.abs().max(1.0), "consistent estimate's validation error {g} %, want {w} %");
    let least_squares = id.validation.as_ref().expect("held out").relative_error_percent;
    assert!(g > least_squares, "the consistent estimate predicts worse ({g} %) than least squares ({least_squares} %)");

    // A consistent estimate has no second validation; the check can be left out.
    let truth = [95.0, 200.0, 20.0, -3.0];
    let tau: Vec<[f64; 1]> = time
        .iter()
        .zip(&q)
        .map(|(&t, x)| {
            let w = 2.0 * std::f64::consts::PI;
            let (v, a) = (0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
            layout.torque(&model, x, &[v], &[a], &truth)
        })
        .collect();
    let record = Record::from_samples("positive mass", &time, &q, None, &tau).expect("valid");
    let id = identify(&model, &record, None, &options).expect("identified");
    let report = id.consistency.as_ref().expect("checked by default");
    assert!(report.check.consistent && report.validation.is_none(), "{:?}", report.check.violations);
    let unchecked = IdentifyOptions { consistency: None, ..IdentifyOptions::default() };
    assert!(identify(&model, &record, None, &unchecked).expect("identified").consistency.is_none());
}
