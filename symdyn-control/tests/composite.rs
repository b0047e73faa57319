//! The controller's options beyond the paper on the SCARA and the EMPS axis with the joint-space RK4 plant: the
//! least-squares composite adaptation (its exactly filtered regressor keeps exact estimates, it converges where the
//! gradient law crawls, its gain starts at `Γ⁻¹`, falls, and stays positive definite and bounded), the hold lead,
//! the Coulomb smoothing, and their settings' errors.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{run, scara_fourier, scara_gains};
use generated::{Emps, Scara};
use symdyn_control::estimation::EncoderEstimation;
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{
    CompositeAdaptation, CompositeGain, ControlError, Controller, LeastSquaresGain, Measurement, Phase, Reference,
    RobotModel, SlotineLi, SlotineLiGains, balanced_gamma_inverse,
};

/// Identification gains: `K_P = 0`, balanced rates at 3/s.
fn gains() -> SlotineLiGains<4, 15> {
    let mut g = scara_gains([1.0; 15]);
    g.kp = [0.0; 4];
    g.gamma_inverse = balanced_gamma_inverse(&influences_from_model(&Scara, 1), &g.kd, 3.0).expect("the graph");
    g
}

/// The largest relative error, with a floor of 0.05 on the true value (MX4 = MY4 = 0, ZZ4 = 0.004).
fn worst_relative_error(estimates: &[f64], truth: &[f64; 15]) -> f64 {
    (0..15).map(|i| (estimates[i] - truth[i]).abs() / truth[i].abs().max(0.05)).fold(0.0, f64::max)
}

fn least_squares() -> CompositeAdaptation {
    CompositeAdaptation::least_squares(0.05, 1e4, 0.0)
}

/// With exact estimates the filtered prediction error is zero up to the sampling's second-order terms: the
/// estimates stay put.
#[test]
fn least_squares_composite_keeps_exact_parameters() {
    let truth = Scara.nominal_base_parameters();
    let mut c = SlotineLi::new(Scara, gains(), truth).and_then(|c| c.with_composite(least_squares())).expect("valid");
    run(&Scara, &truth, &mut c, &scara_fourier(), 0.002, 2, 5.0, 1.0);
    let drift = worst_relative_error(c.estimates().expect("adaptive"), &truth);
    eprintln!("least-squares composite from exact estimates, 5 s: worst relative drift {drift:.2e}");
    assert!(drift <= 2e-3, "drift {drift}");
}

/// From 5× estimates the least-squares composite law is within 1 % everywhere after 10 s; the gradient law is
/// still far off.
#[test]
fn least_squares_composite_converges_where_the_gradient_law_crawls() {
    let truth = Scara.nominal_base_parameters();
    let initial = truth.map(|b| 5.0 * b);
    let mut plain = SlotineLi::new(Scara, gains(), initial).expect("valid");
    let mut ls =
        SlotineLi::new(Scara, gains(), initial).and_then(|c| c.with_composite(least_squares())).expect("valid");
    run(&Scara, &truth, &mut plain, &scara_fourier(), 0.005, 4, 10.0, 1.0);
    let tail = run(&Scara, &truth, &mut ls, &scara_fourier(), 0.005, 4, 10.0, 1.0).tail_error;
    let (p, l) = (
        worst_relative_error(plain.estimates().expect("adaptive"), &truth),
        worst_relative_error(ls.estimates().expect("adaptive"), &truth),
    );
    eprintln!("after 10 s from 5×: worst relative error plain {p:.3}, least-squares composite {l:.2e}; tail {tail:?}");
    assert!(l <= 0.01, "least-squares composite: worst relative error {l}");
    assert!(p >= 0.3, "the plain law converged unexpectedly fast: {p}");
    assert!(tail.iter().all(|e| *e <= 3e-3), "tracking error over the last second {tail:?}");
}

