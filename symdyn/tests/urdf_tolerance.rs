//! URDF tolerance: the arm of `data/urdf/arm3.urdf` written as vendors write it (meshes with odd scales,
//! materials with an empty `<texture />`, gazebo extensions, transmissions, ros2_control, unknown tags, safety
//! controllers, comments, processing instructions, namespaced attributes, limits without effort) loads to the same
//! model as the file with the dynamics only; malformed XML is an error naming the problem and its line.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::dynamics::rnea::inverse_dynamics;
use symdyn::robot::urdf::{UrdfOptions, from_urdf_str};
use symdyn::robot::{DescriptionError, Drive, JointKind, Robot, Warning};

/// The arm with links' inertials and joints only: the model every other file must give.
const DYNAMICS_ONLY: &str = include_str!("data/urdf/arm3.urdf");
const VISUAL_COLLISION: &str = include_str!("data/urdf/arm3_visual_collision.urdf");
const MATERIALS: &str = include_str!("data/urdf/arm3_materials.urdf");
const GAZEBO: &str = include_str!("data/urdf/arm3_gazebo.urdf");
const TRANSMISSION: &str = include_str!("data/urdf/arm3_transmission.urdf");
const ROS2_CONTROL: &str = include_str!("data/urdf/arm3_ros2_control.urdf");
const UNKNOWN_TAGS: &str = include_str!("data/urdf/arm3_unknown_tags.urdf");
const COMMENTS: &str = include_str!("data/urdf/arm3_comments.urdf");
const NO_EFFORT: &str = include_str!("data/urdf/arm3_no_effort.urdf");
const VENDOR: &str = include_str!("data/urdf/arm3_vendor.urdf");

/// The arm ends at the flange; the two fingers hang off it and are locked.
fn options() -> UrdfOptions {
    UrdfOptions { tip: Some("flange".to_string()), ..Default::default() }
}

fn load(text: &str, file: &str) -> (Robot, Vec<Warning>) {
    match from_urdf_str(text, file, &options()) {
        Ok(r) => r,
        Err(e) => panic!("{file}: import failed: {e}"),
    }
}

