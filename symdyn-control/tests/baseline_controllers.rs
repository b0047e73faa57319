//! Computed torque, PD + gravity and decentralized PID(F) on the SCARA with exact parameters (joint-space RK4 plant),
//! and the PID's filtered derivative, anti-windup and discrete forms (against their transfer functions and the
//! continuous step response) on their own.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{run, scara_fourier};
use generated::Scara;
use rand::{Rng, SeedableRng};
use symdyn_control::{
    ComputedTorque, ControlError, Controller, Measurement, PdGravity, Phase, Pid, PidGains, PidLoop,
    PidTransferFunction, Reference, RobotModel, Trajectory,
};

#[test]
fn computed_torque_tracks_with_exact_parameters() {
    let truth = Scara.nominal_base_parameters();
    let mut c = ComputedTorque::with_bandwidth(Scara, truth, 30.0, 1.0).expect("valid gains");
    let r = run(&Scara, &truth, &mut c, &scara_fourier(), 0.001, 2, 4.0, 4.0);
    for (j, e) in r.max_error.iter().enumerate() {
        assert!(*e <= 1e-3, "joint {}: computed torque max error {e:e}, want <= 1e-3", j + 1);
    }
}

#[test]
fn pd_gravity_tracks_and_holds_a_set_point() {
    let truth = Scara.nominal_base_parameters();
    let (kp, kd) = ([3000.0, 1500.0, 60000.0, 2000.0], [150.0, 60.0, 3000.0, 40.0]);
    let mut c = PdGravity::new(Scara, truth, kp, kd).expect("valid gains");
    let r = run(&Scara, &truth, &mut c, &scara_fourier(), 0.001, 2, 4.0, 4.0);
    for (j, e) in r.max_error.iter().enumerate() {
        assert!(*e <= 0.05, "joint {}: PD + gravity max error {e}, want <= 0.05", j + 1);
    }
    // A set point is reached exactly (gravity on the vertical slide is compensated, nothing else acts at rest).
    let goal = Hold(Reference { q: [0.4, -0.3, 0.12, 1.0], qd: [0.0; 4], qdd: [0.0; 4], phase: Phase::Standstill });
    let mut c = PdGravity::new(Scara, truth, kp, kd).expect("valid gains");
    let r = run(&Scara, &truth, &mut c, &goal, 0.001, 2, 3.0, 0.5);
    for (j, e) in r.tail_error.iter().enumerate() {
        assert!(*e <= 1e-4, "joint {}: set-point error {e:e} after 2.5 s", j + 1);
    }
}

/// A constant reference.
struct Hold(Reference<4>);

impl Trajectory<4> for Hold {
    fn duration(&self) -> f64 {
        0.0
    }
    fn reference(&self, _t: f64) -> Reference<4> {
        self.0
    }
}

#[test]
fn decentralized_pidf_tracks() {
    let truth = Scara.nominal_base_parameters();
    // Velocity feedforward at the joints' viscous friction; integrators take up the slide's weight.
    let gains = [
        (3000.0, 6000.0, 150.0, 14.5),
        (1500.0, 3000.0, 60.0, 13.8),
        (60000.0, 2e5, 3000.0, 3948.0),
        (400.0, 800.0, 10.0, 13.4),
    ]
    .map(|(kp, ki, kd, kf)| PidGains {
        velocity_feedforward: kf,
        derivative_time_constant: 0.002,
        ..PidGains::pid(kp, ki, kd)
    });
    let mut c = Pid::new(gains).expect("valid gains");
    let r = run(&Scara, &truth, &mut c, &scara_fourier(), 0.001, 2, 4.0, 2.0);
    for (j, e) in r.tail_error.iter().enumerate() {
        assert!(*e <= 0.05, "joint {}: PIDF error over the last 2 s {e}, want <= 0.05", j + 1);
    }
}

#[test]
fn pid_derivative_is_the_filtered_difference_without_a_kick() {
    let gains = PidGains { derivative_time_constant: 0.01, ..PidGains::pid(0.0, 0.0, 2.0) };
    let mut c = Pid::new([gains]).expect("valid");
    let at = |q: f64| {
        (
            Measurement { q: [q], qd: [0.0], current: None },
            Reference { q: [1.0], qd: [0.0], qdd: [0.0], phase: Phase::Standstill },
        )
    };
    let dt = 0.001;
    let (m, r) = at(0.0);
    assert_eq!(c.step(0.0, dt, &m, &r), [0.0], "no derivative kick on the first step");
    // The error drops from 1 to 0.9: D = (T_f · 0 + K_d · (−0.1)) / (T_f + dt).
    let (m, r) = at(0.1);
    let got = c.step(dt, dt, &m, &r)[0];
    let want = 2.0 * -0.1 / (0.01 + dt);
    assert!((got - want).abs() <= 1e-12, "derivative {got}, want {want}");
    // Held error: the derivative decays by T_f / (T_f + dt) per step.
    let got2 = c.step(2.0 * dt, dt, &m, &r)[0];
    assert!((got2 - want * 0.01 / 0.011).abs() <= 1e-12, "decay {got2}");
}

