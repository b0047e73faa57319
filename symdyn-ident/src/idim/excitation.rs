//! Excitation trajectories: a finite Fourier series per joint ([`FourierTrajectory`], whose formula, extremes and
//! rest conditions `symdyn_control::motion` documents), its coefficients optimized for the condition number of the
//! stacked base regressor within position, velocity and acceleration limits.
//!
//! The series is `q_j(t) = q0_j + Σ_{l=1..L} [ a_jl/(ω l) sin(ω l t) − b_jl/(ω l) cos(ω l t) ]`, `ω = 2π f`, so
//! `q̇_j = Σ a_jl cos(ω l t) + b_jl sin(ω l t)`. The coefficients are kept on the subspace `Σ_l a_jl = 0`,
//! `Σ_l l b_jl = 0`, where `q̇(0) = q̈(0) = 0` ([`FourierTrajectory::with_rest_at_the_ends`]): the motion starts and
//! ends (after whole periods) at rest, so a simulator or a robot can run it from standstill and hold the end.
//!
//! **Limits.** `q0` is the middle of the position range. After every change the coefficients of each joint are
//! scaled down (never up; [`FourierTrajectory::shrunk_to_limits`]) until, on a grid of at least 40 points per
//! period of the highest harmonic, the position stays within `(1 − margin)` of the half-range around `q0`, and
//! `|q̇|`, `|q̈|` within `(1 − margin)` of their limits. Scaling keeps the rest conditions, and the extremes scale
//! with it.
//!
//! **Optimizer.** The cost is `log10` of the condition number of the stacked regressor (base regressor and
//! friction columns, every column scaled to unit norm) on `points` samples of one period, computed from the
//! eigenvalues of the scaled Gram matrix (a design criterion only: the estimation itself never forms normal
//! equations). A seeded (1+1) evolution strategy minimizes it: every coefficient is perturbed by a Gaussian step
//! `σ × the joint's velocity limit`, the candidate made feasible, and kept if it lowers the cost; `σ` grows by 1.5
//! on success and shrinks by `1.5^(−1/4)` on failure (the one-fifth rule), and is reset to its start when it falls
//! below `10⁻⁴`. Start: uniform random coefficients from the seed.
//!
//! The designed series writes itself as the identification's CSV input with
//! `symdyn_control::motion::write_motion_csv`.

use nalgebra::{DMatrix, SymmetricEigen};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
pub use symdyn_control::motion::FourierTrajectory;
use symdyn_control::motion::{FourierJoint, JointLimits, TrajectoryError};
use symdyn_control::noise::standard_normal;
use symdyn_model::RobotModel;

use super::IdimError;
use super::regressor::{FrictionTerms, Layout};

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
    }
    let limits = JointLimits { position: pos, velocity: vel, acceleration: options.acceleration_limits };
    let layout = Layout::new(model, &options.friction);
    let grid = (40 * options.harmonics).max(200);
    let periods = options.periods as f64;
    // The limits are checked above and the offsets lie inside them: a failure here is not the caller's.
    let unexpected = |e: TrajectoryError| IdimError::InvalidOption { option: "excitation", message: e.to_string() };
    let feasible = |joints: [FourierJoint; N]| {
        FourierTrajectory::from_coefficients(options.frequency, joints, periods)
            .and_then(|t| t.with_rest_at_the_ends().shrunk_to_limits(&limits, keep, grid))
            .map_err(unexpected)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let lh = options.harmonics;
    // Drawn harmonic by harmonic, joint by joint: all sine coefficients, then all cosine ones.
    let mut draw = || -> Vec<[f64; N]> {
        (0..lh).map(|_| std::array::from_fn(|j| vel[j] * (2.0 * rng.random::<f64>() - 1.0))).collect()
    };
    let (a, b) = (draw(), draw());
    let joints = std::array::from_fn(|j| FourierJoint {
        offset: offset[j],
        sine: a.iter().map(|a| a[j]).collect(),
        cosine: b.iter().map(|b| b[j]).collect(),
    });
    let mut current = feasible(joints)?;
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
        let mut joints = current.joints().clone();
        for l in 0..lh {
            for (joint, v) in joints.iter_mut().zip(&vel) {
                if let (Some(a), Some(b)) = (joint.sine.get_mut(l), joint.cosine.get_mut(l)) {
                    *a += sigma * v * standard_normal(&mut rng);
                    *b += sigma * v * standard_normal(&mut rng);
                }
            }
        }
        let trial = feasible(joints)?;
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
