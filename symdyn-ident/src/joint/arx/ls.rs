//! Least-squares estimation of an ARX model by Householder QR of the regression matrix (paper section 2, LS).
//!
//! The regression `Y = H p + v` stacks `y(t) = hᵀ(t) p + v(t)` for `t = m + d + 1 … N` (see [`super`]). It is solved
//! from the QR factorization of `H` — never from the normal equations `HᵀH p = HᵀY`, which square the condition
//! number of `H` (and positions sampled at 1 kHz make `H` ill conditioned: `y(t−1)` and `y(t−2)` differ by little).
//!
//! The factorization is blocked for speed and memory: the rows of `[H Y]` are generated from the signals (every
//! column of `H` is a lagged signal) in blocks of a few hundred, and each block is folded into the triangular factor
//! by Householder reflections (see `triangular_factor`), so `H` is never stored and the work stays in cache. The
//! factor of `[H Y]` holds `R`, `QᵀY` and the residual norm.
//!
//! The columns are then scaled to unit Euclidean norm (`R D⁻¹` is the factor of `H D⁻¹`, and the column norms `D` are
//! those of `R`'s columns). The solution does not change, but the rank test below becomes independent of the units of
//! `x` and `y`.
//!
//! **Rank test.** With unit-norm columns, `|R_jj|` is the sine of the angle between column `j` and the span of the
//! columns before it. Column `j` is declared dependent when `|R_jj| ≤ RANK_TOLERANCE · √N · max_i |R_ii|` with
//! [`RANK_TOLERANCE`] `= 1e-12`: exactly dependent columns leave `|R_jj|` at rounding level (a few `ε·√N`, about
//! `1e-14` for `N = 4000`), while genuinely informative but strongly correlated regressors (fourth-order models of
//! positions sampled at 1 kHz) keep `|R_jj|` around `1e-8` or larger.
//!
//! **Sample rule.** The regression has `N − m − d` rows and `2m` unknowns; the noise variance is estimated with
//! `N − m − d − 2m` degrees of freedom, so at least one is needed: `N ≥ 3m + d + 1`, otherwise
//! [`IdentError::TooFewSamples`].

use nalgebra::{DMatrix, DVector};

use super::{ArxModel, Estimate, IdentError, Series};

/// Relative tolerance of the rank test on the diagonal of `R` (multiplied by `√N` and by `max |R_ii|`; see the module
/// documentation).
pub const RANK_TOLERANCE: f64 = 1e-12;

/// Estimates the ARX model of order `order` (`m ≥ 1`) and delay `delay` (`d`) by least squares.
///
/// Returns the parameters, their covariance `σ̂² (HᵀH)⁻¹` (computed as `σ̂² R⁻¹R⁻ᵀ` from the QR factor), the loss per
/// sample `Σ ε² / (N − m − d)` and the residuals `ε(t) = y(t) − hᵀ(t) p̂`, with
/// `σ̂² = Σ ε² / (N − m − d − 2m)`.
///
/// # Errors
/// [`Series::validate`]'s errors; [`IdentError::InvalidOption`] for `order = 0`; [`IdentError::TooFewSamples`] when
/// `N < 3m + d + 1`; [`IdentError::NotExciting`] when the input or the output is constant or the regressors are
/// collinear.
pub fn estimate(series: &Series, order: usize, delay: usize) -> Result<Estimate, IdentError> {
    check_problem(series, order, delay, 0)?;
    let columns = arx_columns(&series.output, &series.input, order, delay);
    let target = Lagged { signal: &series.output, lag: 0, sign: 1.0 };
    let solution = least_squares(&columns, target, order + delay, series.output.len())
        .map_err(|column| collinear(column, order, delay))?;
    Ok(solution.into_estimate(delay, series.ts))
}

/// The regression matrix `H` (rows `hᵀ(t)`) and the vector `Y` (entries `y(t)`) for `t = m + d + 1 … N`, where
/// `hᵀ(t) = (−y(t−1), …, −y(t−m), x(t−d−1), …, x(t−d−m))` and `N` is the length of the shorter signal.
///
/// `H` has `N − m − d` rows (none when the data are shorter than `m + d`) and `2m` columns.
pub fn regression(output: &[f64], input: &[f64], order: usize, delay: usize) -> (DMatrix<f64>, DVector<f64>) {
    let n = output.len().min(input.len());
    let start = order + delay;
    let rows = n.saturating_sub(start);
    let columns = arx_columns(&output[..n], &input[..n], order, delay);
    let h = DMatrix::from_fn(rows, 2 * order, |r, c| columns[c].at(start + r));
    let y = DVector::from_fn(rows, |r, _| output[start + r]);
    (h, y)
}

