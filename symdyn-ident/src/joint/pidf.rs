//! PIDF position controller design (Lantos 1993, section 2): a PID with filtered derivative plus a feedforward `F` of
//! the desired velocity, designed in continuous time for the identified plant with a phase-margin target,
//! implemented by its step-equivalent (zero-order-hold) discrete form — `symdyn-control`'s PID loop
//! ([`PidGains`] with [`Discretization::StepEquivalent`]) — and checked in closed loop in discrete time with that
//! loop.
//!
//! # The controller
//!
//! Series form, with the gain `k`, a low-frequency integral zero `ω_i`, a derivative zero `ω_d` and the derivative
//! filter pole `ω_f`:
//!
//! ```text
//! C(s) = k (1 + s/ω_i)(1 + s/ω_d) / (s (1 + s/ω_f))  =  K_P + K_I/s + K_D s/(1 + T_f s),   T_f = 1/ω_f
//! K_I = k,   K_P = k (1/ω_i + 1/ω_d − T_f),   K_D = k/(ω_i ω_d) − K_P T_f
//! ```
//!
//! and the control signal `u = C(s) (r − y) + F v_d` with `v_d` the desired velocity. The plant seen by the position
//! controller contains the velocity loop and an integrator, `G(s) ≈ K/s` at low frequency; `F = 1/K` turns the
//! desired velocity into the velocity-loop set point that produces it. When the plant's "integrator" is a very slow
//! real pole (as in the paper's eq. 9, about −0.22 rad/s) it is taken as the integrator for `K`
//! ([`ContinuousModel::with_integrators`] below `ω_c/100`), as the paper's eq. 10 does.
//!
//! # Design procedure ([`design`])
//!
//! The open loop `L = C G` has two integrators (the plant's and the controller's `I`), so its phase starts at −180°.
//! For a crossover `ω_c`:
//!
//! - the integral zero goes to low frequency, `ω_i = ω_c / integral_ratio` (default 10: it costs
//!   `90° − atan 10 = 5.7°` at the crossover);
//! - the filter pole sits above the crossover, `ω_f = min(filter_ratio · ω_c, 1/T_s)` (default ratio 5): never
//!   faster than the sampling, because the step-equivalent form of a pole much faster than `1/T_s` is no longer close
//!   to `C(s)` (its step response is over within the first sample);
//! - the derivative zero `ω_d` supplies the phase lead the margin needs.
//!
//! 1. The phase without the derivative zero at `ω_c`:
//!    `φ₀ = arg G(jω_c) − 90° + atan(ω_c/ω_i) − atan(ω_c/ω_f) − ω_c T_s/2` — the last term the half-sample delay
//!    of the zero-order hold; the margin without it is `PM₀ = 180° + φ₀`.
//! 2. The derivative zero adds `atan(ω_c/ω_d)`: `ω_d = ω_c / tan(PM_target − PM₀)`, allowed up to
//!    [`PidfSpec::max_lead_deg`] (default 60°, i.e. `ω_d ≥ 0.58 ω_c`). If `PM₀ ≥ PM_target` no derivative zero is
//!    needed (a PI with the filter pole; the margin then exceeds the target).
//! 3. The gain `k` from `|L(jω_c)| = 1`.
//! 4. **Discrete correction** (default on, [`PidfSpec::discrete_correction`]): with the plant's zero-order-hold
//!    equivalent `G(z)` ([`linear::c2d`]) and the step-equivalent `C(z)` below, `ω_d` and `k` are solved again so that
//!    the *discrete* loop crosses over at `ω_c` (`k` from `|C(z) G(z)| = 1` at `z = e^{jω_c T_s}`) with the target
//!    margin: `x = ω_c/ω_d` is scanned upward from 0 (the least derivative action first) up to
//!    `tan(max_lead)`, then refined by bisection. The step-equivalent form adds about half a sample of lag to the
//!    integral and filter parts and raises the derivative's gain; this step removes the resulting difference of a few
//!    degrees between the continuous design and the implemented loop.
//! 5. The margins of both loops are recomputed from their frequency responses on a dense logarithmic grid: every
//!    gain crossover, the smallest phase margin, and the gain margin at the phase crossovers below unit gain.
//!
//! When the crossover is not given it is chosen automatically: the largest `ω_c` (on a logarithmic grid from
//! [`PidfSpec::max_crossover`], default `π/(5 T_s)`, down five decades) whose design is possible and whose loop —
//! the discrete one when corrected — has at least the target phase margin (0.5° tolerance) and
//! [`PidfSpec::min_gain_margin_db`] (default 6 dB).
//!
//! # Discrete implementation
//!
//! The design's result is [`Pidf::gains`], the gains of `symdyn-control`'s PID loop ([`PidLoop`], run per joint by
//! [`Pid`]) in the step-equivalent form `C(z) = (1 − z⁻¹) Z{C(s)/s}` (the samples of the controller's step response
//! are kept; no output limit), with the feedforward `K_f = F`:
//!
//! ```text
//! C(z) = K_P + K_I T_s z⁻¹/(1 − z⁻¹) + (K_D/T_f)(1 − z⁻¹)/(1 − p z⁻¹),   p = e^{−T_s/T_f}
//!      = (q₀ + q₁ z⁻¹ + q₂ z⁻²) / (1 − (1 + p) z⁻¹ + p z⁻²)
//! q₀ = K_P + K_D/T_f,   q₁ = K_I T_s − (1 + p) K_P − 2 K_D/T_f,   q₂ = p K_P − p K_I T_s + K_D/T_f
//! ```
//!
//! i.e. the difference equation `u(k) = (1 + p) u(k−1) − p u(k−2) + q₀ e(k) + q₁ e(k−1) + q₂ e(k−2) + F v_d(k)`
//! with `e = r − y` ([`PidGains::transfer_function`], [`Pidf::transfer_function`]). A PIDF in series form whose
//! derivative zero lies above the filter pole, or that has none, has a negative `K_D`: a lag.
//!
//! # Check ([`check`])
//!
//! The discrete closed loop with a discrete plant (e.g. the identified ARX model itself): its poles (roots of
//! `A(z⁻¹) P(z⁻¹) + z⁻ᵈ B(z⁻¹) Q(z⁻¹)` for `C = Q/P`, by the eigenvalues of the companion matrix), the discrete
//! margins, and, with the controller run as a user runs it (a [`Pid`] on the plant's samples), the unit-step
//! response (overshoot, 10–90 % rise time, 2 % settling time) and the unit-ramp response without and with the
//! feedforward (largest tracking error and the error at the end of the run: with two integrators it tends to zero;
//! the feedforward shrinks the transient lag).

