//! The paper's convergence tests and better, over the full 60 s runs (about 15 s in the test profile, which
//! optimizes): the SCARA at 5 ms (Table 1) and the 3-DOF PUMA 560 at 1 ms (Table 2) from 5× initial
//! estimates with drives and the encoder count as the only measurement (the default sensing), every base parameter
//! within 5 % (judged by torque where it is 0 or tiny, see `symdyn_sim::convergence`), no saturation, millimetre
//! tracking; within 10 % with a count of position noise; the same with an ideal tachometer; the paper's own law on the paper's kind of
//! motion ending far off, as in its tables; the 6-DOF PUMA by the multistep procedure; and a payload recovered with
//! the robot frozen.

use generated::{Puma560, Puma5603Dof, Scara};
use symdyn_control::RobotModel;
use symdyn_sim::convergence::{
    self, ConvergenceConfig, ConvergenceReport, MotionKind, NoiseLevel, ParameterRow, Payload,
    SIGNIFICANT_TORQUE_SHARE, Sensing,
};
use symdyn_sim::{CoulombFriction, Drive};

const PUMA_GEAR: [f64; 6] = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686];

fn scara() -> ConvergenceConfig<4, 15> {
    ConvergenceConfig::defaults(&Scara, 0.005, Scara.velocity_limits().map(Drive::default_gear))
}

fn puma3() -> ConvergenceConfig<3, 25> {
    ConvergenceConfig::defaults(&Puma5603Dof, 0.001, [PUMA_GEAR[0], PUMA_GEAR[1], PUMA_GEAR[2]])
}

fn print<const N: usize>(label: &str, r: &ConvergenceReport<N>) {
    eprintln!("{label}: {} s simulated, {} saturated samples", r.simulated_seconds, r.saturated_samples);
    eprintln!("  max tracking error {:?}, over the last tenth {:?}", r.max_tracking_error, r.final_tracking_error);
    for p in &r.parameters {
        eprintln!(
            "  {:>6} real {:>12.6} estimated {:>12.6} accuracy {:>9} share {:.4} judged {:.4}",
            p.name,
            p.real,
            p.estimated,
            p.accuracy_percent.map_or("—".to_string(), |a| format!("{a:.2} %")),
            p.torque_share,
            p.judged_error
        );
    }
}

/// Every parameter judged within `bound`, no saturated sample, tracking errors within `tracking` over the run
/// and `settled` over its last tenth.
fn assert_converged<const N: usize>(
    label: &str,
    r: &ConvergenceReport<N>,
    bound: f64,
    tracking: &[f64; N],
    settled: f64,
) {
    print(label, r);
    for p in &r.parameters {
        assert!(
            p.judged_error <= bound,
            "{label} {}: real {}, estimated {}, judged error {:.4} > {bound} (torque share {:.5})",
            p.name,
            p.real,
            p.estimated,
            p.judged_error,
            p.torque_share
        );
    }
    assert_eq!(r.saturated_samples, 0, "{label}: saturation {:?}", r.log.saturation_counts());
    for (j, (&max, &bound)) in r.max_tracking_error.iter().zip(tracking).enumerate() {
        assert!(max <= bound, "{label} q{}: max tracking error {max} > {bound}", j + 1);
        let last = r.final_tracking_error[j];
        assert!(last <= settled, "{label} q{}: tracking error over the last tenth {last} > {settled}", j + 1);
    }
}

/// Table 1: the paper's estimates were off by up to 69 % (P4, P12); here every base parameter ends within 5 %
/// in 60 s (2 % measured).
#[test]
fn scara_table_1_within_five_percent() {
    let r = convergence::run(Scara, &scara(), &mut |_| {}).expect("runs");
    assert_converged("SCARA", &r, 0.05, &[0.01, 0.005, 0.002, 0.01], 2e-4);
}

/// Table 2: the paper's estimates were off by up to 69 % (P7, P10, P17); here every base parameter ends within
/// 5 % in 60 s (1 % measured), Coulomb friction and offsets included (the paper's model had neither).
#[test]
fn puma_3dof_table_2_within_five_percent() {
    let r = convergence::run(Puma5603Dof, &puma3(), &mut |_| {}).expect("runs");
    assert_converged("PUMA 3-DOF", &r, 0.05, &[0.005, 0.005, 0.005], 1e-4);
}

