//! The sampled-data loop: controller instants and zero-order hold, measurements (encoder, sensor lag, velocity
//! methods), Coulomb friction handling, divergence as an error, the log's summaries and CSV, progress reports and
//! configuration errors.

mod common;

use common::{PdGravity, Scripted, WithEstimates, ZeroTorque, assert_close, scara_cycle, scara_pd};
use generated::{Emps, Scara};
use symdyn_control::motion::{MotionCycle, Profile};
use symdyn_control::{Phase, Reference, RobotModel, Trajectory};
use symdyn_sim::{
    Actuation, CoulombFriction, DivergenceLimits, Drive, Drives, Integrator, MeasurementNoise, RunBudget, RunSize,
    RunTooLarge, SimError, Simulation, VelocityMeasurement,
};

/// Standing still at `q`.
struct Hold<const N: usize>([f64; N]);

impl<const N: usize> Trajectory<N> for Hold<N> {
    fn duration(&self) -> f64 {
        0.0
    }
    fn reference(&self, _t: f64) -> Reference<N> {
        Reference { q: self.0, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill }
    }
}

const WIDE: DivergenceLimits = DivergenceLimits { velocity_factor: 1e3, current_factor: 10.0, position_margin: 1e3 };

/// A frictionless EMPS carriage: q̈ = τ/M exactly.
fn free_mass() -> (f64, Simulation<Emps, 1, 4>) {
    let mass = 95.0;
    let sim = Simulation::new(Emps, [mass, 0.0, 0.0, 0.0], Actuation::Ideal, 1e-3)
        .expect("valid plant")
        .with_divergence_limits(WIDE);
    (mass, sim)
}

/// The controller runs at exactly t_k = k·T_s and sees the state of that instant; between instants the torque is
/// held: on a free mass the state follows the piecewise parabola of a constant force per interval exactly.
#[test]
fn controller_runs_at_sampling_instants_under_zero_order_hold() {
    let (mass, sim) = free_mass();
    let torque = |k: usize| [10.0 * (0.7 * k as f64).sin()];
    let mut c = Scripted { torque, calls: Vec::new() };
    let log = sim.run(&mut c, &Hold([0.0]), 0.2).expect("runs");
    assert_eq!(log.samples.len(), 201, "instants 0, T_s, …, 0.2 s");
    assert_eq!(c.calls.len(), 201, "one controller call per instant");
    let ts = 1e-3;
    for (k, ((t, m), s)) in c.calls.iter().zip(&log.samples).enumerate() {
        assert_eq!(*t, k as f64 * ts, "call {k} at its instant");
        assert_eq!(s.t, *t, "sample {k} time");
        assert_eq!(m.q, s.q, "the controller saw the state of instant {k}");
        assert_eq!(s.torque, torque(k), "logged command {k}");
    }
    for k in 0..200 {
        let (a, b) = (&log.samples[k], &log.samples[k + 1]);
        let acc = a.torque[0] / mass;
        let want_q = a.q[0] + a.qd[0] * ts + 0.5 * acc * ts * ts;
        let want_v = a.qd[0] + acc * ts;
        assert_close(b.q[0], want_q, 1e-14, &format!("position after interval {k}"));
        assert_close(b.qd[0], want_v, 1e-13, &format!("velocity after interval {k}"));
    }
}

