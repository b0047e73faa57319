//! Numeric base parameters (Gautier; Sheu–Walker): random states, stacked regressor, greedy rank-revealing selection.
//!
//! # Method
//!
//! The model is `τ = Y(q, q̇, q̇_r, q̈_r) π` with `P` standard parameters `π`. Some columns of `Y` are zero for every
//! state (the parameter never acts) and some are linear combinations of others (the parameters only act in groups).
//! The base parameters are `β = K π`, `B = rank Y` of them, with `Y_b β = Y π` for every state, where `Y_b` is a
//! subset of `B` columns of `Y`.
//!
//! [`numeric_base_parameters`] finds them numerically:
//! 1. **Sampling.** The regressor is evaluated at `N` seeded random states ([`BaseOptions`]): positions uniform
//!    within each joint's position limits, `q̇` and an *independent* `q̇_r` uniform in `±` the velocity limit, `q̈_r`
//!    uniform in `±` the acceleration limit (the velocity limit's number, per second, when the description has none).
//!    An independent `q̇_r` excites the Coriolis columns more than `q̇_r = q̇`; the span of the columns is the same
//!    identity either way, since `Y` is linear in `q̇_r`. The `N` blocks of `n` rows are stacked into `W`
//!    (`N n × P`).
//! 2. **Column scaling.** Each column is divided by its Euclidean norm, so that the parameters' units (kg, kg m,
//!    kg m², N m s) do not decide the rank. A column whose norm is at most `τ` times the largest column norm (in
//!    practice: exactly zero, the symbolic column being absent) belongs to a parameter that never acts: it is
//!    [`NumericBase::unidentifiable`].
//! 3. **Greedy selection in priority order.** The columns are visited in the [`priority_order`]: links `1..n`
//!    ascending; within a link `XX XY XZ YZ ZZ MX MY YY MZ M`; then the drive terms of every joint in layout order
//!    (`IA FV FC FO`, joint by joint). Each visited column is orthogonalized against the columns kept so far (classical
//!    Gram–Schmidt applied twice, "twice is enough", which keeps the basis orthonormal to working precision) and kept
//!    when its relative residual `‖r‖ / ‖w‖` exceeds the tolerance `τ`; otherwise it is *dependent*.
//!
//!    The order is what makes the result read like the classical grouping of Khalil and Bennis (and Kawasaki and
//!    Kanzaki): for a revolute joint `j` those rules eliminate `YY_j` (into `XX_j`, `ZZ_j` and the links before),
//!    `MZ_j` and `M_j` (into the links before); visiting a link's `YY`, `MZ`, `M` last and the links from the base
//!    outwards means exactly those columns are the ones found dependent, and the parameters of the earlier links
//!    absorb them. The drive terms come last, so that the armature of joint 1, which acts exactly like the link-1
//!    inertia about axis 1, folds into that inertia like the paper's `P1 = … + θ_r1 ν1²`. Plain column-norm pivoting
//!    would give the same count and span but an arbitrary-looking choice of columns.
//! 4. **Check by SVD.** The singular values `σ_1 ≥ … ≥ σ_P` of the column-scaled `W` (zero columns included) give a
//!    second rank, the number of `σ_i > τ σ_1`. If it differs from the number of kept columns, the sample does not
//!    separate dependent from independent columns clearly and [`BaseError::InconsistentRank`] says so; a silently
//!    wrong base would be worse. The gap `σ_B / σ_{B+1}` ([`NumericBase::gap`]) tells how clear the decision was.
//! 5. **The map `K`.** With `W_B` the kept and `W_D` the dependent columns (scaled), `W_B K̃ = W_D` is solved by least
//!    squares through a Householder QR of `W_B` (never the normal equations, which square the condition number).
//!    Unscaled, `K_D[b, d] = K̃[b, d] · s_d / s_b` with `s` the column norms, `K[:, independent] = I`, and the
//!    unidentifiable columns of `K` are zero. Then `Y π = Y_B π_B + Y_D π_D = Y_B (π_B + K_D π_D) = Y_b β`.
//!    Entries with `|K̃| < 1e-10` — that is, `|K[b, d]| < 1e-10 · s_d / s_b` in the unscaled map — are set to exactly
//!    zero: they are the rounding noise of the least-squares solution, not couplings (a true coupling of that size
//!    would change the torque by a part in 10¹⁰ of the dependent column's size). The relative residual
//!    `‖W_B K̃ − W_D‖_F / ‖W_D‖_F` of the scaled system (after snapping) is reported; for exact dependencies it is
//!    below `1e-15` for the built-in robots, and above `1e-8` the reduction fails with [`BaseError::ResidualTooLarge`].
//!
//! # The tolerance
//!
//! `τ = max(N n, P) · ε · 1e3` (`ε` = `f64::EPSILON`); about `1e-10` for the 6-DOF PUMA with drives (420 rows).
//! Why this scale: a dependent column is dependent exactly, so its computed residual is only rounding. That has two
//! sources. Each regressor entry is a sum of up to a few hundred terms and carries a relative error of a small
//! multiple of `ε` times the cancellation in the sum; and orthogonalizing against `B ≤ P` columns of length `N n`
//! adds an error of order `max(N n, P) · ε`. The factor `1e3` is the margin for the cancellation in the entries. The
//! built-in robots show the scale is right with a wide margin on both sides: over all of them, with and without
//! drive terms, the dependent columns' residuals stay below `2e-15`, the smallest residual of a kept column is above
//! `0.3`, and the gap `σ_B / σ_{B+1}` is above `1e14`. A description whose true near-dependencies sit inside that
//! window (a length of `1e-9 m`, say) is ill-posed for identification anyway; [`BaseOptions::tolerance`] overrides
//! `τ`.
//!
//! # Example
//!
//! ```
//! use symdyn::dynamics::SymbolicModel;
//! use symdyn::params::base_params::{BaseOptions, numeric_base_parameters};
//! use symdyn::robot::Robot;
//!
//! let (robot, _) = Robot::load("scara", None, None)?;
//! let model = SymbolicModel::derive(&robot)?;
//! let base = numeric_base_parameters(&model, &robot, &BaseOptions::default())?;
//! // 15, not the paper's 17: its P2 = a2·MY4 and P6 = a1·MY4 (likewise P3, P7 with MX4) are one parameter each.
//! assert_eq!(base.base_count(), 15);
//! let names = base.base_names(&model.layout);
//! assert_eq!(names[0], "ZZR1");
//! assert_eq!(base.combination_string(0, &model.layout), "ZZR1 = ZZ1 + 0.8 MX1 + 0.16 M1 + 0.16 M2 + IA1");
//! let beta = base.base_values(&model.parameters);
//! assert_eq!(beta.len(), 15);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use nalgebra::DMatrix;

