//! Dynamics: the symbolic Lagrangian model ([`lagrange`]), the Slotine–Li regressor ([`regressor`]), the derived
//! model with its evaluation ([`model`]), the model evaluated by recursions without expansion ([`numeric`]) and an independent numeric recursive Newton–Euler reference ([`rnea`]).

pub mod lagrange;
pub mod model;
pub mod numeric;
pub mod regressor;
pub mod rnea;

pub use model::{DerivationTimings, ModelError, SymbolicModel};
pub use numeric::{NumericModel, StandardModel};