use nalgebra::{Complex, DMatrix};
use serde::Serialize;
use symdyn_control::{Controller, Measurement, Phase, Pid, PidGains, PidTransferFunction, Reference};

use crate::joint::arx::{ArxModel, IdentError};
use crate::joint::linear::{self, ContinuousModel};

#[cfg(doc)]
use symdyn_control::{Discretization, PidLoop};

/// A real pole slower than `ω_c / SLOW_POLE_RATIO` counts as the plant's integrator for the feedforward gain.
const SLOW_POLE_RATIO: f64 = 100.0;

/// The degree of a polynomial with coefficients highest power first (`None` for the zero polynomial).
fn degree(p: &[f64]) -> Option<usize> {
    p.iter().position(|v| *v != 0.0).map(|first| p.len() - 1 - first)
}

/// Checks that the plant is usable for the design: finite coefficients, nonzero polynomials, proper, a finite
/// non-negative dead time.
fn check_plant(plant: &ContinuousModel) -> Result<(), IdentError> {
    if plant.num.iter().chain(&plant.den).any(|v| !v.is_finite()) {
        return Err(IdentError::InvalidOption("the plant's coefficients must be finite numbers".into()));
    }
    let (Some(dn), Some(dd)) = (degree(&plant.num), degree(&plant.den)) else {
        return Err(IdentError::InvalidOption(
            "the plant's numerator and denominator must not be zero polynomials".into(),
        ));
    };
    if dn > dd {
        return Err(IdentError::InvalidOption(format!(
            "the plant is not proper: numerator degree {dn} exceeds denominator degree {dd}"
        )));
    }
    if !(plant.dead_time.is_finite() && plant.dead_time >= 0.0) {
        return Err(IdentError::InvalidOption(format!(
            "the plant's dead time must be a non-negative number of seconds, got {}",
            plant.dead_time
        )));
    }
    Ok(())
}

/// Evaluates `Σ c_k z⁻ᵏ` at `z⁻¹ = w`.
fn eval_zinv(c: &[f64], w: Complex<f64>) -> Complex<f64> {
    c.iter().rev().fold(Complex::new(0.0, 0.0), |acc, v| acc * w + v)
}

