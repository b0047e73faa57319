//! The URDF import options on the command line (`--off-chain`, `--lock`): a gripper's fingers locked where asked or
//! dropped, `eval --json` checked against the numeric Newton–Euler torques of the robot the library loads with the
//! same options, and every bad option ending with exit code 1 and a message naming it.

use std::collections::BTreeMap;

use symdyn::dynamics::rnea;
use symdyn::robot::Robot;
use symdyn::robot::urdf::{OffChain, UrdfOptions};

mod command;
use command::{TempDir, assert_fails_with, numbers, stderr, stdout, symdyn};

/// A 3-joint arm (revolute, revolute, prismatic) whose hand carries two prismatic fingers off the chain, limits
/// [0, 0.04] m; the chain ends at the hand, which is not a leaf, so every command names it with `--tip hand`.
const GRIPPER_ARM: &str = r#"<robot name="gripper_arm">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="50" velocity="2"/>
    <dynamics damping="0.4" friction="0.1"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.15 0 0.02"/><mass value="3"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0.3 0 0" rpy="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="30" velocity="2"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.12 0.01 0"/><mass value="2"/>
      <inertia ixx="0.005" ixy="0" ixz="0.0005" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="forearm"/><child link="hand"/><origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.6"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="finger1" type="prismatic">
    <parent link="hand"/><child link="finger1_link"/><origin xyz="0.08 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="finger1_link">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.2"/>
      <inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-5"/>
    </inertial>
  </link>
  <joint name="finger2" type="prismatic">
    <parent link="hand"/><child link="finger2_link"/><origin xyz="0.08 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="finger2_link">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.2"/>
      <inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-5"/>
    </inertial>
  </link>
</robot>
"#;

/// A state with every velocity and acceleration nonzero.
const Q: [f64; 3] = [0.4, -0.7, 0.05];
const QD: [f64; 3] = [0.9, -0.5, 0.2];
const QDD: [f64; 3] = [-1.2, 0.8, 0.6];

fn joined(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// The gripper arm written to a scratch directory; the directory lives as long as the returned guard.
fn gripper_file() -> (TempDir, String) {
    let dir = TempDir::new("urdf-options");
    let path = dir.file("gripper_arm.urdf");
    std::fs::write(&path, GRIPPER_ARM).expect("write the URDF");
    (dir, path)
}

/// Runs `eval PATH --tip hand --json` with `extra` options; returns the parsed object and stderr.
fn eval_json(path: &str, extra: &[&str]) -> (serde_json::Value, String) {
    let (q, qd, qdd) = (joined(&Q), joined(&QD), joined(&QDD));
    let mut args = vec!["eval", path, "--tip", "hand", "--q", &q, "--qd", &qd, "--qdd", &qdd, "--json"];
    args.extend_from_slice(extra);
    let out = symdyn(&args);
    assert!(out.status.success(), "eval {extra:?} failed:\n{}", stderr(&out));
    let value: serde_json::Value = serde_json::from_str(&stdout(&out))
        .unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}):\n{}", stdout(&out)));
    (value, stderr(&out))
}

/// The robot the library loads from `path` with the chain ending at the hand and the given off-chain treatment.
fn library_robot(path: &str, off_chain: OffChain, locks: &[(&str, f64)]) -> Robot {
    let lock_positions: BTreeMap<String, f64> = locks.iter().map(|(j, q)| (j.to_string(), *q)).collect();
    let options = UrdfOptions { base: None, tip: Some("hand".to_string()), off_chain, lock_positions };
    Robot::load_with(path, &options).expect("the gripper arm loads").0
}

/// Asserts that the JSON evaluation equals the numeric Newton–Euler model of `robot`: torque, gravity, Coriolis and
/// mass matrix, to 1e-9 relative to the largest entry.
fn assert_matches_rnea(value: &serde_json::Value, robot: &Robot, what: &str) {
    let tau = rnea::inverse_dynamics(robot, &Q, &QD, &QDD).expect("rnea");
    let gravity = rnea::gravity_torques(robot, &Q).expect("rnea gravity");
    let coriolis = rnea::coriolis_torques(robot, &Q, &QD).expect("rnea coriolis");
    let h = rnea::mass_matrix(robot, &Q).expect("rnea mass matrix");
    let mass: Vec<f64> = (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| h[(i, j)]).collect();
    let got_mass: Vec<f64> = value["mass_matrix"]
        .as_array()
        .expect("mass_matrix rows")
        .iter()
        .flat_map(|row| row.as_array().expect("a row").iter().map(|x| x.as_f64().expect("a number")))
        .collect();
    for (key, got, want) in [
        ("tau", numbers(value, "tau"), tau),
        ("gravity", numbers(value, "gravity"), gravity),
        ("coriolis", numbers(value, "coriolis"), coriolis),
        ("mass_matrix", got_mass, mass),
    ] {
        assert_close(&got, &want, &format!("{what}: {key}"));
    }
}

fn assert_close(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let rel = (g - w).abs() / scale;
        assert!(rel <= 1e-9, "{what}[{i}]: got {g}, want {w} (rel. err {rel:e} > 1e-9)");
    }
}

/// True when some entry differs by more than 1e-6 relative to the largest.
fn differ(a: &[f64], b: &[f64]) -> bool {
    let scale = a.iter().chain(b).fold(0.0_f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-6 * scale)
}

