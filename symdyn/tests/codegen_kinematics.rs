//! The generated kinematic functions (link poses, tip pose, tip Jacobian, `J̇ q̇`), evaluated on their expression
//! graph, against the numeric frames of the description, finite differences and the numeric Jacobian, for every
//! built-in robot and for robots with a tool; the `tool` table of the TOML format and the tip of a URDF import.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn::codegen::{Built, build};
use symdyn::kinematics::{Transform, link_frames, tip_frame, tip_jacobian};
use symdyn::robot::lock::lock_joints;
use symdyn::robot::sampling::random_state;
use symdyn::robot::urdf::{UrdfOptions, from_urdf_str};
use symdyn::robot::{DescriptionError, Robot};

mod support;
use support::graph_eval::call;

/// The largest absolute difference, relative to `max(1, |want|∞)`.
fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let err = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
    assert!(err <= tol, "{what}: relative error {err:e} > {tol:e}\n got  {got:?}\n want {want:?}");
}

/// A transform as the row-major homogeneous 4 × 4 matrix the generated code returns.
fn homogeneous(t: &Transform) -> Vec<f64> {
    let mut m = Vec::with_capacity(16);
    for i in 0..3 {
        m.extend_from_slice(&t.rotation[i]);
        m.push(t.translation[i]);
    }
    m.extend_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    m
}

struct Case {
    name: String,
    robot: Robot,
    built: Built,
}

fn case(name: &str, robot: Robot) -> Case {
    let built = build(&robot).unwrap_or_else(|e| panic!("{name}: {e}"));
    Case { name: name.to_string(), robot, built }
}

/// Every built-in robot, and two with a general tool transform (a standard DH and a modified DH arm).
fn cases() -> Vec<Case> {
    let mut cases: Vec<Case> = robots::ALL
        .iter()
        .map(|d| {
            let (robot, _) = Robot::load(d.name, None, None).unwrap();
            case(d.name, robot)
        })
        .collect();
    for name in ["puma560", "panda"] {
        let (mut robot, _) = Robot::load(name, None, None).unwrap();
        robot.tool = Transform::from_xyz_rpy([0.03, -0.02, 0.15], [0.4, -0.3, 1.1]);
        cases.push(case(&format!("{name} with a tool"), robot));
    }
    // A prismatic joint whose axis turns with the joints before it (the Coriolis term of J̇ q̇), mixed conventions
    // of the chain's frames, and a tool.
    let text = "name = \"rpr\"\nconvention = \"standard\"\ntool = { xyz = [0.05, 0.0, 0.1], rpy = [0.3, 0.2, 0.1] }\n\n\
        [[joint]]\ntype = \"revolute\"\na = 0.1\nalpha = \"pi/2\"\nd = 0.3\n[joint.link]\nmass = 1.0\n\
        inertia = { about = \"com\", xx = 0.01, yy = 0.01, zz = 0.01 }\n\n\
        [[joint]]\ntype = \"prismatic\"\na = 0.05\nalpha = 0.7\nd = 0.2\ntheta = 0.4\n[joint.link]\nmass = 1.0\n\
        inertia = { about = \"com\", xx = 0.01, yy = 0.01, zz = 0.01 }\n\n\
        [[joint]]\ntype = \"revolute\"\na = 0.2\nalpha = -0.5\nd = 0.1\n[joint.link]\nmass = 1.0\n\
        inertia = { about = \"com\", xx = 0.01, yy = 0.01, zz = 0.01 }\n";
    let (rpr, _) = Robot::from_toml_str(text, "rpr.toml").unwrap();
    cases.push(case("rpr", rpr));
    cases
}

struct Eval<'a> {
    built: &'a Built,
    n: usize,
}

impl Eval<'_> {
    fn with_q(&self, f: &str, q: &[f64]) -> Vec<f64> {
        let none = vec![0.0; self.n];
        call(self.built, f, [q, &none, &none, &none, &none, &none])
    }
    fn jdot_qd(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let none = vec![0.0; self.n];
        call(self.built, "tip_jacobian_dot_qd", [q, qd, &none, &none, &none, &none])
    }
    /// `J(q) q̇`.
    fn j_times(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let j = self.with_q("tip_jacobian", q);
        (0..6).map(|r| (0..self.n).map(|c| j[r * self.n + c] * qd[c]).sum()).collect()
    }
}

/// `q + s v`.
fn along(q: &[f64], v: &[f64], s: f64) -> Vec<f64> {
    q.iter().zip(v).map(|(a, b)| a + s * b).collect()
}

