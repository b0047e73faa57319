//! Descriptions written the way the world writes them, through the paths that never expand the model: a 7-DOF URDF
//! with vendor-style rounding and residues, a 7-DOF URDF with general joint rotations and tilted axes, and TOML chains
//! of 12 and 20 mixed revolute/prismatic joints with general geometry. Each generated model equals the numeric
//! Newton–Euler recursion of the same description to 1e-10, and its closed-form base parameters agree with the
//! numeric reduction.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn::codegen::{CodegenOptions, build, generate};
use symdyn::dynamics::{NumericModel, rnea};
use symdyn::params::base_parameters;
use symdyn::robot::sampling::random_state;
use symdyn::robot::urdf::{UrdfOptions, from_urdf_str};
use symdyn::robot::{JointGeometry, Robot, Warning};

mod support;
use support::chains::chain_toml;
use support::graph_eval::{call, close};

fn urdf(file: &str, tip: Option<&str>) -> (Robot, Vec<Warning>) {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let options = UrdfOptions { tip: tip.map(str::to_string), ..Default::default() };
    from_urdf_str(&text, file, &options).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn chain(n: usize) -> Robot {
    Robot::from_toml_str(&chain_toml(n, n as u64), &format!("chain{n}.toml")).expect("the chain parses").0
}

/// Every generated function against the numeric Newton–Euler recursion (and the numeric regressor with `q̇_r ≠ q̇`)
/// at `states` random states; the closed-form base parameters against the numeric reduction.
fn check_model(robot: &Robot, states: usize) {
    let built = build(robot).unwrap_or_else(|e| panic!("{}: {e}", robot.name));
    let numeric = NumericModel::new(robot).unwrap();
    let n = robot.dof();
    let beta: Vec<f64> = built.grouping.parameters.iter().map(|p| p.value).collect();
    let none = vec![0.0; n];
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for k in 0..states {
        let [q, qd, qrd, qdd] = random_state(robot, &mut rng);
        let tag = |f: &str| format!("{}, state {k}: {f}", robot.name);
        let tau = call(&built, "inverse_dynamics", [&q, &qd, &qdd, &none, &none, &none]);
        close(&tau, &rnea::inverse_dynamics(robot, &q, &qd, &qdd).unwrap(), &tag("inverse dynamics"));
        let h = call(&built, "mass_matrix", [&q, &none, &none, &none, &none, &none]);
        let h_rnea = rnea::mass_matrix(robot, &q).unwrap();
        let h_rnea: Vec<f64> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| h_rnea[(i, j)]).collect();
        close(&h, &h_rnea, &tag("mass matrix"));
        let g = call(&built, "gravity_torques", [&q, &none, &none, &none, &none, &none]);
        close(&g, &rnea::gravity_torques(robot, &q).unwrap(), &tag("gravity"));
        let c = call(&built, "coriolis_matrix", [&q, &qd, &none, &none, &none, &none]);
        let cqd: Vec<f64> = (0..n).map(|i| (0..n).map(|j| c[i * n + j] * qd[j]).sum()).collect();
        close(&cqd, &rnea::coriolis_torques(robot, &q, &qd).unwrap(), &tag("C(q, q̇) q̇"));
        let y = call(&built, "slotine_li_regressor", [&q, &qd, &none, &qrd, &qdd, &none]);
        let b = beta.len();
        let yb: Vec<f64> = (0..n).map(|i| (0..b).map(|j| y[i * b + j] * beta[j]).sum()).collect();
        let full = numeric.slotine_li_regressor(&q, &qd, &qrd, &qdd).unwrap();
        let ypi: Vec<f64> =
            full.iter().map(|row| row.iter().zip(&numeric.parameters).map(|(a, p)| a * p).sum()).collect();
        close(&yb, &ypi, &tag("Y_b β against Y π"));
        let back = call(&built, "forward_dynamics", [&q, &qd, &none, &none, &none, &tau]);
        close(&back, &qdd, &tag("forward dynamics of the inverse dynamics"));
    }
    let base = base_parameters(&numeric, robot).unwrap();
    assert!(base.agree(), "{}: closed forms and numeric reduction disagree: {:?}", robot.name, base.agreement.notes);
}