/// The message of an import that must fail.
fn load_error(text: &str) -> String {
    match from_urdf_str(text, "bad.urdf", &options()) {
        Ok((robot, _)) => panic!("import succeeded with {} joints, want an error", robot.dof()),
        Err(DescriptionError::Urdf { file, message }) => {
            assert_eq!(file, "bad.urdf");
            message
        }
        Err(other) => panic!("want a Urdf error, got {other:?}"),
    }
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}` is not in the text"));
    text[..at].matches('\n').count() + 1
}

fn messages(warnings: &[Warning]) -> Vec<&str> {
    warnings.iter().map(|w| w.message.as_str()).collect()
}

/// Seeded states (q within the limits, q̇, q̈) at which torques are compared.
fn states(robot: &Robot) -> Vec<[Vec<f64>; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    (0..6)
        .map(|_| {
            let q = robot.joints.iter().map(|j| rng.random_range(j.limits.position.0..=j.limits.position.1)).collect();
            let qd = (0..robot.dof()).map(|_| rng.random_range(-1.0..=1.0)).collect();
            let qdd = (0..robot.dof()).map(|_| rng.random_range(-2.0..=2.0)).collect();
            [q, qd, qdd]
        })
        .collect()
}

/// `text` (named `file`) loads to the model of the dynamics-only file: the same joints and links, the same robot
/// (geometry, inertia, drives, limits), the same warnings and the same inverse dynamics.
fn assert_same_model_as_dynamics_only(text: &str, file: &str) {
    let (want, want_warnings) = load(DYNAMICS_ONLY, "arm3.urdf");
    let (got, got_warnings) = load(text, file);
    let names = |r: &Robot| r.joints.iter().map(|j| (j.name.clone(), j.link_name.clone())).collect::<Vec<_>>();
    assert_eq!(got.dof(), want.dof(), "{file}: joint count");
    assert_eq!(names(&got), names(&want), "{file}: joint and link names");
    assert_eq!(got, want, "{file}: the model differs from arm3.urdf");
    assert_eq!(messages(&got_warnings), messages(&want_warnings), "{file}: warnings");
    assert!(got_warnings.iter().all(|w| w.file == file), "{file}: warnings name another file");
    for [q, qd, qdd] in states(&want) {
        let tau_got = inverse_dynamics(&got, &q, &qd, &qdd).expect("inverse dynamics of the tolerant file");
        let tau_want = inverse_dynamics(&want, &q, &qd, &qdd).expect("inverse dynamics of arm3.urdf");
        for (k, (g, w)) in tau_got.iter().zip(&tau_want).enumerate() {
            assert!(
                (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "{file}: tau[{k}] at q {q:?}, qd {qd:?}, qdd {qdd:?}: got {g}, want {w}"
            );
        }
    }
}

#[test]
fn the_dynamics_only_file_gives_the_arm_it_describes() {
    // Guards the comparisons below: a prefilter that dropped <dynamics>, <limit> or the fingers' inertials from
    // every file would still make all files agree.
    let (robot, warnings) = load(DYNAMICS_ONLY, "arm3.urdf");
    let joints: Vec<(&str, &str, JointKind)> =
        robot.joints.iter().map(|j| (j.name.as_str(), j.link_name.as_str(), j.kind)).collect();
    assert_eq!(
        joints,
        [
            ("shoulder_pan", "shoulder", JointKind::Revolute),
            ("shoulder_lift", "upper_arm", JointKind::Revolute),
            ("forearm_slide", "forearm", JointKind::Prismatic),
        ]
    );
    let drives: Vec<Drive> = robot.joints.iter().map(|j| j.drive.clone()).collect();
    let want_drives =
        [(0.8, 1.5), (0.6, 1.1), (20.0, 4.0)].map(|(viscous, coulomb)| Drive { viscous, coulomb, ..Drive::default() });
    assert_eq!(drives, want_drives, "damping and friction of <dynamics>");
    let limits: Vec<((f64, f64), f64)> = robot.joints.iter().map(|j| (j.limits.position, j.limits.velocity)).collect();
    assert_eq!(limits, [((-2.9, 2.9), 2.1), ((-1.9, 1.9), 2.1), ((0.0, 0.25), 0.4)]);
    let masses: Vec<f64> = robot.joints.iter().map(|j| j.inertia.mass()).collect();
    let want_masses = [3.2, 2.6, 1.4 + 0.6 + 0.05 + 0.05];
    for (k, (g, w)) in masses.iter().zip(want_masses).enumerate() {
        assert!((g - w).abs() < 1e-12, "link {k} mass (forearm with flange and fingers): got {g}, want {w}");
    }
    assert_eq!(
        messages(&warnings),
        [
            "joint `finger_left_joint` (off the chain, on link `flange`): locked at q = 0; link `finger_left` merged \
             into link `forearm`",
            "joint `finger_right_joint` (off the chain, on link `flange`): locked at q = 0; link `finger_right` \
             merged into link `forearm`",
        ]
    );
    let tau = inverse_dynamics(&robot, &[0.3, -0.4, 0.1], &[0.2, 0.1, -0.1], &[0.0; 3]).expect("inverse dynamics");
    assert!(tau.iter().all(|t| t.abs() > 1e-3), "every joint carries a load: {tau:?}");
}

#[test]
fn the_vendor_files_are_rejected_by_urdf_rs_alone() {
    // Without the prefilter these files do not load (an empty <texture />, a one-number mesh scale, a safety
    // controller without k_velocity, `--` in a comment, …); the gazebo, transmission, ros2_control and
    // no-effort files happen to load, and must keep loading.
    for (file, text) in [
        ("arm3_visual_collision.urdf", VISUAL_COLLISION),
        ("arm3_materials.urdf", MATERIALS),
        ("arm3_unknown_tags.urdf", UNKNOWN_TAGS),
        ("arm3_comments.urdf", COMMENTS),
        ("arm3_vendor.urdf", VENDOR),
    ] {
        assert!(urdf_rs::read_from_string(text).is_err(), "{file}: urdf-rs alone accepts it");
    }
    assert!(urdf_rs::read_from_string(DYNAMICS_ONLY).is_ok(), "arm3.urdf: urdf-rs alone rejects it");
}

#[test]
fn visuals_and_collisions_with_meshes_and_odd_scales_are_ignored() {
    assert_same_model_as_dynamics_only(VISUAL_COLLISION, "arm3_visual_collision.urdf");
}

#[test]
fn materials_with_or_without_color_and_an_empty_texture_are_ignored() {
    assert_same_model_as_dynamics_only(MATERIALS, "arm3_materials.urdf");
}

#[test]
fn gazebo_extensions_at_any_level_are_ignored() {
    // Among them a <joint> and a <link> inside <gazebo>: not joints or links of the robot.
    assert_same_model_as_dynamics_only(GAZEBO, "arm3_gazebo.urdf");
}

#[test]
fn ros1_transmissions_are_ignored() {
    assert_same_model_as_dynamics_only(TRANSMISSION, "arm3_transmission.urdf");
}

#[test]
fn ros2_control_blocks_are_ignored() {
    assert_same_model_as_dynamics_only(ROS2_CONTROL, "arm3_ros2_control.urdf");
}

#[test]
fn unknown_tags_safety_controllers_and_calibrations_are_ignored() {
    // Also a <dynamics> misplaced inside <axis>: not the joint's dynamics (urdfdom reads only the joint's child).
    assert_same_model_as_dynamics_only(UNKNOWN_TAGS, "arm3_unknown_tags.urdf");
}

#[test]
fn comments_processing_instructions_and_namespaced_attributes_are_ignored() {
    assert_same_model_as_dynamics_only(COMMENTS, "arm3_comments.urdf");
}

#[test]
fn limits_without_effort_load() {
    assert_same_model_as_dynamics_only(NO_EFFORT, "arm3_no_effort.urdf");
    // The effort is not read at all, so an unusable one does not matter either.
    let unusable = DYNAMICS_ONLY.replace(r#"effort="150""#, r#"effort="${max_effort}""#);
    assert_ne!(unusable, DYNAMICS_ONLY);
    assert_same_model_as_dynamics_only(&unusable, "unusable_effort.urdf");
}

#[test]
fn a_vendor_file_with_everything_loads_to_the_dynamics_only_model() {
    assert_same_model_as_dynamics_only(VENDOR, "arm3_vendor.urdf");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/urdf/arm3_vendor.urdf");
    let (from_file, _) = match Robot::load(path, None, Some("flange")) {
        Ok(r) => r,
        Err(e) => panic!("{path}: {e}"),
    };
    assert_eq!(from_file, load(DYNAMICS_ONLY, "arm3.urdf").0, "Robot::load of {path}");
}

#[test]
fn urdf_1_1_quaternions_and_1_2_accelerations_are_kept() {
    // Rz(0.3) as quat_xyzw (URDF 1.1) and an acceleration limit (URDF 1.2) reach the model through the prefilter.
    let half = 0.15f64;
    let versioned = DYNAMICS_ONLY.replace(r#"<robot name="arm3">"#, r#"<robot name="arm3" version="1.2">"#).replace(
        r#"<origin xyz="0.01 -0.02 0.08" rpy="0 0 0.3"/>"#,
        &format!(r#"<origin xyz="0.01 -0.02 0.08" quat_xyzw="0 0 {} {}"/>"#, half.sin(), half.cos()),
    );
    let with_acceleration = versioned.replace(
        r#"<limit lower="0" upper="0.25" effort="300" velocity="0.4"/>"#,
        r#"<limit lower="0" upper="0.25" effort="300" velocity="0.4" acceleration="1.5"/>"#,
    );
    let with_visuals = with_acceleration.replace(
        "  </link>\n",
        "    <visual><geometry><mesh filename=\"package://x/y.dae\" scale=\"1\"/></geometry></visual>\n  </link>\n",
    );
    assert_ne!(with_visuals, with_acceleration);
    let (got, _) = load(&with_visuals, "arm3_1_2.urdf");
    let (want, _) = load(DYNAMICS_ONLY, "arm3.urdf");
    assert_eq!(got.joints[2].limits.acceleration, Some(1.5), "acceleration of forearm_slide");
    assert_eq!(want.joints[2].limits.acceleration, None);
    assert_eq!(got.joints[1], want.joints[1], "shoulder_lift");
    let (g, w) = (got.joints[0].inertia.0, want.joints[0].inertia.0);
    for (k, (a, b)) in g.iter().zip(&w).enumerate() {
        assert!((a - b).abs() < 1e-12, "shoulder inertia parameter {k}: got {a}, want {b}");
    }
}

#[test]
fn dynamics_requirements_still_apply_in_a_vendor_file() {
    // The prefilter keeps what the model reads, with its checks: URDF 1.0 requires the velocity of a <limit>,
    // and a joint type must be known.
    let no_velocity = VENDOR.replace(
        r#"<limit lower="0" upper="0.25" effort="300" velocity="0.4"/>"#,
        r#"<limit lower="0" upper="0.25" effort="300"/>"#,
    );
    assert_ne!(no_velocity, VENDOR);
    let message = load_error(&no_velocity);
    assert!(message.contains("<limit>") && message.contains("`velocity` is missing"), "{message}");
    let ball = VENDOR.replace(r#"type="prismatic">"#, r#"type="ball">"#);
    let message = load_error(&ball);
    assert!(message.contains("<joint type>") && message.contains("`ball` is not a URDF joint type"), "{message}");
    let bad_mass = VENDOR.replace(r#"<mass value="2.6"/>"#, r#"<mass value="2,6"/>"#);
    let message = load_error(&bad_mass);
    assert!(message.contains("<inertial><mass value>") && message.contains("`2,6` is not a number"), "{message}");
}

#[test]
fn malformed_xml_is_an_error_naming_the_problem_and_its_line() {
    // A mismatched end tag.
    let mismatched = VENDOR.replacen("    </inertial>\n", "    </inertia>\n", 1);
    let message = load_error(&mismatched);
    let line = line_of(VENDOR, "    </inertial>\n");
    assert!(
        message.starts_with("malformed URDF: ")
            && message.contains("expected `</inertial>`, but `</inertia>` was found")
            && message.contains(&format!(" at line {line}, column ")),
        "{message} (want line {line})"
    );

    // A file cut short: the innermost open element is named with the line of its start tag.
    let cut = &VENDOR[..VENDOR.find("<mass value=\"3.2\"/>").expect("shoulder mass")];
    let message = load_error_line(cut);
    assert_eq!(
        message,
        format!(
            "malformed URDF: start tag `<inertial>` at line {} is not closed before the end of the file",
            line_of(VENDOR, "<inertial>\n      <origin xyz=\"0.01 -0.02 0.08\"")
        )
    );

    // Broken attributes are broken XML also inside elements the model does not read.
    let unquoted = VENDOR.replace(
        r#"<plugin name="gazebo_ros2_control" filename="libgazebo_ros2_control.so">"#,
        r#"<plugin name=gazebo_ros2_control filename="libgazebo_ros2_control.so">"#,
    );
    assert_ne!(unquoted, VENDOR);
    let message = load_error_line(&unquoted);
    assert_eq!(
        message,
        format!(
            "malformed URDF: in `<plugin>`: an attribute value must be enclosed in `\"` or `'` at line {}",
            line_of(VENDOR, r#"<plugin name="gazebo_ros2_control""#)
        )
    );
    let twice = VENDOR.replace(r#"<link name="forearm">"#, "<link name=\"forearm\"\n        name=\"forearm2\">");
    let message = load_error_line(&twice);
    assert_eq!(
        message,
        format!(
            "malformed URDF: in `<link>`: attribute `name` is given twice at line {}",
            line_of(VENDOR, r#"<link name="forearm">"#) + 1
        )
    );

    // An entity that XML does not define, in a value the model reads.
    let entity = VENDOR.replace(r#"<mass value="1.4"/>"#, r#"<mass value="&mass_forearm;"/>"#);
    let message = load_error(&entity);
    assert!(
        message.starts_with("malformed URDF: attribute `value` of `<mass>`: ")
            && message.contains("mass_forearm")
            && message.contains(&format!(" at line {}, column ", line_of(VENDOR, r#"<mass value="1.4"/>"#))),
        "{message}"
    );

    // A comment that is never closed (one closed later would swallow the elements up to its end instead).
    let comment = VENDOR.replace("</robot>", "<!-- </robot>");
    let message = load_error(&comment);
    assert!(
        message.starts_with("malformed URDF: syntax error: ")
            && message.contains("comment")
            && message.contains(&format!(" at line {}, column ", line_of(VENDOR, "</robot>"))),
        "{message}"
    );
}

#[test]
fn a_document_that_is_not_one_robot_is_an_error() {
    assert_eq!(load_error_line(""), "malformed URDF: no `<robot>` element");
    assert_eq!(load_error_line("<?xml version=\"1.0\"?>\n<!-- nothing -->\n"), "malformed URDF: no `<robot>` element");
    assert_eq!(
        load_error_line("<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n  <model name=\"arm3\"/>\n</sdf>\n"),
        "malformed URDF: the root element is `<sdf>`, not `<robot>`, at line 2"
    );
    let second = format!("{DYNAMICS_ONLY}<robot name=\"again\"/>\n");
    assert_eq!(
        load_error_line(&second),
        format!(
            "malformed URDF: a second root element `<robot>` after the end of `<robot>` at line {}",
            DYNAMICS_ONLY.lines().count() + 1
        )
    );
    let trailing = format!("{DYNAMICS_ONLY}\n  end of file\n");
    assert_eq!(
        load_error_line(&trailing),
        format!("malformed URDF: text outside the `<robot>` element at line {}", DYNAMICS_ONLY.lines().count() + 2)
    );
    // A byte-order mark is not text.
    let bom = format!("\u{feff}{DYNAMICS_ONLY}");
    assert_same_model_as_dynamics_only(&bom, "bom.urdf");
}

/// A message without the `, column N` of its position (the tests here compare lines).
fn without_column(message: &str) -> String {
    match message.find(", column ") {
        Some(at) => {
            let rest = &message[at + ", column ".len()..];
            let digits = rest.chars().take_while(char::is_ascii_digit).count();
            format!("{}{}", &message[..at], &rest[digits..])
        }
        None => message.to_string(),
    }
}

/// The message of a load that must fail, without the column of its position.
fn load_error_line(text: &str) -> String {
    without_column(&load_error(text))
}
