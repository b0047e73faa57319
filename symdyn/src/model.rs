//! `RobotModel` and `RobotKinematics`: the small runtime traits that every generated model implements, re-exported
//! from the `symdyn-model` crate (no dependencies, `no_std`), so that code running a model never depends on the
//! symbolic engine.

pub use symdyn_model::{Pose, RobotKinematics, RobotModel};
