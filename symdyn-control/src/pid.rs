//! Decentralized PID(F) control, one independent loop per joint and no model: proportional, integral with
//! back-calculation anti-windup, a filtered derivative of the position error, and an optional feedforward of the
//! desired velocity (the paper's PIDF, the F feeding the desired velocity forward).
//!
//! Per joint, with `e = q_d − q` at the sampling instants `k` ([`PidLoop`], run for every joint by [`Pid`]):
//!
//! ```text
//! v_k = K_p e_k + I_k + D_k + K_f q̇_d,k,     u_k = clamp(v_k, ±u_max)
//! I_{k+1} = I_k + dt K_i e_k + min(dt / T_t, 1) (u_k − v_k)        (back-calculation: unwinds while saturated)
//! ```
//!
//! and the derivative `K_d s / (1 + T_f s)` of the error in one of two discrete forms ([`Discretization`]):
//!
//! ```text
//! backward Euler:   D_k = (T_f D_{k−1} + K_d (e_k − e_{k−1})) / (T_f + dt),     e_{−1} = e_0 (no kick)
//! step equivalent:  D_k = p D_{k−1} + (K_d / T_f) (e_k − e_{k−1}),  p = e^{−dt/T_f},   e_{−1} = 0 (from rest)
//! ```
//!
//! The derivative acts on the measured positions, as an encoder-based loop does. Backward Euler (the default of
//! [`PidGains::pid`]) starts without a derivative kick. The step-equivalent (zero-order-hold) form keeps the samples
//! of the continuous controller's step response and starts from rest, so that, below the output limit, the loop is
//! exactly the transfer function of [`PidGains::transfer_function`]:
//!
//! ```text
//! C(z) = K_p + K_i dt z⁻¹/(1 − z⁻¹) + g (1 − z⁻¹)/(1 − p z⁻¹)
//!      = (q₀ + q₁ z⁻¹ + q₂ z⁻²) / (1 − (1 + p) z⁻¹ + p z⁻²)
//! q₀ = K_p + g,   q₁ = K_i dt − (1 + p) K_p − 2 g,   q₂ = p K_p − p K_i dt + g
//! ```
//!
//! with `g = K_d/T_f`, `p = e^{−dt/T_f}` (step equivalent) or `g = K_d/(T_f + dt)`, `p = T_f/(T_f + dt)` (backward
//! Euler), i.e. `u(k) = (1 + p) u(k−1) − p u(k−2) + q₀ e(k) + q₁ e(k−1) + q₂ e(k−2)`, plus `K_f q̇_d(k)`. This is the
//! form a PIDF designed for an identified plant is implemented in (`symdyn_ident::joint::pidf`).

use crate::error::ControlError;
use crate::{Controller, Measurement, Reference};

/// How the derivative filter `K_d s / (1 + T_f s)` becomes a difference equation (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Discretization {
    /// Backward Euler, `s → (1 − z⁻¹)/dt`; the first step takes `e_{−1} = e_0` (no derivative kick).
    BackwardEuler,
    /// The step-equivalent (zero-order-hold) form, `(1 − z⁻¹) Z{C(s)/s}`: the controller's step response is exact at
    /// the sampling instants. Starts from rest (`e_{−1} = 0`); needs `T_f > 0` when `K_d ≠ 0`.
    StepEquivalent,
}

/// The gains of one joint's PID(F) loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PidGains {
    /// Proportional gain `K_p` (N·m/rad or N/m), non-negative.
    pub kp: f64,
    /// Integral gain `K_i` (N·m/(rad·s)), non-negative; 0 switches the integrator off.
    pub ki: f64,
    /// Derivative gain `K_d` (N·m·s/rad), any sign: a negative `K_d` is a lag, what a PIDF in series form becomes
    /// when its derivative zero lies above the filter pole (or there is none).
    pub kd: f64,
    /// Time constant `T_f` (s) of the derivative filter, non-negative (0: unfiltered difference, backward Euler
    /// only).
    pub derivative_time_constant: f64,
    /// Feedforward gain `K_f` of the desired velocity (N·m·s/rad), any sign; 0 for plain PID.
    pub velocity_feedforward: f64,
    /// Output limit `u_max` (N·m or N), positive; `f64::INFINITY` for none.
    pub output_limit: f64,
    /// Time constant `T_t` (s) of the anti-windup back-calculation, positive.
    pub tracking_time_constant: f64,
    /// The discrete form of the derivative filter and the start.
    pub discretization: Discretization,
}

