//! The motion types: segments' boundary values and continuity at joins, derivatives consistent with positions,
//! phase labels, limit errors, Fourier series (exact against grid extremes, within limits, at rest at the ends),
//! sampling and CSV export.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

use symdyn_control::motion::{
    self, FourierJoint, FourierTrajectory, JointLimits, Limit, MotionCycle, Phase, Profile, Segment, Trajectory,
    TrajectoryError,
};

const RAMP: Profile = Profile::Trapezoidal { ramp_fraction: 0.25 };

fn limits2() -> JointLimits<2> {
    JointLimits { position: [[-2.0, 2.0], [-1.0, 1.5]], velocity: [2.0, 3.0], acceleration: [10.0, 20.0] }
}

/// Central differences of q and q̇ agree with q̇ and q̈ (away from the trapezoid's acceleration jumps).
fn check_derivatives<const N: usize>(t: &impl Trajectory<N>, times: &[f64], tol: f64, what: &str) {
    let h = 1e-6;
    for &tk in times {
        let (a, b, r) = (t.reference(tk - h), t.reference(tk + h), t.reference(tk));
        for j in 0..N {
            let qd = (b.q[j] - a.q[j]) / (2.0 * h);
            let qdd = (b.qd[j] - a.qd[j]) / (2.0 * h);
            assert_close(qd, r.qd[j], tol, &format!("{what}: q̇{} at t = {tk}", j + 1));
            assert_close(qdd, r.qdd[j], tol * 10.0, &format!("{what}: q̈{} at t = {tk}", j + 1));
        }
    }
}

#[test]
fn segments_start_and_end_at_rest_on_their_poses() {
    for profile in [Profile::Quintic, RAMP, Profile::Trapezoidal { ramp_fraction: 0.5 }] {
        let s = Segment::new([0.1, -0.2], [1.1, 0.3], 2.0, profile).expect("valid");
        let (a, b) = (s.evaluate(0.0), s.evaluate(2.0));
        assert_eq!(a.q, [0.1, -0.2], "{profile:?} start");
        assert_eq!(b.q, [1.1, 0.3], "{profile:?} end");
        for j in 0..2 {
            assert_close(a.qd[j], 0.0, 1e-15, "start velocity");
            assert_close(b.qd[j], 0.0, 1e-15, "end velocity");
        }
        // Peak velocity / acceleration as documented, against a dense scan.
        let (pv, pa) = (s.peak_velocity(), s.peak_acceleration());
        for j in 0..2 {
            let (mut v, mut a) = (0.0_f64, 0.0_f64);
            for k in 0..=20000 {
                let r = s.evaluate(2.0 * k as f64 / 20000.0);
                v = v.max(r.qd[j].abs());
                a = a.max(r.qdd[j].abs());
            }
            assert_close(v, pv[j], 1e-6 * pv[j], &format!("{profile:?} peak velocity q{}", j + 1));
            assert_close(a, pa[j], 1e-3 * pa[j], &format!("{profile:?} peak acceleration q{}", j + 1));
        }
        check_derivatives(&s, &[0.3, 0.77, 1.01, 1.6], 1e-5, &format!("{profile:?}"));
    }
}