/// The same runs with an ideal tachometer (exact velocity) instead of the encoder alone.
#[test]
fn with_ideal_sensing_within_five_percent() {
    let mut c = scara();
    c.sensing = Sensing::Ideal;
    let r = convergence::run(Scara, &c, &mut |_| {}).expect("runs");
    assert_converged("SCARA, ideal sensing", &r, 0.05, &[0.01, 0.005, 0.002, 0.01], 2e-4);
    let mut c = puma3();
    c.sensing = Sensing::Ideal;
    let r = convergence::run(Puma5603Dof, &c, &mut |_| {}).expect("runs");
    assert_converged("PUMA 3-DOF, ideal sensing", &r, 0.05, &[0.005, 0.005, 0.005], 1e-4);
}

/// White Gaussian noise of one encoder count (each joint's) on the positions before the encoder rounds them,
/// three noise sequences: every base parameter within 10 % judged, no saturated sample.
#[test]
fn with_a_count_of_position_noise_within_ten_percent() {
    for seed in 1..=3 {
        let noisy = |sensing: &mut Sensing| {
            let Sensing::Encoder(e) = sensing else { panic!("the default sensing is the encoder") };
            e.position_noise = NoiseLevel::Counts(1.0);
            e.noise_seed = seed;
        };
        let mut c = scara();
        noisy(&mut c.sensing);
        let r = convergence::run(Scara, &c, &mut |_| {}).expect("runs");
        assert_converged(&format!("SCARA, noise seed {seed}"), &r, 0.10, &[0.01, 0.005, 0.002, 0.01], 2e-4);
        let mut c = puma3();
        noisy(&mut c.sensing);
        let r = convergence::run(Puma5603Dof, &c, &mut |_| {}).expect("runs");
        assert_converged(&format!("PUMA 3-DOF, noise seed {seed}"), &r, 0.10, &[0.005, 0.005, 0.005], 2e-4);
    }
}

/// The prediction from the drives' measured currents instead of the D/A codes, with 50 mA of white noise on
/// them (the runs' RMS currents are 0.4–3.2 A): every base parameter within 10 % judged, no saturated sample.
#[test]
fn with_noisy_measured_currents_within_ten_percent() {
    let measured = |sensing: &mut Sensing| {
        let Sensing::Encoder(e) = sensing else { panic!("the default sensing is the encoder") };
        e.current_noise = Some(0.05);
    };
    let mut c = scara();
    measured(&mut c.sensing);
    let r = convergence::run(Scara, &c, &mut |_| {}).expect("runs");
    assert_converged("SCARA, measured currents ± 50 mA", &r, 0.10, &[0.01, 0.005, 0.002, 0.01], 2e-4);
    let mut c = puma3();
    measured(&mut c.sensing);
    let r = convergence::run(Puma5603Dof, &c, &mut |_| {}).expect("runs");
    assert_converged("PUMA 3-DOF, measured currents ± 50 mA", &r, 0.10, &[0.005, 0.005, 0.005], 2e-4);
}

/// The reproduction: the paper's law (fixed `Γ`, plain PI current loops) on a paper-like cycle of single-joint
/// and joint-group moves with dwells ends, after 300 s, with significant SCARA parameters off by more than 10 %
/// (19 % measured; the paper's Table 1: up to 69 %) — the defaults reach 5 % on the same cycle's kind of plant in
/// a fifth of the time on the exciting motion.
#[test]
fn the_papers_law_on_its_cycle_ends_far_off() {
    let mut c = scara().paper_law();
    c.motion.kind = MotionKind::Cycle;
    c.duration = 300.0;
    let r = convergence::run(Scara, &c, &mut |_| {}).expect("runs");
    print("SCARA, the paper's law on the cycle", &r);
    let worst = r
        .parameters
        .iter()
        .filter(|p| p.torque_share >= SIGNIFICANT_TORQUE_SHARE)
        .filter_map(|p| p.relative_error.map(|e| (p.name, e)))
        .fold(("", 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(worst.1 > 0.10, "the paper's law ends too well: worst significant relative error {worst:?}");
    assert_eq!(r.saturated_samples, 0, "saturation {:?}", r.log.saturation_counts());
}

/// The named parameter's row.
fn row<'a, const N: usize>(r: &'a ConvergenceReport<N>, name: &str) -> &'a ParameterRow {
    r.parameters.iter().find(|p| p.name == name).expect("the parameter")
}

/// `|estimated − real| / |real|` of the named parameter.
fn relative_error<const N: usize>(r: &ConvergenceReport<N>, name: &str) -> f64 {
    row(r, name).relative_error.expect("a nonzero true value")
}

/// The residuals' bias of the named parameter relative to its true value, `|residual| / |real|`.
fn residual_bias<const N: usize>(r: &ConvergenceReport<N>, name: &str) -> f64 {
    let p = row(r, name);
    p.bias.expect("least-squares adaptation").residual.abs() / p.real.abs()
}

