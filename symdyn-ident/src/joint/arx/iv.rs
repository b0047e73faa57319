//! Instrumental-variable estimation of an ARX model with the paper's auxiliary-model iteration (section 2, IV),
//! in its open-loop form (instruments driven by the input) and its closed-loop form (instruments driven by the
//! reference signal).
//!
//! `p̂ = (ZᵀH)⁻¹ZᵀY`, where the rows of `Z` are instruments `zᵀ(t)`: correlated with the regressors `hᵀ(t)`, but not
//! with the equation error `v(t)`. Then `ZᵀY/N = ZᵀH/N · p + ZᵀV/N → ZᵀH/N · p`, so `p̂` is consistent whatever the
//! colour of `v` — the colour that biases LS.
//!
//! **Iteration.** Start from LS; simulate the current model `ŷ = (B̂/Â) z⁻ᵈ u` on the instrument input `u`; take
//! `zᵀ(t) = (−ŷ(t−1), …, −ŷ(t−m), u(t−d−1), …, u(t−d−m))`; solve for a new `p̂`; repeat until the relative change
//! `‖p̂ₖ − p̂ₖ₋₁‖ / ‖p̂ₖ‖` falls below the tolerance or the iteration limit is reached. Before each simulation the poles
//! of `Â` are tested, and a pole outside the unit circle — typically the pole near `z = 1` of a joint's integrator
//! that an estimate pushed just outside — is moved inside by the paper's correction
//! ([`crate::joint::linear::stabilize`] with no extra margin: reflected to modulus `1/|p|` at the same angle), so the
//! auxiliary model never blows up.
//! Only the auxiliary model is corrected; the estimate reported is the IV solution itself.
//!
//! **Which input drives the instruments** ([`Instruments`]):
//! - `Input`: `u = x`, the measured plant input. In open loop `x` does not depend on the noise, hence neither does
//!   `ŷ`: consistent. In closed loop the controller feeds the noise back into `x`, the instruments correlate with
//!   `v`, and the estimate is biased.
//! - `Reference`: `u = x̂_r`, the part of the input explained by the reference `r` of the closed loop. An auxiliary
//!   ARX map `r → x` of order [`REFERENCE_MODEL_ORDER`] (with a direct term `r(t)`, since a controller reacts to
//!   the current reference) is fitted by LS and *simulated* from `r` alone, its poles reflected into the unit circle
//!   like the plant model's; `ŷ_r` is then the current plant model simulated on `x̂_r`. Both are fixed (data-limit)
//!   linear filters of `r`, and `r` is independent of the noise, so the instruments are uncorrelated with `v` even
//!   though `x` and `y` are not; they are correlated with the regressors because `x` and `y` are driven by `r`.
//!   The auxiliary fit itself may be biased by the noise in `x` — that costs efficiency, not consistency.
//!
//! **Numerics.** The reported estimate comes from the QR factorization of `[Z H Y]` (blocked Householder, as in
//! [`super::ls`]): its leading block row is `[R_Z, Q_ZᵀH, Q_ZᵀY]`, and since `ZᵀH = R_Zᵀ Q_ZᵀH`, `ZᵀY = R_Zᵀ Q_ZᵀY`,
//! `p̂` solves the square system `(Q_ZᵀH) p = Q_ZᵀY`, factorized again by QR. This avoids forming `ZᵀH`, whose
//! condition number is about the product of those of `Z` and `H`. Only the reflections of `Z`'s columns are
//! computed (the rest of the factor is not needed), and with input instruments the columns `x(t−d−i)` that `Z` and
//! `H` share enter once: `Q_Zᵀ` of them is part of `R_Z`.
//! The iterations before it, which only steer the instruments, solve `ZᵀH p = ZᵀY` from the cross products with
//! unit-norm columns, and fall back to the QR step when `ZᵀH` is too ill conditioned for that; the final QR solve
//! then repeats the last step accurately. The cross products are those of lagged signals, computed from one
//! correlation per lag difference (module `lagged`); the rows of the instrument input `u` are computed once.
//!
//! **Covariance.** `p̂ − p = (ZᵀH)⁻¹Zᵀv`, so `cov p̂ = (ZᵀH)⁻¹ S (HᵀZ)⁻¹` with `S = cov(Zᵀv) = ZᵀΛZ`, `Λ` the
//! covariance matrix of the equation error. The white-noise formula `σ̂² (ZᵀH)⁻¹ZᵀZ(HᵀZ)⁻¹` takes `Λ = σ̂² I`; but
//! the error that makes IV necessary is coloured, and then that formula is off by a large factor (it overstates the
//! standard deviations of the paper's eq. 9 joint in closed loop 2–4 times). The covariance reported is this
//! sandwich with `S` estimated from the data, in two steps whose orders are chosen from the data:
//! - *prewhitening*: an AR model `F̂` of the residuals (Yule–Walker, order `0 … 10` by BIC) turns `Zᵀv` exactly into
//!   `Σ z̄(t) ê(t)` with the whitened residuals `ê = F̂ v` and the instruments filtered backwards by `1/F̂`;
//! - *Newey–West*: the Bartlett-kernel long-run covariance of the terms `z̄(t) ê(t)`, with Andrews' (1991) plug-in
//!   bandwidth (one or a few samples once the residuals are white), which covers what the AR model missed.
//!
//! With white, homoskedastic residuals it reduces to the white-noise formula. It is computed with the orthonormal
//! instruments `Q_Z = Z R_Z⁻¹`, so no Gram matrix of the ill-conditioned lagged positions is formed.