use super::base_regressor::BaseColumns;
use crate::dynamics::StandardModel;
use crate::robot::sampling::{random_state, seeded};
use crate::robot::{ParameterKind, ParameterLayout, Robot};

pub use super::error::BaseError;

/// How many rows per standard parameter the default sample has: `N n ≥ 5 P`.
pub const ROWS_PER_PARAMETER: usize = 5;

/// The default seed of the random states.
pub const DEFAULT_SEED: u64 = 0x5EED;

/// Entries of the scaled map `K̃` below this magnitude are rounding noise and set to zero (see the module docs).
pub const SNAP_TOLERANCE: f64 = 1e-10;

/// Above this relative least-squares residual the reduction fails ([`BaseError::ResidualTooLarge`]).
pub const RESIDUAL_LIMIT: f64 = 1e-8;

/// Options of [`numeric_base_parameters`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseOptions {
    /// Number of random states; `None`: the smallest `N` with `N n ≥ 5 P` ([`ROWS_PER_PARAMETER`]).
    pub samples: Option<usize>,
    /// Seed of the random states (the same seed gives the same states and the same result).
    pub seed: u64,
    /// The relative residual tolerance `τ`; `None`: `max(N n, P) · ε · 1e3` (see the module docs).
    pub tolerance: Option<f64>,
}

impl Default for BaseOptions {
    fn default() -> Self {
        BaseOptions { samples: None, seed: DEFAULT_SEED, tolerance: None }
    }
}

