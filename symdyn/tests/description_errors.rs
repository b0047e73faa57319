//! TOML descriptions: every bad input gives the right error naming the place; published data loads with warnings;
//! the shipped PUMA 560 and Panda files load with the values of their sources.

use symdyn::robot::{DescriptionError, DhConvention, Geom, JointGeometry, JointKind, Robot, Warning};

const FILE: &str = "test.toml";

/// A two-joint robot; `joint2` is the body of the second `[[joint]]` table (its link and drive tables included), so
/// that errors must name joint 2 and not joint 1.
fn two_joints(header: &str, joint2: &str) -> String {
    format!(
        r#"name = "test"
convention = "standard"
{header}

[[joint]]
type = "revolute"
a = 0.0
alpha = "pi/2"
d = 0.3

[joint.link]
mass = 1.0
com = [0.0, 0.0, 0.1]
inertia = {{ about = "com", xx = 0.01, yy = 0.01, zz = 0.005 }}

[[joint]]
{joint2}
"#
    )
}

/// A plain second joint named `elbow`, with `joint` lines, `link` lines and `drive` lines added to its tables; the
/// required keys not given there get ordinary values.
fn elbow(joint: &str, link: &str, drive: &str) -> String {
    let has = |lines: &str, key: &str| lines.lines().any(|l| l.split('=').next().is_some_and(|k| k.trim() == key));
    let mut s = format!("name = \"elbow\"\n{joint}\n");
    for (key, default) in [("type", "\"revolute\""), ("a", "0.4"), ("alpha", "0.0"), ("d", "0.0")] {
        if !has(joint, key) {
            s.push_str(&format!("{key} = {default}\n"));
        }
    }
    s.push_str(&format!("\n[joint.link]\n{link}\n"));
    for (key, default) in [("mass", "2.0"), ("inertia", "{ about = \"com\", xx = 0.01, yy = 0.02, zz = 0.02 }")] {
        if !has(link, key) {
            s.push_str(&format!("{key} = {default}\n"));
        }
    }
    if !drive.is_empty() {
        s.push_str(&format!("\n[joint.drive]\n{drive}\n"));
    }
    s
}

fn load(text: &str) -> Result<(Robot, Vec<Warning>), DescriptionError> {
    Robot::from_toml_str(text, FILE)
}

/// Asserts an `InvalidField` at joint 2 (`elbow`) on `field` whose text contains every one of `words`.
fn assert_joint2_field(result: Result<(Robot, Vec<Warning>), DescriptionError>, field: &str, words: &[&str]) {
    let err = match result {
        Ok((robot, _)) => panic!("want an error on `{field}`, got a robot with {} joints", robot.dof()),
        Err(e) => e,
    };
    let text = err.to_string();
    match &err {
        DescriptionError::InvalidField { file, joint, joint_name, field: f, .. } => {
            assert_eq!((file.as_str(), *joint, joint_name.as_str(), f.as_str()), (FILE, 2, "elbow", field), "{text}");
        }
        other => panic!("want InvalidField on `{field}`, got {other:?}"),
    }
    assert!(text.contains("joint 2 (`elbow`)") && text.contains(field), "got: {text}");
    for w in words {
        assert!(text.contains(w), "want `{w}` in: {text}");
    }
}

fn assert_syntax(result: Result<(Robot, Vec<Warning>), DescriptionError>, words: &[&str]) -> (usize, usize) {
    match result {
        Err(DescriptionError::Syntax { file, line, column, message }) => {
            assert_eq!(file, FILE);
            for w in words {
                assert!(message.contains(w), "want `{w}` in: {message}");
            }
            (line, column)
        }
        other => panic!("want a Syntax error containing {words:?}, got {other:?}"),
    }
}

fn close(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "{what}: got {got}, want {want}");
}