/// The configuration with the prediction's drive model off (the torque of the prediction is the command).
fn without_drive_model<const N: usize, const B: usize>(mut c: ConvergenceConfig<N, B>) -> ConvergenceConfig<N, B> {
    c.predict_dac = false;
    c.predict_current_lag = false;
    c
}

/// The parts of the estimate error add up to the error (the information observer follows the fit exactly),
/// and the named parameter's error is its residual part to within `share` of the error (infinite: any).
fn assert_explained<const N: usize>(label: &str, r: &ConvergenceReport<N>, name: &str, share: f64) {
    for p in &r.parameters {
        let b = p.bias.expect("least-squares adaptation");
        let error = p.estimated - p.real;
        // The initial error (4 |real| from 5×), or the error itself where the true value is 0.
        let scale = 4.0 * p.real.abs() + error.abs();
        assert!(
            (b.predicted_error() - error).abs() <= 1e-6 * scale + 1e-15,
            "{label} {}: error {error:e}, predicted {:e}",
            p.name,
            b.predicted_error()
        );
    }
    let p = row(r, name);
    let (error, residual) = (p.estimated - p.real, p.bias.expect("parts").residual);
    assert!(
        share.is_infinite() || (residual - error).abs() <= share * error.abs(),
        "{label} {name}: error {error:e}, of it the residuals' bias {residual:e}"
    );
}

/// With the exact velocity (ideal sensing) every base parameter ends within 5 % of the truth by its plain
/// relative error (the two that are 0, the SCARA's MX4 and MY4, by the judged error), the small ones too: the
/// SCARA's ZZ4 (0.05 % of joint 4's torque) and the PUMA's XYR2 (0.05 % of joint 2's). Without the drive model
/// of the prediction they end far off, and the information along the run names the source: the residuals' bias
/// is their whole error; it goes with an ideal D/A converter on the SCARA (12-bit quantization of a drive sized
/// for 5× estimates), and on the PUMA only without the drives at all (the current loops' lag: ideal converters,
/// exact encoders and exact Coulomb friction leave it).
#[test]
fn ideal_sensing_every_parameter_within_five_percent_of_the_truth() {
    let scara_ideal = || ConvergenceConfig { sensing: Sensing::Ideal, ..scara() };
    let puma3_ideal = || ConvergenceConfig { sensing: Sensing::Ideal, ..puma3() };
    let scara_run = convergence::run(Scara, &scara_ideal(), &mut |_| {}).expect("runs");
    let puma_run = convergence::run(Puma5603Dof, &puma3_ideal(), &mut |_| {}).expect("runs");
    for (label, parameters, saturated) in [
        ("SCARA", &scara_run.parameters, scara_run.saturated_samples),
        ("PUMA 3-DOF", &puma_run.parameters, puma_run.saturated_samples),
    ] {
        assert_eq!(saturated, 0, "{label}");
        for p in parameters {
            match p.relative_error {
                Some(e) => assert!(e <= 0.05, "{label} {}: real {}, estimated {}", p.name, p.real, p.estimated),
                None => assert!(p.judged_error <= 0.05, "{label} {}: judged {}", p.name, p.judged_error),
            }
        }
    }
    print("SCARA, ideal sensing", &scara_run);
    print("PUMA 3-DOF, ideal sensing", &puma_run);
    // The parts add up; what is left of ZZ4's and XYR2's error is no longer the residuals' bias.
    for (label, residual, name) in
        [("SCARA", residual_bias(&scara_run, "ZZ4"), "ZZ4"), ("PUMA", residual_bias(&puma_run, "XYR2"), "XYR2")]
    {
        assert!(residual < 0.005, "{label} {name}: the residuals' bias is still {residual}");
    }
    assert_explained("SCARA", &scara_run, "ZZ4", f64::INFINITY);
    assert_explained("PUMA", &puma_run, "XYR2", f64::INFINITY);

    let plain = convergence::run(Scara, &without_drive_model(scara_ideal()), &mut |_| {}).expect("runs");
    assert!(relative_error(&plain, "ZZ4") > 0.1, "ZZ4 {}", relative_error(&plain, "ZZ4"));
    assert_explained("SCARA without the drive model", &plain, "ZZ4", 0.2);
    let mut ideal_dac = without_drive_model(scara_ideal());
    ideal_dac.dac_bits = Some(31);
    let ideal_dac = convergence::run(Scara, &ideal_dac, &mut |_| {}).expect("runs");
    let residual = residual_bias(&ideal_dac, "ZZ4");
    assert!(residual < 0.01, "SCARA with an ideal D/A converter: ZZ4's residual bias {residual}");

    let plain = convergence::run(Puma5603Dof, &without_drive_model(puma3_ideal()), &mut |_| {}).expect("runs");
    assert!(relative_error(&plain, "XYR2") > 0.05, "XYR2 {}", relative_error(&plain, "XYR2"));
    assert_explained("PUMA without the drive model", &plain, "XYR2", 0.2);
    let mut sensors = without_drive_model(puma3_ideal());
    (sensors.dac_bits, sensors.encoders, sensors.coulomb_friction) = (Some(31), false, CoulombFriction::Exact);
    let sensors = convergence::run(Puma5603Dof, &sensors, &mut |_| {}).expect("runs");
    assert!(relative_error(&sensors, "XYR2") > 0.05, "ideal converters and sensors leave XYR2's bias");
    let mut ideal = without_drive_model(puma3_ideal());
    ideal.ideal_actuators = true;
    let ideal = convergence::run(Puma5603Dof, &ideal, &mut |_| {}).expect("runs");
    assert!(relative_error(&ideal, "XYR2") < 0.01, "ideal actuators: XYR2 {}", relative_error(&ideal, "XYR2"));
}

