//! Persistently exciting trajectories: a finite Fourier series per joint (Swevers' form), checked against or scaled
//! to the joint limits.
//!
//! Joint `j` with base frequency `f` (`ω = 2πf`) and `L` harmonics:
//!
//! ```text
//! q_j(t)  = q_j0 + Σ_l  a_jl/(lω) sin(lωt) − b_jl/(lω) cos(lωt)
//! q̇_j(t)  =        Σ_l  a_jl cos(lωt) + b_jl sin(lωt)
//! q̈_j(t)  =        Σ_l  lω (b_jl cos(lωt) − a_jl sin(lωt))
//! ```
//!
//! so `a`, `b` are velocity amplitudes (rad/s or m/s). The motion is periodic with period `1/f`; its extremes are
//! found exactly (to rounding): sign changes of the next derivative on a fine grid, then bisection.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_control::{Phase, Reference, Trajectory};

use super::{JointLimits, Limit, TrajectoryError};

/// One joint's series: `offset` `q_j0`, sine coefficients `a_jl` and cosine coefficients `b_jl`, `l = 1…L`.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierJoint {
    /// The offset `q_j0`.
    pub offset: f64,
    /// `a_j1 … a_jL`.
    pub sine: Vec<f64>,
    /// `b_j1 … b_jL`.
    pub cosine: Vec<f64>,
}

/// One joint's extremes over a period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourierExtremes {
    /// Lowest position.
    pub position_min: f64,
    /// Highest position.
    pub position_max: f64,
    /// Peak `|q̇|`.
    pub velocity: f64,
    /// Peak `|q̈|`.
    pub acceleration: f64,
}

/// A finite Fourier series per joint run for a number of periods; the reference is labelled
/// [`Phase::Acceleration`] throughout (the excitation never cruises or rests), and after the last period the final
/// position is held ([`Phase::Standstill`], zero velocity).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierTrajectory<const N: usize> {
    base_frequency: f64,
    joints: [FourierJoint; N],
    periods: f64,
}

impl<const N: usize> FourierTrajectory<N> {
    /// The series as given, checked against `limits`: an error names the first joint and limit passed.
    pub fn new(
        base_frequency: f64,
        joints: [FourierJoint; N],
        periods: f64,
        limits: &JointLimits<N>,
    ) -> Result<Self, TrajectoryError> {
        let t = Self::unchecked(base_frequency, joints, periods)?;
        limits.validate()?;
        for j in 0..N {
            let e = t.extremes(j);
            let [lo, hi] = limits.position[j];
            let out =
                |limit, value, bound| TrajectoryError::OutOfLimits { joint: j, limit, value, bound, segment: None };
            if e.position_min < lo {
                return Err(out(Limit::Position, e.position_min, lo));
            }
            if e.position_max > hi {
                return Err(out(Limit::Position, e.position_max, hi));
            }
            if e.velocity > limits.velocity[j] {
                return Err(out(Limit::Velocity, e.velocity, limits.velocity[j]));
            }
            if e.acceleration > limits.acceleration[j] {
                return Err(out(Limit::Acceleration, e.acceleration, limits.acceleration[j]));
            }
        }
        Ok(t)
    }

    /// The series with each joint's coefficients scaled (up or down) so that its tightest limit is used to
    /// `fraction`: the excursion from the offset reaches at most `fraction` of the distance to either position limit,
    /// the peak velocity and acceleration at most `fraction` of their limits, and one of them exactly. A joint whose
    /// coefficients are all zero stays at its offset; an offset outside the position limits is an error.
    pub fn scaled_to_limits(
        base_frequency: f64,
        mut joints: [FourierJoint; N],
        periods: f64,
        limits: &JointLimits<N>,
        fraction: f64,
    ) -> Result<Self, TrajectoryError> {
        if !(fraction > 0.0 && fraction <= 1.0) {
            return Err(TrajectoryError::BadFraction { value: fraction });
        }
        limits.validate()?;
        let unscaled = Self::unchecked(base_frequency, joints.clone(), periods)?;
        for (j, joint) in joints.iter_mut().enumerate() {
            let [lo, hi] = limits.position[j];
            if !(lo < joint.offset && joint.offset < hi) {
                let bound = if joint.offset <= lo { lo } else { hi };
                return Err(TrajectoryError::OutOfLimits {
                    joint: j,
                    limit: Limit::Position,
                    value: joint.offset,
                    bound,
                    segment: None,
                });
            }
            let e = unscaled.extremes(j);
            let mut scale = f64::INFINITY;
            let above = e.position_max - joint.offset;
            let below = joint.offset - e.position_min;
            if above > 0.0 {
                scale = scale.min((hi - joint.offset) / above);
            }
            if below > 0.0 {
                scale = scale.min((joint.offset - lo) / below);
            }
            if e.velocity > 0.0 {
                scale = scale.min(limits.velocity[j] / e.velocity);
            }
            if e.acceleration > 0.0 {
                scale = scale.min(limits.acceleration[j] / e.acceleration);
            }
            if scale.is_finite() {
                let s = fraction * scale;
                joint.sine.iter_mut().for_each(|a| *a *= s);
                joint.cosine.iter_mut().for_each(|b| *b *= s);
            }
        }
        Self::unchecked(base_frequency, joints, periods)
    }