/// The result of the numeric reduction: which standard parameters form the base, and `β = K π`.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericBase {
    /// Standard parameter indices of the kept columns, in priority order; base parameter `b` is column
    /// `independent[b]` of `Y` plus the dependent columns it absorbs.
    pub independent: Vec<usize>,
    /// Standard parameters whose columns are combinations of the kept ones (ascending index).
    pub dependent: Vec<usize>,
    /// Standard parameters whose columns are zero: they never act on the joint torques (ascending index).
    pub unidentifiable: Vec<usize>,
    /// The map `β = K π`, `B × P`: `K[:, independent] = I`, zero columns for the unidentifiable parameters.
    pub k: DMatrix<f64>,
    /// Singular values of the column-scaled stacked regressor, descending (`P` of them).
    pub singular_values: Vec<f64>,
    /// The relative residual tolerance `τ` that was used.
    pub tolerance: f64,
    /// Number of random states.
    pub samples: usize,
    /// Relative residual `‖W_B K̃ − W_D‖_F / ‖W_D‖_F` of the scaled least-squares problem (0 without dependent
    /// columns).
    pub residual: f64,
    /// For every standard parameter, the relative residual `‖r‖ / ‖w‖` of its scaled column when the greedy pass
    /// visited it (0 for the unidentifiable ones): above [`NumericBase::tolerance`] for the kept columns, below for
    /// the dependent ones.
    pub column_residuals: Vec<f64>,
}

/// The order in which the greedy pass visits the standard parameters (see the module docs): links ascending, within
/// a link `XX XY XZ YZ ZZ MX MY YY MZ M`, then the drive terms in layout order.
pub fn priority_order(layout: &ParameterLayout) -> Vec<usize> {
    // Rank of each inertial parameter (layout order XX XY XZ YY YZ ZZ MX MY MZ M) within its link.
    const RANK: [usize; 10] = [0, 1, 2, 7, 3, 4, 5, 6, 8, 9];
    let mut inertial: Vec<(usize, usize, usize)> = Vec::new();
    let mut drives: Vec<usize> = Vec::new();
    for (k, p) in layout.parameters.iter().enumerate() {
        match p.kind {
            ParameterKind::Inertial { link, which } => inertial.push((link, RANK[which], k)),
            _ => drives.push(k),
        }
    }
    inertial.sort_unstable();
    inertial.into_iter().map(|(_, _, k)| k).chain(drives).collect()
}

