//! Uses `robot_model!` exactly as a user crate would: a model from a description file next to `Cargo.toml`, and one
//! from an inline DH table, evaluated at a state through their inherent functions and through `RobotModel`.
//!
//! Run with `cargo run -p use-macro`.

use symdyn_macros::robot_model;
use symdyn_model::RobotModel;

// The planar two-link arm of `two_link.toml` (relative to this crate's Cargo.toml).
robot_model!(TwoLink, "two_link.toml");

/// A model from an inline DH table: a rotating column carrying a horizontal sliding arm (R P). Each model lives in
/// its own module (the expansion has a private helper function).
mod column {
    symdyn_macros::robot_model!(Column {
        name: "column",
        convention: standard,
        gravity: [0.0, 0.0, -9.81],
        joints: [
            revolute {
                name: "turn",
                a: 0.0, alpha: -pi/2, d: 0.5,
                mass: 5.0, com: [0.0, 0.2, 0.0], inertia: [0.1, 0.05, 0.1],
                drive: { armature: 0.3, viscous: 1.0 },
            },
            prismatic {
                name: "reach",
                a: 0.0, alpha: 0.0, d: 0.1,
                position_limits: [0.0, 0.6], velocity_limit: 0.5,
                link_name: "arm",
                mass: 2.0, com: [0.0, 0.0, -0.25], inertia: { about: com, xx: 0.04, yy: 0.04, zz: 0.002 },
                drive: { viscous: 20.0 },
            },
        ],
    });
}

fn show<const N: usize>(label: &str, v: &[f64; N]) {
    let items: Vec<String> = v.iter().map(|x| format!("{x:>10.5}")).collect();
    println!("  {label:<26} [{}]", items.join(", "));
}

/// Evaluates a model at one state and checks that the forward dynamics inverts the inverse dynamics.
fn report<const N: usize, const B: usize>(model: &impl RobotModel<N, B>, q: [f64; N], qd: [f64; N], qdd: [f64; N]) {
    let beta = model.nominal_base_parameters();
    println!("{}: {N} joints {:?}, {B} base parameters", model.name(), model.joint_names());
    show("q", &q);
    show("qd", &qd);
    show("qdd", &qdd);
    let tau = model.inverse_dynamics(&q, &qd, &qdd, &beta);
    show("inverse_dynamics τ", &tau);
    show("gravity_torques D", &model.gravity_torques(&q, &beta));
    for (i, row) in model.mass_matrix(&q, &beta).iter().enumerate() {
        show(&format!("mass_matrix H[{i}]"), row);
    }
    let back = model.forward_dynamics(&q, &qd, &tau, &beta);
    show("forward_dynamics(τ)", &back);
    let error = back.iter().zip(&qdd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("  max |forward(inverse(qdd)) − qdd| = {error:.2e}\n");
}

fn main() {
    report(&TwoLink, [0.3, -0.7], [0.5, 1.0], [1.0, -2.0]);
    println!("  TwoLink::BASE_PARAMETER_NAMES = {:?}\n", TwoLink::BASE_PARAMETER_NAMES);
    report(&column::Column, [0.4, 0.3], [0.2, -0.1], [0.5, 1.5]);
}
