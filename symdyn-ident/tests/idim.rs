//! IDIM on simulated data with a known answer: base parameters recovered from noise-free data, standard deviations
//! consistent with injected noise, the CSV input (renamed columns, a voltage gain, irregular time stamps), the
//! condition number checked against an independent SVD, and bad data named.

use generated::{Emps, Puma5603Dof, Scara};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_ident::idim::{
    Columns, ExcitationOptions, FourierTrajectory, FrictionTerms, IdentifyOptions, IdimError, Layout, Observation,
    Record, Velocities, design_excitation, identify, prepare, simulate,
};
use symdyn_model::RobotModel;

#[path = "support/idim.rs"]
mod support;
use support::{assert_within_one_percent, mean_and_spread};
use symdyn_control::noise::standard_normal;

/// An optimized excitation of the 3-DOF PUMA (few iterations: debug builds run the tests).
fn puma_excitation() -> FourierTrajectory<3> {
    let options = ExcitationOptions { iterations: 60, seed: 3, ..ExcitationOptions::default() };
    design_excitation(&Puma5603Dof, &options).expect("the PUMA's regressor can be excited").trajectory
}

/// The EMPS run `force = M q̈ + Fv q̇ + Fc sign(q̇) + Fo` along two sines, with the time stamps `time`.
fn emps_motion(t: f64) -> (f64, f64, f64) {
    let w = 2.0 * std::f64::consts::PI * 0.5;
    let q = 0.12 + 0.08 * (w * t).sin() + 0.02 * (3.0 * w * t).cos();
    let qd = 0.08 * w * (w * t).cos() - 0.06 * w * (3.0 * w * t).sin();
    let qdd = -0.08 * w * w * (w * t).sin() - 0.18 * w * w * (3.0 * w * t).cos();
    (q, qd, qdd)
}

const EMPS_TRUTH: [f64; 4] = [95.0, 200.0, 20.0, -3.0];

fn emps_force(qd: f64, qdd: f64) -> f64 {
    let [m, fv, fc, fo] = EMPS_TRUTH;
    m * qdd + fv * qd + fc * qd.signum() + fo
}

#[test]
fn noise_free_data_give_the_base_parameters_within_one_percent() {
    let model = Puma5603Dof;
    let trajectory = puma_excitation();
    let layout = Layout::new(&model, &FrictionTerms::default());
    assert_eq!(layout.len(), 25, "the 3-DOF PUMA has viscous, Coulomb and offset friction already: {:?}", layout.names);
    let truth = model.nominal_base_parameters().to_vec();
    let record = simulate(&model, &layout, &truth, &trajectory, 200.0).expect("simulated");
    let id = identify(&model, &record, None, &IdentifyOptions::default()).expect("identified");
    assert_within_one_percent(&id.estimate.names, &id.estimate.values, &truth);
    let held_out = id.validation.as_ref().expect("the last 20 % are held out");
    assert!(held_out.relative_error_percent < 0.05, "held-out error {} %", held_out.relative_error_percent);
    assert!(id.estimate.relative_error_percent < 0.05, "estimation error {} %", id.estimate.relative_error_percent);
    assert!(id.estimate.condition_number < 50.0, "condition number {}", id.estimate.condition_number);
}

#[test]
fn condition_number_is_that_of_the_column_scaled_stacked_regressor() {
    let model = Puma5603Dof;
    let layout = Layout::new(&model, &FrictionTerms::default());
    let truth = model.nominal_base_parameters().to_vec();
    let record = simulate(&model, &layout, &truth, &puma_excitation(), 200.0).expect("simulated");
    let options = IdentifyOptions { estimation_fraction: None, ..IdentifyOptions::default() };
    let id = identify(&model, &record, None, &options).expect("identified");
    // Independently: the same stacked matrix, columns scaled to unit norm, through a dense SVD.
    let prepared = prepare::<3>(&record, &options.preprocess).expect("prepared");
    let obs = Observation::build(&model, &layout, &prepared);
    let mut w = DMatrix::from_row_slice(obs.rows(), obs.columns, &obs.w);
    for mut column in w.column_iter_mut() {
        let norm = column.norm();
        column /= norm;
    }
    let sv = w.svd(false, false).singular_values;
    let want = sv.max() / sv.min();
    let got = id.estimate.condition_number;
    assert!((got - want).abs() <= 1e-8 * want, "condition number: got {got}, want {want}");
}