#[test]
fn cycles_are_continuous_at_segment_joins() {
    let cycle = scara_cycle(2);
    let eps = 1e-9;
    let mut joins: Vec<f64> = cycle.segment_starts().to_vec();
    joins.push(cycle.cycle_duration());
    for &t in &joins[1..] {
        let (a, b) = (cycle.reference(t - eps), cycle.reference(t + eps));
        for j in 0..4 {
            assert_close(a.q[j], b.q[j], 1e-8, &format!("q{} at join {t}", j + 1));
            assert_close(a.qd[j], b.qd[j], 1e-6, &format!("q̇{} at join {t}", j + 1));
        }
    }
    // Quintic joins: the acceleration is continuous too (rest to rest with zero acceleration at both ends).
    let quintic = MotionCycle::builder([0.0, 0.0])
        .move_to([1.0, 0.5], 1.0, Profile::Quintic)
        .move_to([-0.5, 1.0], 1.5, Profile::Quintic)
        .move_to([0.0, 0.0], 1.0, Profile::Quintic)
        .build(2)
        .expect("valid");
    for t in [1.0, 2.5, 3.5, 4.5, 6.0] {
        let (a, b) = (quintic.reference(t - eps), quintic.reference(t + eps));
        for j in 0..2 {
            assert_close(a.q[j], b.q[j], 1e-8, &format!("quintic q{} at {t}", j + 1));
            assert_close(a.qd[j], b.qd[j], 1e-7, &format!("quintic q̇{} at {t}", j + 1));
            assert_close(a.qdd[j], b.qdd[j], 1e-6, &format!("quintic q̈{} at {t}", j + 1));
        }
    }
    check_derivatives(&quintic, &[0.4, 1.7, 3.1, 5.2], 1e-5, "quintic cycle");
    // The second round repeats the first.
    for t in [0.3, 1.9, 3.2] {
        let (a, b) = (quintic.reference(t), quintic.reference(t + 3.5));
        for j in 0..2 {
            assert_close(b.q[j], a.q[j], 1e-12, &format!("round 2 at {t}"));
        }
    }
    // After the end the final pose is held.
    let end = quintic.reference(100.0);
    assert_eq!((end.q, end.qd, end.phase), ([0.0, 0.0], [0.0, 0.0], Phase::Standstill));
}

#[test]
fn phases_label_ramps_cruise_and_dwells() {
    let cycle = MotionCycle::builder([0.0, 0.0])
        .move_joints(&[(1, 1.0)], 2.0, RAMP) // ramps 0–0.5 and 1.5–2, cruise between
        .dwell(1.0)
        .move_to([0.0, 0.0], 1.0, Profile::Quintic)
        .build(1)
        .expect("valid");
    let phase = |t: f64| cycle.reference(t).phase;
    assert_eq!(phase(0.0), Phase::Acceleration);
    assert_eq!(phase(0.49), Phase::Acceleration);
    assert_eq!(phase(0.5), Phase::ConstantVelocity);
    assert_eq!(phase(1.49), Phase::ConstantVelocity);
    assert_eq!(phase(1.5), Phase::Acceleration);
    assert_eq!(phase(2.5), Phase::Standstill);
    // Quintic: cruise where the speed is ≥ 95 % of its peak, i.e. |τ − ½| ≤ √(¼ − √(0.95·1.875/30)).
    let half_width = (0.25 - (0.95_f64 * 1.875 / 30.0).sqrt()).sqrt();
    assert_eq!(phase(3.5), Phase::ConstantVelocity);
    assert_eq!(phase(3.5 + 0.99 * half_width), Phase::ConstantVelocity);
    assert_eq!(phase(3.5 + 1.01 * half_width), Phase::Acceleration);
    assert_eq!(phase(3.05), Phase::Acceleration);
    // In the cruise the acceleration is zero and the speed constant.
    let r = cycle.reference(1.0);
    assert_eq!(r.qdd, [0.0, 0.0]);
    assert_close(r.qd[1], 1.0 / 1.5, 1e-12, "cruise speed Δ/(T − t_ramp)");
}

