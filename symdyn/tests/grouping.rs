//! Closed-form base parameters against independent numeric computations, for every built-in robot:
//! the grouping and the numeric reduction agree in count and span; the closed-form values equal `K π` with `K`
//! fitted by least squares on the sampled regressors; `Y_b β = Y π`; `Y_b` has full column rank; known counts.

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::dynamics::SymbolicModel;
use symdyn::expr::{Env, Poly, Var, VarKind, poly_to_string};
use symdyn::params::{BaseColumns, base_parameters};
use symdyn::robot::Robot;

fn load(name: &str) -> Robot {
    Robot::load(name, None, None).unwrap_or_else(|e| panic!("{name}: {e}")).0
}

/// Stacks the full regressor `Y` and the grouping's base regressor `Y_b` at seeded random states.
fn stacked(
    model: &SymbolicModel,
    robot: &Robot,
    g: &symdyn::params::grouping::Grouping,
    states: usize,
    seed: u64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = model.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (p, b) = (model.layout.len(), g.parameters.len());
    let mut y = DMatrix::zeros(states * n, p);
    let mut yb = DMatrix::zeros(states * n, b);
    for s in 0..states {
        let mut st: [Vec<f64>; 4] = Default::default();
        for j in &robot.joints {
            let (lo, hi) = j.limits.position;
            let v = j.limits.velocity;
            st[0].push(rng.random_range(lo..hi));
            for x in st.iter_mut().skip(1) {
                x.push(rng.random_range(-v..v));
            }
        }
        let full = model.slotine_li_regressor(&st[0], &st[1], &st[2], &st[3]).unwrap();
        let base = g.base_regressor(model, &st[0], &st[1], &st[2], &st[3]).unwrap();
        for i in 0..n {
            for k in 0..p {
                y[(s * n + i, k)] = full[i][k];
            }
            for k in 0..b {
                yb[(s * n + i, k)] = base[i][k];
            }
        }
    }
    (y, yb)
}

fn cases() -> Vec<(String, Robot)> {
    let mut out = Vec::new();
    for d in robots::ALL {
        let robot = load(d.name);
        out.push((format!("{} (rigid body)", d.name), robot.without_drives()));
        out.push((d.name.to_string(), robot));
    }
    out
}

#[test]
fn closed_forms_agree_with_the_numeric_reduction() {
    for (name, robot) in cases() {
        let model = SymbolicModel::derive(&robot).unwrap();
        let base = base_parameters(&model, &robot).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            base.agree(),
            "{name}: closed forms ({}) and numeric ({}) disagree: {:?}",
            base.grouping.parameters.len(),
            base.numeric.base_count(),
            base.agreement.notes
        );
    }
}

#[test]
fn closed_form_values_are_least_squares_k_times_pi() {
    for (name, robot) in cases() {
        let model = SymbolicModel::derive(&robot).unwrap();
        let g = base_parameters(&model, &robot).unwrap().grouping;
        let (y, yb) = stacked(&model, &robot, &g, 60, 91);
        // K from Y_b K = Y by Householder QR: an independent numeric K for the same base columns.
        let qr = yb.clone().qr();
        let k = qr.r().solve_upper_triangular(&(qr.q().transpose() * &y)).expect("Y_b has full column rank");
        let pi = nalgebra::DVector::from_column_slice(&model.parameters);
        let numeric = &k * &pi;
        for (b, p) in g.parameters.iter().enumerate() {
            let err = (numeric[b] - p.value).abs();
            assert!(
                err <= 1e-8 * (1.0 + p.value.abs()),
                "{name}: {} closed form {} but numeric K·π {} ({})",
                p.name,
                p.value,
                numeric[b],
                poly_to_string(&p.expression, &model.names())
            );
        }
        // And the whole K, entry by entry, against the closed forms' coefficients.
        let ks = g.k_matrix(&model);
        let diff = (&k - &ks).abs().max();
        assert!(diff <= 1e-8 * (1.0 + ks.abs().max()), "{name}: K differs by {diff:e}");
    }
}

