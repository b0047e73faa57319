//! The errors of building a controller: gains, bounds, filters and strategies that do not fit the model.

use crate::strategy::StrategyError;

/// A controller could not be built from its settings.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A per-joint gain (`kp`, `kd`, `lambda`, `ki`, …) is negative, zero where it must be positive, or not finite.
    #[error("gain {gain} of joint {joint} is {value}; it must be {requirement}")]
    BadJointGain {
        /// The gain's name (`kp`, `kd`, `lambda`, `ki`, `derivative_time_constant`, …).
        gain: &'static str,
        /// The joint's name.
        joint: String,
        /// The offending value.
        value: f64,
        /// What the value must be ("positive and finite", "non-negative and finite").
        requirement: &'static str,
    },
    /// An adaptation gain `Γ⁻¹` of a base parameter is not positive and finite.
    #[error("adaptation gain gamma_inverse of parameter {parameter} is {value}; it must be positive and finite")]
    BadAdaptationGain {
        /// The base parameter's name.
        parameter: String,
        /// The offending value.
        value: f64,
    },
    /// An estimate (initial value or fixed parameter) is not finite.
    #[error("estimate of parameter {parameter} is {value}; it must be finite")]
    NonFiniteEstimate {
        /// The base parameter's name.
        parameter: String,
        /// The offending value.
        value: f64,
    },
    /// A parameter's lower bound is above its upper bound, or a bound is NaN.
    #[error("bounds of parameter {parameter} are [{lower}, {upper}]; the lower bound must not exceed the upper one")]
    BadBounds {
        /// The base parameter's name.
        parameter: String,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// The initial estimate of a parameter lies outside the bounds given for it.
    #[error("initial estimate {value} of parameter {parameter} lies outside its bounds [{lower}, {upper}]")]
    EstimateOutsideBounds {
        /// The base parameter's name.
        parameter: String,
        /// The initial estimate.
        value: f64,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A setting of the composite adaptation (filter time constant, weight, start delay) is out of range.
    #[error("composite adaptation setting {setting} is {value}; it must be {requirement}")]
    BadCompositeSetting {
        /// The setting's name.
        setting: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must be.
        requirement: &'static str,
    },
    /// A setting of the encoder velocity estimation is out of range.
    #[error("encoder estimation setting {setting} is {value}; it must be {requirement}")]
    BadEstimationSetting {
        /// The setting's name.
        setting: &'static str,
        /// The offending value.
        value: usize,
        /// What the value must be.
        requirement: &'static str,
    },
    /// The sampling period given to an estimator is not positive and finite.
    #[error("the sampling period is {value} s; it must be positive and finite")]
    BadSamplePeriod {
        /// The offending value.
        value: f64,
    },
    /// The hold lead is not a fraction of the sampling period in `[0, 1]`.
    #[error("the hold lead is {value}; it must be a fraction of the sampling period in [0, 1]")]
    BadHoldLead {
        /// The offending value.
        value: f64,
    },
    /// The Coulomb smoothing velocity is not positive and finite.
    #[error("the Coulomb smoothing velocity is {value}; it must be positive and finite")]
    BadCoulombSmoothing {
        /// The offending value.
        value: f64,
    },
    /// The strategy was made for a model with other base parameters (or joints).
    #[error("the strategy's {what} {index} is {strategy:?} but the model's is {model:?}")]
    StrategyMismatch {
        /// "parameter" or "joint".
        what: &'static str,
        /// Position (0-based) of the first difference; the count when the lengths differ.
        index: usize,
        /// The strategy's name at that position (empty when missing).
        strategy: String,
        /// The model's name at that position (empty when missing).
        model: String,
    },
    /// A parameter graph of another size than the model's was given.
    #[error(
        "the parameter graph has {parameters} parameters and {joints} joints, the model {model_parameters} and \
         {model_joints}"
    )]
    GraphSize {
        /// The graph's parameter count.
        parameters: usize,
        /// The graph's joint count.
        joints: usize,
        /// The model's base-parameter count.
        model_parameters: usize,
        /// The model's joint count.
        model_joints: usize,
    },
    /// A strategy error met while building a controller.
    #[error(transparent)]
    Strategy(#[from] StrategyError),
}

/// Checks that every entry of a per-joint gain vector is finite and positive (`strict`) or non-negative.
pub(crate) fn check_joint_gains<const N: usize>(
    gain: &'static str,
    values: &[f64; N],
    joint_names: &[&'static str; N],
    strict: bool,
) -> Result<(), ControlError> {
    for (value, joint) in values.iter().zip(joint_names) {
        let ok = value.is_finite() && if strict { *value > 0.0 } else { *value >= 0.0 };
        if !ok {
            return Err(ControlError::BadJointGain {
                gain,
                joint: (*joint).to_string(),
                value: *value,
                requirement: if strict { "positive and finite" } else { "non-negative and finite" },
            });
        }
    }
    Ok(())
}

/// Checks that every estimate is finite.
pub(crate) fn check_estimates<const B: usize>(
    values: &[f64; B],
    names: &[&'static str; B],
) -> Result<(), ControlError> {
    match values.iter().zip(names).find(|(v, _)| !v.is_finite()) {
        Some((value, name)) => Err(ControlError::NonFiniteEstimate { parameter: (*name).to_string(), value: *value }),
        None => Ok(()),
    }
}
