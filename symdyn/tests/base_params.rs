//! Numeric base parameters: the known counts (PUMA 560, SCARA, panda), `Y_b β = Y π` and the rank of `Y_b` on fresh
//! random states for every built-in robot, `K π` against a least-squares fit, and the special cases (parameters that
//! never act, zero-length links, a joint axis parallel to gravity, bad input).

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::dynamics::SymbolicModel;
use symdyn::params::BaseColumns;
use symdyn::params::base_params::{BaseError, BaseOptions, NumericBase, numeric_base_parameters};
use symdyn::robot::{ParameterKind, Robot};

const BUILTIN: [&str; 5] = ["scara", "puma560", "puma560_3dof", "panda", "puma560_urdf"];

/// The robot (`rigid`: without drive terms), its model and its numeric base.
fn reduce(robot: &Robot) -> (SymbolicModel, NumericBase) {
    let model = SymbolicModel::derive(robot).expect("derivation succeeds");
    let base = numeric_base_parameters(&model, robot, &BaseOptions::default())
        .unwrap_or_else(|e| panic!("{}: reduction failed: {e}", robot.name));
    (model, base)
}

fn builtin(name: &str, rigid: bool) -> (Robot, SymbolicModel, NumericBase) {
    let (robot, _) = Robot::load(name, None, None).expect("built-in robot");
    let robot = if rigid { robot.without_drives() } else { robot };
    let (model, base) = reduce(&robot);
    (robot, model, base)
}

fn from_toml(text: &str) -> Robot {
    Robot::from_toml_str(text, "test.toml").unwrap_or_else(|e| panic!("description parses: {e}")).0
}

fn index(model: &SymbolicModel, name: &str) -> usize {
    model.layout.parameters.iter().position(|p| p.name == name).unwrap_or_else(|| panic!("no parameter {name}"))
}

/// Fresh random states within the limits, from a generator unrelated to the reduction's.
fn fresh_states(robot: &Robot, count: usize, seed: u64) -> Vec<[Vec<f64>; 4]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let mut s = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
            for j in &robot.joints {
                let (lo, hi) = j.limits.position;
                let v = j.limits.velocity;
                s[0].push(rng.random_range(lo..hi));
                s[1].push(rng.random_range(-v..v));
                s[2].push(rng.random_range(-v..v));
                s[3].push(rng.random_range(-2.0 * v..2.0 * v));
            }
            s
        })
        .collect()
}

/// Random standard parameter values (not physical: every column matters).
fn random_parameters(count: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count).map(|_| rng.random_range(-1.0..1.0)).collect()
}

fn names(model: &SymbolicModel, indices: &[usize]) -> Vec<String> {
    indices.iter().map(|&k| model.layout.parameters[k].name.clone()).collect()
}

// ---------------------------------------------------------------------------------------------------------------
// Known counts.

/// PUMA 560, 6 DOF, rigid body: 60 standard inertial parameters reduce to 36 base parameters — the known result
/// (Sheu–Walker; Khalil–Bennis; `shared/reference/puma560.md`).
#[test]
fn puma560_rigid_body_has_36_base_parameters() {
    let (_, model, base) = builtin("puma560", true);
    assert_eq!(model.layout.len(), 60, "standard parameters");
    assert_eq!(base.base_count(), 36, "base parameters: {:?}", base.base_names(&model.layout));
    // Link 1 turns about z0, which is ±y1 in standard DH with α1 = π/2, and its frame origin stays on that axis:
    // only YY1 acts.
    assert_eq!(
        base.unidentifiable_names(&model.layout),
        ["XX1", "XY1", "XZ1", "YZ1", "ZZ1", "MX1", "MY1", "MZ1", "M1"]
    );
    assert!(base.gap() > 1e10, "gap σ_B/σ_B+1 = {:e}", base.gap());
    assert!(base.residual < 1e-12, "residual {:e}", base.residual);
    // The classical grouping shows: link 1's YY absorbs YY2 (axis 2 ⟂ axis 1), and M6 lands in MXR2 with a2.
    let yyr1 = base.combination(0);
    assert_eq!(model.layout.parameters[base.independent[0]].name, "YY1");
    let yy2 = yyr1.iter().find(|(k, _)| *k == index(&model, "YY2")).map(|p| p.1);
    assert!(yy2.is_some_and(|c| (c - 1.0).abs() < 1e-12), "YYR1 = {}", base.combination_string(0, &model.layout));
}

