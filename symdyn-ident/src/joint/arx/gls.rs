//! Generalized least-squares estimation of an ARX model with an autoregressive noise filter (paper section 2, GLS).
//!
//! The model is `A y = B z⁻ᵈ x + e/F` with `F = 1 + f₁z⁻¹ + … + f_n z⁻ⁿ` and white `e`. Multiplying by `F` gives
//! the ARX equation `A (F y) = B z⁻ᵈ (F x) + e` with white error, which LS solves consistently once `F` is known.
//! The iteration: `F := 1`; filter `ỹ = F y`, `x̃ = F x`; LS for `A`, `B` on the filtered data; equation error of
//! the unfiltered data `v = A y − B z⁻ᵈ x`; LS fit of the AR model `F v = e` gives a new `F`; repeat until the
//! relative change of `(a, b)` between two LS solutions, or of their whitened loss, is below the tolerance.
//!
//! The filter `F` is a finite impulse response, so filtering is always stable; the first `n` filtered samples, which
//! would need data before the record, are dropped.
//!
//! The estimate reports the filter `F` that produced its final LS solution, so that its residuals (the whitened
//! equation errors `F A y − F B z⁻ᵈ x`), loss and covariance `σ̂² (H̃ᵀH̃)⁻¹` all belong to that one filtered problem.
//! GLS is a prediction-error method for this model class: it is consistent in open and in closed loop when the noise
//! is `e/F` with `F` of at most the chosen order — provided the iteration reaches the global minimum of its loss.
//!
//! **Two starts.** The alternation is a coordinate descent of a non-convex loss, and from `F := 1` it can stop at a
//! false fixed point: LS on coloured (above all closed-loop) data moves a noise pole into `Â`, the residual then
//! looks nearly white, and the iteration stays there (Söderström 1974). On the paper's eq. 9 joint in closed loop with a first-order
//! filter this happened for 2 seeds in 8, with a loss about 50 % above the one at the true parameters. So the iteration is run twice: as
//! in the paper from `F := 1`, and from the noise filter fitted to the equation error of a short IV estimate
//! ([`super::iv`], reference instruments when the series has a reference, else input instruments;
//! [`START_IV_ITERATIONS`] steps from the LS estimate). The run with the smaller loss is returned (the paper's on a
//! tie); its `iterations` are reported.
//!
//! **Filter order.** A filter order above the true one slows the iteration (flat directions) and, in closed loop
//! with weak excitation, admits false solutions with a smaller loss; hence the modest default of 2. Choose the order
//! with the residual whiteness test of structure selection rather than large by default.
//!
//! **One factorization for all iterations.** Every column of the filtered regression `[H̃ Ỹ]` — `−ỹ(t−j)`,
//! `x̃(t−d−j)`, `ỹ(t)` with `ỹ = F y`, `x̃ = F x` — is a linear combination of the lagged signals
//! `G = [y(t−1) … y(t−m−n), x(t−d−1) … x(t−d−m−n), y(t)]`, and so is every column of the noise fit (`v(t−i)` with
//! `v = A y − B z⁻ᵈ x`): `[H̃ Ỹ] = G T(F)`, `[V] = G S(A, B)` for small coefficient matrices `T` and `S`. With the
//! Householder QR `G = Q R_G`, computed once, `[H̃ Ỹ] = Q (R_G T)`, so the triangular factor of the filtered
//! regression is that of the small `(2(m + n) + 1) × (2m + 1)` matrix `R_G T`, and likewise for the noise fit. Each
//! iteration then costs a few small QR factorizations, independent of `N`; it is still least squares by orthogonal
//! factorization (never the normal equations), with rounding errors of the order of those of filtering the signals
//! directly. The residuals of the final estimate are computed from the signals.

use nalgebra::{DMatrix, DVector};

use super::iv::{Instruments, check_iteration_options};
use super::ls::{
    FactorSolution, Lagged, LsSolution, arx_columns, check_problem, collinear, reduce_block, residuals, solve_factor,
    triangular_factor,
};
use super::{Estimate, IdentError, Series};

/// IV steps of the second start: the first steps remove most of the LS bias, which is all a start needs.
pub const START_IV_ITERATIONS: usize = 3;

