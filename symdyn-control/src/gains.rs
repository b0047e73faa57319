//! The gains of the Slotine–Li controller, apart from the controller so that the tuning strategy, which changes them
//! during a run, and the controller both depend on this small type and not on each other.

/// The gains of the Slotine–Li controller, all diagonal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotineLiGains<const N: usize, const B: usize> {
    /// `Λ` per joint (1/s): the sliding surface `s = ė + Λ e`.
    pub lambda: [f64; N],
    /// `K_P` per joint (N·m/rad or N/m): on `q_r − q = e + Λ ∫ e`; 0 allowed (no integral action).
    pub kp: [f64; N],
    /// `K_D` per joint (N·m·s/rad or N·s/m): on `s`.
    pub kd: [f64; N],
    /// The adaptation rates `Γ⁻¹` per base parameter — the inverse of the Lyapunov weight `Γ`:
    /// `dα̂_i/dt = gamma_inverse[i] · (Yᵀ s)_i`.
    pub gamma_inverse: [f64; B],
}
