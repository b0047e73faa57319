//! The composite adaptation of the Slotine–Li controller (beyond the paper): the torque prediction error of an
//! exactly filtered regressor, fed back through the fixed rates `Γ⁻¹` (normalised gradient) or through a
//! least-squares gain matrix with bounded-gain forgetting.
//!
//! # The filtered regressor
//!
//! The measured acceleration is not available, so the model `τ = H q̈ + C q̇ + D + F(q̇)` is written without it:
//! with `H q̈ = d/dt(H q̇) − Ḣ q̇`,
//!
//! ```text
//! τ = d/dt(W₁ α) + W₂ α,    W₁ α = H(q) q̇,    W₂ α = C(q, q̇) q̇ + D(q) + F(q̇) − Ḣ(q, q̇) q̇
//! W₁ = Y(q, 0, 0, q̇) − Y(q, 0, 0, 0),    W₂ = Y(q, q̇, q̇, 0) − ∂/∂ε [Y(q + ε q̇, 0, 0, q̇) − Y(q + ε q̇, 0, 0, 0)]
//! ```
//!
//! (the derivative along `q̇` by a central difference with `ε` = [`HDOT_STEP`]). Through the low-pass
//! `L(s) = 1/(1 + T s)` the derivative becomes `s L(s) x = (x − L x)/T`, so with every filter started consistently
//! (`L W₁` at `W₁(0)`, the others at 0)
//!
//! ```text
//! τ_f = W_f α,    τ_f = L τ,    W_f = (W₁ − L W₁)/T + L W₂
//! ```
//!
//! holds exactly in continuous time, for any `T` and any motion: no acceleration, no approximation of a filtered
//! nonlinear function by the function of filtered arguments. At the sampling instants `τ` is the controller's own
//! held output (the zero-order hold makes its filter exact) or, with [`super::SlotineLi::with_prediction_drives`],
//! the torque the drives deliver for it (the D/A code through the current loop's lag, [`super::drive_model`]), and `W₁`, `W₂` are sampled and filtered as
//! piecewise-linear signals (first-order hold, an error of order `dt²` times their curvature).
//!
//! # Sticking joints
//!
//! The model's Coulomb friction `F_C sign(q̇)` is the plant's only while the joint slides: a joint at rest, or
//! reversing, holds whatever friction torque balances the others, anywhere in `[−F_C, F_C]`, and its prediction row
//! is wrong by up to `F_C` then — a bias, not noise, since it comes with every stop. With
//! [`CompositeAdaptation::coulomb_deadband`] the row of a joint with a Coulomb parameter is left out while its
//! measured `|q̇|` is below the deadband and for `5 T` after (until the filtered signals have forgotten the
//! sticking, to `e⁻⁵`); the other joints' rows are unaffected.
//!
//! # The gains
//!
//! With the prediction error `ε = τ_f − W_f α̂`:
//!
//! - [`CompositeGain::Gradient`]: `Δα̂ = dt · Γ⁻¹ (Yᵀ s + κ W_fᵀ ε / (1 + dt κ Σ_ji γ⁻¹_i W_f,ji²))` — the
//!   normalisation keeps the discrete step from overshooting whatever `κ` is.
//! - [`CompositeGain::LeastSquares`] — Slotine and Li's composite law with a time-varying gain `P`:
//!
//!   ```text
//!   dα̂/dt = P (Yᵀ s + Wᵀ R ε),    dP/dt = λ(t) P − P Wᵀ R W P,    P(0) = Γ⁻¹,    R = diag(κ / K_D,j)
//!   λ(t) = λ₀ (1 − ‖P‖/k₀),   ‖P‖ = max_i P_ii / γ⁻¹_i
//!   ```
//!
//!   `R` weighs joint `j`'s prediction error as the loop weighs its tracking error (a torque error `δτ_j` shows
//!   as `s_j ≈ δτ_j / K_D,j`), so that with the balanced rates of [`super::balanced_gamma_inverse`] at rate `r`
//!   the gain starts shrinking after about `1/(κ r)` seconds. Then `P` falls like the inverse of the information
//!   gathered: the estimates become the least-squares fit of all the prediction errors so far, whatever the
//!   excitation of each parameter, instead of a gradient descent whose rate in a poorly excited direction is the
//!   square of its excitation. Bounded-gain forgetting (`λ₀`, 1/s) discounts old data with a memory of about
//!   `1/λ₀` while `P` is well below its bound `k₀` (relative to `Γ⁻¹`), and stops as `P` approaches it, so that an
//!   unexcited direction cannot blow the gain up. Discretely the prediction term is the recursive least-squares
//!   update, one joint row at a time (Sherman–Morrison with the a-posteriori gain, stable for any step), and the
//!   tracking term `dt · P Yᵀ s` is explicit as in the plain law.
//!
//!   Only the parameters adapting at an instant (strategy mask and phase) take part: their block of `P` is
//!   updated, the others' rows stay. When a parameter stops adapting, its correlations with the others are
//!   cleared (the block structure keeps `P` positive definite). A strategy change of `γ⁻¹_i` by a factor `f_i`
//!   scales `P` as `P_ik · √(f_i f_k)`, so "lowering the rate" of a group lowers its gain.