    /// A seeded random series: coefficients uniform in `±1/l` for harmonic `l`, then [`Self::scaled_to_limits`].
    pub fn random(
        base_frequency: f64,
        harmonics: usize,
        offset: [f64; N],
        periods: f64,
        limits: &JointLimits<N>,
        fraction: f64,
        seed: u64,
    ) -> Result<Self, TrajectoryError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let joints = offset.map(|offset| {
            let mut draw = |l: usize| rng.random_range(-1.0..=1.0) / l as f64;
            let sine: Vec<f64> = (1..=harmonics).map(&mut draw).collect();
            let cosine: Vec<f64> = (1..=harmonics).map(&mut draw).collect();
            FourierJoint { offset, sine, cosine }
        });
        Self::scaled_to_limits(base_frequency, joints, periods, limits, fraction)
    }

    fn unchecked(base_frequency: f64, joints: [FourierJoint; N], periods: f64) -> Result<Self, TrajectoryError> {
        if !(base_frequency.is_finite() && base_frequency > 0.0) {
            return Err(TrajectoryError::BadFrequency { value: base_frequency });
        }
        if !(periods.is_finite() && periods > 0.0) {
            return Err(TrajectoryError::BadPeriods { value: periods });
        }
        for (j, joint) in joints.iter().enumerate() {
            if joint.sine.len() != joint.cosine.len() {
                return Err(TrajectoryError::CoefficientCount {
                    joint: j,
                    sine: joint.sine.len(),
                    cosine: joint.cosine.len(),
                });
            }
            if !joint.offset.is_finite() {
                return Err(TrajectoryError::BadCoefficient {
                    joint: j,
                    what: "offset".to_string(),
                    value: joint.offset,
                });
            }
            for (l, (a, b)) in joint.sine.iter().zip(&joint.cosine).enumerate() {
                if !a.is_finite() {
                    return Err(TrajectoryError::BadCoefficient { joint: j, what: format!("a{}", l + 1), value: *a });
                }
                if !b.is_finite() {
                    return Err(TrajectoryError::BadCoefficient { joint: j, what: format!("b{}", l + 1), value: *b });
                }
            }
        }
        Ok(Self { base_frequency, joints, periods })
    }

    /// The base frequency `f` (Hz).
    pub fn base_frequency(&self) -> f64 {
        self.base_frequency
    }

    /// The period `1/f` (s).
    pub fn period(&self) -> f64 {
        1.0 / self.base_frequency
    }

    /// The joints' series.
    pub fn joints(&self) -> &[FourierJoint; N] {
        &self.joints
    }

    /// The `order`-th time derivative of joint `j`'s series without its offset (0: position, 1: velocity, …).
    fn derivative(&self, j: usize, order: u32, t: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * self.base_frequency;
        let joint = &self.joints[j];
        let shift = order as f64 * std::f64::consts::FRAC_PI_2;
        let mut sum = 0.0;
        for (l, (a, b)) in joint.sine.iter().zip(&joint.cosine).enumerate() {
            let wl = w * (l + 1) as f64;
            let gain = wl.powi(order as i32 - 1);
            let th = wl * t + shift;
            sum += gain * (a * th.sin() - b * th.cos());
        }
        sum
    }

    /// Joint `j`'s extremes over one period (0-based `j`).
    pub fn extremes(&self, j: usize) -> FourierExtremes {
        let harmonics = self.joints[j].sine.len();
        let points = 64 * harmonics.max(1) + 64;
        let period = self.period();
        let dt = period / points as f64;
        let mut out = [(f64::INFINITY, f64::NEG_INFINITY); 3];
        for (order, slot) in out.iter_mut().enumerate() {
            let order = order as u32;
            let mut consider = |t: f64| {
                let v = self.derivative(j, order, t);
                slot.0 = slot.0.min(v);
                slot.1 = slot.1.max(v);
            };
            let mut g_prev = self.derivative(j, order + 1, 0.0);
            consider(0.0);
            for k in 1..=points {
                let t = k as f64 * dt;
                let g = self.derivative(j, order + 1, t);
                consider(t);
                if (g_prev < 0.0) != (g < 0.0) {
                    // An extremum of this order in (t − dt, t): bisect the next derivative.
                    let (mut a, mut b, mut ga) = (t - dt, t, g_prev);
                    for _ in 0..60 {
                        let m = 0.5 * (a + b);
                        let gm = self.derivative(j, order + 1, m);
                        if (gm < 0.0) == (ga < 0.0) {
                            a = m;
                            ga = gm;
                        } else {
                            b = m;
                        }
                    }
                    consider(0.5 * (a + b));
                }
                g_prev = g;
            }
        }
        let offset = self.joints[j].offset;
        FourierExtremes {
            position_min: offset + out[0].0,
            position_max: offset + out[0].1,
            velocity: out[1].0.abs().max(out[1].1.abs()),
            acceleration: out[2].0.abs().max(out[2].1.abs()),
        }
    }
}

impl<const N: usize> Trajectory<N> for FourierTrajectory<N> {
    fn duration(&self) -> f64 {
        self.periods / self.base_frequency
    }

    fn reference(&self, t: f64) -> Reference<N> {
        let end = self.duration();
        if t >= end || t.is_nan() {
            let q = std::array::from_fn(|j| self.joints[j].offset + self.derivative(j, 0, end));
            return Reference { q, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill };
        }
        Reference {
            q: std::array::from_fn(|j| self.joints[j].offset + self.derivative(j, 0, t)),
            qd: std::array::from_fn(|j| self.derivative(j, 1, t)),
            qdd: std::array::from_fn(|j| self.derivative(j, 2, t)),
            phase: Phase::Acceleration,
        }
    }
}
