//! Desired joint motions: point-to-point segments (quintic, trapezoidal), composite motion cycles labelled by motion
//! phase, and persistently exciting finite Fourier series within joint limits; every one a
//! [`symdyn_control::Trajectory`]. Also sampling and CSV export of any trajectory.

mod cycle;
mod fourier;
mod segment;

use std::io::Write;
use std::path::Path;

pub use cycle::{MotionCycle, MotionCycleBuilder};
pub use fourier::{FourierExtremes, FourierJoint, FourierTrajectory};
pub use segment::{Profile, QUINTIC_CRUISE_SPEED_FRACTION, Segment};

use symdyn_control::{Reference, Trajectory};
use symdyn_model::RobotModel;

use crate::log::phase_name;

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

fn in_segment(segment: &Option<usize>) -> String {
    segment.map(|s| format!(" in segment {}", s + 1)).unwrap_or_default()
}

/// What is wrong with a trajectory, naming the joint (0-based index, shown as `q1`, `q2`, …), the segment (0-based,
/// shown from 1) or the coefficient.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// A segment's duration is not a positive finite number.
    #[error("segment {}: the duration must be a positive number of seconds, got {value}", .segment + 1)]
    BadDuration {
        /// 0-based segment index.
        segment: usize,
        /// The duration given.
        value: f64,
    },
    /// A trapezoidal segment's ramp fraction is outside `(0, 0.5]`.
    #[error("segment {}: the ramp fraction must be in (0, 0.5], got {value}", .segment + 1)]
    BadRampFraction {
        /// 0-based segment index.
        segment: usize,
        /// The fraction given.
        value: f64,
    },
    /// A pose entry is not finite.
    #[error("segment {}: the target of q{} is not finite: {value}", .segment + 1, .joint + 1)]
    NotFinite {
        /// 0-based segment index.
        segment: usize,
        /// 0-based joint index.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// A joint group names a joint the robot does not have.
    #[error("segment {}: there is no joint {} (the robot has {joints})", .segment + 1, .joint + 1)]
    BadJoint {
        /// 0-based segment index.
        segment: usize,
        /// 0-based joint index given.
        joint: usize,
        /// Number of joints.
        joints: usize,
    },
    /// A motion cycle without segments.
    #[error("the motion cycle has no segments")]
    Empty,
    /// A motion cycle repeated zero times.
    #[error("a motion cycle must run at least once")]
    NoRepeats,
    /// A repeated cycle does not end where it starts.
    #[error("a repeated cycle must end where it starts: q{} starts at {start} and ends at {end}", .joint + 1)]
    NotClosed {
        /// 0-based joint index.
        joint: usize,
        /// Start position.
        start: f64,
        /// End position.
        end: f64,
    },
    /// A trajectory leaves a joint limit.
    #[error("q{}: {limit} {value} is beyond the limit {bound}{}", .joint + 1, in_segment(.segment))]
    OutOfLimits {
        /// 0-based joint index.
        joint: usize,
        /// Which limit.
        limit: Limit,
        /// The trajectory's value (position reached, peak |velocity|, peak |acceleration|).
        value: f64,
        /// The limit it passes.
        bound: f64,
        /// 0-based segment index, for motion cycles.
        segment: Option<usize>,
    },
    /// A limit itself is unusable (not finite, not positive, an empty range).
    #[error("q{}: the {limit} limit is unusable ({value})", .joint + 1)]
    BadLimit {
        /// 0-based joint index.
        joint: usize,
        /// Which limit.
        limit: Limit,
        /// The offending value (for the position, the range width).
        value: f64,
    },
    /// The Fourier base frequency is not a positive finite number.
    #[error("the base frequency must be a positive number of Hz, got {value}")]
    BadFrequency {
        /// The frequency given.
        value: f64,
    },
    /// The number of Fourier periods is not a positive finite number.
    #[error("the number of periods must be a positive number, got {value}")]
    BadPeriods {
        /// The number given.
        value: f64,
    },
    /// A joint's sine and cosine coefficient lists differ in length.
    #[error("q{}: {sine} sine but {cosine} cosine coefficients", .joint + 1)]
    CoefficientCount {
        /// 0-based joint index.
        joint: usize,
        /// Sine coefficients.
        sine: usize,
        /// Cosine coefficients.
        cosine: usize,
    },
    /// A Fourier coefficient or offset is not finite.
    #[error("q{}: coefficient {what} is not finite: {value}", .joint + 1)]
    BadCoefficient {
        /// 0-based joint index.
        joint: usize,
        /// Which one, e.g. `a3` or `offset`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A fraction of the limits outside `(0, 1]`.
    #[error("the fraction of the limits must be in (0, 1], got {value}")]
    BadFraction {
        /// The fraction given.
        value: f64,
    },
    /// A sampling period for export that is not a positive finite number.
    #[error("the sampling period must be a positive number of seconds, got {value}")]
    BadSamplePeriod {
        /// The period given.
        value: f64,
    },
    /// A CSV file cannot be written.
    #[error("{file}: {message}")]
    Io {
        /// File name.
        file: String,
        /// The system's message.
        message: String,
    },
}

/// The trajectory sampled every `dt` seconds from 0 to its duration (the last sample at the first multiple of
/// `dt` not before the end).
pub fn sample<const N: usize, T: Trajectory<N> + ?Sized>(
    trajectory: &T,
    dt: f64,
) -> Result<Vec<(f64, Reference<N>)>, TrajectoryError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TrajectoryError::BadSamplePeriod { value: dt });
    }
    let duration = trajectory.duration().max(0.0);
    let n = (duration / dt - 1e-9).ceil().max(0.0) as usize;
    Ok((0..=n).map(|k| (k as f64 * dt, trajectory.reference(k as f64 * dt))).collect())
}

