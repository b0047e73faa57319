//! Motion types shared by the controllers, the simulator and the identification: the desired motion at an instant
//! ([`Reference`], labelled by [`Phase`]), what a controller measures ([`Measurement`]), desired motions over time
//! ([`Trajectory`]) and the trajectories themselves, with the joint limits they are checked against.
//!
//! - [`Segment`]: point-to-point moves (quintic, trapezoidal) and dwells;
//! - [`MotionCycle`]: composite cycles like the paper's, every instant labelled acceleration, constant velocity or
//!   standstill;
//! - [`FourierTrajectory`]: persistently exciting finite Fourier series, checked against, scaled to or shrunk within
//!   [`JointLimits`], optionally at rest at both ends (the identification's excitation designs one);
//! - [`sample`], [`write_csv`], [`write_motion_csv`]: any trajectory sampled and exported.
//!
//! Errors are [`TrajectoryError`]s naming the joint, the segment or the coefficient at fault.
//!
//! ```
//! use symdyn_control::motion::{FourierJoint, FourierTrajectory, JointLimits, Phase, Trajectory};
//!
//! let limits = JointLimits { position: [[-1.0, 1.0]], velocity: [2.0], acceleration: [10.0] };
//! let joint = FourierJoint { offset: 0.0, sine: vec![0.5, 0.3, 0.1], cosine: vec![0.2, -0.1, 0.05] };
//! // Two periods of 5 s starting and ending at rest, shrunk to 90 % of the limits on a grid of 400 points.
//! let series = FourierTrajectory::from_coefficients(0.2, [joint], 2.0)
//!     .expect("finite coefficients")
//!     .with_rest_at_the_ends()
//!     .shrunk_to_limits(&limits, 0.9, 400)
//!     .expect("usable limits");
//! let (_, qd, qdd) = series.state(0.0);
//! assert!(qd[0].abs() < 1e-12 && qdd[0].abs() < 1e-12);
//! assert_eq!(series.duration(), 10.0);
//! assert_eq!(series.reference(3.0).phase, Phase::Acceleration);
//! assert_eq!(series.reference(10.0).phase, Phase::Standstill);
//! // The exact extremes (bisection) are never below the grid's.
//! let (exact, grid) = (series.extremes(0), series.grid_extremes(400)[0]);
//! assert!(exact.velocity >= grid.velocity && exact.velocity <= limits.velocity[0]);
//! ```

mod cycle;
mod error;
mod export;
mod fourier;
mod limits;
mod segment;

pub use cycle::{MotionCycle, MotionCycleBuilder};
pub use error::TrajectoryError;
pub use export::{MAX_SAMPLES, csv_header, sample, save_csv, save_motion_csv, write_csv, write_motion_csv};
pub use fourier::{FourierExtremes, FourierJoint, FourierTrajectory, MAX_HARMONICS};
pub use limits::{JointLimits, Limit};
pub use segment::{Profile, QUINTIC_CRUISE_SPEED_FRACTION, Segment};

/// The motion phase of a path section (one definition, in `symdyn-model`, shared with the parameter graph).
pub use symdyn_model::Phase;

/// The desired motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference<const N: usize> {
    /// Desired positions `q_d`.
    pub q: [f64; N],
    /// Desired velocities `q̇_d`.
    pub qd: [f64; N],
    /// Desired accelerations `q̈_d`.
    pub qdd: [f64; N],
    /// The motion phase of the section this instant belongs to.
    pub phase: Phase,
}

/// What the controller sees of the robot at a sampling instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// Measured positions.
    pub q: [f64; N],
    /// Measured velocities.
    pub qd: [f64; N],
    /// Measured motor currents (A), where the drives report them; `None`: no current measurement.
    pub current: Option<[f64; N]>,
}

/// A desired joint motion over time.
pub trait Trajectory<const N: usize> {
    /// Duration of the motion (s); after it the reference holds the final state.
    fn duration(&self) -> f64;
    /// The reference at time `t` (s).
    fn reference(&self, t: f64) -> Reference<N>;
}
