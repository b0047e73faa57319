//! The Slotine–Li self-tuning adaptive controller (the paper's eqs. 13–16), with its tuning strategy, optional
//! parameter bounds and an optional composite adaptation (tracking plus torque-prediction error).
//!
//! With the tracking error `e = q_d − q` and its integral `z = ∫ e dt`:
//!
//! ```text
//! q̇_r = q̇_d + Λ e,   q̈_r = q̈_d + Λ (q̇_d − q̇),   q_r = q_d + Λ z,   s = q̇_r − q̇
//! τ = Y(q, q̇, q̇_r, q̈_r) α̂ + K_P (q_r − q) + K_D s        (Y α̂ = Ĥ q̈_r + Ĉ q̇_r + D̂ + friction(q̇_r))
//! dα̂/dt = Γ⁻¹ Yᵀ s                                          (Γ diagonal, one entry per base parameter)
//! V = ½ sᵀ H s + ½ (q_r − q)ᵀ K_P (q_r − q) + ½ (α̂ − α)ᵀ Γ (α̂ − α),   V̇ = −sᵀ (K_D + F_v) s ≤ 0
//! ```
//!
//! (with viscous friction `F_v` in the plant the decrease is faster than `−sᵀK_D s`; Coulomb friction, monotone in
//! the velocity, only adds to it.) The gains hold `Γ⁻¹` — the adaptation rates — in
//! [`SlotineLiGains::gamma_inverse`], never `Γ` itself; [`lyapunov`] weighs the parameter error by `Γ = 1/γ⁻¹`.
//!
//! At the sampling instants ([`Controller::step`]) the update is explicit: the torque uses the current `α̂`, then
//! `α̂ += dt · Γ⁻¹ Yᵀ s` for the parameters whose strategy mask contains the reference's phase, and `z += dt · e`.
//! [`SlotineLi::continuous_time`] gives the same law as derivatives, for integrating plant and controller together.
//!
//! # Composite adaptation (beyond the paper)
//!
//! The tracking-error update loses excitation as the error shrinks. [`SlotineLi::with_composite`] adds the torque
//! prediction error of an exactly filtered regressor (no measured acceleration needed), through the fixed rates
//! `Γ⁻¹` or through a least-squares gain with bounded-gain forgetting: see [`composite`]. The prediction term
//! starts after [`CompositeAdaptation::start_after`] and is masked by the strategy like the tracking term. It is a
//! discrete-time feature: [`SlotineLi::continuous_time`] gives the paper's law only.
//!
//! # Encoder only (beyond the paper)
//!
//! A real drive gives the encoder count at each sampling instant and nothing else. With
//! [`SlotineLi::with_encoder_estimation`] the controller ignores the measurement's velocity and estimates it from
//! the positions ([`crate::estimation`]) in two ways, one for each use: the law (torque, tracking update, hold
//! lead) runs on a causal estimate, put back at the instant with the reference's acceleration times the estimate's
//! lag ([`EncoderEstimator::velocity_lag`]); the composite prediction forms its rows `h` samples in the
//! past from a centred, zero-phase fit, with the torque that was held then (the controller keeps its last `h + 1`
//! outputs). At the first instant, with one position, the velocity is taken to be the reference's: the loop
//! starts on its reference. Filter lag in a velocity used by the prediction would read as inertia — a velocity late by `δ` makes
//! `H q̇` look like `H (q̇ − δ q̈)`, an error proportional to the acceleration — while a delay of the whole
//! prediction, rows and torque alike, changes nothing but when the estimates learn.
//!
//! Where the drives report their motor currents ([`Measurement::current`]), [`SlotineLi::with_current_feedback`]
//! makes the prediction's drive model start from the measured current instead of the D/A code it sent (the current
//! of the instant delayed with the rows).
//!
//! # Hold lead (beyond the paper)
//!
//! The torque computed at `t_k` is held until `t_{k+1}`: on average it acts half a period late, and the loop
//! answers with a tracking error that the plain update takes for a parameter error. [`SlotineLi::with_hold_lead`]
//! evaluates the law — torque and tracking update — at the state predicted a fraction of the period ahead (0.5: the
//! middle of the hold): the reference by its derivatives, the measured motion with the reference's acceleration
//! (`e + h ė`, `ė`). The integral `z` still grows with the error at the instant. On the SCARA at 5 ms (its
//! convergence motion, ideal actuators) with exact estimates held fixed, the largest tracking error falls from
//! 1.2·10⁻⁴ to 2.4·10⁻⁵ rad; adapting from exact estimates for 30 s, the plain law drifts IA3 by +1.9 kg (of 123)
//! at the instant and by +0.005 kg with the lead.
//!
//! # Coulomb friction (beyond the paper)
//!
//! The model's Coulomb term `F_C sign(q̇_r)` switches the whole friction torque at every sign change of `q̇_r`. At
//! standstill or at slow speed `q̇_r = q̇_d + Λe` changes sign with the encoder's quantization and the loop's own
//! motion, and an over-estimated `F_C` (5× the true one at the start of the convergence test) makes the loop
//! chatter with torque steps of `±F̂_C` every sample, saturating the amplifiers. [`SlotineLi::with_coulomb_smoothing`]
//! replaces `sign(q̇_r)` by `tanh(q̇_r / v)` in the law (torque and tracking update) — the usual friction
//! compensation with a small transition band.
//!
//! # Bounds
//!
//! [`SlotineLi::with_bounds`] keeps each estimate in an interval after every update (masses non-negative, for
//! example: [`nonnegative_physical_bounds`]). With a diagonal `Γ` the clamping is the `Γ`-weighted projection on a
//! box, which never increases the parameter error when the true values lie inside it.