/// Validates the series and the problem size, then names the simple causes of missing excitation: a constant input
/// or a constant output. `extra_samples` are needed on top of LS's `3m + d + 1` (GLS loses samples to its filter).
pub(crate) fn check_problem(
    series: &Series,
    order: usize,
    delay: usize,
    extra_samples: usize,
) -> Result<(), IdentError> {
    series.validate()?;
    if order == 0 {
        return Err(IdentError::InvalidOption("the model order must be at least 1".into()));
    }
    let samples = series.output.len();
    let needed = 3 * order + delay + 1 + extra_samples;
    if samples < needed {
        return Err(IdentError::TooFewSamples { samples, order, delay, needed });
    }
    if is_constant(&series.input) {
        return Err(IdentError::NotExciting { reason: "the input is constant".into() });
    }
    if is_constant(&series.output) {
        return Err(IdentError::NotExciting { reason: "the output is constant".into() });
    }
    Ok(())
}

/// True when all samples are equal up to rounding (`max − min ≤ 1e-12 · max |s|`).
fn is_constant(s: &[f64]) -> bool {
    let (lo, hi, big) = s
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY, 0.0f64), |(lo, hi, big), &v| (lo.min(v), hi.max(v), big.max(v.abs())));
    s.is_empty() || hi - lo <= 1e-12 * big
}

/// The error for a dependent column `column` of the ARX regression of order `order`.
pub(crate) fn collinear(column: usize, order: usize, delay: usize) -> IdentError {
    let regressor = if column < order {
        format!("y(t−{})", column + 1)
    } else {
        format!("x(t−{})", delay + column - order + 1)
    };
    IdentError::NotExciting {
        reason: format!(
            "the regressors are collinear: order {order} too high for the data (the {regressor} column depends on \
             the ones before it)"
        ),
    }
}

/// A column of a tall matrix whose row for time `t` is `sign · signal[t − lag]`: regression matrices of lagged
/// signals are handled as lists of such columns, without storing the matrix.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lagged<'a> {
    /// The signal.
    pub signal: &'a [f64],
    /// The lag in samples.
    pub lag: usize,
    /// `1` or `−1`.
    pub sign: f64,
}

impl Lagged<'_> {
    /// The entry at time `t` (`t ≥ lag`).
    pub fn at(&self, t: usize) -> f64 {
        self.sign * self.signal[t - self.lag]
    }

    /// The entries for times `start .. end`, written into `out`.
    pub fn fill(&self, start: usize, end: usize, out: &mut [f64]) {
        let window = &self.signal[start - self.lag..end - self.lag];
        if self.sign == 1.0 {
            out.copy_from_slice(window);
        } else {
            out.iter_mut().zip(window).for_each(|(o, w)| *o = self.sign * w);
        }
    }
}

/// The columns of the ARX regression: `−y(t−1) … −y(t−m)`, `x(t−d−1) … x(t−d−m)`.
pub(crate) fn arx_columns<'a>(output: &'a [f64], input: &'a [f64], order: usize, delay: usize) -> Vec<Lagged<'a>> {
    let past_outputs = (1..=order).map(|i| Lagged { signal: output, lag: i, sign: -1.0 });
    let past_inputs = (1..=order).map(|i| Lagged { signal: input, lag: delay + i, sign: 1.0 });
    past_outputs.chain(past_inputs).collect()
}

/// Rows per block of the blocked factorization: a block of 34 columns (an IV problem of order 8) stays in L2 cache.
const BLOCK_ROWS: usize = 256;

/// The triangular factor `R` (upper, `k × k`) of the Householder QR of the `(end − start) × k` matrix of `columns`.
///
/// The rows are processed in blocks of [`BLOCK_ROWS`]: each block is stacked under the current `R` and reduced by
/// Householder reflections that exploit `R`'s triangular shape, so the tall matrix is never stored and the work stays
/// in cache. `Q` is not kept; a right-hand side is handled as one more column (its part of `R` is `Qᵀy`).
pub(crate) fn triangular_factor(columns: &[Lagged], start: usize, end: usize) -> DMatrix<f64> {
    leading_rows_of_factor(columns, start, end, columns.len())
}

