//! The asymptotic covariance of an instrumental-variable estimate when the equation error is coloured: a sandwich
//! `(ZᵀH)⁻¹ S (HᵀZ)⁻¹` with `S` the long-run covariance of `Zᵀv`, estimated with AR prewhitening and a Bartlett
//! (Newey–West) kernel whose orders are chosen from the data.
//!
//! **Why a sandwich.** `p̂ − p = (ZᵀH)⁻¹ Zᵀv`, so `cov p̂ = (ZᵀH)⁻¹ cov(Zᵀv) (HᵀZ)⁻¹`, and
//! `cov(Zᵀv) = Zᵀ Λ Z` with `Λ` the covariance matrix of the equation error `v`. The white-noise formula
//! `σ² (ZᵀH)⁻¹ ZᵀZ (HᵀZ)⁻¹` takes `Λ = σ² I`. But IV is used precisely because `v` is coloured — for a joint
//! under feedback with noise `e/F`, `v` has most of its power at low frequency while the directions that limit the
//! accuracy of `p̂` are the high-frequency combinations of lagged positions — and then the white-noise formula is off
//! by a large factor, in either direction (it overstates the standard deviations of the paper's eq. 9 joint in
//! closed loop 2 to 4 times, and understates some in open loop with a slowly varying input; see
//! `tests/iv_covariance.rs`).
//!
//! **How `S` is estimated.** With `g(t) = z(t) v(t)`, `S = Σ_t Σ_s E g(t) g(s)ᵀ`. Two data-driven steps:
//! 1. *Prewhitening.* An AR model `F̂ v = ê` of the residuals `v = Y − H p̂` (Yule–Walker by Levinson–Durbin, so
//!    `F̂` is minimum phase; the order `0 … 10` minimizes BIC) gives the exact identity
//!    `Σ_t z(t) v(t) = Σ_s z̄(s) ê(s)` with `z̄ = F̂⁻ᵀ z`, the instruments filtered by `1/F̂` backwards in time (`ê` is
//!    `F̂ v` with zero samples before the record; `z̄` is zero after it). The terms `g̃(s) = z̄(s) ê(s)` are close to
//!    uncorrelated when `F̂` has caught the colour of `v`.
//! 2. *Newey–West* on `g̃`: `S = Σ_{|l| < w} (1 − |l|/w) Σ_s g̃(s) g̃(s − l)ᵀ`, which is PSD and robust to what
//!    prewhitening left (heteroskedasticity, leftover colour, instruments that depend on the noise). The width `w` is
//!    Andrews' (1991) plug-in for the Bartlett kernel, `w = 1.1447 (α̂ N)^{1/3}` with `α̂` from AR(1) fits of the
//!    components of `g̃` (`ρ` clipped to `±0.97`) — one or a few samples when prewhitening worked, so `S` is then
//!    essentially `Σ ê² z̄ z̄ᵀ`. The Bartlett sum is computed as `(1/w) Σ_t s(t) s(t)ᵀ` of the moving sums
//!    `s(t) = Σ_{k < w} g̃(t − k)`: one Gram matrix whatever `w`.
//!
//! `S` is scaled by `N / (N − 2m)`, the degrees-of-freedom correction of `σ̂²`. With white, homoskedastic residuals
//! the estimate reduces to the white-noise formula.
//!
//! **Numerics.** Everything is computed for the orthonormal instruments `Q_Z = Z R_Z⁻¹` (the factor `R_Z` comes from
//! the QR of `[Z H Y]`, see [`super::iv`]): with `S_Q` the estimate of `S` for `Q_Z` (so `S = R_Zᵀ S_Q R_Z`),
//! `cov = M⁻¹ S_Q M⁻ᵀ` with `M = Q_ZᵀH`, and no Gram matrix of the ill-conditioned lagged positions is ever formed.

use nalgebra::{DMatrix, DVector};

use super::ls::{Lagged, dot};

/// Highest order of the prewhitening AR model of the residuals (chosen by BIC up to this, and to a tenth of the
/// samples).
const MAX_PREWHITENING_ORDER: usize = 10;

/// Largest AR(1) coefficient used in the bandwidth rule (Andrews' plug-in diverges as `ρ → 1`).
const MAX_RHO: f64 = 0.97;

