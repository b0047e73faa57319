//! `RobotModel`: the small runtime trait that every generated model implements, re-exported from the `symdyn-model`
//! crate (no dependencies, `no_std`), so that code running a model never depends on the symbolic engine; and
//! `RobotDerivatives`, the partial derivatives of its inverse and forward dynamics.

pub use symdyn_model::{DerivativeMatrix, RobotDerivatives, RobotModel};
