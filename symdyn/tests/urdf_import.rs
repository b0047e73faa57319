//! URDF import: the PUMA 560 URDF against the standard-DH PUMA 560, fixed-joint merging, off-chain branches, the
//! errors (unsupported joint type, unreachable tip, branching tree, malformed XML, impossible inertia) and general
//! axes and origins.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use support::puma560_rigid;
use symdyn::kinematics::{joint_axis_in_parent, link_frames};
use symdyn::robot::urdf::{OffChain, UrdfOptions, from_urdf_str};
use symdyn::robot::{DescriptionError, Drive, DriveTerms, JointGeometry, JointKind, Limits, Robot, Transform, Warning};

mod support;

const PUMA_URDF: &str = include_str!("../../robots/descriptions/puma560.urdf");
const TOL: f64 = 1e-9;

fn import(text: &str, options: &UrdfOptions) -> (Robot, Vec<Warning>) {
    match from_urdf_str(text, "test.urdf", options) {
        Ok(r) => r,
        Err(e) => panic!("import failed: {e}"),
    }
}

/// The error message of an import that must fail.
fn import_error(text: &str, options: &UrdfOptions) -> String {
    match from_urdf_str(text, "test.urdf", options) {
        Ok((robot, _)) => panic!("import succeeded with {} joints, want an error", robot.dof()),
        Err(DescriptionError::Urdf { file, message }) => {
            assert_eq!(file, "test.urdf");
            message
        }
        Err(other) => panic!("want a Urdf error, got {other:?}"),
    }
}

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} (tolerance {tol})");
}

fn assert_vec_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= tol, "{what}[{k}]: got {got:?}, want {want:?} (tolerance {tol})");
    }
}

fn messages(warnings: &[Warning]) -> Vec<&str> {
    warnings.iter().map(|w| w.message.as_str()).collect()
}

/// World-frame rigid-body data of one link: mass, first moment, inertia about the centre of mass, joint axis
/// direction and a point on it.
struct WorldLink {
    mass: f64,
    first_moment: [f64; 3],
    inertia_com: [[f64; 3]; 3],
    axis: [f64; 3],
    axis_point: [f64; 3],
}