/// PUMA 560 with its drive terms (armature, viscous, Coulomb, offset: 24 columns): 58 = 36 + 22 base parameters.
///
/// Which drive columns are identifiable, reasoned from the columns themselves (`Y[i, IA_j] = δ_ij q̈_r,j`):
/// - `IA1` is the column `q̈_r,1` in row 1. Link 1 turns about axis 1 only, so `YY1` (its moment about that axis,
///   ±y1) has exactly the same column: `IA1` folds into `YYR1` with coefficient 1, like the paper's
///   `P1 = … + θ_r1 ν1²`.
/// - `IA2` is `q̈_r,2` in row 2. Axis 2 is perpendicular to axis 1 (α1 = π/2) and z2 ∥ z1 (α2 = 0), so the
///   component of link 2's angular velocity along z2 is exactly `q̇2`: `ZZ2` enters the kinetic energy as
///   `½ ZZ2 q̇2²` only and its column is `q̈_r,2` in row 2 as well. `IA2` folds into `ZZR2`. (For the SCARA, whose
///   axis 2 is parallel to axis 1, that component is `q̇1 + q̇2` and `IA2` stays separate: the paper's P12.)
/// - `IA3…IA6`: the axis of joint j ≥ 3 is not perpendicular to all earlier axes, so the moment of link j about
///   its own axis also acts on earlier joints; no inertial column is `q̈_r,j` in row j alone. 4 independent.
/// - `FV_j` (`q̇_r,j`), `FC_j` (`sign q̇_r,j`) and `FO_j` (constant) in row j: no inertial column is linear in
///   `q̇_r` without a `q̇` factor, none is a sign, and none is a nonzero constant (gravity torques are sums of
///   sines and cosines of the joint angles; row 1 has none at all, axis 1 being vertical). 18 independent.
///
/// So 36 + 4 + 18 = 58.
#[test]
fn puma560_drive_terms_add_22_base_parameters() {
    let (_, model, base) = builtin("puma560", false);
    assert_eq!(model.layout.len(), 84, "standard parameters");
    assert_eq!(base.base_count(), 58, "base parameters: {:?}", base.base_names(&model.layout));
    let drives_kept = base.independent.iter().filter(|&&k| model.layout.parameters[k].kind.is_drive()).count();
    assert_eq!(drives_kept, 22, "independent drive columns");
    assert_eq!(base.base_count() - drives_kept, 36, "inertial base parameters with drives");
    let dependent_drives: Vec<String> = base
        .dependent
        .iter()
        .filter(|&&k| model.layout.parameters[k].kind.is_drive())
        .map(|&k| model.layout.parameters[k].name.clone())
        .collect();
    assert_eq!(dependent_drives, ["IA1", "IA2"]);
    for (armature, into) in [("IA1", "YY1"), ("IA2", "ZZ2")] {
        let b = base.independent.iter().position(|&k| k == index(&model, into)).expect("kept");
        let c = base.combination(b).into_iter().find(|(k, _)| *k == index(&model, armature)).map(|p| p.1);
        assert!(
            c.is_some_and(|c| (c - 1.0).abs() < 1e-12),
            "{armature} should enter {} with coefficient 1",
            base.combination_string(b, &model.layout)
        );
    }
}