/// The gain starts at diag(Γ⁻¹), stays symmetric and falls with the information gathered; with bounded-gain
/// forgetting and no excitation it grows back, but not above its bound.
#[test]
fn least_squares_gain_falls_with_information_and_forgetting_is_bounded() {
    let truth = Scara.nominal_base_parameters();
    let g = gains();
    let mut c = SlotineLi::new(Scara, g, truth).and_then(|c| c.with_composite(least_squares())).expect("valid");
    let p0 = *c.least_squares_gain().expect("a least-squares gain");
    for i in 0..15 {
        for k in 0..15 {
            assert_eq!(p0[i][k], if i == k { g.gamma_inverse[i] } else { 0.0 }, "P0[{i}][{k}]");
        }
    }
    run(&Scara, &truth, &mut c, &scara_fourier(), 0.005, 4, 5.0, 1.0);
    let p = *c.least_squares_gain().expect("a least-squares gain");
    let fallen = (0..15).map(|i| p[i][i] / g.gamma_inverse[i]).fold(0.0, f64::max);
    eprintln!("after 5 s of excitation: max P_ii / γ⁻¹_i = {fallen:.2e}");
    assert!(fallen < 1e-2, "the gain fell to {fallen} of its start only");
    for i in 0..15 {
        assert!(p[i][i] > 0.0, "P[{i}][{i}] = {}", p[i][i]);
        for k in 0..15 {
            assert!((p[i][k] - p[k][i]).abs() <= 1e-9 * (p[i][i] * p[k][k]).sqrt(), "P symmetric at {i},{k}");
            assert!(p[i][k] * p[i][k] <= p[i][i] * p[k][k] * (1.0 + 1e-9), "P positive definite at {i},{k}");
        }
    }
    // Forgetting at 2/s with the bound 0.5: at rest nothing excites the inertia and friction columns, and their gain
    // grows back to the bound, not beyond.
    let settings = CompositeAdaptation {
        gain: CompositeGain::LeastSquares(LeastSquaresGain { forgetting_rate: 2.0, gain_bound: 0.5 }),
        ..least_squares()
    };
    let mut c = SlotineLi::new(Scara, g, truth).and_then(|c| c.with_composite(settings)).expect("valid");
    run(&Scara, &truth, &mut c, &scara_fourier(), 0.005, 4, 5.0, 1.0);
    let rest = Reference { q: [0.1, 0.2, 0.1, 0.3], qd: [0.0; 4], qdd: [0.0; 4], phase: Phase::Standstill };
    let measured = Measurement { q: rest.q, qd: [0.0; 4], current: None };
    for k in 0..4000 {
        c.step(5.0 + k as f64 * 0.005, 0.005, &measured, &rest);
    }
    let p = *c.least_squares_gain().expect("a least-squares gain");
    let norm = (0..15).map(|i| p[i][i] / g.gamma_inverse[i]).fold(0.0, f64::max);
    eprintln!("after 20 s at rest: ‖P‖ = {norm:.4} (bound 0.5)");
    assert!(norm > 0.2 && norm <= 0.5 * (1.0 + 1e-9), "‖P‖ = {norm}, want it back near the bound 0.5 and not above");
}

/// The hold lead evaluates the law in the middle of the hold: with exact estimates frozen, the SCARA's tracking
/// error at 5 ms falls on every joint, the largest one (q4's) by more than half.
#[test]
fn hold_lead_halves_the_sampling_lag() {
    let truth = Scara.nominal_base_parameters();
    let mut g = gains();
    g.gamma_inverse = [1e-300; 15];
    let mut at_instant = SlotineLi::new(Scara, g, truth).expect("valid");
    let mut lead = SlotineLi::new(Scara, g, truth).and_then(|c| c.with_hold_lead(0.5)).expect("valid");
    let a = run(&Scara, &truth, &mut at_instant, &scara_fourier(), 0.005, 4, 5.0, 1.0).max_error;
    let b = run(&Scara, &truth, &mut lead, &scara_fourier(), 0.005, 4, 5.0, 1.0).max_error;
    eprintln!("max tracking error at the instant {a:?}, with the hold lead {b:?}");
    for j in 0..4 {
        assert!(b[j] <= a[j], "q{}: {} with the lead, {} without", j + 1, b[j], a[j]);
    }
    let (worst_a, worst_b) = (a.iter().fold(0.0, |m: f64, e| m.max(*e)), b.iter().fold(0.0, |m: f64, e| m.max(*e)));
    assert!(worst_b <= 0.5 * worst_a, "largest error {worst_b} with the lead, {worst_a} without");
    let err = SlotineLi::new(Scara, g, truth).and_then(|c| c.with_hold_lead(1.5)).expect_err("beyond the period");
    assert_eq!(err, ControlError::BadHoldLead { value: 1.5 });
}