#[test]
fn pid_anti_windup_keeps_the_integrator_near_the_limit() {
    let limited = PidGains { output_limit: 10.0, tracking_time_constant: 0.01, ..PidGains::pid(5.0, 100.0, 0.0) };
    let mut c = Pid::new([limited]).expect("valid");
    let (m, r) = (
        Measurement { q: [0.0], qd: [0.0], current: None },
        Reference { q: [1.0], qd: [0.0], qdd: [0.0], phase: Phase::Standstill },
    );
    let mut u = [0.0];
    for k in 0..5000 {
        u = c.step(k as f64 * 0.001, 0.001, &m, &r);
    }
    assert_eq!(u, [10.0], "saturated output");
    // Back-calculation balances K_i e against the excess: I settles near u_max − K_p e + K_i e T_t.
    let i = c.integral()[0];
    let want = 10.0 - 5.0 + 100.0 * 0.01;
    assert!((i - want).abs() <= 0.05 * want, "integrator {i}, want about {want} (without anti-windup it would be 500)");
    // When the error reverses, the output leaves the limit at once instead of unwinding a large integral.
    let r2 = Reference { q: [-1.0], ..r };
    let u2 = c.step(5.0, 0.001, &m, &r2);
    assert!(u2[0] < 10.0, "output {u2:?} still saturated after the error reversed");
}

#[test]
fn bad_pid_and_model_gains_are_errors() {
    let err = Pid::new([PidGains::pid(1.0, 0.0, 0.0), PidGains::pid(1.0, -1.0, 0.0)]).expect_err("negative ki");
    assert!(matches!(&err, ControlError::BadJointGain { gain: "ki", joint, .. } if joint == "2"), "got {err}");
    let err = Pid::new([PidGains { output_limit: 0.0, ..PidGains::pid(1.0, 0.0, 0.0) }]).expect_err("zero limit");
    assert!(matches!(&err, ControlError::BadJointGain { gain: "output_limit", .. }), "got {err}");
    let truth = Scara.nominal_base_parameters();
    let err = ComputedTorque::new(Scara, truth, [1.0, 1.0, f64::NAN, 1.0], [1.0; 4]).expect_err("NaN kp");
    assert!(matches!(&err, ControlError::BadJointGain { gain: "kp", joint, .. } if joint == "q3"), "got {err}");
    let err = PdGravity::new(Scara, truth, [1.0; 4], [1.0, -2.0, 1.0, 1.0]).expect_err("negative kd");
    assert!(matches!(&err, ControlError::BadJointGain { gain: "kd", joint, .. } if joint == "q2"), "got {err}");
}

/// `u(k) = −den₁ u(k−1) − den₂ u(k−2) + num₀ e(k) + num₁ e(k−1) + num₂ e(k−2)` from rest.
fn difference_equation(tf: &PidTransferFunction, errors: &[f64]) -> Vec<f64> {
    let (mut e, mut u) = ([0.0; 2], [0.0; 2]);
    errors
        .iter()
        .map(|&error| {
            let out = -tf.den[1] * u[0] - tf.den[2] * u[1] + tf.num[0] * error + tf.num[1] * e[0] + tf.num[2] * e[1];
            (e, u) = ([error, e[0]], [out, u[0]]);
            out
        })
        .collect()
}

#[test]
fn pid_loops_are_their_transfer_functions() {
    let dt = 0.001;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    // Starting at 0, so that the backward-Euler loop's first step (e₋₁ = e₀) is the transfer function's too.
    let errors: Vec<f64> = std::iter::once(0.0).chain((1..300).map(|_| rng.random_range(-1.0..1.0))).collect();
    let velocities: Vec<f64> = (0..300).map(|_| rng.random_range(-2.0..2.0)).collect();
    for gains in [
        PidGains::step_equivalent(40.0, 300.0, 0.8, 0.004, 0.05),
        // A lag: what a series-form PIDF with its derivative zero above the filter pole becomes.
        PidGains::step_equivalent(40.0, 300.0, -0.05, 0.004, 0.0),
        PidGains { velocity_feedforward: -0.3, ..PidGains::pid(40.0, 300.0, 0.8) },
    ] {
        let mut pid = PidLoop::new(gains).expect("valid gains");
        let want = difference_equation(&gains.transfer_function(dt), &errors);
        for k in 0..errors.len() {
            let got = pid.step(dt, errors[k], velocities[k]);
            let want = want[k] + gains.velocity_feedforward * velocities[k];
            assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "{:?}, sample {k}: {got} vs {want}", gains);
        }
    }
}

#[test]
fn the_step_equivalent_loop_keeps_the_continuous_step_response() {
    // K_P + K_I t + (K_D/T_f) e^{−t/T_f} at t = k dt: the step response of K_P + K_I/s + K_D s/(1 + T_f s).
    let (kp, ki, kd, tf, dt) = (40.0, 300.0, 0.8, 0.004, 0.001);
    let mut pid = Pid::new([PidGains::step_equivalent(kp, ki, kd, tf, 0.0)]).expect("valid gains");
    let (m, r) = (
        Measurement { q: [0.0], qd: [0.0], current: None },
        Reference { q: [1.0], qd: [0.0], qdd: [0.0], phase: Phase::Standstill },
    );
    for k in 0..40 {
        let t = k as f64 * dt;
        let got = pid.step(t, dt, &m, &r)[0];
        let want = kp + ki * t + kd / tf * (-t / tf).exp();
        assert!((got - want).abs() <= 1e-9 * want.abs(), "sample {k}: {got} vs {want}");
    }
    // The backward-Euler loop starts without the kick.
    let mut euler = Pid::new([PidGains { derivative_time_constant: tf, ..PidGains::pid(kp, ki, kd) }]).expect("valid");
    assert_eq!(euler.step(0.0, dt, &m, &r), [kp]);
    let err = Pid::new([PidGains::step_equivalent(kp, ki, kd, 0.0, 0.0)]).expect_err("no filter");
    assert!(matches!(&err, ControlError::BadJointGain { gain: "derivative_time_constant", .. }), "got {err}");
    assert!(Pid::new([PidGains::step_equivalent(kp, ki, 0.0, 0.0, 0.0)]).is_ok(), "no derivative, no filter needed");
}