/// Computes the base parameters of `model` numerically (see the module docs for the method and the tolerance).
///
/// `robot` is the description the model was derived from; its joint limits bound the random states.
pub fn numeric_base_parameters(
    model: &impl StandardModel,
    robot: &Robot,
    options: &BaseOptions,
) -> Result<NumericBase, BaseError> {
    let n = model.dof();
    if n == 0 || robot.dof() == 0 {
        return Err(BaseError::NoJoints { robot: robot.name.clone() });
    }
    if n != robot.dof() {
        return Err(BaseError::RobotMismatch {
            model: model.name().to_string(),
            model_dof: n,
            robot: robot.name.clone(),
            robot_dof: robot.dof(),
        });
    }
    let p = model.layout().len();
    let samples = options.samples.unwrap_or_else(|| (ROWS_PER_PARAMETER * p).div_ceil(n));
    let rows = samples * n;
    if rows < p {
        return Err(BaseError::TooFewSamples { samples, rows, parameters: p });
    }
    let tolerance = options.tolerance.unwrap_or(rows.max(p) as f64 * f64::EPSILON * 1e3);
    if !(0.0 < tolerance && tolerance < 1.0) {
        return Err(BaseError::InvalidTolerance { tolerance });
    }

    // 1. The stacked regressor, column-major (one contiguous column per parameter).
    let mut rng = seeded(options.seed);
    let states: Vec<[Vec<f64>; 4]> = (0..samples).map(|_| random_state(robot, &mut rng)).collect();
    let mut w = model.stacked_regressor(&states, None)?;
    if let Some(((r, k), &x)) =
        w.iter().enumerate().map(|(e, x)| ((e % rows, e / rows), x)).find(|(_, x)| !x.is_finite())
    {
        return Err(BaseError::NonFinite {
            sample: r / n,
            joint: r % n + 1,
            parameter: model.layout().parameters[k].name.clone(),
            value: x,
        });
    }

    // 2. Column scaling; (numerically) zero columns never act.
    let norms: Vec<f64> = (0..p).map(|k| w.column(k).norm()).collect();
    let largest = norms.iter().cloned().fold(0.0, f64::max);
    let mut unidentifiable = Vec::new();
    for k in 0..p {
        if norms[k] <= tolerance * largest {
            unidentifiable.push(k);
            w.column_mut(k).fill(0.0);
        } else {
            w.column_mut(k).scale_mut(1.0 / norms[k]);
        }
    }

    // 3. Greedy selection in priority order, classical Gram–Schmidt twice.
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut independent = Vec::new();
    let mut dependent = Vec::new();
    let mut column_residuals = vec![0.0; p];
    let mut r = vec![0.0; rows];
    for k in priority_order(model.layout()) {
        if unidentifiable.binary_search(&k).is_ok() {
            continue;
        }
        r.copy_from_slice(w.column(k).as_slice());
        for _ in 0..2 {
            let coefficients: Vec<f64> = basis.iter().map(|b| dot(b, &r)).collect();
            for (b, c) in basis.iter().zip(&coefficients) {
                for (ri, bi) in r.iter_mut().zip(b) {
                    *ri -= c * bi;
                }
            }
        }
        let residual = dot(&r, &r).sqrt();
        column_residuals[k] = residual;
        if residual > tolerance {
            basis.push(r.iter().map(|x| x / residual).collect());
            independent.push(k);
        } else {
            dependent.push(k);
        }
    }
    dependent.sort_unstable();

    // 4. The rank by SVD of the same scaled matrix.
    let svd = w
        .clone()
        .try_svd(false, false, f64::EPSILON, 100 * p.max(10))
        .ok_or(BaseError::SvdFailed { rows, columns: p })?;
    let singular_values: Vec<f64> = svd.singular_values.iter().copied().collect();
    let sigma1 = singular_values.first().copied().unwrap_or(0.0);
    let svd_rank = singular_values.iter().filter(|&&s| s > tolerance * sigma1).count();
    let greedy = independent.len();
    if svd_rank != greedy {
        let lo = greedy.min(svd_rank).saturating_sub(2);
        let hi = (greedy.max(svd_rank) + 2).min(singular_values.len());
        let scale = if sigma1 > 0.0 { sigma1 } else { 1.0 };
        return Err(BaseError::InconsistentRank {
            greedy,
            svd: svd_rank,
            tolerance,
            around: singular_values[lo..hi].iter().map(|s| s / scale).collect(),
        });
    }

    // 5. K: least squares W_B K̃ = W_D by Householder QR of W_B.
    let bcount = independent.len();
    let mut k = DMatrix::<f64>::zeros(bcount, p);
    for (b, &col) in independent.iter().enumerate() {
        k[(b, col)] = 1.0;
    }
    let mut residual = 0.0;
    // The first identifiable column visited has residual 1 > τ, so `bcount > 0` whenever a column is dependent.
    if !dependent.is_empty() {
        let wb = w.select_columns(independent.iter());
        let wd = w.select_columns(dependent.iter());
        let qr = wb.clone().qr();
        let mut rhs = wd.clone();
        qr.q_tr_mul(&mut rhs);
        let rb = qr.r();
        let mut kt = rhs.rows(0, bcount).into_owned();
        if !rb.solve_upper_triangular_mut(&mut kt) {
            // Cannot happen after the rank check (every kept column has a residual above τ); reported, not panicked.
            return Err(BaseError::InconsistentRank { greedy, svd: svd_rank, tolerance, around: Vec::new() });
        }
        kt.iter_mut().filter(|x| x.abs() < SNAP_TOLERANCE).for_each(|x| *x = 0.0);
        let misfit = &wb * &kt - &wd;
        residual = misfit.norm() / wd.norm();
        // NaN fails too.
        if residual.is_nan() || residual > RESIDUAL_LIMIT {
            return Err(BaseError::ResidualTooLarge { residual, limit: RESIDUAL_LIMIT });
        }
        for (di, &d) in dependent.iter().enumerate() {
            for (b, &col) in independent.iter().enumerate() {
                let x = kt[(b, di)];
                if x != 0.0 {
                    k[(b, d)] = x * norms[d] / norms[col];
                }
            }
        }
    }

    Ok(NumericBase {
        independent,
        dependent,
        unidentifiable,
        k,
        singular_values,
        tolerance,
        samples,
        residual,
        column_residuals,
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl NumericBase {
    /// Number of base parameters `B`.
    pub fn base_count(&self) -> usize {
        self.independent.len()
    }

    /// Number of standard parameters `P`.
    pub fn standard_count(&self) -> usize {
        self.k.ncols()
    }

    /// The gap `σ_B / σ_{B+1}` of the scaled singular values at the rank (infinite when `σ_{B+1} = 0` or `B = P`):
    /// how clearly the sample separates the base from the rest.
    pub fn gap(&self) -> f64 {
        let b = self.base_count();
        match (b.checked_sub(1).and_then(|i| self.singular_values.get(i)), self.singular_values.get(b)) {
            (Some(&hi), Some(&lo)) if lo > 0.0 => hi / lo,
            (None, _) => 0.0,
            _ => f64::INFINITY,
        }
    }

    /// `β = K π` for standard parameter values `standard` (layout order; missing entries count as zero, extra ones
    /// are ignored).
    pub fn base_values(&self, standard: &[f64]) -> Vec<f64> {
        (0..self.k.nrows())
            .map(|b| self.combination(b).iter().map(|&(j, c)| c * standard.get(j).copied().unwrap_or(0.0)).sum())
            .collect()
    }

    /// The standard parameters that base parameter `b` groups, with their coefficients (the nonzero entries of row
    /// `b` of `K`, ascending index); its own column `independent[b]` has coefficient 1. Empty when `b ≥ B`.
    pub fn combination(&self, b: usize) -> Vec<(usize, f64)> {
        if b >= self.k.nrows() {
            return Vec::new();
        }
        (0..self.k.ncols()).filter_map(|j| Some((j, self.k[(b, j)])).filter(|(_, c)| *c != 0.0)).collect()
    }

    /// Names of the base parameters: the name of the kept standard parameter, with Khalil's `R` ("regrouped")
    /// inserted before the joint number when it absorbs other parameters (`ZZ1` → `ZZR1`).
    pub fn base_names(&self, layout: &ParameterLayout) -> Vec<String> {
        self.independent
            .iter()
            .enumerate()
            .map(|(b, &k)| {
                let name = layout.parameters.get(k).map(|p| p.name.clone()).unwrap_or_else(|| format!("p{k}"));
                if self.combination(b).len() > 1 { regrouped_name(&name) } else { name }
            })
            .collect()
    }

    /// Names of the standard parameters that never act.
    pub fn unidentifiable_names(&self, layout: &ParameterLayout) -> Vec<String> {
        self.unidentifiable.iter().filter_map(|&k| layout.parameters.get(k).map(|p| p.name.clone())).collect()
    }

    /// Base parameter `b` as text, e.g. `ZZR1 = ZZ1 + IA1 + 0.09 M2`, coefficients to 6 significant digits.
    pub fn combination_string(&self, b: usize, layout: &ParameterLayout) -> String {
        let name = |k: usize| layout.parameters.get(k).map(|p| p.name.clone()).unwrap_or_else(|| format!("p{k}"));
        let mut out = format!("{} =", self.base_names(layout).get(b).cloned().unwrap_or_default());
        for (i, (k, c)) in self.combination(b).into_iter().enumerate() {
            let sign = if c < 0.0 { "-" } else { "+" };
            let mag = c.abs();
            let text = format_coefficient(mag);
            let coefficient = if text == "1" { String::new() } else { format!("{text} ") };
            if i == 0 {
                let lead = if c < 0.0 { "-" } else { "" };
                out.push_str(&format!(" {lead}{coefficient}{}", name(k)));
            } else {
                out.push_str(&format!(" {sign} {coefficient}{}", name(k)));
            }
        }
        out
    }
}

fn regrouped_name(name: &str) -> String {
    let digits = name.chars().rev().take_while(|c| c.is_ascii_digit()).count();
    let (head, tail) = name.split_at(name.len() - digits);
    format!("{head}R{tail}")
}

/// Seven significant digits, plain notation between 1e-3 and 1e6.
fn format_coefficient(x: f64) -> String {
    let s = format!("{x:.6e}");
    match s.parse::<f64>() {
        Ok(v) if (1e-3..1e6).contains(&v) => format!("{v}"),
        _ => s,
    }
}

impl BaseColumns for NumericBase {
    fn standard_count(&self) -> usize {
        self.k.ncols()
    }

    /// Base column `b` is the column of the kept standard parameter `independent[b]` (the dependent columns are
    /// combinations of the kept ones, so `Y π = Y[:, independent] β`).
    fn base_columns(&self, _symbols: &[f64]) -> Vec<Vec<(usize, f64)>> {
        self.independent.iter().map(|&k| vec![(k, 1.0)]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::SymbolicModel;

    fn layout_of(name: &str) -> ParameterLayout {
        let (robot, _) = Robot::load(name, None, None).expect("built-in robot");
        robot.parameter_layout()
    }

    #[test]
    fn priority_order_puts_yy_mz_m_last_and_drives_after_links() {
        let layout = layout_of("scara");
        let order = priority_order(&layout);
        let names: Vec<&str> = order.iter().map(|&k| layout.parameters[k].name.as_str()).collect();
        assert_eq!(&names[..10], ["XX1", "XY1", "XZ1", "YZ1", "ZZ1", "MX1", "MY1", "YY1", "MZ1", "M1"]);
        assert_eq!(&names[10..13], ["XX2", "XY2", "XZ2"]);
        assert_eq!(&names[40..], ["IA1", "FV1", "IA2", "FV2", "IA3", "FV3", "IA4", "FV4"]);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..layout.len()).collect::<Vec<_>>(), "a permutation");
    }

    #[test]
    fn regrouped_names_insert_r_before_the_number() {
        assert_eq!(regrouped_name("ZZ1"), "ZZR1");
        assert_eq!(regrouped_name("M12"), "MR12");
        assert_eq!(regrouped_name("IA3"), "IAR3");
    }

    #[test]
    fn random_states_respect_the_limits_and_the_seed() {
        let (robot, _) = Robot::load("scara", None, None).expect("built-in robot");
        let mut a = seeded(7);
        let mut b = seeded(7);
        for _ in 0..200 {
            let s = random_state(&robot, &mut a);
            assert_eq!(s, random_state(&robot, &mut b));
            for (i, j) in robot.joints.iter().enumerate() {
                assert!(s[0][i] >= j.limits.position.0 && s[0][i] <= j.limits.position.1, "q{} = {}", i + 1, s[0][i]);
                assert!(s[1][i].abs() <= j.limits.velocity && s[2][i].abs() <= j.limits.velocity);
            }
        }
    }

    #[test]
    fn scara_reduces_to_fifteen() {
        let (robot, _) = Robot::load("scara", None, None).expect("built-in robot");
        let model = SymbolicModel::derive(&robot).expect("derives");
        let base = numeric_base_parameters(&model, &robot, &BaseOptions::default()).expect("reduces");
        assert_eq!(base.base_count(), 15, "{:?}", base.base_names(&model.layout));
        assert!(base.residual < 1e-12, "residual {}", base.residual);
        assert!(base.gap() > 1e6, "gap {}", base.gap());
        // Unidentifiable + dependent + independent partition the parameters.
        let mut all: Vec<usize> =
            base.independent.iter().chain(&base.dependent).chain(&base.unidentifiable).copied().collect();
        all.sort_unstable();
        assert_eq!(all, (0..model.layout.len()).collect::<Vec<_>>());
    }

    #[test]
    fn no_joints_is_an_error() {
        let (robot, _) = Robot::load("scara", None, None).expect("built-in robot");
        let model = SymbolicModel::derive(&robot).expect("derives");
        let empty = Robot { joints: Vec::new(), ..robot.clone() };
        let err = numeric_base_parameters(&model, &empty, &BaseOptions::default()).unwrap_err();
        assert!(matches!(err, BaseError::NoJoints { .. }), "{err}");
        let err = numeric_base_parameters(&model, &robot, &BaseOptions { samples: Some(3), ..Default::default() })
            .unwrap_err();
        assert!(matches!(err, BaseError::TooFewSamples { samples: 3, rows: 12, parameters: 48 }), "{err}");
        let err = numeric_base_parameters(&model, &robot, &BaseOptions { tolerance: Some(-1.0), ..Default::default() })
            .unwrap_err();
        assert!(matches!(err, BaseError::InvalidTolerance { .. }), "{err}");
    }
}