#[test]
fn cycle_limit_errors_name_joint_segment_and_limit() {
    let limits = limits2();
    // Segment 2 moves q2 by 1 in 0.4 s with a quintic: peak speed 1.875/0.4 = 4.69 > 3.
    let err = MotionCycle::builder([0.0, 0.0])
        .limits(limits)
        .move_joints(&[(0, 1.0)], 1.0, RAMP)
        .move_joints(&[(1, 1.0)], 0.4, Profile::Quintic)
        .build(1)
        .expect_err("too fast");
    assert_eq!(
        err,
        TrajectoryError::OutOfLimits {
            joint: 1,
            limit: Limit::Velocity,
            value: 1.875 / 0.4,
            bound: 3.0,
            segment: Some(1)
        }
    );
    assert!(err.to_string().contains("q2") && err.to_string().contains("segment 2"), "{err}");
    let err = MotionCycle::builder([0.0, 0.0]).limits(limits).move_to([2.5, 0.0], 5.0, RAMP).build(1).expect_err("far");
    assert!(matches!(err, TrajectoryError::OutOfLimits { joint: 0, limit: Limit::Position, bound: 2.0, .. }), "{err}");
    // The minimum duration is exactly at the limits.
    for profile in [Profile::Quintic, RAMP] {
        let (a, b) = ([0.0, 0.0], [1.5, -0.8]);
        let t = Segment::minimum_duration(&a, &b, profile, &limits);
        MotionCycle::builder(a).limits(limits).move_to(b, t, profile).build(1).expect("at the limit");
        let err = MotionCycle::builder(a).limits(limits).move_to(b, 0.99 * t, profile).build(1).expect_err("faster");
        assert!(matches!(err, TrajectoryError::OutOfLimits { segment: Some(0), .. }), "{profile:?}: {err}");
    }
    let err = MotionCycle::builder([0.0, 0.0]).move_to([1.0, 0.0], 1.0, RAMP).build(2).expect_err("open");
    assert_eq!(err, TrajectoryError::NotClosed { joint: 0, start: 0.0, end: 1.0 });
    let err = MotionCycle::builder([0.0, 0.0]).move_joints(&[(2, 1.0)], 1.0, RAMP).build(1).expect_err("no joint 3");
    assert_eq!(err, TrajectoryError::BadJoint { segment: 0, joint: 2, joints: 2 });
    let err = MotionCycle::builder([0.0, 0.0]).dwell(1.0).move_to([1.0, 0.0], -1.0, RAMP).build(1).expect_err("dur");
    assert_eq!(err, TrajectoryError::BadDuration { segment: 1, value: -1.0 });
    let bad_ramp = Profile::Trapezoidal { ramp_fraction: 0.6 };
    let err = MotionCycle::builder([0.0, 0.0]).move_to([1.0, 0.0], 1.0, bad_ramp).build(1).expect_err("ramp");
    assert_eq!(err, TrajectoryError::BadRampFraction { segment: 0, value: 0.6 });
    assert_eq!(MotionCycle::<2>::builder([0.0, 0.0]).build(1).expect_err("empty"), TrajectoryError::Empty);
}

fn series() -> [FourierJoint; 2] {
    [
        FourierJoint { offset: 0.2, sine: vec![0.5, -0.2, 0.1], cosine: vec![0.3, 0.1, -0.05] },
        FourierJoint { offset: -0.1, sine: vec![-0.4, 0.3, 0.0], cosine: vec![0.2, -0.25, 0.15] },
    ]
}

#[test]
fn fourier_series_derivatives_periodicity_and_extremes() {
    let t = FourierTrajectory::new(0.25, series(), 2.0, &limits2()).expect("within limits");
    assert_eq!(t.duration(), 8.0);
    check_derivatives(&t, &[0.1, 1.3, 2.9, 5.5], 1e-6, "fourier");
    for tk in [0.3, 1.7] {
        let (a, b) = (t.reference(tk), t.reference(tk + t.period()));
        for j in 0..2 {
            assert_close(a.q[j], b.q[j], 1e-12, "periodic");
        }
    }
    assert_eq!(t.reference(1.0).phase, Phase::Acceleration);
    assert_eq!(t.reference(8.0).phase, Phase::Standstill);
    // Extremes against a dense scan (the bisection finds the true peaks, never below the scan).
    for j in 0..2 {
        let e = t.extremes(j);
        let (mut lo, mut hi, mut v, mut a) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, 0.0_f64);
        for k in 0..200_000 {
            let r = t.reference(4.0 * k as f64 / 200_000.0);
            lo = lo.min(r.q[j]);
            hi = hi.max(r.q[j]);
            v = v.max(r.qd[j].abs());
            a = a.max(r.qdd[j].abs());
        }
        assert!(e.position_min <= lo + 1e-15 && e.position_max >= hi - 1e-15, "q{} range", j + 1);
        assert_close(e.position_min, lo, 1e-9, "min position");
        assert_close(e.position_max, hi, 1e-9, "max position");
        assert_close(e.velocity, v, 1e-9, "peak velocity");
        assert_close(e.acceleration, a, 1e-8, "peak acceleration");
    }
}