/// Options of the GLS iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlsOptions {
    /// Order `n` of the noise filter `F`; `0` reduces GLS to LS. Default 2: enough for the low-order colouring of a
    /// joint's equation error (a slow disturbance pole and a sensor-filter pole); raise it when the residuals stay
    /// coloured (see the module documentation on why not larger by default).
    pub filter_order: usize,
    /// Maximum number of LS solutions (at least 1); default 30.
    pub max_iterations: usize,
    /// Stop when the relative change `‖Δp‖/‖p‖` of the model parameters is below this; default `1e-6`.
    pub tolerance: f64,
}

impl Default for GlsOptions {
    fn default() -> Self {
        GlsOptions { filter_order: 2, max_iterations: 30, tolerance: 1e-6 }
    }
}

/// Estimates the ARX model of order `order` and delay `delay` with an AR noise filter by generalized least squares.
///
/// `iterations` counts LS solutions; `converged` tells whether the tolerance was met within `max_iterations`;
/// `noise_filter` holds `f₁ … f_n`. The better of two starts is returned (see the module documentation). With
/// `filter_order = 0` the result is that of [`super::ls::estimate`].
///
/// # Errors
/// Those of [`super::ls::estimate`] (with `n` more samples needed for the filter, and at least `m + d + 2n + 1` for the
/// noise fit); [`IdentError::InvalidOption`] for `max_iterations = 0` or a negative or non-finite tolerance.
pub fn estimate(series: &Series, order: usize, delay: usize, options: &GlsOptions) -> Result<Estimate, IdentError> {
    check_iteration_options(options.max_iterations, options.tolerance)?;
    let nf = options.filter_order;
    check_problem(series, order, delay, nf)?;
    if nf == 0 {
        return super::ls::estimate(series, order, delay);
    }
    let samples = series.output.len();
    let needed = order + delay + 2 * nf + 1;
    if samples < needed {
        return Err(IdentError::TooFewSamples { samples, order, delay, needed });
    }
    let problem = Problem::new(series, order, delay, options);
    let paper = problem.iterate(vec![0.0; nf])?;
    // A second start from the IV estimate guards against the false fixed points of the alternation. Its LS start is
    // the paper run's first solution (F = 1).
    let instruments = if series.reference.is_some() { Instruments::Reference } else { Instruments::Input };
    let Ok(least_squares) = problem.solve(&vec![0.0; nf]) else { return Ok(paper) };
    let Ok(start) =
        super::iv::start_parameters(series, order, delay, instruments, least_squares.p, START_IV_ITERATIONS)
    else {
        return Ok(paper);
    };
    let Some(filter) = problem.noise_filter(&start) else { return Ok(paper) };
    match problem.iterate(filter) {
        Ok(second) if second.loss < paper.loss => Ok(second),
        _ => Ok(paper),
    }
}

/// One GLS problem: the data, the model structure, the options, and the triangular factor `R_G` of the lagged
/// signals `G` from which every filtered regression is formed (see the module documentation).
struct Problem<'a> {
    series: &'a Series,
    order: usize,
    delay: usize,
    options: &'a GlsOptions,
    /// Lags `1 … m + n` of `y` and of `x` (after the delay) in `G`.
    lags: usize,
    /// The data rows: times `m + d + n … N − 1`.
    rows: usize,
    /// `R_G` (`(2 lags + 1)²`).
    r_g: DMatrix<f64>,
}