pub mod composite;
pub mod drive_model;

pub use composite::{CompositeAdaptation, CompositeGain, LeastSquaresGain, PredictionStep};
pub use drive_model::PredictionDrive;

pub use crate::gains::SlotineLiGains;

use crate::error::{ControlError, check_estimates, check_joint_gains};
use crate::estimation::{EncoderEstimation, EncoderEstimator};
use crate::strategy::{PhaseMask, Strategy, StrategyState};
use crate::{Controller, Measurement, Phase, Reference, RobotModel};
use composite::{CompositeState, PredictionSample};

/// The state of the controller that evolves in time: the integral of the tracking error and the estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveState<const N: usize, const B: usize> {
    /// `z = ∫ (q_d − q) dt`, so that `q_r = q_d + Λ z`.
    pub integral: [f64; N],
    /// The estimates `α̂`.
    pub estimates: [f64; B],
}

/// The continuous-time law at one state: the torque and the derivatives of the controller state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousTime<const N: usize, const B: usize> {
    /// The torque `τ`.
    pub tau: [f64; N],
    /// `dz/dt = q_d − q`.
    pub integral_rate: [f64; N],
    /// `dα̂/dt = Γ⁻¹ Yᵀ s`, masked by the strategy for the reference's phase.
    pub estimates_rate: [f64; B],
}

/// The Slotine–Li adaptive controller on a model `M` with `N` joints and `B` base parameters.
#[derive(Debug, Clone)]
pub struct SlotineLi<M: RobotModel<N, B>, const N: usize, const B: usize> {
    model: M,
    gains: SlotineLiGains<N, B>,
    initial: [f64; B],
    state: AdaptiveState<N, B>,
    lower: [f64; B],
    upper: [f64; B],
    bounded: bool,
    composite: Option<Box<CompositeState<N, B>>>,
    strategy: Strategy,
    strategy_state: StrategyState<B>,
    /// The hold lead as a fraction of the sampling period (0: the law at the instant itself).
    lead: f64,
    /// Per joint, the index of its Coulomb parameter `FCj` whose `sign(q̇_r)` the law smooths, and the velocity.
    coulomb: [Option<usize>; N],
    coulomb_velocity: f64,
    /// With encoder-only sensing, the controller's own velocity estimates (see the module docs, "Encoder only").
    encoder: Option<Box<EncoderEstimator<N>>>,
    /// The last torques output, newest first: as many as the prediction's delay needs (one without a delay).
    outputs: std::collections::VecDeque<[f64; N]>,
    /// The measured currents of the last instants, newest first, as deep as `outputs`.
    currents: std::collections::VecDeque<Option<[f64; N]>>,
}