#[test]
fn fourier_limit_errors_name_joint_and_limit() {
    let mut limits = limits2();
    limits.velocity[1] = 0.5;
    let err = FourierTrajectory::new(0.25, series(), 1.0, &limits).expect_err("too fast");
    match &err {
        TrajectoryError::OutOfLimits { joint: 1, limit: Limit::Velocity, value, bound, segment: None } => {
            assert!(*value > 0.5 && *bound == 0.5, "{err}");
        }
        other => panic!("want a velocity error of q2, got {other:?}"),
    }
    assert!(err.to_string().contains("q2") && err.to_string().contains("velocity"), "{err}");
    let mut limits = limits2();
    limits.acceleration[0] = 0.3;
    let err = FourierTrajectory::new(0.25, series(), 1.0, &limits).expect_err("accelerates too hard");
    assert!(matches!(err, TrajectoryError::OutOfLimits { joint: 0, limit: Limit::Acceleration, .. }), "{err}");
    let mut limits = limits2();
    limits.position[0] = [0.0, 2.0];
    let err = FourierTrajectory::new(0.25, series(), 1.0, &limits).expect_err("below the range");
    assert!(matches!(err, TrajectoryError::OutOfLimits { joint: 0, limit: Limit::Position, bound: 0.0, .. }), "{err}");
    let mut bad = series();
    bad[1].cosine.pop();
    let err = FourierTrajectory::new(0.25, bad, 1.0, &limits2()).expect_err("lengths");
    assert_eq!(err, TrajectoryError::CoefficientCount { joint: 1, sine: 3, cosine: 2 });
    let err = FourierTrajectory::new(0.0, series(), 1.0, &limits2()).expect_err("frequency");
    assert_eq!(err, TrajectoryError::BadFrequency { value: 0.0 });
}

#[test]
fn fourier_scaling_uses_the_tightest_limit() {
    let limits = limits2();
    // Scaled up from tiny coefficients and down from huge ones, to the same motion.
    let mut tiny = series();
    let mut huge = series();
    for j in 0..2 {
        tiny[j].sine.iter_mut().chain(&mut tiny[j].cosine).for_each(|c| *c *= 1e-3);
        huge[j].sine.iter_mut().chain(&mut huge[j].cosine).for_each(|c| *c *= 1e3);
    }
    let a = FourierTrajectory::scaled_to_limits(0.25, tiny, 1.0, &limits, 0.8).expect("scalable");
    let b = FourierTrajectory::scaled_to_limits(0.25, huge, 1.0, &limits, 0.8).expect("scalable");
    for j in 0..2 {
        let e = a.extremes(j);
        let [lo, hi] = limits.position[j];
        let offset = a.joints()[j].offset;
        let used = [
            (e.position_max - offset) / (hi - offset),
            (offset - e.position_min) / (offset - lo),
            e.velocity / limits.velocity[j],
            e.acceleration / limits.acceleration[j],
        ];
        let tightest = used.iter().copied().fold(0.0, f64::max);
        assert_close(tightest, 0.8, 1e-9, &format!("q{}: the tightest limit used to 80 % ({used:?})", j + 1));
        let f = b.extremes(j);
        assert_close(e.velocity, f.velocity, 1e-9 * e.velocity, "same motion from either side");
    }
    // Seeded random series are reproducible and within limits.
    let r1 = FourierTrajectory::random(0.2, 5, [0.0, 0.2], 2.0, &limits, 0.9, 7).expect("random");
    let r2 = FourierTrajectory::random(0.2, 5, [0.0, 0.2], 2.0, &limits, 0.9, 7).expect("random");
    assert_eq!(r1, r2);
    FourierTrajectory::new(0.2, r1.joints().clone(), 2.0, &limits).expect("within limits");
    let err = FourierTrajectory::scaled_to_limits(0.25, series(), 1.0, &limits, 0.0).expect_err("fraction");
    assert_eq!(err, TrajectoryError::BadFraction { value: 0.0 });
}