/// Positions reach the controller rounded to encoder counts; the sensor lag delays them by its time constant.
#[test]
fn encoder_quantizes_and_the_sensor_lags() {
    let mut drive = Drive::sized_for(100.0, 0.2, 1000.0).expect("sizable");
    let res = drive.position_resolution().expect("an encoder");
    let v = 0.05;
    // So heavy that the back-emf current of the coasting motor does not slow it measurably.
    let run = |drive: Drive| {
        Simulation::new(Emps, [1e9, 0.0, 0.0, 0.0], Actuation::Drives(Drives { joints: [drive] }), 1e-3)
            .expect("valid plant")
            .with_divergence_limits(WIDE)
            .with_initial_state([0.0], [v])
            .run(&mut ZeroTorque, &Hold([0.0]), 0.05)
            .expect("runs")
    };
    let log = run(drive);
    for s in &log.samples {
        let counts = s.q_measured[0] / res;
        assert_close(counts, counts.round(), 1e-6, &format!("whole counts at t = {}", s.t));
        assert!((s.q_measured[0] - s.q[0]).abs() <= 0.5 * res * (1.0 + 1e-9), "within half a count at {}", s.t);
    }
    // Lag T: for constant velocity v the sensor trails by v·T(1 − e^(−t/T)), and its rate tends to v.
    let lag = 2e-3;
    drive.encoder = None;
    drive.sensor_time_constant = Some(lag);
    let log = run(drive);
    for s in log.samples.iter().skip(1) {
        let want = v * lag * (1.0 - (-s.t / lag).exp());
        // The carriage coasts at v (no force, no friction): the lag alone separates the two.
        assert_close(s.q[0] - s.q_measured[0], want, 1e-9, &format!("sensor lag at t = {}", s.t));
        let want_rate = v * (1.0 - (-s.t / lag).exp());
        assert_close(s.qd_measured[0], want_rate, 1e-7, &format!("sensor rate at t = {}", s.t));
    }
}

#[test]
fn velocity_measurement_methods() {
    let (mass, sim) = free_mass();
    let torque = |_k: usize| [9.5];
    let difference =
        sim.clone().with_velocity_measurement(VelocityMeasurement::FilteredDifference { cutoff: f64::INFINITY });
    let mut c = Scripted { torque, calls: Vec::new() };
    let log = difference.run(&mut c, &Hold([0.0]), 0.05).expect("runs");
    for k in 1..log.samples.len() {
        let want = (log.samples[k].q[0] - log.samples[k - 1].q[0]) / 1e-3;
        assert_close(log.samples[k].qd_measured[0], want, 1e-12, &format!("difference at sample {k}"));
    }
    // The low-pass lags the difference: on a constant acceleration a, the filtered value trails by a·τ_f.
    let cutoff = 20.0;
    let filtered = sim.clone().with_velocity_measurement(VelocityMeasurement::FilteredDifference { cutoff });
    let mut c = Scripted { torque, calls: Vec::new() };
    let log = filtered.run(&mut c, &Hold([0.0]), 0.5).expect("runs");
    let last = log.samples.last().expect("samples");
    let a = 9.5 / mass;
    let ts = 1e-3;
    let alpha = (-2.0 * std::f64::consts::PI * cutoff * ts).exp();
    // Steady state of v_k = α v_{k−1} + (1−α)·a·(k − ½)T_s: v_k = a(k − ½)T_s − a T_s α/(1−α).
    let want = a * (last.t - 0.5 * ts) - a * ts * alpha / (1.0 - alpha);
    assert_close(last.qd_measured[0], want, 1e-9, "filtered difference lag");
    let tacho = sim.with_velocity_measurement(VelocityMeasurement::Tachometer { resolution: 1e-3 });
    let mut c = Scripted { torque, calls: Vec::new() };
    let log = tacho.run(&mut c, &Hold([0.0]), 0.05).expect("runs");
    for s in &log.samples {
        assert_close(s.qd_measured[0], (s.qd[0] / 1e-3).round() * 1e-3, 1e-15, "tachometer quantization");
    }
}

/// A coasting carriage decelerates by (F_C + F_O)/M under Coulomb friction, with the smoothed and the exact sign.
#[test]
fn coulomb_friction_decelerates_a_coasting_axis() {
    let beta = [95.0, 0.0, 20.0, -3.0];
    for coulomb in [CoulombFriction::default(), CoulombFriction::Exact] {
        let sim = Simulation::new(Emps, beta, Actuation::Ideal, 1e-3)
            .expect("valid plant")
            .with_coulomb_friction(coulomb)
            .with_initial_state([0.0], [0.1])
            .with_divergence_limits(WIDE);
        let log = sim.run(&mut ZeroTorque, &Hold([0.0]), 0.2).expect("runs");
        let t = log.samples[200].t;
        let want = 0.1 - (20.0 - 3.0) / 95.0 * t;
        // tanh(q̇/v_s) = 1 − 2e⁻²⁰⁰ for q̇ ≥ 0.06 m/s: the smoothed friction is the exact one here.
        assert_close(log.samples[200].qd[0], want, 1e-12, &format!("{coulomb:?}: velocity at {t} s"));
    }
}