/// Bounds that keep the physically non-negative base parameters non-negative: masses (`M…`, `MR…` followed by a
/// digit), armatures (`IA…`), viscous and Coulomb frictions (`FV…`, `FC…`); every other parameter unbounded.
pub fn nonnegative_physical_bounds<const B: usize>(names: &[&str; B]) -> ([f64; B], [f64; B]) {
    let nonnegative = |name: &str| {
        let rest = name.strip_prefix("MR").or_else(|| name.strip_prefix('M'));
        let is_mass = rest.is_some_and(|r| r.chars().next().is_some_and(|c| c.is_ascii_digit()));
        is_mass
            || ["IA", "FV", "FC"]
                .iter()
                .any(|p| name.strip_prefix(p).is_some_and(|r| r.starts_with(|c: char| c.is_ascii_digit())))
    };
    (std::array::from_fn(|i| if nonnegative(names[i]) { 0.0 } else { f64::NEG_INFINITY }), [f64::INFINITY; B])
}

/// Adaptation rates `Γ⁻¹` that give every base parameter about the same convergence rate `rate` (1/s), from the
/// regressor's size in the parameter graph: `γ⁻¹_i = rate / Σ_j (rms_ji² / K_D,j)`.
///
/// Why: a parameter error `α̃` shows as a torque error `Y α̃`, which the loop turns into `s ≈ K_D⁻¹ Y α̃`, so that
/// `dα̃_i/dt ≈ −γ⁻¹_i Σ_j Y_ji² / K_D,j · α̃_i` on the diagonal: equal rates need `γ⁻¹_i` inversely proportional to
/// `Σ_j Y_ji² / K_D,j`. Parameters of joint 3 of the SCARA (armature and friction in the thousands) and a small
/// inertia of the last link then converge together instead of over time scales apart. A parameter that acts on no
/// joint gets `rate` (it never moves anyway). The graph must be the model's (`B` entries), and `K_D` positive.
pub fn balanced_gamma_inverse<const N: usize, const B: usize>(
    influences: &crate::strategy::Influences,
    kd: &[f64; N],
    rate: f64,
) -> Result<[f64; B], ControlError> {
    if influences.parameters.len() != B || influences.joint_names.len() != N {
        return Err(ControlError::GraphSize {
            parameters: influences.parameters.len(),
            joints: influences.joint_names.len(),
            model_parameters: B,
            model_joints: N,
        });
    }
    for (j, k) in kd.iter().enumerate() {
        if !(k.is_finite() && *k > 0.0) {
            return Err(ControlError::BadJointGain {
                gain: "kd",
                joint: influences.joint_names[j].clone(),
                value: *k,
                requirement: "positive and finite",
            });
        }
    }
    if !(rate.is_finite() && rate > 0.0) {
        return Err(ControlError::BadAdaptationGain { parameter: "(all: rate)".to_string(), value: rate });
    }
    Ok(std::array::from_fn(|i| {
        let weight: f64 = influences.parameters[i].rms.iter().zip(kd).map(|(r, k)| r * r / k).sum();
        if weight > 0.0 { rate / weight } else { rate }
    }))
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> SlotineLi<M, N, B> {
    /// A controller starting from `initial_estimates`, tuning every parameter in every phase (no strategy), no
    /// bounds, no composite term. `Λ` and `Γ⁻¹` must be positive, `K_P` and `K_D` non-negative, all finite.
    ///
    /// `K_P = 0` drops the integral term `K_P Λ ∫e`, and is the better choice for identification: the integral takes
    /// up constant torque errors (gravity, friction at constant velocity) that the adaptation should explain — a
    /// constant error `ΔD` is shared between the integral and the estimate in the ratio `K_P : |Y|² γ⁻¹`.
    pub fn new(model: M, gains: SlotineLiGains<N, B>, initial_estimates: [f64; B]) -> Result<Self, ControlError> {
        let joint_names = model.joint_names();
        let names = model.base_parameter_names();
        check_joint_gains("lambda", &gains.lambda, &joint_names, true)?;
        check_joint_gains("kp", &gains.kp, &joint_names, false)?;
        check_joint_gains("kd", &gains.kd, &joint_names, false)?;
        if let Some((value, name)) = gains.gamma_inverse.iter().zip(&names).find(|(g, _)| !(g.is_finite() && **g > 0.0))
        {
            return Err(ControlError::BadAdaptationGain { parameter: name.to_string(), value: *value });
        }
        check_estimates(&initial_estimates, &names)?;
        let strategy = Strategy::tune_all(&names, &joint_names);
        let strategy_state = StrategyState::new(&strategy);
        Ok(SlotineLi {
            model,
            gains,
            initial: initial_estimates,
            state: AdaptiveState { integral: [0.0; N], estimates: initial_estimates },
            lower: [f64::NEG_INFINITY; B],
            upper: [f64::INFINITY; B],
            bounded: false,
            composite: None,
            strategy,
            strategy_state,
            lead: 0.0,
            coulomb: [None; N],
            coulomb_velocity: 0.0,
            encoder: None,
            outputs: std::collections::VecDeque::with_capacity(1),
            currents: std::collections::VecDeque::with_capacity(1),
        })
    }

    /// Uses `strategy` (validated for this model's names) from the next step on, from its first stage.
    pub fn with_strategy(mut self, strategy: Strategy) -> Result<Self, ControlError> {
        compare_names("parameter", strategy.parameter_names(), &self.model.base_parameter_names())?;
        compare_names("joint", strategy.joint_names(), &self.model.joint_names())?;
        self.strategy_state = StrategyState::new(&strategy);
        self.strategy = strategy;
        Ok(self)
    }

    /// Keeps every estimate in `[lower[i], upper[i]]` after each update (infinite bounds: no limit).
    pub fn with_bounds(mut self, lower: [f64; B], upper: [f64; B]) -> Result<Self, ControlError> {
        let names = self.model.base_parameter_names();
        for i in 0..B {
            if lower[i].is_nan() || upper[i].is_nan() || lower[i] > upper[i] {
                return Err(ControlError::BadBounds {
                    parameter: names[i].to_string(),
                    lower: lower[i],
                    upper: upper[i],
                });
            }
            let value = self.state.estimates[i];
            if value < lower[i] || value > upper[i] {
                return Err(ControlError::EstimateOutsideBounds {
                    parameter: names[i].to_string(),
                    value,
                    lower: lower[i],
                    upper: upper[i],
                });
            }
        }
        self.lower = lower;
        self.upper = upper;
        self.bounded = lower.iter().chain(&upper).any(|b| b.is_finite());
        Ok(self)
    }

    /// Adds the composite adaptation (see [`composite`]); the least-squares gain starts at the rates `Γ⁻¹` in
    /// force.
    pub fn with_composite(mut self, settings: CompositeAdaptation) -> Result<Self, ControlError> {
        if let Some((setting, value, requirement)) = settings.first_bad_setting() {
            return Err(ControlError::BadCompositeSetting { setting, value, requirement });
        }
        let names = self.model.base_parameter_names();
        self.composite = Some(Box::new(CompositeState::new(settings, &self.gains.gamma_inverse, &names)));
        Ok(self)
    }

    /// The least-squares gain `P` of the composite adaptation (row `i`, column `k`), `None` without one.
    pub fn least_squares_gain(&self) -> Option<&[[f64; B]; B]> {
        self.composite.as_ref().and_then(|c| c.gain_matrix())
    }

    /// Predicts with the torque the drives deliver rather than the command: each joint's command through its D/A
    /// converter and current limit, then the current loop's lag, as `drives` describe them (see [`drive_model`]).
    /// Needs the composite adaptation ([`SlotineLi::with_composite`]) first.
    pub fn with_prediction_drives(mut self, drives: [PredictionDrive; N]) -> Result<Self, ControlError> {
        for d in &drives {
            if let Some((setting, value, requirement)) = d.first_bad_setting() {
                return Err(ControlError::BadCompositeSetting { setting, value, requirement });
            }
        }
        self.composite_for("prediction drives", "set after the composite adaptation (with_composite)", |_| true)?
            .set_drives(drives);
        Ok(self)
    }

    /// Predicts with the drives' measured currents instead of the D/A codes sent: the torque of the interval before an
    /// instant is `torque_per_ampere` × the current measured at that instant (the current loop has settled on the
    /// interval's set point by then), through the current loop's lag as before; an instant without a current
    /// measurement falls back on the D/A code. Needs the prediction drives ([`SlotineLi::with_prediction_drives`]).
    pub fn with_current_feedback(mut self) -> Result<Self, ControlError> {
        self.composite_for(
            "current feedback",
            "set after the prediction drives (with_prediction_drives)",
            CompositeState::has_drives,
        )?
        .use_measured_current();
        Ok(self)
    }

    /// Keeps a record of every least-squares composite update for [`SlotineLi::prediction_step`] (a copy of the
    /// instant's rows, for diagnostics that follow the fit; a plain controller does without it). Needs the
    /// composite adaptation ([`SlotineLi::with_composite`]) first.
    pub fn with_prediction_record(mut self) -> Result<Self, ControlError> {
        self.composite_for("prediction record", "set after the composite adaptation (with_composite)", |_| true)?
            .record_steps();
        Ok(self)
    }

    /// The composite state, for a setting that needs it in the state `ready` tells (else the error naming
    /// `setting` and what it needs).
    fn composite_for(
        &mut self,
        setting: &'static str,
        requirement: &'static str,
        ready: impl Fn(&CompositeState<N, B>) -> bool,
    ) -> Result<&mut CompositeState<N, B>, ControlError> {
        match self.composite.as_deref_mut() {
            Some(c) if ready(c) => Ok(c),
            _ => Err(ControlError::BadCompositeSetting { setting, value: f64::NAN, requirement }),
        }
    }

    /// What the least-squares composite update did at the last step (its rows, weights and tracking term; see
    /// [`PredictionStep`]), `None` before the first step, without a least-squares composite adaptation, and unless
    /// recorded ([`SlotineLi::with_prediction_record`]).
    pub fn prediction_step(&self) -> Option<&PredictionStep<N, B>> {
        self.composite.as_ref().and_then(|c| c.last_step())
    }

    /// Evaluates the law (torque and tracking update) at `fraction` of the sampling period ahead of the instant
    /// (see the module docs, "Hold lead"); `fraction` in `[0, 1]`, 0 (the default) for the law at the instant.
    pub fn with_hold_lead(mut self, fraction: f64) -> Result<Self, ControlError> {
        if !(0.0..=1.0).contains(&fraction) {
            return Err(ControlError::BadHoldLead { value: fraction });
        }
        self.lead = fraction;
        Ok(self)
    }

    /// Smooths the Coulomb friction compensation of the law: the regressor entry `sign(q̇_r,j)` of each joint's
    /// Coulomb parameter `FCj` becomes `tanh(q̇_r,j / velocity)` (see the module docs, "Coulomb friction");
    /// `velocity` (rad/s or m/s) positive and finite. The composite prediction keeps the model's `sign(q̇)` of the
    /// measured velocity.
    pub fn with_coulomb_smoothing(mut self, velocity: f64) -> Result<Self, ControlError> {
        if !(velocity.is_finite() && velocity > 0.0) {
            return Err(ControlError::BadCoulombSmoothing { value: velocity });
        }
        let names = self.model.base_parameter_names();
        self.coulomb = std::array::from_fn(|j| names.iter().position(|n| *n == format!("FC{}", j + 1)));
        self.coulomb_velocity = velocity;
        Ok(self)
    }

    /// Estimates the velocity from the measured positions alone, ignoring the measurement's velocity (see the module
    /// docs, "Encoder only"): the law and the tracking update use the causal estimate, the composite prediction the
    /// delayed zero-phase estimate with the torque held at that time. `sample_period` is the period the controller
    /// will be stepped at.
    pub fn with_encoder_estimation(
        mut self,
        settings: EncoderEstimation,
        sample_period: f64,
    ) -> Result<Self, ControlError> {
        let estimator = EncoderEstimator::new(settings, sample_period)?;
        self.encoder = Some(Box::new(estimator));
        self.outputs = std::collections::VecDeque::with_capacity(self.history_depth());
        self.currents = std::collections::VecDeque::with_capacity(self.history_depth());
        Ok(self)
    }

    /// How many instants of outputs and currents the prediction needs: its delay and one more.
    fn history_depth(&self) -> usize {
        self.encoder.as_ref().map_or(0, |e| e.settings().smoothing_half_width) + 1
    }

    /// The encoder estimator's settings, `None` when the controller uses the measured velocity.
    pub fn encoder_estimation(&self) -> Option<&EncoderEstimation> {
        self.encoder.as_ref().map(|e| e.settings())
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }
    /// The gains in force (the strategy may have changed them).
    pub fn gains(&self) -> &SlotineLiGains<N, B> {
        &self.gains
    }
    /// The current estimates `α̂`.
    pub fn parameter_estimates(&self) -> &[f64; B] {
        &self.state.estimates
    }
    /// The initial estimates.
    pub fn initial_estimates(&self) -> &[f64; B] {
        &self.initial
    }
    /// The controller state (integral of the tracking error and estimates).
    pub fn state(&self) -> &AdaptiveState<N, B> {
        &self.state
    }
    /// Replaces the controller state (for continuous-time integration, which evolves it outside [`Controller::step`]).
    pub fn set_state(&mut self, state: AdaptiveState<N, B>) {
        self.state = state;
    }
    /// The strategy.
    pub fn strategy(&self) -> &Strategy {
        &self.strategy
    }
    /// The strategy's run-time state (masks in force, stages applied, stores).
    pub fn strategy_state(&self) -> &StrategyState<B> {
        &self.strategy_state
    }
    /// The adaptation mask for `phase`: 1 where the estimate adapts, 0 where it is frozen.
    pub fn adaptation_mask(&self, phase: Phase) -> [f64; B] {
        let masks = self.strategy_state.masks();
        std::array::from_fn(|i| if masks[i].contains(phase) { 1.0 } else { 0.0 })
    }

    /// Applies the strategy's stages due at time `t` (done by [`Controller::step`]; call it between integration
    /// steps when using [`SlotineLi::continuous_time`]). Returns how many stages were applied.
    pub fn advance_strategy(&mut self, t: f64) -> usize {
        self.strategy_state.advance(&self.strategy, t, &mut self.state.estimates, &self.initial, &mut self.gains)
    }

    /// The continuous-time law at controller state `state`: torque, `dz/dt` and `dα̂/dt`, with the gains, the
    /// strategy masks and the Coulomb smoothing in force (the composite term, the hold lead and the bounds are
    /// discrete-time features, not part of it).
    pub fn continuous_time(
        &self,
        state: &AdaptiveState<N, B>,
        measured: &Measurement<N>,
        reference: &Reference<N>,
    ) -> ContinuousTime<N, B> {
        let signals = Signals::new(&self.gains, state, measured, reference);
        let y = self.law_regressor(&measured.q, &measured.qd, &signals.qrd, &signals.qrdd);
        let tau = self.torque(&y, &state.estimates, &signals);
        let mask = self.adaptation_mask(reference.phase);
        let mut estimates_rate = [0.0; B];
        for (j, row) in y.iter().enumerate() {
            for (rate, yji) in estimates_rate.iter_mut().zip(row) {
                *rate += yji * signals.s[j];
            }
        }
        for i in 0..B {
            estimates_rate[i] *= self.gains.gamma_inverse[i] * mask[i];
        }
        ContinuousTime { tau, integral_rate: signals.e, estimates_rate }
    }

    /// The Lyapunov function `V` at controller state `state` for the true parameters `truth` (see [`lyapunov`]).
    pub fn lyapunov(
        &self,
        state: &AdaptiveState<N, B>,
        measured: &Measurement<N>,
        reference: &Reference<N>,
        truth: &[f64; B],
    ) -> f64 {
        lyapunov(&self.model, &self.gains, state, measured, reference, truth)
    }

    /// The law's regressor `Y(q, q̇, q̇_r, q̈_r)`, with the Coulomb entries smoothed when asked for.
    #[inline]
    fn law_regressor(&self, q: &[f64; N], qd: &[f64; N], qrd: &[f64; N], qrdd: &[f64; N]) -> [[f64; B]; N] {
        let mut y = self.model.slotine_li_regressor(q, qd, qrd, qrdd);
        for (j, p) in self.coulomb.iter().enumerate() {
            if let Some(p) = *p {
                y[j][p] = (qrd[j] / self.coulomb_velocity).tanh();
            }
        }
        y
    }

    /// `τ = Y α̂ + K_P (q_r − q) + K_D s`.
    #[inline]
    fn torque(&self, y: &[[f64; B]; N], estimates: &[f64; B], signals: &Signals<N>) -> [f64; N] {
        let mut tau: [f64; N] =
            std::array::from_fn(|j| self.gains.kp[j] * signals.qr_error[j] + self.gains.kd[j] * signals.s[j]);
        // Parameters outer, joints inner: N independent sums instead of one long chain of dependent additions.
        for i in 0..B {
            for j in 0..N {
                tau[j] += y[j][i] * estimates[i];
            }
        }
        tau
    }
}

/// The reference signals of the law at one state.
struct Signals<const N: usize> {
    /// `e = q_d − q`.
    e: [f64; N],
    /// `q̇_r`.
    qrd: [f64; N],
    /// `q̈_r`.
    qrdd: [f64; N],
    /// `q_r − q = e + Λ z`.
    qr_error: [f64; N],
    /// `s = q̇_r − q̇`.
    s: [f64; N],
}

impl<const N: usize> Signals<N> {
    #[inline]
    fn new<const B: usize>(
        gains: &SlotineLiGains<N, B>,
        state: &AdaptiveState<N, B>,
        measured: &Measurement<N>,
        reference: &Reference<N>,
    ) -> Signals<N> {
        let e: [f64; N] = std::array::from_fn(|j| reference.q[j] - measured.q[j]);
        let qrd: [f64; N] = std::array::from_fn(|j| reference.qd[j] + gains.lambda[j] * e[j]);
        let qrdd = std::array::from_fn(|j| reference.qdd[j] + gains.lambda[j] * (reference.qd[j] - measured.qd[j]));
        let qr_error = std::array::from_fn(|j| e[j] + gains.lambda[j] * state.integral[j]);
        let s = std::array::from_fn(|j| qrd[j] - measured.qd[j]);
        Signals { e, qrd, qrdd, qr_error, s }
    }
}

/// The Lyapunov function of the law, `V = ½ sᵀ H(q) s + ½ (q_r − q)ᵀ K_P (q_r − q) + ½ (α̂ − α)ᵀ Γ (α̂ − α)`, with
/// `H` from the true parameters `truth` and `Γ = diag(1 / gains.gamma_inverse)`.
pub fn lyapunov<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    gains: &SlotineLiGains<N, B>,
    state: &AdaptiveState<N, B>,
    measured: &Measurement<N>,
    reference: &Reference<N>,
    truth: &[f64; B],
) -> f64 {
    let signals = Signals::new(gains, state, measured, reference);
    let h = model.mass_matrix(&measured.q, truth);
    let mut v = 0.0;
    for j in 0..N {
        let hs: f64 = (0..N).map(|k| h[j][k] * signals.s[k]).sum();
        v += 0.5 * signals.s[j] * hs + 0.5 * gains.kp[j] * signals.qr_error[j] * signals.qr_error[j];
    }
    for i in 0..B {
        let error = state.estimates[i] - truth[i];
        v += 0.5 * error * error / gains.gamma_inverse[i];
    }
    v
}

