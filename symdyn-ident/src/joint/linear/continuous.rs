//! Zero-order-hold equivalents: the continuous model of a discrete one ([`d2c`], by the matrix logarithm) and the
//! discrete model of a continuous one ([`c2d`], by the matrix exponential), and the factorized continuous form of the
//! paper's eq. 10 ([`ContinuousModel::factorized`]).
//!
//! Both conversions work on the controllable canonical state space of the transfer function in a **dimensionless
//! time** `w = s·ts` (one sample is one time unit), which keeps the matrices well scaled whatever `ts` is:
//! `ẋ = A x + B u`, `y = C x` sampled with a zero-order hold gives
//!
//! ```text
//! exp([[A, B], [0, 0]]) = [[Φ, Γ], [0, 1]],     x(k+1) = Φ x(k) + Γ u(k),   y = C x
//! ```
//!
//! so [`c2d`] takes the exponential of the augmented matrix and [`d2c`] its principal logarithm (inverse scaling and
//! squaring). The transfer function of a state space `(F, g, C)` is read off by its Markov parameters
//! `h_i = C Fⁱ g`: with `α` the characteristic polynomial of `F` (monic, highest first) the numerator coefficients
//! are `n_k = Σ_{j=0}^{k} α_j h_{k−j}` (Cayley–Hamilton). The characteristic polynomial itself is built from the
//! exactly mapped poles `z = e^{s ts}` (`s = ln z / ts`), so an integrator `z = 1` gives exactly `s = 0` and back.

use super::logm::logm;
use super::roots::{poly_from_roots, polyval, roots, sort_roots};
use super::{poles_of, polynomials};
use crate::joint::arx::{ArxModel, IdentError};
use nalgebra::{Complex, DMatrix, DVector};

/// Leading numerator coefficients below this fraction of the largest one (in dimensionless time) are rounding
/// residue of a relative degree above one and are dropped (a zero beyond `10⁹/ts` rad/s).
const NUM_NEGLIGIBLE: f64 = 1e-9;
/// A pole with negative real part and `|Im z| ≤` this `· |z|` counts as a negative real pole.
const NEGATIVE_REAL_TOL: f64 = 1e-9;
/// A fractional dead time below this fraction of a sample is rounded to whole samples.
const DELAY_TOL: f64 = 1e-9;

/// A continuous-time transfer function with dead time: `G(s) = e^{−s·dead_time} · num(s) / den(s)`.
///
/// Both polynomials have their coefficients in `s` **highest power first**: `num = [n₀, n₁, …]` is
/// `n₀ sᵏ + n₁ sᵏ⁻¹ + …`. [`d2c`] returns a monic `den`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContinuousModel {
    /// Numerator coefficients in `s`, highest power first.
    pub num: Vec<f64>,
    /// Denominator coefficients in `s`, highest power first.
    pub den: Vec<f64>,
    /// Dead time (s), `≥ 0`.
    pub dead_time: f64,
}

/// A real pole or zero `p` as the factor `(1 − s/p)`, i.e. `(1 + T s)` for `p = −1/T < 0` and `(1 − T s)` for
/// `p = 1/T > 0`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FirstOrder {
    /// The time constant `T = 1/|p|` (s).
    pub t: f64,
    /// The root `p` (rad/s); positive means the right half-plane (unstable pole, non-minimum-phase zero).
    pub root: f64,
}

/// A complex pair `p, p̄` as the factor `(1 + 2 D T s + T² s²)` with `T = 1/|p|` and `D = −Re p / |p|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// `T = 1/ω₀` (s), `ω₀ = |p|` the natural frequency.
    pub t: f64,
    /// The damping `D` (negative in the right half-plane).
    pub damping: f64,
    /// The member of the pair with positive imaginary part (rad/s).
    pub root: Complex<f64>,
}

