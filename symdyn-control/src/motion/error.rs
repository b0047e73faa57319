//! What is wrong with a trajectory or its limits, naming the joint, the segment or the coefficient.

use super::Limit;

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
    /// A count derived from the settings (samples of an export, harmonics of a series) beyond what can be held
    /// in memory.
    #[error("{count:?} {what} are too many: at most {limit}")]
    TooMany {
        /// `samples`, `harmonics`.
        what: &'static str,
        /// The count the settings ask for (a float: it may be beyond any integer).
        count: f64,
        /// The most allowed.
        limit: usize,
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
