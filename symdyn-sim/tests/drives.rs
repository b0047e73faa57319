//! Drives: the sizing rule's numbers, the drive file (round trip, overrides, errors), the current loop's step
//! response against its design bandwidth, D/A quantization and saturation, the current limit.

mod common;

use common::{Scripted, assert_close};
use generated::Emps;
use symdyn_control::{Phase, Reference, Trajectory};
use symdyn_sim::drive::{SIZING_CURRENT_BANDWIDTH, SIZING_ELECTRICAL_TIME_CONSTANT};
use symdyn_sim::{Actuation, DivergenceLimits, Drive, DriveError, Drives, Integrator, Simulation};

/// Standing still at 0.1 m.
struct Hold;

impl Trajectory<1> for Hold {
    fn duration(&self) -> f64 {
        0.0
    }
    fn reference(&self, _t: f64) -> Reference<1> {
        Reference { q: [0.1], qd: [0.0], qdd: [0.0], phase: Phase::Standstill }
    }
}

/// A carriage so heavy that the motor hardly moves it: the current loop sees (almost) no back-emf.
fn locked_axis(drive: Drive, ts: f64, step: f64) -> Simulation<Emps, 1, 4> {
    Simulation::new(Emps, [1e9, 0.0, 0.0, 0.0], Actuation::Drives(Drives { joints: [drive] }), ts)
        .expect("valid plant")
        .with_integrator(Integrator::Rk4 { step })
        .with_divergence_limits(DivergenceLimits { velocity_factor: 1e3, current_factor: 10.0, position_margin: 1e3 })
}

#[test]
fn sizing_rule_gives_the_documented_constants() {
    for (peak_torque, peak_velocity, gear) in [(30.0, 3.0, 100.0), (2500.0, 0.5, 600.0), (150.0, 3.0, -62.6)] {
        let d = Drive::sized_for(peak_torque, peak_velocity, gear).expect("valid sizing");
        let what = format!("sized_for({peak_torque}, {peak_velocity}, {gear})");
        let m = d.motor;
        assert_eq!(m.back_emf_constant, m.torque_constant, "{what}: c1 = c2");
        assert_close(m.electrical_time_constant(), SIZING_ELECTRICAL_TIME_CONSTANT, 1e-15, &format!("{what}: L/R"));
        assert_close(d.current_loop_bandwidth(), SIZING_CURRENT_BANDWIDTH, 1e-9, &format!("{what}: bandwidth"));
        assert_close(
            d.current_loop.ki / d.current_loop.kp,
            m.resistance / m.inductance,
            1e-9,
            &format!("{what}: zero"),
        );
        let u = d.current_loop.voltage_limit;
        let omega = gear.abs() * peak_velocity;
        // Voltage budget at peak current and peak speed: 90 % of U.
        let budget = m.resistance * d.current_limit + m.back_emf_constant * omega;
        assert_close(budget, 0.9 * u, 1e-9 * u, &format!("{what}: R I + c1 ω"));
        assert_close(d.peak_torque(), 1.5 * peak_torque, 1e-9 * peak_torque, &format!("{what}: peak torque"));
        assert_close(d.dac.full_scale, 1.25 * d.current_limit, 1e-12, &format!("{what}: D/A full scale"));
        let power = peak_torque * peak_velocity;
        let want_u = if power <= 100.0 {
            24.0
        } else if power <= 1000.0 {
            48.0
        } else {
            300.0
        };
        assert_eq!(u, want_u, "{what}: supply voltage");
        assert!(d.position_resolution().expect("an encoder") > 0.0);
    }
    assert_eq!(Drive::default_gear(3.0), 100.0);
}

#[test]
fn sizing_rule_rejects_bad_input() {
    assert_eq!(
        Drive::sized_for(0.0, 1.0, 10.0),
        Err(DriveError::NotPositive { joint: 0, parameter: "sized_for.peak_torque", value: 0.0 })
    );
    assert_eq!(Drive::sized_for(1.0, 1.0, 0.0), Err(DriveError::BadGear { joint: 0, value: 0.0 }));
    let err = Drives::<2>::sized_for([1.0, 1.0], [1.0, f64::NAN], [10.0, 10.0]).expect_err("NaN velocity");
    assert!(matches!(err, DriveError::NotPositive { joint: 1, parameter: "sized_for.peak_velocity", .. }), "{err:?}");
    assert!(err.to_string().contains("q2"), "the message names the joint: {err}");
}

#[test]
fn drive_file_round_trips() {
    let mut drives = Drives::sized_for([30.0, 2500.0], [3.0, 0.5], [100.0, -600.0]).expect("sizable");
    drives.joints[1].encoder = None;
    drives.joints[1].sensor_time_constant = Some(2e-4);
    let text = drives.to_toml_string();
    let back = Drives::<2>::from_toml_str(&text, "drives.toml").expect("its own output parses");
    assert_eq!(back, drives, "round trip of\n{text}");
}

