//! Linear model tools (Lantos 1993, section 2): poles, zeros and stability of an ARX model, the paper's correction
//! of a pole that drifted out of the unit circle ([`stabilize`]), and the zero-order-hold conversions between the
//! discrete model and its continuous equivalent ([`d2c`], [`c2d`]; [`d2c_coefficients`] for a transfer function
//! given by its coefficients) with the factorized continuous form of the paper's eq. 10
//! ([`ContinuousModel::factorized`]).
//!
//! # Conventions
//!
//! An [`ArxModel`] `A(z⁻¹) y = B(z⁻¹) z⁻ᵈ x` is, as a transfer function in `z` (with `m` the order),
//!
//! ```text
//! G(z) = z⁻ᵈ · (b₁ zᵐ⁻¹ + b₂ zᵐ⁻² + … + b_m) / (zᵐ + a₁ zᵐ⁻¹ + … + a_m)
//! ```
//!
//! [`poles`] are the roots of the denominator and [`zeros`] those of the numerator; the delay's `d` poles at
//! `z = 0` belong to neither list — the delay is kept as a dead time `d·ts` in the continuous equivalent, not as
//! dynamics. Polynomial coefficients are always **highest power first**.

mod continuous;
mod logm;
mod roots;
mod stabilize;
mod transfer;

pub use continuous::{ContinuousModel, Factorized, FirstOrder, SecondOrder, c2d, d2c};
pub use roots::{poly_from_roots, polyval, roots};
pub use stabilize::{Correction, CorrectionKind, stabilize};
pub use transfer::d2c_coefficients;

use crate::joint::arx::ArxModel;
use nalgebra::Complex;

/// The default rate (rad/s) below which a real pole of the continuous equivalent of a model sampled every `ts`
/// seconds counts as an integrator for its gain ([`ContinuousModel::with_integrators`]): `10⁻³/ts`, the pole of a
/// discrete pole within 0.1 % of `z = 1`.
pub fn default_integrator_rate(ts: f64) -> f64 {
    1e-3 / ts
}

/// The denominator `zⁿ + a₁ zⁿ⁻¹ + … + a_n` and numerator `b₁ zⁿ⁻¹ + … + b_n` of `G(z)` (without the delay), both
/// highest first, with `n = max(len a, len b)` (the shorter list padded with zeros at the end).
pub fn polynomials(model: &ArxModel) -> (Vec<f64>, Vec<f64>) {
    let n = model.a.len().max(model.b.len());
    let mut den = Vec::with_capacity(n + 1);
    den.push(1.0);
    den.extend(model.a.iter().copied());
    den.resize(n + 1, 0.0);
    let mut num = model.b.clone();
    num.resize(n, 0.0);
    (den, num)
}

/// The poles of the model: the roots of `zᵐ + a₁ zᵐ⁻¹ + … + a_m` (see the [module conventions](self); a `b` list
/// longer than `a` adds poles at `z = 0`, the delay adds none).
///
/// Integrators are recognised exactly: while the polynomial vanishes at `z = 1` to rounding precision
/// (`|A(1)| ≤ 16 n ε Σ|aᵢ|`) the factor `z − 1` is divided out and the pole reported as exactly `1.0`, so that the
/// continuous equivalent gets an exact `s = 0`. Order and form as in [`roots`] (descending modulus, conjugate pairs
/// exact).
pub fn poles(model: &ArxModel) -> Vec<Complex<f64>> {
    poles_of(&polynomials(model).0)
}

/// The roots of a monic polynomial with exact `z = 1` roots split off first (see [`poles`]).
pub(crate) fn poles_of(den: &[f64]) -> Vec<Complex<f64>> {
    let (ones, rest) = split_unit_roots(den);
    let mut p = roots(&rest);
    p.extend(std::iter::repeat_n(Complex::new(1.0, 0.0), ones));
    roots::sort_roots(&mut p);
    p
}

/// Divides `z − 1` out of `p` (highest first) while `p(1)` is zero to rounding precision; returns the count and the
/// quotient.
pub(crate) fn split_unit_roots(p: &[f64]) -> (usize, Vec<f64>) {
    let mut q = p.to_vec();
    let mut count = 0;
    while q.len() > 1 && q.iter().all(|c| c.is_finite()) {
        let at_one: f64 = q.iter().sum();
        let scale: f64 = q.iter().map(|c| c.abs()).sum();
        if at_one.abs() > 16.0 * q.len() as f64 * f64::EPSILON * scale {
            break;
        }
        // Synthetic division by (z − 1); the remainder is the rounding-level `at_one`.
        let mut r = Vec::with_capacity(q.len() - 1);
        let mut acc = 0.0;
        for c in &q[..q.len() - 1] {
            acc += c;
            r.push(acc);
        }
        q = r;
        count += 1;
    }
    (count, q)
}

/// The zeros of the model: the roots of `b₁ zᵐ⁻¹ + … + b_m` (an `a` list longer than `b` adds zeros at `z = 0`).
///
/// A leading `b₁ = 0` lowers the degree (one zero fewer — a zero at infinity, equivalent to one more sample of
/// delay); the delay `z⁻ᵈ` itself contributes `d` poles at the origin and no zeros, and is listed by neither
/// [`poles`] nor `zeros`. Order and form as in [`roots`].
pub fn zeros(model: &ArxModel) -> Vec<Complex<f64>> {
    roots(&polynomials(model).1)
}

/// True when every pole lies strictly inside the unit circle (false for non-finite coefficients).
pub fn is_stable(model: &ArxModel) -> bool {
    let p = poles(model);
    p.iter().all(|z| z.norm() < 1.0)
}