/// The covariance of the IV estimate (see the module documentation).
///
/// `z_columns` are the instruments over `start .. end`, `r_z` (`n × n`, upper triangular) their QR factor,
/// `residuals` the equation errors `v(t)` over the same times, `m_inverse` the inverse of `M_s = Q_ZᵀH D⁻¹` and
/// `h_norms` the column norms `D` of `H`.
pub(crate) fn iv_covariance(
    z_columns: &[Lagged],
    r_z: &DMatrix<f64>,
    start: usize,
    end: usize,
    residuals: &[f64],
    m_inverse: &DMatrix<f64>,
    h_norms: &DVector<f64>,
) -> DMatrix<f64> {
    let (n, rows) = (z_columns.len(), end - start);
    let Some(mut g) = orthonormal_instruments(z_columns, r_z, start, end) else {
        return DMatrix::from_element(n, n, f64::NAN);
    };
    let f = prewhitening_filter(residuals);
    let e = forward_filter(&f, residuals);
    backward_inverse_filter(&f, &mut g, rows);
    for column in g.chunks_exact_mut(rows) {
        column.iter_mut().zip(&e).for_each(|(q, e)| *q *= e);
    }
    let width = bartlett_width(&g, rows);
    let middle = bartlett_sum(&g, rows, width) * (rows as f64 / rows.saturating_sub(n).max(1) as f64);
    let mut covariance = m_inverse * middle * m_inverse.transpose();
    for i in 0..n {
        for j in 0..n {
            covariance[(i, j)] /= h_norms[i] * h_norms[j];
        }
    }
    covariance
}

/// Rows per block of the passes below (a block of 16 columns stays in L1/L2 cache).
const BLOCK_ROWS: usize = 256;

/// `Q_Z = Z R_Z⁻¹` (column-major, `rows × n`): `R_Z⁻¹` is computed from `R_Z` with unit-norm columns, and each block of
/// rows of `Z` is multiplied by it column by column. `None` when `R_Z` is singular (excluded by the callers' rank
/// test).
fn orthonormal_instruments(z_columns: &[Lagged], r_z: &DMatrix<f64>, start: usize, end: usize) -> Option<Vec<f64>> {
    let (n, rows) = (z_columns.len(), end - start);
    let norms: Vec<f64> = (0..n).map(|j| r_z.view((0, j), (j + 1, 1)).norm()).collect();
    let mut scaled = r_z.clone();
    for (mut c, norm) in scaled.column_iter_mut().zip(&norms) {
        c /= *norm;
    }
    // z R⁻¹ = (z D⁻¹) (R D⁻¹)⁻¹.
    let inverse = scaled.solve_upper_triangular(&DMatrix::identity(n, n))?;
    let mut q = vec![0.0; rows * n];
    let mut block = vec![0.0; BLOCK_ROWS * n];
    let mut t0 = 0;
    while t0 < rows {
        let t1 = (t0 + BLOCK_ROWS).min(rows);
        let len = t1 - t0;
        for (i, column) in z_columns.iter().enumerate() {
            let zi = &mut block[i * len..(i + 1) * len];
            column.fill(start + t0, start + t1, zi);
            zi.iter_mut().for_each(|z| *z /= norms[i]);
        }
        for j in 0..n {
            let qj = &mut q[j * rows + t0..j * rows + t1];
            for i in 0..=j {
                let w = inverse[(i, j)];
                qj.iter_mut().zip(&block[i * len..(i + 1) * len]).for_each(|(q, z)| *q += w * z);
            }
        }
        t0 = t1;
    }
    Some(q)
}

/// The prewhitening filter `F̂ = 1 + f₁z⁻¹ + … + f_p z⁻ᵖ` of `v` (coefficients `f₁ … f_p`): Yule–Walker estimates by
/// Levinson–Durbin from the biased autocovariances (so every `|reflection coefficient| < 1` and `F̂` is minimum
/// phase), the order `p ≤ min(MAX_PREWHITENING_ORDER, N/10)` minimizing `N ln σ̂_p² + p ln N`. Empty for white or
/// zero `v`.
fn prewhitening_filter(v: &[f64]) -> Vec<f64> {
    let rows = v.len();
    let max_order = MAX_PREWHITENING_ORDER.min(rows / 10);
    let gamma: Vec<f64> = (0..=max_order).map(|k| dot(&v[k..], &v[..rows - k]) / rows as f64).collect();
    if !(gamma[0] > 0.0 && gamma[0].is_finite()) {
        return Vec::new();
    }
    let ln_rows = (rows as f64).ln();
    let (mut a, mut error): (Vec<f64>, f64) = (Vec::new(), gamma[0]);
    let (mut best_bic, mut best) = (rows as f64 * error.ln(), Vec::new());
    for k in 1..=max_order {
        let acc = gamma[k] + (1..k).map(|i| a[i - 1] * gamma[k - i]).sum::<f64>();
        let kappa = -acc / error;
        if kappa.is_nan() || kappa.abs() >= 1.0 {
            break;
        }
        let previous = a.clone();
        for i in 1..k {
            a[i - 1] = previous[i - 1] + kappa * previous[k - i - 1];
        }
        a.push(kappa);
        error *= 1.0 - kappa * kappa;
        if error.is_nan() || error <= 0.0 {
            break;
        }
        let bic = rows as f64 * error.ln() + k as f64 * ln_rows;
        if bic < best_bic {
            (best_bic, best) = (bic, a.clone());
        }
    }
    best
}

