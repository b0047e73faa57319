//! What every model linear in its standard parameters shares, whether derived symbolically ([`super::model`]) or
//! evaluated by recursions ([`super::numeric`]): the [`StandardModel`] interface, the errors of evaluation, and the
//! checks of state vectors.

use nalgebra::DMatrix;

use crate::expr::Names;
use crate::kinematics::{KinematicsError, SymbolTable};
use crate::robot::ParameterLayout;

/// What the base-parameter computations need of a model linear in its standard parameters.
pub trait StandardModel {
    /// Robot name.
    fn name(&self) -> &str;
    /// Number of joints.
    fn dof(&self) -> usize;
    /// The standard parameter vector's layout.
    fn layout(&self) -> &ParameterLayout;
    /// The description's standard parameter values.
    fn parameters(&self) -> &[f64];
    /// The geometric symbols (named lengths and gravity entries) with their values.
    fn symbols(&self) -> &SymbolTable;
    /// The Slotine–Li regressor over the standard parameters at every state `[q, q̇, q̇_r, q̈_r]`, stacked: rows
    /// `s·n .. s·n + n` belong to state `s`, one column per standard parameter. `symbols` replaces the values of the
    /// geometric symbols (same order as [`StandardModel::symbols`]); `None` keeps the description's.
    fn stacked_regressor(&self, states: &[[Vec<f64>; 4]], symbols: Option<&[f64]>) -> Result<DMatrix<f64>, ModelError>;
}

/// Errors of the derivation and evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The kinematics failed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A state vector has the wrong length.
    #[error("`{name}` has {got} entries, the robot has {want} joints")]
    Length {
        /// Which vector (`q`, `qd`, …).
        name: &'static str,
        /// Its length.
        got: usize,
        /// The number of joints.
        want: usize,
    },
    /// A parameter vector has the wrong length.
    #[error("parameter vector has {got} entries, the model has {want} standard parameters")]
    ParameterLength {
        /// Its length.
        got: usize,
        /// The model's number of parameters.
        want: usize,
    },
    /// A state entry is NaN or infinite.
    #[error("`{name}[{index}]` is not finite ({value})")]
    NotFinite {
        /// Which vector.
        name: &'static str,
        /// 1-based joint number.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// Names for printing a model: its geometric symbols and standard parameters.
pub(crate) fn names_of(symbols: &SymbolTable, layout: &ParameterLayout) -> Names {
    Names { symbols: symbols.names.clone(), params: layout.parameters.iter().map(|p| p.name.clone()).collect() }
}

/// A joint vector `name` has one finite entry per joint.
pub(crate) fn check_joint_vector(name: &'static str, v: &[f64], dof: usize) -> Result<(), ModelError> {
    if v.len() != dof {
        return Err(ModelError::Length { name, got: v.len(), want: dof });
    }
    if let Some((i, &x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(ModelError::NotFinite { name, index: i + 1, value: x });
    }
    Ok(())
}