#[test]
fn reported_standard_deviations_match_the_spread_over_noisy_repetitions() {
    let model = Emps;
    let rate = 1000.0;
    let time: Vec<f64> = (0..3000).map(|k| k as f64 / rate).collect();
    let motion: Vec<(f64, f64, f64)> = time.iter().map(|&t| emps_motion(t)).collect();
    let q: Vec<[f64; 1]> = motion.iter().map(|m| [m.0]).collect();
    let clean: Vec<f64> = motion.iter().map(|m| emps_force(m.1, m.2)).collect();
    let noise = 8.0;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let reps = 30;
    let mut values = Vec::new();
    let mut variances = [0.0; 4];
    let options = IdentifyOptions { estimation_fraction: None, ..IdentifyOptions::default() };
    for _ in 0..reps {
        let tau: Vec<[f64; 1]> = clean.iter().map(|f| [f + noise * standard_normal(&mut rng)]).collect();
        let record = Record::from_samples("noisy EMPS", &time, &q, None, &tau).expect("valid");
        let id = identify(&model, &record, None, &options).expect("identified");
        for (v, s) in variances.iter_mut().zip(&id.estimate.std) {
            *v += s * s / reps as f64;
        }
        values.push(id.estimate.values);
    }
    for (i, name) in Emps::BASE_PARAMETER_NAMES.iter().enumerate() {
        let (mean, spread) = mean_and_spread(&values, i);
        let reported = variances[i].sqrt();
        let ratio = spread / reported;
        assert!(
            (0.7..1.45).contains(&ratio),
            "{name}: empirical spread {spread:.4e} over {reps} runs, reported std {reported:.4e} (ratio {ratio:.3})"
        );
        let bias = (mean - EMPS_TRUTH[i]).abs();
        assert!(
            bias < 4.0 * spread / (reps as f64).sqrt() + 1e-3 * EMPS_TRUTH[i].abs(),
            "{name}: mean {mean} vs {}",
            EMPS_TRUTH[i]
        );
    }
}

#[test]
fn emps_like_csv_with_renamed_columns_a_voltage_gain_and_irregular_time() {
    // Irregular stamps: ±0.3 ms of jitter around 1 ms and a few dropped samples, as in the Panda log.
    let gain = 35.15065188;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut csv = String::from("t_s,q_ref_m,q_meas_m,u_V\n");
    let mut t = 0.0;
    for k in 0..6000 {
        let (q, qd, qdd) = emps_motion(t);
        csv.push_str(&format!("{t},{},{q},{}\n", q + 1e-4, emps_force(qd, qdd) / gain));
        t += 1e-3 + 3e-4 * (2.0 * rng.random::<f64>() - 1.0) + if k % 997 == 0 { 4e-3 } else { 0.0 };
    }
    let columns = Columns {
        time: "t_s".into(),
        q: vec!["q_meas_m".into()],
        qd: Velocities::Ignore,
        tau: vec!["u_V".into()],
        gains: vec![gain],
    };
    let record = Record::parse_csv(&csv, "emps.csv", &columns).expect("parsed");
    let uniform = record.uniform().expect("resampled");
    assert!(uniform.resampled && uniform.irregular_steps > 100, "irregular steps: {}", uniform.irregular_steps);
    let id = identify(&Emps, &record, None, &IdentifyOptions::default()).expect("identified");
    for (i, want) in EMPS_TRUTH.iter().enumerate() {
        let got = id.estimate.values[i];
        assert!((got - want).abs() <= 0.01 * want.abs(), "{}: got {got}, want {want}", id.estimate.names[i]);
    }
    let essential = id.estimate.essential.as_ref().expect("searched");
    assert_eq!(essential.kept.len(), 4, "every EMPS parameter is essential: {essential:?}");
}