/// Absurd gains make the loop diverge: the run stops with `Diverged` naming a finite time and joint, never a NaN
/// in a result.
#[test]
fn a_diverging_loop_is_an_error() {
    let beta = Scara.nominal_base_parameters();
    let cycle = scara_cycle(1);
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant");
    let mut absurd = PdGravity { model: Scara, beta, kp: [1e9; 4], kd: [1e7; 4] };
    match sim.run(&mut absurd, &cycle, 2.0) {
        Err(SimError::Diverged { t, joint, signal, value, .. }) => {
            assert!(t > 0.0 && t < 2.0, "diverged at t = {t}");
            assert!(joint < 4 && !signal.is_empty(), "joint {joint}, signal {signal}, value {value}");
        }
        other => panic!("want Diverged, got {other:?}"),
    }
    // With drives the D/A converter bounds the command; positive feedback still runs away.
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    let drives = Drives::sized_for_motion(&Scara, &beta, &cycle, 0.01, gear).expect("sizable");
    let sim = Simulation::new(Scara, beta, Actuation::Drives(drives), 5e-3).expect("valid plant");
    let mut unstable = PdGravity { model: Scara, beta, kp: [-500.0; 4], kd: [0.0; 4] };
    let err = sim.run(&mut unstable, &cycle, 10.0).expect_err("diverges");
    assert!(matches!(err, SimError::Diverged { signal: "position" | "velocity", .. }), "{err}");
    // A non-finite command is caught at the instant it is issued.
    let mut nan = Scripted { torque: |k: usize| if k == 3 { [f64::NAN; 4] } else { [0.0; 4] }, calls: Vec::new() };
    let err = sim.run(&mut nan, &cycle, 1.0).expect_err("NaN command");
    assert!(
        matches!(err, SimError::Diverged { t: 0.015, joint: 0, signal: "torque command", value, bound: None } if value.is_nan()),
        "{err:?}"
    );
}

#[test]
fn log_csv_has_named_columns_and_one_row_per_sample() {
    let beta = Scara.nominal_base_parameters();
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant");
    let mut c = WithEstimates { inner: scara_pd(beta), estimates: vec![0.0, 1.0, 2.0] };
    let log = sim.run(&mut c, &scara_cycle(1), 0.1).expect("runs");
    assert_eq!(log.samples.len(), 21);
    assert_eq!(log.estimate_count(), 3);
    assert_eq!(log.estimates(4), &[0.02, 1.0, 2.0], "estimates of sample 4 (t = 0.02 s)");
    let mut out = Vec::new();
    log.write_csv(&mut out).expect("writes");
    let text = String::from_utf8(out).expect("utf-8");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 22, "header + 21 rows");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(&header[..4], &["t", "phase", "qref1", "qref2"]);
    for name in ["q1", "qd1", "qmeas4", "tau3", "iset1", "i2", "u4", "sat_dac1", "sat_amp2", "sat_cur4", "est3"] {
        assert!(header.contains(&name), "column {name} in {header:?}");
    }
    assert_eq!(header.len(), 2 + 14 * 4 + 3);
    for line in &lines[1..] {
        assert_eq!(line.split(',').count(), header.len(), "row width: {line}");
    }
    let q1 = header.iter().position(|h| *h == "q1").expect("q1");
    let row5: Vec<&str> = lines[6].split(',').collect();
    assert_eq!(row5[q1].parse::<f64>().expect("a number"), log.samples[5].q[0], "q1 of sample 5");
    assert_eq!(row5[1], "acceleration", "the phase name");
}

