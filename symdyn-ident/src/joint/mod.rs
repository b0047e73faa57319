//! A robot joint's linear model (Lantos 1993, section 2): ARX models estimated by least squares, instrumental
//! variables and generalized least squares on closed-loop data ([`arx`]), the choice of order and delay
//! ([`structure`]), poles, zeros, simulation and the zero-order-hold continuous equivalent ([`linear`]), and the
//! design of a PIDF position controller for the identified plant ([`pidf`]), implemented and checked with
//! `symdyn-control`'s PID loop.
//!
//! Conventions: sampled signals are equally spaced with period `ts`; an ARX model of order `m` and delay `d` is
//! `A(z⁻¹) y(t) = B(z⁻¹) z⁻ᵈ x(t) + e(t)` with `A = 1 + a₁z⁻¹ + … + a_m z⁻ᵐ`, `B = b₁z⁻¹ + … + b_m z⁻ᵐ`.
//!
//! ```
//! use symdyn_ident::joint::arx::{ArxModel, Series, ls};
//! use symdyn_ident::joint::structure::fit_percent;
//!
//! // Noise-free data of a second-order model: least squares gives it back, and its simulation fits exactly.
//! let truth = ArxModel { a: vec![-1.5, 0.7], b: vec![1.0, 0.5], delay: 1, ts: 1e-3 };
//! let input: Vec<f64> = (0..400).map(|k| if (k / 7) % 3 == 0 { 1.0 } else { -0.5 }).collect();
//! let output = truth.simulate(&input);
//! let series = Series { input: input.clone(), output: output.clone(), reference: None, ts: 1e-3 };
//! let estimate = ls::estimate(&series, 2, 1).unwrap();
//! for (got, want) in estimate.model.parameters().iter().zip(truth.parameters()) {
//!     assert!((got - want).abs() < 1e-9, "{got} vs {want}");
//! }
//! assert!((fit_percent(&output, &estimate.model.simulate(&input)) - 100.0).abs() < 1e-6);
//! ```

pub mod arx;
pub mod linear;
pub mod pidf;
pub mod structure;
