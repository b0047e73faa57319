//! The zero-order-hold continuous equivalent of a discrete transfer function given by its coefficients in `z⁻¹`,
//! `G(z) = (b₀ + b₁z⁻¹ + … + b_k z⁻ᵏ) / (a₀ + a₁z⁻¹ + … + a_n z⁻ⁿ)`, mapped exactly onto an [`ArxModel`] (whose
//! numerator has no `z⁰` term) for [`d2c`]:
//!
//! - the denominator is divided by `a₀`, and trailing zeros of the numerator carry nothing;
//! - leading zeros `b₀ = … = b_d = 0` are a delay of `d` samples (the paper's eq. 9 is written with `b₀ = 0`, which
//!   is no delay at all); the delay becomes the dead time `d·ts`, and a lone `b z^{−(d+1)}` over `1` the hold of a
//!   gain with `d + 1` samples of dead time;
//! - a direct feedthrough `b₀ ≠ 0` is split off: `G(z) = b₀ + G'(z)` with the strictly proper
//!   `G'(z) = Σ (bᵢ − b₀aᵢ) z⁻ⁱ / A(z⁻¹)`. A constant gain is its own zero-order-hold equivalent, so the continuous
//!   model is `b₀ + G'(s)` with `G'(s)` from [`d2c`] — a proper (not strictly proper) `G(s)`.

use super::continuous::{ContinuousModel, d2c};
use crate::joint::arx::{ArxModel, IdentError};

/// The continuous equivalent of `num(z⁻¹)/den(z⁻¹)`, coefficients from `z⁰` on, sampled every `ts` seconds (see the
/// module documentation).
///
/// # Errors
/// [`IdentError::InvalidOption`] for an empty or zero-leading denominator, a zero numerator or a non-finite
/// coefficient; [`IdentError::BadPeriod`] and the errors of [`d2c`] (e.g. a negative real pole) for the model.
pub fn d2c_coefficients(num: &[f64], den: &[f64], ts: f64) -> Result<ContinuousModel, IdentError> {
    if let Some(v) = num.iter().chain(den).find(|v| !v.is_finite()) {
        return Err(IdentError::InvalidOption(format!("the transfer function has a non-finite coefficient ({v})")));
    }
    let lead = den.first().copied().unwrap_or(0.0);
    if lead == 0.0 {
        return Err(IdentError::InvalidOption(
            "the denominator must start with the z⁰ coefficient, which cannot be 0 (write 1,a1,a2,…)".into(),
        ));
    }
    let a: Vec<f64> = den[1..].iter().map(|v| v / lead).collect();
    let mut b: Vec<f64> = num.iter().map(|v| v / lead).collect();
    if b.iter().all(|&v| v == 0.0) {
        return Err(IdentError::InvalidOption(
            "the numerator is all zeros: the model has no continuous equivalent worth the name (G = 0)".into(),
        ));
    }
    // Trailing zeros of the numerator carry nothing.
    while b.last() == Some(&0.0) {
        b.pop();
    }
    let b0 = b[0];
    if b0 == 0.0 {
        // b₁ … : the first non-zero b is at z^{−(d+1)}.
        let first = b.iter().position(|&v| v != 0.0).unwrap_or(1);
        let delay = first - 1;
        if a.is_empty() && b.len() == first + 1 {
            // b z^{−(d+1)}: the zero-order hold of a gain with a dead time of d + 1 samples.
            return Ok(ContinuousModel { num: vec![b[first]], den: vec![1.0], dead_time: (delay + 1) as f64 * ts });
        }
        return d2c(&ArxModel { a, b: b[first..].to_vec(), delay, ts });
    }
    // Direct feedthrough: G = b0 + G' with G' = Σ (bᵢ − b0 aᵢ) z⁻ⁱ / A.
    let n = a.len().max(b.len() - 1);
    let coefficient = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let b_rest: Vec<f64> = (1..=n).map(|i| coefficient(&b, i) - b0 * coefficient(&a, i - 1)).collect();
    if a.is_empty() && b_rest.iter().all(|&v| v == 0.0) {
        // A pure gain.
        return Ok(ContinuousModel { num: vec![b0], den: vec![1.0], dead_time: 0.0 });
    }
    let strictly_proper = if b_rest.iter().all(|&v| v == 0.0) {
        ContinuousModel { num: vec![0.0], den: vec![1.0], dead_time: 0.0 }
    } else {
        d2c(&ArxModel { a, b: b_rest, delay: 0, ts })?
    };
    // b0 + num/den = (b0·den + num)/den, num padded to den's length (highest first).
    let den_s = strictly_proper.den.clone();
    let mut num_s = vec![0.0; den_s.len()];
    for (i, v) in strictly_proper.num.iter().rev().take(den_s.len()).enumerate() {
        num_s[den_s.len() - 1 - i] += v;
    }
    for (k, d) in den_s.iter().enumerate() {
        num_s[k] += b0 * d;
    }
    Ok(ContinuousModel { num: num_s, den: den_s, dead_time: 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_delayed_gain_is_a_dead_time() {
        let c = d2c_coefficients(&[0.0, 0.0, 2.0], &[1.0], 0.01).expect("a delayed gain");
        assert_eq!((c.num, c.den), (vec![2.0], vec![1.0]));
        assert!((c.dead_time - 0.02).abs() < 1e-15, "{}", c.dead_time);
    }

    #[test]
    fn leading_zeros_are_the_arx_delay() {
        // 0.5 z⁻² / (1 − 0.5 z⁻¹) is the ARX model of delay 1 with b₁ = 0.5.
        let got = d2c_coefficients(&[0.0, 0.0, 0.5], &[2.0, -1.0], 0.01).expect("an equivalent");
        let want = d2c(&ArxModel { a: vec![-0.5], b: vec![0.25], delay: 1, ts: 0.01 }).expect("an equivalent");
        assert_eq!(got, want);
    }

    #[test]
    fn a_feedthrough_adds_its_gain_at_every_frequency() {
        // G(z) = (0.5 + 0.2 z⁻¹)/(2 − z⁻¹) = 0.25 + 0.225 z⁻¹/(1 − 0.5 z⁻¹).
        let got = d2c_coefficients(&[0.5, 0.2], &[2.0, -1.0], 0.01).expect("an equivalent");
        let part = d2c(&ArxModel { a: vec![-0.5], b: vec![0.225], delay: 0, ts: 0.01 }).expect("an equivalent");
        for w in [0.0, 1.0, 30.0, 300.0] {
            let want = part.frequency_response(w) + 0.25;
            assert!((got.frequency_response(w) - want).norm() < 1e-12, "at {w} rad/s");
        }
    }

    #[test]
    fn bad_coefficients_are_named() {
        let message = |num: &[f64], den: &[f64]| match d2c_coefficients(num, den, 0.01) {
            Err(IdentError::InvalidOption(m)) => m,
            other => format!("unexpected {other:?}"),
        };
        assert!(message(&[0.0, 1.0], &[0.0, 1.0]).contains("cannot be 0"));
        assert!(message(&[0.0, 1.0], &[]).contains("cannot be 0"));
        assert!(message(&[0.0, 0.0], &[1.0, 0.5]).contains("all zeros"));
        assert!(message(&[f64::NAN], &[1.0]).contains("non-finite"));
    }
}