#[test]
fn trajectory_csv_header_and_rows() {
    let cycle = scara_cycle(1);
    let mut out = Vec::new();
    motion::write_csv(&cycle, 0.01, &mut out).expect("writes");
    let text = String::from_utf8(out).expect("utf-8");
    let lines: Vec<&str> = text.lines().collect();
    let rows = (cycle.duration() / 0.01).round() as usize + 1;
    assert_eq!(lines.len(), rows + 1, "header + {rows} rows");
    assert_eq!(lines[0], "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,qdd1,qdd2,qdd3,qdd4,phase", "the header");
    let last: Vec<&str> = lines[rows].split(',').collect();
    assert_eq!(last.len(), 14);
    assert_close(last[0].parse::<f64>().expect("t"), cycle.duration(), 1e-9, "last time");
    assert!(["acceleration", "constant_velocity", "standstill"].contains(&last[13]), "{}", last[13]);
    let samples = motion::sample(&cycle, 0.01).expect("samples");
    assert_eq!(samples.len(), rows);
    assert_eq!(motion::sample(&cycle, 0.0).expect_err("dt"), TrajectoryError::BadSamplePeriod { value: 0.0 });
}

/// Asserts `|got − want| ≤ tol`, printing both.
#[track_caller]
fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} (tolerance {tol})");
}

/// A four-joint test cycle: joints 1, 2 out and joint 3 up, joint 4 alone, dwells, back home (6.4 s per round).
fn scara_cycle(repeats: usize) -> MotionCycle<4> {
    let home = [0.0, 0.0, 0.05, 0.0];
    MotionCycle::builder(home)
        .move_joints(&[(0, 1.0), (1, -0.8)], 1.2, RAMP)
        .dwell(0.3)
        .move_joints(&[(2, 0.15)], 0.8, Profile::Quintic)
        .move_joints(&[(3, 1.5)], 0.8, RAMP)
        .dwell(0.3)
        .move_to([-0.6, 0.9, 0.1, -1.0], 1.5, RAMP)
        .dwell(0.2)
        .move_to(home, 1.3, Profile::Quintic)
        .build(repeats)
        .expect("the test cycle is valid")
}

/// A seeded random series of three joints with different numbers of harmonics, not at rest at the ends.
fn random_series(seed: u64) -> FourierTrajectory<3> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let joints = [(0.1, 4), (-0.3, 6), (0.0, 1)].map(|(offset, harmonics)| {
        let mut draw = || (1..=harmonics).map(|_| rng.random_range(-1.0..=1.0)).collect::<Vec<f64>>();
        FourierJoint { offset, sine: draw(), cosine: draw() }
    });
    FourierTrajectory::from_coefficients(0.3, joints, 2.5).expect("finite coefficients")
}

#[test]
fn fourier_velocity_and_acceleration_are_central_differences_of_the_position() {
    for series in [random_series(1), random_series(2).with_rest_at_the_ends()] {
        let h = 1e-5;
        for k in 0..40 {
            let t = -1.0 + 0.37 * k as f64;
            let (q_minus, qd_minus, _) = series.state(t - h);
            let (q_plus, qd_plus, _) = series.state(t + h);
            let (_, qd, qdd) = series.state(t);
            for j in 0..3 {
                let scale = 1.0 + qd[j].abs() + qdd[j].abs();
                let num_qd = (q_plus[j] - q_minus[j]) / (2.0 * h);
                let num_qdd = (qd_plus[j] - qd_minus[j]) / (2.0 * h);
                assert_close(num_qd, qd[j], 1e-7 * scale, &format!("q̇{} at t = {t}: central difference", j + 1));
                assert_close(num_qdd, qdd[j], 1e-6 * scale, &format!("q̈{} at t = {t}: central difference", j + 1));
            }
        }
        // The trajectory is the series inside [0, duration).
        let inside = series.reference(1.1);
        assert_eq!((inside.q, inside.qd, inside.qdd), series.state(1.1));
    }
}

