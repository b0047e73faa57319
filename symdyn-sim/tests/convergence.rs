//! The convergence test's library on short runs (the long ones are in `convergence_targets.rs`): configuration
//! errors, the report's shape against the log, the accuracy and judged-error formulas, the motions, the map
//! between the 3-DOF and the 6-DOF PUMA, and the payload's parameters.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

mod common;

use common::assert_close;
use generated::{Puma560, Puma5603Dof, Scara};
use symdyn_control::motion::{Limit, TrajectoryError};
use symdyn_control::{ControlError, Phase, RobotModel, Trajectory};
use symdyn_sim::convergence::{
    self, ConvergenceConfig, ConvergenceError, LockMap, MotionKind, Payload, SIGNIFICANT_TORQUE_SHARE,
    accuracy_percent, parameter_rows,
};
use symdyn_sim::{Drive, RunTooLarge};

fn scara_config() -> ConvergenceConfig<4, 15> {
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    ConvergenceConfig::defaults(&Scara, 0.005, gear)
}

#[test]
fn bad_configurations_are_errors_naming_the_setting() {
    let setting_of = |config: ConvergenceConfig<4, 15>| match convergence::run(Scara, &config, &mut |_| {}) {
        Err(ConvergenceError::BadSetting { setting, .. }) => setting,
        other => panic!("want BadSetting, got {other:?}"),
    };
    let mut c = scara_config();
    c.scale = 0.0;
    assert_eq!(setting_of(c), "scale");
    let mut c = scara_config();
    c.duration = f64::NAN;
    assert_eq!(setting_of(c), "duration");
    let mut c = scara_config();
    c.sample_period = -1.0;
    assert_eq!(setting_of(c), "sample_period");
    let mut c = scara_config();
    c.motion.fraction = 1.5;
    assert_eq!(setting_of(c), "motion.fraction");
    let mut c = scara_config();
    c.drive_margin = 0.5;
    assert_eq!(setting_of(c), "drive_margin");
    let mut c = scara_config();
    let mut initial = Scara.nominal_base_parameters();
    initial[3] = f64::INFINITY;
    c.initial_estimates = Some(initial);
    assert_eq!(setting_of(c), "initial_estimates");
    // A gain the controller rejects names the joint.
    let mut c = scara_config();
    c.gains.lambda[2] = 0.0;
    match convergence::run(Scara, &c, &mut |_| {}) {
        Err(ConvergenceError::Control(ControlError::BadJointGain { gain: "lambda", joint, .. })) => {
            assert_eq!(joint, "q3")
        }
        other => panic!("want a lambda error for q3, got {other:?}"),
    }
    // A motion that cannot be built names the joint and the limit.
    let mut c = scara_config();
    c.motion.acceleration[1] = 0.0;
    match convergence::run(Scara, &c, &mut |_| {}) {
        Err(ConvergenceError::Trajectory(TrajectoryError::BadLimit {
            joint: 1, limit: Limit::Acceleration, ..
        })) => {}
        other => panic!("want a bad acceleration limit of q2, got {other:?}"),
    }
    // A bad gear ratio is the sizing's error.
    let mut c = scara_config();
    c.gear[0] = 0.0;
    assert!(matches!(convergence::run(Scara, &c, &mut |_| {}), Err(ConvergenceError::Drive(_))), "zero gear");
}

#[test]
fn accuracy_is_the_papers_ratio() {
    assert_eq!(accuracy_percent(2.0, 4.0), Some(50.0));
    assert_eq!(accuracy_percent(0.0, 0.3), None);
    assert_eq!(accuracy_percent(0.3, 0.0), None);
    // Table 1, P11: −67.199 estimated as −67.165.
    assert_close(accuracy_percent(-67.199, -67.165).expect("both nonzero"), 100.0506, 1e-4, "P11 accuracy");
}