/// The leading `pivots` rows of the triangular factor of [`triangular_factor`] (the other rows are zero): only the
/// reflections of the first `pivots` columns are computed and applied. With `[Z W]` and `Z` of `pivots` columns this
/// is `[R_Z, Q_Zᵀ W]`, at a fraction of the cost of the full factor when `W` is wide.
///
/// The rows below `pivots` would only be combined among themselves by the later reflections, so dropping what is
/// left of them in each block changes nothing above.
pub(crate) fn leading_rows_of_factor(columns: &[Lagged], start: usize, end: usize, pivots: usize) -> DMatrix<f64> {
    let k = columns.len();
    let mut r = DMatrix::<f64>::zeros(k, k);
    let mut block = vec![0.0; BLOCK_ROWS * k];
    let mut t0 = start;
    while t0 < end {
        let t1 = (t0 + BLOCK_ROWS).min(end);
        let rows = t1 - t0;
        for (c, column) in columns.iter().enumerate() {
            column.fill(t0, t1, &mut block[c * rows..(c + 1) * rows]);
        }
        reduce_block(&mut r, &mut block[..rows * k], rows, pivots);
        t0 = t1;
    }
    r
}

/// Annihilates the first `pivots` columns of the column-major `rows × k` `block` stacked under the upper-triangular
/// `r`, updating `r` (all of it when `pivots = k`).
pub(crate) fn reduce_block(r: &mut DMatrix<f64>, block: &mut [f64], rows: usize, pivots: usize) {
    let k = r.ncols();
    for j in 0..pivots.min(k) {
        let (head, tail) = block.split_at_mut((j + 1) * rows);
        let bj = &head[j * rows..];
        let sb = dot(bj, bj);
        if sb == 0.0 {
            continue;
        }
        // The reflection maps (r_jj, b_j) to (α, 0); v = (r_jj − α, b_j).
        let rjj = r[(j, j)];
        let norm = (rjj * rjj + sb).sqrt();
        let alpha = if rjj >= 0.0 { -norm } else { norm };
        let v0 = rjj - alpha;
        let vtv = v0 * v0 + sb;
        for (c, bc) in (j + 1..k).zip(tail.chunks_exact_mut(rows)) {
            let tau = 2.0 * (v0 * r[(j, c)] + dot(bj, bc)) / vtv;
            r[(j, c)] -= tau * v0;
            bc.iter_mut().zip(bj).for_each(|(b, v)| *b -= tau * v);
        }
        r[(j, j)] = alpha;
    }
}

/// Dot product with eight accumulators (vectorizes; the order of the sum does not matter here).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for i in 0..8 {
            acc[i] += x[i] * y[i];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// The Euclidean norms of the columns of an upper-triangular factor (equal to those of the factored matrix).
pub(crate) fn column_norms(r: &DMatrix<f64>, columns: std::ops::Range<usize>) -> DVector<f64> {
    DVector::from_iterator(columns.len(), columns.map(|j| r.view((0, j), (j + 1, 1)).norm()))
}

/// `target − Σ p_j column_j` for times `start .. end`.
pub(crate) fn residuals(
    columns: &[Lagged],
    p: &DVector<f64>,
    target: Lagged,
    start: usize,
    end: usize,
) -> DVector<f64> {
    let mut e = vec![0.0; end - start];
    target.fill(start, end, &mut e);
    for (column, pj) in columns.iter().zip(p.iter()) {
        let w = &column.signal[start - column.lag..end - column.lag];
        let f = column.sign * pj;
        e.iter_mut().zip(w).for_each(|(e, w)| *e -= f * w);
    }
    DVector::from_vec(e)
}

/// A solved least-squares problem `Y ≈ H p`.
#[derive(Debug, Clone)]
pub(crate) struct LsSolution {
    /// The parameters.
    pub p: DVector<f64>,
    /// `(HᵀH)⁻¹` (not yet multiplied by the noise variance).
    pub inverse: DMatrix<f64>,
    /// `Y − H p`.
    pub residuals: DVector<f64>,
}

impl LsSolution {
    /// Residual sum of squares.
    pub fn rss(&self) -> f64 {
        self.residuals.norm_squared()
    }

    /// `σ̂² = RSS / (rows − unknowns)` (rows > unknowns is checked by the callers).
    pub fn noise_variance(&self) -> f64 {
        let dof = self.residuals.len().saturating_sub(self.p.len()).max(1);
        self.rss() / dof as f64
    }

