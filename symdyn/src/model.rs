//! `RobotModel`, `RobotKinematics` and `RobotDerivatives`: the small runtime traits that every generated model
//! implements (the dynamics, the forward kinematics, the partial derivatives of the inverse and forward dynamics),
//! re-exported from the `symdyn-model` crate (no dependencies, `no_std`), so that code running a model never depends
//! on the symbolic engine.

pub use symdyn_model::{DerivativeMatrix, Pose, RobotDerivatives, RobotKinematics, RobotModel};
