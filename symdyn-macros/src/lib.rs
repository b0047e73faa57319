//! `robot_model!`: a robot's dynamic model generated into your crate at compile time — a thin shim over
//! `symdyn::codegen`, so the expansion is exactly what `symdyn gen` writes for the same description.
//!
//! # Forms
//!
//! ```text
//! robot_model!(Puma560, "robots/puma560.toml");                          // TOML description (DH)
//! robot_model!(Arm, "arm.urdf");                                          // URDF: root link to the only leaf
//! robot_model!(Arm, "arm.urdf", base = "base_link", tip = "tool0");       // URDF: the chain between two links
//! robot_model!(Puma560, "robots/puma560.toml", no_std);                   // libm instead of std
//! robot_model!(TwoLink { convention: standard, joints: [revolute { … }, …] });   // inline DH table
//! ```
//!
//! The first argument is the name of the generated type; a path is relative to the calling crate's
//! `CARGO_MANIFEST_DIR` (the directory of its `Cargo.toml`). The file is read while the macro expands, and the
//! expansion `include_str!`s it, so Cargo rebuilds the crate when the description changes.
//!
//! The expansion is `pub struct TypeName;`, `impl TypeName { … }` with the description's constants (`DOF`, `BASE`,
//! `JOINT_NAMES`, `BASE_PARAMETERS`, …) and the functions `mass_matrix`, `coriolis_matrix`, `gravity_torques`,
//! `inverse_dynamics`, `slotine_li_regressor`, `base_parameters`, `forward_dynamics`, the kinematics `link_poses`,
//! `tip_pose`, `tip_jacobian`, `tip_jacobian_dot_qd`, the derivatives `inverse_dynamics_derivatives`,
//! `forward_dynamics_derivatives`, a private helper `fn sign`, and `impl symdyn_model::RobotModel<N, B>`,
//! `impl symdyn_model::RobotDerivatives<N, B>` and `impl symdyn_model::RobotKinematics<N>` for `TypeName` (with
//! `no_std` too: the traits are `no_std`). So the calling crate depends on `symdyn-model` (and on `libm` with `no_std`), and each module holds at
//! most one model (the helper's name would clash).
//!
//! A file-based model, evaluated (the description is the paper's SCARA shipped with symdyn):
//!
//! ```
//! use symdyn_model::RobotModel;
//!
//! symdyn_macros::robot_model!(Scara, "../robots/descriptions/scara.toml");
//!
//! let beta = Scara::BASE_PARAMETERS;
//! let (q, qd, qdd) = ([0.1, 0.2, 0.05, -0.3], [0.0; 4], [0.0; 4]);
//! let tau = Scara::inverse_dynamics(&q, &qd, &qdd, &beta);
//! // At rest the torques are the gravity torques; and the runtime trait gives the same model.
//! assert_eq!(tau, Scara::gravity_torques(&q, &beta));
//! assert_eq!(Scara.inverse_dynamics(&q, &qd, &qdd, &beta), tau);
//! ```
//!
//! # The inline DH table
//!
//! The keys mirror the TOML format of `symdyn::robot::toml_format`: the robot-level keys are the same
//! (`name` — default: the type name —, `description`, `convention`, `gravity`, `drive_terms`, `tool`), `[[joint]]` becomes
//! the `joints` list of `revolute { … }` and `prismatic { … }` entries, and the keys of `[joint.link]` sit in the
//! joint: `mass`, `com`, `inertia` (`[xx, yy, zz]` principal moments about the centre of mass, or the table
//! `{ about: com | origin, xx, yy, zz, xy, xz, yz }`) and `link_name`. Joint keys: `name`, `a`, `alpha`, `d`,
//! `theta`, `position_limits`, `velocity_limit`, `acceleration_limit`, `drive: { armature, viscous, coulomb, … }`.
//! Values are numbers, strings, words for the enumerations (`standard`, `modified`, `com`, `motor`, `viscous`),
//! `[…]` arrays, `{ key: value }` tables (`a: { symbol: "a2", value: 0.4 }`) and angles such as `-pi/2`,
//! `3*pi/4` or `90deg`.
//!
//! ```
//! symdyn_macros::robot_model!(TwoLink {
//!     convention: standard,
//!     gravity: [0.0, -9.81, 0.0],
//!     tool: { xyz: [0.3, 0.0, 0.0] },
//!     joints: [
//!         revolute { a: 0.4, alpha: 0.0, d: 0.0, mass: 2.0, com: [-0.2, 0.0, 0.0], inertia: [0.01, 0.02, 0.02],
//!                    drive: { armature: 0.1, viscous: 0.5 } },
//!         revolute { a: 0.3, alpha: 0.0, d: 0.0, mass: 1.0, com: [-0.15, 0.0, 0.0], inertia: [0.005, 0.01, 0.01] },
//!     ],
//! });
//!
//! assert_eq!((TwoLink::DOF, TwoLink::NAME), (2, "TwoLink"));
//! let h = TwoLink::mass_matrix(&[0.0, 0.5], &TwoLink::BASE_PARAMETERS);
//! assert!(h[0][0] > h[1][1] && h[0][1] == h[1][0]);
//! // Stretched out along x, the tip is 0.4 + 0.3 + 0.3 m (the tool) from the base.
//! assert!((TwoLink::tip_pose(&[0.0, 0.0])[0][3] - 1.0).abs() < 1e-12);
//! ```
//!
//! # Errors
//!
//! Mistakes are compile errors at the token at fault, all of them at once: a file that cannot be read (with the
//! path it was looked for at), a description error (the library's message with file, line, joint and field), an
//! unknown option, `base`/`tip` on a TOML file, an unknown key or a bad value of an inline table. The description's
//! warnings (published data that is inconsistent but accepted) are not shown: `symdyn inspect FILE` prints them.

mod expand;

/// Generates a robot's dynamic model: `robot_model!(TypeName, "robot.toml")`, `robot_model!(TypeName, "arm.urdf",
/// base = "base_link", tip = "tool0")`, `robot_model!(TypeName { … })`, each optionally followed by `no_std`.
/// See the crate documentation.
#[proc_macro]
pub fn robot_model(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    expand::expand(input.into()).into()
}