    /// The estimate of an ARX model with these parameters.
    pub fn into_estimate(self, delay: usize, ts: f64) -> Estimate {
        let sigma2 = self.noise_variance();
        let loss = self.rss() / self.residuals.len().max(1) as f64;
        Estimate {
            model: ArxModel::from_parameters(self.p.as_slice(), delay, ts),
            covariance: self.inverse * sigma2,
            loss,
            residuals: self.residuals.as_slice().to_vec(),
            iterations: 1,
            converged: true,
            noise_filter: Vec::new(),
        }
    }
}

/// The index of the first column whose scaled `|R_jj| / ‖column_j‖` fails the rank test, for `rows` data rows.
pub(crate) fn dependent_column(r: &DMatrix<f64>, norms: &DVector<f64>, rows: usize) -> Option<usize> {
    let scaled = |j: usize| if norms[j] > 0.0 { r[(j, j)].abs() / norms[j] } else { 0.0 };
    let largest = (0..norms.len()).map(scaled).fold(0.0f64, f64::max);
    let threshold = RANK_TOLERANCE * (rows.max(1) as f64).sqrt() * largest;
    (0..norms.len()).find(|&j| scaled(j).is_nan() || scaled(j) <= threshold)
}

/// `R⁻¹` of an invertible upper-triangular `r`, with `r`'s columns scaled by `1/norms` for accuracy: returns
/// `(R D⁻¹)⁻¹ = D R⁻¹`, undone by the callers.
fn scaled_inverse(r: &DMatrix<f64>, norms: &DVector<f64>) -> Option<DMatrix<f64>> {
    let mut rs = r.clone();
    for (mut c, n) in rs.column_iter_mut().zip(norms.iter()) {
        c /= *n;
    }
    rs.solve_upper_triangular(&DMatrix::identity(r.nrows(), r.ncols()))
}

/// Solves `target ≈ Σ p_j column_j` over times `start .. end` by Householder QR (see [`triangular_factor`]);
/// `Err(j)` names the first dependent column. Needs `end − start > columns.len() ≥ 1` (checked by the callers).
pub(crate) fn least_squares(columns: &[Lagged], target: Lagged, start: usize, end: usize) -> Result<LsSolution, usize> {
    let p = columns.len();
    let rows = end.saturating_sub(start);
    if p == 0 || rows <= p {
        return Err(0);
    }
    let augmented: Vec<Lagged> = columns.iter().copied().chain([target]).collect();
    let factored = solve_factor(&triangular_factor(&augmented, start, end), rows)?;
    let residuals = residuals(columns, &factored.p, target, start, end);
    Ok(LsSolution { p: factored.p, inverse: factored.inverse, residuals })
}

/// A least-squares problem solved from its triangular factor alone.
#[derive(Debug, Clone)]
pub(crate) struct FactorSolution {
    /// The parameters.
    pub p: DVector<f64>,
    /// `(HᵀH)⁻¹` (not yet multiplied by the noise variance).
    pub inverse: DMatrix<f64>,
    /// The residual sum of squares, `R_{p+1,p+1}²` of the factor of `[H Y]`.
    pub rss: f64,
}

/// The solution of `Y ≈ H p` from the `(p + 1) × (p + 1)` triangular factor `r_aug` of `[H Y]` of a problem with
/// `rows` data rows, with the rank test of the module documentation; `Err(j)` names the first dependent column.
pub(crate) fn solve_factor(r_aug: &DMatrix<f64>, rows: usize) -> Result<FactorSolution, usize> {
    let p = r_aug.ncols().saturating_sub(1);
    if p == 0 || rows <= p {
        return Err(0);
    }
    let r = r_aug.view((0, 0), (p, p)).into_owned();
    let qty = r_aug.view((0, p), (p, 1)).into_owned();
    let norms = column_norms(r_aug, 0..p);
    if let Some(j) = dependent_column(&r, &norms, rows) {
        return Err(j);
    }
    // With D = diag(norms): R = (R D⁻¹) D, so p = D⁻¹ (R D⁻¹)⁻¹ Qᵀy and (HᵀH)⁻¹ = D⁻¹ (R D⁻¹)⁻¹ (R D⁻¹)⁻ᵀ D⁻¹.
    let rs_inv = scaled_inverse(&r, &norms).ok_or(0usize)?;
    let solution = (&rs_inv * qty.column(0)).component_div(&norms);
    let mut inverse = &rs_inv * rs_inv.transpose();
    for i in 0..p {
        for j in 0..p {
            inverse[(i, j)] /= norms[i] * norms[j];
        }
    }
    Ok(FactorSolution { p: solution, inverse, rss: r_aug[(p, p)].powi(2) })
}
