//! The Slotine–Li controller on the SCARA with a joint-space RK4 plant: exact parameters are kept and tracked, the
//! Lyapunov function does not increase in continuous time (and its decrease is −∫ sᵀ(K_D + F_v)s), 5× initial
//! estimates improve, and the discrete step, the continuous-time law, bounds and the composite term agree.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{run, scara_fourier, scara_gains};
use generated::Scara;
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{
    AdaptiveState, CompositeAdaptation, ControlError, Controller, Measurement, RobotModel, SlotineLi, SlotineLiGains,
    Trajectory, balanced_gamma_inverse, nonnegative_physical_bounds,
};

/// Rates balanced over the parameters (see `balanced_gamma_inverse`) for the gains `scara_gains`.
fn scara_gamma() -> [f64; 15] {
    let kd = scara_gains([1.0; 15]).kd;
    balanced_gamma_inverse(&influences_from_model(&Scara, 1), &kd, 1.0).expect("the SCARA's graph")
}

/// Gains for identification: K_P = 0 (the integral would take up constant torque errors that the adaptation should
/// explain), balanced rates at `rate`.
fn identification_gains(rate: f64) -> SlotineLiGains<4, 15> {
    let mut g = scara_gains([1.0; 15]);
    g.kp = [0.0; 4];
    g.kd = g.kd.map(|k| 4.0 * k);
    g.gamma_inverse = balanced_gamma_inverse(&influences_from_model(&Scara, 1), &g.kd, rate).expect("the graph");
    g
}

/// RMS over the exciting trajectory of each regressor column (all joints) and of the torque `Y α`.
fn column_rms(truth: &[f64; 15]) -> ([f64; 15], f64) {
    let trajectory = scara_fourier();
    let (mut columns, mut torque) = ([0.0; 15], 0.0);
    for k in 0..400 {
        let r = trajectory.reference(k as f64 * 0.025);
        for row in &Scara.slotine_li_regressor(&r.q, &r.qd, &r.qd, &r.qdd) {
            let t: f64 = row.iter().zip(truth).map(|(a, b)| a * b).sum();
            torque += t * t / 400.0;
            for (c, y) in columns.iter_mut().zip(row) {
                *c += y * y / 400.0;
            }
        }
    }
    (columns.map(f64::sqrt), torque.sqrt())
}

/// RMS over the exciting trajectory of the torque error `Y (α̂ − α)`, relative to the RMS torque `Y α`.
fn torque_prediction_error(estimates: &[f64], truth: &[f64; 15]) -> f64 {
    let trajectory = scara_fourier();
    let (mut error, mut torque) = (0.0, 0.0);
    for k in 0..400 {
        let r = trajectory.reference(k as f64 * 0.025);
        let y = Scara.slotine_li_regressor(&r.q, &r.qd, &r.qd, &r.qdd);
        for row in &y {
            let e: f64 = row.iter().zip(estimates.iter().zip(truth)).map(|(a, (b, c))| a * (b - c)).sum();
            let t: f64 = row.iter().zip(truth).map(|(a, b)| a * b).sum();
            error += e * e;
            torque += t * t;
        }
    }
    (error / torque).sqrt()
}

#[test]
fn exact_parameters_are_kept_and_the_trajectory_tracked() {
    let truth = Scara.nominal_base_parameters();
    let mut controller = SlotineLi::new(Scara, identification_gains(1.0), truth).expect("valid gains");
    let trajectory = scara_fourier();
    let result = run(&Scara, &truth, &mut controller, &trajectory, 0.001, 2, 4.0, 4.0);
    let estimates = controller.estimates().expect("adaptive");
    let torque = torque_prediction_error(estimates, &truth);
    assert!(torque <= 1e-2, "relative torque prediction error {torque:e} of the kept estimates, want <= 1e-2");
    // The zero-order hold delays the torque by about dt/2, which the adaptation partly explains by parameters: each
    // estimate may move, but its own torque contribution by no more than 0.5 % of the RMS torque.
    let (columns, torque_rms) = column_rms(&truth);
    for (i, name) in Scara.base_parameter_names().iter().enumerate() {
        let moved = (estimates[i] - truth[i]).abs();
        let bound = 5e-3 * torque_rms / columns[i];
        assert!(
            moved <= bound,
            "{name}: moved by {moved:e} (got {}, want {}), bound {bound:e}",
            estimates[i],
            truth[i]
        );
    }
    for (j, e) in result.max_error.iter().enumerate() {
        assert!(*e <= 1e-3, "joint {}: max tracking error {e:e}, want <= 1e-3", j + 1);
    }
}

