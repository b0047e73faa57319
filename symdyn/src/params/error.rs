//! The error of the numeric base-parameter reduction and of the base regressor, shared by [`super::base_params`]
//! and [`super::base_regressor`].

use crate::dynamics::ModelError;

/// Why the numeric reduction failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BaseError {
    /// The robot has no joints, so there is nothing to reduce.
    #[error("robot `{robot}` has no joints: no regressor to reduce")]
    NoJoints {
        /// Robot name.
        robot: String,
    },
    /// The model and the robot do not describe the same chain.
    #[error("model `{model}` has {model_dof} joints but robot `{robot}` has {robot_dof}")]
    RobotMismatch {
        /// Model name.
        model: String,
        /// Its number of joints.
        model_dof: usize,
        /// Robot name.
        robot: String,
        /// Its number of joints.
        robot_dof: usize,
    },
    /// The requested number of states gives fewer rows than standard parameters: the rank could not be found.
    #[error("{samples} states give {rows} regressor rows, fewer than the {parameters} standard parameters")]
    TooFewSamples {
        /// Requested states.
        samples: usize,
        /// Rows they give (`samples × dof`).
        rows: usize,
        /// Number of standard parameters.
        parameters: usize,
    },
    /// The tolerance is not in `(0, 1)` (it is relative to unit-norm columns).
    #[error("the rank tolerance is relative to unit-norm columns and must lie in (0, 1), got {tolerance}")]
    InvalidTolerance {
        /// The given tolerance.
        tolerance: f64,
    },
    /// The regressor is NaN or infinite at one of the random states.
    #[error("regressor entry of joint {joint}, parameter `{parameter}` at random state {sample} is {value}")]
    NonFinite {
        /// 0-based index of the random state.
        sample: usize,
        /// 1-based joint (row) number.
        joint: usize,
        /// Name of the standard parameter (column).
        parameter: String,
        /// The value.
        value: f64,
    },
    /// The greedy selection and the SVD of the same scaled matrix disagree on the rank: the sample does not separate
    /// dependent from independent columns at this tolerance (near-dependent columns).
    #[error(
        "inconsistent rank: the greedy pass kept {greedy} columns, the SVD counts {svd} singular values above \
         {tolerance:e} × σ₁ (σ around the rank: {around:?}); try more samples or another tolerance"
    )]
    InconsistentRank {
        /// Columns kept by the greedy pass.
        greedy: usize,
        /// Rank by SVD.
        svd: usize,
        /// The tolerance used.
        tolerance: f64,
        /// Singular values near the two ranks (relative to `σ₁`).
        around: Vec<f64>,
    },
    /// The dependent columns are not reproduced by the kept ones to the required accuracy.
    #[error("least-squares residual of the dependent columns is {residual:e}, above the limit {limit:e}")]
    ResidualTooLarge {
        /// The relative residual.
        residual: f64,
        /// The limit ([`RESIDUAL_LIMIT`](super::base_params::RESIDUAL_LIMIT)).
        limit: f64,
    },
    /// The SVD did not converge.
    #[error("the SVD of the {rows} × {columns} scaled regressor did not converge")]
    SvdFailed {
        /// Rows.
        rows: usize,
        /// Columns.
        columns: usize,
    },
    /// The base does not belong to this model (different number of standard parameters).
    #[error("the base was computed for {base} standard parameters, the model has {model}")]
    LayoutMismatch {
        /// Standard parameters of the base.
        base: usize,
        /// Standard parameters of the model.
        model: usize,
    },
    /// Evaluating the model failed (a state of the wrong length or not finite).
    #[error(transparent)]
    Model(#[from] ModelError),
}
