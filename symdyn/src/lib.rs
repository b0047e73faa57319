//! symdyn: the dynamic model of a serial robot arm in symbolic form.
//!
//! A robot description (DH table or URDF) becomes a [`robot::Robot`]; [`kinematics`] derives its link transforms and
//! partial velocities as exact sums of terms of the [`expr`] engine; [`dynamics`] derives the inertia matrix
//! `H = [D_ij]`, the Christoffel terms `D_ijk`, gravity `D_i`, the Coriolis matrix and the Slotine–Li regressor, all
//! linear in the standard parameters. [`dynamics::rnea`] is an independent numeric Newton–Euler reference.
//! [`params`] finds the base parameters (closed-form grouping, checked by numeric rank) and the parameter graph;
//! [`codegen`] emits the base-parameter model as nonrecursive Rust (what `symdyn gen` and `robot_model!` write).
//!
//! The modules, bottom up: [`expr`] (polynomials in sines, cosines, states and parameters), [`robot`] (descriptions:
//! TOML DH tables, URDF, joint locking, validation), [`kinematics`] (frame math, the numeric joint frames, the
//! symbolic transforms and partial velocities), [`dynamics`], [`params`], [`codegen`]. The types most programs need
//! are re-exported here.
//!
//! ```
//! use symdyn::dynamics::{SymbolicModel, rnea};
//! use symdyn::expr::linexpr_to_string;
//! use symdyn::robot::Robot;
//!
//! // The paper's SCARA, built into the library by name (a path to a .toml or .urdf file works the same way).
//! let (robot, warnings) = Robot::load("scara", None, None)?;
//! assert!(warnings.is_empty());
//! let model = SymbolicModel::derive(&robot)?;
//!
//! // D_11 as a sum of terms over the standard parameters, like the paper's Appendix 1.
//! let d11 = linexpr_to_string(model.inertia_term(0, 0), &model.names());
//! assert!(d11.contains("ZZ1") && d11.contains("C2"));
//!
//! // The symbolic model and the numeric Newton–Euler recursion agree.
//! let (q, qd, qdd) = ([0.3, -0.5, 0.1, 1.2], [0.4, 0.2, -0.1, 0.7], [1.0, -2.0, 0.5, 0.3]);
//! let tau = model.inverse_dynamics(&q, &qd, &qdd, &model.parameters)?;
//! let reference = rnea::inverse_dynamics(&robot, &q, &qd, &qdd)?;
//! for (a, b) in tau.iter().zip(&reference) {
//!     assert!((a - b).abs() <= 1e-10 * (1.0 + b.abs()));
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// Numeric kernels index several arrays in lockstep; iterator chains would hide the mathematics.
#![allow(clippy::needless_range_loop)]

pub mod codegen;
pub mod dynamics;
pub mod expr;
pub mod kinematics;
pub mod model;
pub mod params;
pub mod robot;

pub use codegen::{CodegenOptions, Generated, generate};
pub use dynamics::{NumericModel, SymbolicModel};
pub use params::{BaseParameters, base_parameters};
pub use robot::{DescriptionError, Robot};
pub use symdyn_model::{RobotKinematics, RobotModel};
