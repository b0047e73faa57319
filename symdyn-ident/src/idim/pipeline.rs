//! The whole identification of a record: resampling, preprocessing, the stacked regressor, the estimate, the
//! torque prediction on the estimation data and on held-out data, and the estimate's physical consistency with the
//! nearest consistent estimate's torque prediction on the held-out data.

use symdyn_model::RobotModel;

use super::IdimError;
use super::consistency::{Consistency, ConsistencyOptions, check_consistency};
use super::estimate::{Estimate, EstimateOptions, estimate};
use super::preprocess::{Prepared, Preprocess, Preprocessing, Samples};
use super::record::{Record, Uniform};
use super::regressor::{FrictionTerms, Layout, Observation};
use super::validation::{Validation, merge, validate};

/// Options of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// Filtering, differentiation, decimation.
    pub preprocess: Preprocess,
    /// Friction columns added where the model lacks them.
    pub friction: FrictionTerms,
    /// Least squares.
    pub estimate: EstimateOptions,
    /// Without a validation record: the fraction of the run used for the estimation, the rest held out for the
    /// validation figure. Default `Some(0.8)` (the last 20 % held out); `None` estimates from the whole run and
    /// reports no validation.
    pub estimation_fraction: Option<f64>,
    /// The physical-consistency check of the estimate ([`check_consistency`]); default on with its default options,
    /// `None` skips it.
    pub consistency: Option<ConsistencyOptions>,
}

impl Default for IdentifyOptions {
    fn default() -> IdentifyOptions {
        IdentifyOptions {
            preprocess: Preprocess::default(),
            friction: FrictionTerms::default(),
            estimate: EstimateOptions::default(),
            estimation_fraction: Some(0.8),
            consistency: Some(ConsistencyOptions::default()),
        }
    }
}

/// The result of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct Identification<const N: usize> {
    /// The parameters identified.
    pub layout: Layout,
    /// The estimate and its statistics.
    pub estimate: Estimate,
    /// The preprocessing of the estimation data.
    pub preprocessing: Preprocessing,
    /// The estimation samples (filtered and decimated).
    pub samples: Samples<N>,
    /// Measured against predicted torques on the estimation data.
    pub fit: Validation<N>,
    /// Measured against predicted torques on the validation data (the validation record, or the held-out end of
    /// the run), at every sample between the filter's edges (not decimated).
    pub validation: Option<Validation<N>>,
    /// The physical consistency of the estimate, when checked ([`IdentifyOptions::consistency`]).
    pub consistency: Option<ConsistencyReport<N>>,
}

/// The physical consistency of an identification's estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct ConsistencyReport<const N: usize> {
    /// The check, with the nearest consistent estimate when the estimate is not consistent.
    pub check: Consistency,
    /// When the estimate is not consistent: measured against predicted torques of the nearest consistent estimate
    /// ([`Consistency::corrected`]) on the same validation samples as [`Identification::validation`].
    pub validation: Option<Validation<N>>,
}

/// The record(s) the estimation and the validation use, following `estimation_fraction`.
pub fn estimation_and_validation(
    data: &Record,
    validation: Option<&Record>,
    estimation_fraction: Option<f64>,
) -> Result<(Record, Option<Record>), IdimError> {
    match (validation, estimation_fraction) {
        (Some(v), _) => Ok((data.clone(), Some(v.clone()))),
        (None, Some(f)) => {
            let (a, b) = data.split(f)?;
            Ok((a, Some(b)))
        }
        (None, None) => Ok((data.clone(), None)),
    }
}

/// Preprocesses a record: uniform grid, filtering, differentiation, decimation. Without a given cutoff, the
/// rule's for this record's motion.
pub fn prepare<const N: usize>(record: &Record, options: &Preprocess) -> Result<Prepared<N>, IdimError> {
    options.run(&uniform::<N>(record)?)
}

/// The record on a uniform grid, checked to have `N` joints.
fn uniform<const N: usize>(record: &Record) -> Result<Uniform, IdimError> {
    if record.joints() != N {
        return Err(IdimError::ColumnCount {
            input: record.source.clone(),
            what: "position signals",
            got: record.joints(),
            joints: N,
        });
    }
    record.uniform()
}

/// Preprocesses the estimation record and the validation record (if any) alike: without a given cutoff, the
/// rule's is chosen once, from the estimation record's motion, with the range of the shorter of the two
/// ([`Preprocess::choose_cutoff`]), and applied to both. [`prepare_runs`] with one run.
pub fn prepare_both<const N: usize>(
    estimation: &Record,
    validation: Option<&Record>,
    options: &Preprocess,
) -> Result<(Prepared<N>, Option<Prepared<N>>), IdimError> {
    let first = uniform::<N>(estimation)?;
    let second = validation.map(uniform::<N>).transpose()?;
    let (mut prepared, other) = prepare_runs::<N>(vec![first], second, options)?;
    Ok((prepared.remove(0), other))
}