use nalgebra::{DMatrix, DVector};

use super::iv_covariance::iv_covariance;
use super::lagged::{lagged_energies, lagged_products};
use super::ls::{
    Lagged, arx_columns, check_problem, collinear, column_norms, dependent_column, leading_rows_of_factor,
    least_squares, residuals,
};
use super::{ArxModel, Estimate, IdentError, Series};

/// Order of the auxiliary ARX map `r → x` used by [`Instruments::Reference`] (lowered automatically when the data
/// cannot support it). A closed loop of a joint is typically of order plant + controller ≤ 8.
pub const REFERENCE_MODEL_ORDER: usize = 8;

/// Relative pivot size below which an iteration does not trust the cross products `ZᵀH` and takes the QR step
/// instead: up to a condition number of about `10¹²` the cross-product solution keeps a few digits, enough to steer
/// the instruments (the final QR step is accurate).
const CROSS_PRODUCT_TOLERANCE: f64 = 1e-12;

/// The signal that drives the instruments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Instruments {
    /// The measured plant input: consistent in open loop, biased in closed loop.
    #[default]
    Input,
    /// The reference signal of the closed loop (needs [`Series::reference`]): consistent in closed loop.
    Reference,
}

/// Options of the IV iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IvOptions {
    /// What drives the instruments.
    pub instruments: Instruments,
    /// Maximum number of IV steps after the initial LS (at least 1); default 20.
    pub max_iterations: usize,
    /// Stop when the relative parameter change `‖Δp‖/‖p‖` is below this; default `1e-6`.
    pub tolerance: f64,
}

impl Default for IvOptions {
    fn default() -> Self {
        IvOptions { instruments: Instruments::Input, max_iterations: 20, tolerance: 1e-6 }
    }
}