/// A 2 s run: one row per base parameter in the model's order, every figure the log's, and the judged errors
/// consistent with the torque shares.
#[test]
fn a_short_run_reports_the_logs_figures() {
    let mut c = scara_config();
    c.duration = 2.0;
    let mut calls = 0;
    let report = convergence::run(Scara, &c, &mut |_| calls += 1).expect("runs");
    assert!(calls > 10, "progress reported {calls} times");
    assert_eq!(report.robot, "scara");
    assert_eq!(report.log.samples.len(), 401, "instants 0, 5 ms, …, 2 s");
    assert_eq!(report.simulated_seconds, 2.0);
    assert_eq!(report.max_tracking_error, report.log.max_tracking_error());
    assert_eq!(report.saturated_samples, report.log.saturated_samples());
    let names = Scara.base_parameter_names();
    let truth = Scara.nominal_base_parameters();
    let last = report.log.final_estimates().expect("adaptive");
    assert_eq!(report.parameters.len(), 15);
    for (i, row) in report.parameters.iter().enumerate() {
        assert_eq!(row.name, names[i]);
        assert_eq!(row.real, truth[i], "{}: the plant's value", row.name);
        assert_eq!(row.estimated, last[i], "{}: the last logged estimate", row.name);
        match row.accuracy_percent {
            Some(a) => assert_close(a, 100.0 * row.real / row.estimated, 1e-9, row.name),
            None => assert!(row.real == 0.0 || row.estimated == 0.0, "{}: accuracy missing", row.name),
        }
        // share and error share scale with |real| and |estimated − real| by the same sensitivity.
        if row.real != 0.0 {
            let relative = (row.estimated - row.real).abs() / row.real.abs();
            assert_close(row.relative_error.expect("nonzero"), relative, 1e-12, row.name);
            assert_close(row.error_torque_share, relative * row.torque_share, 1e-12, row.name);
        }
        let want = if row.torque_share >= SIGNIFICANT_TORQUE_SHARE {
            row.relative_error.expect("significant parameters are nonzero")
        } else {
            row.error_torque_share / SIGNIFICANT_TORQUE_SHARE
        };
        assert_close(row.judged_error, want, 1e-12, row.name);
    }
    // MX4 and MY4 are 0: no accuracy, judged by torque.
    for name in ["MX4", "MY4"] {
        let row = report.parameters.iter().find(|r| r.name == name).expect("a SCARA parameter");
        assert_eq!((row.real, row.accuracy_percent, row.torque_share), (0.0, None, 0.0), "{name}");
    }
    assert_eq!(report.saturated_samples, 0, "counts {:?}", report.log.saturation_counts());
    assert!(report.peak_torque_use.iter().all(|u| *u > 0.0 && *u < 1.0), "torque use {:?}", report.peak_torque_use);
    assert!(report.worst().is_some());
}

#[test]
fn exact_estimates_are_judged_exact_and_shares_follow_the_torques() {
    let c = scara_config();
    let truth = Scara.nominal_base_parameters();
    let motion = convergence::motion(&Scara, &c.motion, 20.0).expect("motion");
    let rows = parameter_rows(&Scara, &truth, &truth, &motion, 20.0);
    assert!(rows.iter().all(|r| r.judged_error == 0.0 && r.error_torque_share == 0.0), "exact estimates");
    // The viscous frictions carry most of each joint's torque on this motion; ZZ4 almost none.
    let share = |name: &str| rows.iter().find(|r| r.name == name).expect("a SCARA parameter").torque_share;
    for fv in ["FV1", "FV2", "FV3", "FV4"] {
        assert!(share(fv) > 0.5, "{fv}: share {}", share(fv));
    }
    assert!(share("ZZ4") < 0.01, "ZZ4: share {}", share("ZZ4"));
    // Doubling an estimate of a significant parameter is a judged error of 1.
    let mut doubled = truth;
    doubled[4] *= 2.0;
    let rows = parameter_rows(&Scara, &truth, &doubled, &motion, 20.0);
    assert_close(rows[4].judged_error, 1.0, 1e-12, "MR3 doubled");
}