/// The factorized form of the paper's eq. 10:
///
/// ```text
/// G(s) = K · Π(1 ± T_zi s) Π(1 + 2 D_zj T_zj s + T_zj² s²) / ( sᵏ Π(1 ± T_i s) Π(1 + 2 D_j T_j s + T_j² s²) ) · e^{−s τ}
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Factorized {
    /// `K = lim_{s→0} sᵏ G(s)` (the DC gain when `k = 0`).
    pub gain: f64,
    /// `k`: the poles at `s = 0` less the zeros at `s = 0` (negative for a differentiator).
    pub integrators: i32,
    /// The real poles other than `s = 0`, by descending time constant.
    pub time_constants: Vec<FirstOrder>,
    /// The complex pole pairs, by descending `T`.
    pub second_order: Vec<SecondOrder>,
    /// The real zeros other than `s = 0`, by descending time constant.
    pub zero_time_constants: Vec<FirstOrder>,
    /// The complex zero pairs, by descending `T`.
    pub zero_second_order: Vec<SecondOrder>,
    /// The dead time `τ` (s).
    pub dead_time: f64,
}

impl ContinuousModel {
    /// The poles (roots of `den`; order and form as in [`roots`]). Exact trailing zero coefficients give poles
    /// exactly at `s = 0`.
    pub fn poles(&self) -> Vec<Complex<f64>> {
        roots(&self.den)
    }

    /// The zeros (roots of `num`; order and form as in [`roots`]).
    pub fn zeros(&self) -> Vec<Complex<f64>> {
        roots(&self.num)
    }

    /// The number of integrators `k`: poles at exactly `s = 0` less zeros at exactly `s = 0`.
    pub fn integrators(&self) -> i32 {
        trailing_zeros(&self.den) as i32 - trailing_zeros(&self.num) as i32
    }

    /// The paper's `K`: `lim_{s→0} sᵏ G(s)` with `k` = [`Self::integrators`] — the coefficient of the lowest power
    /// of `s` in `num` over that in `den`; the DC gain `G(0)` when there is no integrator. 0 for a zero numerator,
    /// NaN for a zero denominator.
    pub fn gain(&self) -> f64 {
        let lowest = |p: &[f64]| p.iter().rev().find(|&&c| c != 0.0).copied();
        match (lowest(&self.num), lowest(&self.den)) {
            (None, Some(_)) => 0.0,
            (Some(n), Some(d)) => n / d,
            (_, None) => f64::NAN,
        }
    }

    /// `G(s)` at a complex point, dead time included.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        polyval(&self.num, s) / polyval(&self.den, s) * (-s * self.dead_time).exp()
    }

    /// The frequency response `G(jω)` (ω in rad/s), dead time included.
    pub fn frequency_response(&self, omega: f64) -> Complex<f64> {
        self.eval(Complex::new(0.0, omega))
    }

    /// The factorized form (see [`Factorized`]): gain, integrators, real time constants and second-order factors of
    /// the poles and of the zeros.
    ///
    /// Only poles and zeros at exactly `s = 0` count as integrators (or differentiators); [`d2c`] gives that for a
    /// discrete pole at `z = 1` (see [`super::poles`]). A slow pole that is only *nearly* an integrator — such as the
    /// one of the paper's eq. 9 — appears as a long time constant; use [`Self::with_integrators`] to treat it as
    /// one, as the paper's eq. 10 does.
    pub fn factorized(&self) -> Factorized {
        let (time_constants, second_order) = factors(&self.poles());
        let (zero_time_constants, zero_second_order) = factors(&self.zeros());
        Factorized {
            gain: self.gain(),
            integrators: self.integrators(),
            time_constants,
            second_order,
            zero_time_constants,
            zero_second_order,
            dead_time: self.dead_time,
        }
    }

    /// The model with every real pole `p` of `|p| ≤ max_rate` (rad/s) replaced by `s = 0`: the factor `s − p`
    /// becomes `s`, i.e. `(1 + T s)` with a long `T` becomes `T s`, and the gain of the other factors is kept. This is
    /// how the paper's eq. 10 writes the slow pole of eq. 9 (at about −0.22 rad/s) as an integrator.
    ///
    /// Returns the model and the poles replaced. Pole pairs and zeros are never changed.
    pub fn with_integrators(&self, max_rate: f64) -> (ContinuousModel, Vec<f64>) {
        let poles = self.poles();
        let lead = self.den.iter().find(|&&c| c != 0.0).copied().unwrap_or(1.0);
        let mut replaced = Vec::new();
        let mut kept = Vec::with_capacity(poles.len());
        for p in poles {
            if p.im == 0.0 && p.re != 0.0 && p.re.abs() <= max_rate {
                replaced.push(p.re);
                kept.push(Complex::new(0.0, 0.0));
            } else {
                kept.push(p);
            }
        }
        if replaced.is_empty() {
            return (self.clone(), replaced);
        }
        let den = poly_from_roots(&kept).iter().map(|c| c * lead).collect();
        (ContinuousModel { num: self.num.clone(), den, dead_time: self.dead_time }, replaced)
    }
}