/// The design specification of [`design`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PidfSpec {
    /// Sampling period of the discrete implementation (s).
    pub ts: f64,
    /// Phase-margin target (degrees, in `(0, 90)`); default 60°.
    pub phase_margin_deg: f64,
    /// Gain crossover `ω_c` (rad/s); `None` chooses it automatically (see the module documentation).
    pub crossover: Option<f64>,
    /// Upper limit of the automatic crossover (rad/s); `None` means `π/(5 T_s)`.
    pub max_crossover: Option<f64>,
    /// `ω_c/ω_i` (> 1); default 10.
    pub integral_ratio: f64,
    /// `ω_f/ω_c` (> 1; `ω_f` is further limited to `1/T_s`); default 5.
    pub filter_ratio: f64,
    /// The largest phase the derivative zero may add at `ω_c` (degrees, in `(0, 90)`); default 60°.
    pub max_lead_deg: f64,
    /// The smallest acceptable gain margin of the automatic crossover (dB); default 6 dB.
    pub min_gain_margin_db: f64,
    /// Correct the derivative zero and the gain for the step-equivalent implementation on the zero-order-hold plant
    /// ([`linear::c2d`]); default true.
    pub discrete_correction: bool,
    /// Include the velocity feedforward `F`; default true.
    pub feedforward: bool,
}

impl PidfSpec {
    /// The default specification for sampling period `ts`: 60° phase margin, automatic crossover.
    pub fn new(ts: f64) -> PidfSpec {
        PidfSpec {
            ts,
            phase_margin_deg: 60.0,
            crossover: None,
            max_crossover: None,
            integral_ratio: 10.0,
            filter_ratio: 5.0,
            max_lead_deg: 60.0,
            min_gain_margin_db: 6.0,
            discrete_correction: true,
            feedforward: true,
        }
    }

    fn validate(&self) -> Result<(), IdentError> {
        let bad = |what: String| Err(IdentError::InvalidOption(what));
        if !(self.ts.is_finite() && self.ts > 0.0) {
            return bad(format!("the sampling period must be a positive number of seconds, got {}", self.ts));
        }
        if !(self.phase_margin_deg > 0.0 && self.phase_margin_deg < 90.0) {
            return bad(format!("the phase-margin target must be between 0° and 90°, got {}°", self.phase_margin_deg));
        }
        let nyquist = std::f64::consts::PI / self.ts;
        for (name, w) in [("crossover", self.crossover), ("largest crossover", self.max_crossover)] {
            if let Some(w) = w
                && !(w > 0.0 && w < nyquist)
            {
                return bad(format!(
                    "the {name} must be between 0 and the Nyquist frequency {nyquist:.6} rad/s, got {w} rad/s"
                ));
            }
        }
        if !(self.integral_ratio.is_finite() && self.integral_ratio > 1.0) {
            return bad(format!("the integral ratio ω_c/ω_i must be above 1, got {}", self.integral_ratio));
        }
        if !(self.filter_ratio.is_finite() && self.filter_ratio > 1.0) {
            return bad(format!("the filter ratio ω_f/ω_c must be above 1, got {}", self.filter_ratio));
        }
        if !(self.max_lead_deg > 0.0 && self.max_lead_deg < 90.0) {
            return bad(format!("the largest derivative lead must be between 0° and 90°, got {}°", self.max_lead_deg));
        }
        if !(self.min_gain_margin_db.is_finite() && self.min_gain_margin_db >= 0.0) {
            return bad(format!(
                "the smallest gain margin must be a non-negative number of dB, got {}",
                self.min_gain_margin_db
            ));
        }
        Ok(())
    }
}

/// Stability margins of a loop, from its frequency response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    /// Every gain crossover `|L(jω)| = 1` found (rad/s), ascending.
    pub gain_crossovers: Vec<f64>,
    /// The smallest phase margin over the gain crossovers (degrees).
    pub phase_margin_deg: Option<f64>,
    /// The crossover where that margin occurs (rad/s).
    pub crossover: Option<f64>,
    /// The smallest gain margin over the phase crossovers (phase −180° mod 360°) where `|L| < 1` (dB).
    pub gain_margin_db: Option<f64>,
    /// The phase crossover where that margin occurs (rad/s).
    pub phase_crossover: Option<f64>,
}