#[test]
fn drive_file_sizing_with_overrides() {
    let text = r#"
[[joint]]
gear = 100.0
sized_for = { peak_torque = 30.0, peak_velocity = 3.0 }
dac = { bits = 16, full_scale = 12.0 }
encoder = "exact"

[[joint]]
gear = 50.0
motor = { inductance = 1e-3, resistance = 1.0, back_emf_constant = 0.1, torque_constant = 0.1 }
current_loop = { kp = 6.0, ki = 6000.0, voltage_limit = 48.0 }
dac = { bits = 12, full_scale = 10.0 }
current_limit = 8.0
"#;
    let d = Drives::<2>::from_toml_str(text, "drives.toml").expect("valid file");
    let sized = Drive::sized_for(30.0, 3.0, 100.0).expect("sizable");
    assert_eq!(d.joints[0].motor, sized.motor, "the rule's motor");
    assert_eq!(d.joints[0].dac.bits, 16, "the override");
    assert_eq!(d.joints[0].encoder, None, "\"exact\" sensor");
    assert_eq!(d.joints[1].current_limit, 8.0);
    assert_eq!(d.joints[1].encoder, None, "no encoder table and no rule: exact sensor");
}

#[test]
fn drive_file_errors_name_the_joint_and_field() {
    let full = |resistance: f64| {
        format!(
            "[[joint]]\ngear = 50.0\nmotor = {{ inductance = 1e-3, resistance = {resistance}, back_emf_constant = 0.1, \
             torque_constant = 0.1 }}\ncurrent_loop = {{ kp = 6.0, ki = 6000.0, voltage_limit = 48.0 }}\n\
             dac = {{ bits = 12, full_scale = 10.0 }}\ncurrent_limit = 8.0\n"
        )
    };
    let two = format!("{}{}", full(1.0), full(-1.0));
    assert_eq!(
        Drives::<2>::from_toml_str(&two, "d.toml"),
        Err(DriveError::NotPositive { joint: 1, parameter: "motor.resistance", value: -1.0 })
    );
    assert_eq!(
        Drives::<2>::from_toml_str(&full(1.0), "d.toml"),
        Err(DriveError::JointCount { file: "d.toml".into(), got: 1, want: 2 })
    );
    let missing = "[[joint]]\ngear = 50.0\n";
    assert_eq!(
        Drives::<1>::from_toml_str(missing, "d.toml"),
        Err(DriveError::Missing { file: "d.toml".into(), joint: 0, field: "motor" })
    );
    let word = format!("{}encoder = \"perfect\"\n", full(1.0));
    assert!(matches!(Drives::<1>::from_toml_str(&word, "d.toml"), Err(DriveError::BadEncoderWord { joint: 0, .. })));
    let unknown = format!("{}resistence = 3.0\n", full(1.0));
    let err = Drives::<1>::from_toml_str(&unknown, "d.toml").expect_err("unknown field");
    assert!(matches!(&err, DriveError::Parse { .. }) && err.to_string().contains("resistence"), "{err}");
}

/// The current loop's step response: first order with the design bandwidth, so the 10–90 % rise time is
/// `ln 9 / ω_c`, and the integrator removes the steady-state error.
#[test]
fn current_loop_step_response_matches_the_design_bandwidth() {
    let drive = Drive::sized_for(100.0, 0.2, 1000.0).expect("sizable");
    let torque = 0.5 * drive.peak_torque();
    let (ts, step) = (10e-6, 1e-6);
    let sim = locked_axis(drive, ts, step);
    let mut c = Scripted { torque: |_k| [torque], calls: Vec::new() };
    let log = sim.run(&mut c, &Hold, 3e-3).expect("runs");
    let target = log.samples[0].current_set_point[0];
    let (want_sp, _, _) = drive.set_point(drive.current_command(torque));
    assert_eq!(target, want_sp, "the set point is the converted command");
    let crossing = |level: f64| {
        let w = log.samples.windows(2).find(|w| w[0].current[0] < level && w[1].current[0] >= level).expect("crossed");
        let (a, b) = (&w[0], &w[1]);
        a.t + (level - a.current[0]) / (b.current[0] - a.current[0]) * ts
    };
    let rise = crossing(0.9 * target) - crossing(0.1 * target);
    let want = 9.0_f64.ln() / drive.current_loop_bandwidth();
    assert!((rise - want).abs() < 0.005 * want, "rise time got {rise:e} s, want {want:e} s (±0.5 %)");
    let last = log.samples.last().expect("samples").current[0];
    assert_close(last, target, 1e-6 * target, "steady-state current");
    assert_eq!(log.saturated_samples(), 0, "a half-scale step stays within the amplifier");
    // A full-scale step saturates the amplifier (P-kick K_P·Δi > U) and rises more slowly.
    let mut c = Scripted { torque: |_k| [drive.peak_torque()], calls: Vec::new() };
    let log = locked_axis(drive, ts, step).run(&mut c, &Hold, 3e-3).expect("runs");
    let counts = log.saturation_counts();
    assert!(counts.amplifier[0] > 0, "amplifier saturated in {} samples", counts.amplifier[0]);
}