/// Estimates the ARX model of order `order` and delay `delay` by the iterated instrumental-variable method.
///
/// `iterations` in the result counts IV steps; `converged` tells whether the tolerance was met within
/// `max_iterations` (the last iterate is returned either way). Loss and residuals are those of the equation error
/// `y(t) − hᵀ(t) p̂`; the covariance is the sandwich estimate that accounts for the colour of that error (see the
/// module documentation).
///
/// # Errors
/// Those of [`super::ls::estimate`]; [`IdentError::InvalidOption`] for `max_iterations = 0` or a negative or
/// non-finite tolerance; [`IdentError::NeedsReference`] for [`Instruments::Reference`] without a reference;
/// [`IdentError::NotExciting`] when the reference is constant or the instruments do not determine the parameters.
pub fn estimate(series: &Series, order: usize, delay: usize, options: &IvOptions) -> Result<Estimate, IdentError> {
    check_iteration_options(options.max_iterations, options.tolerance)?;
    check_problem(series, order, delay, 0)?;
    let instrument_input = InstrumentInput::new(series, options.instruments)?;
    let problem = IvProblem::new(series, instrument_input.signal(series), options.instruments, order, delay);
    let (start, end) = (order + delay, series.output.len());
    let p = least_squares(&problem.h_columns, problem.target, start, end)
        .map_err(|column| collinear(column, order, delay))?
        .p;
    let run = problem.iterate(p, series.ts, options.max_iterations, options.tolerance)?;
    // The last iterate again, from the QR of the instruments (accurate where ZᵀH is ill conditioned).
    let z_columns = arx_columns(&run.y_hat, problem.u, order, delay);
    let step = problem.qr_step(&z_columns)?;
    let residuals = residuals(&problem.h_columns, &step.p, problem.target, start, end);
    let rows = end - start;
    let rss = residuals.norm_squared();
    let covariance =
        iv_covariance(&z_columns, &step.r_z, start, end, residuals.as_slice(), &step.m_inverse, &problem.h_norms);
    Ok(Estimate {
        model: ArxModel::from_parameters(step.p.as_slice(), delay, series.ts),
        covariance,
        loss: rss / rows as f64,
        residuals: residuals.as_slice().to_vec(),
        iterations: run.iterations,
        converged: run.converged,
        noise_filter: Vec::new(),
    })
}

/// A few IV steps from the parameters `initial` (e.g. an LS estimate) without the final QR step: the start that
/// [`super::gls`] uses to avoid the false fixed points of its alternation. Stops early when the relative change is
/// below `1e-6`.
///
/// # Errors
/// [`IdentError::NeedsReference`] and [`IdentError::NotExciting`] as [`estimate`].
pub(crate) fn start_parameters(
    series: &Series,
    order: usize,
    delay: usize,
    instruments: Instruments,
    initial: DVector<f64>,
    steps: usize,
) -> Result<DVector<f64>, IdentError> {
    let instrument_input = InstrumentInput::new(series, instruments)?;
    let problem = IvProblem::new(series, instrument_input.signal(series), instruments, order, delay);
    let tolerance = IvOptions::default().tolerance;
    Ok(problem.iterate(initial, series.ts, steps.max(1), tolerance)?.p)
}

/// The signal that drives the instruments: the plant input itself, or its part explained by the reference.
enum InstrumentInput {
    /// [`Instruments::Input`]: the series' input.
    Input,
    /// [`Instruments::Reference`]: the simulated output of the fitted map `r → x`.
    Reference(Vec<f64>),
}

impl InstrumentInput {
    /// Builds the instrument input of `series` (fits the map `r → x` for [`Instruments::Reference`]).
    fn new(series: &Series, instruments: Instruments) -> Result<InstrumentInput, IdentError> {
        match instruments {
            Instruments::Input => Ok(InstrumentInput::Input),
            Instruments::Reference => {
                let r =
                    series.reference.as_ref().ok_or(IdentError::NeedsReference { method: "reference-driven IV" })?;
                Ok(InstrumentInput::Reference(reference_driven_input(r, &series.input)?))
            }
        }
    }

    /// The signal `u`.
    fn signal<'a>(&'a self, series: &'a Series) -> &'a [f64] {
        match self {
            InstrumentInput::Input => &series.input,
            InstrumentInput::Reference(u) => u,
        }
    }
}

