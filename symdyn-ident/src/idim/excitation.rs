//! Excitation trajectories: a finite Fourier series per joint, its coefficients optimized for the condition number
//! of the stacked base regressor within position, velocity and acceleration limits.
//!
//! Joint `j` follows (Swevers et al.)
//!
//! ```text
//! q_j(t) = q0_j + Σ_{l=1..L} [ a_jl/(ω l) sin(ω l t) − b_jl/(ω l) cos(ω l t) ],   ω = 2π f
//! ```
//!
//! so `q̇_j = Σ a_jl cos(ω l t) + b_jl sin(ω l t)`. The coefficients are kept on the subspace `Σ_l a_jl = 0`,
//! `Σ_l l b_jl = 0`, where `q̇(0) = q̈(0) = 0`: the motion starts and ends (after whole periods) at rest, so a
//! simulator or a robot can run it from standstill and hold the end.
//!
//! **Limits.** `q0` is the middle of the position range. After every change the coefficients of each joint are
//! scaled down (never up) until, on a grid of at least 40 points per period of the highest harmonic, the position
//! stays within `(1 − margin)` of the half-range around `q0`, and `|q̇|`, `|q̈|` within `(1 − margin)` of their
//! limits. Scaling keeps the rest conditions, and the extremes scale with it.
//!
//! **Optimizer.** The cost is `log10` of the condition number of the stacked regressor (base regressor and
//! friction columns, every column scaled to unit norm) on `points` samples of one period, computed from the
//! eigenvalues of the scaled Gram matrix (a design criterion only: the estimation itself never forms normal
//! equations). A seeded (1+1) evolution strategy minimizes it: every coefficient is perturbed by a Gaussian step
//! `σ × the joint's velocity limit`, the candidate made feasible, and kept if it lowers the cost; `σ` grows by 1.5
//! on success and shrinks by `1.5^(−1/4)` on failure (the one-fifth rule), and is reset to its start when it falls
//! below `10⁻⁴`. Start: uniform random coefficients from the seed.

use std::f64::consts::PI;
use std::io::Write;

use nalgebra::{DMatrix, SymmetricEigen};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_control::{Phase, Reference, Trajectory};
use symdyn_model::RobotModel;

use super::IdimError;
use super::regressor::{FrictionTerms, Layout};

/// A finite Fourier series per joint (see the module documentation for the formula).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierTrajectory<const N: usize> {
    /// The base frequency `f` (Hz); the period is `1/f`.
    pub frequency: f64,
    /// Number of periods the motion lasts.
    pub periods: usize,
    /// `q0`, the middle of the motion.
    pub offset: [f64; N],
    /// `a[l][j]`: the cosine coefficient of joint `j`'s velocity at harmonic `l + 1` (rad/s or m/s).
    pub a: Vec<[f64; N]>,
    /// `b[l][j]`: the sine coefficient of joint `j`'s velocity at harmonic `l + 1`.
    pub b: Vec<[f64; N]>,
}

/// The extremes of a trajectory per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes<const N: usize> {
    /// Smallest position.
    pub q_min: [f64; N],
    /// Largest position.
    pub q_max: [f64; N],
    /// Largest `|q̇|`.
    pub qd_max: [f64; N],
    /// Largest `|q̈|`.
    pub qdd_max: [f64; N],
}

impl<const N: usize> FourierTrajectory<N> {
    /// The number of harmonics `L`.
    pub fn harmonics(&self) -> usize {
        self.a.len()
    }

    /// One period (s).
    pub fn period(&self) -> f64 {
        1.0 / self.frequency
    }

    /// Position, velocity and acceleration of the (periodic) series at time `t`.
    pub fn state(&self, t: f64) -> ([f64; N], [f64; N], [f64; N]) {
        let w = 2.0 * PI * self.frequency;
        let mut q = self.offset;
        let mut qd = [0.0; N];
        let mut qdd = [0.0; N];
        for (l, (a, b)) in self.a.iter().zip(&self.b).enumerate() {
            let wl = w * (l + 1) as f64;
            let (s, c) = (wl * t).sin_cos();
            for j in 0..N {
                q[j] += (a[j] * s - b[j] * c) / wl;
                qd[j] += a[j] * c + b[j] * s;
                qdd[j] += wl * (b[j] * c - a[j] * s);
            }
        }
        (q, qd, qdd)
    }

    /// The position at `t = 0` (and after every whole period), where the motion starts and ends.
    pub fn start(&self) -> [f64; N] {
        self.state(0.0).0
    }