use crate::RobotModel;
use crate::slotine_li::SlotineLiGains;
use crate::slotine_li::drive_model::PredictionDrive;

/// The central-difference step `ε` (s) of `Ḣ q̇` along the measured velocity: a displacement of `ε |q̇|`, 3·10⁻⁴
/// rad at 3 rad/s; the truncation error is of order `ε² |q̇|³` relative, the rounding error `10⁻¹⁶/ε`.
pub const HDOT_STEP: f64 = 1e-4;

/// How the composite prediction error reaches the estimates (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CompositeGain {
    /// The fixed rates `Γ⁻¹` with a normalised gradient step on the prediction error.
    Gradient,
    /// A least-squares gain matrix `P(t)` for both terms, with bounded-gain forgetting.
    LeastSquares(LeastSquaresGain),
}

/// The settings of the least-squares gain (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastSquaresGain {
    /// `λ₀` (1/s): the forgetting rate while the gain is far below its bound; 0 for none (the gain then falls for
    /// ever, and the estimates are the least-squares fit of the whole run).
    pub forgetting_rate: f64,
    /// `k₀`: the bound on `‖P‖ = max_i P_ii / γ⁻¹_i` at which forgetting stops (1: never above the initial gain).
    pub gain_bound: f64,
}

/// The settings of the composite adaptation (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompositeAdaptation {
    /// Time constant `T` (s) of the common low-pass filter.
    pub filter_time_constant: f64,
    /// Weight `κ` of the prediction error relative to the tracking error: in 1/(N·m·s) in the SI units of `Yᵀ s`
    /// for [`CompositeGain::Gradient`], dimensionless for [`CompositeGain::LeastSquares`] (`R = κ / K_D`).
    pub weight: f64,
    /// Time (s) after the first step before the prediction term is used.
    pub start_after: f64,
    /// How the prediction error reaches the estimates.
    pub gain: CompositeGain,
    /// Coulomb deadband (rad/s or m/s; 0: none): the prediction row of a joint with a Coulomb parameter `FCj` is
    /// left out while `|q̇_j|` is below this and for `5 T` after (see the module docs, "Sticking joints").
    pub coulomb_deadband: f64,
}

impl CompositeAdaptation {
    /// The gradient form with filter time constant `t` (s) and weight `weight`, starting after `5 t`.
    pub fn new(filter_time_constant: f64, weight: f64) -> CompositeAdaptation {
        CompositeAdaptation {
            filter_time_constant,
            weight,
            start_after: 5.0 * filter_time_constant,
            gain: CompositeGain::Gradient,
            coulomb_deadband: 0.0,
        }
    }

    /// The least-squares form with filter time constant `t` (s), weight `κ`, forgetting rate `λ₀` (1/s) and gain
    /// bound 1 (`P` never above `Γ⁻¹`), starting after `5 t`.
    pub fn least_squares(filter_time_constant: f64, weight: f64, forgetting_rate: f64) -> CompositeAdaptation {
        CompositeAdaptation {
            gain: CompositeGain::LeastSquares(LeastSquaresGain { forgetting_rate, gain_bound: 1.0 }),
            ..CompositeAdaptation::new(filter_time_constant, weight)
        }
    }

