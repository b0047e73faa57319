//! The paper's pole correction (Lantos 1993, section 2): "test the poles of the discrete time model … and correct
//! the pole in the neighborhood of z = 1 if it became numerically unstable".

use super::roots::poly_from_roots;
use crate::joint::arx::ArxModel;
use nalgebra::Complex;

/// A pole closer than this to `z = 1` is integrator-like: its correction keeps `B` unchanged.
const NEAR_ONE: f64 = 0.1;
/// The largest accepted margin.
const MAX_MARGIN: f64 = 0.9;

/// How a pole was corrected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CorrectionKind {
    /// An integrator-like pole (real and positive, or within 0.1 of `z = 1`) pulled inside; `B` is kept, so the
    /// static gain of the other factors — and with it the integrator gain `K` of the continuous equivalent — is
    /// unchanged.
    PulledInside,
    /// A pole away from `z = 1` (negative real, or a complex pair) reflected into the circle; `B` is scaled so that
    /// the static gain `G(1)` is unchanged.
    Reflected,
}

/// One corrected pole (a conjugate pair is reported once, by its member with positive imaginary part).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// The pole before the correction.
    pub from: Complex<f64>,
    /// The pole after it.
    pub to: Complex<f64>,
    /// True for a conjugate pair (both members moved alike).
    pub conjugate_pair: bool,
    /// Which rule applied.
    pub kind: CorrectionKind,
    /// The factor this correction applied to `B` (1 for [`CorrectionKind::PulledInside`]).
    pub gain_factor: f64,
}

/// Moves every pole on or outside the unit circle inside it; returns the corrected model and what moved.
///
/// A pole `p` with `|p| ≥ 1` goes to the same angle with modulus `min(1/|p|, 1 − margin)`: the reflection
/// `|z| → 1/|z|`, but at least `margin` inside the circle — so an integrator that drifted to `1.0003` lands at
/// `1 − margin` (not at `0.9997`, which would be a nearly unstable pole), a pole at `−1.2` at `−0.8333`, and a pole
/// exactly on the circle at `1 − margin`.
///
/// `A` is rebuilt with real coefficients from the corrected roots (conjugate pairs move together; the other poles
/// are kept). `B` is kept for an integrator-like pole ([`CorrectionKind::PulledInside`]: the static gain of the
/// other factors is what matters there, the model's own `G(1)` being near infinite) and scaled to keep the static
/// gain `G(1)` otherwise ([`CorrectionKind::Reflected`]). A model without unstable poles is returned unchanged.
///
/// `margin` is clamped to `[0, 0.9]` (NaN counts as 0). A model with non-finite coefficients is returned unchanged
/// with no corrections.
pub fn stabilize(model: &ArxModel, margin: f64) -> (ArxModel, Vec<Correction>) {
    let margin = if margin.is_nan() { 0.0 } else { margin.clamp(0.0, MAX_MARGIN) };
    if model.a.iter().chain(&model.b).any(|v| !v.is_finite()) {
        return (model.clone(), Vec::new());
    }
    let mut den = Vec::with_capacity(model.a.len() + 1);
    den.push(1.0);
    den.extend(model.a.iter().copied());
    let old = super::poles_of(&den);
    let mut new = Vec::with_capacity(old.len());
    let mut corrections = Vec::new();
    let mut gain = 1.0;
    for &p in &old {
        let r = p.norm();
        if r < 1.0 {
            new.push(p);
            continue;
        }
        if p.im < 0.0 {
            // The lower member of an unstable pair: it moves with the upper one (`poly_from_roots` takes the pair).
            continue;
        }
        let pair = p.im > 0.0;
        let radius = (1.0 / r).min(1.0 - margin);
        let to = if pair { p * (radius / r) } else { Complex::new(radius * p.re.signum(), 0.0) };
        let integrator_like = (p - 1.0).norm() <= NEAR_ONE || (!pair && p.re > 0.0);
        let (kind, factor) = if integrator_like {
            (CorrectionKind::PulledInside, 1.0)
        } else if pair {
            (CorrectionKind::Reflected, (1.0 - to).norm_sqr() / (1.0 - p).norm_sqr())
        } else {
            (CorrectionKind::Reflected, (1.0 - to.re) / (1.0 - p.re))
        };
        gain *= factor;
        corrections.push(Correction { from: p, to, conjugate_pair: pair, kind, gain_factor: factor });
        new.push(to);
    }
    if corrections.is_empty() {
        return (model.clone(), corrections);
    }
    let rebuilt = poly_from_roots(&new);
    let mut a: Vec<f64> = rebuilt[1..].to_vec();
    a.resize(model.a.len(), 0.0);
    let b = model.b.iter().map(|v| v * gain).collect();
    (ArxModel { a, b, delay: model.delay, ts: model.ts }, corrections)
}
