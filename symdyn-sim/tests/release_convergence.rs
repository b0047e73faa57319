//! The paper's convergence tests and better (release only; `cargo test --release -p symdyn-sim --test
//! release_convergence`): the SCARA at 5 ms (Table 1) and the 3-DOF PUMA 560 at 1 ms (Table 2) from 5× initial
//! estimates with drives and the encoder count as the only measurement (the default sensing), every base parameter
//! within 5 % (judged by torque where it is 0 or tiny, see `symdyn_sim::convergence`), no saturation, millimetre
//! tracking; within 10 % with a count of position noise; the same with an ideal tachometer; the paper's own law on the paper's kind of
//! motion ending far off, as in its tables; the 6-DOF PUMA by the multistep procedure; and a payload recovered with
//! the robot frozen.

#[cfg(not(debug_assertions))]
mod release {
    use generated::{Puma560, Puma5603Dof, Scara};
    use symdyn_control::RobotModel;
    use symdyn_sim::Drive;
    use symdyn_sim::convergence::{
        self, ConvergenceConfig, ConvergenceReport, MotionKind, NoiseLevel, Payload, SIGNIFICANT_TORQUE_SHARE, Sensing,
    };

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
        for j in 0..N {
            assert!(
                r.max_tracking_error[j] <= tracking[j],
                "{label} q{}: max tracking error {} > {}",
                j + 1,
                r.max_tracking_error[j],
                tracking[j]
            );
            assert!(
                r.final_tracking_error[j] <= settled,
                "{label} q{}: tracking error over the last tenth {} > {settled}",
                j + 1,
                r.final_tracking_error[j]
            );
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
}