    /// The settings that are out of range, as `(setting, value, requirement)`, the first one found.
    pub(crate) fn first_bad_setting(&self) -> Option<(&'static str, f64, &'static str)> {
        let mut checks = vec![
            ("filter_time_constant", self.filter_time_constant, self.filter_time_constant > 0.0, "positive and finite"),
            ("weight", self.weight, self.weight >= 0.0, "non-negative and finite"),
            ("start_after", self.start_after, self.start_after >= 0.0, "non-negative and finite"),
        ];
        if let CompositeGain::LeastSquares(ls) = self.gain {
            checks.push(("forgetting_rate", ls.forgetting_rate, ls.forgetting_rate >= 0.0, "non-negative and finite"));
            checks.push(("gain_bound", ls.gain_bound, ls.gain_bound > 0.0, "positive and finite"));
        }
        checks.push((
            "coulomb_deadband",
            self.coulomb_deadband,
            self.coulomb_deadband >= 0.0,
            "non-negative and finite",
        ));
        checks.into_iter().find(|(_, value, ok, _)| !(*ok && value.is_finite())).map(|(s, v, _, r)| (s, v, r))
    }
}

/// The least-squares gain's state.
#[derive(Debug, Clone, PartialEq)]
struct LeastSquaresState<const B: usize> {
    /// `P`, symmetric positive definite.
    p: [[f64; B]; B],
    /// The `γ⁻¹` that `P` was last scaled to.
    gamma_seen: [f64; B],
    /// The parameters that adapted at the last instant.
    active_seen: [bool; B],
}

/// What the least-squares update did at the last sampling instant, in the order it did it (for diagnostics that
/// follow the fit along a run, e.g. its information matrix and the bias of its residuals): the rates `Γ⁻¹` it
/// scaled `P` to, then the tracking increment `dt · P · tracking`, then one recursive least-squares row per used
/// joint `j` with weight `weight[j] = dt κ / K_D,j` on `τ_f,j = W_f,j α`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictionStep<const N: usize, const B: usize> {
    /// The sampling period `dt` of the instant (s).
    pub dt: f64,
    /// The rates `Γ⁻¹` in force (the strategy may change them; `P` is rescaled when it does).
    pub gamma_inverse: [f64; B],
    /// The parameters that adapted (strategy mask and phase).
    pub active: [bool; B],
    /// The tracking term `Yᵀ s` (before the mask).
    pub tracking: [f64; B],
    /// The filtered regressor rows `W_f`.
    pub rows: [[f64; B]; N],
    /// The filtered torque `τ_f`.
    pub tau_f: [f64; N],
    /// Per joint: the least-squares weight `dt κ / K_D,j` of its row, 0 where the row was not used (before the
    /// prediction starts, in the Coulomb deadband, or a row that carries no information on the adapting block).
    pub weight: [f64; N],
}

/// The filters and the gain state of the composite adaptation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CompositeState<const N: usize, const B: usize> {
    settings: CompositeAdaptation,
    /// The filters have been started (at the first step).
    started: bool,
    /// Time since the start (s).
    elapsed: f64,
    /// `W₁`, `W₂` at the previous instant (for the first-order hold).
    w1_previous: [[f64; B]; N],
    w2_previous: [[f64; B]; N],
    /// `L W₁`, `L W₂`, `L τ`.
    w1_f: [[f64; B]; N],
    w2_f: [[f64; B]; N],
    tau_f: [f64; N],
    /// Per joint: whether it has a Coulomb parameter, and the time since its velocity was last in the deadband.
    coulomb: [bool; N],
    moving_for: [f64; N],
    least_squares: Option<LeastSquaresState<B>>,
    /// The least-squares update of the last instant, kept only when `recording` (`None` before the first and for
    /// the gradient form).
    last_step: Option<PredictionStep<N, B>>,
    /// Keep `last_step` (a copy of the rows at every instant, for diagnostics; off in a plain controller).
    recording: bool,
    /// The drives as the controller knows them: the torque of the prediction is the D/A code's, through the
    /// current loop's lag ([`super::drive_model`]); `None`: the command itself.
    drives: Option<[PredictionDrive; N]>,
    /// The delivered torque of the drive model.
    delivered: [f64; N],
    /// The drive model's set point is the measured current where there is one, not the D/A code.
    measured_current: bool,
}

impl<const N: usize, const B: usize> CompositeState<N, B> {
    /// The state before the first step; `gamma_inverse` is the initial `P` of the least-squares gain.
    pub(crate) fn new(settings: CompositeAdaptation, gamma_inverse: &[f64; B], names: &[&str; B]) -> Self {
        let least_squares = match settings.gain {
            CompositeGain::Gradient => None,
            CompositeGain::LeastSquares(_) => {
                let mut p = [[0.0; B]; B];
                for i in 0..B {
                    p[i][i] = gamma_inverse[i];
                }
                Some(LeastSquaresState { p, gamma_seen: *gamma_inverse, active_seen: [true; B] })
            }
        };
        CompositeState {
            settings,
            started: false,
            elapsed: 0.0,
            w1_previous: [[0.0; B]; N],
            w2_previous: [[0.0; B]; N],
            w1_f: [[0.0; B]; N],
            w2_f: [[0.0; B]; N],
            tau_f: [0.0; N],
            coulomb: std::array::from_fn(|j| names.iter().any(|n| *n == format!("FC{}", j + 1))),
            moving_for: [0.0; N],
            least_squares,
            last_step: None,
            recording: false,
            drives: None,
            delivered: [0.0; N],
            measured_current: false,
        }
    }

