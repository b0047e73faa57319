//! Point-to-point segments: rest-to-rest moves between two poses with a quintic or trapezoidal profile shared by all
//! joints, and dwells.

use super::{JointLimits, Limit, Phase, Reference, Trajectory, TrajectoryError};

/// The time profile of a move; every joint follows `q = q₀ + (q₁ − q₀)·s(t/T)` with the same `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`: zero velocity and acceleration at both ends, continuous acceleration.
    ///
    /// A quintic has no cruise; its labelling rule: [`Phase::ConstantVelocity`] where the speed is at least
    /// [`QUINTIC_CRUISE_SPEED_FRACTION`] of its peak (`|τ − ½| ≤ 0.0797`, the middle 16 % of the move),
    /// [`Phase::Acceleration`] elsewhere.
    Quintic,
    /// Constant acceleration for `ramp_fraction·T`, constant velocity, constant deceleration for `ramp_fraction·T`;
    /// `ramp_fraction` in `(0, 0.5]` (0.5: no cruise). Ramps are labelled [`Phase::Acceleration`], the cruise
    /// [`Phase::ConstantVelocity`].
    Trapezoidal {
        /// Each ramp's share of the duration.
        ramp_fraction: f64,
    },
}

/// A quintic segment counts as cruising where its speed is at least this fraction of its peak speed.
pub const QUINTIC_CRUISE_SPEED_FRACTION: f64 = 0.95;

/// Quintic peak of `ds/dτ` (at τ = ½).
const QUINTIC_PEAK_SPEED: f64 = 1.875;
/// Quintic peak of `|d²s/dτ²|` (at τ = ½ ± √3/6): 10/√3.
const QUINTIC_PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;

/// A rest-to-rest move from `start` to `end` in `duration` seconds (a dwell when they are equal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<const N: usize> {
    start: [f64; N],
    end: [f64; N],
    duration: f64,
    profile: Profile,
    dwell: bool,
}

impl<const N: usize> Segment<N> {
    /// A move; errors name segment 1 (motion cycles renumber them).
    pub fn new(start: [f64; N], end: [f64; N], duration: f64, profile: Profile) -> Result<Self, TrajectoryError> {
        Self::numbered(0, start, end, duration, profile)
    }