#[test]
fn a_valid_two_joint_robot_loads_with_defaults() {
    let (robot, warnings) = load(&two_joints("", &elbow("", "", ""))).expect("valid");
    assert!(warnings.is_empty(), "got {warnings:?}");
    assert_eq!(robot.dof(), 2);
    assert_eq!((robot.joints[0].name.as_str(), robot.joints[0].link_name.as_str()), ("q1", "link1"));
    assert_eq!((robot.joints[1].name.as_str(), robot.joints[1].link_name.as_str()), ("elbow", "link2"));
    assert_eq!(robot.gravity, [Geom::num(0.0), Geom::num(0.0), Geom::num(-9.81)]);
    let j = &robot.joints[0];
    assert_eq!(j.kind, JointKind::Revolute);
    assert_eq!(j.limits.position, (-std::f64::consts::PI, std::f64::consts::PI));
    assert_eq!(j.limits.velocity, 2.0 * std::f64::consts::PI);
    assert_eq!(
        j.geometry,
        JointGeometry::Dh {
            convention: DhConvention::Standard,
            a: Geom::num(0.0),
            alpha: Geom::num(std::f64::consts::FRAC_PI_2),
            d: Geom::num(0.3),
            theta: Geom::num(0.0),
        }
    );
    assert_eq!(robot.drive_terms, symdyn::robot::DriveTerms::DEFAULT);
}

#[test]
fn prismatic_defaults_and_symbols() {
    let joint = "type = \"prismatic\"\na = { symbol = \"a2\", value = 0.4318 }\nalpha = \"-90deg\"\nd = 0.0";
    let text = two_joints("gravity = [0.0, 0.0, { symbol = \"g_z\", value = -9.81 }]", &elbow(joint, "", ""));
    let (robot, _) = load(&text).expect("valid");
    let j = &robot.joints[1];
    assert_eq!(j.kind, JointKind::Prismatic);
    assert_eq!(j.limits.position, (-1.0, 1.0));
    assert_eq!(j.limits.velocity, 1.0);
    match &j.geometry {
        JointGeometry::Dh { a, alpha, .. } => {
            assert_eq!(a, &Geom::sym("a2", 0.4318));
            assert_eq!(alpha, &Geom::num(-std::f64::consts::FRAC_PI_2));
        }
        other => panic!("want DH geometry, got {other:?}"),
    }
    assert_eq!(robot.gravity[2], Geom::sym("g_z", -9.81));
}

#[test]
fn malformed_toml_reports_line_and_column() {
    // Line 3, the second `=` at column 5.
    let text = "name = \"x\"\nconvention = \"standard\"\na = = 1\n";
    let result = load(text);
    let shown = result.as_ref().map(|_| ()).map_err(|e| e.to_string());
    let (line, column) = assert_syntax(result, &[]);
    assert_eq!((line, column), (3, 5), "got {shown:?}");
    assert!(shown.is_err_and(|s| s.starts_with("test.toml:3:5: ")), "Display must start with file:line:column");
}

#[test]
fn wrong_type_reports_its_line() {
    let text = two_joints("", &elbow("", "mass = \"heavy\"", ""));
    let (line, _) = assert_syntax(load(&text), &["invalid type"]);
    let want = text.lines().position(|l| l.contains("heavy")).map(|i| i + 1);
    assert_eq!(Some(line), want);
}

#[test]
fn unknown_fields_are_named() {
    let cases = [
        (two_joints("", &elbow("lenght = 0.3", "", "")), "lenght"),
        (two_joints("", &elbow("", "centre = [0.0, 0.0, 0.0]", "")), "centre"),
        (two_joints("", &elbow("", "", "visous = 0.1")), "visous"),
        (two_joints("colour = \"red\"", &elbow("", "", "")), "colour"),
        (
            two_joints("", &elbow("", "inertia = { about = \"com\", xx = 0.1, yy = 0.1, zz = 0.1, ixy = 0.0 }", "")),
            "ixy",
        ),
        (two_joints("", &elbow("a = { symbol = \"a2\", valeu = 0.4 }", "", "")), "valeu"),
    ];
    for (text, name) in cases {
        let (line, _) = assert_syntax(load(&text), &["unknown field", name]);
        assert!(line > 1, "`{name}`: line {line} should point into the file");
    }
}

#[test]
fn negative_mass_is_an_error() {
    assert_joint2_field(load(&two_joints("", &elbow("", "mass = -1.5", ""))), "link.mass", &["-1.5"]);
}

#[test]
fn inertia_with_a_negative_eigenvalue_is_an_error() {
    let link = "inertia = { about = \"com\", xx = 0.01, yy = 0.02, zz = 0.02, xy = 0.05 }";
    assert_joint2_field(load(&two_joints("", &elbow("", link, ""))), "link.inertia", &["negative principal moment"]);
}

