//! What the controller knows of a joint's drive from its description — the torque per ampere, the D/A converter
//! of the current set point, the current limit and the closed current loop's time constant — and the torque that
//! its command therefore becomes: the torque of the composite prediction
//! ([`super::SlotineLi::with_prediction_drives`]).
//!
//! A command `τ` becomes the current set point `i* = τ/(ν c₂)`, rounded to the nearest D/A code (codes
//! `−2^(bits−1) … 2^(bits−1) − 1` of `step` amperes) and clamped to the current limit: the controller knows the code
//! it sends, so it knows the torque `ν c₂ i*` it asks for, not only `τ`. The current loop then follows `i*` with
//! `i/i* = 1/(1 + T_a s)` (a PI loop that cancels the motor's electrical pole, with back-emf feed-forward), so the
//! joint torque lags the held set point by `T_a`. Through the prediction's low-pass `1/(1 + T s)` the held torque
//! `u` becomes, exactly over one period `dt` (state: the delivered torque `a` and the filtered torque `f`),
//!
//! ```text
//! a(dt) = u + (a − u) e^{−dt/T_a}
//! f(dt) = u + A e^{−dt/T_a} + (f − u − A) e^{−dt/T},    A = (a − u) T_a / (T_a − T)
//! ```
//!
//! (for `T_a = T`: `f(dt) = u + (f − u + (a − u) dt/T) e^{−dt/T}`; for `T_a = 0`: the plain hold, `a = u`).

/// A bipolar D/A converter's output for the set point `x`: the nearest of the codes `−2^(bits−1) … 2^(bits−1) − 1`
/// times `step`, and whether `x` was beyond the code range (saturated). The one rounding rule of the converters,
/// the simulator's (`symdyn_sim::DaConverter`) and the controller's model of them.
pub fn dac_output(x: f64, step: f64, bits: u32) -> (f64, bool) {
    let max_code = ((1u64 << (bits - 1)) - 1) as f64;
    let min_code = -((1u64 << (bits - 1)) as f64);
    let code = (x / step).round();
    (code.clamp(min_code, max_code) * step, code > max_code || code < min_code)
}

/// One joint's drive as the controller knows it (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictionDrive {
    /// `ν c₂`: joint torque per ampere of motor current (N m/A or N/A; negative when the motor turns the other way).
    pub torque_per_ampere: f64,
    /// The D/A converter's step (A); 0: no converter (the set point is the command itself).
    pub dac_step: f64,
    /// The D/A converter's resolution (bits, 1…31; unused without a converter).
    pub dac_bits: u32,
    /// The current limit (A) clamping the converted set point.
    pub current_limit: f64,
    /// The closed current loop's time constant `T_a = 1/ω_c` (s); 0: the current follows the set point at once.
    pub time_constant: f64,
}

impl PredictionDrive {
    /// The first setting out of range, as `(setting, value, requirement)`.
    pub(crate) fn first_bad_setting(&self) -> Option<(&'static str, f64, &'static str)> {
        let checks = [
            (
                "torque_per_ampere",
                self.torque_per_ampere,
                self.torque_per_ampere.is_finite() && self.torque_per_ampere != 0.0,
                "finite and nonzero",
            ),
            ("dac_step", self.dac_step, self.dac_step.is_finite() && self.dac_step >= 0.0, "non-negative and finite"),
            ("dac_bits", self.dac_bits as f64, (1..=31).contains(&self.dac_bits), "1…31"),
            (
                "current_limit",
                self.current_limit,
                !self.current_limit.is_nan() && self.current_limit > 0.0,
                "positive (infinite: no limit)",
            ),
            (
                "time_constant",
                self.time_constant,
                self.time_constant.is_finite() && self.time_constant >= 0.0,
                "non-negative and finite",
            ),
        ];
        checks.into_iter().find(|(_, _, ok, _)| !ok).map(|(s, v, _, r)| (s, v, r))
    }

