//! Ordinary and weighted least squares on the stacked system, the standard deviations of the estimates, the
//! condition number, the rank check that names what cannot be identified, and the essential parameters.

use nalgebra::DMatrix;

use super::IdimError;
use super::lsq::{Factor, JointFactors, SubsetFit};
use super::regressor::Observation;

/// The least-squares weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weighting {
    /// Ordinary least squares: every row weighs the same.
    Ordinary,
    /// Weighted least squares (Gautier): the rows of joint `j` weigh `1/σ̂_j`, `σ̂_j` the standard deviation of
    /// joint `j`'s ordinary least-squares residual, then re-estimated from the weighted fit's residuals until the
    /// `σ̂_j` settle within 1 % (at most 5 times: the OLS residual of a quiet joint also carries the errors that
    /// noisy joints put into shared parameters).
    Weighted,
}

/// Options of the essential-parameter search (Pham and Gautier).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EssentialOptions {
    /// The largest allowed growth of the (weighted) relative error over the full model's, in percentage points.
    pub max_error_increase: f64,
    /// Parameters with a relative standard deviation below this (%) are never dropped.
    pub min_relative_std: f64,
}

impl Default for EssentialOptions {
    /// 1 percentage point, 10 %.
    fn default() -> EssentialOptions {
        EssentialOptions { max_error_increase: 1.0, min_relative_std: 10.0 }
    }
}

/// How many times at most the weighted fit re-estimates the per-joint noise from its own residuals.
const REWEIGHTING: usize = 5;

/// Estimation options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateOptions {
    /// Ordinary or weighted least squares. Default weighted.
    pub weighting: Weighting,
    /// The regressor is rank-deficient when a singular value of the column-scaled stacked regressor is below
    /// `rank_tolerance` × the largest. Default `1e-9`.
    pub rank_tolerance: f64,
    /// Search the essential parameters; `None` skips it. Default on.
    pub essential: Option<EssentialOptions>,
}

impl Default for EstimateOptions {
    fn default() -> EstimateOptions {
        EstimateOptions {
            weighting: Weighting::Weighted,
            rank_tolerance: 1e-9,
            essential: Some(EssentialOptions::default()),
        }
    }
}

/// The essential parameters: the subset that explains the torques about as well as all of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Essential {
    /// Indices (into the estimate's names) of the parameters kept.
    pub kept: Vec<usize>,
    /// Their values when only they are estimated.
    pub values: Vec<f64>,
    /// Their standard deviations.
    pub std: Vec<f64>,
    /// Their relative standard deviations (%).
    pub relative_std_percent: Vec<f64>,
    /// The weighted relative error of the reduced model (%).
    pub relative_error_percent: f64,
    /// The weighted relative error of the full model (%).
    pub full_relative_error_percent: f64,
}

/// A least-squares estimate with its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Parameter names.
    pub names: Vec<String>,
    /// Estimated values.
    pub values: Vec<f64>,
    /// Standard deviations: the square roots of the diagonal of `σ̂² (WᵀW)⁻¹` for the weighted system, `σ̂²` its
    /// residual sum of squares over (rows − parameters).
    pub std: Vec<f64>,
    /// `100 · std / |value|`.
    pub relative_std_percent: Vec<f64>,
    /// The covariance matrix of the estimates.
    pub covariance: DMatrix<f64>,
    /// The condition number (largest over smallest singular value) of the stacked regressor with every column
    /// scaled to unit norm, rows unweighted.
    pub condition_number: f64,
    /// The weighting used.
    pub weighting: Weighting,
    /// `σ̂_j`: the residual standard deviation of joint `j` that set the weights `1/σ̂_j` (the ordinary
    /// least-squares residual's for [`Weighting::Ordinary`]).
    pub joint_noise_std: Vec<f64>,
    /// Root-mean-square torque error of the estimate per joint, on the data it was estimated from.
    pub rms_error: Vec<f64>,
    /// `100 ‖τ − τ̂‖ / ‖τ‖` over all joints, on the data it was estimated from.
    pub relative_error_percent: f64,
    /// Rows of the stacked system.
    pub rows: usize,
    /// `σ̂²`: the weighted residual sum of squares over (rows − parameters) (about 1 for weighted least squares).
    pub residual_variance: f64,
    /// The essential parameters, if searched.
    pub essential: Option<Essential>,
    /// `R_u`: upper triangular with `‖W_w (θ − θ̂)‖ = ‖R_u (θ − θ̂)‖`, `W_w` the weighted stacked regressor.
    pub information_factor: DMatrix<f64>,
}