/// Number of exact zero coefficients at the low end (after dropping leading zeros).
fn trailing_zeros(p: &[f64]) -> usize {
    match p.iter().position(|&c| c != 0.0) {
        None => 0,
        Some(first) => p[first..].iter().rev().take_while(|&&c| c == 0.0).count(),
    }
}

/// The first- and second-order factors of the roots other than `s = 0`, by descending time constant.
fn factors(r: &[Complex<f64>]) -> (Vec<FirstOrder>, Vec<SecondOrder>) {
    let mut first = Vec::new();
    let mut second = Vec::new();
    for z in r {
        if z.re == 0.0 && z.im == 0.0 {
            continue;
        }
        if z.im == 0.0 {
            first.push(FirstOrder { t: 1.0 / z.re.abs(), root: z.re });
        } else if z.im > 0.0 {
            let w0 = z.norm();
            second.push(SecondOrder { t: 1.0 / w0, damping: -z.re / w0, root: *z });
        }
    }
    first.sort_by(|a, b| b.t.total_cmp(&a.t));
    second.sort_by(|a, b| b.t.total_cmp(&a.t));
    (first, second)
}

fn invalid(msg: String) -> IdentError {
    IdentError::InvalidOption(msg)
}

fn check_period(ts: f64) -> Result<(), IdentError> {
    if ts.is_finite() && ts > 0.0 { Ok(()) } else { Err(IdentError::BadPeriod { ts }) }
}

/// The controllable canonical form of `num(w)/den(w)` (`den` monic of degree `n`, `num` of length `n`, both highest
/// first), augmented for the zero-order hold: the `(n+1)×(n+1)` matrix `[[A, B], [0, 0]]`.
fn augmented_companion(den: &[f64]) -> DMatrix<f64> {
    let n = den.len() - 1;
    let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
    for j in 0..n {
        m[(0, j)] = -den[j + 1];
    }
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    m[(0, n)] = 1.0;
    m
}

/// The numerator (highest first, length `n`) of `C (xI − F)⁻¹ g` given the characteristic polynomial `alpha` of `F`
/// (monic, length `n + 1`): `n_k = Σ_{j=0}^{k} α_j C F^{k−j} g`.
fn markov_numerator(f: &DMatrix<f64>, g: &DVector<f64>, c: &[f64], alpha: &[f64]) -> Vec<f64> {
    let n = f.nrows();
    let cv = DVector::from_column_slice(c);
    let mut h = Vec::with_capacity(n);
    let mut v = g.clone();
    for _ in 0..n {
        h.push(cv.dot(&v));
        v = f * v;
    }
    (0..n).map(|k| (0..=k).map(|j| alpha[j] * h[k - j]).sum()).collect()
}