#[test]
fn summaries_count_saturation_and_tracking_error() {
    let beta = Scara.nominal_base_parameters();
    let cycle = scara_cycle(1);
    // Drives sized for a tenth of the needed torque saturate.
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    let full = Drives::sized_for_motion(&Scara, &beta, &cycle, 0.01, gear).expect("sizable");
    let peak: [f64; 4] = std::array::from_fn(|j| full.joints[j].peak_torque() / 1.5 / 10.0);
    let weak = Drives::sized_for(peak, Scara.velocity_limits(), gear).expect("sizable");
    let sim = Simulation::new(Scara, beta, Actuation::Drives(weak), 5e-3).expect("valid plant");
    let log = sim.run(&mut scara_pd(beta), &cycle, 3.0).expect("bounded");
    let counts = log.saturation_counts();
    let any = log.saturated_samples();
    let per_kind_max = (0..4).map(|j| counts.dac[j].max(counts.amplifier[j]).max(counts.current[j])).max().unwrap_or(0);
    assert!(any > 0, "saturated samples: {any}");
    assert!(any >= per_kind_max && any <= log.samples.len(), "{any} vs per-kind {counts:?}");
    let by_hand = log.samples.iter().filter(|s| s.saturation.iter().any(|f| f.dac || f.amplifier || f.current)).count();
    assert_eq!(any, by_hand);
    let err = log.max_tracking_error();
    for (j, got) in err.iter().enumerate() {
        let want = log.samples.iter().map(|s| (s.q_ref[j] - s.q[j]).abs()).fold(0.0, f64::max);
        assert_eq!(*got, want, "max tracking error of q{}", j + 1);
    }
    assert_eq!(log.simulated_seconds(), 3.0);
    // Properly sized drives do not saturate on the same motion.
    let sim = Simulation::new(Scara, beta, Actuation::Drives(full), 5e-3).expect("valid plant");
    let log = sim.run(&mut scara_pd(beta), &cycle, 3.0).expect("runs");
    assert_eq!(log.saturated_samples(), 0, "counts {:?}", log.saturation_counts());
    assert!(log.max_tracking_error().iter().all(|e| *e < 0.1), "tracking {:?}", log.max_tracking_error());
}

#[test]
fn progress_reports_run_from_zero_to_one() {
    let beta = Scara.nominal_base_parameters();
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant");
    let mut seen = Vec::new();
    sim.run_with_progress(&mut scara_pd(beta), &scara_cycle(1), 2.0, &mut |f| seen.push(f)).expect("runs");
    assert_eq!(seen.first(), Some(&0.0));
    assert_eq!(seen.last(), Some(&1.0));
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "nondecreasing: {seen:?}");
    assert!(seen.len() > 50, "reports along the way: {}", seen.len());
}

/// The plant keeps its own parameters: a controller holding wrong ones changes the motion, not the plant. Holding
/// still, PD + gravity with exact parameters has no offset; with 5× the parameters the gravity compensation of joint
/// 3 is off by 4·MR3·g, and the PD stiffness balances it at an offset of 4·MR3·g/K_P.
#[test]
fn true_parameters_stay_apart_from_the_controller() {
    let beta = Scara.nominal_base_parameters();
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant");
    let home = Hold([0.2, -0.3, 0.1, 0.5]);
    let exact = sim.run(&mut scara_pd(beta), &home, 3.0).expect("runs");
    let mut wrong_controller = scara_pd(beta.map(|b| 5.0 * b));
    let kp3 = wrong_controller.kp[2];
    let wrong = sim.run(&mut wrong_controller, &home, 3.0).expect("runs");
    assert_eq!(sim.true_parameters(), &beta, "unchanged by the runs");
    let again = sim.run(&mut scara_pd(beta), &home, 3.0).expect("runs");
    assert_eq!(exact, again, "runs are deterministic");
    let offset = |log: &symdyn_sim::Log<4>| {
        let s = log.samples.last().expect("samples");
        s.q[2] - s.q_ref[2]
    };
    assert!(offset(&exact).abs() < 1e-9, "exact parameters: offset {}", offset(&exact));
    let want = 4.0 * beta[4] * 9.81 / kp3;
    assert_close(offset(&wrong), want, 1e-6 * want, "offset with 5× the parameters");
}