/// A logger that paused: a gap in the time stamps longer than half a period at the cutoff is refused, naming it,
/// since the uniform grid would fill it with interpolated motion and torques; each side of it alone identifies.
#[test]
fn a_gap_in_the_time_stamps_is_refused_not_interpolated() {
    let rows = |range: std::ops::Range<usize>| -> String {
        let mut csv = String::from("t,q1,tau1\n");
        for k in range {
            let t = k as f64 * 1e-3;
            let (q, qd, qdd) = emps_motion(t);
            csv.push_str(&format!("{t},{q},{}\n", emps_force(qd, qdd)));
        }
        csv
    };
    // Samples 0..6000 and 7000..13000: one second missing after t = 5.999 s.
    let paused = rows(0..6000) + rows(7000..13000).split_once('\n').map_or("", |(_, body)| body);
    let record = Record::parse_csv(&paused, "paused.csv", &Columns::standard(1)).expect("parsed");
    let options = IdentifyOptions { estimation_fraction: None, ..IdentifyOptions::default() };
    let e = identify(&Emps, &record, None, &options).expect_err("a 1 s gap");
    match &e {
        IdimError::Gap { from, seconds, .. } => {
            assert!((from - 5.999).abs() < 1e-9 && (seconds - 1.001).abs() < 1e-9, "{e}");
        }
        other => panic!("want a Gap error, got {other}"),
    }
    let text = e.to_string();
    assert!(text.contains("paused.csv") && text.contains("jump by 1.001 s, from 5.999 s"), "{text}");
    for part in [rows(0..6000), rows(7000..13000)] {
        let record = Record::parse_csv(&part, "part.csv", &Columns::standard(1)).expect("parsed");
        let id = identify(&Emps, &record, None, &options).expect("one side of the gap");
        for (i, want) in EMPS_TRUTH.iter().enumerate() {
            let got = id.estimate.values[i];
            assert!((got - want).abs() <= 0.01 * want.abs(), "{}: got {got}, want {want}", id.estimate.names[i]);
        }
    }
}

/// Runs joined end to end without a gap in the time (a restart): the position jumps from one sample to the next,
/// which is named with the times; the same run without the jump passes the check.
#[test]
fn a_position_that_jumps_is_named_not_filtered() {
    let mut csv = String::from("t,q1,tau1\n");
    for k in 0..8000 {
        let t = k as f64 * 1e-3;
        // Restarted at row 4001: the motion starts over from t = 0.
        let (q, qd, qdd) = emps_motion(if k < 4000 { t } else { t - 4.0 + 0.3 });
        csv.push_str(&format!("{t},{q},{}\n", emps_force(qd, qdd)));
    }
    let e = Record::parse_csv(&csv, "joined.csv", &Columns::standard(1)).expect_err("a jump");
    match &e {
        IdimError::Jump { signal, from, to, count, .. } => {
            assert_eq!((signal.as_str(), *count), ("q1", 1), "{e}");
            assert!((from - 3.999).abs() < 1e-9 && (to - 4.0).abs() < 1e-9, "{e}");
        }
        other => panic!("want a Jump error, got {other}"),
    }
    assert!(e.to_string().contains("`q1` jumps by") && e.to_string().contains("from t = 3.999 s to 4 s"), "{e}");
    // Measurement noise of 1e-5 on a smooth run is no jump.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut noisy = String::from("t,q1,tau1\n");
    for k in 0..8000 {
        let t = k as f64 * 1e-3;
        let (q, qd, qdd) = emps_motion(t);
        noisy.push_str(&format!("{t},{},{}\n", q + 1e-5 * standard_normal(&mut rng), emps_force(qd, qdd)));
    }
    Record::parse_csv(&noisy, "noisy.csv", &Columns::standard(1)).expect("noise is not a jump");
}