/// The designed controller: its parameters in series form, the gains of the loop that implements it, and the design
/// figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pidf {
    /// Series-form gain `k` (= `K_I`).
    pub gain: f64,
    /// Integral zero `ω_i` (rad/s).
    pub integral_zero: f64,
    /// Derivative zero `ω_d` (rad/s); `None` when no derivative zero is needed.
    pub derivative_zero: Option<f64>,
    /// Derivative filter pole `ω_f` (rad/s).
    pub filter_pole: f64,
    /// The implementation: the parallel form `K_P`, `K_I`, `K_D`, the filter time constant `T_f = 1/ω_f`, the
    /// velocity feedforward `K_f = F = 1/K` (0 when not requested or the plant has no (quasi-)integrator), no
    /// output limit, the step-equivalent discretization.
    pub gains: PidGains,
    /// The sampling period of the implementation (s).
    pub ts: f64,
    /// The phase-margin target (degrees).
    pub target_phase_margin_deg: f64,
    /// The design crossover `ω_c` (rad/s).
    pub design_crossover: f64,
    /// The phase the derivative zero adds at `ω_c`, `atan(ω_c/ω_d)` (degrees; 0 without it).
    pub lead_deg: f64,
    /// The margins of the continuous loop `C(jω) G(jω) e^{−jω T_s/2}` (the half-sample delay of the hold).
    pub continuous_margins: Margins,
    /// The margins of the discrete loop — the step-equivalent controller with the zero-order-hold plant — when the
    /// discrete correction was made.
    pub discrete_margins: Option<Margins>,
    /// Remarks on the design (e.g. why there is no derivative zero or no feedforward).
    pub notes: Vec<String>,
}

impl Pidf {
    /// The controller's frequency response `C(jω)` (continuous).
    pub fn response(&self, omega: f64) -> Complex<f64> {
        Shape { wi: self.integral_zero, wd: self.derivative_zero, wf: self.filter_pole }.response(omega) * self.gain
    }

    /// The implemented controller's feedback part `C(z)` ([`PidGains::transfer_function`] at the design's period).
    pub fn transfer_function(&self) -> PidTransferFunction {
        self.gains.transfer_function(self.ts)
    }

    /// True when the design has a velocity feedforward.
    pub fn has_feedforward(&self) -> bool {
        self.gains.velocity_feedforward != 0.0
    }
}

/// Designs a PIDF for `plant` (see the module documentation for the procedure).
///
/// # Errors
/// [`IdentError::InvalidOption`] for an invalid specification or plant (not proper, non-finite, a zero at `s = 0`, a
/// low-frequency gain that is not positive), a given crossover that needs more lead than allowed, or when no
/// crossover meets the margins.
pub fn design(plant: &ContinuousModel, spec: &PidfSpec) -> Result<Pidf, IdentError> {
    spec.validate()?;
    check_plant(plant)?;
    if plant.integrators() < 0 {
        return Err(IdentError::InvalidOption(
            "the plant has a zero at s = 0: a position loop cannot be designed for it".into(),
        ));
    }
    let gain = plant.gain();
    if gain.is_nan() || gain <= 0.0 {
        return Err(IdentError::InvalidOption(format!(
            "the plant's low-frequency gain is {gain} (not positive): negate the input or the output first"
        )));
    }
    let mut notes = Vec::new();
    let discrete_plant = if spec.discrete_correction {
        match linear::c2d(plant, spec.ts) {
            Ok(d) => Some(d),
            Err(e) => {
                notes.push(format!("no correction for the discrete implementation: {e}"));
                None
            }
        }
    } else {
        None
    };
    let finish = |mut c: Pidf| {
        c.notes.splice(0..0, notes.iter().cloned());
        c
    };
    if let Some(wc) = spec.crossover {
        let c = design_at(plant, discrete_plant.as_ref(), spec, wc).map_err(IdentError::InvalidOption)?;
        return Ok(finish(c));
    }
    let top = spec.max_crossover.unwrap_or(std::f64::consts::PI / (5.0 * spec.ts));
    let points = 400;
    let decades = 5.0;
    let mut last_problem = String::new();
    for i in 0..points {
        let wc = top * 10f64.powf(-decades * i as f64 / (points - 1) as f64);
        match design_at(plant, discrete_plant.as_ref(), spec, wc) {
            Ok(c) => {
                let m = c.discrete_margins.as_ref().unwrap_or(&c.continuous_margins);
                let pm_ok = m.phase_margin_deg.is_some_and(|pm| pm >= spec.phase_margin_deg - 0.5);
                let gm_ok = m.gain_margin_db.is_none_or(|gm| gm >= spec.min_gain_margin_db);
                if pm_ok && gm_ok {
                    return Ok(finish(c));
                }
                last_problem = format!(
                    "at ω_c = {wc:.4} rad/s the loop has phase margin {:?}° and gain margin {:?} dB",
                    m.phase_margin_deg, m.gain_margin_db
                );
            }
            Err(e) => last_problem = e,
        }
    }
    Err(IdentError::InvalidOption(format!(
        "no crossover up to {top:.4} rad/s meets the phase-margin target {}° with {} dB of gain margin (last: \
         {last_problem})",
        spec.phase_margin_deg, spec.min_gain_margin_db
    )))
}

