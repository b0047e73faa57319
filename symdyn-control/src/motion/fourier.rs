//! Persistently exciting trajectories: a finite Fourier series per joint (Swevers' form), checked against, scaled
//! to or shrunk within the joint limits, optionally at rest at both ends.
//!
//! Joint `j` with base frequency `f` (`ω = 2πf`) and `L` harmonics:
//!
//! ```text
//! q_j(t)  = q_j0 + Σ_l  a_jl/(lω) sin(lωt) − b_jl/(lω) cos(lωt)
//! q̇_j(t)  =        Σ_l  a_jl cos(lωt) + b_jl sin(lωt)
//! q̈_j(t)  =        Σ_l  lω (b_jl cos(lωt) − a_jl sin(lωt))
//! ```
//!
//! so `a`, `b` are velocity amplitudes (rad/s or m/s). The motion is periodic with period `1/f`.
//!
//! **Extremes.** [`FourierTrajectory::extremes`] finds them exactly (to rounding): sign changes of the next
//! derivative on a fine grid, then bisection. [`FourierTrajectory::grid_extremes`] takes the largest values on a
//! grid of at least 40 points per period of the highest harmonic: cheaper, for optimizers that rescale the series
//! at every step, and never beyond the exact extremes (but for rounding).
//!
//! **Rest at the ends.** On the subspace `Σ_l a_jl = 0`, `Σ_l l·b_jl = 0` the velocity and the acceleration are
//! zero at `t = 0` and so after every whole period: the motion starts and ends at rest, and a simulator or a robot
//! can run it from standstill and hold its end ([`FourierTrajectory::with_rest_at_the_ends`] projects onto it).
//! Scaling a joint's coefficients keeps the rest conditions, and the extremes scale with it.
//!
//! **As a [`Trajectory`].** Over `[0, duration)` the series, labelled [`Phase::Acceleration`] (an excitation never
//! cruises or rests); before it the start position and after it the final position, held at
//! [`Phase::Standstill`] with zero velocity.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{JointLimits, Limit, Phase, Reference, Trajectory, TrajectoryError};

/// The most harmonics [`FourierTrajectory::random`] draws per joint (an exciting motion has a handful).
pub const MAX_HARMONICS: usize = 10_000;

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

impl FourierJoint {
    fn scale(&mut self, s: f64) {
        self.sine.iter_mut().for_each(|a| *a *= s);
        self.cosine.iter_mut().for_each(|b| *b *= s);
    }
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

/// A finite Fourier series per joint run for a number of periods (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierTrajectory<const N: usize> {
    base_frequency: f64,
    joints: [FourierJoint; N],
    periods: f64,
}