/// The zero-order-hold continuous equivalent of a discrete model.
///
/// `G(z)` → controllable canonical `(Φ, Γ, C)` → `[[A, B], [0, 0]]·ts = log [[Φ, Γ], [0, 1]]` (principal matrix
/// logarithm) → `G(s) = C (sI − A)⁻¹ B`, with `den` monic, built from the poles `s = ln z / ts` (an integrator
/// `z = 1`, recognised as in [`super::poles`], gives exactly `s = 0`), and the delay as the dead time `d·ts` — not as
/// a rational factor. The numerator's leading coefficients that are rounding residue (below `10⁻⁹` of the largest
/// in units of `ts`) are dropped, so that a continuous relative degree above one comes back as such.
///
/// Errors ([`IdentError::BadPeriod`]; [`IdentError::InvalidOption`] naming the problem):
/// - a non-finite coefficient;
/// - a **negative real pole** (`z < 0`): its logarithm is complex — there is no real continuous system whose
///   zero-order-hold samples oscillate at the Nyquist frequency like that (the paper: the discrete design "is less
///   critical if the discrete time model contains a negative real pole"; the continuous one is impossible);
/// - a **pole at `z = 0`** (`a_m = 0` with `b_m ≠ 0`): no finite continuous pole maps to it (a common trailing zero
///   of `a` and `b` is cancelled first);
/// - a failure of the logarithm's iterations.
///
/// The `a` and `b` lists may differ in length (the shorter is padded with zeros, see [`super::polynomials`]).
pub fn d2c(model: &ArxModel) -> Result<ContinuousModel, IdentError> {
    check_period(model.ts)?;
    let ts = model.ts;
    if let Some(v) = model.a.iter().chain(&model.b).find(|v| !v.is_finite()) {
        return Err(invalid(format!("the model has a non-finite coefficient ({v})")));
    }
    let dead_time = model.delay as f64 * ts;
    let (mut den, mut num) = polynomials(model);
    // Cancel common poles and zeros at the origin.
    while den.len() > 1 && den[den.len() - 1] == 0.0 && num[num.len() - 1] == 0.0 {
        den.pop();
        num.pop();
    }
    let n = den.len() - 1;
    if num.iter().all(|&c| c == 0.0) {
        return Ok(ContinuousModel { num: vec![0.0], den: vec![1.0], dead_time });
    }
    if den[n] == 0.0 {
        return Err(invalid(format!(
            "the discrete model has a pole at z = 0 (a_{n} = 0 but b_{n} ≠ 0), which no continuous pole maps to under \
             the zero-order hold"
        )));
    }
    let zpoles = poles_of(&den);
    if let Some(z) = zpoles.iter().find(|z| z.re < 0.0 && z.im.abs() <= NEGATIVE_REAL_TOL * z.norm()) {
        return Err(invalid(format!(
            "the discrete model has a negative real pole z = {:.6}, which has no continuous equivalent under the \
             zero-order hold (its logarithm is complex: the held samples of a real continuous system cannot alternate \
             in sign like that); try another order or delay, or design the controller in discrete time",
            z.re
        )));
    }
    // The augmented ZOH matrix [[Φ, Γ], [0, 1]] of the controllable canonical form.
    let mut m = augmented_companion(&den);
    m[(n, n)] = 1.0;
    let l = logm(&m)
        .ok_or_else(|| invalid("the matrix logarithm of the zero-order-hold matrix did not converge".to_string()))?;
    let a_w = l.view((0, 0), (n, n)).into_owned();
    let b_w = l.view((0, n), (n, 1)).column(0).into_owned();
    // Characteristic polynomial in w = s·ts from the mapped poles w = ln z.
    let mut wpoles: Vec<Complex<f64>> =
        zpoles.iter().map(|z| if *z == Complex::new(1.0, 0.0) { Complex::new(0.0, 0.0) } else { z.ln() }).collect();
    // ln keeps the symmetry exactly: a real positive z gives Im w = 0, a conjugate pair a conjugate pair.
    sort_roots(&mut wpoles);
    let alpha = poly_from_roots(&wpoles);
    let mut num_w = markov_numerator(&a_w, &b_w, &num, &alpha);
    let largest = num_w.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let first = num_w.iter().position(|c| c.abs() > NUM_NEGLIGIBLE * largest).unwrap_or(0);
    num_w.drain(..first);
    // Back to s = w/ts: with both polynomials divided by ts^n, den's coefficient of s^{n−k} is α_k / ts^k and num's
    // coefficient of s^p is n_w / ts^{n−p} (negative powers only, so nothing underflows needlessly).
    let den_s: Vec<f64> = alpha.iter().enumerate().map(|(k, c)| c / ts.powi(k as i32)).collect();
    let len = num_w.len();
    let num_s: Vec<f64> = num_w.iter().enumerate().map(|(i, c)| c / ts.powi((n - (len - 1 - i)) as i32)).collect();
    let model_coefficients: Vec<f64> = num.iter().chain(&den).copied().collect();
    let model_largest = |c: Vec<f64>| c.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let model = ContinuousModel { num: num_s, den: den_s, dead_time };
    let finite = |v: &[f64]| v.iter().all(|c| c.is_finite());
    let finite_roots = |r: Vec<Complex<f64>>| r.iter().all(|z| z.re.is_finite() && z.im.is_finite());
    if !(finite(&model.num) && finite(&model.den) && finite_roots(model.poles()) && finite_roots(model.zeros())) {
        return Err(IdentError::Overflow {
            quantity: "the continuous equivalent's coefficients (powers of 1/ts)".into(),
            hint: format!(
                "with ts = {ts:e} s, order {n} and coefficients up to {:e} they exceed the floating-point range \
                 (about 1e308); give the period in larger units (and the data accordingly), a lower order or \
                 smaller coefficients",
                model_largest(model_coefficients)
            ),
        });
    }
    Ok(model)
}