#[test]
fn bad_configurations_are_errors() {
    let beta = Scara.nominal_base_parameters();
    assert_eq!(
        Simulation::new(Scara, beta, Actuation::Ideal, 0.0).err(),
        Some(SimError::BadSamplePeriod { value: 0.0 })
    );
    let mut bad = beta;
    bad[4] = f64::INFINITY;
    assert_eq!(
        Simulation::new(Scara, bad, Actuation::Ideal, 5e-3).err(),
        Some(SimError::BadParameter { index: 4, name: "MR3", value: f64::INFINITY })
    );
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3)
        .expect("valid plant")
        .with_integrator(Integrator::Rk4 { step: 0.3e-3 });
    assert_eq!(
        sim.run(&mut ZeroTorque, &Hold([0.0, 0.0, 0.1, 0.0]), 1.0).err(),
        Some(SimError::StepNotDivisor { sample_period: 5e-3, step: 0.3e-3 })
    );
    let mut drives = Drives::sized_for([1.0; 4], [1.0; 4], [10.0; 4]).expect("sizable");
    drives.joints[2].motor.inductance = -1.0;
    let err = Simulation::new(Scara, beta, Actuation::Drives(drives), 5e-3).expect_err("invalid drive");
    assert!(err.to_string().contains("q3") && err.to_string().contains("inductance"), "{err}");
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant");
    assert!(matches!(sim.run(&mut ZeroTorque, &Hold([0.0; 4]), -1.0), Err(SimError::BadDuration { .. })));
    let sim = sim.with_initial_state([0.0, f64::NAN, 0.0, 0.0], [0.0; 4]);
    assert!(matches!(
        sim.run(&mut ZeroTorque, &Hold([0.0; 4]), 1.0),
        Err(SimError::BadInitialState { joint: 1, signal: "position", .. })
    ));
}

/// The crate's front-page example: with drives sized for the motion and exact gravity compensation the SCARA
/// tracks a short cycle within 0.02 rad / 2 cm and nothing saturates.
#[test]
fn front_page_example() {
    let beta = Scara.nominal_base_parameters();
    let home = [0.0, 0.0, 0.1, 0.0];
    let ramp = Profile::Trapezoidal { ramp_fraction: 0.25 };
    let cycle = MotionCycle::builder(home)
        .move_joints(&[(0, 0.8), (1, -0.6)], 1.0, ramp)
        .dwell(0.2)
        .move_to(home, 1.0, ramp)
        .build(1)
        .expect("valid cycle");
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    let drives = Drives::sized_for_motion(&Scara, &beta, &cycle, 0.01, gear).expect("sizable");
    let sim = Simulation::new(Scara, beta, Actuation::Drives(drives), 5e-3).expect("valid plant");
    let mut controller =
        PdGravity { model: Scara, beta, kp: [2500.0, 1500.0, 2e5, 400.0], kd: [150.0, 60.0, 1e4, 20.0] };
    let log = sim.run(&mut controller, &cycle, 2.2).expect("runs");
    assert_eq!(log.samples.len(), 441);
    assert!(log.max_tracking_error().iter().all(|e| *e < 0.02), "{:?}", log.max_tracking_error());
    let peaks = drives.joints.map(|d| d.peak_torque());
    assert_eq!(log.saturated_samples(), 0, "saturation {:?}, drive peak torques {peaks:?}", log.saturation_counts());
}

/// A run too large for its log or its time is refused before the first sample: a nanosecond period over a second
/// would need about 500 GB of log, a tiny period overflowed the sample count; a budget can be set.
#[test]
fn a_run_beyond_the_budget_is_refused_before_it_starts() {
    let beta = Scara.nominal_base_parameters();
    let hold = Hold([0.0, 0.0, 0.1, 0.0]);
    for (ts, duration) in [(1e-9, 1.0), (1e-300, 0.2), (5e-3, 1e9)] {
        let sim = Simulation::new(Scara, beta, Actuation::Ideal, ts).expect("valid plant");
        let started = std::time::Instant::now();
        match sim.run(&mut ZeroTorque, &hold, duration) {
            Err(SimError::TooLarge(RunTooLarge { size, budget, .. })) => {
                assert!(!budget.admits(&size), "{size}");
                assert_eq!(size, sim.run_size(duration, 0));
            }
            other => panic!("ts {ts}, duration {duration}: want TooLarge, got {other:?}"),
        }
        assert!(started.elapsed().as_secs_f64() < 1.0, "refused at once");
    }
    let err = Simulation::new(Scara, beta, Actuation::Ideal, 1e-9).unwrap().run(&mut ZeroTorque, &hold, 1.0);
    let text = err.expect_err("too large").to_string();
    assert!(text.contains("1000000001 samples") && text.contains("GB of log") && text.contains("limit"), "{text}");
    // The size of a run: samples at 0, T_s, …, and the fixed steps between them.
    let size = RunSize::of::<4>(5e-3, 1.0, 20, 15);
    assert_eq!((size.samples, size.integration_steps), (201, 4000));
    assert_eq!(size.log_bytes, 201 * (std::mem::size_of::<symdyn_sim::Sample<4>>() as u64 + 15 * 8));
    // A smaller budget refuses a run the default admits.
    let small = RunBudget { max_log_bytes: 1000, ..RunBudget::default() };
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).unwrap().with_budget(small);
    assert!(matches!(sim.run(&mut ZeroTorque, &hold, 1.0), Err(SimError::TooLarge(_))));
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).unwrap();
    assert_eq!(sim.run(&mut ZeroTorque, &hold, 0.1).expect("within the budget").samples.len(), 21);
}

