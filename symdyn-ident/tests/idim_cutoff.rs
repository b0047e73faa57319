//! The default low-pass cutoff follows the motion: for slow Fourier motions sampled at 1 kHz with noise on the
//! positions (or the measured velocities) it lands at 7 times the top harmonic, found in the widest joint; it is
//! clamped to its range and falls back to `fs/20` without motion; and the identification with it recovers the
//! parameters as well as with a cutoff chosen by hand from the known harmonics, where `fs/20` does not.

use generated::Emps;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn_control::Trajectory;
use symdyn_control::motion::FourierJoint;
use symdyn_control::noise::standard_normal;
use symdyn_ident::idim::filter::Butterworth;
use symdyn_ident::idim::{
    CutoffReason, CutoffRule, FourierTrajectory, IdentifyOptions, Preprocess, Record, VelocitySignal, choose_cutoff,
    identify, prepare_both,
};

/// A Fourier motion of base frequency `base` (Hz) whose joint `j` has harmonics `1 ..= top[j]`, velocity amplitudes
/// `amplitude / l` (rad/s or m/s), for `periods` periods.
fn fourier<const N: usize>(base: f64, top: [usize; N], amplitude: f64, periods: usize) -> FourierTrajectory<N> {
    let harmonics = top.iter().copied().max().unwrap_or(0);
    let coefficient = |l: usize, j: usize, phase: f64| {
        if l < top[j] { amplitude / (l + 1) as f64 * (phase + l as f64 + j as f64).cos() } else { 0.0 }
    };
    let joints = std::array::from_fn(|j| FourierJoint {
        offset: 0.1,
        sine: (0..harmonics).map(|l| coefficient(l, j, 0.3)).collect(),
        cosine: (0..harmonics).map(|l| coefficient(l, j, 1.9)).collect(),
    });
    FourierTrajectory::from_coefficients(base, joints, periods as f64).expect("finite coefficients")
}

/// Samples `trajectory` at 1 kHz with position noise `sigma_q` and, if `sigma_qd` is given, measured velocities
/// with that noise; torques from `torque(q̇, q̈)` plus noise `sigma_tau`.
fn record<const N: usize>(
    trajectory: &FourierTrajectory<N>,
    (sigma_q, sigma_qd, sigma_tau): (f64, Option<f64>, f64),
    torque: impl Fn([f64; N], [f64; N]) -> [f64; N],
    seed: u64,
) -> Record {
    let rate = 1000.0;
    let count = (trajectory.duration() * rate) as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let time: Vec<f64> = (0..count).map(|k| k as f64 / rate).collect();
    let (mut q, mut qd, mut tau) = (Vec::new(), Vec::new(), Vec::new());
    for &t in &time {
        let (p, v, a) = trajectory.state(t);
        let f = torque(v, a);
        q.push(p.map(|x| x + sigma_q * standard_normal(&mut rng)));
        qd.push(v.map(|x| x + sigma_qd.unwrap_or(0.0) * standard_normal(&mut rng)));
        tau.push(f.map(|x| x + sigma_tau * standard_normal(&mut rng)));
    }
    let qd = sigma_qd.map(|_| qd.as_slice());
    Record::from_samples("simulated", &time, &q, qd, &tau).expect("finite, increasing")
}

#[test]
fn the_default_cutoff_of_a_slow_noisy_fourier_motion_is_seven_times_its_top_harmonic() {
    // Base 0.1 Hz; joint 1 up to the 5th harmonic (0.5 Hz), joint 2 up to the 3rd: the motion's bandwidth is 0.5 Hz
    // plus the Hann window's spread, about 2/T = 0.1 Hz over the 20 s run. The old default fs/20 would be 50 Hz.
    let trajectory = fourier(0.1, [5, 3], 0.4, 2);
    let rule = CutoffRule::default();
    // Noise on the positions (by central differences, 4 % of the velocity's power: far more than the 0.1 % the rule
    // leaves above the bandwidth), then on measured velocities (0.3 % of their power).
    for (noise, signal) in
        [((1e-4, None, 0.0), VelocitySignal::Differences), ((2e-5, Some(0.02), 0.0), VelocitySignal::Measured)]
    {
        let r = record(&trajectory, noise, |_, _| [0.0; 2], 7);
        let uniform = r.uniform().expect("uniform");
        let choice =
            choose_cutoff(&uniform, signal == VelocitySignal::Measured, &rule, uniform.len()).expect("a valid rule");
        assert_eq!(choice.signal, Some(signal), "{choice:?}");
        assert_eq!(choice.reason, CutoffReason::Bandwidth, "{choice:?}");
        let (bandwidth, joint) = choice.bandwidth.expect("the joints move");
        assert_eq!(joint, 0, "joint 1 has the higher harmonics: {choice:?}");
        assert!((0.5..=0.62).contains(&bandwidth), "{signal:?}: bandwidth {bandwidth} Hz, want 0.5 … 0.62 Hz");
        let second = choice.joint_bandwidths[1].expect("joint 2 moves");
        assert!((0.3..=0.42).contains(&second), "{signal:?}: joint 2's bandwidth {second} Hz, want 0.3 … 0.42 Hz");
        assert!(
            (choice.cutoff - 7.0 * bandwidth).abs() < 1e-12 && (3.5..=4.4).contains(&choice.cutoff),
            "{signal:?}: cutoff {} Hz, want 7 × {bandwidth} Hz within 3.5 … 4.4 Hz",
            choice.cutoff
        );
        let text = choice.explanation(&["q1", "q2"]);
        assert!(text.contains("7 ×") && text.contains("99.9 %") && text.contains("q1"), "{text}");
        let prepared = Preprocess::default().run::<2>(&uniform).expect("prepared");
        assert_eq!(prepared.report.cutoff, choice.cutoff, "the preprocessing's cutoff");
    }
}