/// The state of plant and controller integrated together.
#[derive(Clone, Copy)]
struct Joint {
    q: [f64; 4],
    qd: [f64; 4],
    c: AdaptiveState<4, 15>,
}

#[test]
fn lyapunov_function_does_not_increase_in_continuous_time() {
    let truth = Scara.nominal_base_parameters();
    let initial: [f64; 15] = std::array::from_fn(|i| 1.2 * truth[i]);
    let gamma = scara_gamma();
    let controller = SlotineLi::new(Scara, scara_gains(gamma), initial).expect("valid gains");
    let trajectory = scara_fourier();
    let fv: [f64; 4] = [truth[8], truth[10], truth[12], truth[14]];
    let derivative = |t: f64, x: &Joint| -> (Joint, f64) {
        let reference = trajectory.reference(t);
        let measured = Measurement { q: x.q, qd: x.qd, current: None };
        let law = controller.continuous_time(&x.c, &measured, &reference);
        let qdd = Scara.forward_dynamics(&x.q, &x.qd, &law.tau, &truth);
        // The predicted decrease rate sᵀ (K_D + F_v) s.
        let gains = controller.gains();
        let dissipation: f64 = (0..4)
            .map(|j| {
                let s = reference.qd[j] + gains.lambda[j] * (reference.q[j] - x.q[j]) - x.qd[j];
                (gains.kd[j] + fv[j]) * s * s
            })
            .sum();
        (
            Joint { q: x.qd, qd: qdd, c: AdaptiveState { integral: law.integral_rate, estimates: law.estimates_rate } },
            dissipation,
        )
    };
    let axpy = |x: &Joint, k: &Joint, h: f64| Joint {
        q: std::array::from_fn(|j| x.q[j] + h * k.q[j]),
        qd: std::array::from_fn(|j| x.qd[j] + h * k.qd[j]),
        c: AdaptiveState {
            integral: std::array::from_fn(|j| x.c.integral[j] + h * k.c.integral[j]),
            estimates: std::array::from_fn(|i| x.c.estimates[i] + h * k.c.estimates[i]),
        },
    };
    let v_of = |t: f64, x: &Joint| {
        controller.lyapunov(&x.c, &Measurement { q: x.q, qd: x.qd, current: None }, &trajectory.reference(t), &truth)
    };
    // Start off the reference, with zero integral, so that s and q_r − q are not zero.
    let start = trajectory.reference(0.0);
    let mut x = Joint {
        q: [start.q[0] + 0.05, start.q[1] - 0.04, start.q[2] + 0.01, start.q[3] + 0.1],
        qd: start.qd,
        c: AdaptiveState { integral: [0.0; 4], estimates: initial },
    };
    let h = 2e-4;
    let steps = 5000;
    let v0 = v_of(0.0, &x);
    let mut v = v0;
    let mut dissipated = 0.0;
    let mut largest_increase = 0.0_f64;
    for k in 0..steps {
        let t = k as f64 * h;
        let (k1, d1) = derivative(t, &x);
        let (k2, d2) = derivative(t + h / 2.0, &axpy(&x, &k1, h / 2.0));
        let (k3, d3) = derivative(t + h / 2.0, &axpy(&x, &k2, h / 2.0));
        let (k4, d4) = derivative(t + h, &axpy(&x, &k3, h));
        for (kk, w) in [(&k1, 1.0), (&k2, 2.0), (&k3, 2.0), (&k4, 1.0)] {
            x = axpy(&x, kk, h * w / 6.0);
        }
        dissipated += h / 6.0 * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
        let v_next = v_of(t + h, &x);
        largest_increase = largest_increase.max(v_next - v);
        v = v_next;
    }
    // RK4's local error at this step is far below 1e-9 of V(0); an increase above it would be a real one.
    assert!(largest_increase <= 1e-9 * v0, "V increased by {largest_increase:e} in one step (V(0) = {v0:e})");
    assert!(v < 0.95 * v0, "V fell only from {v0:e} to {v:e}");
    // Independent check: V(T) − V(0) = −∫ sᵀ (K_D + F_v) s dt.
    let (got, want) = (v0 - v, dissipated);
    assert!((got - want).abs() <= 1e-6 * want, "V decreased by {got:e}; ∫ sᵀ(K_D + F_v)s dt = {want:e}");
    // The integral state was integrated, not left at zero.
    assert!(x.c.integral.iter().any(|z| z.abs() > 1e-6), "integral state {:?}", x.c.integral);
}

