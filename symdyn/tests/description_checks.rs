//! The checks of every number a description holds: URDF values not finite, overflowing or of the wrong length are
//! errors naming the link or joint, the element and attribute, the line and the column; malformed XML names its line
//! and column; TOML fixed-length arrays must have their length; symbol names the printed model uses are reserved;
//! numbers beyond `MAX_MAGNITUDE` are refused; a robot name that gives no Rust type name says so.

use symdyn::codegen::{CodegenError, CodegenOptions, generate};
use symdyn::robot::toml_format::reserved_symbol;
use symdyn::robot::urdf::{UrdfOptions, from_urdf_str};
use symdyn::robot::{DescriptionError, Robot};

const ARM: &str = r#"<robot name="arm2">
  <link name="base"/>
  <link name="l1">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="3" effort="50"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
</robot>
"#;

const TWO_LINK: &str = r#"name = "two_link"
convention = "standard"
gravity = [0.0, 0.0, -9.81]

[[joint]]
type = "revolute"
a = 0.5
alpha = 0.0
d = 0.0

[joint.link]
mass = 2.0
com = [-0.25, 0.0, 0.0]
inertia = { about = "com", xx = 0.01, yy = 0.05, zz = 0.05 }

[[joint]]
type = "revolute"
a = 0.4
alpha = 0.0
d = 0.0
position_limits = [-2.5, 2.5]

[joint.link]
mass = 1.0
com = [-0.2, 0.0, 0.0]
inertia = { about = "com", xx = 0.005, yy = 0.02, zz = 0.02 }
"#;

fn urdf_error(from: &str, to: &str) -> String {
    assert!(ARM.contains(from), "`{from}`");
    match from_urdf_str(&ARM.replacen(from, to, 1), "arm.urdf", &UrdfOptions::default()) {
        Ok(_) => panic!("`{to}` accepted"),
        Err(DescriptionError::Urdf { message, .. }) => message,
        Err(other) => panic!("want a URDF error, got {other:?}"),
    }
}