/// Two runs of a campaign identified together, each filtered on its own: a run at constant speed cannot tell the
/// mass (no acceleration) nor Coulomb friction from the offset (one sign of the velocity) and alone is refused as
/// rank deficient; with an accelerating run all four EMPS parameters come back, and the report counts both runs.
#[test]
fn several_runs_are_identified_together() {
    let run = |name: &str, seconds: f64, motion: &dyn Fn(f64) -> (f64, f64, f64)| -> Record {
        let mut csv = String::from("t,q1,tau1\n");
        for k in 0..(seconds * 1e3) as usize {
            let t = 100.0 + k as f64 * 1e-3;
            let (q, qd, qdd) = motion(t);
            csv.push_str(&format!("{t},{q},{}\n", emps_force(qd, qdd)));
        }
        Record::parse_csv(&csv, name, &Columns::standard(1)).expect("parsed")
    };
    let cruise = run("cruise.csv", 4.0, &|t| (0.02 + 0.05 * (t - 100.0), 0.05, 0.0));
    let swing = run("swing.csv", 12.0, &emps_motion);
    let options = IdentifyOptions { estimation_fraction: None, ..IdentifyOptions::default() };
    let alone = identify(&Emps, &cruise, None, &options).expect_err("no acceleration, one sign of the velocity");
    assert!(matches!(alone, IdimError::RankDeficient { .. }), "{alone}");
    let id = symdyn_ident::idim::identify_runs(&Emps, &[cruise.clone(), swing.clone()], None, &options)
        .expect("the runs together");
    for (i, want) in EMPS_TRUTH.iter().enumerate() {
        let got = id.estimate.values[i];
        assert!((got - want).abs() <= 0.01 * want.abs(), "{}: got {got}, want {want}", id.estimate.names[i]);
    }
    let one = identify(&Emps, &swing, None, &options).expect("the swing alone");
    assert_eq!(id.preprocessing.runs, 2);
    assert!(id.preprocessing.samples > one.preprocessing.samples, "{:?}", id.preprocessing);
    assert_eq!(id.samples.len(), id.preprocessing.samples);
    assert_eq!(id.fit.source, "cruise.csv + swing.csv");
    // The held-out part without a validation run is the end of the last run.
    let held = symdyn_ident::idim::identify_runs(&Emps, &[cruise, swing], None, &IdentifyOptions::default())
        .expect("with the default hold-out");
    let validation = held.validation.expect("held out");
    assert!(validation.source.starts_with("swing.csv"), "{}", validation.source);
    let none = symdyn_ident::idim::identify_runs(&Emps, &[], None, &options).expect_err("no run");
    assert!(none.to_string().contains("no run"), "{none}");
}

#[test]
fn a_nan_cell_is_named_by_line_and_column() {
    let csv = "t,q1,tau1\n0,0,1\n0.001,0.1,nan\n0.002,0.2,1\n";
    let e = Record::parse_csv(csv, "bad.csv", &Columns::standard(1)).expect_err("NaN");
    let text = e.to_string();
    assert!(text.contains("bad.csv") && text.contains("line 3") && text.contains("`tau1`"), "{text}");
    let q = [[0.0], [f64::NAN], [0.1]];
    let e = Record::from_samples("memory", &[0.0, 0.1, 0.2], &q, None, &[[0.0]; 3]).expect_err("NaN");
    assert!(matches!(&e, IdimError::NotFinite { row: 2, signal, .. } if signal == "q1"), "{e}");
}

#[test]
fn time_that_does_not_increase_is_named_by_row() {
    let csv = "t,q1,tau1\n0,0,1\n0.001,0.1,1\n0.003,0.2,1\n0.002,0.3,1\n";
    let e = Record::parse_csv(csv, "time.csv", &Columns::standard(1)).expect_err("time goes back");
    assert!(matches!(e, IdimError::NonMonotonicTime { row: 4, .. }), "{e}");
    assert!(e.to_string().contains("row 4"), "{e}");
}

#[test]
fn missing_and_partial_columns_are_errors() {
    let csv = "t,q1,q2,qd1,tau1,tau2\n0,0,0,0,1,1\n";
    let e = Record::parse_csv(csv, "partial.csv", &Columns::standard(2)).expect_err("qd2 missing");
    assert!(e.to_string().contains("qd2"), "{e}");
    let e = Record::parse_csv("t,q1\n0,0\n", "missing.csv", &Columns::standard(1)).expect_err("no tau1");
    assert!(e.to_string().contains("no column `tau1`"), "{e}");
}