impl<'a> Problem<'a> {
    /// Factors `G = [y(t−1) … y(t−lags), x(t−d−1) … x(t−d−lags), y(t)]` over the data rows.
    fn new(series: &'a Series, order: usize, delay: usize, options: &'a GlsOptions) -> Problem<'a> {
        let (y, x) = (&series.output, &series.input);
        let lags = order + options.filter_order;
        let start = order + delay + options.filter_order;
        let columns: Vec<Lagged> = (1..=lags)
            .map(|l| Lagged { signal: y, lag: l, sign: 1.0 })
            .chain((1..=lags).map(|l| Lagged { signal: x, lag: delay + l, sign: 1.0 }))
            .chain([Lagged { signal: y, lag: 0, sign: 1.0 }])
            .collect();
        let r_g = triangular_factor(&columns, start, y.len());
        Problem { series, order, delay, options, lags, rows: y.len() - start, r_g }
    }

    /// The column of `G` holding `y(t − l)`.
    fn y_lag(&self, l: usize) -> usize {
        if l == 0 { 2 * self.lags } else { l - 1 }
    }

    /// The column of `G` holding `x(t − d − l)` (`l ≥ 1`).
    fn x_lag(&self, l: usize) -> usize {
        self.lags + l - 1
    }

    /// The least-squares solution for the filtered data `F y`, `F x` (`filter` = `f₁ … f_n`), from the factor of
    /// `R_G T(F)`; `Err(j)` names a dependent column.
    fn solve(&self, filter: &[f64]) -> Result<FactorSolution, usize> {
        let (m, n) = (self.order, 2 * self.order);
        let f: Vec<f64> = [1.0].iter().chain(filter).copied().collect();
        let mut t = DMatrix::<f64>::zeros(self.r_g.nrows(), n + 1);
        for (i, fi) in f.iter().enumerate() {
            for j in 1..=m {
                t[(self.y_lag(j + i), j - 1)] -= fi;
                t[(self.x_lag(j + i), m + j - 1)] += fi;
            }
            t[(self.y_lag(i), n)] += fi;
        }
        self.solve_combination(&t)
    }

    /// The AR fit `F v = e` of the equation error `v = A y − B z⁻ᵈ x` of the parameters `p`, from the factor of
    /// `R_G S(p)`; `None` when `v` does not determine `F` (e.g. `v ≡ 0`).
    fn noise_filter(&self, p: &DVector<f64>) -> Option<Vec<f64>> {
        let (m, nf) = (self.order, self.options.filter_order);
        // Columns −v(t−1) … −v(t−n), then v(t); v(t−l) = y(t−l) + Σ aᵢ y(t−l−i) − Σ bᵢ x(t−d−l−i).
        let mut s = DMatrix::<f64>::zeros(self.r_g.nrows(), nf + 1);
        for l in 0..=nf {
            let (column, sign) = if l == 0 { (nf, 1.0) } else { (l - 1, -1.0) };
            s[(self.y_lag(l), column)] += sign;
            for i in 1..=m {
                s[(self.y_lag(l + i), column)] += sign * p[i - 1];
                s[(self.x_lag(l + i), column)] -= sign * p[m + i - 1];
            }
        }
        self.solve_combination(&s).ok().map(|solution| solution.p.as_slice().to_vec())
    }

    /// Solves the least-squares problem whose columns `[W w]` (last: the target) are `G c` for the coefficient
    /// matrix `c`: the factor of `G c` is that of `R_G c`.
    fn solve_combination(&self, c: &DMatrix<f64>) -> Result<FactorSolution, usize> {
        let k = c.ncols();
        let mut stacked = &self.r_g * c;
        let mut r = DMatrix::<f64>::zeros(k, k);
        reduce_block(&mut r, stacked.as_mut_slice(), self.r_g.nrows(), k);
        solve_factor(&r, self.rows)
    }

    /// The estimate for parameters `p` with the filter that produced them: residuals `F (A y − B z⁻ᵈ x)` from the
    /// signals, the covariance `σ̂² (H̃ᵀH̃)⁻¹`.
    fn estimate(&self, solution: FactorSolution, filter: Vec<f64>, iterations: usize, converged: bool) -> Estimate {
        let (y, x) = (&self.series.output, &self.series.input);
        let target = Lagged { signal: y, lag: 0, sign: 1.0 };
        let start = self.order + self.delay;
        let v = residuals(&arx_columns(y, x, self.order, self.delay), &solution.p, target, start, y.len());
        let nf = filter.len();
        let whitened: Vec<f64> = (nf..v.len())
            .map(|t| v[t] + filter.iter().enumerate().map(|(i, fi)| fi * v[t - i - 1]).sum::<f64>())
            .collect();
        let ls = LsSolution { p: solution.p, inverse: solution.inverse, residuals: DVector::from_vec(whitened) };
        let mut estimate = ls.into_estimate(self.delay, self.series.ts);
        estimate.iterations = iterations;
        estimate.converged = converged;
        estimate.noise_filter = filter;
        estimate
    }

    /// The alternation from the noise filter `filter` (the paper starts from `F = 1`, all zeros).
    fn iterate(&self, mut filter: Vec<f64>) -> Result<Estimate, IdentError> {
        let (order, delay) = (self.order, self.delay);
        let mut previous: Option<DVector<f64>> = None;
        let mut previous_rss: Option<f64> = None;
        let mut iterations = 0;
        loop {
            iterations += 1;
            let solution = self.solve(&filter).map_err(|column| collinear(column, order, delay))?;
            // Converged when the parameters stop changing — or when the whitened loss does: with more parameters
            // than the plant needs the parameters creep along a flat valley of equal loss for many iterations.
            let rss = solution.rss;
            let converged = previous.as_ref().is_some_and(|p| {
                (&solution.p - p).norm() / solution.p.norm().max(f64::MIN_POSITIVE) < self.options.tolerance
            }) || previous_rss
                .is_some_and(|r| (r - rss).abs() <= self.options.tolerance * r.max(f64::MIN_POSITIVE));
            let next = if converged || iterations >= self.options.max_iterations {
                None
            } else {
                self.noise_filter(&solution.p)
            };
            let Some(next) = next else {
                // Converged, out of iterations, or a zero equation error (noise-free data: F = 1 is final).
                let done = converged || iterations < self.options.max_iterations;
                return Ok(self.estimate(solution, filter, iterations, done));
            };
            filter = next;
            previous_rss = Some(rss);
            previous = Some(solution.p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::ls::least_squares;
    use super::*;

    /// A deterministic, broadband sequence in `[−0.5, 0.5)`.
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    /// A second-order plant driven by a random input, with equation noise `e/(1 − 0.8 z⁻¹)`.
    fn series(n: usize) -> Series {
        let (x, e) = (noise(n, 1), noise(n, 2));
        let (mut y, mut v) = (vec![0.0; n], 0.0);
        for t in 0..n {
            v = 0.8 * v + 0.3 * e[t];
            y[t] = v;
            if t >= 2 {
                y[t] += 1.5 * y[t - 1] - 0.7 * y[t - 2] + x[t - 1] + 0.5 * x[t - 2];
            }
        }
        Series { input: x, output: y, reference: None, ts: 1e-3 }
    }

    /// `F s` from sample `len(f)` on.
    fn filtered(f: &[f64], s: &[f64]) -> Vec<f64> {
        (f.len()..s.len()).map(|t| s[t] + f.iter().enumerate().map(|(i, fi)| fi * s[t - i - 1]).sum::<f64>()).collect()
    }

    #[test]
    fn the_filtered_regression_from_the_factor_of_the_lagged_signals_is_the_direct_one() {
        let series = series(3000);
        let options = GlsOptions { filter_order: 2, ..GlsOptions::default() };
        let (order, delay) = (3, 1);
        let problem = Problem::new(&series, order, delay, &options);
        let f = [-0.9, 0.2];
        let got = problem.solve(&f).expect("filtered LS");
        let (yf, xf) = (filtered(&f, &series.output), filtered(&f, &series.input));
        let target = Lagged { signal: &yf, lag: 0, sign: 1.0 };
        let want = least_squares(&arx_columns(&yf, &xf, order, delay), target, order + delay, yf.len()).expect("LS");
        assert!((&got.p - &want.p).norm() < 1e-10 * want.p.norm(), "p: got {}, want {}", got.p, want.p);
        assert!((got.rss - want.rss()).abs() < 1e-9 * want.rss(), "rss: got {}, want {}", got.rss, want.rss());
        assert!((&got.inverse - &want.inverse).norm() < 1e-8 * want.inverse.norm(), "(H̃ᵀH̃)⁻¹ differs");
        // The noise fit: AR(2) of v = A y − B z⁻ᵈ x over the same rows.
        let p = want.p.clone();
        let v = residuals(
            &arx_columns(&series.output, &series.input, order, delay),
            &p,
            Lagged { signal: &series.output, lag: 0, sign: 1.0 },
            order + delay,
            series.output.len(),
        );
        let columns: Vec<Lagged> = (1..=2).map(|i| Lagged { signal: v.as_slice(), lag: i, sign: -1.0 }).collect();
        let target = Lagged { signal: v.as_slice(), lag: 0, sign: 1.0 };
        let want_f = least_squares(&columns, target, 2, v.len()).expect("AR fit").p;
        let got_f = problem.noise_filter(&p).expect("AR fit from the factor");
        for (g, w) in got_f.iter().zip(want_f.iter()) {
            assert!((g - w).abs() < 1e-9, "noise filter: got {got_f:?}, want {want_f}");
        }
    }
}
