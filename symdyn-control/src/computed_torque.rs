//! Computed torque with fixed parameter estimates: `τ = Ĥ(q) (q̈_d + K_D ė + K_P e) + Ĉ(q, q̇) q̇ + D̂(q) + friction`,
//! the model's inverse dynamics at the commanded acceleration, so that with exact parameters every joint's error obeys
//! `ë + K_D ė + K_P e = 0`.

use crate::error::{ControlError, check_estimates, check_joint_gains};
use crate::{Controller, Measurement, Reference, RobotModel};

/// The computed-torque controller on a model `M` with fixed base parameters `β̂`.
#[derive(Debug, Clone)]
pub struct ComputedTorque<M: RobotModel<N, B>, const N: usize, const B: usize> {
    model: M,
    estimates: [f64; B],
    kp: [f64; N],
    kd: [f64; N],
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> ComputedTorque<M, N, B> {
    /// The controller with per-joint gains `kp` (1/s²) and `kd` (1/s) of the error dynamics
    /// `ë + K_D ė + K_P e = 0`, on the base parameters `estimates`. `kp` must be positive, `kd` non-negative.
    pub fn new(model: M, estimates: [f64; B], kp: [f64; N], kd: [f64; N]) -> Result<Self, ControlError> {
        let joints = model.joint_names();
        check_joint_gains("kp", &kp, &joints, true)?;
        check_joint_gains("kd", &kd, &joints, false)?;
        check_estimates(&estimates, &model.base_parameter_names())?;
        Ok(ComputedTorque { model, estimates, kp, kd })
    }

    /// The controller whose error dynamics have natural frequency `omega` (rad/s) and damping `zeta` on every joint:
    /// `K_P = ω²`, `K_D = 2 ζ ω`.
    pub fn with_bandwidth(model: M, estimates: [f64; B], omega: f64, zeta: f64) -> Result<Self, ControlError> {
        ComputedTorque::new(model, estimates, [omega * omega; N], [2.0 * zeta * omega; N])
    }

    /// The fixed parameter estimates.
    pub fn parameter_estimates(&self) -> &[f64; B] {
        &self.estimates
    }
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Controller<N> for ComputedTorque<M, N, B> {
    fn step(&mut self, _t: f64, _dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N] {
        let v: [f64; N] = std::array::from_fn(|j| {
            reference.qdd[j]
                + self.kd[j] * (reference.qd[j] - measured.qd[j])
                + self.kp[j] * (reference.q[j] - measured.q[j])
        });
        self.model.inverse_dynamics(&measured.q, &measured.qd, &v, &self.estimates)
    }
}