/// The paper's SCARA (drive terms armature and viscous): 15 base parameters, 8 for the rigid body.
///
/// The paper lists 17 groups P1…P17 (eq. 20), but two pairs of them are multiples of one standard parameter each:
/// `P2 = p_cy4 m4 a2 = a2 MY4` and `P6 = p_cy4 m4 a1 = a1 MY4`, `P3 = a2 MX4` and `P7 = a1 MX4` (link 4's frame is on
/// its axis, so `MX4 = m4 p_cx4`, `MY4 = m4 p_cy4`). With the geometry known, P2/P6 and P3/P7 are fixed ratios: the
/// regressor column of `MY4` is the paper's P2 column times a2 plus its P6 column times a1, one column. The paper's
/// 17 are independent functions of the state, but as functions of the standard parameters they have rank 17 − 2 =
/// 15: the paper identifies two more numbers than the physics has. The other groups map one to one: P1, P8, P5, P4
/// (link 1 and 2 inertia and first moments), P9 (`ZZ4`), P10 and P11 (`M3 + M4` with and without `IA3`, separated
/// by the armature of the prismatic joint 3), P12, P13 (`IA2`, `IA4`; `IA1` folds into P1), P14…P17 (`FV1…FV4`).
///
/// Rigid body: drop P12…P17 (armatures of joints 2 and 4, frictions), and P10 = P11 / g_z once `IA3` is gone
/// (`M3 + M4` multiplies `q̈3 − g_z` in row 3): 15 − 6 − 1 = 8.
#[test]
fn scara_has_15_base_parameters_and_8_for_the_rigid_body() {
    let (_, model, base) = builtin("scara", false);
    assert_eq!(model.layout.len(), 48, "standard parameters");
    assert_eq!(base.base_count(), 15, "base parameters: {:?}", base.base_names(&model.layout));
    // MX4 and MY4 are base parameters by themselves (nothing else groups with them): the paper's P2/P6, P3/P7.
    for single in ["MX4", "MY4"] {
        let b = base.independent.iter().position(|&k| k == index(&model, single)).expect("kept");
        assert_eq!(
            base.combination(b),
            [(index(&model, single), 1.0)],
            "{}",
            base.combination_string(b, &model.layout)
        );
    }
    // IA1 folds into link 1's moment about the vertical axis; IA2, IA3, IA4 and every FV stay independent.
    assert_eq!(names(&model, &base.dependent).iter().filter(|n| n.starts_with("IA")).collect::<Vec<_>>(), ["IA1"]);
    for kept in ["IA2", "IA3", "IA4", "FV1", "FV2", "FV3", "FV4"] {
        assert!(base.independent.contains(&index(&model, kept)), "{kept} should be a base parameter");
    }

    let (_, rigid_model, rigid) = builtin("scara", true);
    assert_eq!(rigid_model.layout.len(), 40, "standard parameters, rigid body");
    assert_eq!(rigid.base_count(), 8, "rigid-body base parameters: {:?}", rigid.base_names(&rigid_model.layout));
}