#[test]
fn inertia_about_origin_is_checked_about_the_centre_of_mass() {
    // About the COM: Iyy = 0.1 − 2·0.5² = −0.4.
    let link = "com = [0.5, 0.0, 0.0]\ninertia = { about = \"origin\", xx = 0.01, yy = 0.1, zz = 0.6 }";
    assert_joint2_field(load(&two_joints("", &elbow("", link, ""))), "link.inertia", &["principal moments", "-0.4"]);
    // The same body written consistently loads, and its standard parameters are the origin tensor as given.
    let link = "com = [0.5, 0.0, 0.0]\ninertia = { about = \"origin\", xx = 0.01, yy = 0.6, zz = 0.6 }";
    let (robot, warnings) = load(&two_joints("", &elbow("", link, ""))).expect("consistent");
    assert!(warnings.is_empty(), "got {warnings:?}");
    assert_eq!(robot.joints[1].inertia.0, [0.01, 0.0, 0.0, 0.6, 0.0, 0.6, 1.0, 0.0, 0.0, 2.0]);
}

#[test]
fn nan_and_inf_literals_are_errors_naming_the_field() {
    let cases = [
        (elbow("", "mass = nan", ""), "link.mass"),
        (elbow("a = inf", "", ""), "a"),
        (elbow("theta = -inf", "", ""), "theta"),
        (elbow("", "com = [0.0, nan, 0.0]", ""), "link.com.y"),
        (elbow("", "inertia = { about = \"com\", xx = inf, yy = 0.1, zz = 0.1 }", ""), "link.inertia.xx"),
        (elbow("position_limits = [-inf, 1.0]", "", ""), "position_limits"),
        (elbow("velocity_limit = nan", "", ""), "velocity_limit"),
        (elbow("", "", "viscous = inf"), "drive.viscous"),
        (elbow("", "", "offset = nan"), "drive.offset"),
        (elbow("", "", "coulomb = [nan, -0.1]"), "drive.coulomb"),
        (elbow("a = { symbol = \"a2\", value = nan }", "", ""), "a"),
    ];
    for (joint2, field) in cases {
        assert_joint2_field(load(&two_joints("", &joint2)), field, &[]);
    }
    match load(&two_joints("gravity = [0.0, 0.0, nan]", &elbow("", "", ""))) {
        Err(e @ DescriptionError::InvalidRobotField { .. }) => {
            let text = e.to_string();
            assert!(text.contains("gravity") && text.contains("z entry") && text.contains("NaN"), "got {text}");
        }
        other => panic!("want InvalidRobotField on gravity, got {other:?}"),
    }
}

#[test]
fn bad_angle_expression_names_the_field_and_the_accepted_forms() {
    for bad in ["pi/two", "half pi", "pi*2", "", "pi/0", "nan", "inf", "--pi"] {
        let joint = format!("alpha = \"{bad}\"");
        assert_joint2_field(load(&two_joints("", &elbow(&joint, "", ""))), "alpha", &["\"3*pi/4\"", "\"90deg\""]);
    }
    // Degrees are for angles only.
    assert_joint2_field(load(&two_joints("", &elbow("d = \"90deg\"", "", ""))), "d", &["a length"]);
}

#[test]
fn accepted_angle_expressions() {
    use std::f64::consts::PI;
    let cases = [
        ("pi", PI),
        ("-pi", -PI),
        ("pi/2", PI / 2.0),
        ("-pi/2", -PI / 2.0),
        ("3*pi/4", 0.75 * PI),
        ("2pi/3", 2.0 * PI / 3.0),
        ("1.25", 1.25),
        ("90deg", PI / 2.0),
        ("-45 deg", -PI / 4.0),
    ];
    for (text, want) in cases {
        let joint = format!("alpha = \"{text}\"");
        let (robot, _) = load(&two_joints("", &elbow(&joint, "", ""))).unwrap_or_else(|e| panic!("`{text}`: {e}"));
        match &robot.joints[1].geometry {
            JointGeometry::Dh { alpha, .. } => close(alpha.value, want, text),
            other => panic!("want DH geometry, got {other:?}"),
        }
    }
}

