//! Decentralized PID(F) control, one independent loop per joint and no model: proportional, integral with
//! back-calculation anti-windup, a filtered derivative of the position error, and an optional feedforward of the
//! desired velocity (the paper's PIDF, the F feeding the desired velocity forward).
//!
//! Per joint, with `e = q_d − q` at the sampling instants `k`:
//!
//! ```text
//! D_k = (T_f D_{k−1} + K_d (e_k − e_{k−1})) / (T_f + dt)      (K_d s / (1 + T_f s), backward Euler; D_0 = 0)
//! v_k = K_p e_k + I_k + D_k + K_f q̇_d,k,     u_k = clamp(v_k, ±u_max)
//! I_{k+1} = I_k + dt K_i e_k + min(dt / T_t, 1) (u_k − v_k)        (back-calculation: unwinds while saturated)
//! ```
//!
//! The derivative acts on the measured positions, as an encoder-based loop does, and starts without a kick (the
//! first step takes `e_{−1} = e_0`).

use crate::error::ControlError;
use crate::{Controller, Measurement, Reference};

/// The gains of one joint's PID(F) loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain `K_p` (N·m/rad or N/m), non-negative.
    pub kp: f64,
    /// Integral gain `K_i` (N·m/(rad·s)), non-negative; 0 switches the integrator off.
    pub ki: f64,
    /// Derivative gain `K_d` (N·m·s/rad), non-negative.
    pub kd: f64,
    /// Time constant `T_f` (s) of the derivative filter, non-negative (0: unfiltered difference).
    pub derivative_time_constant: f64,
    /// Feedforward gain `K_f` of the desired velocity (N·m·s/rad), any sign; 0 for plain PID.
    pub velocity_feedforward: f64,
    /// Output limit `u_max` (N·m or N), positive; `f64::INFINITY` for none.
    pub output_limit: f64,
    /// Time constant `T_t` (s) of the anti-windup back-calculation, positive.
    pub tracking_time_constant: f64,
}

impl PidGains {
    /// A PID loop with derivative filter `T_f = 5 ms`, no feedforward, no output limit and `T_t = 50 ms`.
    pub fn pid(kp: f64, ki: f64, kd: f64) -> PidGains {
        PidGains {
            kp,
            ki,
            kd,
            derivative_time_constant: 0.005,
            velocity_feedforward: 0.0,
            output_limit: f64::INFINITY,
            tracking_time_constant: 0.05,
        }
    }
}

/// Decentralized PID(F) controller for `N` joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid<const N: usize> {
    gains: [PidGains; N],
    integral: [f64; N],
    derivative: [f64; N],
    previous_error: Option<[f64; N]>,
}

impl<const N: usize> Pid<N> {
    /// The controller with one set of gains per joint (joints are named by their number from 1 in errors).
    pub fn new(gains: [PidGains; N]) -> Result<Pid<N>, ControlError> {
        for (j, g) in gains.iter().enumerate() {
            let checks = [
                ("kp", g.kp, g.kp >= 0.0, "non-negative and finite"),
                ("ki", g.ki, g.ki >= 0.0, "non-negative and finite"),
                ("kd", g.kd, g.kd >= 0.0, "non-negative and finite"),
                (
                    "derivative_time_constant",
                    g.derivative_time_constant,
                    g.derivative_time_constant >= 0.0,
                    "non-negative and finite",
                ),
                ("velocity_feedforward", g.velocity_feedforward, true, "finite"),
                (
                    "tracking_time_constant",
                    g.tracking_time_constant,
                    g.tracking_time_constant > 0.0,
                    "positive and finite",
                ),
            ];
            for (gain, value, ok, requirement) in checks {
                if !(ok && value.is_finite()) {
                    return Err(ControlError::BadJointGain { gain, joint: (j + 1).to_string(), value, requirement });
                }
            }
            if g.output_limit.is_nan() || g.output_limit <= 0.0 {
                return Err(ControlError::BadJointGain {
                    gain: "output_limit",
                    joint: (j + 1).to_string(),
                    value: g.output_limit,
                    requirement: "positive (infinite for no limit)",
                });
            }
        }
        Ok(Pid { gains, integral: [0.0; N], derivative: [0.0; N], previous_error: None })
    }

    /// The gains per joint.
    pub fn gains(&self) -> &[PidGains; N] {
        &self.gains
    }
    /// The integrator states `I` (N·m).
    pub fn integral(&self) -> &[f64; N] {
        &self.integral
    }
    /// Clears the integrators and the derivative filters.
    pub fn reset(&mut self) {
        self.integral = [0.0; N];
        self.derivative = [0.0; N];
        self.previous_error = None;
    }
}

impl<const N: usize> Controller<N> for Pid<N> {
    fn step(&mut self, _t: f64, dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N] {
        let e: [f64; N] = std::array::from_fn(|j| reference.q[j] - measured.q[j]);
        let previous = self.previous_error.unwrap_or(e);
        let step_ok = dt > 0.0 && dt.is_finite();
        let mut u = [0.0; N];
        for j in 0..N {
            let g = &self.gains[j];
            if step_ok {
                let denominator = g.derivative_time_constant + dt;
                self.derivative[j] =
                    (g.derivative_time_constant * self.derivative[j] + g.kd * (e[j] - previous[j])) / denominator;
            }
            let unsaturated =
                g.kp * e[j] + self.integral[j] + self.derivative[j] + g.velocity_feedforward * reference.qd[j];
            u[j] = unsaturated.clamp(-g.output_limit, g.output_limit);
            if step_ok && g.ki > 0.0 {
                // The unwinding gain dt/T_t is capped at 1 so that a T_t shorter than the period cannot overshoot.
                let unwind = (dt / g.tracking_time_constant).min(1.0);
                self.integral[j] += dt * g.ki * e[j] + unwind * (u[j] - unsaturated);
            }
        }
        if step_ok {
            self.previous_error = Some(e);
        }
        u
    }
}