#[test]
fn fourier_exact_extremes_are_never_below_the_grid_extremes() {
    for seed in 1..6 {
        let series = random_series(seed);
        let exact: Vec<_> = (0..3).map(|j| series.extremes(j)).collect();
        for points in [2, 50, 400, 5000, 100_000] {
            let grid = series.grid_extremes(points);
            for j in 0..3 {
                let (e, g) = (exact[j], grid[j]);
                let what = format!("seed {seed}, q{}, {points} points", j + 1);
                let tol = 1e-12 * (1.0 + e.acceleration);
                assert!(
                    e.position_min <= g.position_min + tol,
                    "{what}: min {} vs grid {}",
                    e.position_min,
                    g.position_min
                );
                assert!(
                    e.position_max >= g.position_max - tol,
                    "{what}: max {} vs grid {}",
                    e.position_max,
                    g.position_max
                );
                assert!(e.velocity >= g.velocity - tol, "{what}: velocity {} vs grid {}", e.velocity, g.velocity);
                assert!(
                    e.acceleration >= g.acceleration - tol,
                    "{what}: acceleration {} vs grid {}",
                    e.acceleration,
                    g.acceleration
                );
                if points == 100_000 {
                    // A fine grid comes within its spacing of the exact peaks.
                    assert_close(g.velocity, e.velocity, 1e-6 * e.velocity, &what);
                    assert_close(g.position_max, e.position_max, 1e-6, &what);
                }
            }
        }
    }
}