#[test]
fn base_regressor_reproduces_the_torque_and_has_full_rank() {
    for (name, robot) in cases() {
        let model = SymbolicModel::derive(&robot).unwrap();
        let g = base_parameters(&model, &robot).unwrap().grouping;
        let (y, yb) = stacked(&model, &robot, &g, 50, 92);
        let beta = nalgebra::DVector::from_iterator(g.parameters.len(), g.parameters.iter().map(|p| p.value));
        let pi = nalgebra::DVector::from_column_slice(&model.parameters);
        let (tau, tau_b) = (&y * &pi, &yb * &beta);
        let e = (&tau - &tau_b).norm() / tau.norm().max(1e-9);
        assert!(e <= 1e-10, "{name}: Y_b β vs Y π relative error {e:e}");
        // Full column rank of the column-scaled base regressor.
        let mut scaled = yb.clone();
        for mut c in scaled.column_iter_mut() {
            let n = c.norm();
            assert!(n > 0.0, "{name}: a base regressor column is zero");
            c /= n;
        }
        let sv = scaled.svd(false, false).singular_values;
        let (smin, smax) = (sv.min(), sv.max());
        assert!(smin > 1e-8 * smax, "{name}: base regressor is rank deficient (σ_min/σ_max = {:e})", smin / smax);
    }
}

#[test]
fn known_counts() {
    let count = |name: &str, rigid: bool| {
        let robot = if rigid { load(name).without_drives() } else { load(name) };
        let model = SymbolicModel::derive(&robot).unwrap();
        (model.layout.len(), base_parameters(&model, &robot).unwrap().grouping.parameters.len())
    };
    // PUMA 560: 60 standard inertial parameters reduce to 36 (Sheu & Walker 1991; Khalil & Dombre).
    assert_eq!(count("puma560", true), (60, 36));
    assert_eq!(count("puma560_urdf", true), (60, 36));
    // Panda geometry: 43 inertial base parameters (Gaz et al., RA-L 2019).
    assert_eq!(count("panda", true), (70, 43));
    // With drives, the armature of joint 1 (about a fixed axis) and of joint 2 (perpendicular to it) fold into
    // ZZR1 and ZZR2; every other drive term is its own base parameter: 36 + 24 − 2.
    assert_eq!(count("puma560", false), (84, 58));
}

/// The closed forms print in the paper's style; two of them checked against hand derivations.
#[test]
fn closed_forms_match_hand_derivations() {
    let robot = load("scara");
    let model = SymbolicModel::derive(&robot).unwrap();
    let base = base_parameters(&model, &robot).unwrap();
    let names = model.names();
    let param = |n: &str| Poly::var(Var::param(names.params.iter().position(|p| p == n).unwrap()));
    let sym = |n: &str| Poly::var(Var::symbol(names.symbols.iter().position(|p| p == n).unwrap()));
    let find =
        |n: &str| base.parameters().iter().find(|p| p.name == n).unwrap_or_else(|| panic!("no {n}")).expression.clone();
    // Link 2 about joint axis 2 carries links 3 and 4: first moments along the arm (the paper's P5/a1 part).
    let want = param("MX2").add(&param("M2").mul(&sym("a2"))).add(&param("MX3"));
    assert_eq!(find("MXR2"), want, "MXR2 = {}", poly_to_string(&find("MXR2"), &names));
    // Joint 1 inertia about the base axis: link 1 about axis 1, link 2's mass carried to distance a1, armature.
    let a1 = sym("a1");
    let want = param("ZZ1")
        .add(&param("MX1").mul(&a1).scale(2.0))
        .add(&param("M1").mul(&a1.mul(&a1)))
        .add(&param("M2").mul(&a1.mul(&a1)))
        .add(&param("IA1"));
    assert_eq!(find("ZZR1"), want, "ZZR1 = {}", poly_to_string(&find("ZZR1"), &names));
    let env = Env::new().with(VarKind::Param, &model.parameters).with(VarKind::Symbol, &model.symbols.values);
    assert!((want.eval(&env) - 2.407).abs() < 1e-12);
}

