//! Dynamics: the symbolic Lagrangian model ([`lagrange`]), the Slotine–Li regressor ([`regressor`]), the derived
//! model with its evaluation ([`model`]), an independent numeric recursive Newton–Euler reference ([`rnea`]), and the
//! derivation under a limit on the model's size, for robots whose expanded model may not fit in memory ([`sized`]).

pub mod lagrange;
pub mod model;
pub mod regressor;
pub mod rnea;
pub mod sized;

pub use model::{DerivationTimings, ModelError, SymbolicModel};