impl<const N: usize> FourierTrajectory<N> {
    /// The series as given, checked against `limits` with the exact extremes: an error names the first joint and
    /// limit passed.
    pub fn new(
        base_frequency: f64,
        joints: [FourierJoint; N],
        periods: f64,
        limits: &JointLimits<N>,
    ) -> Result<Self, TrajectoryError> {
        let t = Self::from_coefficients(base_frequency, joints, periods)?;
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

    /// The series as given, without limits: a positive finite base frequency (Hz) and number of periods, finite
    /// coefficients, as many sine as cosine coefficients per joint (joints may have different numbers).
    pub fn from_coefficients(
        base_frequency: f64,
        joints: [FourierJoint; N],
        periods: f64,
    ) -> Result<Self, TrajectoryError> {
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

    /// The series with each joint's coefficients scaled (up or down) so that its tightest limit is used to
    /// `fraction`, by the exact extremes: the excursion from the offset reaches at most `fraction` of the distance
    /// to either position limit, the peak velocity and acceleration at most `fraction` of their limits, and one of
    /// them exactly. A joint whose coefficients are all zero stays at its offset; an offset outside the position
    /// limits is an error.
    pub fn scaled_to_limits(
        base_frequency: f64,
        joints: [FourierJoint; N],
        periods: f64,
        limits: &JointLimits<N>,
        fraction: f64,
    ) -> Result<Self, TrajectoryError> {
        check_fraction(fraction)?;
        limits.validate()?;
        let mut t = Self::from_coefficients(base_frequency, joints, periods)?;
        t.check_offsets(limits)?;
        for j in 0..N {
            let scale = t.joint_scale(j, &t.extremes(j), limits);
            if scale.is_finite() {
                t.joints[j].scale(fraction * scale);
            }
        }
        Ok(t)
    }

    /// The series with each joint's coefficients scaled down (never up) so that, on a grid of `points` instants
    /// per period ([`Self::grid_extremes`]), the motion uses at most `fraction` of the limits: the excursion from
    /// the offset at most `fraction` of the distance to either position limit, the velocity and the acceleration
    /// at most `fraction` of their limits. Keeps the rest conditions; an offset outside the position limits is an
    /// error.
    pub fn shrunk_to_limits(
        mut self,
        limits: &JointLimits<N>,
        fraction: f64,
        points: usize,
    ) -> Result<Self, TrajectoryError> {
        check_fraction(fraction)?;
        limits.validate()?;
        self.check_offsets(limits)?;
        let extremes = self.grid_extremes(points);
        for (j, e) in extremes.iter().enumerate() {
            let s = fraction * self.joint_scale(j, e, limits);
            if s < 1.0 {
                self.joints[j].scale(s);
            }
        }
        Ok(self)
    }

    /// A seeded random series (at most [`MAX_HARMONICS`] harmonics): coefficients uniform in `±1/l` for harmonic `l`, then [`Self::scaled_to_limits`].
    pub fn random(
        base_frequency: f64,
        harmonics: usize,
        offset: [f64; N],
        periods: f64,
        limits: &JointLimits<N>,
        fraction: f64,
        seed: u64,
    ) -> Result<Self, TrajectoryError> {
        if harmonics > MAX_HARMONICS {
            return Err(TrajectoryError::TooMany { what: "harmonics", count: harmonics as f64, limit: MAX_HARMONICS });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let joints = offset.map(|offset| {
            let mut draw = |l: usize| rng.random_range(-1.0..=1.0) / l as f64;
            let sine: Vec<f64> = (1..=harmonics).map(&mut draw).collect();
            let cosine: Vec<f64> = (1..=harmonics).map(&mut draw).collect();
            FourierJoint { offset, sine, cosine }
        });
        Self::scaled_to_limits(base_frequency, joints, periods, limits, fraction)
    }

    /// The series projected onto the rest conditions `Σ_l a_jl = 0`, `Σ_l l·b_jl = 0` (the Euclidean projection
    /// of each joint's coefficients): zero velocity and acceleration at the start and after every whole period.
    pub fn with_rest_at_the_ends(mut self) -> Self {
        for joint in &mut self.joints {
            let n = joint.sine.len();
            if n == 0 {
                continue;
            }
            let l2: f64 = (1..=n).map(|l| (l * l) as f64).sum();
            let mean = joint.sine.iter().sum::<f64>() / n as f64;
            let moment = joint.cosine.iter().enumerate().map(|(l, b)| (l + 1) as f64 * b).sum::<f64>();
            for (l, (a, b)) in joint.sine.iter_mut().zip(&mut joint.cosine).enumerate() {
                *a -= mean;
                *b -= (l + 1) as f64 * moment / l2;
            }
        }
        self
    }

    /// Each offset strictly inside its position range.
    fn check_offsets(&self, limits: &JointLimits<N>) -> Result<(), TrajectoryError> {
        for (j, joint) in self.joints.iter().enumerate() {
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
        }
        Ok(())
    }

    /// The factor that brings joint `j`'s tightest limit to exactly 1, given its extremes (infinite when it does
    /// not move).
    fn joint_scale(&self, j: usize, e: &FourierExtremes, limits: &JointLimits<N>) -> f64 {
        let offset = self.joints[j].offset;
        let [lo, hi] = limits.position[j];
        let mut scale = f64::INFINITY;
        let above = e.position_max - offset;
        let below = offset - e.position_min;
        if above > 0.0 {
            scale = scale.min((hi - offset) / above);
        }
        if below > 0.0 {
            scale = scale.min((offset - lo) / below);
        }
        if e.velocity > 0.0 {
            scale = scale.min(limits.velocity[j] / e.velocity);
        }
        if e.acceleration > 0.0 {
            scale = scale.min(limits.acceleration[j] / e.acceleration);
        }
        scale
    }

    /// The base frequency `f` (Hz).
    pub fn base_frequency(&self) -> f64 {
        self.base_frequency
    }

    /// The period `1/f` (s).
    pub fn period(&self) -> f64 {
        1.0 / self.base_frequency
    }

    /// The number of periods the motion lasts.
    pub fn periods(&self) -> f64 {
        self.periods
    }

    /// The joints' series.
    pub fn joints(&self) -> &[FourierJoint; N] {
        &self.joints
    }

    /// The largest number of harmonics of a joint.
    pub fn harmonics(&self) -> usize {
        self.joints.iter().map(|j| j.sine.len()).max().unwrap_or(0)
    }

    /// Position, velocity and acceleration of the (periodic) series at time `t`, at any `t` (the [`Trajectory`]
    /// holds the ends instead outside `[0, duration)`).
    pub fn state(&self, t: f64) -> ([f64; N], [f64; N], [f64; N]) {
        let w = 2.0 * std::f64::consts::PI * self.base_frequency;
        let (mut q, mut qd, mut qdd) = ([0.0; N], [0.0; N], [0.0; N]);
        for (j, joint) in self.joints.iter().enumerate() {
            let (mut p, mut v, mut acc) = (0.0, 0.0, 0.0);
            for (l, (a, b)) in joint.sine.iter().zip(&joint.cosine).enumerate() {
                let wl = w * (l + 1) as f64;
                let (s, c) = (wl * t).sin_cos();
                p += term(0, wl, *a, *b, s, c);
                v += term(1, wl, *a, *b, s, c);
                acc += term(2, wl, *a, *b, s, c);
            }
            (q[j], qd[j], qdd[j]) = (joint.offset + p, v, acc);
        }
        (q, qd, qdd)
    }

    /// The position at `t = 0`, where the motion starts.
    pub fn start(&self) -> [f64; N] {
        self.state(0.0).0
    }

    /// The position at the end of the motion, held after it (the start after a whole number of periods).
    pub fn end(&self) -> [f64; N] {
        self.state(self.periods.fract() * self.period()).0
    }

    /// The `order`-th time derivative of joint `j`'s series without its offset (0: position … 3: jerk), computed
    /// term by term as in [`Self::state`].
    fn derivative(&self, j: usize, order: u32, t: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * self.base_frequency;
        let joint = &self.joints[j];
        let mut sum = 0.0;
        for (l, (a, b)) in joint.sine.iter().zip(&joint.cosine).enumerate() {
            let wl = w * (l + 1) as f64;
            let (s, c) = (wl * t).sin_cos();
            sum += term(order, wl, *a, *b, s, c);
        }
        sum
    }

    /// Joint `j`'s exact extremes over one period (0-based `j < N`): those of a fine grid, refined by bisection on
    /// the next derivative wherever it changes sign.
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

    /// Every joint's extremes over one period on a grid of `points` instants (at least 40 per period of the highest
    /// harmonic, and 2): never beyond the exact ones of [`Self::extremes`] but for rounding.
    pub fn grid_extremes(&self, points: usize) -> [FourierExtremes; N] {
        let points = points.max(40 * self.harmonics()).max(2);
        let mut e = [FourierExtremes {
            position_min: f64::INFINITY,
            position_max: f64::NEG_INFINITY,
            velocity: 0.0,
            acceleration: 0.0,
        }; N];
        for k in 0..points {
            let (q, qd, qdd) = self.state(k as f64 * self.period() / points as f64);
            for (j, e) in e.iter_mut().enumerate() {
                e.position_min = e.position_min.min(q[j]);
                e.position_max = e.position_max.max(q[j]);
                e.velocity = e.velocity.max(qd[j].abs());
                e.acceleration = e.acceleration.max(qdd[j].abs());
            }
        }
        e
    }
}

/// Harmonic `l`'s share of the `order`-th derivative (0…3) of a joint's series without its offset: coefficients
/// `a`, `b`, `wl = lω`, `s`, `c` the sine and cosine of `lωt`.
fn term(order: u32, wl: f64, a: f64, b: f64, s: f64, c: f64) -> f64 {
    match order {
        0 => (a * s - b * c) / wl,
        1 => a * c + b * s,
        2 => wl * (b * c - a * s),
        _ => -wl * wl * (a * c + b * s),
    }
}

fn check_fraction(fraction: f64) -> Result<(), TrajectoryError> {
    if fraction > 0.0 && fraction <= 1.0 { Ok(()) } else { Err(TrajectoryError::BadFraction { value: fraction }) }
}

impl<const N: usize> Trajectory<N> for FourierTrajectory<N> {
    fn duration(&self) -> f64 {
        self.periods / self.base_frequency
    }

    fn reference(&self, t: f64) -> Reference<N> {
        let hold = |q| Reference { q, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill };
        if t >= self.duration() || t.is_nan() {
            return hold(self.end());
        }
        if t < 0.0 {
            return hold(self.start());
        }
        let (q, qd, qdd) = self.state(t);
        Reference { q, qd, qdd, phase: Phase::Acceleration }
    }
}