/// The mean relative error of the estimates (parameters whose true value is 0 measured against 0.05).
fn mean_relative_error(estimates: &[f64], truth: &[f64; 15]) -> f64 {
    common::relative_errors(estimates, truth, 0.05).iter().sum::<f64>() / 15.0
}

#[test]
fn discrete_adaptation_improves_five_times_initial_estimates() {
    let truth = Scara.nominal_base_parameters();
    let initial: [f64; 15] = std::array::from_fn(|i| 5.0 * truth[i]);
    let mut controller = SlotineLi::new(Scara, identification_gains(10.0), initial).expect("valid gains");
    // 30 s: the first seconds of 5× estimates are a transient in which single estimates may move away.
    let result = run(&Scara, &truth, &mut controller, &scara_fourier(), 0.001, 2, 30.0, 2.0);
    let estimates = controller.estimates().expect("adaptive");
    let (before, after) = (mean_relative_error(&initial, &truth), mean_relative_error(estimates, &truth));
    let (torque_before, torque_after) =
        (torque_prediction_error(&initial, &truth), torque_prediction_error(estimates, &truth));
    eprintln!(
        "mean relative error {before} -> {after}; torque {torque_before} -> {torque_after}; tail {:?}",
        result.tail_error
    );
    assert!(after <= 0.5 * before, "mean relative error went from {before} to {after}, want at most half");
    assert!(
        torque_after <= 0.2 * torque_before,
        "torque prediction error went from {torque_before} to {torque_after}, want at most a fifth"
    );
    assert!(result.tail_error.iter().all(|e| *e < 0.01), "tracking error over the last 2 s: {:?}", result.tail_error);
}