#[test]
fn too_short_a_record_is_an_error() {
    let time: Vec<f64> = (0..150).map(|k| k as f64 * 1e-3).collect();
    let q: Vec<[f64; 1]> = time.iter().map(|&t| [emps_motion(t).0]).collect();
    let tau: Vec<[f64; 1]> = time.iter().map(|&t| [emps_force(emps_motion(t).1, emps_motion(t).2)]).collect();
    let record = Record::from_samples("short", &time, &q, None, &tau).expect("valid");
    // 120 samples to estimate from, 30 held out: the cutoff's range ends at fs/4 (edges of 20 samples), which the
    // estimation part allows and the held-out part does not.
    let e = identify(&Emps, &record, None, &IdentifyOptions::default()).expect_err("150 samples");
    assert!(matches!(e, IdimError::TooShort { samples: 30, needed: 43, .. }), "{e}");
    assert!(e.to_string().contains("too few") && e.to_string().contains("samples 121..150"), "{e}");
    let whole = IdentifyOptions { estimation_fraction: None, ..IdentifyOptions::default() };
    let e = identify(&Emps, &record.slice(0..40), None, &whole).expect_err("40 samples");
    assert!(matches!(e, IdimError::TooShort { samples: 40, needed: 43, .. }), "{e}");
}

#[test]
fn a_joint_that_does_not_move_makes_the_regressor_rank_deficient() {
    let model = Puma5603Dof;
    let excitation = puma_excitation();
    let mut joints = excitation.joints().clone();
    joints[0].sine.fill(0.0);
    joints[0].cosine.fill(0.0);
    let trajectory = FourierTrajectory::from_coefficients(excitation.base_frequency(), joints, excitation.periods())
        .expect("finite coefficients");
    let layout = Layout::new(&model, &FrictionTerms::default());
    let truth = model.nominal_base_parameters().to_vec();
    let record = simulate(&model, &layout, &truth, &trajectory, 200.0).expect("simulated");
    let e = identify(&model, &record, None, &IdentifyOptions::default()).expect_err("joint 1 still");
    let IdimError::RankDeficient { parameters, rank, columns, .. } = &e else { panic!("want RankDeficient, got {e}") };
    for name in ["ZZR1", "FV1", "FC1"] {
        assert!(parameters.iter().any(|p| p == name), "{name} should be named: {e}");
    }
    assert!(*rank < *columns && !parameters.iter().any(|p| p == "FO2"), "{e}");
}

#[test]
fn an_offset_on_a_vertical_prismatic_joint_duplicates_its_gravity_term() {
    // SCARA joint 3 slides along gravity: its torque has the constant MR3·g, which an offset FO3 cannot be told
    // apart from.
    let model = Scara;
    let with_offsets = ExcitationOptions::<4> { iterations: 5, ..ExcitationOptions::default() };
    let e = design_excitation(&model, &with_offsets).expect_err("FO3 duplicates MR3");
    let text = e.to_string();
    assert!(text.contains("MR3") && text.contains("FO3"), "{text}");
    let friction = FrictionTerms { offset: false, ..FrictionTerms::default() };
    let options = ExcitationOptions::<4> { iterations: 30, friction, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&model, &options).expect("without offsets").trajectory;
    let layout = Layout::new(&model, &friction);
    let truth: Vec<f64> = model.nominal_base_parameters().iter().copied().chain([0.8, 0.6, 2.0, 0.3]).collect();
    assert_eq!(layout.names[15..], ["FC1", "FC2", "FC3", "FC4"], "Coulomb columns added");
    let record = simulate(&model, &layout, &truth, &trajectory, 200.0).expect("simulated");
    let id = identify(&model, &record, None, &IdentifyOptions { friction, ..IdentifyOptions::default() })
        .expect("identified");
    for (i, name) in id.estimate.names.iter().enumerate() {
        let (got, want) = (id.estimate.values[i], truth[i]);
        assert!((got - want).abs() <= 0.01 * want.abs() + 1e-4, "{name}: got {got}, want {want}");
    }
    let with_offset = identify(&model, &record, None, &IdentifyOptions::default()).expect_err("FO3 again");
    assert!(with_offset.to_string().contains("FO3"), "{with_offset}");
}