/// One IV problem: the regression `Y ≈ H p` and what stays fixed while the instruments change.
struct IvProblem<'a> {
    /// The output `y`.
    y: &'a [f64],
    /// The input `x`.
    x: &'a [f64],
    /// The instrument input `u`.
    u: &'a [f64],
    /// True when `u` is the plant input `x`: `Z` and `H` then share their last `m` columns.
    shared_input: bool,
    /// Order `m` and delay `d`.
    order: usize,
    delay: usize,
    /// The columns of `H` and the target `Y`.
    h_columns: Vec<Lagged<'a>>,
    target: Lagged<'a>,
    /// Column norms `D` of `H`.
    h_norms: DVector<f64>,
    /// The rows of `Zᵀ[H Y]` of the instruments `u(t−d−i)` (they do not change), and the norms of those columns.
    u_rows: DMatrix<f64>,
    u_norms: Vec<f64>,
}

/// The result of [`IvProblem::iterate`].
struct Iterated {
    /// The last iterate.
    p: DVector<f64>,
    /// The simulated output of the model that produced the last iterate's instruments.
    y_hat: Vec<f64>,
    iterations: usize,
    converged: bool,
}

/// The result of [`IvProblem::qr_step`].
struct QrStep {
    /// The IV solution.
    p: DVector<f64>,
    /// `M_s⁻¹` with `M_s = Q_ZᵀH D⁻¹`.
    m_inverse: DMatrix<f64>,
    /// The triangular factor `R_Z` of the instruments (`n × n`).
    r_z: DMatrix<f64>,
}