fn wrap180(deg: f64) -> f64 {
    let w = (deg + 180.0).rem_euclid(360.0) - 180.0;
    if w <= -180.0 { w + 360.0 } else { w }
}

/// The controller's zeros and pole: `ω_i`, `ω_d` (if any), `ω_f`.
#[derive(Debug, Clone, Copy)]
struct Shape {
    wi: f64,
    wd: Option<f64>,
    wf: f64,
}

impl Shape {
    /// `ω_i = ω_c/integral_ratio`, `ω_f = min(filter_ratio ω_c, 1/T_s)` and, for `x > 0`, `ω_d = ω_c/x`.
    fn new(spec: &PidfSpec, wc: f64, x: f64) -> Shape {
        Shape {
            wi: wc / spec.integral_ratio,
            wd: (x > 0.0).then(|| wc / x),
            wf: (spec.filter_ratio * wc).min(1.0 / spec.ts),
        }
    }

    /// `C(jω)/k`.
    fn response(&self, omega: f64) -> Complex<f64> {
        let s = Complex::new(0.0, omega);
        let zero = self.wd.map_or(Complex::new(1.0, 0.0), |wd| 1.0 + s / wd);
        (1.0 + s / self.wi) * zero / (s * (1.0 + s / self.wf))
    }

    /// `(K_P, K_I, K_D, T_f)` for the gain `k`.
    fn parallel(&self, k: f64) -> (f64, f64, f64, f64) {
        let inv_wd = self.wd.map_or(0.0, |wd| 1.0 / wd);
        let tf = 1.0 / self.wf;
        let kp = k * (1.0 / self.wi + inv_wd - tf);
        let kd = k * inv_wd / self.wi - kp * tf;
        (kp, k, kd, tf)
    }

    /// The step-equivalent loop's gains for the gain `k` and the velocity feedforward.
    fn gains(&self, k: f64, feedforward: f64) -> PidGains {
        let (kp, ki, kd, tf) = self.parallel(k);
        PidGains::step_equivalent(kp, ki, kd, tf, feedforward)
    }
}

/// The discrete loop `C(e^{jωT_s}) G(e^{jωT_s})`.
fn discrete_loop(plant: &ArxModel, c: &PidTransferFunction, omega: f64) -> Complex<f64> {
    let zi = Complex::from_polar(1.0, -omega * c.ts);
    let a = eval_zinv(&plant.a, zi) * zi + 1.0;
    let b = eval_zinv(&plant.b, zi) * zi * zi.powu(plant.delay as u32);
    eval_zinv(&c.num, zi) * b / (eval_zinv(&c.den, zi) * a)
}