impl PidGains {
    /// A PID loop with derivative filter `T_f = 5 ms`, no feedforward, no output limit, `T_t = 50 ms` and the
    /// backward-Euler derivative.
    pub fn pid(kp: f64, ki: f64, kd: f64) -> PidGains {
        PidGains {
            kp,
            ki,
            kd,
            derivative_time_constant: 0.005,
            velocity_feedforward: 0.0,
            output_limit: f64::INFINITY,
            tracking_time_constant: 0.05,
            discretization: Discretization::BackwardEuler,
        }
    }

    /// The step-equivalent PIDF `K_p + K_i/s + K_d s/(1 + T_f s)` with velocity feedforward `K_f`, no output limit
    /// (the form a designed PIDF is run in).
    pub fn step_equivalent(kp: f64, ki: f64, kd: f64, derivative_time_constant: f64, kf: f64) -> PidGains {
        PidGains {
            derivative_time_constant,
            velocity_feedforward: kf,
            discretization: Discretization::StepEquivalent,
            ..PidGains::pid(kp, ki, kd)
        }
    }

    /// Checks the gains; `joint` names the loop in the error.
    ///
    /// # Errors
    /// [`ControlError::BadJointGain`] naming the first gain that is not finite or out of its range (see the
    /// fields), or a step-equivalent derivative without a filter.
    pub fn validate(&self, joint: &str) -> Result<(), ControlError> {
        let g = self;
        let checks = [
            ("kp", g.kp, g.kp >= 0.0, "non-negative and finite"),
            ("ki", g.ki, g.ki >= 0.0, "non-negative and finite"),
            ("kd", g.kd, true, "finite"),
            (
                "derivative_time_constant",
                g.derivative_time_constant,
                g.derivative_time_constant >= 0.0,
                "non-negative and finite",
            ),
            ("velocity_feedforward", g.velocity_feedforward, true, "finite"),
            ("tracking_time_constant", g.tracking_time_constant, g.tracking_time_constant > 0.0, "positive and finite"),
        ];
        for (gain, value, ok, requirement) in checks {
            if !(ok && value.is_finite()) {
                return Err(ControlError::BadJointGain { gain, joint: joint.to_string(), value, requirement });
            }
        }
        if g.output_limit.is_nan() || g.output_limit <= 0.0 {
            return Err(ControlError::BadJointGain {
                gain: "output_limit",
                joint: joint.to_string(),
                value: g.output_limit,
                requirement: "positive (infinite for no limit)",
            });
        }
        if g.discretization == Discretization::StepEquivalent && g.kd != 0.0 && g.derivative_time_constant == 0.0 {
            return Err(ControlError::BadJointGain {
                gain: "derivative_time_constant",
                joint: joint.to_string(),
                value: g.derivative_time_constant,
                requirement: "positive for a step-equivalent derivative",
            });
        }
        Ok(())
    }

    /// The pole `p` and the gain `g` of the discrete derivative `g (1 − z⁻¹)/(1 − p z⁻¹)` for the period `dt`.
    fn derivative_filter(&self, dt: f64) -> (f64, f64) {
        let tf = self.derivative_time_constant;
        match self.discretization {
            Discretization::BackwardEuler => (tf / (tf + dt), self.kd / (tf + dt)),
            // Without a derivative there is no filter (and T_f = 0 is then allowed): nothing to divide.
            Discretization::StepEquivalent if tf == 0.0 => (0.0, 0.0),
            Discretization::StepEquivalent => ((-dt / tf).exp(), self.kd / tf),
        }
    }

    /// The loop's feedback part below the output limit as a transfer function in `z⁻¹` for the period `dt` (see
    /// the module documentation); the velocity feedforward is the separate path `K_f q̇_d`. For valid gains
    /// ([`PidGains::validate`]) and a positive `dt` every coefficient is finite. A step-equivalent loop from rest is
    /// exactly this transfer function; a backward-Euler one too when the error starts at 0 (it takes
    /// `e_{−1} = e_0`).
    pub fn transfer_function(&self, dt: f64) -> PidTransferFunction {
        let (p, g) = self.derivative_filter(dt);
        let (kp, ki) = (self.kp, self.ki);
        PidTransferFunction {
            num: [kp + g, ki * dt - (1.0 + p) * kp - 2.0 * g, p * kp - p * ki * dt + g],
            den: [1.0, -(1.0 + p), p],
            ts: dt,
        }
    }
}

