//! The dynamic models of the built-in robots (`symdyn list`), as emitted by `symdyn gen`: one module per robot, each
//! a unit type with the model's constants and nonrecursive, allocation-free functions on fixed-size arrays, and its
//! implementation of [`symdyn_model::RobotModel`].
//!
//! The robot modules are generated files: never edit them by hand. After a change to the generator or to a robot
//! description, regenerate all of them with the one command
//!
//! ```text
//! generated/regenerate
//! ```
//!
//! The test `generated_fresh` (in `tests/`) replays `symdyn gen ROBOT` in memory and fails when a file is stale.
//! Each module carries `#[rustfmt::skip]`: the files are prettyplease output, whose bytes do not depend on the
//! installed rustfmt, and rustfmt would lay them out differently (`cargo fmt --check` would fail).
//!
//! ```
//! use generated::Scara;
//! use symdyn_model::RobotModel;
//!
//! // The forward dynamics undoes the inverse dynamics (tests/generated_models.rs checks this at random states).
//! let beta = Scara.nominal_base_parameters();
//! let (q, qd, qdd) = ([0.1, 0.2, 0.05, 0.3], [0.5, -0.2, 0.1, 0.4], [1.0, 2.0, -0.5, 0.3]);
//! let tau = Scara.inverse_dynamics(&q, &qd, &qdd, &beta);
//! let back = Scara.forward_dynamics(&q, &qd, &tau, &beta);
//! assert!(back.iter().zip(&qdd).all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + b.abs())));
//! ```

/// The paper's 4-DOF SCARA.
#[rustfmt::skip]
pub mod scara;

/// The PUMA 560, 6 DOF (standard DH).
#[rustfmt::skip]
pub mod puma560;

/// The PUMA 560's first three joints, wrist locked and lumped into link 3.
#[rustfmt::skip]
pub mod puma560_3dof;

/// The 7-DOF arm with the Franka Emika Panda geometry (modified DH).
#[rustfmt::skip]
pub mod panda;

/// The PUMA 560 written as URDF. Its description names the robot `puma560`, hence the type `Puma560` here too.
#[rustfmt::skip]
pub mod puma560_urdf;

/// The EMPS benchmark axis: one prismatic joint with mass and friction.
#[rustfmt::skip]
pub mod emps;

pub use emps::Emps;
pub use panda::Panda;
pub use puma560::Puma560;
pub use puma560_3dof::Puma5603Dof;
pub use puma560_urdf::Puma560 as Puma560Urdf;
pub use scara::Scara;
