//! Simulator for robot arms on any [`symdyn_model::RobotModel`]: the rigid body with the true parameters, DC-motor
//! drives with analog PI current loops, D/A converters, encoders and saturation, integrated by RK4 (fixed step) or an
//! error-controlled step, with a sampled-data controller (`symdyn_control::Controller`) under zero-order hold.
//!
//! - [`drive`]: the motor, current loop, D/A converter, current limit and encoder of a joint; a sizing rule; the
//!   TOML drive file.
//! - [`integrate`]: RK4 and Dormand–Prince 5(4) over one sampling interval.
//! - [`simulation`]: the plant and the sampled-data loop ([`Simulation`]), divergence detection.
//! - [`log`]: every signal per sample, summaries, CSV.
//! - [`trajectory`]: the motion types of `symdyn_control::motion` (their one home, shared with the controllers and
//!   the identification) under this crate's path: quintic and trapezoidal segments, motion cycles with phase labels,
//!   Fourier excitation, joint limits, CSV export.
//! - [`convergence`]: the paper's convergence test of the Slotine–Li controller (Tables 1 and 2) from `scale` ×
//!   the true parameters, with its tuned defaults, the multistep procedure and payload identification.
//!
//! The SCARA under PD + gravity control with sized drives (from `tests/sampled_loop.rs`):
//!
//! ```
//! use generated::Scara;
//! use symdyn_control::{Controller, Measurement, Reference, RobotModel};
//! use symdyn_sim::{Actuation, Drive, Drives, Simulation};
//! use symdyn_control::motion::{MotionCycle, Profile};
//!
//! struct PdGravity { kp: [f64; 4], kd: [f64; 4], beta: [f64; 15] }
//! impl Controller<4> for PdGravity {
//!     fn step(&mut self, _t: f64, _dt: f64, m: &Measurement<4>, r: &Reference<4>) -> [f64; 4] {
//!         let g = Scara.gravity_torques(&m.q, &self.beta);
//!         std::array::from_fn(|j| self.kp[j] * (r.q[j] - m.q[j]) + self.kd[j] * (r.qd[j] - m.qd[j]) + g[j])
//!     }
//! }
//!
//! let beta = Scara.nominal_base_parameters();
//! let home = [0.0, 0.0, 0.1, 0.0];
//! let ramp = Profile::Trapezoidal { ramp_fraction: 0.25 };
//! let cycle = MotionCycle::builder(home)
//!     .move_joints(&[(0, 0.8), (1, -0.6)], 1.0, ramp)
//!     .dwell(0.2)
//!     .move_to(home, 1.0, ramp)
//!     .build(1)
//!     .unwrap();
//! let gear = Scara.velocity_limits().map(Drive::default_gear);
//! let drives = Drives::sized_for_motion(&Scara, &beta, &cycle, 0.01, gear).unwrap();
//! let sim = Simulation::new(Scara, beta, Actuation::Drives(drives), 5e-3).unwrap();
//! let mut controller = PdGravity { kp: [2500.0, 1500.0, 2e5, 400.0], kd: [150.0, 60.0, 1e4, 20.0], beta };
//! let log = sim.run(&mut controller, &cycle, 2.2).unwrap();
//! assert_eq!(log.samples.len(), 441);
//! assert!(log.max_tracking_error().iter().all(|e| *e < 0.02), "{:?}", log.max_tracking_error());
//! assert_eq!(log.saturated_samples(), 0);
//! ```

pub mod convergence;
pub mod drive;
pub mod integrate;
pub mod log;
pub mod simulation;

/// The motion types, whose one home is [`symdyn_control::motion`], under this crate's path.
pub use symdyn_control::motion as trajectory;

pub use drive::{CurrentLoop, DaConverter, DcMotor, Drive, DriveError, Drives, Encoder};
pub use log::{Log, Sample, Saturation, SaturationCounts};
pub use simulation::{
    Actuation, CoulombFriction, DivergenceLimits, Integrator, MeasurementNoise, RunBudget, RunSize, RunTooLarge,
    SimError, Simulation, VelocityMeasurement, wall_time,
};