impl Estimate {
    /// The index of parameter `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Estimates the parameters `names` (one per column of `obs`) by ordinary, then weighted least squares.
///
/// Errors: too few rows (fewer than twice the number of parameters), or a rank-deficient regressor — the error
/// names the parameters in each direction the data leave undetermined (a null vector of the column-scaled
/// regressor).
pub fn estimate(obs: &Observation, names: &[String], options: &EstimateOptions) -> Result<Estimate, IdimError> {
    let p = obs.columns;
    let rows = obs.rows();
    if names.len() != p {
        return Err(IdimError::InvalidOption {
            option: "names",
            message: format!("{} names for {p} regressor columns", names.len()),
        });
    }
    if rows < 2 * p || obs.samples() < 2 {
        return Err(IdimError::TooShort {
            input: "the stacked regressor".into(),
            samples: rows,
            needed: 2 * p,
            reason: "rows for the parameters (at least twice as many rows as parameters)",
        });
    }
    let ones = vec![1.0; obs.joints];
    let joints = JointFactors::new(obs);
    let ols = joints.combine(&ones);
    let (singular, v) = ols.singular();
    let condition_number = singular[0] / singular[p - 1];
    check_rank(&singular, &v, names, options.rank_tolerance)?;
    let all: Vec<usize> = (0..p).collect();
    let fit = ols.fit(&all);
    let theta_ols: Vec<f64> = (0..p).map(|i| fit.x[i] / ols.scale[i]).collect();
    let samples = obs.samples() as f64;
    let dof_share = 1.0 - p as f64 / rows as f64;
    let noise_std = |theta: &[f64]| -> Vec<f64> {
        joints.joint_residuals(theta).iter().map(|ss| (ss / (samples * dof_share)).sqrt()).collect()
    };
    let mut joint_noise_std = noise_std(&theta_ols);
    let weighted = match options.weighting {
        Weighting::Ordinary => ols,
        Weighting::Weighted => {
            let weights_of = |sd: &[f64]| -> Vec<f64> {
                let largest = sd.iter().copied().fold(0.0, f64::max);
                if largest > 0.0 { sd.iter().map(|s| 1.0 / s.max(1e-12 * largest)).collect() } else { ones.clone() }
            };
            let mut f = joints.combine(&weights_of(&joint_noise_std));
            // The OLS residual of a joint with little noise carries the errors that the noisier joints put into
            // the shared parameters, so its σ̂ comes out too large; the weighted fit's residuals give better
            // ones. Re-estimate until the σ̂ settle (within 1 %), at most REWEIGHTING times.
            for _ in 0..REWEIGHTING {
                let fit = f.fit(&all);
                let theta: Vec<f64> = (0..p).map(|i| fit.x[i] / f.scale[i]).collect();
                let next = noise_std(&theta);
                let settled =
                    next.iter().zip(&joint_noise_std).all(|(a, b)| (a - b).abs() <= 0.01 * b.max(f64::MIN_POSITIVE));
                joint_noise_std = next;
                f = joints.combine(&weights_of(&joint_noise_std));
                if settled {
                    break;
                }
            }
            f
        }
    };
    let fit = weighted.fit(&all);
    let values: Vec<f64> = (0..p).map(|i| fit.x[i] / weighted.scale[i]).collect();
    let sigma2 = fit.rss / (rows - p) as f64;
    let covariance =
        DMatrix::from_fn(p, p, |i, j| sigma2 * fit.unit_covariance[(i, j)] / (weighted.scale[i] * weighted.scale[j]));
    let std: Vec<f64> = (0..p).map(|i| covariance[(i, i)].max(0.0).sqrt()).collect();
    let relative_std_percent = values.iter().zip(&std).map(|(v, s)| relative(*s, *v)).collect();
    let residual = residuals(obs, &values);
    let per_joint = per_joint_sums(&residual, obs.joints);
    let rms_error = per_joint.iter().map(|ss| (ss / samples).sqrt()).collect();
    let yy: f64 = obs.y.iter().map(|v| v * v).sum();
    let rr: f64 = residual.iter().map(|v| v * v).sum();
    let relative_error_percent = 100.0 * (rr / yy).sqrt();
    let essential = options.essential.map(|o| essential(&weighted, &fit, o));
    let information_factor = DMatrix::from_fn(p, p, |i, j| weighted.r[i * p + j] * weighted.scale[j]);
    Ok(Estimate {
        names: names.to_vec(),
        values,
        std,
        relative_std_percent,
        covariance,
        condition_number,
        weighting: options.weighting,
        joint_noise_std,
        rms_error,
        relative_error_percent,
        rows,
        residual_variance: sigma2,
        essential,
        information_factor,
    })
}

/// `100 · std / |value|` (infinite for a zero value).
pub(crate) fn relative(std: f64, value: f64) -> f64 {
    if value == 0.0 { f64::INFINITY } else { 100.0 * std / value.abs() }
}

/// `y − W θ`.
pub(crate) fn residuals(obs: &Observation, theta: &[f64]) -> Vec<f64> {
    obs.predict(theta).iter().zip(&obs.y).map(|(p, y)| y - p).collect()
}

/// Sums of squares per joint of stacked rows.
pub(crate) fn per_joint_sums(stacked: &[f64], joints: usize) -> Vec<f64> {
    let mut sums = vec![0.0; joints];
    for (g, v) in stacked.iter().enumerate() {
        sums[g % joints] += v * v;
    }
    sums
}

/// Fails with [`IdimError::RankDeficient`] when a singular value is below `tolerance` × the largest, naming the
/// parameters of each null direction (components of at least 0.05 of the unit null vector, scaled coordinates).
pub(crate) fn check_rank(
    singular: &[f64],
    v: &DMatrix<f64>,
    names: &[String],
    tolerance: f64,
) -> Result<(), IdimError> {
    let p = singular.len();
    let largest = singular[0];
    let null: Vec<usize> = (0..p).filter(|&i| singular[i].is_nan() || singular[i] <= tolerance * largest).collect();
    if null.is_empty() {
        return Ok(());
    }
    let mut parameters: Vec<String> = Vec::new();
    let mut directions = Vec::new();
    for &i in &null {
        let column = v.column(i);
        let mut terms: Vec<(usize, f64)> =
            column.iter().enumerate().filter(|(_, c)| c.abs() >= 0.05).map(|(k, c)| (k, *c)).collect();
        terms.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        // Present each direction with a positive leading coefficient.
        let flip = if terms.first().is_some_and(|t| t.1 < 0.0) { -1.0 } else { 1.0 };
        let text = terms
            .iter()
            .enumerate()
            .map(|(n, &(k, c))| {
                let c = flip * c;
                let sign = if c < 0.0 {
                    "− "
                } else if n == 0 {
                    ""
                } else {
                    "+ "
                };
                format!("{sign}{:.3}·{}", c.abs(), names[k])
            })
            .collect::<Vec<_>>()
            .join(" ");
        directions.push(text);
        for (k, _) in terms {
            if !parameters.contains(&names[k]) {
                parameters.push(names[k].clone());
            }
        }
    }
    parameters.sort_by_key(|n| names.iter().position(|m| m == n));
    Err(IdimError::RankDeficient { rank: p - null.len(), columns: p, parameters, directions })
}

/// Pham and Gautier's essential parameters: repeatedly drop the parameter with the largest relative standard
/// deviation and estimate the rest again, while that deviation is at least `min_relative_std` % and the weighted
/// relative error stays within `max_error_increase` percentage points of the full model's.
fn essential(f: &Factor, full: &SubsetFit, options: EssentialOptions) -> Essential {
    let error = |fit: &SubsetFit| 100.0 * (fit.rss / f.yy).sqrt();
    let stats = |fit: &SubsetFit| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let s = fit.columns.len();
        let sigma2 = fit.rss / (f.rows.saturating_sub(s)).max(1) as f64;
        let mut values = Vec::with_capacity(s);
        let mut std = Vec::with_capacity(s);
        let mut rel = Vec::with_capacity(s);
        for (c, &i) in fit.columns.iter().enumerate() {
            let v = fit.x[c] / f.scale[i];
            let sd = (sigma2 * fit.unit_covariance[(c, c)]).max(0.0).sqrt() / f.scale[i];
            values.push(v);
            std.push(sd);
            rel.push(relative(sd, v));
        }
        (values, std, rel)
    };
    let full_error = error(full);
    let mut current = full.clone();
    loop {
        let (_, _, rel) = stats(&current);
        let Some((worst, &largest)) = rel.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else { break };
        if largest < options.min_relative_std || current.columns.len() <= 1 {
            break;
        }
        let mut columns = current.columns.clone();
        columns.remove(worst);
        let trial = f.fit(&columns);
        if error(&trial) - full_error > options.max_error_increase {
            break;
        }
        current = trial;
    }
    let (values, std, relative_std_percent) = stats(&current);
    Essential {
        kept: current.columns.clone(),
        values,
        std,
        relative_std_percent,
        relative_error_percent: error(&current),
        full_relative_error_percent: full_error,
    }
}
