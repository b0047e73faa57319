//! Base parameters: the minimal set of identifiable parameter combinations `β = K π` of a model, found numerically
//! (regressor sampled at random states, rank-revealing QR: [`base_params`]) and in closed form by grouping rules
//! ([`grouping`]); the two are compared and the numeric result decides. [`graph`] shows which base parameter acts on
//! which joint torque.
//!
//! ```
//! use symdyn::dynamics::SymbolicModel;
//! use symdyn::params::base_parameters;
//! use symdyn::robot::Robot;
//!
//! let (robot, _) = Robot::load("puma560", None, None)?;
//! let rigid = robot.without_drives();
//! let base = base_parameters(&SymbolicModel::derive(&rigid)?, &rigid)?;
//! assert_eq!(base.parameters().len(), 36); // the known result for the PUMA 560
//! assert!(base.agreement.same_count && base.agreement.same_span);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod base_params;
pub mod base_regressor;
pub mod error;
pub mod graph;
pub mod grouping;

pub use base_regressor::BaseColumns;

use nalgebra::{DMatrix, DVector};

use crate::dynamics::StandardModel;
use crate::robot::Robot;
use base_params::{BaseError, BaseOptions, NumericBase, numeric_base_parameters};
use grouping::{BaseParameter, Grouping, GroupingError, GroupingOptions, group_parameters};

/// The most sweeps a singular value decomposition of the comparison and the grouping's fits is given (nalgebra's
/// plain `svd` iterates until it converges, which a badly scaled matrix may never do).
const SVD_SWEEPS: usize = 10_000;

/// How the closed-form grouping and the numeric reduction compare.
#[derive(Debug, Clone, PartialEq)]
pub struct Agreement {
    /// Both find the same number of base parameters.
    pub same_count: bool,
    /// Both span the same space of parameter combinations (the rows of their `K` matrices).
    pub same_span: bool,
    /// Largest relative distance of a closed-form row of `K` from the numeric row space (0 when exact).
    pub span_residual: f64,
    /// What differs, in words; empty when they agree.
    pub notes: Vec<String>,
}

/// The base parameters of a model: the closed forms, the numeric reduction and how they compare.
#[derive(Debug, Clone)]
pub struct BaseParameters {
    /// Closed-form grouping.
    pub grouping: Grouping,
    /// Numeric reduction.
    pub numeric: NumericBase,
    /// The comparison; when the two disagree the numeric result is the one to use.
    pub agreement: Agreement,
}

/// Errors of the base-parameter computation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamsError {
    /// The numeric reduction failed.
    #[error("numeric base parameters: {0}")]
    Numeric(#[from] BaseError),
    /// The grouping failed.
    #[error("closed-form base parameters: {0}")]
    Grouping(#[from] GroupingError),
}

/// Computes both reductions of `model` (derived from `robot`) and compares them.
pub fn base_parameters(model: &impl StandardModel, robot: &Robot) -> Result<BaseParameters, ParamsError> {
    let numeric = numeric_base_parameters(model, robot, &BaseOptions::default())?;
    let grouping = group_parameters(model, robot, &GroupingOptions::default())?;
    let agreement = compare(&grouping.k_matrix(model), &numeric.k, numeric.tolerance);
    Ok(BaseParameters { grouping, numeric, agreement })
}

impl BaseParameters {
    /// The closed-form base parameters (meaningful as the base set when [`Agreement::same_count`] and
    /// [`Agreement::same_span`] hold; otherwise see [`BaseParameters::numeric`]).
    pub fn parameters(&self) -> &[BaseParameter] {
        &self.grouping.parameters
    }

    /// True when the closed forms are the base set (same count and span as the numeric reduction).
    pub fn agree(&self) -> bool {
        self.agreement.same_count && self.agreement.same_span
    }
}

/// Compares two `β = K π` maps by count and row space. Rows are normalized first, so that parameters of different
/// units weigh alike.
fn compare(symbolic: &DMatrix<f64>, numeric: &DMatrix<f64>, tolerance: f64) -> Agreement {
    let (bs, bn) = (symbolic.nrows(), numeric.nrows());
    let mut notes = Vec::new();
    let same_count = bs == bn;
    if !same_count {
        notes.push(format!("the closed-form grouping has {bs} base parameters, the numeric reduction {bn}"));
    }
    // Orthonormal basis of the numeric row space, then the residual of each normalized closed-form row.
    let nt = numeric.transpose();
    // nalgebra's plain `svd` never gives up; a decomposition that has not converged in SVD_SWEEPS is no agreement.
    let svd = nt.clone().try_svd(true, false, f64::EPSILON, SVD_SWEEPS);
    let singular = svd.as_ref().map(|svd| svd.singular_values.clone()).unwrap_or_else(|| DVector::zeros(0));
    let smax = singular.iter().fold(0.0f64, |m, s| m.max(*s));
    let rank = singular.iter().filter(|s| **s > 1e-9 * smax).count();
    let span_residual = match svd.and_then(|svd| svd.u) {
        Some(u) => {
            let basis = u.columns(0, rank).into_owned();
            (0..bs)
                .map(|b| {
                    let row = symbolic.row(b).transpose();
                    let norm = row.norm().max(f64::MIN_POSITIVE);
                    let r = &row - &basis * (basis.transpose() * &row);
                    r.norm() / norm
                })
                .fold(0.0, f64::max)
        }
        None => f64::INFINITY,
    };
    let limit = tolerance.max(1e-8);
    // The closed-form rows must also be independent among themselves, or they span less.
    let sv = symbolic
        .transpose()
        .try_svd(false, false, f64::EPSILON, SVD_SWEEPS)
        .map_or_else(|| DVector::zeros(0), |svd| svd.singular_values);
    let smax_sym = sv.iter().fold(0.0f64, |m, s| m.max(*s));
    let rank_sym = sv.iter().filter(|s| **s > 1e-9 * smax_sym).count();
    if rank_sym < bs {
        notes.push(format!("the {bs} closed-form combinations have rank {rank_sym} only"));
    }
    let same_span = same_count && rank_sym == bs && span_residual <= limit;
    if same_count && !same_span {
        notes.push(format!(
            "the closed-form combinations are not in the numeric span (largest relative residual {span_residual:.2e})"
        ));
    }
    Agreement { same_count, same_span, span_residual, notes }
}