#[test]
fn limits_must_be_ordered_and_positive() {
    let cases = [
        ("position_limits = [1.0, 1.0]", "position_limits", "must be below"),
        ("position_limits = [2.0, -2.0]", "position_limits", "must be below"),
        ("velocity_limit = 0.0", "velocity_limit", "> 0"),
        ("acceleration_limit = -3.0", "acceleration_limit", "> 0"),
    ];
    for (joint, field, word) in cases {
        assert_joint2_field(load(&two_joints("", &elbow(joint, "", ""))), field, &[word]);
    }
}

#[test]
fn drive_inconsistencies_are_errors() {
    let cases = [
        ("friction_side = \"motor\"\nviscous = 1e-3\narmature = 0.1", "drive.friction_side", "gear_ratio"),
        ("armature = 0.1\nrotor_inertia = 1e-4\ngear_ratio = 50.0", "drive.armature", "not both"),
        ("rotor_inertia = 1e-4", "drive.rotor_inertia", "gear_ratio"),
        ("gear_ratio = 50.0", "drive.gear_ratio", "rotor_inertia"),
        ("gear_ratio = 0.0\narmature = 0.1", "drive.gear_ratio", "nonzero"),
        ("coulomb = [-0.1, 0.2]", "drive.coulomb", "first ≥ 0 ≥ the second"),
        ("coulomb = -0.3", "drive.coulomb", "≥ 0"),
        ("viscous = -0.3", "drive.viscous", "≥ 0"),
    ];
    for (drive, field, word) in cases {
        assert_joint2_field(load(&two_joints("", &elbow("", "", drive))), field, &[word]);
    }
}

#[test]
fn motor_side_friction_is_reflected_with_the_sign_of_the_gear() {
    let drive = "rotor_inertia = 1e-4\ngear_ratio = -50.0\nfriction_side = \"motor\"\nviscous = 2e-3\n\
                 coulomb = [0.1, -0.3]\noffset = 0.25";
    let (robot, _) = load(&two_joints("", &elbow("", "", drive))).expect("valid");
    let d = &robot.joints[1].drive;
    // Positive joint velocity is negative motor velocity: c₊ = −50·(−0.3) = 15, c₋ = −50·0.1 = −5.
    let (plus, minus) = (-50.0 * -0.3, -50.0 * 0.1);
    close(d.armature, 1e-4 * 2500.0, "armature");
    close(d.viscous, 2e-3 * 2500.0, "viscous");
    close(d.coulomb, (plus - minus) / 2.0, "coulomb");
    close(d.offset, 0.25 + (plus + minus) / 2.0, "offset");
    assert_eq!((d.rotor_inertia, d.gear_ratio), (Some(1e-4), Some(-50.0)));
    assert!(robot.drive_terms.offset, "an offset turns on the offset term by default");
    // A symmetric motor-side value is reflected by |ν|.
    let drive = "armature = 0.2\ngear_ratio = -50.0\nfriction_side = \"motor\"\ncoulomb = 0.1";
    let (robot, _) = load(&two_joints("", &elbow("", "", drive))).expect("valid");
    close(robot.joints[1].drive.coulomb, 5.0, "symmetric coulomb");
    assert!(!robot.drive_terms.offset, "no offset, no offset term");
}

#[test]
fn unknown_drive_term_is_a_robot_level_error() {
    let text = two_joints("drive_terms = [\"armature\", \"stiction\"]", &elbow("", "", ""));
    match load(&text) {
        Err(e @ DescriptionError::InvalidRobotField { .. }) => {
            let shown = e.to_string();
            assert!(shown.contains("drive_terms") && shown.contains("`stiction`"), "got {shown}");
        }
        other => panic!("want InvalidRobotField, got {other:?}"),
    }
}

#[test]
fn a_drive_value_outside_drive_terms_is_a_warning() {
    let text = two_joints("drive_terms = [\"armature\", \"viscous\"]", &elbow("", "", "coulomb = 0.5"));
    let (robot, warnings) = load(&text).expect("accepted");
    assert!(!robot.drive_terms.coulomb);
    assert_eq!(warnings.len(), 1, "got {warnings:?}");
    assert_eq!(
        warnings[0].to_string(),
        "warning: test.toml: drive term `coulomb` is not in drive_terms: joint 2 (`elbow`)'s value 0.5 is ignored by \
         the model"
    );
}