/// The design at a given crossover; `Err` says why it is not possible.
fn design_at(
    plant: &ContinuousModel,
    discrete_plant: Option<&ArxModel>,
    spec: &PidfSpec,
    wc: f64,
) -> Result<Pidf, String> {
    let g = plant.frequency_response(wc);
    if !(g.norm().is_finite() && g.norm() > 0.0) {
        return Err(format!("the plant's response at {wc} rad/s is {g}: choose another crossover"));
    }
    let target = spec.phase_margin_deg;
    let ts = spec.ts;
    let x_max = spec.max_lead_deg.to_radians().tan();
    let too_much = |need: f64, which: &str| {
        format!(
            "at ω_c = {wc:.4} rad/s the phase margin needs {need:.2}° of derivative lead{which}, more than the {}° \
             allowed: lower the crossover",
            spec.max_lead_deg
        )
    };
    // Steps 1–2: the continuous design.
    let no_zero = Shape::new(spec, wc, 0.0);
    let fixed = (no_zero.response(wc) * g).arg().to_degrees() - (wc * ts / 2.0).to_degrees();
    let pm0 = wrap180(180.0 + fixed);
    let need = target - pm0;
    if need > spec.max_lead_deg {
        return Err(too_much(need, ""));
    }
    let mut x = if need > 0.0 { need.to_radians().tan() } else { 0.0 };
    // Step 4: the discrete correction.
    let mut k = None;
    if let Some(pd) = discrete_plant {
        let pm_and_gain = |x: f64| {
            let l = discrete_loop(pd, &Shape::new(spec, wc, x).gains(1.0, 0.0).transfer_function(ts), wc);
            (wrap180(180.0 + l.arg().to_degrees()), 1.0 / l.norm())
        };
        let grid = 90;
        let xs: Vec<f64> =
            (0..=grid).map(|i| (spec.max_lead_deg.to_radians() * i as f64 / grid as f64).tan()).collect();
        let Some(hit) = xs.iter().position(|x| pm_and_gain(*x).0 >= target) else {
            let (pm_max, _) = pm_and_gain(x_max);
            return Err(too_much(target - pm_max + spec.max_lead_deg, " in the discrete loop"));
        };
        if hit == 0 {
            x = 0.0;
        } else {
            let (mut lo, mut hi) = (xs[hit - 1], xs[hit]);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if pm_and_gain(mid).0 >= target {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            x = hi;
        }
        k = Some(pm_and_gain(x).1);
    }
    let shape = Shape::new(spec, wc, x);
    // Step 3: the gain from |L(jω_c)| = 1 (continuous, unless the discrete correction fixed it).
    let k = k.unwrap_or_else(|| 1.0 / (shape.response(wc) * g).norm());
    if !(k.is_finite() && k > 0.0) {
        return Err(format!("the loop gain at {wc} rad/s is not a positive number"));
    }
    let mut notes = Vec::new();
    if shape.wd.is_none() {
        notes.push(format!(
            "no derivative zero needed: the PI with the filter pole has at least {target}° of phase margin at \
             {wc:.4} rad/s"
        ));
    }
    let mut feedforward = None;
    if spec.feedforward {
        let (quasi, replaced) = plant.with_integrators(wc / SLOW_POLE_RATIO);
        if plant.integrators() == 1 {
            feedforward = Some(1.0 / plant.gain());
        } else if plant.integrators() == 0 && quasi.integrators() == 1 {
            feedforward = Some(1.0 / quasi.gain());
            notes.push(format!(
                "velocity feedforward with the slow pole at {:.4} rad/s taken as the integrator (slower than \
                 ω_c/{SLOW_POLE_RATIO})",
                replaced.first().copied().unwrap_or(0.0)
            ));
        } else {
            notes.push(format!(
                "no velocity feedforward: the plant has {} integrators, not one, so it has no velocity gain",
                plant.integrators()
            ));
        }
    }
    let gains = shape.gains(k, feedforward.unwrap_or(0.0));
    gains.validate("1").map_err(|e| format!("at ω_c = {wc:.4} rad/s the controller cannot be implemented: {e}"))?;
    let discrete = gains.transfer_function(ts);
    let nyquist = std::f64::consts::PI / ts;
    let continuous_loop =
        |w: f64| k * shape.response(w) * plant.frequency_response(w) * Complex::from_polar(1.0, -w * ts / 2.0);
    let continuous_margins = margins(&continuous_loop, wc * 1e-4, (wc * 1e3).min(0.999 * nyquist));
    let discrete_margins =
        discrete_plant.map(|pd| margins(&|w| discrete_loop(pd, &discrete, w), wc * 1e-4, 0.999 * nyquist));
    Ok(Pidf {
        gain: k,
        integral_zero: shape.wi,
        derivative_zero: shape.wd,
        filter_pole: shape.wf,
        gains,
        ts,
        target_phase_margin_deg: target,
        design_crossover: wc,
        lead_deg: x.atan().to_degrees(),
        continuous_margins,
        discrete_margins,
        notes,
    })
}

/// Margins from the frequency response on a logarithmic grid of `[lo, hi]` with the phase unwrapped along it.
fn margins(response: &dyn Fn(f64) -> Complex<f64>, lo: f64, hi: f64) -> Margins {
    let points = 4000;
    let omegas: Vec<f64> = (0..points).map(|i| lo * (hi / lo).powf(i as f64 / (points - 1) as f64)).collect();
    let values: Vec<Complex<f64>> = omegas.iter().map(|w| response(*w)).collect();
    let mut phases = Vec::with_capacity(points);
    for (i, v) in values.iter().enumerate() {
        let a = v.arg();
        phases.push(if i == 0 { a } else { near(a, phases[i - 1]) });
    }
    // The phase at ω near the reference branch `reference`.
    let phase_at = |w: f64, reference: f64| near(response(w).arg(), reference);
    let mut out = Margins {
        gain_crossovers: Vec::new(),
        phase_margin_deg: None,
        crossover: None,
        gain_margin_db: None,
        phase_crossover: None,
    };
    for i in 1..points {
        let (m0, m1) = (values[i - 1].norm().ln(), values[i].norm().ln());
        if m0.is_finite() && m1.is_finite() && (m0 > 0.0) != (m1 > 0.0) {
            let w = bisect(omegas[i - 1], omegas[i], |w| (response(w).norm().ln() > 0.0) == (m0 > 0.0));
            let pm = wrap180(180.0 + phase_at(w, 0.5 * (phases[i - 1] + phases[i])).to_degrees());
            out.gain_crossovers.push(w);
            if out.phase_margin_deg.is_none_or(|best| pm < best) {
                out.phase_margin_deg = Some(pm);
                out.crossover = Some(w);
            }
        }
        let q = |phase: f64| ((phase.to_degrees() + 180.0) / 360.0).floor();
        let (q0, q1) = (q(phases[i - 1]), q(phases[i]));
        if q0 != q1 {
            let level = q0.max(q1);
            let reference = 0.5 * (phases[i - 1] + phases[i]);
            let below0 = q(phases[i - 1]) < level;
            let w = bisect(omegas[i - 1], omegas[i], |w| (q(phase_at(w, reference)) < level) == below0);
            let mag = response(w).norm();
            if mag < 1.0 {
                let gm = -20.0 * mag.log10();
                if out.gain_margin_db.is_none_or(|best| gm < best) {
                    out.gain_margin_db = Some(gm);
                    out.phase_crossover = Some(w);
                }
            }
        }
    }
    out
}

/// `a + 2πk` closest to `reference`.
fn near(a: f64, reference: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    a + two_pi * ((reference - a) / two_pi).round()
}

/// Bisection in `log ω` for the point where `same_side_as_lo` turns false.
fn bisect(mut lo: f64, mut hi: f64, same_side_as_lo: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..60 {
        let mid = (lo * hi).sqrt();
        if same_side_as_lo(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// A step response's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepReport {
    /// Overshoot above the final value 1 (percent).
    pub overshoot_percent: f64,
    /// Time of the peak (s).
    pub peak_time: f64,
    /// Time from 10 % to 90 % of the final value (s), if reached.
    pub rise_time: Option<f64>,
    /// Time after which the response stays within ±2 % of 1 (s), if it settles within the run.
    pub settling_time: Option<f64>,
}

/// A ramp response's figures (ramp of slope 1 output unit per second).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RampReport {
    /// Largest `|r − y|` (output units).
    pub max_error: f64,
    /// `r − y` at the end of the run.
    pub final_error: f64,
}

/// The closed-loop check of a controller on a discrete plant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// Closed-loop poles `(re, im)` in the `z` plane.
    pub poles: Vec<(f64, f64)>,
    /// The largest pole magnitude.
    pub max_pole_magnitude: f64,
    /// All poles strictly inside the unit circle.
    pub stable: bool,
    /// Margins of the discrete loop `C(e^{jωT_s}) G(e^{jωT_s})`, `ω` up to the Nyquist frequency.
    pub margins: Margins,
    /// Samples simulated.
    pub samples: usize,
    /// Unit step of the position reference.
    pub step: StepReport,
    /// Unit ramp without the feedforward.
    pub ramp: RampReport,
    /// Unit ramp with the feedforward `F` of the desired velocity (when the controller has one).
    pub ramp_with_feedforward: Option<RampReport>,
}

/// Checks `controller` in discrete closed loop with the discrete `plant` (sampling periods must agree): the poles
/// and margins of `C(z) G(z)`, and the step and ramp responses of the plant under a [`Pid`] with the design's gains.
///
/// The run lasts until the slowest closed-loop pole has decayed to `10⁻⁶` (at least 200 samples, at most 10⁶);
/// for an unstable loop it lasts 20 design-crossover periods.
///
/// # Errors
/// [`IdentError::InvalidOption`] when the sampling periods differ, the plant is empty or not finite, the gains are
/// not a valid PID loop, or the poles cannot be computed.
pub fn check(plant: &ArxModel, controller: &Pidf) -> Result<CheckReport, IdentError> {
    let ts = controller.ts;
    if !(plant.ts.is_finite() && (plant.ts - ts).abs() <= 1e-9 * ts.abs()) {
        return Err(IdentError::InvalidOption(format!(
            "the plant is sampled every {} s, the controller every {ts} s",
            plant.ts
        )));
    }
    if plant.b.iter().all(|v| *v == 0.0) {
        return Err(IdentError::InvalidOption("the plant has no input coefficients b (or all are zero)".into()));
    }
    if plant.a.iter().chain(&plant.b).any(|v| !v.is_finite()) {
        return Err(IdentError::InvalidOption("the plant's coefficients must be finite".into()));
    }
    let a: Vec<f64> = std::iter::once(1.0).chain(plant.a.iter().copied()).collect();
    let b: Vec<f64> = std::iter::repeat_n(0.0, plant.delay + 1).chain(plant.b.iter().copied()).collect();
    let pid = Pid::new([controller.gains])
        .map_err(|e| IdentError::InvalidOption(format!("the designed gains are not a PID loop: {e}")))?;
    let discrete = controller.transfer_function();
    let q = discrete.num.to_vec();
    let p = discrete.den.to_vec();
    let characteristic = add(&mul(&a, &p), &mul(&b, &q));
    let poles = roots_zinv(&characteristic)?;
    let max_pole = poles.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let stable = max_pole < 1.0;

    let wc = controller.design_crossover;
    let nyquist = std::f64::consts::PI / ts;
    let margins = margins(&|w| discrete_loop(plant, &discrete, w), wc * 1e-4, 0.999 * nyquist);

    let samples = if stable && max_pole > 0.0 {
        ((1e-6f64).ln() / max_pole.ln()).ceil().clamp(200.0, 1e6) as usize
    } else if stable {
        200
    } else {
        ((20.0 * std::f64::consts::TAU / (wc * ts)).ceil() as usize).clamp(200, 1_000_000)
    };
    // The plant's output is the measured position; the controller sees it and the reference at every sample.
    let simulate = |reference: &dyn Fn(usize) -> f64, velocity: f64| -> Vec<f64> {
        let mut pid = pid.clone();
        let mut y = vec![0.0; samples];
        let mut u = vec![0.0; samples];
        for k in 0..samples {
            let mut v = 0.0;
            for (i, ai) in plant.a.iter().enumerate() {
                if k > i {
                    v -= ai * y[k - i - 1];
                }
            }
            for (i, bi) in plant.b.iter().enumerate() {
                let lag = plant.delay + i + 1;
                if k >= lag {
                    v += bi * u[k - lag];
                }
            }
            y[k] = v;
            let measured = Measurement { q: [y[k]], qd: [0.0], current: None };
            let desired = Reference { q: [reference(k)], qd: [velocity], qdd: [0.0], phase: Phase::Acceleration };
            u[k] = pid.step(k as f64 * ts, ts, &measured, &desired)[0];
        }
        y
    };
    let y = simulate(&|_| 1.0, 0.0);
    let (peak_index, peak) =
        y.iter().enumerate().fold((0, f64::NEG_INFINITY), |acc, (k, v)| if *v > acc.1 { (k, *v) } else { acc });
    let first = |level: f64| y.iter().position(|v| *v >= level);
    let rise_time = match (first(0.1), first(0.9)) {
        (Some(a), Some(b)) => Some((b - a) as f64 * ts),
        _ => None,
    };
    let settling_time = match y.iter().rposition(|v| (v - 1.0).abs() > 0.02) {
        Some(k) if k + 1 < samples => Some((k + 1) as f64 * ts),
        Some(_) => None,
        None => Some(0.0),
    };
    let step = StepReport {
        overshoot_percent: ((peak - 1.0) * 100.0).max(0.0),
        peak_time: peak_index as f64 * ts,
        rise_time,
        settling_time,
    };
    let ramp_report = |velocity: f64| {
        let r = |k: usize| k as f64 * ts;
        let y = simulate(&r, velocity);
        let errors: Vec<f64> = y.iter().enumerate().map(|(k, v)| r(k) - v).collect();
        RampReport {
            max_error: errors.iter().fold(0.0, |m, e| m.max(e.abs())),
            final_error: errors.last().copied().unwrap_or(0.0),
        }
    };
    let ramp = ramp_report(0.0);
    let ramp_with_feedforward = controller.has_feedforward().then(|| ramp_report(1.0));
    Ok(CheckReport {
        poles: poles.iter().map(|z| (z.re, z.im)).collect(),
        max_pole_magnitude: max_pole,
        stable,
        margins,
        samples,
        step,
        ramp,
        ramp_with_feedforward,
    })
}

fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    (0..a.len().max(b.len())).map(|i| a.get(i).unwrap_or(&0.0) + b.get(i).unwrap_or(&0.0)).collect()
}

/// The roots in `z` of `c₀ + c₁ z⁻¹ + … + c_n z⁻ⁿ` (`c₀ ≠ 0`), i.e. of `c₀ zⁿ + … + c_n`, by the eigenvalues of the
/// companion matrix.
fn roots_zinv(c: &[f64]) -> Result<Vec<Complex<f64>>, IdentError> {
    let c0 = c.first().copied().unwrap_or(0.0);
    if c0 == 0.0 || c.iter().any(|v| !v.is_finite()) {
        return Err(IdentError::InvalidOption("the closed-loop characteristic polynomial is degenerate".into()));
    }
    let n = c.len() - 1;
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut m = DMatrix::zeros(n, n);
    for j in 0..n {
        m[(0, j)] = -c[j + 1] / c0;
    }
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    let schur = nalgebra::linalg::Schur::try_new(m, 1e-14, 10_000).ok_or_else(|| {
        IdentError::InvalidOption("the closed-loop poles could not be computed (no convergence)".into())
    })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}