#[test]
fn the_fourier_motion_fades_in_from_the_centre_and_stays_within_the_limits() {
    let c = scara_config();
    let duration = 35.0;
    let motion = convergence::motion(&Scara, &c.motion, duration).expect("motion");
    assert!(motion.duration() > duration, "the reference outlasts the run: {}", motion.duration());
    let start = motion.reference(0.0);
    assert_eq!(start.q, c.motion.centre, "at the centre");
    // w(u) = 1 − (1 − u)³: q̇(0) = 3/T · (f(0) − c), the excursion grows from the first instant.
    let convergence::ConvergenceMotion::Fourier { series, fade, .. } = &motion else { panic!("a Fourier motion") };
    let f0 = series.reference(0.0);
    for j in 0..4 {
        let want = 3.0 / fade * (f0.q[j] - c.motion.centre[j]);
        assert_close(start.qd[j], want, 1e-12, &format!("q̇{}(0)", j + 1));
    }
    let limits = Scara.position_limits();
    let velocity = Scara.velocity_limits();
    let mut moved = [0.0_f64; 4];
    for k in 0..=3500 {
        let r = motion.reference(k as f64 * 0.01);
        assert_eq!(r.phase, Phase::Acceleration);
        for j in 0..4 {
            assert!(r.q[j] >= limits[j][0] && r.q[j] <= limits[j][1], "q{} = {} at {k}", j + 1, r.q[j]);
            assert!(r.qd[j].abs() <= velocity[j], "q̇{} = {} at {k}", j + 1, r.qd[j]);
            assert!(r.qdd[j].abs() <= c.motion.acceleration[j], "q̈{} = {} at {k}", j + 1, r.qdd[j]);
            moved[j] = moved[j].max((r.q[j] - c.motion.centre[j]).abs());
        }
    }
    // Every joint uses a good part of its range.
    for j in 0..4 {
        let half = 0.5 * (limits[j][1] - limits[j][0]);
        assert!(moved[j] > 0.2 * half, "q{} moves {} of a half range {half}", j + 1, moved[j]);
    }
    // The fade joins the series smoothly at the end of the first period.
    let fade = 1.0 / c.motion.base_frequency;
    let (a, b) = (motion.reference(fade - 1e-7), motion.reference(fade + 1e-7));
    for j in 0..4 {
        assert_close(a.qd[j], b.qd[j], 1e-5, &format!("q̇{} at the end of the fade", j + 1));
        assert_close(a.qdd[j], b.qdd[j], 1e-4, &format!("q̈{} at the end of the fade", j + 1));
    }
}

#[test]
fn the_cycle_labels_every_phase_and_moves_the_last_joint_first() {
    let mut c = scara_config();
    c.motion.kind = MotionKind::Cycle;
    let motion = convergence::motion(&Scara, &c.motion, 30.0).expect("motion");
    assert!(motion.duration() > 30.0);
    let mut seen = Vec::new();
    let mut first_mover = None;
    for k in 0..3000 {
        let r = motion.reference(k as f64 * 0.01);
        if !seen.contains(&r.phase) {
            seen.push(r.phase);
        }
        if first_mover.is_none()
            && let Some(j) = (0..4).find(|&j| r.qd[j] != 0.0)
        {
            first_mover = Some(j);
        }
    }
    assert_eq!(seen.len(), 3, "phases seen {seen:?}");
    assert_eq!(first_mover, Some(3), "backward order: q4 moves first");
}

/// The 3-DOF PUMA is the 6-DOF one with the wrist locked at 0: the fitted map is exact, and it maps the 6-DOF
/// description's parameters onto the 3-DOF description's (lumped independently, in `puma560_3dof.toml`).
#[test]
fn the_arm_map_of_the_puma_is_exact() {
    let map: LockMap<25, 58> = LockMap::fit(&Puma5603Dof, &Puma560, &[0.0, 0.0, 0.0], 7).expect("fits");
    assert!(map.residual < 1e-12, "fit residual {}", map.residual);
    let mapped = map.arm_parameters(&Puma560.nominal_base_parameters());
    let want = Puma5603Dof.nominal_base_parameters();
    let names = Puma5603Dof.base_parameter_names();
    for i in 0..25 {
        assert_close(mapped[i], want[i], 1e-9 * (1.0 + want[i].abs()), names[i]);
    }
    // The lifted prior agrees with the arm's estimates and keeps what the arm cannot see.
    let prior = Puma560.nominal_base_parameters().map(|b| 5.0 * b);
    let arm: [f64; 25] = std::array::from_fn(|i| want[i] * (1.0 + 0.01 * i as f64));
    let lifted = map.lift(&arm, &prior);
    let back = map.arm_parameters(&lifted);
    for i in 0..25 {
        assert_close(back[i], arm[i], 1e-9 * (1.0 + arm[i].abs()), &format!("lifted {}", names[i]));
    }
    let full_names = Puma560.base_parameter_names();
    for (c, name) in full_names.iter().enumerate() {
        // The wrist's drive terms do not act on the arm's joints: the lift leaves them at the prior.
        if ["IA4", "FV5", "FC6"].contains(name) {
            assert_eq!(lifted[c], prior[c], "{name}");
        }
    }
    // The wrong number of locked joints is an error.
    let err = LockMap::<25, 58>::fit(&Puma5603Dof, &Puma560, &[0.0], 7).expect_err("one locked joint");
    assert!(matches!(err, ConvergenceError::BadSetting { setting: "locked joint positions", .. }), "{err}");
}