fn rotate(t: &Transform, v: [f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (r, o) in out.iter_mut().enumerate() {
        *o = (0..3).map(|k| t.rotation[r][k] * v[k]).sum();
    }
    out
}

fn world_links(robot: &Robot, q: &[f64]) -> Vec<WorldLink> {
    let frames = link_frames(robot, q);
    (0..robot.dof())
        .map(|i| {
            let f = &frames[i];
            let body = robot.joints[i].inertia.transformed(&f.rotation, f.translation);
            let parent = if i == 0 { Transform::IDENTITY } else { frames[i - 1] };
            let (w, p) = joint_axis_in_parent(robot, i, q[i]);
            WorldLink {
                mass: body.mass(),
                first_moment: body.first_moments(),
                inertia_com: body.inertia_com(),
                axis: rotate(&parent, w),
                axis_point: parent.apply(p),
            }
        })
        .collect()
}

#[test]
fn puma560_urdf_is_the_dh_puma560() {
    let (urdf, warnings) = import(PUMA_URDF, &UrdfOptions::default());
    // The PUMA 560 in standard DH, built from reference/puma560.md (independent of the description files).
    let dh = puma560_rigid();
    assert_eq!(urdf.name, "puma560");
    assert_eq!(urdf.dof(), 6);
    for (i, (u, d)) in urdf.joints.iter().zip(&dh.joints).enumerate() {
        assert_eq!(u.name, format!("joint{}", i + 1));
        assert_eq!(u.link_name, format!("link{}", i + 1));
        assert_eq!(u.kind, JointKind::Revolute);
        assert_close(u.limits.position.0, d.limits.position.0, 1e-12, &format!("joint {} lower limit", i + 1));
        assert_close(u.limits.position.1, d.limits.position.1, 1e-12, &format!("joint {} upper limit", i + 1));
        assert_eq!(u.drive, Drive::default(), "joint {}: damping and friction are 0 in the URDF", i + 1);
    }
    // Published oddities, reported not hidden: link 1 massless with inertia (and degenerate), link 3 triangle.
    let msgs = messages(&warnings);
    assert_eq!(msgs.len(), 3, "warnings: {msgs:#?}");
    assert!(msgs.iter().any(|m| m.starts_with("link `link1`: mass 0 with a nonzero inertia")), "{msgs:#?}");
    assert!(msgs.iter().any(|m| m.starts_with("link `link1`: principal moments")), "{msgs:#?}");
    assert!(msgs.iter().any(|m| m.starts_with("link `link3`: principal moments") && m.contains("triangle")));
    assert!(msgs.iter().all(|m| m.ends_with("accepted as published")), "{msgs:#?}");

    let mut rng = ChaCha8Rng::seed_from_u64(560);
    for sample in 0..100 {
        let q: Vec<f64> =
            dh.joints.iter().map(|j| rng.random_range(j.limits.position.0..=j.limits.position.1)).collect();
        let wu = world_links(&urdf, &q);
        let wd = world_links(&dh, &q);
        for i in 0..6 {
            let (u, d) = (&wu[i], &wd[i]);
            let at = |what: &str| format!("sample {sample}, q = {q:?}, link {}: {what}", i + 1);
            assert_close(u.mass, d.mass, TOL, &at("mass"));
            assert_vec_close(&u.first_moment, &d.first_moment, TOL, &at("world first moment m·c"));
            if d.mass > 0.0 {
                let cu = u.first_moment.map(|x| x / u.mass);
                let cd = d.first_moment.map(|x| x / d.mass);
                assert_vec_close(&cu, &cd, TOL, &at("world centre of mass"));
            }
            for r in 0..3 {
                assert_vec_close(&u.inertia_com[r], &d.inertia_com[r], TOL, &at(&format!("world inertia row {r}")));
            }
            assert_vec_close(&u.axis, &d.axis, TOL, &at("world joint axis"));
            // Both axis points lie on the same line: their difference is parallel to the axis.
            let dp: Vec<f64> = (0..3).map(|k| u.axis_point[k] - d.axis_point[k]).collect();
            let a = d.axis;
            let cross = [dp[1] * a[2] - dp[2] * a[1], dp[2] * a[0] - dp[0] * a[2], dp[0] * a[1] - dp[1] * a[0]];
            assert_vec_close(&cross, &[0.0; 3], TOL, &at("joint axis line (point offset × axis)"));
        }
    }
}

#[test]
fn puma560_urdf_loads_by_name() {
    let (robot, _) = match Robot::load("puma560_urdf", None, None) {
        Ok(r) => r,
        Err(e) => panic!("load failed: {e}"),
    };
    assert_eq!(robot.name, "puma560");
    assert_eq!(robot.dof(), 6);
    assert_eq!(robot.gravity.map(|g| g.value), [0.0, 0.0, -9.81]);
    assert_eq!(robot.drive_terms, DriveTerms::DEFAULT);
}

/// A pedestal fixed to the world, two revolute links and a massive tool fixed to the second.
const TWO_LINK: &str = r#"<?xml version="1.0"?>
<robot name="two_link">
  <link name="world"/>
  <joint name="to_pedestal" type="fixed">
    <parent link="world"/><child link="pedestal"/><origin xyz="0 0 0.5"/>
  </joint>
  <link name="pedestal">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/><child link="link1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0"/><mass value="3"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="0"/>
    <dynamics damping="0.5" friction="0.25"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="j_tool" type="fixed">
    <parent link="link2"/><child link="tool"/><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
  </link>
</robot>
"#;

#[test]
fn fixed_joints_merge_into_the_moving_link() {
    // Hand computation in link2 axes: link2 m 1 at (0.5, 0, 0), I_c diag(0.01, 0.02, 0.03); the tool frame is at
    // (1, 0, 0) turned by Rz(π/2), so its m 2 sits at (1, 0.1, 0) with I_c diag(0.2, 0.1, 0.3).
    // XX = 0.01 + 0.2 + 2·0.1² = 0.23; YY = 0.02 + 1·0.5² + 0.1 + 2·1² = 2.37; ZZ = 0.03 + 0.25 + 0.3 + 2·1.01 = 2.6;
    // XY = −2·1·0.1 = −0.2; MX = 0.5 + 2 = 2.5; MY = 2·0.1 = 0.2; M = 3.
    let want_link2 = [0.23, -0.2, 0.0, 2.37, 0.0, 2.6, 2.5, 0.2, 0.0, 3.0];
    // link1 alone: m 3 at (0.25, 0, 0): YY = 0.2 + 3·0.0625, ZZ = 0.3 + 3·0.0625, MX = 0.75. The pedestal (before
    // the first movable joint) belongs to the base.
    let want_link1 = [0.1, 0.0, 0.0, 0.3875, 0.0, 0.4875, 0.75, 0.0, 0.0, 3.0];
    // The tool is on the chain by default (only leaf) and off the chain with tip = link2: same model.
    for tip in [None, Some("link2".to_string())] {
        let (robot, warnings) = import(TWO_LINK, &UrdfOptions { tip: tip.clone(), ..Default::default() });
        assert!(warnings.is_empty(), "tip {tip:?}: warnings {:#?}", messages(&warnings));
        assert_eq!(robot.name, "two_link");
        assert_eq!(robot.dof(), 2, "tip {tip:?}");
        assert_eq!(robot.joints[1].link_name, "link2");
        assert_vec_close(&robot.joints[0].inertia.0, &want_link1, 1e-12, "link1 parameters");
        assert_vec_close(&robot.joints[1].inertia.0, &want_link2, 1e-12, "merged link2 parameters");
        // The pedestal's fixed offset is composed into joint 1's origin.
        match &robot.joints[0].geometry {
            JointGeometry::Frame { origin, axis } => {
                assert_vec_close(&origin.translation, &[0.0, 0.0, 0.6], 1e-15, "j1 origin");
                assert_eq!(*axis, [0.0, 0.0, 1.0]);
            }
            other => panic!("want a Frame geometry, got {other:?}"),
        }
        let j2 = &robot.joints[1];
        assert_eq!(j2.drive, Drive { viscous: 0.5, coulomb: 0.25, ..Drive::default() });
        assert_eq!(j2.limits.position, (-2.0, 2.0));
        assert_eq!(j2.limits.velocity, 2.0 * PI, "velocity 0 in the file gives the default");
        assert_eq!(robot.joints[0].limits.velocity, 2.0);
    }
}

/// An arm whose hand carries two prismatic fingers, and a pan joint for a camera on the base.
const GRIPPER: &str = r#"<robot name="gripper_arm">
  <link name="base"/>
  <joint name="j1" type="continuous">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="wrist" type="fixed">
    <parent link="arm"/><child link="hand"/><origin xyz="0.4 0 0"/>
  </joint>
  <link name="hand">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/><child link="finger_left"/><origin xyz="0.05 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="finger_left">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/><child link="finger_right"/><origin xyz="0.05 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0.01" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left_joint"/>
  </joint>
  <link name="finger_right">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="camera_pan" type="revolute">
    <parent link="base"/><child link="camera"/><origin xyz="0 0.3 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="camera">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
</robot>
"#;

#[test]
fn off_chain_fingers_are_locked_and_merged_by_default() {
    let options = UrdfOptions {
        tip: Some("hand".to_string()),
        lock_positions: [("finger_left_joint".to_string(), 0.03), ("no_such_joint".to_string(), 1.0)]
            .into_iter()
            .collect(),
        ..Default::default()
    };
    let (robot, warnings) = import(GRIPPER, &options);
    assert_eq!(robot.dof(), 1);
    let j1 = &robot.joints[0];
    assert_eq!(j1.link_name, "arm");
    assert_eq!(j1.limits.position, (-PI, PI), "continuous joint: ±π sampling range");
    // arm m 2 at x 0.2, hand m 0.5 at x 0.4, left finger m 0.1 at (0.45, 0.03), right finger at (0.45, −0.01):
    // its requested 0 is clamped to its lower limit 0.01 along (0, −1, 0).
    let p = &j1.inertia;
    assert_close(p.mass(), 2.7, 1e-12, "merged mass");
    assert_vec_close(&p.first_moments(), &[0.4 + 0.2 + 0.045 + 0.045, 0.003 - 0.001, 0.0], 1e-12, "merged m·c");
    let msgs = messages(&warnings);
    assert_eq!(msgs.len(), 4, "{msgs:#?}");
    assert_eq!(
        msgs[0],
        "joint `camera_pan` (off the chain, on link `base`): ignored with the links behind it, which belong to the base"
    );
    assert_eq!(
        msgs[1],
        "joint `finger_left_joint` (off the chain, on link `hand`): locked at q = 0.03; link `finger_left` merged \
         into link `arm`"
    );
    assert_eq!(
        msgs[2],
        "joint `finger_right_joint` (off the chain, on link `hand`): locked at q = 0.01 (0 clamped into [0.01, \
         0.04]); link `finger_right` merged into link `arm`"
    );
    assert_eq!(msgs[3], "lock position for `no_such_joint`: no such locked off-chain joint: ignored");
    assert!(warnings.iter().all(|w| w.file == "test.urdf"));
}

#[test]
fn off_chain_fingers_are_dropped_on_request() {
    let options = UrdfOptions { tip: Some("hand".to_string()), off_chain: OffChain::Drop, ..Default::default() };
    let (robot, warnings) = import(GRIPPER, &options);
    assert_eq!(robot.dof(), 1);
    let p = &robot.joints[0].inertia;
    assert_close(p.mass(), 2.5, 1e-12, "arm + hand mass");
    assert_vec_close(&p.first_moments(), &[0.6, 0.0, 0.0], 1e-12, "arm + hand m·c");
    let msgs = messages(&warnings);
    assert_eq!(msgs.len(), 3, "{msgs:#?}");
    assert_eq!(msgs[1], "joint `finger_left_joint` (off the chain, on link `hand`): dropped, with links `finger_left`");
    assert_eq!(
        msgs[2],
        "joint `finger_right_joint` (off the chain, on link `hand`): dropped, with links `finger_right`"
    );
}

#[test]
fn branching_tree_without_tip_lists_the_leaves() {
    let message = import_error(GRIPPER, &UrdfOptions::default());
    assert_eq!(
        message,
        "the tree below `base` has several leaves (`finger_left`, `finger_right`, `camera`): choose the tip link"
    );
}

#[test]
fn floating_joint_on_the_chain_is_an_error() {
    let text = r#"<robot name="free">
      <link name="world"/>
      <joint name="free_flyer" type="floating"><parent link="world"/><child link="body"/></joint>
      <link name="body"/>
      <joint name="j" type="revolute">
        <parent link="body"/><child link="arm"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
      </joint>
      <link name="arm"/>
    </robot>"#;
    let message = import_error(text, &UrdfOptions::default());
    assert!(message.contains("joint `free_flyer`") && message.contains("type `floating`"), "{message}");
    let planar = text.replace("floating", "planar");
    let message = import_error(&planar, &UrdfOptions::default());
    assert!(message.contains("joint `free_flyer`") && message.contains("type `planar`"), "{message}");
}

#[test]
fn unreachable_tip_is_an_error_naming_it() {
    let missing = UrdfOptions { tip: Some("nowhere".to_string()), ..Default::default() };
    let message = import_error(TWO_LINK, &missing);
    assert_eq!(message, "chain from `world` does not reach tip `nowhere`: no such link");
    let above = UrdfOptions { base: Some("link2".to_string()), tip: Some("link1".to_string()), ..Default::default() };
    let message = import_error(TWO_LINK, &above);
    assert_eq!(message, "chain from `link2` does not reach tip `link1`: the tip is not below the base");
    let no_motion = UrdfOptions { base: Some("link2".to_string()), ..Default::default() };
    let message = import_error(TWO_LINK, &no_motion);
    assert_eq!(message, "the chain from `link2` to `tool` has no movable joint");
}

#[test]
fn malformed_xml_is_an_error() {
    let message = import_error(r#"<robot name="broken"><link name="a"></robot>"#, &UrdfOptions::default());
    assert!(message.starts_with("malformed URDF: "), "{message}");
    let message = import_error(
        r#"<robot name="r"><link name="a"/><joint name="j" type="ball">
        <parent link="a"/><child link="a"/></joint></robot>"#,
        &UrdfOptions::default(),
    );
    assert!(message.contains("`ball` is not a URDF joint type"), "{message}");
}

#[test]
fn impossible_inertia_is_an_error_naming_the_link() {
    let negative_mass = TWO_LINK.replace(r#"<mass value="1"/>"#, r#"<mass value="-1"/>"#);
    let message = import_error(&negative_mass, &UrdfOptions::default());
    assert_eq!(message, "link `link2`: the mass must be a finite number ≥ 0 kg, got -1");
    let not_positive = TWO_LINK.replace(r#"ixx="0.01" ixy="0""#, r#"ixx="0.01" ixy="0.5""#);
    let message = import_error(&not_positive, &UrdfOptions::default());
    assert!(
        message
            .starts_with("link `link2`: the inertia tensor about the centre of mass has a negative principal moment"),
        "{message}"
    );
    // Beyond 1e-9 kg m² below zero is refused however small the link.
    let small = TWO_LINK.replace(r#"ixx="0.01""#, r#"ixx="-2e-9""#);
    let message = import_error(&small, &UrdfOptions::default());
    assert!(message.contains("negative principal moment"), "{message}");
}

/// Published tensors of links whose inertia was left at zero carry rounding noise (the iCub URDF of
/// example-robot-data: `ixx="0" ixy="0" ixz="1.35525e-20" iyy="0" iyz="0" izz="0"`, principal moments
/// ±1.36e-20 and 0): read as the zero tensor it is, not refused.
#[test]
fn rounding_noise_in_a_published_tensor_is_accepted() {
    let noisy = TWO_LINK.replace(
        r#"ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03""#,
        r#"ixx="0" ixy="0" ixz="1.35525e-20" iyy="0" iyz="0" izz="0""#,
    );
    assert_ne!(noisy, TWO_LINK, "the tensor to replace is in the fixture");
    let (robot, warnings) = import(&noisy, &UrdfOptions::default());
    assert!(messages(&warnings).is_empty(), "{:#?}", messages(&warnings));
    assert_eq!(robot.dof(), 2);
    // A negative diagonal entry within 1e-9 kg m² is accepted with a warning that says so.
    let slightly = TWO_LINK.replace(r#"ixx="0.01""#, r#"ixx="-1e-10""#);
    let (_, warnings) = import(&slightly, &UrdfOptions::default());
    let msgs = messages(&warnings);
    assert!(
        msgs.iter().any(|m| m.starts_with("link `link2`: principal moment -1e-10 kg m² is negative by less than 1e-9")),
        "{msgs:#?}"
    );
}

#[test]
fn odd_inertia_is_a_warning_naming_the_link() {
    let massless = TWO_LINK.replace(r#"<mass value="3"/>"#, r#"<mass value="0"/>"#);
    let (_, warnings) = import(&massless, &UrdfOptions::default());
    let msgs = messages(&warnings);
    assert_eq!(
        msgs,
        ["link `link1`: mass 0 with a nonzero inertia (principal moments (0.1, 0.2, 0.3)): accepted as published"]
    );
    let triangle = TWO_LINK.replace(r#"izz="0.03""#, r#"izz="0.04""#);
    let (_, warnings) = import(&triangle, &UrdfOptions::default());
    let msgs = messages(&warnings);
    assert_eq!(msgs.len(), 1, "{msgs:#?}");
    assert!(msgs[0].starts_with("link `link2`: principal moments") && msgs[0].contains("triangle inequality"));
}

#[test]
fn zero_axis_is_an_error_naming_the_joint() {
    let text = TWO_LINK.replacen(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#, 1);
    let message = import_error(&text, &UrdfOptions::default());
    assert!(message.starts_with("joint `j1`: axis (0, 0, 0)"), "{message}");
}

/// Skewed axes and origins with roll, pitch and yaw, a fixed joint in between.
const SKEW: &str = r#"<robot name="skew">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.4 0.5"/><axis xyz="1 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="mount" type="fixed">
    <parent link="l1"/><child link="l1b"/><origin xyz="0.2 0.1 -0.1" rpy="-0.7 0.2 1.1"/>
  </joint>
  <link name="l1b"/>
  <joint name="j2" type="prismatic">
    <parent link="l1b"/><child link="l2"/><origin xyz="0 0.05 0.4" rpy="0.9 0.1 -0.3"/><axis xyz="0 3 4"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="l2"/>
</robot>
"#;

fn iso(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

fn assert_frame(got: &Transform, want: &Isometry3<f64>, what: &str) {
    let r = want.rotation.to_rotation_matrix();
    for i in 0..3 {
        let row = [r[(i, 0)], r[(i, 1)], r[(i, 2)]];
        assert_vec_close(&got.rotation[i], &row, 1e-12, &format!("{what}: rotation row {i}"));
    }
    let t = want.translation.vector;
    assert_vec_close(&got.translation, &[t.x, t.y, t.z], 1e-12, &format!("{what}: translation"));
}

#[test]
fn general_axes_and_rpy_origins() {
    let (robot, warnings) = import(SKEW, &UrdfOptions::default());
    // A kinematic fixture: its links carry no inertial data, which is all the load has to say.
    let msgs = messages(&warnings);
    assert!(msgs.len() == 1 && msgs[0].starts_with("joints 1 (`j1`), 2 (`j2`) move no inertia"), "{msgs:#?}");
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.joints[1].kind, JointKind::Prismatic);
    let s = 0.5f64.sqrt();
    match &robot.joints[0].geometry {
        JointGeometry::Frame { axis, .. } => assert_vec_close(axis, &[s, s, 0.0], 1e-15, "j1 unit axis"),
        other => panic!("want a Frame geometry, got {other:?}"),
    }
    let axis1 = Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0));
    let axis2 = Vector3::new(0.0, 0.6, 0.8);
    for (q1, q2) in [(0.0, 0.0), (0.7, 0.2), (-2.1, -0.45), (FRAC_PI_2, 0.5)] {
        let frames = link_frames(&robot, &[q1, q2]);
        let f1 = iso([0.1, -0.2, 0.3], [0.3, -0.4, 0.5]) * UnitQuaternion::from_axis_angle(&axis1, q1);
        let f2 = f1
            * iso([0.2, 0.1, -0.1], [-0.7, 0.2, 1.1])
            * iso([0.0, 0.05, 0.4], [0.9, 0.1, -0.3])
            * Translation3::from(axis2 * q2);
        assert_frame(&frames[0], &f1, &format!("link l1 at q = ({q1}, {q2})"));
        assert_frame(&frames[1], &f2, &format!("link l2 at q = ({q1}, {q2})"));
    }
}

#[test]
fn missing_limits_use_sampling_ranges() {
    let text = r#"<robot name="loose">
      <link name="base"/>
      <joint name="turn" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
      <link name="l1"/>
      <joint name="slide" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/></joint>
      <link name="l2"/>
    </robot>"#;
    let (robot, warnings) = import(text, &UrdfOptions::default());
    assert_eq!(robot.joints[0].limits, Limits { position: (-PI, PI), velocity: 2.0 * PI, acceleration: None });
    assert_eq!(robot.joints[1].limits, Limits { position: (-1.0, 1.0), velocity: 1.0, acceleration: None });
    assert_eq!(
        messages(&warnings),
        [
            "joint `turn`: no position range in the file (lower 0, upper 0): ±π rad used as sampling range",
            "joint `slide`: no position range in the file (lower 0, upper 0): ±1 m used as sampling range",
            "joints 1 (`turn`), 2 (`slide`) move no inertia: the links from `l1` on (`l1`, `l2`) have no mass and no \
             inertia and the joints no armature, so the mass matrix is singular (zero row and column) and the forward \
             dynamics is undefined (the inverse dynamics, H, C, D and the regressor are not affected); end the chain \
             before them (a URDF's --tip) or give the links their inertial data",
        ]
    );
    // URDF 1.2: omitted bounds are infinite, an omitted velocity too; acceleration is read.
    let v12 = text
        .replace(r#"<robot name="loose">"#, r#"<robot name="loose" version="1.2">"#)
        .replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 1"/><limit effort="1" acceleration="7"/>"#);
    let (robot, warnings) = import(&v12, &UrdfOptions::default());
    assert_eq!(robot.joints[0].limits, Limits { position: (-PI, PI), velocity: 2.0 * PI, acceleration: Some(7.0) });
    assert_eq!(
        messages(&warnings)[0],
        "joint `turn`: no position range in the file (lower -inf, upper inf): ±π rad used as sampling range"
    );
    // URDF 1.0 requires the velocity attribute of a <limit>.
    let no_velocity = text.replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1"/>"#);
    let message = import_error(&no_velocity, &UrdfOptions::default());
    assert!(message.contains("<limit>") && message.contains("`velocity` is missing"), "{message}");
    let inverted =
        text.replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 1"/><limit lower="1" upper="0" velocity="1"/>"#);
    let message = import_error(&inverted, &UrdfOptions::default());
    assert_eq!(message, "joint `turn`: lower limit 1 is not below upper limit 0");
}
