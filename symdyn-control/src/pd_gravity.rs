//! PD control with gravity compensation: `τ = K_P e + K_D ė + D̂(q)`, where `D̂` is the model's torque at rest (gravity
//! and constant drive offsets) with fixed estimates. With exact gravity it brings the arm to any set point; on a moving
//! reference the error is bounded, not zero.

use crate::error::{ControlError, check_estimates, check_joint_gains};
use crate::{Controller, Measurement, Reference, RobotModel};

/// PD + gravity compensation on a model `M` with fixed base parameters `β̂`.
#[derive(Debug, Clone)]
pub struct PdGravity<M: RobotModel<N, B>, const N: usize, const B: usize> {
    model: M,
    estimates: [f64; B],
    kp: [f64; N],
    kd: [f64; N],
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> PdGravity<M, N, B> {
    /// The controller with per-joint gains `kp` (N·m/rad or N/m, positive) and `kd` (N·m·s/rad or N·s/m,
    /// non-negative), compensating the rest torque of the base parameters `estimates`.
    pub fn new(model: M, estimates: [f64; B], kp: [f64; N], kd: [f64; N]) -> Result<Self, ControlError> {
        let joints = model.joint_names();
        check_joint_gains("kp", &kp, &joints, true)?;
        check_joint_gains("kd", &kd, &joints, false)?;
        check_estimates(&estimates, &model.base_parameter_names())?;
        Ok(PdGravity { model, estimates, kp, kd })
    }

    /// The compensated torque at rest in position `q`: gravity plus constant offsets.
    pub fn rest_torque(&self, q: &[f64; N]) -> [f64; N] {
        let zero = [0.0; N];
        self.model.inverse_dynamics(q, &zero, &zero, &self.estimates)
    }
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Controller<N> for PdGravity<M, N, B> {
    fn step(&mut self, _t: f64, _dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N] {
        let rest = self.rest_torque(&measured.q);
        std::array::from_fn(|j| {
            rest[j] + self.kp[j] * (reference.q[j] - measured.q[j]) + self.kd[j] * (reference.qd[j] - measured.qd[j])
        })
    }
}