/// The counts of every built-in robot: (standard, base, rigid-body standard, rigid-body base).
///
/// - puma560_urdf is the same robot as puma560 in other link frames (URDF frames on the joint axes) and without the
///   offset terms: a change of link frame maps each link's 10 parameters invertibly, so the rigid-body count is the
///   same 36; with drives 36 + 4 armatures (IA3…IA6) + 12 frictions = 52.
/// - puma560_3dof (links 1–3): 1 + 7 + 7 = 15, like the first three links of the 6-DOF count; with drives
///   + IA3 + 3 × (FV, FC, FO) = 25.
/// - panda: 43, the published count for the Panda's rigid body (Gaz et al., RA-L 2019); with drives + IA3…IA7 (IA1
///   and IA2 fold into ZZR1 and ZZR2 as for the PUMA) + 14 frictions = 62.
#[test]
fn base_counts_of_every_builtin_robot() {
    let want = [
        ("scara", 48, 15, 40, 8),
        ("puma560", 84, 58, 60, 36),
        ("puma560_3dof", 42, 25, 30, 15),
        ("panda", 91, 62, 70, 43),
        ("puma560_urdf", 78, 52, 60, 36),
    ];
    for (name, standard, base, rigid_standard, rigid_base) in want {
        let (_, model, full) = builtin(name, false);
        let (_, rigid_model, rigid) = builtin(name, true);
        let got = (model.layout.len(), full.base_count(), rigid_model.layout.len(), rigid.base_count());
        assert_eq!(got, (standard, base, rigid_standard, rigid_base), "{name}: (standard, base, rigid, rigid base)");
        // The inertial part of the full model reduces like the rigid body, plus nothing: drive columns never make an
        // inertial column independent.
        let inertial_kept = full.independent.iter().filter(|&&k| !model.layout.parameters[k].kind.is_drive()).count();
        assert_eq!(inertial_kept, rigid_base, "{name}: inertial base parameters with and without drives");
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Y_b β = Y π, the rank of Y_b, and K π against least squares, on states the reduction never saw.

#[test]
fn base_regressor_reproduces_the_torque_of_every_builtin_robot() {
    for name in BUILTIN {
        for rigid in [false, true] {
            let (robot, model, base) = builtin(name, rigid);
            let random = random_parameters(model.layout.len(), 11);
            for (label, pi) in [("description", model.parameters.clone()), ("random", random)] {
                let beta = base.base_values(&pi);
                for (s, [q, qd, qrd, qrdd]) in fresh_states(&robot, 50, 1234).iter().enumerate() {
                    let y = model.slotine_li_regressor(q, qd, qrd, qrdd).expect("evaluates");
                    let yb = base.base_regressor(&model, q, qd, qrd, qrdd).expect("evaluates");
                    let full: Vec<f64> = y.iter().map(|row| row.iter().zip(&pi).map(|(a, b)| a * b).sum()).collect();
                    let reduced: Vec<f64> =
                        yb.iter().map(|row| row.iter().zip(&beta).map(|(a, b)| a * b).sum()).collect();
                    let err = full.iter().zip(&reduced).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
                    let size = full.iter().map(|a| a * a).sum::<f64>().sqrt();
                    assert!(
                        err <= 1e-9 * size,
                        "{name} (rigid: {rigid}, {label} π), state {s}: |Y_b β − Y π| = {err:e}, |Y π| = {size:e}\n\
                         Y π   = {full:?}\nY_b β = {reduced:?}"
                    );
                }
            }
        }
    }
}

/// The stacked base regressor on fresh states and its column norms.
fn stacked_base_regressor(robot: &Robot, model: &SymbolicModel, base: &NumericBase, seed: u64) -> DMatrix<f64> {
    let states = fresh_states(robot, 50, seed);
    let n = robot.dof();
    let mut w = DMatrix::zeros(states.len() * n, base.base_count());
    for (s, [q, qd, qrd, qrdd]) in states.iter().enumerate() {
        let yb = base.base_regressor(model, q, qd, qrd, qrdd).expect("evaluates");
        for (i, row) in yb.iter().enumerate() {
            for (b, &x) in row.iter().enumerate() {
                w[(s * n + i, b)] = x;
            }
        }
    }
    w
}

fn scale_columns(w: &mut DMatrix<f64>) -> Vec<f64> {
    let norms: Vec<f64> = w.column_iter().map(|c| c.norm()).collect();
    for (mut c, &s) in w.column_iter_mut().zip(&norms) {
        c /= s;
    }
    norms
}

#[test]
fn base_regressor_has_full_column_rank_on_fresh_states() {
    for name in BUILTIN {
        for rigid in [false, true] {
            let (robot, model, base) = builtin(name, rigid);
            let mut w = stacked_base_regressor(&robot, &model, &base, 99);
            let norms = scale_columns(&mut w);
            let zero = norms.iter().position(|&s| s == 0.0);
            assert!(zero.is_none(), "{name}: base column {zero:?} is zero on fresh states");
            let sv = w.singular_values();
            let (max, min) = (sv.max(), sv.min());
            assert!(
                min >= 1e-8 * max,
                "{name} (rigid: {rigid}): σ_min/σ_max = {:e} of the scaled {}×{} base regressor",
                min / max,
                w.nrows(),
                w.ncols()
            );
        }
    }
}

/// β from `K π` and β fitted by least squares to `Y π` on fresh states (`Y_b β = Y π`, QR of the column-scaled
/// `Y_b`) agree.
#[test]
fn k_pi_agrees_with_least_squares_on_fresh_states() {
    for name in BUILTIN {
        for rigid in [false, true] {
            let (robot, model, base) = builtin(name, rigid);
            let pi = random_parameters(model.layout.len(), 5);
            let beta = base.base_values(&pi);
            let states = fresh_states(&robot, 50, 77);
            let mut y = Vec::new();
            for [q, qd, qrd, qrdd] in &states {
                for row in model.slotine_li_regressor(q, qd, qrd, qrdd).expect("evaluates") {
                    y.push(row.iter().zip(&pi).map(|(a, b)| a * b).sum::<f64>());
                }
            }
            let y = DVector::from_vec(y);
            let mut w = stacked_base_regressor(&robot, &model, &base, 77);
            let norms = scale_columns(&mut w);
            let b = w.ncols();
            let qr = w.qr();
            let mut rhs = y.clone();
            qr.q_tr_mul(&mut rhs);
            let scaled = qr.r().solve_upper_triangular(&rhs.rows(0, b).into_owned()).expect("full rank");
            let fitted: Vec<f64> = scaled.iter().zip(&norms).map(|(x, s)| x / s).collect();
            // Compare in the scaled coordinates s_b β_b (torque per base column), relative to the torques.
            let diff = fitted.iter().zip(&beta).zip(&norms).map(|((f, k), s)| ((f - k) * s).powi(2)).sum::<f64>();
            assert!(
                diff.sqrt() <= 1e-9 * y.norm(),
                "{name} (rigid: {rigid}): |S (β_ls − Kπ)| = {:e}, |Y π| = {:e}\nβ_ls = {fitted:?}\nK π  = {beta:?}",
                diff.sqrt(),
                y.norm()
            );
        }
    }
}

/// Another seed and another number of states give the same base and the same `K`.
#[test]
fn the_base_does_not_depend_on_the_sample() {
    for name in ["puma560", "scara"] {
        let (robot, model, base) = builtin(name, false);
        let other =
            numeric_base_parameters(&model, &robot, &BaseOptions { samples: Some(123), seed: 42, tolerance: None })
                .expect("reduces");
        assert_eq!(other.samples, 123);
        assert_eq!(other.independent, base.independent, "{name}: kept columns");
        assert_eq!(other.dependent, base.dependent, "{name}: dependent columns");
        assert_eq!(other.unidentifiable, base.unidentifiable, "{name}: unidentifiable columns");
        let diff = (&other.k - &base.k).abs().max();
        assert!(diff < 1e-10 * base.k.abs().max(), "{name}: K differs by {diff:e}");
        // The default sample has at least 5 rows per standard parameter.
        assert!(base.samples * robot.dof() >= 5 * model.layout.len(), "{name}: {} states", base.samples);
        assert_eq!(base.singular_values.len(), model.layout.len());
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Special cases and bad input.

const ONE_JOINT: &str = r#"
name = "one_joint"
convention = "standard"
gravity = GRAVITY
drive_terms = DRIVES

[[joint]]
type = "revolute"
a = 0.0
alpha = 0.0
d = 0.0

[joint.link]
mass = 2.0
com = [0.1, 0.05, 0.02]
inertia = { about = "com", xx = 0.01, yy = 0.02, zz = 0.03 }

[joint.drive]
armature = 0.1
viscous = 0.5
"#;

fn one_joint(gravity: &str, drives: &str) -> Robot {
    from_toml(&ONE_JOINT.replace("GRAVITY", gravity).replace("DRIVES", drives))
}

/// A single joint about a vertical axis, its link frame on the axis: the axis is parallel to gravity, so the link's
/// weight exerts no torque; the link turns about z only and its origin stays put. Only `ZZ1` acts; the other nine
/// never act and are reported by name. The armature acts exactly like `ZZ1` and folds into it.
#[test]
fn joint_axis_parallel_to_gravity_leaves_only_zz1() {
    let robot = one_joint("[0.0, 0.0, -9.81]", "[]");
    let (model, base) = reduce(&robot);
    assert_eq!(base.base_names(&model.layout), ["ZZ1"]);
    assert_eq!(
        base.unidentifiable_names(&model.layout),
        ["XX1", "XY1", "XZ1", "YY1", "YZ1", "MX1", "MY1", "MZ1", "M1"]
    );
    assert!(base.dependent.is_empty(), "dependent: {:?}", names(&model, &base.dependent));

    let robot = one_joint("[0.0, 0.0, -9.81]", r#"["armature", "viscous"]"#);
    let (model, base) = reduce(&robot);
    assert_eq!(base.base_names(&model.layout), ["ZZR1", "FV1"]);
    assert_eq!(base.combination_string(0, &model.layout), "ZZR1 = ZZ1 + IA1");
    assert_eq!(names(&model, &base.dependent), ["IA1"]);
    let beta = base.base_values(&model.parameters);
    let zz1 = model.parameters[index(&model, "ZZ1")];
    assert!((beta[0] - (zz1 + 0.1)).abs() < 1e-12, "ZZR1 = {} want {}", beta[0], zz1 + 0.1);
    assert!((beta[1] - 0.5).abs() < 1e-15, "FV1 = {}", beta[1]);
}

/// The same joint with gravity perpendicular to its axis (a pendulum): the first moments MX1 and MY1 now act
/// through gravity, so the base is ZZ1, MX1, MY1.
#[test]
fn joint_axis_perpendicular_to_gravity_adds_the_first_moments() {
    let robot = one_joint("[0.0, -9.81, 0.0]", "[]");
    let (model, base) = reduce(&robot);
    assert_eq!(base.base_names(&model.layout), ["ZZ1", "MX1", "MY1"]);
    assert_eq!(base.unidentifiable_names(&model.layout), ["XX1", "XY1", "XZ1", "YY1", "YZ1", "MZ1", "M1"]);
}

const ZERO_LENGTH: &str = r#"
name = "zero_length"
convention = "modified"
drive_terms = []

[[joint]]
type = "revolute"
a = 0.0
alpha = 0.0
d = 0.0

[joint.link]
mass = 3.0
com = [0.05, 0.02, 0.1]
inertia = { about = "com", xx = 0.02, yy = 0.03, zz = 0.04 }

[[joint]]
type = "revolute"
a = 0.0
alpha = ALPHA2
d = 0.0

[joint.link]
mass = 2.0
com = [0.2, 0.03, 0.01]
inertia = { about = "com", xx = 0.01, yy = 0.05, zz = 0.06, xy = 0.001 }
"#;

/// Two perpendicular, intersecting axes (a zero-length link: a = d = 0 between joints 1 and 2), axis 1 vertical.
///
/// Modified DH puts frame 2 at the intersection, which never moves: `M2` and `MZ2` (along axis 2, which stays
/// horizontal) never act, nor do the nine link-1 parameters other than `ZZ1`. Link 2's angular velocity in frame 2
/// is `q̇1 (∓S2, ∓C2, 0) + q̇2 z`, so `YY2` enters as `½ q̇1² (YY2 C2² + XX2 S2²) = ½ q̇1² (YY2 + (XX2 − YY2) S2²)`:
/// `YY2` is dependent (`ZZR1 = ZZ1 + YY2`, `XXR2 = XX2 − YY2`). Base: ZZR1, XXR2, XY2, XZ2, YZ2, ZZ2, MX2, MY2 = 8.
#[test]
fn zero_length_link_between_perpendicular_axes() {
    let robot = from_toml(&ZERO_LENGTH.replace("ALPHA2", "\"-pi/2\""));
    let (model, base) = reduce(&robot);
    assert_eq!(base.base_names(&model.layout), ["ZZR1", "XXR2", "XY2", "XZ2", "YZ2", "ZZ2", "MX2", "MY2"]);
    assert_eq!(
        base.unidentifiable_names(&model.layout),
        ["XX1", "XY1", "XZ1", "YY1", "YZ1", "MX1", "MY1", "MZ1", "M1", "MZ2", "M2"]
    );
    assert_eq!(names(&model, &base.dependent), ["YY2"]);
    assert_eq!(base.combination_string(0, &model.layout), "ZZR1 = ZZ1 + YY2");
    assert_eq!(base.combination_string(1, &model.layout), "XXR2 = XX2 - YY2");
}

/// A zero-length link between parallel axes makes them coincide (α = 0): both links turn about the same vertical
/// axis with their origins on it, so only ZZ1 and ZZ2 act — 2 base parameters, 18 never act. No panic, no
/// spurious rank from the degenerate chain.
#[test]
fn zero_length_link_between_coincident_axes() {
    let robot = from_toml(&ZERO_LENGTH.replace("ALPHA2", "0.0"));
    let (model, base) = reduce(&robot);
    assert_eq!(base.base_names(&model.layout), ["ZZ1", "ZZ2"]);
    assert_eq!(base.unidentifiable.len(), 18, "{:?}", base.unidentifiable_names(&model.layout));
}

/// A zero-length link inside a longer chain does not change the count: the 3R arm "axis 1 vertical, axis 2 ⟂ and
/// intersecting it, axis 3 ∥ axis 2 at distance 0.4" has 1 + 7 + 7 = 15 base parameters like the PUMA's first
/// three links (which have offsets d3, a3), with M2 and MZ2 never acting instead of being regrouped.
#[test]
fn zero_length_link_inside_a_chain() {
    let text = ZERO_LENGTH.replace("ALPHA2", "\"-pi/2\"")
        + r#"
[[joint]]
type = "revolute"
a = 0.4
alpha = 0.0
d = 0.0

[joint.link]
mass = 1.5
com = [0.15, 0.0, 0.02]
inertia = { about = "com", xx = 0.004, yy = 0.02, zz = 0.02 }
"#;
    let robot = from_toml(&text);
    let (model, base) = reduce(&robot);
    assert_eq!(base.base_count(), 15, "{:?}", base.base_names(&model.layout));
    assert_eq!(
        base.unidentifiable_names(&model.layout),
        ["XX1", "XY1", "XZ1", "YY1", "YZ1", "MX1", "MY1", "MZ1", "M1", "MZ2", "M2"]
    );
    let (_, _, puma3) = builtin("puma560_3dof", true);
    assert_eq!(base.base_count(), puma3.base_count());
}

#[test]
fn a_robot_without_joints_is_an_error() {
    let (scara, _) = Robot::load("scara", None, None).expect("built-in robot");
    let model = SymbolicModel::derive(&scara).expect("derives");
    let empty = Robot { joints: Vec::new(), ..scara.clone() };
    let err = numeric_base_parameters(&model, &empty, &BaseOptions::default()).expect_err("no joints");
    assert!(matches!(err, BaseError::NoJoints { .. }), "{err}");
    assert!(err.to_string().contains("no joints"), "{err}");
}

#[test]
fn a_model_of_another_robot_is_an_error() {
    let (scara, _) = Robot::load("scara", None, None).expect("built-in robot");
    let (puma, _) = Robot::load("puma560", None, None).expect("built-in robot");
    let model = SymbolicModel::derive(&scara).expect("derives");
    let err = numeric_base_parameters(&model, &puma, &BaseOptions::default()).expect_err("mismatch");
    assert!(matches!(err, BaseError::RobotMismatch { model_dof: 4, robot_dof: 6, .. }), "{err}");

    // A base used with another model, or a state of the wrong length: errors, not panics.
    let base = numeric_base_parameters(&model, &scara, &BaseOptions::default()).expect("reduces");
    let puma_model = SymbolicModel::derive(&puma).expect("derives");
    let z6 = [0.0; 6];
    let err = base.base_regressor(&puma_model, &z6, &z6, &z6, &z6).expect_err("other model");
    assert!(matches!(err, BaseError::LayoutMismatch { base: 48, model: 84 }), "{err}");
    let z3 = [0.0; 3];
    let err = base.base_regressor(&model, &z3, &z3, &z3, &z3).expect_err("short state");
    assert!(matches!(err, BaseError::Model(_)), "{err}");
}

/// A geometric symbol with a NaN value makes the regressor NaN: the error names the state, the joint and the
/// parameter column.
#[test]
fn a_non_finite_regressor_is_an_error_naming_the_column() {
    let (scara, _) = Robot::load("scara", None, None).expect("built-in robot");
    let mut model = SymbolicModel::derive(&scara).expect("derives");
    let a1 = model.symbols.names.iter().position(|n| n == "a1").expect("symbol a1");
    model.symbols.values[a1] = f64::NAN;
    let err = numeric_base_parameters(&model, &scara, &BaseOptions::default()).expect_err("NaN");
    match &err {
        BaseError::NonFinite { sample, joint, parameter, value } => {
            assert_eq!((*sample, *joint), (0, 1), "{err}");
            assert!(value.is_nan());
            let kind = model.layout.parameters.iter().find(|p| &p.name == parameter).map(|p| p.kind);
            assert!(matches!(kind, Some(ParameterKind::Inertial { .. })), "{err}");
            assert!(err.to_string().contains(parameter.as_str()), "{err}");
        }
        other => panic!("want NonFinite, got {other}"),
    }
}

#[test]
fn bad_options_are_errors() {
    let (scara, _) = Robot::load("scara", None, None).expect("built-in robot");
    let model = SymbolicModel::derive(&scara).expect("derives");
    let few = BaseOptions { samples: Some(11), ..BaseOptions::default() };
    let err = numeric_base_parameters(&model, &scara, &few).expect_err("44 rows < 48 parameters");
    assert!(matches!(err, BaseError::TooFewSamples { samples: 11, rows: 44, parameters: 48 }), "{err}");
    for tolerance in [0.0, -1e-10, 1.0, f64::NAN] {
        let options = BaseOptions { tolerance: Some(tolerance), ..BaseOptions::default() };
        let err = numeric_base_parameters(&model, &scara, &options).expect_err("bad tolerance");
        assert!(matches!(err, BaseError::InvalidTolerance { .. }), "τ = {tolerance}: {err}");
    }
}

/// A tolerance inside the spread of the independent columns' residuals makes the greedy pass and the SVD count
/// differently: the reduction says so instead of returning a base that depends on the method.
#[test]
fn a_tolerance_that_splits_the_independent_columns_is_reported() {
    let (puma, _) = Robot::load("puma560", None, None).expect("built-in robot");
    let model = SymbolicModel::derive(&puma).expect("derives");
    let options = BaseOptions { tolerance: Some(0.5), ..BaseOptions::default() };
    let err = numeric_base_parameters(&model, &puma, &options).expect_err("inconsistent");
    match &err {
        BaseError::InconsistentRank { greedy, svd, .. } => assert_ne!(greedy, svd, "{err}"),
        other => panic!("want InconsistentRank, got {other}"),
    }
}