/// A PID loop's feedback part as a discrete transfer function `(num₀ + num₁ z⁻¹ + num₂ z⁻²) / (den₀ + den₁ z⁻¹ +
/// den₂ z⁻²)` from the position error to the output ([`PidGains::transfer_function`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PidTransferFunction {
    /// `q₀, q₁, q₂` (coefficients of `z⁰, z⁻¹, z⁻²`).
    pub num: [f64; 3],
    /// `1, −(1 + p), p`.
    pub den: [f64; 3],
    /// Sampling period (s).
    pub ts: f64,
}

/// One joint's PID(F) loop: its gains and the state of its difference equation (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct PidLoop {
    gains: PidGains,
    integral: f64,
    derivative: f64,
    previous_error: Option<f64>,
}

impl PidLoop {
    /// The loop at rest with `gains`, checked ([`PidGains::validate`]; the loop is named joint 1 in errors).
    pub fn new(gains: PidGains) -> Result<PidLoop, ControlError> {
        gains.validate("1")?;
        Ok(PidLoop::unchecked(gains))
    }

    fn unchecked(gains: PidGains) -> PidLoop {
        PidLoop { gains, integral: 0.0, derivative: 0.0, previous_error: None }
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }
    /// The integrator state `I` (N·m).
    pub fn integral(&self) -> f64 {
        self.integral
    }
    /// Clears the integrator and the derivative filter.
    pub fn reset(&mut self) {
        *self = PidLoop::unchecked(self.gains);
    }

    /// One sampling step of period `dt`: the output for the position error `error = q_d − q` and the desired
    /// velocity. A `dt` that is not positive and finite leaves the state unchanged.
    pub fn step(&mut self, dt: f64, error: f64, desired_velocity: f64) -> f64 {
        let g = &self.gains;
        let step_ok = dt > 0.0 && dt.is_finite();
        if step_ok {
            let previous = match (self.previous_error, g.discretization) {
                (Some(e), _) => e,
                (None, Discretization::BackwardEuler) => error,
                (None, Discretization::StepEquivalent) => 0.0,
            };
            self.derivative = match g.discretization {
                Discretization::BackwardEuler => {
                    let denominator = g.derivative_time_constant + dt;
                    (g.derivative_time_constant * self.derivative + g.kd * (error - previous)) / denominator
                }
                Discretization::StepEquivalent => {
                    let (p, gain) = g.derivative_filter(dt);
                    p * self.derivative + gain * (error - previous)
                }
            };
        }
        let unsaturated = g.kp * error + self.integral + self.derivative + g.velocity_feedforward * desired_velocity;
        let u = unsaturated.clamp(-g.output_limit, g.output_limit);
        if step_ok {
            if g.ki > 0.0 {
                // The unwinding gain dt/T_t is capped at 1 so that a T_t shorter than the period cannot overshoot.
                let unwind = (dt / g.tracking_time_constant).min(1.0);
                self.integral += dt * g.ki * error + unwind * (u - unsaturated);
            }
            self.previous_error = Some(error);
        }
        u
    }
}

/// Decentralized PID(F) controller for `N` joints: one [`PidLoop`] per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid<const N: usize> {
    loops: [PidLoop; N],
}

impl<const N: usize> Pid<N> {
    /// The controller with one set of gains per joint (joints are named by their number from 1 in errors).
    pub fn new(gains: [PidGains; N]) -> Result<Pid<N>, ControlError> {
        for (j, g) in gains.iter().enumerate() {
            g.validate(&(j + 1).to_string())?;
        }
        Ok(Pid { loops: gains.map(PidLoop::unchecked) })
    }

    /// The gains per joint.
    pub fn gains(&self) -> [PidGains; N] {
        std::array::from_fn(|j| self.loops[j].gains)
    }
    /// The integrator states `I` (N·m).
    pub fn integral(&self) -> [f64; N] {
        std::array::from_fn(|j| self.loops[j].integral)
    }
    /// The loops per joint.
    pub fn loops(&self) -> &[PidLoop; N] {
        &self.loops
    }
    /// Clears the integrators and the derivative filters.
    pub fn reset(&mut self) {
        self.loops.iter_mut().for_each(PidLoop::reset);
    }
}

impl<const N: usize> Controller<N> for Pid<N> {
    fn step(&mut self, _t: f64, dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N] {
        std::array::from_fn(|j| self.loops[j].step(dt, reference.q[j] - measured.q[j], reference.qd[j]))
    }
}