    /// Whether a drive model is set.
    pub(crate) fn has_drives(&self) -> bool {
        self.drives.is_some()
    }

    /// The drive model's set point from the measured currents (see [`super::SlotineLi::with_current_feedback`]).
    pub(crate) fn use_measured_current(&mut self) {
        self.measured_current = true;
    }

    /// Predicts with the torque that `drives` deliver for the commands (see [`super::drive_model`]).
    pub(crate) fn set_drives(&mut self, drives: [PredictionDrive; N]) {
        self.drives = Some(drives);
    }

    /// Keeps the record of every instant's least-squares update (see [`super::SlotineLi::with_prediction_record`]).
    pub(crate) fn record_steps(&mut self) {
        self.recording = true;
    }

    /// The least-squares gain `P` (row-major), `None` for the gradient form.
    pub(crate) fn gain_matrix(&self) -> Option<&[[f64; B]; B]> {
        self.least_squares.as_ref().map(|ls| &ls.p)
    }

    /// The least-squares update of the last instant, `None` before the first, for the gradient form and unless
    /// recording.
    pub(crate) fn last_step(&self) -> Option<&PredictionStep<N, B>> {
        self.last_step.as_ref()
    }

    /// One sampling instant: filters the regressor at `sample`, then updates `estimates` of the `active` parameters
    /// by the tracking term `tracking = Yᵀ s` and the prediction term; without a sample (a delayed estimate not yet
    /// available) by the tracking term only.
    #[allow(clippy::too_many_arguments)] // the controller's pieces, passed apart to keep borrows simple
    pub(crate) fn update<M: RobotModel<N, B>>(
        &mut self,
        model: &M,
        gains: &SlotineLiGains<N, B>,
        dt: f64,
        sample: Option<&PredictionSample<N>>,
        estimates: &mut [f64; B],
        tracking: &[f64; B],
        active: &[bool; B],
    ) {
        let Some(sample) = sample else {
            self.adapt(gains, dt, &[[0.0; B]; N], [0.0; N], &[false; N], false, estimates, tracking, active);
            return;
        };
        let (w1, w2) = regressor_parts(model, &sample.q, &sample.qd);
        let t_f = self.settings.filter_time_constant;
        let predicting = if !self.started {
            self.started = true;
            self.elapsed = 0.0;
            self.w1_f = w1;
            self.w2_f = [[0.0; B]; N];
            self.tau_f = [0.0; N];
            self.delivered = [0.0; N];
            false
        } else {
            // First-order low-pass over one period: zero-order hold for the held torque, first-order hold for
            // the sampled regressor parts (see the module docs).
            let a = (-dt / t_f).exp();
            let ramp = 1.0 - t_f * (1.0 - a) / dt;
            for j in 0..N {
                for i in 0..B {
                    let (p1, p2) = (self.w1_previous[j][i], self.w2_previous[j][i]);
                    self.w1_f[j][i] = a * self.w1_f[j][i] + (1.0 - a) * p1 + ramp * (w1[j][i] - p1);
                    self.w2_f[j][i] = a * self.w2_f[j][i] + (1.0 - a) * p2 + ramp * (w2[j][i] - p2);
                }
                match &self.drives {
                    None => self.tau_f[j] = a * self.tau_f[j] + (1.0 - a) * sample.held[j],
                    Some(d) => {
                        let held = match sample.current.filter(|_| self.measured_current) {
                            Some(i) => d[j].torque_per_ampere * i[j],
                            None => d[j].set_point_torque(sample.held[j]),
                        };
                        d[j].advance(dt, t_f, held, &mut self.delivered[j], &mut self.tau_f[j]);
                    }
                }
            }
            self.elapsed += dt;
            self.elapsed >= self.settings.start_after && self.settings.weight > 0.0
        };
        self.w1_previous = w1;
        self.w2_previous = w2;
        // Rows of joints that stick (or just did) do not obey the model's `F_C sign(q̇)`.
        let mut use_row = [true; N];
        if self.settings.coulomb_deadband > 0.0 {
            for j in 0..N {
                if self.coulomb[j] {
                    if sample.qd[j].abs() < self.settings.coulomb_deadband {
                        self.moving_for[j] = 0.0;
                    } else {
                        self.moving_for[j] += dt;
                    }
                    use_row[j] = self.moving_for[j] >= 5.0 * t_f;
                }
            }
        }
        let w: [[f64; B]; N] =
            std::array::from_fn(|j| std::array::from_fn(|i| (w1[j][i] - self.w1_f[j][i]) / t_f + self.w2_f[j][i]));
        let tau_f = self.tau_f;
        self.adapt(gains, dt, &w, tau_f, &use_row, predicting, estimates, tracking, active);
    }

