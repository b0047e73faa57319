//! Controllers for robot arms on any [`RobotModel`]: each a type with a `step` from the measured state and the
//! reference to the joint torque, run at sampling instants by a simulator or a real control loop.
//!
//! [`Controller`] is the interface between the controllers and whatever runs them (the simulator `symdyn-sim`, a
//! real loop): it turns a [`Measurement`] and a [`Reference`] into torques. The motion types have their one home in
//! [`motion`], shared by the controllers, the simulator and the identification (`symdyn-ident`): a [`Trajectory`]
//! gives a reference at any time, labelled by its [`Phase`]; segments, motion cycles, Fourier series, joint limits
//! and CSV export live there too.
//!
//! The controllers:
//! - [`SlotineLi`]: the paper's self-tuning adaptive control (eqs. 13–16) with `Γ` per parameter, a discrete update at
//!   the sampling instants and its continuous-time form, the Lyapunov function, optional bounds, and a [`Strategy`]
//!   (groups, phase masks, freezing, resuming, gain changes) read from TOML or derived from the parameter graph
//!   ([`strategy::influences_from_model`], [`Strategy::default_for`]); beyond the paper, composite adaptation with a
//!   gradient or a least-squares gain ([`slotine_li::composite`]), a hold lead and Coulomb smoothing;
//! - [`noise`]: the standard normal draws of simulated measurements and excitations;
//! - [`estimation`]: velocity from encoder positions, causal for a law and zero-phase delayed for identification;
//! - [`ComputedTorque`] with fixed estimates, [`PdGravity`], and the decentralized [`Pid`] (PIDF).
//!
//! ```
//! use generated::Scara;
//! use symdyn_control::{Controller, Measurement, Phase, Reference, RobotModel, SlotineLi, SlotineLiGains};
//!
//! // With exact estimates and the arm on the reference, the torque is the model's inverse dynamics.
//! let beta = Scara.nominal_base_parameters();
//! let gains = SlotineLiGains { lambda: [10.0; 4], kp: [100.0; 4], kd: [20.0; 4], gamma_inverse: [0.1; 15] };
//! let mut controller = SlotineLi::new(Scara, gains, beta).expect("valid gains");
//! let reference = Reference { q: [0.1, 0.2, 0.05, 0.3], qd: [0.5, -0.2, 0.1, 0.4], qdd: [1.0, 2.0, -0.5, 0.3],
//!     phase: Phase::Acceleration };
//! let measured = Measurement { q: reference.q, qd: reference.qd, current: None };
//! let tau = controller.step(0.0, 0.005, &measured, &reference);
//! let want = Scara.inverse_dynamics(&reference.q, &reference.qd, &reference.qdd, &beta);
//! assert!(tau.iter().zip(&want).all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + b.abs())));
//! // s = 0 on the reference: the estimates do not move.
//! assert_eq!(controller.estimates(), Some(&beta[..]));
//! ```

// Numeric kernels index several arrays in lockstep; iterator chains would hide the mathematics.
#![allow(clippy::needless_range_loop)]

pub mod computed_torque;
pub mod error;
pub mod estimation;
pub mod gains;
pub mod motion;
pub mod noise;
pub mod pd_gravity;
pub mod pid;
pub mod slotine_li;
pub mod strategy;

pub use computed_torque::ComputedTorque;
pub use error::ControlError;
pub use motion::{Measurement, Phase, Reference, Trajectory};
pub use pd_gravity::PdGravity;
pub use pid::{Discretization, Pid, PidGains, PidLoop, PidTransferFunction};
pub use slotine_li::{
    AdaptiveState, CompositeAdaptation, CompositeGain, ContinuousTime, LeastSquaresGain, PredictionDrive,
    PredictionStep, SlotineLi, SlotineLiGains, balanced_gamma_inverse, lyapunov, nonnegative_physical_bounds,
};
pub use strategy::{PhaseMask, Strategy, StrategyError};
pub use symdyn_model::{RobotModel, TermKind};

/// A sampled-data controller: called once per sampling period `dt` with the measurement and the reference of that
/// instant; returns the joint torques to hold until the next instant.
pub trait Controller<const N: usize> {
    /// Computes the torques at time `t`; `dt` is the sampling period (for integrators and the parameter update).
    fn step(&mut self, t: f64, dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N];
    /// The current parameter estimates of an adaptive controller (for logs and plots); `None` for fixed ones.
    fn estimates(&self) -> Option<&[f64]> {
        None
    }
}