/// The Coulomb entry of the law's regressor becomes `tanh(q̇_r / v)`: the torques with and without the smoothing
/// differ by `F̂_C (tanh(q̇_r/v) − sign(q̇_r))`, and by nothing where `|q̇_r| ≫ v`.
#[test]
fn coulomb_smoothing_replaces_the_sign_of_the_law() {
    let beta = Emps.nominal_base_parameters();
    let fc = beta[2];
    let gains = SlotineLiGains { lambda: [10.0], kp: [0.0], kd: [100.0], gamma_inverse: [1e-300; 4] };
    let v = 0.01;
    for (qd_ref, e) in [(0.002, 0.0), (-0.004, 1e-4), (0.5, 0.0)] {
        let reference = Reference { q: [0.1], qd: [qd_ref], qdd: [0.3], phase: Phase::Acceleration };
        let measured = Measurement { q: [0.1 - e], qd: [qd_ref], current: None };
        let qrd = qd_ref + 10.0 * e;
        let mut sign = SlotineLi::new(Emps, gains, beta).expect("valid");
        let mut smooth = SlotineLi::new(Emps, gains, beta).and_then(|c| c.with_coulomb_smoothing(v)).expect("valid");
        let (a, b) = (sign.step(0.0, 1e-3, &measured, &reference), smooth.step(0.0, 1e-3, &measured, &reference));
        let want = fc * ((qrd / v).tanh() - qrd.signum());
        assert!((b[0] - a[0] - want).abs() <= 1e-9 * fc, "q̇_r = {qrd}: difference {}, want {want}", b[0] - a[0]);
    }
    for bad in [0.0, -1.0, f64::NAN] {
        let err = SlotineLi::new(Emps, gains, beta).and_then(|c| c.with_coulomb_smoothing(bad)).expect_err("bad");
        assert!(matches!(err, ControlError::BadCoulombSmoothing { .. }), "{err}");
    }
}

#[test]
fn bad_composite_settings_are_errors_naming_the_setting() {
    let truth = Scara.nominal_base_parameters();
    let cases = [
        ("forgetting_rate", CompositeAdaptation::least_squares(0.02, 1.0, -1.0)),
        (
            "gain_bound",
            CompositeAdaptation {
                gain: CompositeGain::LeastSquares(LeastSquaresGain { forgetting_rate: 0.1, gain_bound: 0.0 }),
                ..least_squares()
            },
        ),
        ("coulomb_deadband", CompositeAdaptation { coulomb_deadband: f64::NAN, ..least_squares() }),
        ("weight", CompositeAdaptation::least_squares(0.02, f64::INFINITY, 0.0)),
    ];
    for (want, settings) in cases {
        let err = SlotineLi::new(Scara, gains(), truth).and_then(|c| c.with_composite(settings)).expect_err(want);
        assert!(matches!(&err, ControlError::BadCompositeSetting { setting, .. } if *setting == want), "{want}: {err}");
    }
    // The gradient form has no gain matrix.
    let c = SlotineLi::new(Scara, gains(), truth).and_then(|c| c.with_composite(CompositeAdaptation::new(0.02, 1.0)));
    assert!(c.expect("valid").least_squares_gain().is_none());
}

/// A controller that sees the positions but a velocity of its wrapper's choosing.
struct Sees<C, F> {
    inner: C,
    velocity: F,
}

impl<C: Controller<4>, F: FnMut(&Measurement<4>, f64) -> [f64; 4]> Controller<4> for Sees<C, F> {
    fn step(&mut self, t: f64, dt: f64, measured: &Measurement<4>, reference: &Reference<4>) -> [f64; 4] {
        let m = Measurement { q: measured.q, qd: (self.velocity)(measured, dt), current: measured.current };
        self.inner.step(t, dt, &m, reference)
    }
    fn estimates(&self) -> Option<&[f64]> {
        self.inner.estimates()
    }
}

