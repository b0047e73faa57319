//! Structure selection (Lantos 1993, section 2): which order `m` and delay `d` — and which estimation method — to
//! keep.
//!
//! [`select`] estimates every combination of method, order and delay on the same data and reports, for each:
//!
//! - the **loss per sample** `V` (mean squared equation error of the estimate, [`Estimate::loss`]);
//! - **FPE** `= V (N + p)/(N − p)` and **AIC** `= N ln V + 2p` with `p = 2m` parameters and `N` the number of
//!   residuals;
//! - the **residual whiteness** test: the normalized autocorrelation `r(k) = Σ ε(t) ε(t+k) / Σ ε(t)²` of the
//!   (mean-removed) residuals at lags `k = 1 … L` against the 99 % band `±2.58/√N`: the largest `|r(k)|` and the
//!   number of lags outside;
//! - the **residual–input cross-correlation** `r_εx(k) = Σ ε(t) x(t−k) / √(Σ ε² Σ x²)` (mean-removed) at lags
//!   `k = 1 … L`, same band. Lags `k ≤ 0` are left out on purpose: in closed loop the input depends on the current
//!   and past outputs, so residuals correlate with present and future inputs even for the true model;
//! - the **simulated-output fit** `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)` in percent, with `ŷ = model.simulate(x)` from zero
//!   initial conditions over the whole record (the paper compares the simulated model output with the measured
//!   output).
//!
//! A correlation test *passes* when at most `⌈0.05 L⌉` of the `L` lags fall outside the band: for white residuals
//! each lag leaves the 99 % band with probability 1 %, so allowing one lag in twenty keeps false rejections rare
//! (about 2 % for `L = 20`) while a coloured residual leaves the band at many lags.
//!
//! # The recommendation rule
//!
//! 1. **Per method** — the paper's criterion, "the order beyond which the loss per sample stops improving
//!    essentially", made precise with FPE (which already charges for the parameters): among the method's
//!    successful candidates, those whose FPE is within [`SelectOptions::fpe_tolerance`] (default 1 %) of the
//!    method's best FPE are *adequate*; the smallest adequate order is taken, and among its delays the one with the
//!    lowest FPE. A larger order that is only marginally better explains noise, not dynamics.
//! 2. **Across methods** — the paper requires white residuals for a model to be trusted, so the per-method choices
//!    are ranked by: residuals white first, then residuals uncorrelated with the input; among the best of those,
//!    fits within [`SelectOptions::fit_tolerance`] (default 1 percentage point) of the best count as equal and the
//!    smallest order wins, then the higher simulated-output fit. (With coloured noise `e/F`, LS of order `m + n_F`
//!    is an exact ARX description `F A y = F B x + e` with white residuals and the same fit as GLS of order `m`;
//!    the parsimony step keeps the plant's order.) IV's residuals are its equation errors, which it does not whiten:
//!    with coloured noise IV fails the whiteness test even at the true structure, so GLS is preferred then.
//! 3. **No white residuals anywhere** (real data: friction, quantization, nonlinearity) — the FPE rule would then
//!    favour high orders that model the coloured error; the choice falls instead on the paper's other criterion, the
//!    simulated against the measured output, over every candidate: the smallest order within the fit tolerance of
//!    the best fit among the stable models.
//!
//! Throughout, a candidate with a pole outside the unit circle (its simulation diverges, however well it fits a finite
//! record) counts as not white and is only chosen when no stable candidate exists.
//!
//! The rule is the one printed by [`StructureTable::to_text`] and stored in [`StructureTable::reason`], so a
//! reader can check it against the table.

use std::fmt::Write as _;
use std::ops::RangeInclusive;

use serde::Serialize;

use crate::joint::arx::gls::GlsOptions;
use crate::joint::arx::iv::IvOptions;
use crate::joint::arx::{self, ArxModel, Estimate, IdentError, Series};