/// The zero-order-hold discrete equivalent of a continuous model with sampling period `ts`.
///
/// `num/den` → controllable canonical `(A, B, C)` in time units of `ts` → `exp([[A, B], [0, 0]])` gives `(Φ, Γ)`,
/// the discrete poles are `z = e^{s ts}` (so `s = 0` gives exactly `z = 1`). The dead time gives the delay
/// `d = ⌊τ/ts⌋`; a fractional rest `θ = τ − d·ts` (more than `10⁻⁹ ts`) splits the hold interval
/// (`Γ₀ = ∫₀^{ts−θ} e^{Aσ}dσ B` acts on `u(k)`, `Γ₁ = e^{A(ts−θ)} ∫₀^θ e^{Aσ}dσ B` on `u(k−1)`) and gives one more `b`
/// coefficient, with `a` padded by a zero (a pole at `z = 0` — [`d2c`] does not invert that case).
///
/// Errors: a bad `ts`; a non-finite coefficient or dead time, a negative dead time, a zero denominator, and a model
/// that is not strictly proper (`deg num ≥ deg den` with a non-zero numerator: the hold would give a direct
/// feedthrough `b₀`, which an ARX model, whose `B` starts at `z⁻¹`, cannot hold) — as
/// [`IdentError::InvalidOption`].
pub fn c2d(continuous: &ContinuousModel, ts: f64) -> Result<ArxModel, IdentError> {
    check_period(ts)?;
    let c = continuous;
    if let Some(v) = c.num.iter().chain(&c.den).find(|v| !v.is_finite()) {
        return Err(invalid(format!("the continuous model has a non-finite coefficient ({v})")));
    }
    if !(c.dead_time.is_finite() && c.dead_time >= 0.0) {
        return Err(invalid(format!("the dead time must be a non-negative number of seconds, got {}", c.dead_time)));
    }
    let Some(first) = c.den.iter().position(|&v| v != 0.0) else {
        return Err(invalid("the continuous model's denominator is zero".to_string()));
    };
    let den = &c.den[first..];
    let num: &[f64] = match c.num.iter().position(|&v| v != 0.0) {
        Some(f) => &c.num[f..],
        None => &[],
    };
    let n = den.len() - 1;
    if !num.is_empty() && num.len() > n {
        return Err(invalid(format!(
            "the continuous model is not strictly proper (numerator degree {} ≥ denominator degree {n}): its \
             zero-order-hold equivalent has a direct feedthrough, which an ARX model cannot represent",
            num.len() - 1
        )));
    }
    // Dead time: whole samples and a fractional rest.
    let ratio = c.dead_time / ts;
    let mut d = ratio.floor();
    let mut phi = ratio - d;
    if phi <= DELAY_TOL {
        phi = 0.0;
    } else if 1.0 - phi <= DELAY_TOL {
        d += 1.0;
        phi = 0.0;
    }
    if d > usize::MAX as f64 / 2.0 {
        return Err(invalid(format!("the dead time {} s is too many samples of {ts} s", c.dead_time)));
    }
    let delay = d as usize;
    if n == 0 {
        return Ok(ArxModel { a: Vec::new(), b: Vec::new(), delay, ts });
    }
    // Dimensionless coefficients: α'_k = α_k ts^k, β'_k (of w^{n−1−k}) = β_k ts^{k+1}, den made monic.
    let lead = den[0];
    let alpha: Vec<f64> = den.iter().enumerate().map(|(k, v)| v / lead * ts.powi(k as i32)).collect();
    let mut beta = vec![0.0; n];
    for (i, v) in num.iter().enumerate() {
        let k = n - num.len() + i;
        beta[k] = v / lead * ts.powi(k as i32 + 1);
    }
    // Discrete poles z = e^w and the discrete characteristic polynomial.
    let zpoles: Vec<Complex<f64>> =
        roots(&alpha).iter().map(|w| if w.im == 0.0 { Complex::new(w.re.exp(), 0.0) } else { w.exp() }).collect();
    let a_z = poly_from_roots(&zpoles);
    if a_z.iter().any(|v| !v.is_finite()) {
        return Err(invalid("the continuous model's poles overflow the discrete equivalent at this ts".to_string()));
    }
    let aug = augmented_companion(&alpha);
    // nalgebra's `exp` would loop (practically) forever on an infinite norm: refuse it beforehand.
    let size: f64 = aug.iter().map(|v| v.abs()).sum();
    if !(size.is_finite() && size < 1e150) {
        return Err(invalid(format!(
            "the continuous model's coefficients are too large for sampling at {ts} s (the companion matrix in units \
             of ts has norm {size:e})"
        )));
    }
    let split = |e: &DMatrix<f64>| (e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, 1)).column(0).into_owned());
    let (a, b) = if phi == 0.0 {
        let (f, g) = split(&aug.exp());
        (a_z[1..].to_vec(), markov_numerator(&f, &g, &beta, &a_z))
    } else {
        let (f1, g0) = split(&(&aug * (1.0 - phi)).exp());
        let (f2, g2) = split(&(&aug * phi).exp());
        let f = &f1 * &f2;
        let g1 = &f1 * g2;
        let n0 = markov_numerator(&f, &g0, &beta, &a_z);
        let n1 = markov_numerator(&f, &g1, &beta, &a_z);
        let mut b = vec![0.0; n + 1];
        for k in 0..n {
            b[k] += n0[k];
            b[k + 1] += n1[k];
        }
        let mut a = a_z[1..].to_vec();
        a.push(0.0);
        (a, b)
    };
    if a.iter().chain(&b).any(|v| !v.is_finite()) {
        return Err(invalid("the discrete equivalent overflowed (poles too fast for this ts)".to_string()));
    }
    Ok(ArxModel { a, b, delay, ts })
}