/// The Jacobian column of joint `j` by central differences of the tip pose: the origin's derivative, and the axial
/// vector of the skew part of `Ṙ Rᵀ`.
fn finite_difference_column(e: &Eval, q: &[f64], j: usize, h: f64) -> Vec<f64> {
    let mut unit = vec![0.0; e.n];
    unit[j] = 1.0;
    let (plus, minus, at) = (
        e.with_q("tip_pose", &along(q, &unit, h)),
        e.with_q("tip_pose", &along(q, &unit, -h)),
        e.with_q("tip_pose", q),
    );
    let entry = |m: &[f64], r: usize, c: usize| m[r * 4 + c];
    let rdot = |r: usize, c: usize| (entry(&plus, r, c) - entry(&minus, r, c)) / (2.0 * h);
    // W = Ṙ Rᵀ, skew for a rotation: ω = (W₂₁, W₀₂, W₁₀), averaged with the antisymmetric partner.
    let w = |r: usize, c: usize| (0..3).map(|k| rdot(r, k) * entry(&at, c, k)).sum::<f64>();
    let omega = [(w(2, 1) - w(1, 2)) / 2.0, (w(0, 2) - w(2, 0)) / 2.0, (w(1, 0) - w(0, 1)) / 2.0];
    let v: Vec<f64> = (0..3).map(|r| rdot(r, 3)).collect();
    vec![v[0], v[1], v[2], omega[0], omega[1], omega[2]]
}

#[test]
fn kinematic_functions_equal_the_numeric_frames_finite_differences_and_the_numeric_jacobian() {
    for c in cases() {
        let n = c.robot.dof();
        let e = Eval { built: &c.built, n };
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        for k in 0..100 {
            let [q, qd, _, _] = random_state(&c.robot, &mut rng);
            let tag = |f: &str| format!("{}, state {k}: {f}", c.name);

            // Poses: the description's link frames and the tip, numerically from the description.
            let poses = e.with_q("link_poses", &q);
            let frames = link_frames(&c.robot, &q);
            for (j, frame) in frames.iter().enumerate() {
                assert_close(&poses[16 * j..16 * (j + 1)], &homogeneous(frame), 1e-10, &tag(&format!("link {j}")));
            }
            let tip = e.with_q("tip_pose", &q);
            assert_close(&tip, &homogeneous(&tip_frame(&c.robot, &q)), 1e-10, &tag("tip_pose"));

            // Jacobian: the numeric one (link frames and joint axes) and central differences of the tip pose.
            let jac = e.with_q("tip_jacobian", &q);
            let numeric = tip_jacobian(&c.robot, &q);
            let want: Vec<f64> = (0..6).flat_map(|r| numeric.iter().map(move |col| col[r])).collect();
            assert_close(&jac, &want, 1e-10, &tag("tip_jacobian vs numeric"));
            for j in 0..n {
                let col: Vec<f64> = (0..6).map(|r| jac[r * n + j]).collect();
                let fd = finite_difference_column(&e, &q, j, 1e-6);
                assert_close(&col, &fd, 1e-7, &tag(&format!("tip_jacobian column {j} vs finite differences")));
            }

            // J̇ q̇: central differences in time of J(q + t q̇) q̇.
            let h = 1e-6;
            let fd: Vec<f64> = e
                .j_times(&along(&q, &qd, h), &qd)
                .iter()
                .zip(e.j_times(&along(&q, &qd, -h), &qd))
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect();
            assert_close(&e.jdot_qd(&q, &qd), &fd, 1e-7, &tag("tip_jacobian_dot_qd vs finite differences"));
        }
    }
}

#[test]
fn locking_trailing_joints_keeps_the_tip_where_it_was() {
    let (mut full, _) = Robot::load("puma560", None, None).unwrap();
    full.tool = Transform::from_xyz_rpy([0.01, 0.02, 0.2], [0.0, 0.5, 0.0]);
    let wrist = [(3, 0.4), (4, -0.7), (5, 1.2)];
    let reduced = lock_joints(&full, &wrist).unwrap();
    let built = build(&reduced).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let [q, ..] = random_state(&reduced, &mut rng);
        let q_full: Vec<f64> = q.iter().copied().chain(wrist.iter().map(|w| w.1)).collect();
        let want = homogeneous(&tip_frame(&full, &q_full));
        assert_close(&homogeneous(&tip_frame(&reduced, &q)), &want, 1e-12, "numeric tip of the locked robot");
        let none = vec![0.0; 3];
        let got = call(&built, "tip_pose", [&q, &none, &none, &none, &none, &none]);
        assert_close(&got, &want, 1e-10, "generated tip of the locked robot");
    }
}

/// A two-joint arm in the TOML format with the given top-level lines.
fn two_link(top: &str) -> String {
    let joint = |name: &str| {
        format!(
            "[[joint]]\nname = \"{name}\"\ntype = \"revolute\"\na = 0.4\nalpha = 0.0\nd = 0.0\n\n[joint.link]\n\
             mass = 1.0\ncom = [0.2, 0.0, 0.0]\ninertia = {{ about = \"com\", xx = 0.01, yy = 0.01, zz = 0.01 }}\n\n"
        )
    };
    format!("name = \"two\"\nconvention = \"standard\"\n{top}\n\n{}{}", joint("q1"), joint("q2"))
}