/// An estimation method with its options.
#[derive(Debug, Clone)]
pub enum Method {
    /// Least squares ([`arx::ls::estimate`]).
    Ls,
    /// Instrumental variables ([`arx::iv::estimate`]).
    Iv(IvOptions),
    /// Generalized least squares ([`arx::gls::estimate`]).
    Gls(GlsOptions),
}

impl Method {
    /// The method's short name: `"LS"`, `"IV"` or `"GLS"`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Ls => "LS",
            Method::Iv(_) => "IV",
            Method::Gls(_) => "GLS",
        }
    }

    /// Estimates an ARX model of the given order and delay with this method.
    pub fn estimate(&self, series: &Series, order: usize, delay: usize) -> Result<Estimate, IdentError> {
        match self {
            Method::Ls => arx::ls::estimate(series, order, delay),
            Method::Iv(options) => arx::iv::estimate(series, order, delay, options),
            Method::Gls(options) => arx::gls::estimate(series, order, delay, options),
        }
    }

    /// LS, IV and GLS, each with its default options.
    pub fn all() -> Vec<Method> {
        vec![Method::Ls, Method::Iv(IvOptions::default()), Method::Gls(GlsOptions::default())]
    }
}

/// Options of [`select`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelectOptions {
    /// Number of lags `L` of the correlation tests (reduced to `N/4` for short records).
    pub lags: usize,
    /// The band is `±band_z/√N`; 2.58 is the two-sided 99 % point of the normal distribution.
    pub band_z: f64,
    /// Relative FPE tolerance of the recommendation rule (0.01 = within 1 % of the method's best).
    pub fpe_tolerance: f64,
    /// Fits within this many percentage points of the best count as equal when methods are compared.
    pub fit_tolerance: f64,
    /// The most candidates (methods × orders × delays) one search may try; more is an error
    /// ([`IdentError::TooManyCandidates`]) rather than hours of work. Default 1000 (the default search has 96).
    pub max_candidates: usize,
    /// The highest order one search may try (default 100; a joint's models have orders of a few units, and the work
    /// of a candidate grows as the square of its order).
    pub max_order: usize,
}

impl Default for SelectOptions {
    fn default() -> Self {
        SelectOptions {
            lags: 20,
            band_z: 2.58,
            fpe_tolerance: 0.01,
            fit_tolerance: 1.0,
            max_candidates: 1000,
            max_order: 100,
        }
    }
}

/// The outcome of one correlation test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrelationTest {
    /// Lags tested (`1 … lags`).
    pub lags: usize,
    /// Half-width of the confidence band, `band_z/√N`.
    pub band: f64,
    /// Largest `|r(k)|` over the lags.
    pub max_abs: f64,
    /// The lag of that largest value.
    pub max_lag: usize,
    /// Number of lags with `|r(k)|` outside the band.
    pub outside: usize,
    /// Lags allowed outside for the test to pass, `⌈0.05 lags⌉`.
    pub allowed: usize,
    /// `outside ≤ allowed`.
    pub passed: bool,
}

/// The figures of merit of one estimated candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Number of residuals `N` used by the criteria.
    pub samples: usize,
    /// Number of parameters `p = 2m`.
    pub parameters: usize,
    /// Loss per sample `V`.
    pub loss: f64,
    /// Final prediction error `V (N + p)/(N − p)`.
    pub fpe: f64,
    /// Akaike's criterion `N ln V + 2p`.
    pub aic: f64,
    /// Residual autocorrelation test.
    pub whiteness: CorrelationTest,
    /// Residual–input cross-correlation test.
    pub cross_correlation: CorrelationTest,
    /// Simulated-output fit in percent (`-inf` when the simulation diverges).
    pub fit_percent: f64,
    /// Iterations of the estimator (1 for LS).
    pub iterations: usize,
    /// Whether the estimator met its stopping rule.
    pub converged: bool,
    /// No pole outside the unit circle, but for an integrator that drifted just past `z = 1` (real, within 1e-3),
    /// which the paper corrects: a model whose simulation diverges is never recommended while a stable one exists.
    pub stable: bool,
}

