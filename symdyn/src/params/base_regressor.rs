//! The base regressor `Y_b(q, q̇, q̇_r, q̈_r)` of a set of base parameters, with `Y_b β = Y π`: every base column is
//! a fixed linear combination of the standard regressor's columns. One implementation serves the numeric reduction
//! ([`NumericBase`](super::base_params::NumericBase): a base column is the column of its kept standard parameter)
//! and the closed-form grouping ([`Grouping`](super::grouping::Grouping): a base column is a combination whose
//! coefficients are polynomials in the length symbols, evaluated at the model's symbol values).

use nalgebra::DMatrix;

use super::error::BaseError;
use crate::dynamics::StandardModel;
use crate::expr::{Env, Poly, VarKind};

/// A set of base parameters whose regressor columns are linear combinations of the standard columns.
pub trait BaseColumns {
    /// The number of standard parameters of the model the set was found for.
    fn standard_count(&self) -> usize;

    /// Base column `b` as `(standard column, coefficient)` pairs, the coefficients evaluated at the length-symbol
    /// values `symbols`; one entry per base parameter.
    fn base_columns(&self, symbols: &[f64]) -> Vec<Vec<(usize, f64)>>;

    /// The base regressor stacked like `standard` (the standard regressor of `model` over some states).
    fn stacked_base_regressor(&self, model: &impl StandardModel, standard: &DMatrix<f64>) -> DMatrix<f64> {
        combine_columns(standard, &self.base_columns(&model.symbols().values))
    }

    /// The base regressor `Y_b(q, q̇, q̇_r, q̈_r)`: `n` rows of `B` columns, evaluated with the model's symbol values.
    /// An error when the set belongs to a model with another number of standard parameters, or when the state does
    /// not fit the model.
    fn base_regressor(
        &self,
        model: &impl StandardModel,
        q: &[f64],
        qd: &[f64],
        qrd: &[f64],
        qrdd: &[f64],
    ) -> Result<Vec<Vec<f64>>, BaseError> {
        if model.layout().len() != self.standard_count() {
            return Err(BaseError::LayoutMismatch { base: self.standard_count(), model: model.layout().len() });
        }
        let state = [q.to_vec(), qd.to_vec(), qrd.to_vec(), qrdd.to_vec()];
        let standard = model.stacked_regressor(std::slice::from_ref(&state), None)?;
        let w = self.stacked_base_regressor(model, &standard);
        Ok(w.row_iter().map(|r| r.iter().copied().collect()).collect())
    }
}

/// The columns `Σ c · standard[:, k]` over the pairs `(k, c)` of each combination.
pub(crate) fn combine_columns(standard: &DMatrix<f64>, columns: &[Vec<(usize, f64)>]) -> DMatrix<f64> {
    let mut w = DMatrix::<f64>::zeros(standard.nrows(), columns.len());
    for (b, combination) in columns.iter().enumerate() {
        for &(k, c) in combination {
            w.column_mut(b).axpy(c, &standard.column(k), 1.0);
        }
    }
    w
}

/// Combinations with polynomial coefficients evaluated at the length-symbol values `symbols`.
pub(crate) fn evaluate_columns<'a>(
    combinations: impl Iterator<Item = &'a [(usize, Poly)]>,
    symbols: &[f64],
) -> Vec<Vec<(usize, f64)>> {
    let env = Env::new().with(VarKind::Symbol, symbols);
    combinations.map(|c| c.iter().map(|(k, coeff)| (*k, coeff.eval(&env))).collect()).collect()
}