#[test]
fn eval_with_a_lock_position_matches_the_library_with_the_same_options() {
    let (_dir, path) = gripper_file();
    let (locked, err) = eval_json(&path, &["--lock", "finger1=0.02"]);
    assert_matches_rnea(&locked, &library_robot(&path, OffChain::Lock, &[("finger1", 0.02)]), "--lock finger1=0.02");
    // Each locked joint is reported on stderr, one line each.
    assert!(err.contains("joint `finger1` (off the chain, on link `hand`): locked at q = 0.02"), "stderr:\n{err}");
    assert!(err.contains("joint `finger2` (off the chain, on link `hand`): locked at q = 0"), "stderr:\n{err}");
    // The default locks finger1 at 0: the position given matters.
    let (default, _) = eval_json(&path, &[]);
    assert_matches_rnea(&default, &library_robot(&path, OffChain::Lock, &[]), "default");
    assert!(differ(&numbers(&locked, "tau"), &numbers(&default, "tau")), "--lock finger1=0.02 should change tau");
}

#[test]
fn eval_with_the_fingers_dropped_matches_the_library_and_differs_from_locked() {
    let (_dir, path) = gripper_file();
    let (dropped, err) = eval_json(&path, &["--off-chain", "drop"]);
    assert_matches_rnea(&dropped, &library_robot(&path, OffChain::Drop, &[]), "--off-chain drop");
    assert!(err.contains("joint `finger1` (off the chain, on link `hand`): dropped"), "stderr:\n{err}");
    let (locked, _) = eval_json(&path, &["--off-chain", "lock"]);
    assert_matches_rnea(&locked, &library_robot(&path, OffChain::Lock, &[]), "--off-chain lock");
    assert!(differ(&numbers(&dropped, "tau"), &numbers(&locked, "tau")), "dropping 0.4 kg of fingers changes tau");
    assert!(differ(&numbers(&dropped, "gravity"), &numbers(&locked, "gravity")), "and the gravity torques");
}

#[test]
fn lock_positions_outside_the_limits_are_clamped_and_repeated_options_combine() {
    let (_dir, path) = gripper_file();
    let (value, err) = eval_json(&path, &["--lock", "finger1=0.5", "--lock", " finger2 = 0.01 "]);
    assert!(err.contains("locked at q = 0.04 (0.5 clamped into [0, 0.04])"), "stderr:\n{err}");
    let robot = library_robot(&path, OffChain::Lock, &[("finger1", 0.04), ("finger2", 0.01)]);
    assert_matches_rnea(&value, &robot, "--lock finger1=0.5 --lock finger2=0.01");
}

#[test]
fn a_lock_position_for_an_unknown_joint_is_a_printed_warning() {
    let (_dir, path) = gripper_file();
    let (value, err) = eval_json(&path, &["--lock", "finger3=0.01"]);
    assert!(
        err.lines().any(|l| l.starts_with("warning: ")
            && l.contains("lock position for `finger3`: no such locked off-chain joint: ignored")),
        "stderr:\n{err}"
    );
    assert_matches_rnea(&value, &library_robot(&path, OffChain::Lock, &[]), "unknown joint ignored");
}

#[test]
fn malformed_lock_entries_are_errors_naming_the_entry() {
    let (_dir, path) = gripper_file();
    let cases: [(&str, &[&str]); 6] = [
        ("j1", &["--lock", "`j1`", "JOINT=VALUE"]),
        ("j1=", &["--lock", "`j1=`", "no position"]),
        ("=0.3", &["--lock", "`=0.3`", "no joint name"]),
        ("finger1=abc", &["--lock", "`finger1=abc`", "`abc` is not a number"]),
        ("finger1=nan", &["--lock", "`finger1=nan`", "not a finite number"]),
        ("finger1=0.01,finger2=0,finger1=0.02", &["--lock", "`finger1=0.02`", "joint `finger1` is given twice"]),
    ];
    for (entry, words) in cases {
        let out = symdyn(&["inspect", &path, "--tip", "hand", "--lock", entry]);
        assert_fails_with(&out, words);
    }
    // A joint given in two --lock options is a duplicate too.
    let out = symdyn(&["inspect", &path, "--tip", "hand", "--lock", "finger1=0", "--lock", "finger1=0.01"]);
    assert_fails_with(&out, &["`finger1=0.01`", "given twice"]);
}

#[test]
fn urdf_options_on_a_toml_description_are_errors() {
    let out = symdyn(&["inspect", "scara", "--lock", "q1=0"]);
    assert_fails_with(&out, &["--lock applies to URDF descriptions only", "`scara`"]);
    let out = symdyn(&["inspect", "scara", "--off-chain", "drop"]);
    assert_fails_with(&out, &["--off-chain applies to URDF descriptions only", "`scara`"]);
    let out = symdyn(&["params", "puma560", "--tip", "link6", "--off-chain", "lock"]);
    assert_fails_with(&out, &["--tip and --off-chain apply to URDF descriptions only", "`puma560`"]);
    // The built-in URDF description takes them.
    let out = symdyn(&["inspect", "puma560_urdf", "--off-chain", "drop", "--terms", "gravity"]);
    assert!(out.status.success(), "puma560_urdf --off-chain drop failed:\n{}", stderr(&out));
}

#[test]
fn lock_positions_with_dropped_joints_are_an_error() {
    let (_dir, path) = gripper_file();
    let out = symdyn(&["inspect", &path, "--tip", "hand", "--off-chain", "drop", "--lock", "finger1=0.01"]);
    assert_fails_with(&out, &["--lock", "--off-chain drop"]);
}

#[test]
fn help_states_the_default_treatment_of_joints_off_the_chain() {
    let out = symdyn(&["eval", "--help"]);
    assert!(out.status.success(), "eval --help failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in ["--off-chain", "--lock", "[default: lock, each at 0 clamped into its limits", "JOINT=VALUE"] {
        assert!(text.contains(word), "eval --help should contain `{word}`:\n{text}");
    }
}