fn toml_error(top: &str) -> String {
    match Robot::from_toml_str(&two_link(top), "two.toml") {
        Ok(_) => panic!("`{top}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_tool_table_places_the_tip_and_is_checked() {
    let (plain, _) = Robot::from_toml_str(&two_link(""), "two.toml").unwrap();
    assert_eq!(plain.tool, Transform::IDENTITY);
    let (robot, _) =
        Robot::from_toml_str(&two_link("tool = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, \"pi/2\", 0.3] }"), "two.toml")
            .unwrap();
    let want = Transform::from_xyz_rpy([0.0, 0.0, 0.1], [0.0, std::f64::consts::FRAC_PI_2, 0.3]);
    assert_eq!(robot.tool, want);
    // The tip is the last link frame moved by the tool: at q = 0 the arm lies along x, 0.8 m long.
    let tip = tip_frame(&robot, &[0.0, 0.0]);
    assert_close(&tip.translation, &[0.8, 0.0, 0.1], 1e-15, "tip origin at q = 0");
    let (only_xyz, _) = Robot::from_toml_str(&two_link("tool = { xyz = [0.1, 0.0, 0.0] }"), "two.toml").unwrap();
    assert_eq!(only_xyz.tool, Transform::translation([0.1, 0.0, 0.0]));

    for (top, expected) in [
        ("tool = { xyz = [0.0, 0.1] }", "field `tool.xyz`: must have exactly 3 entries"),
        ("tool = { rpy = [0.0, 0.1, 0.2, 0.3] }", "field `tool.rpy`: must have exactly 3 entries"),
        ("tool = { xyz = [0.0, nan, 0.0] }", "field `tool.xyz`: y entry: must be a finite number"),
        ("tool = { rpy = [0.0, 0.0, inf] }", "field `tool.rpy`: z entry: must be a finite number"),
        ("tool = { xyz = [1e31, 0.0, 0.0] }", "field `tool.xyz`: x entry: 1e31 is too large"),
        ("tool = { xyz = [0.0, 0.0, 0.0], rotation = 1 }", "unknown field `rotation`"),
    ] {
        let message = toml_error(top);
        assert!(message.contains(expected), "`{top}`: got `{message}`, want `{expected}`");
    }
}

#[test]
fn a_urdf_tip_after_fixed_joints_is_the_tool() {
    let text = robots::get("puma560_urdf").unwrap().text;
    let flange = "<joint name=\"flange\" type=\"fixed\">\n    <parent link=\"link6\"/>\n    <child link=\"tool0\"/>\n    \
                  <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>";
    assert!(text.contains(flange), "the flange joint of puma560.urdf");
    let moved = text
        .replace(
            flange,
            &flange.replace("<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0 0 0.05\" rpy=\"0 0 0.3\"/>"),
        )
        .replace(
            "<link name=\"tool0\"/>",
            "<link name=\"tool0\"/>\n  <joint name=\"tcp\" type=\"fixed\">\n    <parent link=\"tool0\"/>\n    \
             <child link=\"tcp\"/>\n    <origin xyz=\"0.01 0 0.1\" rpy=\"0.2 0 0\"/>\n  </joint>\n  <link name=\"tcp\"/>",
        );
    let load = |tip: &str| -> Result<Robot, DescriptionError> {
        let options = UrdfOptions { tip: Some(tip.to_string()), ..Default::default() };
        from_urdf_str(&moved, "puma560.urdf", &options).map(|(r, _)| r)
    };
    let at_link6 = load("link6").unwrap();
    assert_eq!(at_link6.tool, Transform::IDENTITY, "the tip at the last moving link");
    let at_tool0 = load("tool0").unwrap();
    let at_tcp = load("tcp").unwrap();
    let flange_t = Transform::from_xyz_rpy([0.0, 0.0, 0.05], [0.0, 0.0, 0.3]);
    let tcp_t = flange_t.compose(&Transform::from_xyz_rpy([0.01, 0.0, 0.1], [0.2, 0.0, 0.0]));
    assert_close(&homogeneous(&at_tool0.tool), &homogeneous(&flange_t), 1e-15, "tool to tool0");
    assert_close(&homogeneous(&at_tcp.tool), &homogeneous(&tcp_t), 1e-15, "tool to tcp");
    // The generated tip pose is the tcp frame: the last link frame (the same for every tip) moved by the tool.
    let built = build(&at_tcp).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..10 {
        let [q, ..] = random_state(&at_tcp, &mut rng);
        let last = *link_frames(&at_link6, &q).last().unwrap();
        let none = vec![0.0; 6];
        let got = call(&built, "tip_pose", [&q, &none, &none, &none, &none, &none]);
        assert_close(&got, &homogeneous(&last.compose(&tcp_t)), 1e-10, "tip_pose of the tcp");
    }
}
