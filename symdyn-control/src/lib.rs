//! Controllers for robot arms on any [`RobotModel`]: each a type with a `step` from the measured state and the
//! reference to the joint torque, run at sampling instants by a simulator or a real control loop.
//!
//! The types in this file are the interface between the controllers, the simulator (`symdyn-sim`) and the
//! trajectories: a [`Trajectory`] gives a [`Reference`] at any time, a [`Controller`] turns a [`Measurement`] and a
//! reference into torques.

pub use symdyn_model::RobotModel;

/// The motion phase of a path section; adaptation can be switched per phase (the paper's tuning strategy).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The joints speed up or slow down.
    Acceleration,
    /// Constant velocity.
    ConstantVelocity,
    /// Standing still.
    Standstill,
}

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
}

/// A desired joint motion over time.
pub trait Trajectory<const N: usize> {
    /// Duration of the motion (s); after it the reference holds the final state.
    fn duration(&self) -> f64;
    /// The reference at time `t` (s).
    fn reference(&self, t: f64) -> Reference<N>;
}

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