    /// The update of one instant from the filtered rows `w` and torques `tau_f` (rows `used`; `predicting`: the
    /// prediction term is on), through the gain in force, and its record (`last_step`, when recording). An
    /// instant without a prediction sample passes no rows: the tracking term alone.
    #[allow(clippy::too_many_arguments)] // one instant of the law: every input is a different signal
    fn adapt(
        &mut self,
        gains: &SlotineLiGains<N, B>,
        dt: f64,
        w: &[[f64; B]; N],
        tau_f: [f64; N],
        use_row: &[bool; N],
        predicting: bool,
        estimates: &mut [f64; B],
        tracking: &[f64; B],
        active: &[bool; B],
    ) {
        match self.least_squares.as_mut() {
            None => {
                let mut gradient = *tracking;
                if predicting {
                    let kappa = self.settings.weight;
                    let mut norm = 0.0;
                    for row in w.iter().zip(use_row).filter(|(_, u)| **u).map(|(r, _)| r) {
                        for (wji, g) in row.iter().zip(&gains.gamma_inverse) {
                            norm += g * wji * wji;
                        }
                    }
                    let scale = kappa / (1.0 + dt * kappa * norm);
                    for (j, row) in w.iter().enumerate() {
                        if !use_row[j] {
                            continue;
                        }
                        let predicted: f64 = row.iter().zip(estimates.iter()).map(|(a, b)| a * b).sum();
                        let error = scale * (tau_f[j] - predicted);
                        for (g, wji) in gradient.iter_mut().zip(row) {
                            *g += wji * error;
                        }
                    }
                }
                for i in 0..B {
                    if active[i] {
                        estimates[i] += dt * gains.gamma_inverse[i] * gradient[i];
                    }
                }
            }
            Some(ls) => {
                let CompositeGain::LeastSquares(settings) = self.settings.gain else {
                    unreachable!("a least-squares state belongs to the least-squares gain")
                };
                let rows = Rows { w, tau_f: &tau_f, used: use_row };
                let weight =
                    ls.step(&settings, gains, dt, self.settings.weight, &rows, predicting, estimates, tracking, active);
                if self.recording {
                    self.last_step = Some(PredictionStep {
                        dt,
                        gamma_inverse: gains.gamma_inverse,
                        active: *active,
                        tracking: *tracking,
                        rows: *w,
                        tau_f,
                        weight,
                    });
                }
            }
        }
    }
}

/// The instant at which the prediction rows are formed: the measured state now, or a delayed zero-phase estimate
/// of it ([`crate::estimation`]), and the torque held over the sampling interval that ended then.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PredictionSample<const N: usize> {
    /// Positions.
    pub(crate) q: [f64; N],
    /// Velocities.
    pub(crate) qd: [f64; N],
    /// The torque held over the interval before the instant.
    pub(crate) held: [f64; N],
    /// The motor currents measured at the instant, where the drives report them.
    pub(crate) current: Option<[f64; N]>,
}

/// The filtered prediction rows of one instant.
struct Rows<'a, const N: usize, const B: usize> {
    w: &'a [[f64; B]; N],
    tau_f: &'a [f64; N],
    used: &'a [bool; N],
}