#[test]
fn a_payloads_parameters_follow_the_parallel_axis_theorem() {
    let load = Payload { mass: 2.0, com: [0.1, -0.2, 0.3], inertia: [0.01, 0.02, 0.03, 0.001, -0.002, 0.003] };
    let p = load.standard_parameters();
    let (m, [x, y, z]) = (2.0, [0.1, -0.2, 0.3]);
    // About the origin: I_O = I_C + m (|c|² 1 − c cᵀ) as tensor entries.
    let want = [
        0.01 + m * (y * y + z * z),
        0.001 - m * x * y,
        -0.002 - m * x * z,
        0.02 + m * (x * x + z * z),
        0.003 - m * y * z,
        0.03 + m * (x * x + y * y),
        m * x,
        m * y,
        m * z,
        m,
    ];
    for (c, (got, want)) in p.iter().zip(&want).enumerate() {
        assert_close(*got, *want, 1e-15, convergence::payload::LOAD_PARAMETERS[c]);
    }
}

/// A short payload run on the 6-DOF PUMA: only the load's base parameters move, and the recovered load has all ten
/// parameters (the PUMA's last link sees every one of them).
#[test]
fn a_payload_run_tunes_only_the_loads_parameters() {
    let gear = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686];
    let mut c = ConvergenceConfig::defaults(&Puma560, 0.001, gear);
    c.duration = 0.3;
    let load = Payload { mass: 1.5, com: [0.0, 0.01, 0.05], inertia: [0.002, 0.002, 0.001, 0.0, 0.0, 0.0] };
    let report = convergence::run_payload(Puma560, &c, &load, &mut |_| {}).expect("runs");
    assert_eq!(report.frozen_drift, 0.0, "the robot's parameters stay frozen");
    assert_eq!(report.identifiable_combinations, 10);
    assert!(report.load.iter().all(|l| l.identifiable), "{:?}", report.load);
    let names: Vec<&str> = report.tuned.iter().map(|&i| report.run.parameters[i].name).collect();
    for name in ["XXR6", "ZZ6", "MX6", "MY6", "MYR5"] {
        assert!(names.contains(&name), "{name} is the load's: tuned {names:?}");
    }
    for name in ["FV1", "IA4", "FC3"] {
        assert!(!names.contains(&name), "{name} is the robot's: tuned {names:?}");
    }
    assert_eq!(report.load.iter().map(|l| l.name.as_str()).collect::<Vec<_>>()[9], "M6");
    assert_eq!(report.load[9].real, 1.5);
    assert_eq!(report.run.saturated_samples, 0);
}