#[test]
fn the_estimation_and_held_out_parts_share_the_cutoff_chosen_from_the_estimation_part() {
    let trajectory = fourier(0.1, [5, 3], 0.4, 2);
    let r = record(&trajectory, (1e-5, None, 0.0), |_, _| [0.0; 2], 9);
    let (estimation, held_out) = r.split(0.8).expect("split");
    let (a, b) = prepare_both::<2>(&estimation, Some(&held_out), &Preprocess::default()).expect("prepared");
    let b = b.expect("a held-out part");
    let uniform = estimation.uniform().expect("uniform");
    let want = choose_cutoff(&uniform, true, &CutoffRule::default(), held_out.len()).expect("valid");
    assert_eq!(a.report.cutoff_choice, want, "the estimation part's choice, with the held-out part's range");
    assert_eq!((a.report.cutoff, b.report.cutoff), (want.cutoff, want.cutoff), "one cutoff for both parts");
    assert_eq!(want.range.0, 20.0 * 1000.0 / 4000.0, "20 fs/n for the 4000 held-out samples");
}

#[test]
fn noise_that_is_not_white_is_not_taken_for_motion() {
    // Resampled or internally filtered data have colored noise: here the position noise passes a zero-phase
    // first-order low-pass at 250 Hz, so that the upper band, where the floor is measured, is about ten times
    // quieter than the band below. Bins must stand 100 times (8 averaged) above the floor to count: a threshold
    // of 10 takes the noise for motion.
    let trajectory = fourier(0.1, [5], 0.4, 2);
    let mut r = record(&trajectory, (0.0, None, 0.0), |_, _| [0.0], 4);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let white: Vec<f64> = r.q[0].iter().map(|_| 3e-4 * standard_normal(&mut rng)).collect();
    let colored = Butterworth::low_pass(1, 250.0, 1000.0).expect("valid").filtfilt(&white);
    r.q[0].iter_mut().zip(&colored).for_each(|(q, n)| *q += n);
    let uniform = r.uniform().expect("uniform");
    let rule = CutoffRule::default();
    let choice = choose_cutoff(&uniform, true, &rule, uniform.len()).expect("valid");
    let (bandwidth, _) = choice.bandwidth.expect("the joint moves");
    assert!((0.5..=0.62).contains(&bandwidth), "bandwidth {bandwidth} Hz, want 0.5 … 0.62 Hz: {choice:?}");
    let lax = CutoffRule { noise_threshold: 10.0, ..rule };
    let fooled = choose_cutoff(&uniform, true, &lax, uniform.len()).expect("valid");
    let (wrong, _) = fooled.bandwidth.expect("noise taken for motion");
    assert!(wrong > 10.0, "with a threshold of 10 the noise should count as motion: bandwidth {wrong} Hz");
}