#[test]
fn duplicate_joint_names_are_an_error() {
    let text = two_joints("", &elbow("", "", "")).replacen("[[joint]]\n", "[[joint]]\nname = \"elbow\"\n", 1);
    assert_joint2_field(load(&text), "name", &["duplicate", "joint 1"]);
}

#[test]
fn a_robot_without_joints_is_an_error() {
    for text in ["name = \"x\"\nconvention = \"modified\"\n", "name = \"x\"\nconvention = \"modified\"\njoint = []\n"] {
        match load(text) {
            Err(e @ DescriptionError::InvalidRobotField { .. }) => {
                assert!(e.to_string().contains("at least one [[joint]]"), "got {e}");
            }
            other => panic!("want InvalidRobotField, got {other:?}"),
        }
    }
}

#[test]
fn puma560_loads_with_the_published_values() {
    let text = robots::get("puma560").expect("built in").text;
    let (robot, warnings) = Robot::from_toml_str(text, "puma560.toml").expect("loads");
    assert_eq!(robot.dof(), 6);
    let link1: Vec<&Warning> = warnings.iter().filter(|w| w.message.contains("link `link1`")).collect();
    assert!(!link1.is_empty(), "want a warning naming link 1, got {warnings:?}");
    assert!(link1.iter().all(|w| w.file == "puma560.toml" && w.message.contains("joint 1 (`q1`)")));
    assert!(link1.iter().any(|w| w.message.contains("triangle inequality")), "got {link1:?}");
    assert!(warnings.iter().all(|w| w.message.contains("accepted as published")), "got {warnings:?}");

    // Link 2, standard parameters about the frame-2 origin from the published table (COM, inertia about the COM).
    let (m, c, i) = (17.4, [-0.3638, 0.006, 0.2275], [0.13, 0.524, 0.539]);
    let want = [
        i[0] + m * (c[1] * c[1] + c[2] * c[2]),
        -m * c[0] * c[1],
        -m * c[0] * c[2],
        i[1] + m * (c[0] * c[0] + c[2] * c[2]),
        -m * c[1] * c[2],
        i[2] + m * (c[0] * c[0] + c[1] * c[1]),
        m * c[0],
        m * c[1],
        m * c[2],
        m,
    ];
    let names = ["XX2", "XY2", "XZ2", "YY2", "YZ2", "ZZ2", "MX2", "MY2", "MZ2", "M2"];
    for k in 0..10 {
        close(robot.joints[1].inertia.0[k], want[k], names[k]);
    }
    close(robot.joints[1].inertia.0[6], 17.4 * -0.3638, "MX2");
    close(robot.joints[1].inertia.0[0], 0.13 + 17.4 * (0.006f64.powi(2) + 0.2275f64.powi(2)), "XX2");

    // Joint 1 drive: Jm = 200e-6, G = −62.6111, B = 1.48e-3, Tc = (0.395, −0.435) on the motor side.
    let d = &robot.joints[0].drive;
    close(d.armature, 200e-6 * 62.6111f64.powi(2), "IA1");
    close(d.viscous, 1.48e-3 * 62.6111f64.powi(2), "FV1");
    let (plus, minus) = (-62.6111 * -0.435, -62.6111 * 0.395);
    close(d.coulomb, (plus - minus) / 2.0, "FC1");
    close(d.offset, (plus + minus) / 2.0, "FO1");
    assert!(d.coulomb > 0.0 && plus > 0.0 && minus < 0.0);
    assert_eq!(d.gear_ratio, Some(-62.6111));
    assert!(robot.drive_terms.armature && robot.drive_terms.viscous && robot.drive_terms.coulomb);
    assert!(robot.drive_terms.offset, "asymmetric Coulomb friction brings the offset");

    // Limits: ±160° for joint 1, −45°…225° for joint 2.
    let deg = std::f64::consts::PI / 180.0;
    let (lo, hi) = robot.joints[0].limits.position;
    assert!((lo + 160.0 * deg).abs() < 1e-9 && (hi - 160.0 * deg).abs() < 1e-9, "got ({lo}, {hi})");
    let (lo, hi) = robot.joints[1].limits.position;
    assert!((lo + 45.0 * deg).abs() < 1e-9 && (hi - 225.0 * deg).abs() < 1e-9, "got ({lo}, {hi})");

    // Geometry of joint 3: a = 0.0203, α = −π/2, d = 0.15005.
    match &robot.joints[2].geometry {
        JointGeometry::Dh { convention, a, alpha, d, theta } => {
            assert_eq!(*convention, DhConvention::Standard);
            assert_eq!(
                (a.value, alpha.value, d.value, theta.value),
                (0.0203, -std::f64::consts::FRAC_PI_2, 0.15005, 0.0)
            );
        }
        other => panic!("want DH geometry, got {other:?}"),
    }
}