/// One line of the table: a (method, order, delay) candidate and its outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// `"LS"`, `"IV"` or `"GLS"`.
    pub method: &'static str,
    /// Index of the method in the `methods` slice given to [`select`].
    pub method_index: usize,
    /// Order `m`.
    pub order: usize,
    /// Delay `d`.
    pub delay: usize,
    /// The estimated model, when the estimation succeeded.
    pub model: Option<ArxModel>,
    /// Its figures of merit, when the estimation succeeded.
    pub metrics: Option<Metrics>,
    /// Why the estimation failed, otherwise.
    pub error: Option<String>,
    /// The full estimate (covariance, noise filter), when the estimation succeeded; not serialized. Its residuals
    /// are not kept (on a long record they would hold a copy of the record per candidate): the metrics have their
    /// tests.
    #[serde(skip)]
    pub estimate: Option<Estimate>,
}

/// The result of [`select`]: every candidate, and the recommended one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructureTable {
    /// Samples in the record.
    pub samples: usize,
    /// The options used.
    pub options: SelectOptions,
    /// The candidates, by method, then order, then delay.
    pub rows: Vec<Row>,
    /// Index into `rows` of the recommended candidate.
    pub recommended: Option<usize>,
    /// The rule that chose it and the figures behind the choice, in words.
    pub reason: String,
}

impl StructureTable {
    /// The recommended row.
    pub fn recommended_row(&self) -> Option<&Row> {
        self.recommended.and_then(|i| self.rows.get(i))
    }

    /// The recommended model.
    pub fn recommended_model(&self) -> Option<&ArxModel> {
        self.recommended_row().and_then(|r| r.model.as_ref())
    }