    /// The extremes over one period sampled at `points` instants (at least 40 per period of the highest harmonic).
    pub fn extremes(&self, points: usize) -> Extremes<N> {
        let points = points.max(40 * self.harmonics()).max(2);
        let mut e =
            Extremes { q_min: [f64::INFINITY; N], q_max: [f64::NEG_INFINITY; N], qd_max: [0.0; N], qdd_max: [0.0; N] };
        for k in 0..points {
            let (q, qd, qdd) = self.state(k as f64 * self.period() / points as f64);
            for j in 0..N {
                e.q_min[j] = e.q_min[j].min(q[j]);
                e.q_max[j] = e.q_max[j].max(q[j]);
                e.qd_max[j] = e.qd_max[j].max(qd[j].abs());
                e.qdd_max[j] = e.qdd_max[j].max(qdd[j].abs());
            }
        }
        e
    }

    /// Writes the motion sampled every `step` seconds from 0 to the duration as CSV: columns `t`, `q1..qn`,
    /// `qd1..qdn`, `qdd1..qddn` (the identification's input format, torques aside).
    pub fn write_csv(&self, out: &mut impl Write, step: f64) -> std::io::Result<()> {
        let names = |p: &str| (1..=N).map(|j| format!("{p}{j}")).collect::<Vec<_>>().join(",");
        writeln!(out, "t,{},{},{}", names("q"), names("qd"), names("qdd"))?;
        if !(step > 0.0 && step.is_finite()) {
            return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "the step must be positive"));
        }
        let count = (self.duration() / step).round() as usize;
        for k in 0..=count {
            let t = k as f64 * step;
            let r = self.reference(t);
            let cells: Vec<String> =
                std::iter::once(t).chain(r.q).chain(r.qd).chain(r.qdd).map(|v| format!("{v}")).collect();
            writeln!(out, "{}", cells.join(","))?;
        }
        Ok(())
    }

    /// Projects onto the rest conditions `Σ_l a_jl = 0`, `Σ_l l·b_jl = 0` (Euclidean projection per joint).
    fn rest_at_the_ends(&mut self) {
        let n = self.harmonics();
        if n == 0 {
            return;
        }
        let l2: f64 = (1..=n).map(|l| (l * l) as f64).sum();
        for j in 0..N {
            let mean = self.a.iter().map(|a| a[j]).sum::<f64>() / n as f64;
            let moment = self.b.iter().enumerate().map(|(l, b)| (l + 1) as f64 * b[j]).sum::<f64>();
            for l in 0..n {
                self.a[l][j] -= mean;
                self.b[l][j] -= (l + 1) as f64 * moment / l2;
            }
        }
    }

    /// Scales each joint's coefficients down so that the motion keeps within `limits`.
    fn keep_within(&mut self, limits: &Limits<N>, points: usize) {
        let e = self.extremes(points);
        for j in 0..N {
            let deviation = (e.q_max[j] - self.offset[j]).max(self.offset[j] - e.q_min[j]);
            let mut s: f64 = 1.0;
            for (used, allowed) in
                [(deviation, limits.half_range[j]), (e.qd_max[j], limits.qd[j]), (e.qdd_max[j], limits.qdd[j])]
            {
                if used > allowed {
                    s = s.min(allowed / used);
                }
            }
            if s < 1.0 {
                for l in 0..self.harmonics() {
                    self.a[l][j] *= s;
                    self.b[l][j] *= s;
                }
            }
        }
    }
}

impl<const N: usize> Trajectory<N> for FourierTrajectory<N> {
    fn duration(&self) -> f64 {
        self.periods as f64 * self.period()
    }

    /// The series inside `(0, duration)` (phase `Acceleration`); before and after, standstill at the start position
    /// (the series' own state there: zero velocity and acceleration).
    fn reference(&self, t: f64) -> Reference<N> {
        if t > 0.0 && t < self.duration() {
            let (q, qd, qdd) = self.state(t);
            Reference { q, qd, qdd, phase: Phase::Acceleration }
        } else {
            Reference { q: self.start(), qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill }
        }
    }
}

/// The usable limits, margin applied.
#[derive(Debug, Clone, Copy)]
struct Limits<const N: usize> {
    half_range: [f64; N],
    qd: [f64; N],
    qdd: [f64; N],
}

/// Options of [`design_excitation`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationOptions<const N: usize> {
    /// Harmonics per joint. Default 5.
    pub harmonics: usize,
    /// Base frequency (Hz). Default 0.1.
    pub frequency: f64,
    /// Periods of the motion. Default 1.
    pub periods: usize,
    /// Position limits `[lower, upper]`; `None`: the model's.
    pub position_limits: Option<[[f64; 2]; N]>,
    /// Velocity limits; `None`: the model's.
    pub velocity_limits: Option<[f64; N]>,
    /// Acceleration limits (the model has none). Default 10 (rad/s² or m/s²) per joint.
    pub acceleration_limits: [f64; N],
    /// Fraction of every limit left free. Default 0.05.
    pub margin: f64,
    /// Friction columns of the regressor whose conditioning is optimized.
    pub friction: FrictionTerms,
    /// Regressor samples per period in the cost. Default 200.
    pub points: usize,
    /// Candidates tried by the optimizer. Default 400.
    pub iterations: usize,
    /// Seed of the random start and steps.
    pub seed: u64,
}

