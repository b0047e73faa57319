//! Dynamics: the symbolic Lagrangian model ([`lagrange`]), the Slotine–Li regressor ([`regressor`]), the derived
//! model with its evaluation ([`model`]), what every model linear in its standard parameters shares ([`standard`]), the model evaluated by recursions without expansion ([`numeric`]: what
//! code generation, base parameters, the parameter graph and evaluation use), an independent numeric recursive
//! Newton–Euler reference ([`rnea`]), and the expanded derivation under a limit on the model's size, for printing
//! models whose expanded form may not fit in memory ([`sized`]).

pub mod lagrange;
pub mod model;
pub mod numeric;
pub mod regressor;
pub mod rnea;
pub mod sized;
pub mod standard;

pub use model::{DerivationTimings, SymbolicModel};
pub use numeric::NumericModel;
pub use standard::{ModelError, StandardModel};