/// A torque ramp through the D/A converter's range: every set point is the nearest code (an LSB multiple), and the
/// samples beyond the code range and beyond the current limit are counted exactly.
#[test]
fn dac_quantization_and_saturation_are_counted() {
    let mut drive = Drive::sized_for(100.0, 0.2, 1000.0).expect("sizable");
    drive.dac.bits = 8;
    let lsb = drive.dac.step();
    let full_scale = drive.dac.full_scale;
    let samples = 400;
    let current = move |k: usize| -1.5 * full_scale + 3.0 * full_scale * k as f64 / samples as f64;
    let torque = move |k: usize| [current(k) * drive.torque_per_ampere()];
    let mut c = Scripted { torque, calls: Vec::new() };
    let log = locked_axis(drive, 1e-4, 1e-5).run(&mut c, &Hold, samples as f64 * 1e-4).expect("runs");
    let (mut want_dac, mut want_limit) = (0, 0);
    for (k, s) in log.samples.iter().enumerate() {
        let i_cmd = current(k);
        // Independently: the code range is −128 … 127 LSB.
        let code = (i_cmd / lsb).round().clamp(-128.0, 127.0);
        let converted = code * lsb;
        let want = converted.clamp(-drive.current_limit, drive.current_limit);
        assert_close(s.current_set_point[0], want, 1e-12, &format!("set point at sample {k}"));
        let beyond = (i_cmd / lsb).round() > 127.0 || (i_cmd / lsb).round() < -128.0;
        want_dac += beyond as usize;
        assert_eq!(s.saturation[0].dac, beyond, "D/A flag at sample {k} (command {i_cmd} A)");
        if converted.abs() > drive.current_limit {
            want_limit += 1;
            assert!(s.saturation[0].current, "current-limit flag at sample {k}");
        }
    }
    let counts = log.saturation_counts();
    assert_eq!(counts.dac[0], want_dac, "D/A-saturated samples");
    assert!(want_dac > 100, "the ramp goes well beyond the range ({want_dac} samples)");
    assert!(counts.current[0] >= want_limit, "current-limited samples {} ≥ {want_limit}", counts.current[0]);
    // Distinct set points inside the range are LSB multiples.
    for s in &log.samples {
        let codes = s.current_set_point[0] / lsb;
        if s.current_set_point[0].abs() < drive.current_limit {
            assert_close(codes, codes.round(), 1e-9, "set point in LSB");
        }
    }
}

/// Under a constant torque command the joint accelerates at a constant rate and the back-emf ramps: the plain PI
/// loop's integrator has to follow the ramp, so the current lags its set point by `c₁ ν a / K_I` — torque that the
/// drive does not deliver, in proportion to the acceleration. With back-emf feed-forward the lag is gone.
#[test]
fn back_emf_feedforward_removes_the_current_lag_under_acceleration() {
    let mass = 95.0;
    let drive = Drive::sized_for(200.0, 0.2, 1500.0).expect("sizable");
    let torque = 100.0;
    let a = torque / mass;
    let lag_of = |drive: Drive| {
        let sim = Simulation::new(Emps, [mass, 0.0, 0.0, 0.0], Actuation::Drives(Drives { joints: [drive] }), 1e-3)
            .expect("valid plant");
        let mut c = Scripted { torque: |_k: usize| [torque], calls: Vec::new() };
        let log = sim.run(&mut c, &Hold, 0.1).expect("runs");
        let last = log.samples.last().expect("samples");
        assert_close(last.qd[0], a * last.t, 0.02 * a * last.t, "the carriage accelerates at τ/M");
        last.current_set_point[0] - last.current[0]
    };
    let want = drive.motor.back_emf_constant * drive.gear * a / drive.current_loop.ki;
    let plain = lag_of(drive);
    assert_close(plain, want, 0.05 * want, "plain PI loop: current lag c₁ν a/K_I");
    let compensated = drive.with_back_emf_feedforward();
    assert_eq!(compensated.current_loop.back_emf_feedforward, drive.motor.back_emf_constant * drive.gear);
    let fed = lag_of(compensated);
    assert!(fed.abs() <= 0.01 * want, "with feed-forward: lag {fed}, plain {plain}");
    // The file format keeps the feed-forward, and leaves it out where it is 0.
    let text = Drives { joints: [compensated] }.to_toml_string();
    assert!(text.contains("back_emf_feedforward"), "{text}");
    let back: Drives<1> = Drives::from_toml_str(&text, "drive.toml").expect("reads back");
    assert_eq!(back.joints[0], compensated);
    assert!(!Drives { joints: [drive] }.to_toml_string().contains("back_emf_feedforward"));
}