/// `F v` with zero samples before the record: `ê(t) = v(t) + Σ f_i v(t − i)`.
fn forward_filter(f: &[f64], v: &[f64]) -> Vec<f64> {
    let mut e = v.to_vec();
    for (i, fi) in f.iter().enumerate() {
        let lag = i + 1;
        if lag < v.len() {
            e[lag..].iter_mut().zip(&v[..v.len() - lag]).for_each(|(e, v)| *e += fi * v);
        }
    }
    e
}

/// `F⁻ᵀ q` in place for every column `q` of `g` (column-major, `rows` each), with zero samples after the record:
/// `q̄(t) = q(t) − Σ f_i q̄(t + i)`, from the end backwards (stable for a minimum-phase `F`). The recursion is latency
/// bound, so [`FILTER_LANES`] columns are interleaved and filtered side by side.
fn backward_inverse_filter(f: &[f64], g: &mut [f64], rows: usize) {
    if f.is_empty() || rows == 0 {
        return;
    }
    let mut lanes = vec![[0.0f64; FILTER_LANES]; rows];
    for group in g.chunks_mut(FILTER_LANES * rows) {
        let width = group.len() / rows;
        for (l, column) in group.chunks_exact(rows).enumerate() {
            lanes.iter_mut().zip(column).for_each(|(lane, q)| lane[l] = *q);
        }
        for t in (0..rows).rev() {
            let (head, later) = lanes.split_at_mut(t + 1);
            let mut v = head[t];
            for (fi, w) in f.iter().zip(later.iter()) {
                for (vl, wl) in v.iter_mut().zip(w) {
                    *vl -= fi * wl;
                }
            }
            head[t] = v;
        }
        for (l, column) in group.chunks_exact_mut(rows).enumerate().take(width) {
            column.iter_mut().zip(&lanes).for_each(|(q, lane)| *q = lane[l]);
        }
    }
}

/// Columns filtered side by side by [`backward_inverse_filter`].
const FILTER_LANES: usize = 4;

/// Andrews' (1991) bandwidth of the Bartlett kernel for the columns of `g` (column-major, `rows` each), from AR(1)
/// fits of each column with equal weights: `w = 1.1447 (α̂ rows)^{1/3}`, rounded, at least 1 and at most `rows/4`.
fn bartlett_width(g: &[f64], rows: usize) -> usize {
    if rows < 4 {
        return 1;
    }
    let (mut num, mut den) = (0.0, 0.0);
    for column in g.chunks_exact(rows) {
        let (past, now) = (&column[..rows - 1], &column[1..]);
        let s_past = dot(past, past);
        if s_past.is_nan() || s_past <= 0.0 {
            continue;
        }
        let s_cross = dot(now, past);
        let rho = (s_cross / s_past).clamp(-MAX_RHO, MAX_RHO);
        let sigma2 = ((dot(now, now) - 2.0 * rho * s_cross + rho * rho * s_past) / (rows - 1) as f64).max(0.0);
        let sigma4 = sigma2 * sigma2;
        num += 4.0 * rho * rho * sigma4 / ((1.0 - rho).powi(6) * (1.0 + rho).powi(2));
        den += sigma4 / (1.0 - rho).powi(4);
    }
    if den.is_nan() || den <= 0.0 {
        return 1;
    }
    let width = 1.1447 * (num / den * rows as f64).cbrt();
    if width.is_finite() { (width.round() as usize).clamp(1, rows / 4) } else { 1 }
}

/// Widths up to which the moving sums are formed as sums of shifted copies (vectorized) rather than by a running sum.
const SHIFTED_SUM_WIDTH: usize = 8;

