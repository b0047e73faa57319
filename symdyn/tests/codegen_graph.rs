//! The generated functions, evaluated directly on their expression graph, against the symbolic model and the
//! numeric Newton–Euler recursion, for every built-in robot.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn::codegen::{Built, build};
use symdyn::dynamics::{SymbolicModel, rnea};
use symdyn::robot::Robot;
use symdyn::robot::sampling::random_state;

mod support;
use support::graph_eval::{call, close};

struct Case {
    name: String,
    robot: Robot,
    built: Built,
}

fn cases() -> Vec<Case> {
    robots::ALL
        .iter()
        .map(|d| {
            let (robot, _) = Robot::load(d.name, None, None).unwrap();
            let built = build(&robot).unwrap_or_else(|e| panic!("{}: {e}", d.name));
            Case { name: d.name.to_string(), robot, built }
        })
        .collect()
}

#[test]
fn generated_functions_equal_the_symbolic_model_and_rnea() {
    for c in cases() {
        // The expanded Lagrangian model, derived independently of the recursions the graph was built from.
        let m = &SymbolicModel::derive(&c.robot).unwrap();
        let n = m.dof();
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        for k in 0..100 {
            let [q, qd, qrd, qrdd] = random_state(&c.robot, &mut rng);
            let qdd = qrdd.clone();
            let tag = |f: &str| format!("{}, state {k}: {f}", c.name);
            let none: Vec<f64> = vec![0.0; n];
            let tau = call(&c.built, "inverse_dynamics", [&q, &qd, &qdd, &none, &none, &none]);
            close(&tau, &rnea::inverse_dynamics(&c.robot, &q, &qd, &qdd).unwrap(), &tag("inverse_dynamics vs RNEA"));
            let h = call(&c.built, "mass_matrix", [&q, &none, &none, &none, &none, &none]);
            let hs: Vec<f64> = m.mass_matrix(&q, &m.parameters).unwrap().concat();
            close(&h, &hs, &tag("mass_matrix"));
            let grav = call(&c.built, "gravity_torques", [&q, &none, &none, &none, &none, &none]);
            close(&grav, &m.gravity_torques(&q, &m.parameters).unwrap(), &tag("gravity_torques"));
            let cm = call(&c.built, "coriolis_matrix", [&q, &qd, &none, &none, &none, &none]);
            let cs: Vec<f64> = m.coriolis_matrix(&q, &qd, &m.parameters).unwrap().concat();
            close(&cm, &cs, &tag("coriolis_matrix"));
            // Slotine–Li regressor times β against the symbolic full regressor times π, with q̇_r ≠ q̇.
            let y = call(&c.built, "slotine_li_regressor", [&q, &qd, &none, &qrd, &qrdd, &none]);
            let beta: Vec<f64> = c.built.grouping.parameters.iter().map(|p| p.value).collect();
            let b = beta.len();
            let yb: Vec<f64> = (0..n).map(|i| (0..b).map(|j| y[i * b + j] * beta[j]).sum()).collect();
            let ys = m.slotine_li_regressor(&q, &qd, &qrd, &qrdd).unwrap();
            let want: Vec<f64> = ys.iter().map(|row| row.iter().zip(&m.parameters).map(|(a, p)| a * p).sum()).collect();
            close(&yb, &want, &tag("slotine_li_regressor · β"));
            // Forward dynamics inverts the inverse dynamics.
            let qdd_back = call(&c.built, "forward_dynamics", [&q, &qd, &none, &none, &none, &tau]);
            close(&qdd_back, &qdd, &tag("forward_dynamics(inverse_dynamics(q̈))"));
            // base_parameters(π) = β.
            let beta_of_pi = call(&c.built, "base_parameters", [&none, &none, &none, &none, &none, &none]);
            close(&beta_of_pi, &beta, &tag("base_parameters(π)"));
        }
    }
}

/// The operation counts of the generated functions (deterministic, counted as `symdyn gen --stats` does): printed
/// for every built-in robot, and those of the PUMA 560 and the Panda held to what the customized recursions reach,
/// so that a change of the builders that costs operations fails here. Before them (spatial Slotine–Li columns, the
/// regressor as derivatives through the backward recursion), the PUMA 560 took 598 / 340 / 78 / 2883 / 1527 / 1094.
#[test]
fn operation_counts() {
    use symdyn::codegen::{CodegenOptions, generate};
    // (robot, function, at most).
    let bounds = [
        ("puma560", "inverse_dynamics", 531),
        ("puma560", "mass_matrix", 331),
        ("puma560", "gravity_torques", 78),
        ("puma560", "coriolis_matrix", 1309),
        ("puma560", "slotine_li_regressor", 767),
        ("puma560", "forward_dynamics", 1008),
        ("puma560", "inverse_dynamics_derivatives", 2591),
        ("puma560", "forward_dynamics_derivatives", 4263),
        ("panda", "inverse_dynamics", 657),
        ("panda", "mass_matrix", 454),
        ("panda", "gravity_torques", 105),
        ("panda", "coriolis_matrix", 2451),
        ("panda", "slotine_li_regressor", 1334),
        ("panda", "forward_dynamics", 1368),
        ("panda", "inverse_dynamics_derivatives", 4253),
        ("panda", "forward_dynamics_derivatives", 6758),
    ];
    for d in robots::ALL {
        let (robot, _) = Robot::load(d.name, None, None).unwrap();
        let stats = generate(&robot, &CodegenOptions::default()).unwrap().stats;
        let row: Vec<String> =
            stats.functions.iter().map(|(f, c)| format!("{f} {}+{}={}", c.add, c.mul, c.total)).collect();
        println!("{}: {}", d.name, row.join(", "));
        for &(_, function, most) in bounds.iter().filter(|b| b.0 == d.name) {
            let got = stats.functions.get(function).map(|c| c.total);
            assert!(
                got.is_some_and(|t| t <= most),
                "{}: {function} takes {got:?} operations, want at most {most}",
                d.name
            );
        }
    }
    // The relation the Coriolis matrix is measured by: a few inverse dynamics.
    let (robot, _) = Robot::load("puma560", None, None).unwrap();
    let stats = generate(&robot, &CodegenOptions::default()).unwrap().stats;
    let (c, id) = (stats.functions["coriolis_matrix"].total, stats.functions["inverse_dynamics"].total);
    assert!(
        c <= 3 * id,
        "puma560: the Coriolis matrix takes {c} operations, {:.2} inverse dynamics",
        c as f64 / id as f64
    );
}