#[test]
fn fourier_rest_at_the_ends_and_shrinking_within_the_limits() {
    let limits = JointLimits {
        position: [[-0.5, 0.6], [-1.0, 0.2], [-0.3, 0.3]],
        velocity: [0.4, 0.5, 0.3],
        acceleration: [1.0, 2.0, 0.5],
    };
    let loose = random_series(3);
    let series = FourierTrajectory::from_coefficients(0.3, loose.joints().clone(), 2.0)
        .expect("finite")
        .with_rest_at_the_ends()
        .shrunk_to_limits(&limits, 0.9, 200)
        .expect("offsets inside");
    for t in [0.0, series.period(), series.duration()] {
        let (_, qd, qdd) = series.state(t);
        assert!(qd.iter().chain(&qdd).all(|v| v.abs() < 1e-12), "at rest at t = {t}: q̇ {qd:?}, q̈ {qdd:?}");
    }
    for joint in series.joints() {
        let moment: f64 = joint.cosine.iter().enumerate().map(|(l, b)| (l + 1) as f64 * b).sum();
        assert!(joint.sine.iter().sum::<f64>().abs() < 1e-12 && moment.abs() < 1e-12, "{joint:?}");
    }
    // Whole periods: the motion ends where it starts, and holds that position before and after.
    assert_eq!(series.end(), series.start());
    let (before, after) = (series.reference(-1.0), series.reference(series.duration() + 1.0));
    assert_eq!((before.phase, after.phase), (Phase::Standstill, Phase::Standstill));
    assert_eq!((before.q, after.q, after.qd), (series.start(), series.start(), [0.0; 3]));
    // Within 90 % on the grid, and the exact extremes within the limits themselves.
    let grid = series.grid_extremes(200);
    for j in 0..3 {
        let (g, e) = (grid[j], series.extremes(j));
        let offset = series.joints()[j].offset;
        let [lo, hi] = limits.position[j];
        let used = [
            (g.position_max - offset) / (hi - offset),
            (offset - g.position_min) / (offset - lo),
            g.velocity / limits.velocity[j],
            g.acceleration / limits.acceleration[j],
        ];
        assert!(used.iter().all(|u| *u <= 0.9 + 1e-12), "q{}: {used:?}", j + 1);
        assert!(e.position_min >= lo && e.position_max <= hi, "q{}: {e:?}", j + 1);
        assert!(e.velocity <= limits.velocity[j] && e.acceleration <= limits.acceleration[j], "q{}: {e:?}", j + 1);
    }
    // Never scaled up: a series already well inside is unchanged.
    let calm = series.clone().shrunk_to_limits(&limits, 1.0, 200).expect("inside");
    assert_eq!(calm, series);
    // A fractional number of periods ends between periods, and holds that.
    let part = FourierTrajectory::from_coefficients(0.3, loose.joints().clone(), 2.5).expect("finite");
    let end = part.reference(part.duration() + 0.1).q;
    let last = part.state(part.duration()).0;
    for j in 0..3 {
        assert_close(end[j], last[j], 1e-12, "the end position");
    }
    // Bad settings are errors, not panics.
    let err = series.clone().shrunk_to_limits(&limits, 1.5, 200).expect_err("fraction");
    assert_eq!(err, TrajectoryError::BadFraction { value: 1.5 });
    let mut outside = limits;
    outside.position[1] = [0.0, 1.0];
    let err = series.clone().shrunk_to_limits(&outside, 0.9, 200).expect_err("offset below the range");
    assert!(matches!(err, TrajectoryError::OutOfLimits { joint: 1, limit: Limit::Position, .. }), "{err}");
    let err = FourierTrajectory::from_coefficients(0.3, loose.joints().clone(), 0.0).expect_err("periods");
    assert_eq!(err, TrajectoryError::BadPeriods { value: 0.0 });
    let mut bad = loose.joints().clone();
    bad[2].cosine[0] = f64::NAN;
    let err = FourierTrajectory::from_coefficients(0.3, bad, 1.0).expect_err("NaN");
    assert!(matches!(&err, TrajectoryError::BadCoefficient { joint: 2, what, .. } if what == "b1"), "{err}");
}

#[test]
fn motion_csv_has_no_phase_column_and_every_cell_a_number() {
    let series = random_series(4);
    let mut out = Vec::new();
    motion::write_motion_csv(&series, 0.05, &mut out).expect("writes");
    let text = String::from_utf8(out).expect("utf-8");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().expect("a number")).collect()).collect();
    assert_eq!(rows.len(), motion::sample(&series, 0.05).expect("samples").len());
    let row = &rows[37];
    let r = series.reference(row[0]);
    let want: Vec<f64> = r.q.iter().chain(&r.qd).chain(&r.qdd).copied().collect();
    assert_eq!(row[1..], want[..], "row 37 is the reference at t = {}", row[0]);
    let err = motion::write_motion_csv(&series, -1.0, Vec::new()).expect_err("dt");
    assert_eq!(err, TrajectoryError::BadSamplePeriod { value: -1.0 });
}

/// Counts beyond memory are errors, not an abort: an export at 1e-300 s, a series of a billion harmonics.
#[test]
fn absurd_counts_are_errors_not_allocations() {
    let cycle = scara_cycle(1);
    for dt in [1e-300, 1e-12] {
        match motion::sample(&cycle, dt) {
            Err(TrajectoryError::TooMany { what: "samples", limit, .. }) => assert_eq!(limit, motion::MAX_SAMPLES),
            other => panic!("dt {dt}: want TooMany, got {:?}", other.map(|s| s.len())),
        }
    }
    let err = FourierTrajectory::random(0.1, 1_000_000_000, [0.0; 2], 1.0, &limits2(), 0.8, 1).expect_err("too many");
    assert!(matches!(err, TrajectoryError::TooMany { what: "harmonics", .. }), "{err}");
    assert!(err.to_string().contains("at most 10000"), "{err}");
}