/// `Σ_{|l| < w} (1 − |l|/w) Σ_t g(t) g(t − l)ᵀ` for the columns of `g` (column-major, `rows` each), as
/// `(1/w) SᵀS` with the moving sums `s(t) = Σ_{k < w} g(t − k)`, `t = 0 … rows + w − 2` (zero outside the record);
/// `SᵀS` by blocks of rows.
fn bartlett_sum(g: &[f64], rows: usize, width: usize) -> DMatrix<f64> {
    let n = g.len() / rows.max(1);
    let len = rows + width - 1;
    let mut s = vec![0.0; len * n];
    for (column, sums) in g.chunks_exact(rows).zip(s.chunks_exact_mut(len)) {
        if width <= SHIFTED_SUM_WIDTH {
            for k in 0..width {
                sums[k..k + rows].iter_mut().zip(column).for_each(|(s, g)| *s += g);
            }
        } else {
            let mut acc = 0.0;
            for (t, out) in sums.iter_mut().enumerate() {
                if t < rows {
                    acc += column[t];
                }
                if t >= width {
                    acc -= column[t - width];
                }
                *out = acc;
            }
        }
    }
    let mut middle = DMatrix::zeros(n, n);
    let mut t0 = 0;
    while t0 < len {
        let t1 = (t0 + BLOCK_ROWS).min(len);
        for i in 0..n {
            for j in 0..=i {
                middle[(i, j)] += dot(&s[i * len + t0..i * len + t1], &s[j * len + t0..j * len + t1]);
            }
        }
        t0 = t1;
    }
    for i in 0..n {
        for j in 0..i {
            middle[(j, i)] = middle[(i, j)];
        }
    }
    middle / width as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// AR(1) noise `v(t) = ρ v(t − 1) + e(t)` from a deterministic, broadband `e`.
    fn ar1(rho: f64, n: usize) -> Vec<f64> {
        let mut state = 777u64;
        let mut v = vec![0.0f64; n];
        for t in 0..n {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let e = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            v[t] = if t > 0 { rho * v[t - 1] } else { 0.0 } + e;
        }
        v
    }

    #[test]
    fn prewhitening_finds_the_ar1_filter_and_nothing_in_white_noise() {
        let f = prewhitening_filter(&ar1(0.9, 4000));
        assert_eq!(f.len(), 1, "BIC should choose order 1 for AR(1) noise, got {f:?}");
        assert!((f[0] + 0.9).abs() < 0.03, "f1 = {}, want −0.9", f[0]);
        let white = prewhitening_filter(&ar1(0.0, 4000));
        assert!(white.is_empty(), "white noise needs no prewhitening, got {white:?}");
        assert!(prewhitening_filter(&[0.0; 100]).is_empty(), "zero residuals");
    }

    #[test]
    fn the_backward_inverse_filter_is_the_adjoint_of_the_forward_filter() {
        // ⟨q, F⁻¹ ê⟩ = ⟨F⁻ᵀ q, ê⟩: with ê = F v (zero before the record), Σ q(t) v(t) = Σ q̄(s) ê(s).
        let f = [-1.2, 0.35, 0.05];
        let v = ar1(0.5, 200);
        let q: Vec<f64> = ar1(-0.3, 300)[100..].to_vec();
        let e = forward_filter(&f, &v);
        let mut q_bar: Vec<f64> = std::iter::repeat_n(q.iter().copied(), 5).flatten().collect();
        backward_inverse_filter(&f, &mut q_bar, q.len());
        assert!(q_bar.chunks_exact(q.len()).all(|c| c == &q_bar[..q.len()]), "the lanes filter alike");
        let q_bar = &q_bar[..q.len()];
        let want: f64 = q.iter().zip(&v).map(|(a, b)| a * b).sum();
        let got: f64 = q_bar.iter().zip(&e).map(|(a, b)| a * b).sum();
        assert!((got - want).abs() < 1e-10 * want.abs().max(1.0), "Σ q v = {want}, Σ q̄ ê = {got}");
    }

    #[test]
    fn the_bartlett_sum_of_moving_sums_has_the_bartlett_weights() {
        let rows = 50;
        let g: Vec<f64> = ar1(0.6, rows).into_iter().chain(ar1(-0.2, rows + 10).into_iter().skip(10)).collect();
        for width in [1, 3, 7, 12] {
            let got = bartlett_sum(&g, rows, width);
            for a in 0..2 {
                for b in 0..2 {
                    let (ga, gb) = (&g[a * rows..(a + 1) * rows], &g[b * rows..(b + 1) * rows]);
                    let mut want = 0.0;
                    for l in -(width as isize - 1)..width as isize {
                        let weight = 1.0 - l.unsigned_abs() as f64 / width as f64;
                        for t in 0..rows as isize {
                            if (0..rows as isize).contains(&(t - l)) {
                                want += weight * ga[t as usize] * gb[(t - l) as usize];
                            }
                        }
                    }
                    let got = got[(a, b)];
                    assert!((got - want).abs() < 1e-12 * want.abs().max(1.0), "w {width} [{a},{b}]: {got} vs {want}");
                }
            }
        }
    }
}