#[test]
fn vendor_rounding_is_exact_where_it_is_rounding_and_as_written_elsewhere() {
    let (robot, warnings) = urdf("arm7_vendor.urdf", Some("link7"));
    assert_eq!(robot.dof(), 7);
    let snapped: Vec<&Warning> = warnings.iter().filter(|w| w.message.contains("taken as exact")).collect();
    assert_eq!(snapped.len(), 1, "one report of the numbers taken as exact: {warnings:?}");
    let report = &snapped[0].message;
    assert!(report.contains("joint `joint2` origin rpy[0] -1.57079632679 → −π/2"), "{report}");
    assert!(report.contains("joint `joint4` origin xyz[2] 6.12323e-17 → 0"), "{report}");
    assert!(report.contains("joint `joint5` axis[0] 6.12323e-17 → 0"), "{report}");
    assert!(!report.contains("1.5708 "), "1.5708 is a different angle, used as written: {report}");
    // Joint 2's twist is exact: its origin rotation has exact zeros and ones.
    let rotation = |j: usize| match &robot.joints[j].geometry {
        JointGeometry::Frame { origin, .. } => origin.rotation,
        other => panic!("a URDF joint has a frame, not {other:?}"),
    };
    assert_eq!(rotation(1), [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]);
    // Joint 4's 1.5708 is not a right angle: cos 1.5708 = −3.67e-6 stays in the model.
    let as_written: f64 = "1.5708".parse().unwrap();
    assert_eq!(rotation(3)[1][1], as_written.cos());
    assert!(rotation(3)[1][1] != 0.0);
    check_model(&robot, 100);
    // Nothing is left at the size of a residue in the generated code.
    let generated = generate(&robot, &CodegenOptions::default()).unwrap();
    assert_eq!(generated.stats.largest_dropped, None);
}

#[test]
fn general_joint_rotations_and_tilted_axes() {
    let (robot, warnings) = urdf("arm7_general.urdf", None);
    assert_eq!(robot.dof(), 7);
    assert!(warnings.iter().all(|w| !w.message.contains("taken as exact")), "{warnings:?}");
    check_model(&robot, 100);
}

#[test]
fn a_chain_of_12_mixed_joints_with_general_geometry() {
    check_model(&chain(12), 100);
}

#[test]
fn a_chain_of_20_mixed_joints_with_general_geometry() {
    check_model(&chain(20), 100);
}

/// A residue far below the chain's length scale is dropped from the generated code, reported, and the model still
/// equals the recursion of the description as written.
#[test]
fn negligible_constants_are_dropped_and_reported() {
    let text = chain_toml(4, 4).replacen("d = ", "d = 3e-15 # ", 1).replacen("# ", "\n# ", 1);
    let (robot, _) = Robot::from_toml_str(&text, "residue.toml").unwrap();
    let generated = generate(&robot, &CodegenOptions::default()).unwrap();
    let dropped = generated.stats.largest_dropped.clone().expect("the residue is dropped");
    assert!(dropped.relative > 0.0 && dropped.relative <= symdyn::codegen::NEGLIGIBLE, "{dropped:?}");
    assert!(dropped.place.contains("translation of joint"), "{dropped:?}");
    check_model(&robot, 20);
    // Without the residue nothing is dropped.
    let (clean, _) = Robot::from_toml_str(&chain_toml(4, 4), "clean.toml").unwrap();
    assert_eq!(generate(&clean, &CodegenOptions::default()).unwrap().stats.largest_dropped, None);
}

/// A TOML twist written to 12 digits is a right angle and said so; one written to 5 digits is a different angle.
#[test]
fn toml_angles_rounded_in_the_last_digits_are_exact_and_reported() {
    let two_link = |alpha: &str| {
        format!(
            "name = \"two\"\nconvention = \"standard\"\n\n[[joint]]\ntype = \"revolute\"\na = 0.3\nalpha = {alpha}\nd = 0.1\n\
             [joint.link]\nmass = 1.0\ncom = [0.1, 0.0, 0.0]\ninertia = {{ about = \"com\", xx = 0.01, yy = 0.01, zz = 0.01 }}\n\n\
             [[joint]]\ntype = \"revolute\"\na = 0.2\nalpha = 0.0\nd = 0.0\n\
             [joint.link]\nmass = 1.0\ncom = [0.1, 0.0, 0.0]\ninertia = {{ about = \"com\", xx = 0.01, yy = 0.01, zz = 0.01 }}\n"
        )
    };
    let (rounded, warnings) = Robot::from_toml_str(&two_link("1.57079632679"), "rounded.toml").unwrap();
    let report: Vec<&Warning> = warnings.iter().filter(|w| w.message.contains("taken as exactly π/2")).collect();
    assert_eq!(report.len(), 1, "{warnings:?}");
    assert!(report[0].message.contains("joint 1 (`q1`): alpha = 1.57079632679"), "{}", report[0]);
    let (exact, _) = Robot::from_toml_str(&two_link("\"pi/2\""), "exact.toml").unwrap();
    let (five, warnings) = Robot::from_toml_str(&two_link("1.5708"), "five.toml").unwrap();
    assert!(warnings.iter().all(|w| !w.message.contains("taken as exactly")), "{warnings:?}");
    let (q, qd, qdd) = ([0.4, -0.3], [0.7, 0.2], [0.1, -0.5]);
    let tau = |r: &Robot| rnea::inverse_dynamics(r, &q, &qd, &qdd).unwrap();
    assert_eq!(tau(&rounded), tau(&exact), "the rounded right angle is the exact one");
    assert!(tau(&five) != tau(&exact), "1.5708 is used as written");
    check_model(&rounded, 10);
    check_model(&five, 10);
}