impl<const B: usize> LeastSquaresState<B> {
    #[allow(clippy::too_many_arguments)] // one instant of the law: every input is a different signal
    fn step<const N: usize>(
        &mut self,
        settings: &LeastSquaresGain,
        gains: &SlotineLiGains<N, B>,
        dt: f64,
        kappa: f64,
        rows: &Rows<'_, N, B>,
        predicting: bool,
        estimates: &mut [f64; B],
        tracking: &[f64; B],
        active: &[bool; B],
    ) -> [f64; N] {
        let mut weights = [0.0; N];
        // Rates changed by the strategy: rescale P (congruence keeps it positive definite).
        if self.gamma_seen != gains.gamma_inverse {
            let f: [f64; B] = std::array::from_fn(|i| (gains.gamma_inverse[i] / self.gamma_seen[i]).sqrt());
            for i in 0..B {
                for k in 0..B {
                    self.p[i][k] *= f[i] * f[k];
                }
            }
            self.gamma_seen = gains.gamma_inverse;
        }
        // Parameters that stopped adapting lose their correlations with the rest.
        for i in 0..B {
            if self.active_seen[i] && !active[i] {
                for k in 0..B {
                    if k != i {
                        self.p[i][k] = 0.0;
                        self.p[k][i] = 0.0;
                    }
                }
            }
        }
        self.active_seen = *active;
        // Masks instead of index lists: the loops stay contiguous. The cross terms between adapting and frozen
        // parameters are zero (cleared above, and never created since only the adapting block is updated), so the
        // full products below touch the adapting block only.
        let mask: [f64; B] = std::array::from_fn(|i| if active[i] { 1.0 } else { 0.0 });
        // Tracking term through P.
        let masked: [f64; B] = std::array::from_fn(|k| mask[k] * tracking[k]);
        for i in 0..B {
            let row = &self.p[i];
            let increment: f64 = row.iter().zip(&masked).map(|(p, t)| p * t).sum();
            estimates[i] += mask[i] * dt * increment;
        }
        if !predicting {
            return weights;
        }
        // Recursive least squares, one joint row at a time.
        let mut v = [0.0; B];
        for j in (0..N).filter(|&j| rows.used[j]) {
            let r = dt * kappa / gains.kd[j].max(f64::MIN_POSITIVE);
            let w: [f64; B] = std::array::from_fn(|k| mask[k] * rows.w[j][k]);
            let mut quadratic = 0.0;
            for i in 0..B {
                v[i] = mask[i] * self.p[i].iter().zip(&w).map(|(p, w)| p * w).sum::<f64>();
                quadratic += w[i] * v[i];
            }
            if quadratic.is_nan() || quadratic <= 0.0 {
                continue;
            }
            let predicted: f64 = rows.w[j].iter().zip(estimates.iter()).map(|(a, b)| a * b).sum();
            weights[j] = r;
            let gain = r / (1.0 + r * quadratic);
            let error = rows.tau_f[j] - predicted;
            for i in 0..B {
                estimates[i] += gain * v[i] * error;
                let gv = gain * v[i];
                if gv != 0.0 {
                    for (p, vk) in self.p[i].iter_mut().zip(&v) {
                        *p -= gv * vk;
                    }
                }
            }
        }
        // Bounded-gain forgetting of the adapting block.
        if settings.forgetting_rate > 0.0 {
            let norm = (0..B).filter(|&i| active[i]).map(|i| self.p[i][i] / gains.gamma_inverse[i]).fold(0.0, f64::max);
            let mu = 1.0 - dt * settings.forgetting_rate * (1.0 - norm / settings.gain_bound).max(0.0);
            if mu < 1.0 && mu > 0.0 {
                for i in (0..B).filter(|&i| active[i]) {
                    for (p, m) in self.p[i].iter_mut().zip(&mask) {
                        if *m != 0.0 {
                            *p /= mu;
                        }
                    }
                }
            }
        }
        weights
    }
}

/// `W₁(q, q̇)` and `W₂(q, q̇)` of the module docs.
fn regressor_parts<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
) -> ([[f64; B]; N], [[f64; B]; N]) {
    let zero = [0.0; N];
    let momentum = |q: &[f64; N]| {
        let mut y = model.slotine_li_regressor(q, &zero, &zero, qd);
        let rest = model.slotine_li_regressor(q, &zero, &zero, &zero);
        for j in 0..N {
            for i in 0..B {
                y[j][i] -= rest[j][i];
            }
        }
        y
    };
    let w1 = momentum(q);
    let plus = momentum(&std::array::from_fn(|j| q[j] + HDOT_STEP * qd[j]));
    let minus = momentum(&std::array::from_fn(|j| q[j] - HDOT_STEP * qd[j]));
    let mut w2 = model.slotine_li_regressor(q, qd, qd, &zero);
    for j in 0..N {
        for i in 0..B {
            w2[j][i] -= (plus[j][i] - minus[j][i]) / (2.0 * HDOT_STEP);
        }
    }
    (w1, w2)
}