#[test]
fn panda_loads_without_warnings() {
    let text = robots::get("panda").expect("built in").text;
    let (robot, warnings) = Robot::from_toml_str(text, "panda.toml").expect("loads");
    assert!(warnings.is_empty(), "got {warnings:?}");
    assert_eq!(robot.dof(), 7);
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let h = std::f64::consts::FRAC_PI_2;
    let alpha = [0.0, -h, h, h, -h, h, h];
    for (k, joint) in robot.joints.iter().enumerate() {
        match &joint.geometry {
            JointGeometry::Dh { convention, a: ak, alpha: alk, d: dk, .. } => {
                assert_eq!(*convention, DhConvention::Modified, "joint {}", k + 1);
                assert_eq!((ak.value, alk.value, dk.value), (a[k], alpha[k], d[k]), "joint {}", k + 1);
            }
            other => panic!("want DH geometry, got {other:?}"),
        }
        assert!(joint.inertia.mass() > 0.0, "joint {}", k + 1);
    }
    assert_eq!(robot.joints[3].limits.position, (-3.0718, -0.0698));
    assert_eq!(robot.joints[5].limits.position, (-0.0175, 3.7525));
    assert_eq!(robot.joints[4].limits.velocity, 2.61);
    assert!(!robot.drive_terms.offset);
}

/// A link with no mass and no inertia at the end of the chain leaves its joint moving nothing: the mass matrix is
/// singular there, which the load says, naming the joint; the joint's armature (a drive term of the model) makes
/// the row nonzero again, and then nothing is said.
#[test]
fn a_joint_that_moves_no_inertia_is_a_warning_naming_it() {
    let massless = "mass = 0.0\ncom = [0.0, 0.0, 0.0]\ninertia = { about = \"com\", xx = 0.0, yy = 0.0, zz = 0.0 }";
    let (robot, warnings) = load(&two_joints("", &elbow("", massless, ""))).expect("loads");
    let said: Vec<&str> =
        warnings.iter().filter(|w| w.message.contains("moves no inertia")).map(|w| &*w.message).collect();
    assert_eq!(said.len(), 1, "{warnings:?}");
    assert!(said[0].starts_with("joint 2 (`elbow`) moves no inertia"), "{}", said[0]);
    assert!(said[0].contains("the mass matrix is singular"), "{}", said[0]);
    // And it is: the second row of H is zero.
    let h = symdyn::dynamics::rnea::mass_matrix(&robot, &[0.3, -0.2]).expect("H");
    assert_eq!((h[(1, 0)], h[(1, 1)]), (0.0, 0.0));
    let with_armature = load(&two_joints("", &elbow("", massless, "armature = 0.01"))).expect("loads").1;
    assert!(with_armature.iter().all(|w| !w.message.contains("moves no inertia")), "{with_armature:?}");
    // A massless link before a massive one moves the massive one: nothing to say.
    let first_massless = two_joints("", &elbow("", "", "")).replacen("mass = 1.0", "mass = 0.0", 1).replacen(
        "inertia = { about = \"com\", xx = 0.01, yy = 0.01, zz = 0.005 }",
        "inertia = { about = \"com\", xx = 0.0, yy = 0.0, zz = 0.0 }",
        1,
    );
    let warnings = load(&first_massless).expect("loads").1;
    assert!(warnings.iter().all(|w| !w.message.contains("moves no inertia")), "{warnings:?}");
}