/// The measurement and the reference `h` seconds ahead, to second order: the reference by its derivatives, the
/// measured motion with the reference's acceleration (so that the error moves on by `h ė`).
fn extrapolate<const N: usize>(
    measured: &Measurement<N>,
    reference: &Reference<N>,
    h: f64,
) -> (Measurement<N>, Reference<N>) {
    let half = 0.5 * h * h;
    let r = Reference {
        q: std::array::from_fn(|j| reference.q[j] + h * reference.qd[j] + half * reference.qdd[j]),
        qd: std::array::from_fn(|j| reference.qd[j] + h * reference.qdd[j]),
        qdd: reference.qdd,
        phase: reference.phase,
    };
    let m = Measurement {
        q: std::array::from_fn(|j| measured.q[j] + h * measured.qd[j] + half * reference.qdd[j]),
        qd: std::array::from_fn(|j| measured.qd[j] + h * reference.qdd[j]),
        current: measured.current,
    };
    (m, r)
}

/// Puts `x` at the front of `recent`, keeping the newest `depth` entries.
fn remember<T>(recent: &mut std::collections::VecDeque<T>, depth: usize, x: T) {
    recent.truncate(depth.saturating_sub(1));
    recent.push_front(x);
}

fn compare_names(what: &'static str, strategy: &[String], model: &[&str]) -> Result<(), ControlError> {
    let n = strategy.len().max(model.len());
    for index in 0..n {
        let (a, b) = (strategy.get(index).map(String::as_str), model.get(index).copied());
        if a != b {
            return Err(ControlError::StrategyMismatch {
                what,
                index,
                strategy: a.unwrap_or("").to_string(),
                model: b.unwrap_or("").to_string(),
            });
        }
    }
    Ok(())
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Controller<N> for SlotineLi<M, N, B> {
    fn step(&mut self, t: f64, dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N] {
        self.advance_strategy(t);
        let depth = self.history_depth();
        remember(&mut self.currents, depth, measured.current);
        // With encoder-only sensing: the causal estimate for the law, the delayed one for the prediction.
        let (estimated, sample);
        let measured = match self.encoder.as_deref_mut() {
            Some(e) => {
                e.push(measured.q);
                // Before a second position there is no velocity to estimate: the controller starts on its
                // reference, as the loop is started.
                let lag = e.velocity_lag();
                let qd = match e.velocity() {
                    Some(v) => std::array::from_fn(|j| v[j] + lag * reference.qdd[j]),
                    None => reference.qd,
                };
                estimated = Measurement { q: measured.q, qd, current: measured.current };
                sample = e.delayed().and_then(|d| {
                    let current = self.currents.get(d.delay).copied().flatten();
                    self.outputs.get(d.delay).map(|held| PredictionSample { q: d.q, qd: d.qd, held: *held, current })
                });
                &estimated
            }
            None => {
                let held = self.outputs.front().copied().unwrap_or([0.0; N]);
                sample = Some(PredictionSample { q: measured.q, qd: measured.qd, held, current: measured.current });
                measured
            }
        };
        let (ahead, reference_ahead);
        let (law_measured, law_reference) = if self.lead > 0.0 && dt > 0.0 && dt.is_finite() {
            (ahead, reference_ahead) = extrapolate(measured, reference, self.lead * dt);
            (&ahead, &reference_ahead)
        } else {
            (measured, reference)
        };
        let mut signals = Signals::new(&self.gains, &self.state, law_measured, law_reference);
        // The integral grows with the error at the instant.
        signals.e = std::array::from_fn(|j| reference.q[j] - measured.q[j]);
        let y = self.law_regressor(&law_measured.q, &law_measured.qd, &signals.qrd, &signals.qrdd);
        let tau = self.torque(&y, &self.state.estimates, &signals);
        if dt > 0.0 && dt.is_finite() {
            let mut gradient = [0.0; B];
            for (j, row) in y.iter().enumerate() {
                let sj = signals.s[j];
                for (g, yji) in gradient.iter_mut().zip(row) {
                    *g += yji * sj;
                }
            }
            let masks = self.strategy_state.masks();
            let phase = PhaseMask::of(reference.phase);
            let active: [bool; B] = std::array::from_fn(|i| masks[i].union(phase) == masks[i]);
            match self.composite.as_deref_mut() {
                None => {
                    for i in 0..B {
                        if active[i] {
                            self.state.estimates[i] += dt * self.gains.gamma_inverse[i] * gradient[i];
                        }
                    }
                }
                Some(c) => c.update(
                    &self.model,
                    &self.gains,
                    dt,
                    sample.as_ref(),
                    &mut self.state.estimates,
                    &gradient,
                    &active,
                ),
            }
            if self.bounded {
                for i in 0..B {
                    self.state.estimates[i] = self.state.estimates[i].clamp(self.lower[i], self.upper[i]);
                }
            }
            for j in 0..N {
                self.state.integral[j] += dt * signals.e[j];
            }
        }
        remember(&mut self.outputs, depth, tau);
        tau
    }

    fn estimates(&self) -> Option<&[f64]> {
        Some(&self.state.estimates)
    }
}
