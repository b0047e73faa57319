//! Fourier excitation trajectories: limits kept, rest at both ends, derivatives consistent, the optimizer lowering
//! the condition number (checked against an independent SVD), the `Trajectory` implementation and the CSV export.

use generated::Puma5603Dof;
use nalgebra::DMatrix;
use symdyn_control::motion::write_motion_csv;
use symdyn_control::{Phase, Trajectory};
use symdyn_ident::idim::excitation::regressor_condition;
use symdyn_ident::idim::{ExcitationOptions, FrictionTerms, Layout, design_excitation};
use symdyn_model::RobotModel;

fn options() -> ExcitationOptions<3> {
    ExcitationOptions { iterations: 80, seed: 9, acceleration_limits: [4.0, 3.0, 5.0], ..ExcitationOptions::default() }
}

#[test]
fn the_trajectory_keeps_within_the_limits_and_starts_and_ends_at_rest() {
    let model = Puma5603Dof;
    let o = options();
    let ex = design_excitation(&model, &o).expect("designed");
    let t = &ex.trajectory;
    let limits = model.position_limits();
    let velocity = model.velocity_limits();
    let steps = 20_000;
    for k in 0..=steps {
        let time = t.duration() * k as f64 / steps as f64;
        let (q, qd, qdd) = t.state(time);
        for j in 0..3 {
            let [lo, hi] = limits[j];
            assert!(q[j] > lo && q[j] < hi, "joint {}: q = {} at t = {time} outside [{lo}, {hi}]", j + 1, q[j]);
            assert!(
                qd[j].abs() <= velocity[j],
                "joint {}: |q̇| = {} at t = {time} > {}",
                j + 1,
                qd[j].abs(),
                velocity[j]
            );
            let a = o.acceleration_limits[j];
            assert!(qdd[j].abs() <= a, "joint {}: |q̈| = {} at t = {time} > {a}", j + 1, qdd[j].abs());
        }
    }
    for time in [0.0, t.duration()] {
        let (_, qd, qdd) = t.state(time);
        assert!(qd.iter().chain(&qdd).all(|v| v.abs() < 1e-12), "at rest at t = {time}: q̇ {qd:?}, q̈ {qdd:?}");
    }
    let before = t.reference(-1.0);
    let after = t.reference(t.duration() + 1.0);
    assert_eq!(before.phase, Phase::Standstill);
    assert_eq!((before.q, after.q), (t.start(), t.start()), "holds the start (= end) position");
    let inside = t.reference(0.3 * t.duration());
    assert_eq!(inside.phase, Phase::Acceleration);
    let near = t.reference(1e-6);
    assert!(near.q.iter().zip(&t.start()).all(|(a, b)| (a - b).abs() < 1e-9), "continuous at the start");
}

#[test]
fn velocities_and_accelerations_are_the_derivatives_of_the_positions() {
    let ex = design_excitation(&Puma5603Dof, &options()).expect("designed");
    let t = &ex.trajectory;
    let h = 1e-5;
    for k in 1..20 {
        let time = t.duration() * k as f64 / 20.0;
        let (q_minus, qd_minus, _) = t.state(time - h);
        let (q_plus, qd_plus, _) = t.state(time + h);
        let (_, qd, qdd) = t.state(time);
        for j in 0..3 {
            let num_qd = (q_plus[j] - q_minus[j]) / (2.0 * h);
            let num_qdd = (qd_plus[j] - qd_minus[j]) / (2.0 * h);
            assert!((num_qd - qd[j]).abs() < 1e-7, "q̇{} at {time}: got {}, numeric {num_qd}", j + 1, qd[j]);
            assert!((num_qdd - qdd[j]).abs() < 1e-6, "q̈{} at {time}: got {}, numeric {num_qdd}", j + 1, qdd[j]);
        }
    }
}

#[test]
fn the_optimizer_lowers_the_condition_number_of_the_column_scaled_regressor() {
    let model = Puma5603Dof;
    let o = options();
    let ex = design_excitation(&model, &o).expect("designed");
    assert!(
        ex.condition_number < 0.9 * ex.initial_condition_number,
        "condition number {} from the random start {}",
        ex.condition_number,
        ex.initial_condition_number
    );
    // The cost's condition number (from the scaled Gram matrix) against a dense SVD of the stacked regressor.
    let layout = Layout::new(&model, &FrictionTerms::default());
    let points = o.points;
    let mut rows = Vec::new();
    let mut block = vec![0.0; 3 * layout.len()];
    for k in 0..points {
        let (q, qd, qdd) = ex.trajectory.state(k as f64 * ex.trajectory.period() / points as f64);
        layout.rows(&model, &q, &qd, &qdd, &mut block);
        rows.extend_from_slice(&block);
    }
    let mut w = DMatrix::from_row_slice(3 * points, layout.len(), &rows);
    for mut column in w.column_iter_mut() {
        let norm = column.norm();
        column /= norm;
    }
    let sv = w.svd(false, false).singular_values;
    let want = sv.max() / sv.min();
    let got = regressor_condition(&model, &layout, &ex.trajectory, points);
    assert!((got - want).abs() < 1e-6 * want, "condition number: Gram {got}, SVD {want}");
    assert!((ex.condition_number - want).abs() < 1e-6 * want, "reported {} vs {want}", ex.condition_number);
}

#[test]
fn the_csv_export_has_the_documented_columns() {
    let ex = design_excitation(&Puma5603Dof, &ExcitationOptions { iterations: 3, ..options() }).expect("designed");
    let mut out = Vec::new();
    write_motion_csv(&ex.trajectory, 0.01, &mut out).expect("written");
    let text = String::from_utf8(out).expect("UTF-8");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3"));
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|c| c.parse().expect("a number")).collect::<Vec<f64>>()).collect();
    assert_eq!(rows.len(), (ex.trajectory.duration() / 0.01).round() as usize + 1, "0 … duration every 10 ms");
    let row = &rows[137];
    let r = ex.trajectory.reference(row[0]);
    let want: Vec<f64> = r.q.iter().chain(&r.qd).chain(&r.qdd).copied().collect();
    assert_eq!(row[1..], want[..], "row 137 is the reference at t = {}", row[0]);
}

#[test]
fn invalid_options_are_errors() {
    let e = design_excitation(&Puma5603Dof, &ExcitationOptions { harmonics: 0, ..options() }).expect_err("0 harmonics");
    assert!(e.to_string().contains("harmonics"), "{e}");
    let bad = ExcitationOptions { acceleration_limits: [4.0, 0.0, 5.0], ..options() };
    let e = design_excitation(&Puma5603Dof, &bad).expect_err("zero acceleration limit");
    assert!(e.to_string().contains("joint 2") && e.to_string().contains("acceleration"), "{e}");
}