impl<'a> IvProblem<'a> {
    /// The problem for output, input and instrument input of `series` (`u` from [`InstrumentInput::signal`]).
    fn new(series: &'a Series, u: &'a [f64], instruments: Instruments, order: usize, delay: usize) -> IvProblem<'a> {
        let (y, x) = (series.output.as_slice(), series.input.as_slice());
        let (start, end) = (order + delay, y.len());
        let (m, d) = (order, delay);
        let h_energies = lagged_energies(y, start, end, 1..m + 1).into_iter().chain(lagged_energies(
            x,
            start,
            end,
            d + 1..d + m + 1,
        ));
        let h_norms = DVector::from_iterator(2 * m, h_energies.map(f64::sqrt));
        let u_norms = lagged_energies(u, start, end, d + 1..d + m + 1).into_iter().map(f64::sqrt).collect();
        // Rows u(t−d−i) of Zᵀ[H Y]: against −y(t−j), x(t−d−j) and y(t).
        let uy = lagged_products(u, y, start, end, d + 1..d + m + 1, 0..m + 1);
        let ux = lagged_products(u, x, start, end, d + 1..d + m + 1, d + 1..d + m + 1);
        let u_rows = DMatrix::from_fn(m, 2 * m + 1, |i, j| match j {
            j if j < m => -uy[(i, j + 1)],
            j if j < 2 * m => ux[(i, j - m)],
            _ => uy[(i, 0)],
        });
        IvProblem {
            y,
            x,
            u,
            shared_input: instruments == Instruments::Input,
            order,
            delay,
            h_columns: arx_columns(y, x, order, delay),
            target: Lagged { signal: y, lag: 0, sign: 1.0 },
            h_norms,
            u_rows,
            u_norms,
        }
    }

    /// The IV iteration from `p`: up to `max_iterations` steps, until the relative change is below `tolerance`.
    fn iterate(
        &self,
        mut p: DVector<f64>,
        ts: f64,
        max_iterations: usize,
        tolerance: f64,
    ) -> Result<Iterated, IdentError> {
        let mut converged = false;
        let mut iterations = 0;
        let mut y_hat = Vec::new();
        while iterations < max_iterations {
            iterations += 1;
            let model = ArxModel::from_parameters(p.as_slice(), self.delay, ts);
            y_hat = simulate_stable(&model, self.u)?;
            let next = match self.cross_product_step(&y_hat) {
                Some(next) => next,
                None => self.qr_step(&arx_columns(&y_hat, self.u, self.order, self.delay))?.p,
            };
            let change = (&next - &p).norm() / next.norm().max(f64::MIN_POSITIVE);
            p = next;
            if change < tolerance {
                converged = true;
                break;
            }
        }
        Ok(Iterated { p, y_hat, iterations, converged })
    }

    /// One IV step from cross products: `p = (ZᵀH)⁻¹ZᵀY` with unit-norm columns of `Z` and `H`, for the instruments
    /// of the simulated output `y_hat`. Cheap; used while the instruments are still changing. `None` when `ZᵀH` is
    /// too ill conditioned for this shortcut (its condition number is about the product of those of `Z` and `H`);
    /// the caller then takes the QR step.
    fn cross_product_step(&self, y_hat: &[f64]) -> Option<DVector<f64>> {
        let (m, d, n) = (self.order, self.delay, 2 * self.order);
        let (start, end) = (m + d, self.y.len());
        // Rows −ŷ(t−i) of Zᵀ[H Y]: against −y(t−j), x(t−d−j) and y(t); the rows of u are fixed.
        let yy = lagged_products(y_hat, self.y, start, end, 1..m + 1, 0..m + 1);
        let yx = lagged_products(y_hat, self.x, start, end, 1..m + 1, d + 1..d + m + 1);
        let c = DMatrix::from_fn(n, n + 1, |i, j| match (i, j) {
            (i, _) if i >= m => self.u_rows[(i - m, j)],
            (i, j) if j < m => yy[(i, j + 1)],
            (i, j) if j < n => -yx[(i, j - m)],
            (i, _) => -yy[(i, 0)],
        });
        let z_norms: Vec<f64> = lagged_energies(y_hat, start, end, 1..m + 1)
            .into_iter()
            .map(f64::sqrt)
            .chain(self.u_norms.iter().copied())
            .collect();
        if z_norms.iter().any(|v| v.is_nan() || *v <= 0.0) {
            return None;
        }
        let h_norms = &self.h_norms;
        let matrix = DMatrix::from_fn(n, n, |i, j| c[(i, j)] / (z_norms[i] * h_norms[j]));
        let g = DVector::from_fn(n, |i, _| c[(i, n)] / z_norms[i]);
        // Rounding in the cross products is about ε·‖M‖ per entry: trust M only while its smallest pivot is well above.
        let qr = matrix.qr();
        let r = qr.r();
        let largest = r.diagonal().iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if r.diagonal().iter().any(|v| v.is_nan() || v.abs() <= CROSS_PRODUCT_TOLERANCE * largest) {
            return None;
        }
        let q = qr.solve(&g)?;
        let p = q.component_div(h_norms);
        p.iter().all(|v| v.is_finite()).then_some(p)
    }

    /// The IV solution from the QR of `[Z H Y]`: its leading block row is `[R_Z, Q_ZᵀH, Q_ZᵀY]`, so `p` solves
    /// `(Q_ZᵀH) p = Q_ZᵀY`. Only the reflections of `Z`'s columns are computed; with input instruments the columns
    /// `x(t−d−i)` of `H` are those of `Z`, so `Q_Zᵀ` of them is read from `R_Z` and they are not factored again.
    fn qr_step(&self, z_columns: &[Lagged]) -> Result<QrStep, IdentError> {
        let (m, n) = (self.order, 2 * self.order);
        let (start, end) = (m + self.delay, self.y.len());
        let rows = end - start;
        let h_part = if self.shared_input { &self.h_columns[..m] } else { &self.h_columns[..] };
        let all: Vec<Lagged> = z_columns.iter().chain(h_part).copied().chain([self.target]).collect();
        let r = leading_rows_of_factor(&all, start, end, n);
        let r_z = r.view((0, 0), (n, n)).into_owned();
        let z_norms = column_norms(&r, 0..n);
        if dependent_column(&r_z, &z_norms, rows).is_some() {
            return Err(collinear_instruments());
        }
        let q_z_h = |i: usize, j: usize| match j {
            j if j < h_part.len() => r[(i, n + j)],
            // The shared columns x(t−d−i) are Z's columns m … n − 1.
            j => r[(i, j)],
        };
        let h_norms = &self.h_norms;
        let matrix = DMatrix::from_fn(n, n, |i, j| q_z_h(i, j) / h_norms[j]);
        let g = DVector::from_fn(n, |i, _| r[(i, all.len() - 1)]);
        let (q, m_inverse) = solve_square(matrix, &g, rows)?;
        Ok(QrStep { p: q.component_div(h_norms), m_inverse, r_z })
    }
}