/// The EMPS axis (Coulomb friction and an offset) on the cycle with its dwells, from exact estimates: at rest the
/// plant's friction holds the carriage anywhere in ±F_C while the model says `F_C sign(q̇)`; leaving the sticking
/// joint's prediction rows out keeps the estimates, taking them in drags the offset FO1 away by tens of percent.
#[test]
fn the_coulomb_deadband_keeps_sticking_out_of_the_prediction() {
    use generated::Emps;
    let gear = Emps.velocity_limits().map(Drive::default_gear);
    let mut c = ConvergenceConfig::defaults(&Emps, 0.001, gear);
    c.motion.kind = MotionKind::Cycle;
    c.scale = 1.0;
    c.duration = 20.0;
    let fo1 = |config: &ConvergenceConfig<1, 4>| {
        let r = convergence::run(Emps, config, &mut |_| {}).expect("runs");
        assert_eq!(r.saturated_samples, 0);
        r.parameters[3].judged_error
    };
    let with = fo1(&c);
    c.composite.as_mut().expect("the default is composite").coulomb_deadband = 0.0;
    let without = fo1(&c);
    eprintln!("FO1 judged error from exact estimates after 20 s: {with:.4} with the deadband, {without:.4} without");
    assert!(with <= 0.005, "with the deadband FO1 drifts by {with}");
    assert!(without >= 0.05, "without the deadband FO1 drifts by {without} only");
}

/// Settings that cannot run are refused by `check` before any work: a period longer than the run or too long for
/// the motion, a run too large for its budget (with an estimated wall time), a scale or a velocity filter out of
/// range; each wrapped error says its text once.
#[test]
fn settings_that_cannot_run_are_refused_before_the_run() {
    let refused = |c: &ConvergenceConfig<4, 15>| {
        let started = std::time::Instant::now();
        let err = convergence::run(Scara, c, &mut |_| {}).expect_err("refused");
        assert!(started.elapsed().as_secs_f64() < 2.0, "refused at once: {err}");
        // The same refusal (the estimated wall time is measured, so it differs between the two).
        let checked = c.check(&Scara).expect_err("check refuses it too");
        assert_eq!(std::mem::discriminant(&checked), std::mem::discriminant(&err), "{checked} / {err}");
        err
    };
    let mut c = scara_config();
    (c.sample_period, c.duration) = (0.5, 0.2);
    assert!(matches!(refused(&c), ConvergenceError::PeriodLongerThanRun { .. }));
    let mut c = scara_config();
    c.sample_period = 10.0;
    match refused(&c) {
        ConvergenceError::PeriodTooLong { max, frequency, .. } => assert_eq!((max, frequency), (0.2, 0.5)),
        other => panic!("want PeriodTooLong, got {other}"),
    }
    for (ts, duration) in [(1e-9, 1.0), (1e-300, 0.2), (5e-3, 1e9)] {
        let mut c = scara_config();
        (c.sample_period, c.duration) = (ts, duration);
        match refused(&c) {
            ConvergenceError::TooLarge(RunTooLarge { size, budget, estimated_seconds, .. }) => {
                assert!(!budget.admits(&size) && estimated_seconds.is_some_and(|s| s > 0.0), "{size}");
            }
            other => panic!("ts {ts}, duration {duration}: want TooLarge, got {other}"),
        }
    }
    for scale in [1e308, 1e-9, f64::NAN] {
        let mut c = scara_config();
        c.scale = scale;
        assert!(matches!(refused(&c), ConvergenceError::BadSetting { setting: "scale", .. }), "scale {scale}");
    }
    for cutoff in [1e-300, 0.1, 0.0, f64::NAN] {
        let mut c = scara_config();
        c.velocity = symdyn_sim::VelocityMeasurement::FilteredDifference { cutoff };
        let err = refused(&c);
        assert!(matches!(err, ConvergenceError::BadSetting { setting: "velocity.cutoff", .. }), "{cutoff}: {err}");
    }
    // A default run fits the budget.
    let size = scara_config().check(&Scara).expect("the default run");
    assert_eq!(size.samples, 12_001);
    // Wrapped errors: the text once, no source to print again.
    let mut c = scara_config();
    c.gear[0] = 0.0;
    let err = convergence::run(Scara, &c, &mut |_| {}).expect_err("zero gear");
    assert!(std::error::Error::source(&err).is_none(), "{err}");
    let text = err.to_string();
    assert!(text.starts_with("sizing the drives: drive of q1") && text.matches("gear").count() == 1, "{text}");
}