/// The trajectory CSV's column names: `t, q1…qN, qd1…qdN, qdd1…qddN, phase`.
pub fn csv_header(joints: usize) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for name in ["q", "qd", "qdd"] {
        h.extend((1..=joints).map(|j| format!("{name}{j}")));
    }
    h.push("phase".to_string());
    h
}

/// Writes the trajectory sampled every `dt` seconds (see [`sample`]) as CSV with the header of [`csv_header`].
pub fn write_csv<const N: usize, T: Trajectory<N> + ?Sized, W: Write>(
    trajectory: &T,
    dt: f64,
    mut w: W,
) -> Result<(), TrajectoryError> {
    let samples = sample(trajectory, dt)?;
    let io = |e: std::io::Error| TrajectoryError::Io { file: "<writer>".to_string(), message: e.to_string() };
    writeln!(w, "{}", csv_header(N).join(",")).map_err(io)?;
    for (t, r) in samples {
        let mut line = format!("{t}");
        for v in r.q.iter().chain(&r.qd).chain(&r.qdd) {
            line.push(',');
            line.push_str(&v.to_string());
        }
        line.push(',');
        line.push_str(phase_name(r.phase));
        writeln!(w, "{line}").map_err(io)?;
    }
    Ok(())
}

/// [`write_csv`] into a file.
pub fn save_csv<const N: usize, T: Trajectory<N> + ?Sized>(
    trajectory: &T,
    dt: f64,
    path: &Path,
) -> Result<(), TrajectoryError> {
    let io = |e: std::io::Error| TrajectoryError::Io { file: path.display().to_string(), message: e.to_string() };
    let file = std::fs::File::create(path).map_err(io)?;
    let mut w = std::io::BufWriter::new(file);
    write_csv(trajectory, dt, &mut w).map_err(|e| match e {
        TrajectoryError::Io { message, .. } => TrajectoryError::Io { file: path.display().to_string(), message },
        other => other,
    })?;
    w.flush().map_err(io)
}