/// The 6-DOF PUMA (58 base parameters) by the paper's multistep procedure: the arm with the wrist fixed, then
/// the whole robot from the arm's estimates mapped onto its parameters (the wrist's from 5×).
#[test]
fn puma_6dof_by_the_multistep_procedure() {
    let mut arm = puma3();
    arm.duration = 30.0;
    let mut full = ConvergenceConfig::defaults(&Puma560, 0.001, PUMA_GEAR);
    full.duration = 30.0;
    let r = convergence::run_multistep(Puma5603Dof, &arm, Puma560, &full, &[0.0; 3], &mut |_| {}).expect("runs");
    assert!(r.map.residual < 1e-12, "the 3-DOF model is the 6-DOF one with the wrist locked: {}", r.map.residual);
    assert_converged("step 1, the arm", &r.arm, 0.05, &[0.005, 0.005, 0.005], 1e-4);
    // Step 2 starts with the arm's dynamics known: the arm joints track far better than from 5×.
    assert_converged("step 2, the whole robot", &r.full, 0.05, &[5e-4, 5e-4, 5e-4, 0.005, 0.005, 0.005], 1e-4);
}

/// Payload identification: the robot's parameters frozen at their values, a 2 kg load on the last link
/// recovered from the base parameters it changes, all ten of its parameters (the PUMA's last link sees them all).
#[test]
fn payload_recovered_with_the_robot_frozen() {
    let mut c = ConvergenceConfig::defaults(&Puma560, 0.001, PUMA_GEAR);
    c.duration = 30.0;
    let load = Payload { mass: 2.0, com: [0.02, -0.01, 0.08], inertia: [0.004, 0.005, 0.003, 0.0, 0.0, 0.0] };
    let r = convergence::run_payload(Puma560, &c, &load, &mut |_| {}).expect("runs");
    for l in &r.load {
        eprintln!("  load {:>4} real {:>10.6} estimated {:>10.6}", l.name, l.real, l.estimated);
    }
    assert_eq!(r.frozen_drift, 0.0);
    assert_eq!(r.identifiable_combinations, 10);
    assert_eq!(r.run.saturated_samples, 0);
    for &i in &r.tuned {
        let p = &r.run.parameters[i];
        assert!(
            p.judged_error <= 0.05,
            "{}: real {} estimated {} judged {}",
            p.name,
            p.real,
            p.estimated,
            p.judged_error
        );
    }
    let get = |name: &str| r.load.iter().find(|l| l.name == name).expect("a load parameter");
    // The mass within 0.5 %, the first moments within 1 % of m |c|, the inertias within 2 % of the largest.
    let m = get("M6");
    assert!((m.estimated - m.real).abs() <= 0.005 * m.real, "mass {} against {}", m.estimated, m.real);
    let moment = load.mass * load.com.iter().map(|x| x * x).sum::<f64>().sqrt();
    for name in ["MX6", "MY6", "MZ6"] {
        let l = get(name);
        assert!((l.estimated - l.real).abs() <= 0.01 * moment, "{name}: {} against {}", l.estimated, l.real);
    }
    let largest = ["XX6", "YY6", "ZZ6"].iter().map(|n| get(n).real.abs()).fold(0.0, f64::max);
    for name in ["XX6", "XY6", "XZ6", "YY6", "YZ6", "ZZ6"] {
        let l = get(name);
        assert!((l.estimated - l.real).abs() <= 0.02 * largest, "{name}: {} against {}", l.estimated, l.real);
    }
}