#[test]
fn discrete_step_matches_the_continuous_time_law() {
    let truth = Scara.nominal_base_parameters();
    let initial: [f64; 15] = std::array::from_fn(|i| 1.5 * truth[i] + 0.01);
    let mut controller = SlotineLi::new(Scara, scara_gains(scara_gamma()), initial).expect("valid gains");
    let reference = scara_fourier().reference(0.7);
    let measured = Measurement {
        q: std::array::from_fn(|j| reference.q[j] + 0.01 * (j as f64 - 1.5)),
        qd: std::array::from_fn(|j| reference.qd[j] - 0.05 * j as f64),
        current: None,
    };
    let state = *controller.state();
    let law = controller.continuous_time(&state, &measured, &reference);
    let dt = 0.002;
    let tau = controller.step(0.7, dt, &measured, &reference);
    assert_eq!(tau, law.tau, "torque of step vs continuous_time");
    for i in 0..15 {
        let got = controller.parameter_estimates()[i] - initial[i];
        let want = dt * law.estimates_rate[i];
        assert!((got - want).abs() <= 1e-15 * (1.0 + want.abs()), "parameter {i}: step moved {got:e}, law {want:e}");
    }
    for j in 0..4 {
        let (got, want) = (controller.state().integral[j], dt * law.integral_rate[j]);
        assert!((got - want).abs() <= 1e-18, "integral {j}: {got:e} vs {want:e}");
    }
    // The torque is Y α̂ + K_P (q_r − q) + K_D s, written out independently.
    let g = controller.gains();
    let qrd: [f64; 4] = std::array::from_fn(|j| reference.qd[j] + g.lambda[j] * (reference.q[j] - measured.q[j]));
    let qrdd: [f64; 4] = std::array::from_fn(|j| reference.qdd[j] + g.lambda[j] * (reference.qd[j] - measured.qd[j]));
    let h = Scara.mass_matrix(&measured.q, &initial);
    let c = Scara.coriolis_matrix(&measured.q, &measured.qd, &initial);
    let d = Scara.gravity_torques(&measured.q, &initial);
    let friction = [initial[8], initial[10], initial[12], initial[14]];
    for j in 0..4 {
        let model: f64 =
            (0..4).map(|k| h[j][k] * qrdd[k] + c[j][k] * qrd[k]).sum::<f64>() + d[j] + friction[j] * qrd[j];
        let s = qrd[j] - measured.qd[j];
        let want = model + g.kp[j] * (reference.q[j] - measured.q[j]) + g.kd[j] * s;
        assert!((tau[j] - want).abs() <= 1e-9 * (1.0 + want.abs()), "joint {j}: τ = {}, want {want}", tau[j]);
    }
}

#[test]
fn bounds_keep_masses_and_frictions_nonnegative() {
    let truth = Scara.nominal_base_parameters();
    let names = Scara.base_parameter_names();
    let (lower, upper) = nonnegative_physical_bounds(&names);
    for (i, name) in names.iter().enumerate() {
        let want = matches!(*name, "MR3" | "FV1" | "FV2" | "FV3" | "FV4" | "IA2" | "IA3" | "IA4");
        assert_eq!(lower[i] == 0.0, want, "{name}: lower bound {}", lower[i]);
    }
    // Initial estimates of the bounded parameters at a tenth of the truth, and a fast adaptation that overshoots.
    let initial: [f64; 15] = std::array::from_fn(|i| if lower[i] == 0.0 { 0.1 * truth[i] } else { truth[i] });
    let gamma: [f64; 15] = std::array::from_fn(|i| 20.0 * scara_gamma()[i]);
    let mut controller =
        SlotineLi::new(Scara, scara_gains(gamma), initial).and_then(|c| c.with_bounds(lower, upper)).expect("valid");
    run(&Scara, &truth, &mut controller, &scara_fourier(), 0.005, 2, 2.0, 1.0);
    for (i, e) in controller.parameter_estimates().iter().enumerate() {
        assert!(*e >= lower[i], "{}: estimate {e} below its bound {}", names[i], lower[i]);
    }
    let outside: [f64; 15] = std::array::from_fn(|i| if names[i] == "MR3" { -1.0 } else { truth[i] });
    let err = SlotineLi::new(Scara, scara_gains(scara_gamma()), outside)
        .and_then(|c| c.with_bounds(lower, upper))
        .expect_err("an initial mass below zero");
    assert!(matches!(&err, ControlError::EstimateOutsideBounds { parameter, .. } if parameter == "MR3"), "got {err}");
}