/// Preprocesses estimation runs and a validation record (if any) alike, each on its own: without a given cutoff,
/// the rule's is chosen once, from the motion of the longest run, with the range of the shortest record
/// ([`Preprocess::choose_cutoff`]), and applied to all. Each grid is dropped once preprocessed.
pub fn prepare_runs<const N: usize>(
    runs: Vec<Uniform>,
    validation: Option<Uniform>,
    options: &Preprocess,
) -> Result<(Vec<Prepared<N>>, Option<Prepared<N>>), IdimError> {
    let Some(longest) = runs.iter().max_by_key(|g| g.len()) else {
        return Err(IdimError::InvalidOption { option: "data", message: "no run to identify from".into() });
    };
    let shortest = runs.iter().chain(validation.as_ref()).map(Uniform::len).min().unwrap_or(0);
    let choice = options.choose_cutoff(longest, shortest)?;
    let prepared =
        runs.into_iter().map(|g| options.run_with::<N>(&g, choice.clone())).collect::<Result<Vec<_>, _>>()?;
    let other = validation.map(|v| options.run_with::<N>(&v, choice)).transpose()?;
    Ok((prepared, other))
}

/// Identifies the base parameters of `model` and the friction of `options.friction` from `data`; validates on
/// `validation` or, without it, on the held-out end of `data` (see [`IdentifyOptions::estimation_fraction`]).
/// [`identify_runs`] with one run.
pub fn identify<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    data: &Record,
    validation: Option<&Record>,
    options: &IdentifyOptions,
) -> Result<Identification<N>, IdimError> {
    identify_runs(model, std::slice::from_ref(data), validation, options)
}

/// Identifies from several runs together (the excitation trajectories of a campaign, or the parts of a log split
/// at its gaps): each run is put on its own grid, filtered, differentiated and decimated on its own (its edges
/// dropped, no filter across two runs), with the one cutoff chosen from the longest run's motion (or given), and
/// the runs' stacked regressors are solved together. Without a validation record, the held-out part
/// ([`IdentifyOptions::estimation_fraction`]) is the end of the last run. The fit and the preprocessing report
/// cover all runs ([`Preprocessing::runs`]).
pub fn identify_runs<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    runs: &[Record],
    validation: Option<&Record>,
    options: &IdentifyOptions,
) -> Result<Identification<N>, IdimError> {
    let Some((last, earlier)) = runs.split_last() else {
        return Err(IdimError::InvalidOption { option: "data", message: "no run to identify from".into() });
    };
    let (last, check) = estimation_and_validation(last, validation, options.estimation_fraction)?;
    let grids = earlier.iter().chain(std::iter::once(&last)).map(uniform::<N>).collect::<Result<Vec<_>, _>>()?;
    let other = check.as_ref().map(uniform::<N>).transpose()?;
    // The split parts are copies: gridded, they are not needed (a long log holds its samples several times over).
    drop((last, check));
    let (prepared, other) = prepare_runs::<N>(grids, other, &options.preprocess)?;
    let layout = Layout::new(model, &options.friction);
    let mut obs = Observation::build(model, &layout, &prepared[0]);
    for p in &prepared[1..] {
        obs.append(&Observation::build(model, &layout, p));
    }
    let estimate = estimate(&obs, &layout.names, &options.estimate)?;
    let fit = merge(prepared.iter().map(|p| validate(model, &layout, &estimate.values, p)).collect());
    // The held-out error at every sample: decimated, it would depend on the samples the decimation keeps.
    let other = other.map(Prepared::every_sample);
    let validation = other.as_ref().map(|other| validate(model, &layout, &estimate.values, other));
    let consistency = match &options.consistency {
        Some(consistency_options) => {
            let check = check_consistency(model, &layout, &estimate, consistency_options)?;
            let validation = match &other {
                Some(other) if !check.consistent => Some(validate(model, &layout, &check.corrected, other)),
                _ => None,
            };
            Some(ConsistencyReport { check, validation })
        }
        None => None,
    };
    let mut samples = prepared[0].samples();
    let mut preprocessing = prepared[0].report.clone();
    for p in &prepared[1..] {
        samples.append(p.samples());
        preprocessing.raw_samples += p.report.raw_samples;
        preprocessing.samples += p.report.samples;
        preprocessing.runs += 1;
    }
    Ok(Identification { layout, estimate, preprocessing, samples, fit, validation, consistency })
}

/// A noise-free record of `model` following `trajectory`: positions, velocities and the torques of parameters
/// `theta` (in the order of `layout.names`: base parameters, then added friction) sampled at `rate` Hz from 0 to the
/// trajectory's duration, for trying the identification on data with a known answer.
pub fn simulate<M: RobotModel<N, B>, T: symdyn_control::Trajectory<N>, const N: usize, const B: usize>(
    model: &M,
    layout: &Layout,
    theta: &[f64],
    trajectory: &T,
    rate: f64,
) -> Result<Record, IdimError> {
    if theta.len() != layout.len() {
        return Err(IdimError::InvalidOption {
            option: "theta",
            message: format!("{} values for the {} parameters of the layout", theta.len(), layout.len()),
        });
    }
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(IdimError::InvalidOption { option: "rate", message: format!("{rate} Hz is not positive") });
    }
    let count = (trajectory.duration() * rate).floor() as usize + 1;
    let time: Vec<f64> = (0..count).map(|k| k as f64 / rate).collect();
    let mut q = Vec::with_capacity(count);
    let mut qd = Vec::with_capacity(count);
    let mut tau = Vec::with_capacity(count);
    for &t in &time {
        let r = trajectory.reference(t);
        q.push(r.q);
        qd.push(r.qd);
        tau.push(layout.torque(model, &r.q, &r.qd, &r.qdd, theta));
    }
    Record::from_samples(&format!("simulated {}", model.name()), &time, &q, Some(&qd), &tau)
}