    pub(crate) fn numbered(
        segment: usize,
        start: [f64; N],
        end: [f64; N],
        duration: f64,
        profile: Profile,
    ) -> Result<Self, TrajectoryError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(TrajectoryError::BadDuration { segment, value: duration });
        }
        if let Profile::Trapezoidal { ramp_fraction } = profile
            && !(ramp_fraction > 0.0 && ramp_fraction <= 0.5)
        {
            return Err(TrajectoryError::BadRampFraction { segment, value: ramp_fraction });
        }
        for (joint, v) in start.iter().chain(&end).enumerate() {
            if !v.is_finite() {
                return Err(TrajectoryError::NotFinite { segment, joint: joint % N.max(1), value: *v });
            }
        }
        Ok(Self { start, end, duration, profile, dwell: start == end })
    }

    /// Standing still at `pose` for `duration` seconds.
    pub fn dwell(pose: [f64; N], duration: f64) -> Result<Self, TrajectoryError> {
        Self::new(pose, pose, duration, Profile::Quintic)
    }

    /// The start pose.
    pub fn start(&self) -> &[f64; N] {
        &self.start
    }

    /// The end pose.
    pub fn end(&self) -> &[f64; N] {
        &self.end
    }

    /// The profile.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// True for a dwell (no joint moves): labelled [`Phase::Standstill`].
    pub fn is_dwell(&self) -> bool {
        self.dwell
    }

    /// Peak `|q̇_j|` per joint.
    pub fn peak_velocity(&self) -> [f64; N] {
        let (v, _) = shape_peaks(self.profile);
        std::array::from_fn(|j| (self.end[j] - self.start[j]).abs() * v / self.duration)
    }

    /// Peak `|q̈_j|` per joint.
    pub fn peak_acceleration(&self) -> [f64; N] {
        let (_, a) = shape_peaks(self.profile);
        std::array::from_fn(|j| (self.end[j] - self.start[j]).abs() * a / (self.duration * self.duration))
    }

    /// The shortest duration of a move from `start` to `end` with `profile` that keeps every joint within its
    /// velocity and acceleration limits (0 for no motion).
    pub fn minimum_duration(start: &[f64; N], end: &[f64; N], profile: Profile, limits: &JointLimits<N>) -> f64 {
        let (v, a) = shape_peaks(profile);
        (0..N)
            .map(|j| {
                let d = (end[j] - start[j]).abs();
                (d * v / limits.velocity[j]).max((d * a / limits.acceleration[j]).sqrt())
            })
            .fold(0.0, f64::max)
    }

    /// Checks the segment against `limits` (the poses, the peak velocity and acceleration); `segment` numbers it in
    /// errors. Positions between the poses need no check: every joint moves monotonically.
    pub(crate) fn check(&self, segment: Option<usize>, limits: &JointLimits<N>) -> Result<(), TrajectoryError> {
        for j in 0..N {
            let [lo, hi] = limits.position[j];
            for q in [self.start[j], self.end[j]] {
                if q < lo {
                    return Err(TrajectoryError::OutOfLimits {
                        joint: j,
                        limit: Limit::Position,
                        value: q,
                        bound: lo,
                        segment,
                    });
                }
                if q > hi {
                    return Err(TrajectoryError::OutOfLimits {
                        joint: j,
                        limit: Limit::Position,
                        value: q,
                        bound: hi,
                        segment,
                    });
                }
            }
        }
        let (v, a) = (self.peak_velocity(), self.peak_acceleration());
        for j in 0..N {
            // A relative allowance, so that a move timed by `minimum_duration` passes despite rounding.
            if v[j] > limits.velocity[j] * (1.0 + 1e-12) {
                return Err(TrajectoryError::OutOfLimits {
                    joint: j,
                    limit: Limit::Velocity,
                    value: v[j],
                    bound: limits.velocity[j],
                    segment,
                });
            }
            if a[j] > limits.acceleration[j] * (1.0 + 1e-12) {
                return Err(TrajectoryError::OutOfLimits {
                    joint: j,
                    limit: Limit::Acceleration,
                    value: a[j],
                    bound: limits.acceleration[j],
                    segment,
                });
            }
        }
        Ok(())
    }

    /// The reference `t` seconds after the segment's start (clamped to `[0, duration]`).
    pub fn evaluate(&self, t: f64) -> Reference<N> {
        let tau = (t / self.duration).clamp(0.0, 1.0);
        if self.dwell {
            return Reference { q: self.start, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill };
        }
        let (s, ds, dds, phase) = shape(self.profile, tau);
        let (k1, k2) = (1.0 / self.duration, 1.0 / (self.duration * self.duration));
        let mut r = Reference { q: self.start, qd: [0.0; N], qdd: [0.0; N], phase };
        for j in 0..N {
            let d = self.end[j] - self.start[j];
            r.q[j] = if tau >= 1.0 { self.end[j] } else { self.start[j] + d * s };
            r.qd[j] = d * ds * k1;
            r.qdd[j] = d * dds * k2;
        }
        r
    }
}

/// Peak `ds/dτ` and `|d²s/dτ²|` of a profile.
fn shape_peaks(profile: Profile) -> (f64, f64) {
    match profile {
        Profile::Quintic => (QUINTIC_PEAK_SPEED, QUINTIC_PEAK_ACCELERATION),
        Profile::Trapezoidal { ramp_fraction: r } => {
            let v = 1.0 / (1.0 - r);
            (v, v / r)
        }
    }
}

/// `s, ds/dτ, d²s/dτ²` and the phase at normalized time `τ ∈ [0, 1]`.
fn shape(profile: Profile, tau: f64) -> (f64, f64, f64, Phase) {
    match profile {
        Profile::Quintic => {
            let (t2, t3) = (tau * tau, tau * tau * tau);
            let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
            let ds = 30.0 * t2 * (1.0 - tau) * (1.0 - tau);
            let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
            let phase = if ds >= QUINTIC_CRUISE_SPEED_FRACTION * QUINTIC_PEAK_SPEED {
                Phase::ConstantVelocity
            } else {
                Phase::Acceleration
            };
            (s, ds, dds, phase)
        }
        Profile::Trapezoidal { ramp_fraction: r } => {
            let v = 1.0 / (1.0 - r);
            let a = v / r;
            if tau < r {
                (0.5 * a * tau * tau, a * tau, a, Phase::Acceleration)
            } else if tau < 1.0 - r {
                (0.5 * a * r * r + v * (tau - r), v, 0.0, Phase::ConstantVelocity)
            } else if tau < 1.0 {
                let sigma = 1.0 - tau;
                (1.0 - 0.5 * a * sigma * sigma, a * sigma, -a, Phase::Acceleration)
            } else {
                (1.0, 0.0, 0.0, Phase::Acceleration)
            }
        }
    }
}

impl<const N: usize> Trajectory<N> for Segment<N> {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn reference(&self, t: f64) -> Reference<N> {
        if t >= self.duration {
            return Reference { q: self.end, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill };
        }
        self.evaluate(t)
    }
}