impl<const N: usize> Default for ExcitationOptions<N> {
    fn default() -> ExcitationOptions<N> {
        ExcitationOptions {
            harmonics: 5,
            frequency: 0.1,
            periods: 1,
            position_limits: None,
            velocity_limits: None,
            acceleration_limits: [10.0; N],
            margin: 0.05,
            friction: FrictionTerms::default(),
            points: 200,
            iterations: 400,
            seed: 1,
        }
    }
}

/// An optimized excitation trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation<const N: usize> {
    /// The trajectory.
    pub trajectory: FourierTrajectory<N>,
    /// The condition number of its column-scaled stacked regressor (the optimizer's samples).
    pub condition_number: f64,
    /// That of the random start.
    pub initial_condition_number: f64,
    /// Cost evaluations.
    pub evaluations: usize,
}

/// The eigen-decomposition of the Gram matrix `WᵀW` of the column-scaled stacked regressor of `layout` on
/// `points` samples of one period of `trajectory`; `None` when a column is zero. Returns the eigenvalues and the
/// eigenvectors (columns), and the indices of the zero columns.
fn scaled_gram<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    layout: &Layout,
    trajectory: &FourierTrajectory<N>,
    points: usize,
) -> Result<SymmetricEigen<f64, nalgebra::Dyn>, Vec<usize>> {
    let p = layout.len();
    let points = points.max(1);
    let mut gram = DMatrix::<f64>::zeros(p, p);
    let mut rows = vec![0.0; N * p];
    for k in 0..points {
        let (q, qd, qdd) = trajectory.state(k as f64 * trajectory.period() / points as f64);
        layout.rows(model, &q, &qd, &qdd, &mut rows);
        for row in rows.chunks_exact(p) {
            for (i, &ri) in row.iter().enumerate() {
                if ri == 0.0 {
                    continue;
                }
                for (jj, &rj) in row.iter().enumerate().skip(i) {
                    gram[(i, jj)] += ri * rj;
                }
            }
        }
    }
    let d: Vec<f64> = (0..p).map(|i| gram[(i, i)]).collect();
    let zero: Vec<usize> = (0..p).filter(|&i| d[i].is_nan() || d[i] <= 0.0).collect();
    if !zero.is_empty() {
        return Err(zero);
    }
    let scaled = DMatrix::from_fn(p, p, |i, j| {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        gram[(a, b)] / (d[i] * d[j]).sqrt()
    });
    Ok(SymmetricEigen::new(scaled))
}

/// Eigenvalues of a scaled Gram matrix below this fraction of the largest count as zero (a condition number of the
/// regressor above about `3·10⁷`).
const GRAM_TOLERANCE: f64 = 1e-15;

/// The condition number of the column-scaled stacked regressor of `layout` on `points` samples of one period of
/// `trajectory` (infinite when rank-deficient).
pub fn regressor_condition<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    layout: &Layout,
    trajectory: &FourierTrajectory<N>,
    points: usize,
) -> f64 {
    match scaled_gram(model, layout, trajectory, points) {
        Ok(eig) => {
            let max = eig.eigenvalues.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = eig.eigenvalues.iter().copied().fold(f64::INFINITY, f64::min);
            if min.is_nan() || min <= GRAM_TOLERANCE * max { f64::INFINITY } else { (max / min).sqrt() }
        }
        Err(_) => f64::INFINITY,
    }
}

/// The rank-deficiency error of a trajectory whose regressor is singular: the parameters of its null directions.
fn rank_error<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    layout: &Layout,
    trajectory: &FourierTrajectory<N>,
    points: usize,
) -> IdimError {
    let p = layout.len();
    match scaled_gram(model, layout, trajectory, points) {
        Ok(eig) => {
            let max = eig.eigenvalues.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let mut order: Vec<usize> = (0..p).collect();
            order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
            let singular: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i].max(0.0).sqrt()).collect();
            let mut v = DMatrix::zeros(p, p);
            for (to, &from) in order.iter().enumerate() {
                v.set_column(to, &eig.eigenvectors.column(from));
            }
            let tolerance = (GRAM_TOLERANCE * max).sqrt() / max.sqrt();
            match super::estimate::check_rank(&singular, &v, &layout.names, tolerance) {
                Err(e) => e,
                Ok(()) => IdimError::InvalidOption {
                    option: "excitation",
                    message: "no trajectory tried makes the regressor well-conditioned".into(),
                },
            }
        }
        Err(zero) => IdimError::RankDeficient {
            rank: p - zero.len(),
            columns: p,
            parameters: zero.iter().map(|&i| layout.names[i].clone()).collect(),
            directions: zero.iter().map(|&i| format!("{} (its column is zero)", layout.names[i])).collect(),
        },
    }
}

