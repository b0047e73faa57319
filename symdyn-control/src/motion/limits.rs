//! Joint limits that trajectories are checked against: position ranges, velocity and acceleration limits.

use symdyn_model::RobotModel;

use super::TrajectoryError;

/// Which joint limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// The position range.
    Position,
    /// The velocity limit.
    Velocity,
    /// The acceleration limit.
    Acceleration,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Limit::Position => "position",
            Limit::Velocity => "velocity",
            Limit::Acceleration => "acceleration",
        })
    }
}

/// Joint limits that trajectories are checked against (SI units: rad or m, per second, per second squared).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits<const N: usize> {
    /// Position range `[lower, upper]` per joint.
    pub position: [[f64; 2]; N],
    /// Velocity limit per joint (> 0).
    pub velocity: [f64; N],
    /// Acceleration limit per joint (> 0).
    pub acceleration: [f64; N],
}

impl<const N: usize> JointLimits<N> {
    /// The model's position and velocity limits with the given acceleration limits (models carry none).
    pub fn of_model<M: RobotModel<N, B>, const B: usize>(model: &M, acceleration: [f64; N]) -> Self {
        Self { position: model.position_limits(), velocity: model.velocity_limits(), acceleration }
    }

    /// Checks that the limits themselves are usable: finite ordered ranges and positive velocity and acceleration.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        for j in 0..N {
            let [lo, hi] = self.position[j];
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(TrajectoryError::BadLimit { joint: j, limit: Limit::Position, value: hi - lo });
            }
            if !(self.velocity[j].is_finite() && self.velocity[j] > 0.0) {
                return Err(TrajectoryError::BadLimit { joint: j, limit: Limit::Velocity, value: self.velocity[j] });
            }
            if !(self.acceleration[j].is_finite() && self.acceleration[j] > 0.0) {
                return Err(TrajectoryError::BadLimit {
                    joint: j,
                    limit: Limit::Acceleration,
                    value: self.acceleration[j],
                });
            }
        }
        Ok(())
    }
}