/// A load that is no body, or one the robot cannot carry, is refused; so is a step 2 that cannot run, before
/// step 1 runs.
#[test]
fn bad_payloads_and_bad_second_steps_are_refused_first() {
    let sphere = |mass, com| Payload::sphere(mass, com, 0.05);
    for (load, what) in [
        (sphere(0.0, [0.0; 3]), "mass"),
        (sphere(f64::NAN, [0.0; 3]), "mass"),
        (sphere(1.0, [0.0, f64::INFINITY, 0.0]), "centre of mass"),
        (sphere(1.0, [1000.0, 0.0, 0.0]), "distance of the centre of mass from the last link's frame"),
        (Payload { inertia: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], ..sphere(1.0, [0.0; 3]) }, "inertia"),
        (Payload { inertia: [f64::NAN, 0.1, 0.1, 0.0, 0.0, 0.0], ..sphere(1.0, [0.0; 3]) }, "inertia"),
    ] {
        match load.validate() {
            Err(ConvergenceError::BadPayload { what: got, .. }) => assert_eq!(got, what, "{load:?}"),
            other => panic!("{load:?}: want BadPayload, got {other:?}"),
        }
    }
    assert_eq!(sphere(2.0, [0.0, 0.0, 0.05]).validate(), Ok(()));
    let mut c = scara_config();
    c.duration = 0.2;
    match convergence::run_payload(Scara, &c, &sphere(1e6, [0.0; 3]), &mut |_| {}) {
        Err(ConvergenceError::BadPayload { what: "mass", requirement, .. }) => {
            assert!(requirement.contains("the robot's own mass"), "{requirement}")
        }
        other => panic!("want a mass too large for the robot, got {other:?}"),
    }
    // Step 2 with a bad scale: refused before step 1 runs (no progress reported).
    let gear6 = Puma560.velocity_limits().map(Drive::default_gear);
    let mut arm = ConvergenceConfig::defaults(&Puma5603Dof, 1e-3, [gear6[0], gear6[1], gear6[2]]);
    let mut full = ConvergenceConfig::defaults(&Puma560, 1e-3, gear6);
    (arm.duration, full.duration, full.duration) = (0.2, 0.2, 1e9);
    let mut progressed = false;
    let err = convergence::run_multistep(Puma5603Dof, &arm, Puma560, &full, &[0.0; 3], &mut |_| progressed = true)
        .expect_err("step 2 too large");
    assert!(matches!(err, ConvergenceError::TooLarge(_)) && !progressed, "{err}");
}

/// Every path reports its progress: from 0 to 1, never backwards, for a run, a payload run and both steps of the
/// multistep procedure (whose first step ends about halfway).
#[test]
fn every_path_reports_its_progress_from_zero_to_one() {
    let check = |what: &str, seen: &[f64]| {
        assert!(seen.len() > 10, "{what}: {} reports", seen.len());
        assert_eq!((seen[0], *seen.last().unwrap()), (0.0, 1.0), "{what}");
        assert!(seen.windows(2).all(|w| w[0] <= w[1] && (0.0..=1.0).contains(&w[1])), "{what}: {seen:?}");
    };
    let mut c = scara_config();
    c.duration = 0.2;
    let mut seen = Vec::new();
    convergence::run(Scara, &c, &mut |f| seen.push(f)).expect("runs");
    check("run", &seen);
    let mut seen = Vec::new();
    convergence::run_payload(Scara, &c, &Payload::sphere(2.0, [0.0; 3], 0.05), &mut |f| seen.push(f)).expect("runs");
    check("payload", &seen);
    let gear6 = Puma560.velocity_limits().map(Drive::default_gear);
    let mut arm = ConvergenceConfig::defaults(&Puma5603Dof, 1e-3, [gear6[0], gear6[1], gear6[2]]);
    let mut full = ConvergenceConfig::defaults(&Puma560, 1e-3, gear6);
    (arm.duration, full.duration) = (0.2, 0.2);
    let mut seen = Vec::new();
    convergence::run_multistep(Puma5603Dof, &arm, Puma560, &full, &[0.0; 3], &mut |f| seen.push(f)).expect("runs");
    check("multistep", &seen);
    assert!(seen.contains(&0.5), "step 1 ends halfway: {seen:?}");
}