    /// The candidate whose simulated output fits best (the highest finite [`Metrics::fit_percent`]; the first of
    /// equals), with its fit — the paper's other criterion, which the recommendation weighs after the residual tests.
    pub fn best_fit_row(&self) -> Option<(&Row, f64)> {
        self.rows
            .iter()
            .filter_map(|r| r.metrics.as_ref().map(|m| (r, m.fit_percent)))
            .filter(|(_, f)| f.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The table as text for a person: one line per candidate, `*` marks the recommended one; the whiteness and
    /// cross-correlation columns read `max|r| out/lags` followed by `ok` or `NO`.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let band = self.rows.iter().find_map(|r| r.metrics.as_ref()).map(|m| m.whiteness.band);
        let _ = write!(s, "structure selection on {} samples", self.samples);
        if let Some(b) = band {
            let _ = write!(s, "; correlation band ±{b:.4} (99 %)");
        }
        s.push('\n');
        let _ = writeln!(
            s,
            "  {:<4} {:>2} {:>2}  {:>11} {:>11} {:>11}  {:<18} {:<18} {:>8}",
            "meth", "m", "d", "loss/sample", "FPE", "AIC", "whiteness", "cross-corr x", "fit %"
        );
        for (i, row) in self.rows.iter().enumerate() {
            let mark = if Some(i) == self.recommended { '*' } else { ' ' };
            match &row.metrics {
                Some(m) => {
                    let _ = writeln!(
                        s,
                        "{mark} {:<4} {:>2} {:>2}  {:>11.4e} {:>11.4e} {:>11.4e}  {:<18} {:<18} {:>8}",
                        row.method,
                        row.order,
                        row.delay,
                        m.loss,
                        m.fpe,
                        m.aic,
                        corr_text(&m.whiteness),
                        corr_text(&m.cross_correlation),
                        fit_text(m.fit_percent),
                    );
                }
                None => {
                    let _ = writeln!(
                        s,
                        "{mark} {:<4} {:>2} {:>2}  failed: {}",
                        row.method,
                        row.order,
                        row.delay,
                        row.error.as_deref().unwrap_or("unknown error")
                    );
                }
            }
        }
        let _ = writeln!(s, "recommended: {}", self.reason);
        s
    }
}

/// Inside or on the unit circle, or an integrator that drifted just past `z = 1` (real, within 1e-3 of 1): the
/// paper corrects such a pole rather than rejecting the model, and over a record it behaves like the integrator.
fn acceptable_pole(z: nalgebra::Complex<f64>) -> bool {
    z.norm() <= 1.0 + 1e-9 || (z.im == 0.0 && (z.re - 1.0).abs() <= 1e-3)
}

/// A fit in percent for the table: two decimals, or a word when the simulation diverges (a fit below −1000 %
/// carries no information beyond that).
fn fit_text(fit: f64) -> String {
    if fit.is_nan() {
        "n/a".into()
    } else if fit < -1000.0 {
        "diverges".into()
    } else {
        format!("{fit:.2}")
    }
}

fn corr_text(t: &CorrelationTest) -> String {
    format!("{:.3} {:>2}/{:<2} {}", t.max_abs, t.outside, t.lags, if t.passed { "ok" } else { "NO" })
}

/// Estimates every (method, order, delay) combination and recommends one (see the module documentation for the
/// criteria and the rule).
///
/// The sizes are checked first (see [`select_with_progress`]): an order or delay the data cannot fit, an order above
/// [`SelectOptions::max_order`] or more than [`SelectOptions::max_candidates`] candidates is an error before any
/// estimation. A candidate whose estimation fails (e.g. collinear regressors at a high order, or GLS's filter taking
/// too many samples) is kept in the table with its error; the call fails only on invalid arguments, bad data, or
/// when no candidate at all could be estimated (with the first candidate's error).
pub fn select(
    series: &Series,
    methods: &[Method],
    orders: RangeInclusive<usize>,
    delays: RangeInclusive<usize>,
    options: &SelectOptions,
) -> Result<StructureTable, IdentError> {
    select_with_progress(series, methods, orders, delays, options, &mut |_, _| {})
}

/// [`select`], calling `progress(candidates done, candidates)` after each candidate (for a progress bar on a long
/// record).
///
/// Before any estimation the sizes are checked against the data: the number of candidates against
/// [`SelectOptions::max_candidates`], and the smallest and largest order and delay against the samples (LS needs
/// `3·order + delay + 1`), so that what cannot be fit is refused with the largest order or delay that can.
pub fn select_with_progress(
    series: &Series,
    methods: &[Method],
    orders: RangeInclusive<usize>,
    delays: RangeInclusive<usize>,
    options: &SelectOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<StructureTable, IdentError> {
    if methods.is_empty() {
        return Err(IdentError::InvalidOption("structure selection needs at least one estimation method".into()));
    }
    if orders.is_empty() {
        return Err(IdentError::InvalidOption(format!(
            "the range of orders {}..={} is empty: give the smallest order first, e.g. 1..=8",
            orders.start(),
            orders.end()
        )));
    }
    if *orders.start() == 0 {
        return Err(IdentError::InvalidOption(
            "order 0 is not a model (no parameters): the orders must start at 1".into(),
        ));
    }
    if delays.is_empty() {
        return Err(IdentError::InvalidOption(format!(
            "the range of delays {}..={} is empty: give the smallest delay first, e.g. 0..=3",
            delays.start(),
            delays.end()
        )));
    }
    if options.lags == 0 {
        return Err(IdentError::InvalidOption("the correlation tests need at least one lag".into()));
    }
    if !(options.band_z.is_finite() && options.band_z > 0.0) {
        return Err(IdentError::InvalidOption(format!(
            "the confidence band factor must be a positive number, got {}",
            options.band_z
        )));
    }
    if !(options.fpe_tolerance.is_finite() && options.fpe_tolerance >= 0.0) {
        return Err(IdentError::InvalidOption(format!(
            "the FPE tolerance must be a non-negative number, got {}",
            options.fpe_tolerance
        )));
    }
    if !(options.fit_tolerance.is_finite() && options.fit_tolerance >= 0.0) {
        return Err(IdentError::InvalidOption(format!(
            "the fit tolerance must be a non-negative number of percentage points, got {}",
            options.fit_tolerance
        )));
    }
    let candidates = methods
        .len()
        .saturating_mul(orders.end() - orders.start() + 1)
        .saturating_mul(delays.end() - delays.start() + 1);
    if candidates > options.max_candidates {
        return Err(IdentError::TooManyCandidates { candidates, max: options.max_candidates });
    }
    if *orders.end() > options.max_order {
        return Err(IdentError::OrderBeyondLimit { order: *orders.end(), max: options.max_order });
    }
    series.validate()?;
    check_sizes(series.output.len(), &orders, &delays)?;
    let y_mean = mean(&series.output);
    let y_spread = series.output.iter().map(|v| (v - y_mean).powi(2)).sum::<f64>().sqrt();
    if y_spread == 0.0 || !y_spread.is_finite() {
        return Err(IdentError::NotExciting { reason: "the output is constant".into() });
    }

    let mut rows = Vec::new();
    let mut first_error = None;
    for (method_index, method) in methods.iter().enumerate() {
        for order in orders.clone() {
            for delay in delays.clone() {
                let mut row = Row {
                    method: method.name(),
                    method_index,
                    order,
                    delay,
                    model: None,
                    metrics: None,
                    error: None,
                    estimate: None,
                };
                match method.estimate(series, order, delay) {
                    Ok(mut est) => {
                        row.metrics = Some(metrics(series, &est, options));
                        est.residuals = Vec::new();
                        row.model = Some(est.model.clone());
                        row.estimate = Some(est);
                    }
                    Err(e) => {
                        row.error = Some(e.to_string());
                        first_error.get_or_insert(e);
                    }
                }
                rows.push(row);
                progress(rows.len(), candidates);
            }
        }
    }
    if rows.iter().all(|r| r.metrics.is_none()) {
        return Err(first_error.unwrap_or_else(|| IdentError::InvalidOption("no candidate was estimated".into())));
    }
    let (recommended, reason) = recommend(&rows, methods, options);
    Ok(StructureTable { samples: series.output.len(), options: options.clone(), rows, recommended, reason })
}

/// Checks that the smallest order with the smallest delay, the largest order with the smallest delay and the
/// largest delay with the smallest order each leave LS at least one degree of freedom (`N ≥ 3m + d + 1`).
fn check_sizes(
    samples: usize,
    orders: &RangeInclusive<usize>,
    delays: &RangeInclusive<usize>,
) -> Result<(), IdentError> {
    let needed = |m: usize, d: usize| m.saturating_mul(3).saturating_add(d).saturating_add(1);
    let (m0, d0) = (*orders.start(), *delays.start());
    if samples < needed(m0, d0) {
        return Err(IdentError::TooFewSamples { samples, order: m0, delay: d0, needed: needed(m0, d0) });
    }
    let room = samples - 1;
    if samples < needed(*orders.end(), d0) {
        return Err(IdentError::RangeTooLarge {
            what: "order",
            value: *orders.end(),
            needed: needed(*orders.end(), d0),
            samples,
            limit: Some((room - d0) / 3),
        });
    }
    if samples < needed(m0, *delays.end()) {
        return Err(IdentError::RangeTooLarge {
            what: "delay",
            value: *delays.end(),
            needed: needed(m0, *delays.end()),
            samples,
            limit: Some(room - 3 * m0),
        });
    }
    Ok(())
}

/// The simulated-output fit `100·(1 − ‖y − ŷ‖/‖y − ȳ‖)` in percent of the measured `y` by the simulated `ŷ` (over
/// the samples both have); `-inf` when the simulation is not finite, NaN for a constant `y` or no samples.
pub fn fit_percent(y: &[f64], y_hat: &[f64]) -> f64 {
    let n = y.len().min(y_hat.len());
    if n == 0 {
        return f64::NAN;
    }
    let mean = y[..n].iter().sum::<f64>() / n as f64;
    let spread = y[..n].iter().map(|v| (v - mean).powi(2)).sum::<f64>().sqrt();
    let error = y[..n].iter().zip(y_hat).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    let fit = 100.0 * (1.0 - error / spread);
    if fit.is_finite() {
        fit
    } else if error.is_finite() {
        f64::NAN
    } else {
        f64::NEG_INFINITY
    }
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

fn metrics(series: &Series, est: &Estimate, options: &SelectOptions) -> Metrics {
    let n = est.residuals.len();
    let p = 2 * est.model.order();
    let v = est.loss;
    let fpe = if n > p { v * (n + p) as f64 / (n - p) as f64 } else { f64::INFINITY };
    let aic = n as f64 * v.max(f64::MIN_POSITIVE).ln() + 2.0 * p as f64;

    // Residual j belongs to sample `start + j`: the residuals end with the record.
    let start = series.input.len().saturating_sub(n);
    let e_mean = mean(&est.residuals);
    let e: Vec<f64> = est.residuals.iter().map(|r| r - e_mean).collect();
    let x_window = &series.input[start..];
    let x_mean = mean(x_window);
    let x: Vec<f64> = series.input.iter().map(|v| v - x_mean).collect();
    let lags = options.lags.min(n / 4).max(1);
    let band = options.band_z / (n.max(1) as f64).sqrt();

    let ee: f64 = e.iter().map(|v| v * v).sum();
    let xx: f64 = x_window.iter().map(|v| (v - x_mean).powi(2)).sum();
    let auto: Vec<f64> = (1..=lags)
        .map(|k| {
            if ee <= 0.0 || k >= n { 0.0 } else { e[..n - k].iter().zip(&e[k..]).map(|(a, b)| a * b).sum::<f64>() / ee }
        })
        .collect();
    let cross: Vec<f64> = (1..=lags)
        .map(|k| {
            let denom = (ee * xx).sqrt();
            if denom <= 0.0 {
                return 0.0;
            }
            let sum: f64 =
                e.iter().enumerate().filter_map(|(j, ej)| (start + j).checked_sub(k).map(|t| ej * x[t])).sum();
            sum / denom
        })
        .collect();

    let fit = fit_percent(&series.output, &est.model.simulate(&series.input));
    Metrics {
        samples: n,
        parameters: p,
        loss: v,
        fpe,
        aic,
        whiteness: correlation_test(&auto, band),
        cross_correlation: correlation_test(&cross, band),
        fit_percent: if fit.is_finite() { fit } else { f64::NEG_INFINITY },
        iterations: est.iterations,
        converged: est.converged,
        stable: crate::joint::linear::poles(&est.model).iter().all(|z| acceptable_pole(*z)),
    }
}

fn correlation_test(r: &[f64], band: f64) -> CorrelationTest {
    let (max_lag, max_abs) =
        r.iter().enumerate().fold((1, 0.0f64), |acc, (i, v)| if v.abs() > acc.1 { (i + 1, v.abs()) } else { acc });
    let outside = r.iter().filter(|v| v.abs() > band || !v.is_finite()).count();
    let allowed = r.len().div_ceil(20);
    CorrelationTest { lags: r.len(), band, max_abs, max_lag, outside, allowed, passed: outside <= allowed }
}

/// The per-method choice (rule step 1), as an index into `rows`.
fn choose_for_method(rows: &[Row], method_index: usize, tolerance: f64) -> Option<(usize, f64)> {
    let candidates: Vec<(usize, &Metrics)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.method_index == method_index)
        .filter_map(|(i, r)| r.metrics.as_ref().filter(|m| m.fpe.is_finite()).map(|m| (i, m)))
        .collect();
    let best = candidates.iter().map(|(_, m)| m.fpe).fold(f64::INFINITY, f64::min);
    if !best.is_finite() {
        return None;
    }
    let limit = best * (1.0 + tolerance);
    let adequate = candidates.iter().filter(|(_, m)| m.fpe <= limit);
    let chosen = adequate.min_by(|(i, a), (j, b)| {
        rows[*i].order.cmp(&rows[*j].order).then(a.fpe.total_cmp(&b.fpe)).then(rows[*i].delay.cmp(&rows[*j].delay))
    })?;
    Some((chosen.0, best))
}

fn recommend(rows: &[Row], methods: &[Method], options: &SelectOptions) -> (Option<usize>, String) {
    let per_method: Vec<(usize, f64)> =
        (0..methods.len()).filter_map(|k| choose_for_method(rows, k, options.fpe_tolerance)).collect();
    let stable = |i: usize| rows[i].metrics.as_ref().is_some_and(|m| m.stable);
    let key = |i: usize| {
        let m = rows[i].metrics.as_ref();
        let white = m.is_some_and(|m| m.whiteness.passed && m.stable);
        let uncorrelated = m.is_some_and(|m| m.cross_correlation.passed);
        let fit =
            m.map_or(f64::NEG_INFINITY, |m| if m.fit_percent.is_nan() { f64::NEG_INFINITY } else { m.fit_percent });
        (white, uncorrelated, fit)
    };
    // The best tier of (white, uncorrelated); within it the fits near the best count as equal, and the smallest
    // order among them wins (then the fit, then the method listed first).
    let Some(tier) = per_method
        .iter()
        .map(|(i, _)| {
            let (w, u, _) = key(*i);
            (w, u)
        })
        .max()
    else {
        return (None, "no candidate has a finite FPE".into());
    };
    // No candidate has white residuals (real data: friction, quantization, nonlinearity): the FPE rule then favours
    // high orders that only model the coloured error. Fall back on the paper's other criterion, the simulated output
    // against the measured one, over every candidate: the smallest order within the fit tolerance of the best fit.
    if !tier.0 {
        let fit_of = |i: usize| key(i).2;
        let any_stable = (0..rows.len()).any(stable);
        let all: Vec<usize> =
            (0..rows.len()).filter(|&i| rows[i].metrics.is_some() && (stable(i) || !any_stable)).collect();
        let best_fit = all.iter().map(|&i| fit_of(i)).fold(f64::NEG_INFINITY, f64::max);
        if best_fit.is_finite()
            && let Some(&chosen) =
                all.iter().filter(|&&i| fit_of(i) >= best_fit - options.fit_tolerance).min_by(|&&a, &&b| {
                    rows[a].order.cmp(&rows[b].order).then(fit_of(b).total_cmp(&fit_of(a))).then(a.cmp(&b))
                })
        {
            let row = &rows[chosen];
            let reason = format!(
                "{} m={} d={}: no candidate has white residuals, so the choice falls on the simulated-output fit: the \
                 smallest order within {} points of the best fit of a stable model ({:.2} %); fit {:.2} %",
                methods[row.method_index].name(),
                row.order,
                row.delay,
                options.fit_tolerance,
                best_fit,
                fit_of(chosen)
            );
            return (Some(chosen), reason);
        }
    }
    let in_tier: Vec<(usize, f64)> = per_method
        .iter()
        .copied()
        .filter(|(i, _)| {
            let (w, u, _) = key(*i);
            (w, u) == tier
        })
        .collect();
    let best_fit = in_tier.iter().map(|(i, _)| key(*i).2).fold(f64::NEG_INFINITY, f64::max);
    let Some(&(chosen, best)) =
        in_tier.iter().filter(|(i, _)| key(*i).2 >= best_fit - options.fit_tolerance).min_by(|(a, _), (b, _)| {
            rows[*a].order.cmp(&rows[*b].order).then(key(*b).2.total_cmp(&key(*a).2)).then(a.cmp(b))
        })
    else {
        return (None, "no candidate has a finite FPE".into());
    };
    let row = &rows[chosen];
    let Some(m) = row.metrics.as_ref() else {
        return (None, "no candidate has a finite FPE".into());
    };
    let mut reason = format!(
        "{} m={} d={}: the smallest order whose FPE ({:.4e}) is within {} % of the best {} FPE ({:.4e}); residuals {} \
         ({}/{} lags outside), {} with the input ({}/{} lags outside); fit {:.2} %",
        row.method,
        row.order,
        row.delay,
        m.fpe,
        options.fpe_tolerance * 100.0,
        row.method,
        best,
        if m.whiteness.passed { "white" } else { "NOT white" },
        m.whiteness.outside,
        m.whiteness.lags,
        if m.cross_correlation.passed { "uncorrelated" } else { "CORRELATED" },
        m.cross_correlation.outside,
        m.cross_correlation.lags,
        m.fit_percent,
    );
    if per_method.len() > 1 {
        let others: Vec<String> = per_method
            .iter()
            .filter(|(i, _)| *i != chosen)
            .map(|(i, _)| {
                let r = &rows[*i];
                let (w, u, f) = key(*i);
                format!(
                    "{} m={} d={} ({}, {}, fit {:.2} %)",
                    r.method,
                    r.order,
                    r.delay,
                    if w { "white" } else { "not white" },
                    if u { "uncorrelated" } else { "correlated" },
                    f
                )
            })
            .collect();
        let _ = write!(
            reason,
            "; preferred over {} (rank: white residuals, then uncorrelated with the input, then the smallest order \
             among fits within {} percentage points of the best, then fit)",
            others.join(", "),
            options.fit_tolerance
        );
    }
    (Some(chosen), reason)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(order: usize, fit: f64, stable: bool, white: bool) -> Row {
        let test = CorrelationTest {
            lags: 20,
            band: 0.05,
            max_abs: if white { 0.01 } else { 0.5 },
            max_lag: 1,
            outside: if white { 0 } else { 20 },
            allowed: 1,
            passed: white,
        };
        Row {
            method: "LS",
            method_index: 0,
            order,
            delay: 0,
            model: None,
            metrics: Some(Metrics {
                samples: 1000,
                parameters: 2 * order,
                loss: 1.0 / order as f64,
                fpe: 1.0 / order as f64,
                aic: 0.0,
                whiteness: test.clone(),
                cross_correlation: test,
                fit_percent: fit,
                iterations: 1,
                converged: true,
                stable,
            }),
            error: None,
            estimate: None,
        }
    }

    #[test]
    fn an_unstable_candidate_is_not_recommended_while_a_stable_one_exists() {
        let options = SelectOptions::default();
        let methods = [Method::Ls];
        // Nothing white: the fit decides, but the better-fitting unstable order 2 must lose to the stable order 3.
        let rows = vec![row(1, 40.0, true, false), row(2, 90.0, false, false), row(3, 80.0, true, false)];
        let (chosen, reason) = recommend(&rows, &methods, &options);
        assert_eq!(chosen, Some(2), "{reason}");
        // A white but unstable candidate counts as not white.
        let rows = vec![row(1, 60.0, true, false), row(2, 95.0, false, true)];
        let (chosen, reason) = recommend(&rows, &methods, &options);
        assert_eq!(chosen, Some(0), "{reason}");
        // With no stable candidate at all, the best fit is still reported.
        let rows = vec![row(1, 50.0, false, false), row(2, 70.0, false, false)];
        assert_eq!(recommend(&rows, &methods, &options).0, Some(1));
    }

    #[test]
    fn fit_is_100_for_a_perfect_simulation() {
        let y = [1.0, 2.0, 3.0, 2.0];
        assert!((fit_percent(&y, &y) - 100.0).abs() < 1e-12);
        // The mean is the fit of 0 %.
        assert!((fit_percent(&y, &[2.0; 4])).abs() < 1e-12);
        assert_eq!(fit_percent(&y, &[f64::INFINITY; 4]), f64::NEG_INFINITY);
        assert!(fit_percent(&[1.0; 3], &[0.0; 3]).is_nan(), "a constant output has no spread to fit");
    }

    #[test]
    fn the_best_fit_row_is_the_highest_finite_fit() {
        let table = |rows: Vec<Row>| StructureTable {
            samples: 1000,
            options: SelectOptions::default(),
            rows,
            recommended: Some(0),
            reason: String::new(),
        };
        let t =
            table(vec![row(1, 40.0, true, true), row(2, f64::NEG_INFINITY, false, false), row(3, 80.0, true, false)]);
        let (best, fit) = t.best_fit_row().expect("finite fits");
        assert_eq!((best.order, fit), (3, 80.0));
        assert!(table(vec![row(1, f64::NAN, true, true)]).best_fit_row().is_none());
    }
}