/// A divergence names the time, the joint, the signal and the bounds it left, once.
#[test]
fn a_divergence_names_the_bounds_it_left() {
    let beta = Scara.nominal_base_parameters();
    let cycle = scara_cycle(1);
    let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant");
    let mut absurd = PdGravity { model: Scara, beta, kp: [1e9; 4], kd: [1e7; 4] };
    let err = sim.run(&mut absurd, &cycle, 2.0).expect_err("diverges");
    let SimError::Diverged { bound, value, .. } = &err else { panic!("want Diverged, got {err:?}") };
    if let Some([lo, hi]) = bound {
        assert!(*value < *lo || *value > *hi, "{err}");
        assert!(err.to_string().contains("outside the divergence bounds"), "{err}");
    }
    assert!(err.to_string().starts_with("the simulation diverged at t = "), "{err}");
    assert!(std::error::Error::source(&err).is_none(), "a divergence has no source to repeat");
}

/// With a current measurement the controller sees each drive's motor current at the instant (the log's), with the
/// noise asked for; without one, or with ideal actuators, it sees none.
#[test]
fn the_drives_report_their_currents_when_asked() {
    let drive = Drive::sized_for(100.0, 0.2, 1000.0).expect("sizable");
    let drives = Actuation::Drives(Drives { joints: [drive] });
    let sim = Simulation::new(Emps, Emps.nominal_base_parameters(), drives, 1e-3).expect("valid plant");
    let torque = |k: usize| [40.0 * (0.05 * k as f64).sin()];
    let run = |sim: Simulation<Emps, 1, 4>| {
        let mut c = Scripted { torque, calls: Vec::new() };
        let log = sim.run(&mut c, &Hold([0.0]), 0.3).expect("runs");
        (c.calls, log)
    };
    let (calls, _) = run(sim.clone());
    assert!(calls.iter().all(|(_, m)| m.current.is_none()), "no current measurement unless asked");
    let exact = MeasurementNoise { deviation: [0.0], seed: 3 };
    let (calls, log) = run(sim.clone().with_current_measurement(Some(exact)));
    for ((_, m), s) in calls.iter().zip(&log.samples) {
        assert_eq!(m.current, Some(s.current), "at {} s", s.t);
    }
    assert!(log.samples.iter().any(|s| s.current[0].abs() > 0.1), "the drive carried current");
    let sigma = 0.02;
    let (calls, log) =
        run(sim.clone().with_current_measurement(Some(MeasurementNoise { deviation: [sigma], seed: 3 })));
    let errors: Vec<f64> =
        calls.iter().zip(&log.samples).map(|((_, m), s)| m.current.expect("measured")[0] - s.current[0]).collect();
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    assert!((rms / sigma - 1.0).abs() < 0.15, "noise rms {rms} for σ = {sigma} over {} samples", errors.len());
    let ideal = Simulation::new(Emps, Emps.nominal_base_parameters(), Actuation::Ideal, 1e-3).expect("valid plant");
    let (calls, _) = run(ideal.with_current_measurement(Some(exact)));
    assert!(calls.iter().all(|(_, m)| m.current.is_none()), "no drives, no current");
    let bad = sim.with_current_measurement(Some(MeasurementNoise { deviation: [f64::NAN], seed: 3 }));
    let mut c = Scripted { torque, calls: Vec::new() };
    let err = bad.run(&mut c, &Hold([0.0]), 0.1).expect_err("NaN noise");
    assert!(matches!(err, SimError::BadSetting { setting: "current noise", .. }), "{err}");
}