/// Designs a Fourier excitation trajectory for `model` (see the module documentation).
///
/// Fails with [`IdimError::RankDeficient`] when no trajectory tried makes the regressor full rank (a structural
/// deficiency: e.g. an offset `FOj` on a vertical prismatic joint duplicates its gravity term), naming the
/// parameters.
pub fn design_excitation<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    options: &ExcitationOptions<N>,
) -> Result<Excitation<N>, IdimError> {
    if options.harmonics == 0 || options.periods == 0 || !(options.frequency > 0.0 && options.frequency.is_finite()) {
        return Err(IdimError::InvalidOption {
            option: "excitation",
            message: format!(
                "harmonics ({}), periods ({}) and the frequency ({} Hz) must be positive",
                options.harmonics, options.periods, options.frequency
            ),
        });
    }
    if !(options.margin >= 0.0 && options.margin < 1.0) {
        return Err(IdimError::InvalidOption {
            option: "margin",
            message: format!("{} is not in [0, 1)", options.margin),
        });
    }
    let pos = options.position_limits.unwrap_or_else(|| model.position_limits());
    let vel = options.velocity_limits.unwrap_or_else(|| model.velocity_limits());
    let keep = 1.0 - options.margin;
    let mut limits = Limits { half_range: [0.0; N], qd: [0.0; N], qdd: [0.0; N] };
    let mut offset = [0.0; N];
    for j in 0..N {
        let [lo, hi] = pos[j];
        for (what, value) in [("velocity limit", vel[j]), ("acceleration limit", options.acceleration_limits[j])] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(IdimError::Excitation {
                    joint: j + 1,
                    message: format!("the {what} {value} is not positive"),
                });
            }
        }
        if !(hi > lo && lo.is_finite() && hi.is_finite()) {
            return Err(IdimError::Excitation {
                joint: j + 1,
                message: format!("the position range [{lo}, {hi}] is empty"),
            });
        }
        offset[j] = 0.5 * (lo + hi);
        limits.half_range[j] = keep * 0.5 * (hi - lo);
        limits.qd[j] = keep * vel[j];
        limits.qdd[j] = keep * options.acceleration_limits[j];
    }
    let layout = Layout::new(model, &options.friction);
    let grid = (40 * options.harmonics).max(200);
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let lh = options.harmonics;
    let mut current = FourierTrajectory {
        frequency: options.frequency,
        periods: options.periods,
        offset,
        a: (0..lh).map(|_| std::array::from_fn(|j| vel[j] * (2.0 * rng.random::<f64>() - 1.0))).collect(),
        b: (0..lh).map(|_| std::array::from_fn(|j| vel[j] * (2.0 * rng.random::<f64>() - 1.0))).collect(),
    };
    current.rest_at_the_ends();
    current.keep_within(&limits, grid);
    let cost = |t: &FourierTrajectory<N>| {
        let c = regressor_condition(model, &layout, t, options.points);
        if c.is_finite() { c.log10() } else { f64::MAX }
    };
    let mut best = cost(&current);
    let initial = best;
    let mut evaluations = 1;
    let start_sigma = 0.2;
    let mut sigma = start_sigma;
    for _ in 0..options.iterations {
        let mut trial = current.clone();
        for (a, b) in trial.a.iter_mut().zip(trial.b.iter_mut()) {
            for ((a, b), v) in a.iter_mut().zip(b.iter_mut()).zip(&vel) {
                *a += sigma * v * gaussian(&mut rng);
                *b += sigma * v * gaussian(&mut rng);
            }
        }
        trial.rest_at_the_ends();
        trial.keep_within(&limits, grid);
        let c = cost(&trial);
        evaluations += 1;
        if c < best {
            best = c;
            current = trial;
            sigma = (sigma * 1.5).min(1.0);
        } else {
            sigma *= 1.5f64.powf(-0.25);
            if sigma < 1e-4 {
                sigma = start_sigma;
            }
        }
    }
    if best == f64::MAX {
        return Err(rank_error(model, &layout, &current, options.points));
    }
    let power = |c: f64| if c == f64::MAX { f64::INFINITY } else { 10f64.powf(c) };
    Ok(Excitation {
        trajectory: current,
        condition_number: power(best),
        initial_condition_number: power(initial),
        evaluations,
    })
}

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}