fn toml_error(from: &str, to: &str) -> String {
    assert!(TWO_LINK.contains(from), "`{from}`");
    match Robot::from_toml_str(&TWO_LINK.replacen(from, to, 1), "r.toml") {
        Ok(_) => panic!("`{to}` accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_unmutated_descriptions_load() {
    from_urdf_str(ARM, "arm.urdf", &UrdfOptions::default()).expect("ARM loads");
    Robot::from_toml_str(TWO_LINK, "r.toml").expect("TWO_LINK loads");
}

#[test]
fn urdf_numbers_that_are_not_finite_name_the_element_and_the_position() {
    let cases = [
        (
            "<origin xyz=\"0 0 0.3\"",
            "<origin xyz=\"NaN 0 0.3\"",
            "joint \"elbow\": <origin xyz>: entry 1 of `NaN 0 0.3`: `NaN` is not a finite number (line 13, column 13)",
        ),
        (
            "rpy=\"0 0 0\"/>\n    <axis",
            "rpy=\"0 inf 0\"/>\n    <axis",
            "joint \"elbow\": <origin rpy>: entry 2 of `0 inf 0`: `inf` is not a finite number (line 13, column 27)",
        ),
        ("<mass value=\"2.0\"/>", "<mass value=\"1e400\"/>", "link \"l1\": <inertial><mass value>: `1e400` overflows"),
        ("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 -nan\"/>", "joint \"elbow\": <axis xyz>: entry 3 of `0 0 -nan`"),
        ("ixy=\"0\"", "ixy=\"Infinity\"", "link \"l1\": <inertial><inertia ixy>: `Infinity` is not a finite number"),
        ("<origin xyz=\"0.1 0 0\"", "<origin xyz=\"0.1 NaN 0\"", "link \"l1\": <inertial><origin xyz>: entry 2"),
        ("lower=\"-2\"", "lower=\"-inf\"", "joint \"elbow\": <limit lower>: `-inf` is not a finite number"),
        ("velocity=\"3\"", "velocity=\"nan\"", "joint \"elbow\": <limit velocity>"),
        ("damping=\"0.1\"", "damping=\"NaN\"", "joint \"elbow\": <dynamics damping>"),
        ("friction=\"0.2\"", "friction=\"1e999\"", "joint \"elbow\": <dynamics friction>: `1e999` overflows"),
        (
            "<mass value=\"2.0\"/>",
            "<mass value=\"1e300\"/>",
            "link \"l1\": <inertial><mass value>: `1e300` is too large",
        ),
    ];
    for (from, to, want) in cases {
        let message = urdf_error(from, to);
        assert!(message.starts_with(want), "{to}: got `{message}`, want `{want}…`");
    }
}

#[test]
fn urdf_vectors_need_their_length_and_values_their_form() {
    let message = urdf_error("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1 0\"/>");
    assert!(message.starts_with("joint \"elbow\": <axis xyz>: `0 0 1 0` has 4 numbers, want 3 numbers"), "{message}");
    let message = urdf_error("<mass value=\"2.0\"/>", "<mass value=\"\"/>");
    assert!(message.starts_with("link \"l1\": <inertial><mass value>: `` has nothing, want one number"), "{message}");
    let message = urdf_error("<mass value=\"2.0\"/>", "<mass value=\"2,0\"/>");
    assert!(message.starts_with("link \"l1\": <inertial><mass value>: `2,0` is not a number"), "{message}");
    let message = urdf_error("type=\"revolute\"", "type=\"Revolute\"");
    assert!(message.starts_with("joint \"elbow\": <joint type>: `Revolute` is not a URDF joint type"), "{message}");
    let message = urdf_error("    <child link=\"l1\"/>\n", "");
    assert!(
        message.starts_with("joint \"elbow\": <joint>: has no `<child>`") && message.ends_with("(line 10, column 3)")
    );
    let message = urdf_error("<parent link=\"base\"/>", "<parent/>");
    assert!(message.starts_with("joint \"elbow\": <parent>: the attribute `link` is missing"), "{message}");
}

#[test]
fn malformed_urdf_names_line_and_column() {
    let message = urdf_error("    </inertial>\n", "    </inertia>\n");
    assert!(message.starts_with("malformed URDF: ") && message.contains("at line 8, column "), "{message}");
    let message = urdf_error("<link name=\"l1\">", "<link name=\"l1\" name=\"l2\">");
    assert!(message.ends_with("attribute `name` is given twice at line 3, column 19"), "{message}");
}

#[test]
fn toml_arrays_need_their_exact_length() {
    let message = toml_error("com = [-0.25, 0.0, 0.0]", "com = [-0.25, 0.0, 0.0, 1.0]");
    assert_eq!(
        message,
        "r.toml: joint 1 (`q1`), field `link.com`: must have exactly 3 entries [x, y, z] (m, link frame), got 4"
    );
    let message = toml_error("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -9.81, 0.0]");
    assert_eq!(message, "r.toml: field `gravity`: must have exactly 3 entries [x, y, z] (m/s², base frame), got 4");
    let message = toml_error("position_limits = [-2.5, 2.5]", "position_limits = [-2.5, 2.5, 3.0]");
    assert_eq!(
        message,
        "r.toml: joint 2 (`q2`), field `position_limits`: must have exactly 2 entries [lower, upper], got 3"
    );
    let message = toml_error("com = [-0.2, 0.0, 0.0]", "com = []");
    assert!(message.contains("joint 2") && message.contains("got 0"), "{message}");
}

#[test]
fn toml_numbers_beyond_the_largest_magnitude_are_refused() {
    let message = toml_error("mass = 2.0", "mass = 1e300");
    assert!(message.contains("joint 1") && message.contains("link.mass") && message.contains("1e30"), "{message}");
    let message = toml_error("a = 0.4", "a = -1e31");
    assert!(message.contains("joint 2") && message.contains("field `a`"), "{message}");
}

#[test]
fn a_byte_order_mark_is_not_part_of_a_toml_text() {
    let (robot, _) = Robot::from_toml_str(&format!("\u{feff}{TWO_LINK}"), "r.toml").expect("loads");
    assert_eq!(robot.name, "two_link");
    let (robot, _) = Robot::from_toml_str(&TWO_LINK.replace('\n', "\r\n"), "r.toml").expect("CRLF loads");
    assert_eq!(robot.dof(), 2);
}

#[test]
fn symbol_names_the_printed_model_uses_are_reserved() {
    for name in [
        "S2", "C1", "q3", "qd1", "qdd2", "qrd1", "qrdd4", "sgn1", "p3", "s1", "M2", "XX3", "MZ1", "IA1", "FV2", "FC1",
        "FO3", "ZZR1", "MXR2", "pi", "PI",
    ] {
        assert!(reserved_symbol(name).is_some(), "`{name}` is not reserved");
    }
    for name in ["a2", "d3", "l1", "g_z", "S", "q", "Sx2", "len_S2", "M", "d_3"] {
        assert_eq!(reserved_symbol(name), None, "`{name}`");
    }
    let message = toml_error("a = 0.4", "a = { symbol = \"S2\", value = 0.4 }");
    assert!(
        message.starts_with(
            "r.toml: joint 2 (`q2`), field `a`: symbol name `S2` is reserved: the model printer writes \
             sin q2 as `S2`"
        ),
        "{message}"
    );
}

#[test]
fn a_robot_name_that_is_no_type_name_says_where_it_comes_from() {
    let (robot, _) = Robot::from_toml_str(&TWO_LINK.replace("\"two_link\"", "\"self\""), "r.toml").expect("loads");
    match generate(&robot, &CodegenOptions::default()) {
        Err(e @ CodegenError::RobotNameNotAType { .. }) => {
            let text = e.to_string();
            assert!(text.contains("robot name `self`") && text.contains("`Self`"), "{text}");
        }
        other => panic!("want RobotNameNotAType, got {:?}", other.map(|g| g.type_name)),
    }
    let options = CodegenOptions { type_name: Some("SelfArm".into()), ..CodegenOptions::default() };
    assert_eq!(generate(&robot, &options).expect("another type name").type_name, "SelfArm");
}
