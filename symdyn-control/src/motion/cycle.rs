//! Composite motion cycles like the paper's: joint groups moved between poses, dwells, the whole repeated; every
//! instant labelled acceleration, constant velocity or standstill.

use super::{JointLimits, Phase, Profile, Reference, Segment, Trajectory, TrajectoryError};

/// A sequence of rest-to-rest segments run `repeats` times; after the last one the final pose is held.
///
/// ```
/// use symdyn_control::motion::{MotionCycle, Phase, Profile, Trajectory};
///
/// let ramp = Profile::Trapezoidal { ramp_fraction: 0.25 };
/// let cycle = MotionCycle::builder([0.0, 0.0])
///     .move_joints(&[(0, 1.0)], 2.0, ramp)   // joint 1 alone to 1 rad in 2 s
///     .dwell(0.5)
///     .move_to([0.0, 0.0], 2.0, ramp)        // back home
///     .build(3)
///     .expect("a valid cycle");
/// assert_eq!(cycle.duration(), 13.5);
/// assert_eq!(cycle.reference(0.2).phase, Phase::Acceleration);
/// assert_eq!(cycle.reference(1.0).phase, Phase::ConstantVelocity);
/// assert_eq!(cycle.reference(2.2).phase, Phase::Standstill);
/// assert_eq!(cycle.reference(4.5 + 1.0).q, cycle.reference(1.0).q);   // second round
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MotionCycle<const N: usize> {
    segments: Vec<Segment<N>>,
    starts: Vec<f64>,
    cycle_duration: f64,
    repeats: usize,
}

/// Builds a [`MotionCycle`] segment by segment from a start pose; the first error is reported by
/// [`MotionCycleBuilder::build`].
#[derive(Debug, Clone)]
pub struct MotionCycleBuilder<const N: usize> {
    start: [f64; N],
    pose: [f64; N],
    segments: Vec<Segment<N>>,
    limits: Option<JointLimits<N>>,
    error: Option<TrajectoryError>,
}

impl<const N: usize> MotionCycle<N> {
    /// A builder starting at `start`.
    pub fn builder(start: [f64; N]) -> MotionCycleBuilder<N> {
        MotionCycleBuilder { start, pose: start, segments: Vec::new(), limits: None, error: None }
    }

    /// The segments of one cycle.
    pub fn segments(&self) -> &[Segment<N>] {
        &self.segments
    }

    /// Duration of one cycle (s).
    pub fn cycle_duration(&self) -> f64 {
        self.cycle_duration
    }

    /// How many times the cycle runs.
    pub fn repeats(&self) -> usize {
        self.repeats
    }

    /// The start times of the segments within one cycle (s).
    pub fn segment_starts(&self) -> &[f64] {
        &self.starts
    }
}

impl<const N: usize> MotionCycleBuilder<N> {
    fn push(mut self, end: [f64; N], duration: f64, profile: Profile) -> Self {
        if self.error.is_none() {
            match Segment::numbered(self.segments.len(), self.pose, end, duration, profile) {
                Ok(s) => {
                    self.pose = end;
                    self.segments.push(s);
                }
                Err(e) => self.error = Some(e),
            }
        }
        self
    }

    /// Checks every pose and segment against `limits` at [`MotionCycleBuilder::build`].
    pub fn limits(mut self, limits: JointLimits<N>) -> Self {
        self.limits = Some(limits);
        self
    }

    /// All joints to `pose` in `duration` seconds.
    pub fn move_to(self, pose: [f64; N], duration: f64, profile: Profile) -> Self {
        self.push(pose, duration, profile)
    }

    /// The joint group `targets` (0-based joint index, target position) in `duration` seconds; the other joints
    /// hold their positions.
    pub fn move_joints(mut self, targets: &[(usize, f64)], duration: f64, profile: Profile) -> Self {
        let mut pose = self.pose;
        for &(joint, q) in targets {
            if joint >= N {
                if self.error.is_none() {
                    self.error = Some(TrajectoryError::BadJoint { segment: self.segments.len(), joint, joints: N });
                }
                return self;
            }
            pose[joint] = q;
        }
        self.push(pose, duration, profile)
    }

    /// Standing still for `duration` seconds.
    pub fn dwell(self, duration: f64) -> Self {
        let pose = self.pose;
        self.push(pose, duration, Profile::Quintic)
    }

    /// The pose reached so far.
    pub fn pose(&self) -> &[f64; N] {
        &self.pose
    }

    /// The cycle, run `repeats` times; a repeated cycle must end at its start pose.
    pub fn build(self, repeats: usize) -> Result<MotionCycle<N>, TrajectoryError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        if self.segments.is_empty() {
            return Err(TrajectoryError::Empty);
        }
        if repeats == 0 {
            return Err(TrajectoryError::NoRepeats);
        }
        if repeats > 1
            && let Some(j) = (0..N).find(|&j| self.pose[j] != self.start[j])
        {
            return Err(TrajectoryError::NotClosed { joint: j, start: self.start[j], end: self.pose[j] });
        }
        if let Some(limits) = &self.limits {
            limits.validate()?;
            for (i, s) in self.segments.iter().enumerate() {
                s.check(Some(i), limits)?;
            }
        }
        let mut starts = Vec::with_capacity(self.segments.len());
        let mut t = 0.0;
        for s in &self.segments {
            starts.push(t);
            t += s.duration();
        }
        Ok(MotionCycle { segments: self.segments, starts, cycle_duration: t, repeats })
    }
}

impl<const N: usize> Trajectory<N> for MotionCycle<N> {
    fn duration(&self) -> f64 {
        self.cycle_duration * self.repeats as f64
    }

    fn reference(&self, t: f64) -> Reference<N> {
        let last = self.segments.last().expect("a built cycle has segments");
        if t >= self.duration() || t.is_nan() {
            return Reference { q: *last.end(), qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill };
        }
        let t = t.max(0.0);
        let round = (t / self.cycle_duration).floor();
        let tc = (t - round * self.cycle_duration).clamp(0.0, self.cycle_duration);
        let i = self.starts.partition_point(|s| *s <= tc).saturating_sub(1);
        self.segments[i].evaluate(tc - self.starts[i])
    }
}