/// With encoder estimation the controller's velocity is its own: whatever the measurement says of the velocity
/// (here the truth, or zero), the torques and estimates are the same, bit for bit.
#[test]
fn encoder_estimation_ignores_the_measured_velocity() {
    let truth = Scara.nominal_base_parameters();
    let dt = 0.005;
    let make = || {
        SlotineLi::new(Scara, gains(), truth.map(|b| 5.0 * b))
            .and_then(|c| c.with_composite(least_squares()))
            .and_then(|c| c.with_encoder_estimation(EncoderEstimation::for_period(dt), dt))
            .expect("valid")
    };
    let mut told = make();
    let mut blind = Sees { inner: make(), velocity: |_: &Measurement<4>, _| [0.0; 4] };
    run(&Scara, &truth, &mut told, &scara_fourier(), dt, 4, 2.0, 1.0);
    run(&Scara, &truth, &mut blind, &scara_fourier(), dt, 4, 2.0, 1.0);
    assert_eq!(told.estimates(), blind.estimates());
    assert_ne!(told.estimates(), Some(&truth.map(|b| 5.0 * b)[..]), "the estimates moved");
}

/// From 5× estimates, with the velocity estimated from the positions alone: the delayed zero-phase estimate of the
/// prediction converges like the exact velocity (within 1 % after 10 s), while the same controller given a velocity
/// from the position difference through a 50 Hz low-pass (its lag read as inertia) ends several times further off.
#[test]
fn encoder_estimation_converges_where_a_lagging_velocity_biases() {
    let truth = Scara.nominal_base_parameters();
    let dt = 0.002;
    let initial = truth.map(|b| 5.0 * b);
    let make = || SlotineLi::new(Scara, gains(), initial).and_then(|c| c.with_composite(least_squares()));
    let mut encoder =
        make().and_then(|c| c.with_encoder_estimation(EncoderEstimation::for_period(dt), dt)).expect("valid");
    let a = (-2.0 * std::f64::consts::PI * 50.0 * dt).exp();
    let (mut previous, mut filtered): (Option<[f64; 4]>, [f64; 4]) = (None, [0.0; 4]);
    let lowpass = move |m: &Measurement<4>, dt: f64| {
        match previous {
            None => filtered = m.qd,
            Some(p) => {
                for j in 0..4 {
                    filtered[j] = a * filtered[j] + (1.0 - a) * (m.q[j] - p[j]) / dt;
                }
            }
        }
        previous = Some(m.q);
        filtered
    };
    let mut lagging = Sees { inner: make().expect("valid"), velocity: lowpass };
    run(&Scara, &truth, &mut encoder, &scara_fourier(), dt, 2, 10.0, 1.0);
    run(&Scara, &truth, &mut lagging, &scara_fourier(), dt, 2, 10.0, 1.0);
    let (e, l) = (
        worst_relative_error(encoder.estimates().expect("adaptive"), &truth),
        worst_relative_error(lagging.estimates().expect("adaptive"), &truth),
    );
    eprintln!("after 10 s from 5×: worst relative error, encoder estimation {e:.2e}, lagging velocity {l:.2e}");
    assert!(e <= 0.01, "encoder estimation: worst relative error {e}");
    assert!(l >= 3.0 * e, "the lagging velocity did not bias the estimates: {l} against {e}");
}

/// Current feedback replaces the D/A code of the prediction's drive model, so it needs one.
#[test]
fn current_feedback_needs_the_prediction_drives() {
    let truth = Scara.nominal_base_parameters();
    let plain = SlotineLi::new(Scara, gains(), truth).expect("valid");
    let err = plain.clone().with_current_feedback().expect_err("no composite");
    assert!(matches!(err, ControlError::BadCompositeSetting { setting: "current feedback", .. }), "{err}");
    let err = plain.with_composite(least_squares()).and_then(|c| c.with_current_feedback()).expect_err("no drives");
    assert!(matches!(err, ControlError::BadCompositeSetting { setting: "current feedback", .. }), "{err}");
}