/// The error for instruments that do not determine the parameters.
fn not_correlated() -> IdentError {
    IdentError::NotExciting { reason: "the instruments are not correlated with the regressors".into() }
}

/// Solves the square system `M q = g` by QR, with the rank test of [`super::ls`] on `M`'s columns.
fn solve_square(m: DMatrix<f64>, g: &DVector<f64>, rows: usize) -> Result<(DVector<f64>, DMatrix<f64>), IdentError> {
    let norms = DVector::from_iterator(m.ncols(), m.column_iter().map(|c| c.norm()));
    let qr = m.qr();
    if dependent_column(&qr.r(), &norms, rows).is_some() {
        return Err(not_correlated());
    }
    let q = qr.solve(g).ok_or_else(not_correlated)?;
    let inverse = qr.try_inverse().ok_or_else(not_correlated)?;
    Ok((q, inverse))
}

/// The error for instruments that are linearly dependent.
fn collinear_instruments() -> IdentError {
    IdentError::NotExciting {
        reason: "the instruments are collinear: the auxiliary model gives too little output".into(),
    }
}

/// Checks the iteration limit and tolerance shared by IV and GLS.
pub(crate) fn check_iteration_options(max_iterations: usize, tolerance: f64) -> Result<(), IdentError> {
    if max_iterations == 0 {
        return Err(IdentError::InvalidOption("max_iterations must be at least 1".into()));
    }
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(IdentError::InvalidOption(format!("the tolerance must be a non-negative number, got {tolerance}")));
    }
    Ok(())
}

/// Simulates `model` on `u` after reflecting any pole of `A` outside the unit circle into it (the paper's correction,
/// [`crate::joint::linear::stabilize`] with no extra margin).
fn simulate_stable(model: &ArxModel, u: &[f64]) -> Result<Vec<f64>, IdentError> {
    let (stable, _) = crate::joint::linear::stabilize(model, 0.0);
    let y = stable.simulate(u);
    if y.iter().all(|v| v.is_finite()) {
        Ok(y)
    } else {
        Err(IdentError::NotExciting { reason: "the auxiliary model's simulated output is not finite".into() })
    }
}

/// The part of the input `x` explained by the reference `r`: an ARX map `r → x` with lags `0 … n−1` of `r`, fitted
/// by LS and simulated from `r` alone with its poles reflected into the unit circle.
fn reference_driven_input(r: &[f64], x: &[f64]) -> Result<Vec<f64>, IdentError> {
    let n = r.len().min(x.len());
    let (lo, hi) = r.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let big = lo.abs().max(hi.abs());
    if n == 0 || hi - lo <= 1e-12 * big {
        return Err(IdentError::NotExciting { reason: "the reference is constant".into() });
    }
    // r'(t) = r(t + 1): the ARX regression's input lags 1 … n of r' are lags 0 … n−1 of r. The appended sample is
    // never used (the simulation at time t reads r' up to t − 1).
    let shifted: Vec<f64> = r[1..n].iter().copied().chain([0.0]).collect();
    let mut order = REFERENCE_MODEL_ORDER.min(n.saturating_sub(1) / 3);
    while order > 0 {
        let columns = arx_columns(&x[..n], &shifted, order, 0);
        let target = Lagged { signal: &x[..n], lag: 0, sign: 1.0 };
        if let Ok(solution) = least_squares(&columns, target, order, n) {
            let map = ArxModel::from_parameters(solution.p.as_slice(), 0, 1.0);
            return simulate_stable(&map, &shifted);
        }
        order -= 1;
    }
    Err(IdentError::NotExciting { reason: "the reference does not explain the input".into() })
}