/// Special cases: a parameter that never acts, a zero-length link, an axis parallel to gravity.
#[test]
fn special_geometries() {
    // Three revolute joints meeting at one point (a spherical wrist on a fixed base: every a = d = 0), the first
    // axis vertical (parallel to gravity).
    let toml = r#"
name = "wrist"
convention = "modified"
[[joint]]
type = "revolute"
a = 0.0
alpha = 0.0
d = 0.0
[joint.link]
mass = 1.0
com = [0.1, 0.0, 0.05]
inertia = { about = "com", xx = 0.01, yy = 0.02, zz = 0.025 }
[[joint]]
type = "revolute"
a = 0.0
alpha = "-pi/2"
d = 0.0
[joint.link]
mass = 1.0
com = [0.0, 0.1, 0.0]
inertia = { about = "com", xx = 0.01, yy = 0.02, zz = 0.025 }
[[joint]]
type = "revolute"
a = 0.0
alpha = "pi/2"
d = 0.0
[joint.link]
mass = 0.5
com = [0.0, 0.0, 0.1]
inertia = { about = "com", xx = 0.01, yy = 0.01, zz = 0.005 }
"#;
    let (robot, _) = Robot::from_toml_str(toml, "wrist.toml").unwrap();
    let robot = robot.without_drives();
    let model = SymbolicModel::derive(&robot).unwrap();
    let base = base_parameters(&model, &robot).unwrap();
    assert!(base.agree(), "{:?}", base.agreement.notes);
    // The mass of link 1 sits on a fixed point: it never acts, and the numeric reduction says so by name.
    let never = base.numeric.unidentifiable_names(&model.layout);
    assert!(never.contains(&"M1".to_string()), "never acting: {never:?}");
    // Masses at the common centre never act either: with a = d = 0 everywhere, M2 and M3 have no lever.
    assert!(never.contains(&"M2".to_string()) && never.contains(&"M3".to_string()), "never acting: {never:?}");
    let (y, yb) = {
        let g = &base.grouping;
        stacked(&model, &robot, g, 40, 93)
    };
    let beta = nalgebra::DVector::from_iterator(base.parameters().len(), base.parameters().iter().map(|p| p.value));
    let pi = nalgebra::DVector::from_column_slice(&model.parameters);
    let e = (&y * &pi - &yb * &beta).norm() / (&y * &pi).norm();
    assert!(e <= 1e-10, "Y_b β vs Y π: {e:e}");
}

/// The grouping run on the numeric model (recursions, nothing expanded) gives the same closed forms, names, values
/// and exactness as on the expanded symbolic model, and the same numeric reduction, for every built-in robot.
#[test]
fn numeric_and_symbolic_models_give_the_same_closed_forms() {
    use symdyn::dynamics::NumericModel;
    for (name, robot) in cases() {
        let symbolic = SymbolicModel::derive(&robot).unwrap();
        let numeric = NumericModel::new(&robot).unwrap();
        let from_symbolic = base_parameters(&symbolic, &robot).unwrap();
        let from_numeric = base_parameters(&numeric, &robot).unwrap();
        assert!(from_numeric.agree(), "{name}: {:?}", from_numeric.agreement.notes);
        let names = symbolic.names();
        let (a, b) = (from_symbolic.parameters(), from_numeric.parameters());
        assert_eq!(a.len(), b.len(), "{name}: count");
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.name, y.name, "{name}");
            assert_eq!(
                poly_to_string(&x.expression, &names),
                poly_to_string(&y.expression, &names),
                "{name}: closed form of {}",
                x.name
            );
            assert_eq!(x.exact, y.exact, "{name}: exactness of {}", x.name);
            assert!((x.value - y.value).abs() <= 1e-12 * x.value.abs().max(1.0), "{name}: value of {}", x.name);
        }
        assert_eq!(from_symbolic.numeric.independent, from_numeric.numeric.independent, "{name}: numeric base");
        let (ks, kn) = (&from_symbolic.numeric.k, &from_numeric.numeric.k);
        assert!((ks - kn).amax() <= 1e-9 * ks.amax().max(1.0), "{name}: K differs");
    }
}
