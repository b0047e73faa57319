//! Identification of a robot joint's linear model (Lantos 1993, section 2): ARX models estimated by least squares,
//! instrumental variables and generalized least squares on closed-loop data ([`arx`]), the choice of order and delay
//! ([`structure`]), poles, zeros, simulation and the zero-order-hold continuous equivalent ([`linear`]), and the
//! design of a PIDF position controller for the identified plant ([`pidf`]).
//!
//! Conventions: sampled signals are equally spaced with period `ts`; an ARX model of order `m` and delay `d` is
//! `A(z⁻¹) y(t) = B(z⁻¹) z⁻ᵈ x(t) + e(t)` with `A = 1 + a₁z⁻¹ + … + a_m z⁻ᵐ`, `B = b₁z⁻¹ + … + b_m z⁻ᵐ`.

pub mod arx;
pub mod data;
/// Dynamic parameters of a robot from measured motion and torques: IDIM least squares on the base regressor,
/// excitation trajectories (the Fourier series of `symdyn_control::motion`, the home of the motion types, with
/// optimized coefficients), validation, physical consistency and payload identification.
pub mod idim;
pub mod linear;
pub mod pidf;
pub mod structure;