#[test]
fn the_cutoff_is_clamped_to_its_range_and_falls_back_without_motion() {
    let rule = CutoffRule::default();
    // 10 s of a motion up to 0.5 Hz: 7 × its bandwidth is about 4 Hz, above 20 fs/n = 2 Hz; but with a held-out
    // record of 2000 samples the floor is 10 Hz (the edges would take more than half of it).
    let slow = record(&fourier(0.1, [5], 0.2, 1), (0.0, None, 0.0), |_, _| [0.0], 1).uniform().expect("uniform");
    let own = choose_cutoff(&slow, true, &rule, slow.len()).expect("valid");
    assert_eq!(own.reason, CutoffReason::Bandwidth, "{own:?}");
    assert!((3.5..=5.5).contains(&own.cutoff), "cutoff {} Hz, want about 7 × (0.5 + 1.7/10) Hz", own.cutoff);
    let choice = choose_cutoff(&slow, true, &rule, 2000).expect("valid");
    assert_eq!(choice.reason, CutoffReason::RaisedToFloor, "{choice:?}");
    assert!((choice.cutoff - 10.0).abs() < 1e-9, "cutoff {} Hz, want 20 · 1000 / 2000 = 10 Hz", choice.cutoff);
    assert!(choice.explanation(&[]).contains("2000 samples"), "{}", choice.explanation(&[]));
    // A fast motion (harmonics up to 60 Hz): 7 × 60 Hz is above fs/4.
    let fast = record(&fourier(20.0, [3], 0.2, 40), (0.0, None, 0.0), |_, _| [0.0], 2).uniform().expect("uniform");
    let choice = choose_cutoff(&fast, true, &rule, fast.len()).expect("valid");
    assert_eq!(choice.reason, CutoffReason::LoweredToCeiling, "{choice:?}");
    assert_eq!(choice.cutoff, 250.0, "fs/4");
    // Noise only: no bandwidth, fs/20.
    let still = record(&fourier(0.1, [0], 0.0, 1), (1e-4, None, 0.0), |_, _| [0.0], 3).uniform().expect("uniform");
    let choice = choose_cutoff(&still, true, &rule, still.len()).expect("valid");
    assert_eq!((choice.reason, choice.bandwidth), (CutoffReason::NoMotion, None), "{choice:?}");
    assert_eq!(choice.cutoff, 50.0, "fs/20");
    let bad = CutoffRule { power_fraction: 1.0, ..rule };
    let e = choose_cutoff(&still, true, &bad, still.len()).expect_err("a fraction of 1");
    assert!(e.to_string().contains("power fraction"), "{e}");
}

#[test]
fn the_default_cutoff_identifies_as_well_as_a_hand_chosen_one_and_fs_over_20_does_not() {
    // The EMPS axis along a slow Fourier motion (base 0.2 Hz, harmonics up to 1 Hz) at 1 kHz, 20 µm of position
    // noise and 1 N of force noise. Twice differentiated, the position noise at 50 Hz is of the order of the
    // acceleration itself and pulls the mass towards zero; 5 × the top harmonic, chosen by hand, does not.
    let truth = [95.0, 200.0, 20.0, -3.0];
    let trajectory = fourier(0.2, [5], 0.15, 5);
    let force = |v: [f64; 1], a: [f64; 1]| [truth[0] * a[0] + truth[1] * v[0] + truth[2] * v[0].signum() + truth[3]];
    let r = record(&trajectory, (2e-5, None, 1.0), force, 17);
    let with = |cutoff: Option<f64>| {
        let preprocess = Preprocess { cutoff, ..Preprocess::default() };
        identify(&Emps, &r, None, &IdentifyOptions { preprocess, ..IdentifyOptions::default() }).expect("identified")
    };
    let errors =
        |values: &[f64]| -> Vec<f64> { values.iter().zip(&truth).map(|(v, t)| (v - t).abs() / t.abs()).collect() };
    let default = with(None);
    let hand = with(Some(5.0));
    let old = with(Some(50.0));
    let cutoff = default.preprocessing.cutoff;
    assert!((6.0..=8.5).contains(&cutoff), "default cutoff {cutoff} Hz, want about 7 × 1 Hz");
    let (d, h, o) = (errors(&default.estimate.values), errors(&hand.estimate.values), errors(&old.estimate.values));
    for (i, name) in default.estimate.names.iter().enumerate() {
        assert!(
            d[i] <= 1.5 * h[i] + 0.003,
            "{name}: default ({cutoff:.3} Hz) error {:.3} %, hand-chosen (5 Hz) {:.3} %",
            100.0 * d[i],
            100.0 * h[i]
        );
        assert!(d[i] < 0.01, "{name}: got {}, want {} within 1 %", default.estimate.values[i], truth[i]);
    }
    assert!(
        o[0] > 0.05,
        "at fs/20 the mass should be pulled down: got {} (error {:.2} %)",
        old.estimate.values[0],
        100.0 * o[0]
    );
    let held_out = default.validation.as_ref().expect("held out").relative_error_percent;
    assert!(held_out < 3.0, "held-out error {held_out} %");
}