    /// The torque the drive is asked for when the controller commands `torque`: the converted, clamped set point
    /// times the torque per ampere.
    pub fn set_point_torque(&self, torque: f64) -> f64 {
        let current = torque / self.torque_per_ampere;
        let converted = if self.dac_step > 0.0 { dac_output(current, self.dac_step, self.dac_bits).0 } else { current };
        converted.clamp(-self.current_limit, self.current_limit) * self.torque_per_ampere
    }

    /// One period `dt` of the delivered torque `delivered` and its low-pass `filtered` (time constant
    /// `filter_time_constant`) under the held set-point torque `held` (see the module docs).
    pub(crate) fn advance(
        &self,
        dt: f64,
        filter_time_constant: f64,
        held: f64,
        delivered: &mut f64,
        filtered: &mut f64,
    ) {
        let (t_a, t) = (self.time_constant, filter_time_constant);
        let ef = (-dt / t).exp();
        let (d0, g0) = (*delivered - held, *filtered - held);
        if t_a <= 0.0 {
            *delivered = held;
            *filtered = held + g0 * ef;
            return;
        }
        let ea = (-dt / t_a).exp();
        let g = if (t_a - t).abs() <= 1e-9 * t {
            (g0 + d0 * dt / t) * ef
        } else {
            let a = d0 * t_a / (t_a - t);
            a * ea + (g0 - a) * ef
        };
        *delivered = held + d0 * ea;
        *filtered = held + g;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(time_constant: f64) -> PredictionDrive {
        PredictionDrive { torque_per_ampere: -2.0, dac_step: 0.01, dac_bits: 8, current_limit: 1.0, time_constant }
    }

    #[test]
    fn the_set_point_is_the_dac_code_clamped_to_the_current_limit() {
        let d = drive(0.0);
        // −2 N m/A: 0.1234 N m asks −0.0617 A, code −6 (−0.06 A), 0.12 N m.
        assert!((d.set_point_torque(0.1234) - 0.12).abs() < 1e-12, "{}", d.set_point_torque(0.1234));
        // Beyond the current limit (1 A = 2 N m), and beyond the codes: −5 N m asks 2.5 A, code 127 (1.27 A),
        // −2.54 N m; 5 N m asks −2.5 A, code −128 (−1.28 A), 2.56 N m.
        assert_eq!(d.set_point_torque(5.0), -2.0 * -1.0);
        let wide = PredictionDrive { current_limit: 10.0, ..d };
        assert!((wide.set_point_torque(-5.0) + 2.54).abs() < 1e-12, "{}", wide.set_point_torque(-5.0));
        assert!((wide.set_point_torque(5.0) - 2.56).abs() < 1e-12, "{}", wide.set_point_torque(5.0));
        assert!(drive(0.0).first_bad_setting().is_none());
        assert_eq!(PredictionDrive { dac_bits: 0, ..d }.first_bad_setting().map(|b| b.0), Some("dac_bits"));
    }

    #[test]
    fn the_cascade_over_a_period_matches_fine_steps() {
        // The exact step against 10⁵ Euler substeps of ȧ = (u − a)/T_a, ḟ = (a − f)/T, also at T_a = T.
        for (t_a, t) in [(1.6e-4, 0.05), (0.01, 0.01), (0.02, 0.005)] {
            let d = drive(t_a);
            let (dt, u) = (0.005, 1.5);
            let (mut a, mut f) = (0.3, -0.2);
            d.advance(dt, t, u, &mut a, &mut f);
            let (mut a2, mut f2) = (0.3, -0.2);
            let n = 100_000;
            let h = dt / n as f64;
            for _ in 0..n {
                let (da, df) = ((u - a2) / t_a, (a2 - f2) / t);
                a2 += h * da;
                f2 += h * df;
            }
            assert!((a - a2).abs() < 5e-4 && (f - f2).abs() < 5e-4, "T_a {t_a}: {a} {f} against {a2} {f2}");
        }
    }
}
