//! `RobotDerivatives`: the partial derivatives of a model's inverse and forward dynamics, for linearization,
//! trajectory optimization and model-predictive control.

use crate::RobotModel;

/// An `N × N` matrix of partial derivatives, row-major: `m[i][j] = ∂y_i/∂x_j`.
pub type DerivativeMatrix<const N: usize> = [[f64; N]; N];

/// The analytic partial derivatives of a [`RobotModel`]'s inverse and forward dynamics (drive terms included).
///
/// Entry `[i][j]` of every matrix is `∂y_i/∂x_j`. The Coulomb term `Fc sign(q̇)` is differentiated as the exact
/// sign: it contributes nothing to `∂τ/∂q̇` or `∂q̈/∂q̇`, and at `q̇_j = 0`, where the torque jumps and no derivative
/// exists, the value returned is the same expression without the jump.
pub trait RobotDerivatives<const N: usize, const B: usize>: RobotModel<N, B> {
    /// `(∂τ/∂q, ∂τ/∂q̇)` of the inverse dynamics at `(q, q̇, q̈)`; `∂τ/∂q̈` is [`RobotModel::mass_matrix`].
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
        beta: &[f64; B],
    ) -> (DerivativeMatrix<N>, DerivativeMatrix<N>);
    /// `(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ)` of the forward dynamics `q̈ = FD(q, q̇, τ)`: `∂q̈/∂x = −H⁻¹ ∂τ/∂x` at that `q̈`, and
    /// `∂q̈/∂τ = H⁻¹`.
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
        beta: &[f64; B],
    ) -> (DerivativeMatrix<N>, DerivativeMatrix<N>, DerivativeMatrix<N>);
}