#[test]
fn bad_gains_are_errors_naming_the_joint_or_parameter() {
    let truth = Scara.nominal_base_parameters();
    let mut gains = scara_gains(scara_gamma());
    gains.kp[2] = -1.0;
    let err = SlotineLi::new(Scara, gains, truth).expect_err("negative kp");
    assert!(matches!(&err, ControlError::BadJointGain { gain: "kp", joint, .. } if joint == "q3"), "got {err}");
    let mut gains = scara_gains(scara_gamma());
    gains.gamma_inverse[5] = 0.0;
    let err = SlotineLi::new(Scara, gains, truth).expect_err("zero rate");
    assert!(matches!(&err, ControlError::BadAdaptationGain { parameter, .. } if parameter == "ZZ4"), "got {err}");
    let mut initial = truth;
    initial[0] = f64::NAN;
    let err = SlotineLi::new(Scara, scara_gains(scara_gamma()), initial).expect_err("NaN estimate");
    assert!(matches!(&err, ControlError::NonFiniteEstimate { parameter, .. } if parameter == "ZZR1"), "got {err}");
    let err = SlotineLi::new(Scara, scara_gains(scara_gamma()), truth)
        .and_then(|c| c.with_composite(CompositeAdaptation::new(0.0, 1.0)))
        .expect_err("zero filter time constant");
    assert!(matches!(&err, ControlError::BadCompositeSetting { setting: "filter_time_constant", .. }), "got {err}");
}

#[test]
fn composite_adaptation_keeps_exact_parameters_and_speeds_up_convergence() {
    let truth = Scara.nominal_base_parameters();
    let trajectory = scara_fourier();
    // Exact parameters: the prediction error is only the filters' approximation, the estimates stay put.
    let mut exact = SlotineLi::new(Scara, scara_gains(scara_gamma()), truth)
        .and_then(|c| c.with_composite(CompositeAdaptation::new(0.01, 1.0)))
        .expect("valid");
    run(&Scara, &truth, &mut exact, &trajectory, 0.002, 2, 3.0, 1.0);
    let drift = mean_relative_error(exact.estimates().expect("adaptive"), &truth);
    assert!(drift <= 0.02, "composite drift from exact parameters: mean relative error {drift}");
    // 5× initial estimates: with the prediction term the error falls further over the same run.
    let initial: [f64; 15] = std::array::from_fn(|i| 5.0 * truth[i]);
    let mut plain = SlotineLi::new(Scara, scara_gains(scara_gamma()), initial).expect("valid");
    let mut composite = SlotineLi::new(Scara, scara_gains(scara_gamma()), initial)
        .and_then(|c| c.with_composite(CompositeAdaptation::new(0.01, 1.0)))
        .expect("valid");
    run(&Scara, &truth, &mut plain, &trajectory, 0.005, 4, 6.0, 1.0);
    run(&Scara, &truth, &mut composite, &trajectory, 0.005, 4, 6.0, 1.0);
    let (p, c) = (
        mean_relative_error(plain.estimates().expect("adaptive"), &truth),
        mean_relative_error(composite.estimates().expect("adaptive"), &truth),
    );
    eprintln!("after 6 s: plain {p}, composite {c}");
    assert!(c < p, "composite mean relative error {c} not below the plain law's {p}");
}

#[test]
fn gains_and_controller_are_generic_over_models() {
    // The 1-DOF EMPS axis (Coulomb friction and an offset): a step runs and the estimates adapt.
    use generated::Emps;
    let truth = Emps.nominal_base_parameters();
    let gains = SlotineLiGains { lambda: [10.0], kp: [100.0], kd: [10.0], gamma_inverse: [0.1; 4] };
    let mut controller = SlotineLi::new(Emps, gains, truth).expect("valid");
    let reference =
        symdyn_control::Reference { q: [0.1], qd: [0.2], qdd: [0.0], phase: symdyn_control::Phase::ConstantVelocity };
    let tau = controller.step(0.0, 0.001, &Measurement { q: [0.09], qd: [0.2], current: None }, &reference);
    assert!(tau[0].is_finite(), "torque {tau:?}");
    assert_ne!(controller.parameter_estimates(), &truth, "the estimates adapt on a tracking error");
}
