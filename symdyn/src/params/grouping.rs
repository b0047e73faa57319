//! Base parameters in closed form by symbolic grouping (Kawasaki–Kanzaki, Khalil–Bennis), finished and checked
//! numerically.
//!
//! # Method
//! 1. **Joint frames.** For every joint `j` a frame `J_j` with its origin on the joint axis and its z axis along it,
//!    fixed in link `j`: for modified DH the link frame itself; for standard DH `J_j = F_{j−1} · Rz(q_j)` (the
//!    previous DH frame turned by the joint, i.e. the proximal frame of link `j`); for a general (URDF) frame the
//!    link frame rotated so that z is the joint axis. Link `j`'s 10 standard parameters are carried into `J_j`
//!    exactly, by the symbolic change of frame (translations keep their length symbols).
//! 2. **Backward transfer** from the last link to the second. For a revolute joint, the part of link `j` that is
//!    invariant under rotation about its axis — the mass `M`, the first moment along the axis `MZ` and the inertia
//!    `diag(YY, YY, 0)` — moves with link `j−1` as if rigidly attached to it; it is carried into `J_{j−1}` and
//!    removed from link `j`, leaving `XXR = XX − YY`. For a prismatic joint the rotational inertia (`XX…ZZ`) moves
//!    the same way, by the constant rotation between the frames. These are the classical grouping rules of
//!    Khalil–Bennis in modified-DH frames; working in the joint frames makes them hold for every convention.
//! 3. **Numeric finish.** The remaining candidates (the grouped parameters of every link in its joint frame, then
//!    the drive terms) are tested on the regressor sampled at random states, in a fixed priority order. A candidate
//!    whose column is zero does not act (the first links, a vertical first axis, …); a candidate whose column depends
//!    on those kept is added to them with the coefficients found. The special cases of the rules (parallel axes,
//!    the first joints, zero-length links, armature of the first joint) thus come out of the data instead of a
//!    table of cases. Coefficients that are simple fractions (denominator ≤ 12 within 1e-9) are taken as exact;
//!    others are kept as numbers and the parameter is marked [`BaseParameter::exact`] = false.
//!
//! The result is checked before it is returned: the base regressor times the base parameters reproduces the full
//! regressor times the standard parameters at fresh random states, or the grouping is an error.

use nalgebra::{DMatrix, DVector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::base_regressor::{BaseColumns, combine_columns, evaluate_columns};
use crate::dynamics::{StandardModel, SymbolicModel};
use crate::expr::{Env, LinExpr, Poly, Var, VarKind};
use crate::kinematics::joint_frames::{Change, SymbolLookup, change_parameters, joint_frames};
use crate::robot::sampling::{random_state, seeded};
use crate::robot::{INERTIAL_NAMES, JointKind, ParameterKind, Robot};

/// Where the regressor column of a base parameter comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum BaseColumnSource {
    /// Standard parameter `which` (Khalil's order) of link `link`, expressed in that link's joint frame.
    JointFrame {
        /// 0-based link.
        link: usize,
        /// Index in `XX XY XZ YY YZ ZZ MX MY MZ M`.
        which: usize,
    },
    /// A drive parameter: standard parameter `index`.
    Drive {
        /// Index in the standard parameter vector.
        index: usize,
    },
}

/// One base parameter: a name, its closed form over the standard parameters and geometric symbols, its value.
#[derive(Debug, Clone)]
pub struct BaseParameter {
    /// Khalil-style name: `XXR2` for a grouped parameter, `FV1` for one that is a standard parameter itself.
    pub name: String,
    /// The closed form: a polynomial in `Var::param(k)` (standard parameters) and `Var::symbol(k)` (lengths),
    /// linear in the parameters.
    pub expression: Poly,
    /// Its value for the description's parameters and geometry.
    pub value: f64,
    /// False when the numeric finish added a coefficient that is not a simple fraction (it holds for the
    /// description's geometry, not for every value of the length symbols).
    pub exact: bool,
    /// Where its regressor column comes from.
    pub source: BaseColumnSource,
}

/// A candidate that was found not to act on any joint torque.
#[derive(Debug, Clone)]
pub struct NotActing {
    /// Its name.
    pub name: String,
    /// The grouped expression that has no effect.
    pub expression: Poly,
}

/// The closed-form base parameters of a model.
#[derive(Debug, Clone)]
pub struct Grouping {
    /// The base parameters in order (links outward, then drives).
    pub parameters: Vec<BaseParameter>,
    /// Grouped combinations that never act.
    pub not_acting: Vec<NotActing>,
    /// The base regressor's columns as combinations of the standard ones: column `b` of `Y_b` is
    /// `Σ c · Y[:, k]` over the pairs `(k, c)` of `columns[b]`, `c` a polynomial in the length symbols (a joint-frame
    /// parameter's column is a combination of its link's link-frame columns).
    pub columns: Vec<Vec<(usize, Poly)>>,
    /// Standard parameters that were grouped into others (none of their own base parameter).
    pub eliminated: Vec<usize>,
    /// Relative residual of the final check `Y_b β = Y π` on fresh states.
    pub check_residual: f64,
    /// The number of standard parameters of the model (the columns of `Y`).
    pub standard_count: usize,
}

/// Errors of the grouping.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GroupingError {
    /// The model has no joints.
    #[error("the robot has no joints")]
    NoJoints,
    /// The regressor gave a value that is not finite.
    #[error("the regressor is not finite at a sampled state (column `{column}`)")]
    NotFinite {
        /// The candidate column.
        column: String,
    },
    /// The model could not be evaluated at a sampled state.
    #[error("the model cannot be evaluated at a sampled state: {0}")]
    Model(#[from] crate::dynamics::ModelError),
    /// The closed forms fail the final check.
    #[error("the grouped parameters do not reproduce the model: relative residual {residual:e} of Y_b β − Y π")]
    CheckFailed {
        /// The residual found.
        residual: f64,
    },
}

/// Options of the grouping's numeric finish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupingOptions {
    /// Number of random states (default: enough for 5 rows per candidate).
    pub samples: Option<usize>,
    /// Seed of the random states.
    pub seed: u64,
    /// Relative residual below which a column counts as dependent on those kept.
    pub tolerance: f64,
}

impl Default for GroupingOptions {
    fn default() -> Self {
        GroupingOptions { samples: None, seed: 0x6E0C, tolerance: 1e-9 }
    }
}

/// Candidate priority inside a link: Khalil's eliminated parameters (`YY`, `MZ`, `M`) last.
const PRIORITY: [usize; 10] = [0, 1, 2, 5, 6, 7, 3, 8, 9, 4];

fn snap(x: f64) -> Option<f64> {
    for den in 1..=12 {
        let num = (x * den as f64).round();
        let y = num / den as f64;
        if (x - y).abs() <= 1e-9 * x.abs().max(1.0) {
            return Some(y);
        }
    }
    None
}

struct Candidate {
    name_base: String,
    index: usize,
    expression: Poly,
    source: BaseColumnSource,
    /// Its regressor column as a combination of standard columns (see [`Grouping::columns`]).
    column: Vec<(usize, Poly)>,
}

/// Groups the standard parameters of `model` (of `robot`) into closed-form base parameters.
///
/// Only the per-link transfer is symbolic (in the standard parameters and length symbols, never in the joint
/// variables); the regressor is sampled through [`StandardModel::stacked_regressor`], so with a
/// [`NumericModel`](crate::dynamics::NumericModel) nothing is expanded and the cost is polynomial in the joints.
pub fn group_parameters(
    model: &impl StandardModel,
    robot: &Robot,
    options: &GroupingOptions,
) -> Result<Grouping, GroupingError> {
    let n = model.dof();
    if n == 0 {
        return Err(GroupingError::NoJoints);
    }
    let sym = SymbolLookup(&model.symbols().names);
    let frames: Vec<(Change, Change)> = (0..n).map(|j| joint_frames(robot, j, &sym)).collect();

    // 1. Link parameters in their joint frames, as expressions of the standard parameters.
    let mut grouped: Vec<[Poly; 10]> = (0..n)
        .map(|j| change_parameters(&frames[j].0, &std::array::from_fn(|l| Poly::var(Var::param(10 * j + l)))))
        .collect();

    // 2. Backward transfer into the previous joint frame.
    for j in (1..n).rev() {
        let e = grouped[j].clone();
        let z = Poly::zero;
        // J_{j−1} ← J_j(0) = T(J_{j−1} ← F_{j−1}) · T(F_{j−1} ← J_j(0))
        let to_parent = frames[j - 1].0.then_after(&frames[j].1);
        let (moved, kept, change) = match robot.joints[j].kind {
            JointKind::Revolute => (
                [e[3].clone(), z(), z(), e[3].clone(), z(), z(), z(), z(), e[8].clone(), e[9].clone()],
                [
                    e[0].sub(&e[3]),
                    e[1].clone(),
                    e[2].clone(),
                    z(),
                    e[4].clone(),
                    e[5].clone(),
                    e[6].clone(),
                    e[7].clone(),
                    z(),
                    z(),
                ],
                to_parent,
            ),
            JointKind::Prismatic => (
                [
                    e[0].clone(),
                    e[1].clone(),
                    e[2].clone(),
                    e[3].clone(),
                    e[4].clone(),
                    e[5].clone(),
                    z(),
                    z(),
                    z(),
                    z(),
                ],
                [z(), z(), z(), z(), z(), z(), e[6].clone(), e[7].clone(), e[8].clone(), e[9].clone()],
                Change::rotation(to_parent.r),
            ),
        };
        let moved = change_parameters(&change, &moved);
        grouped[j] = kept;
        for (g, m) in grouped[j - 1].iter_mut().zip(moved.iter()) {
            *g = g.add(m);
        }
    }

    // Regressor columns of the joint-frame parameters: Y_J = Y_F · T(F ← J) per link.
    let columns_of_link = |j: usize, which: usize| -> Vec<(usize, Poly)> {
        let mut e = [(); 10].map(|_| Poly::zero());
        e[which] = Poly::one();
        let back = change_parameters(&frames[j].0.inverse(), &e);
        back.into_iter().enumerate().filter(|(_, c)| !c.is_zero()).map(|(l, c)| (10 * j + l, c)).collect()
    };

    // 3. Candidates in priority order.
    let mut candidates: Vec<Candidate> = Vec::new();
    for j in 0..n {
        for &which in &PRIORITY {
            if grouped[j][which].is_zero() {
                continue;
            }
            candidates.push(Candidate {
                name_base: INERTIAL_NAMES[which].to_string(),
                index: j + 1,
                expression: grouped[j][which].clone(),
                source: BaseColumnSource::JointFrame { link: j, which },
                column: columns_of_link(j, which),
            });
        }
    }
    for (k, p) in model.layout().parameters.iter().enumerate() {
        let (base, joint) = match p.kind {
            ParameterKind::Inertial { .. } => continue,
            ParameterKind::Armature { joint } => ("IA", joint),
            ParameterKind::Viscous { joint } => ("FV", joint),
            ParameterKind::Coulomb { joint } => ("FC", joint),
            ParameterKind::Offset { joint } => ("FO", joint),
        };
        candidates.push(Candidate {
            name_base: base.to_string(),
            index: joint + 1,
            expression: Poly::var(Var::param(k)),
            source: BaseColumnSource::Drive { index: k },
            column: vec![(k, Poly::one())],
        });
    }

    // Numeric finish: sample the candidate columns, keep the independent ones in order.
    let samples = options.samples.unwrap_or_else(|| (5 * candidates.len()).div_ceil(n).max(8));
    let states = sample_states(robot, samples, options.seed);
    let all: Vec<usize> = (0..candidates.len()).collect();
    let standard = model.stacked_regressor(&states, None)?;
    let w = sample_columns(&standard, &candidates, &all, &model.symbols().values)?;
    let scale = w.column_iter().map(|c| c.norm()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut kept: Vec<usize> = Vec::new();
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut dependencies: Vec<(usize, Vec<(usize, f64)>)> = Vec::new();
    let mut not_acting = Vec::new();
    for c in 0..candidates.len() {
        let col = w.column(c).into_owned();
        let norm = col.norm();
        if norm <= options.tolerance * scale {
            not_acting.push(NotActing { name: candidates[c].name(), expression: candidates[c].expression.clone() });
            continue;
        }
        let mut r = col.clone();
        for _ in 0..2 {
            for b in &basis {
                let proj = b.dot(&r);
                r -= b * proj;
            }
        }
        if r.norm() > options.tolerance * norm {
            basis.push(&r / r.norm());
            kept.push(c);
            continue;
        }
        // Dependent: col = W_kept κ; the kept parameters absorb κ_b times this candidate.
        let kappa = least_squares(&w, &kept, &col);
        let involved: Vec<(usize, f64)> = kept
            .iter()
            .zip(kappa.iter())
            .filter(|(b, k)| k.abs() * w.column(**b).norm() > options.tolerance * norm)
            .map(|(b, k)| (*b, *k))
            .collect();
        dependencies.push((c, involved));
    }

    // The coefficients of a dependency may depend on the length symbols (2 a2 for a prismatic link on a parallel
    // axis): find them as polynomials of degree ≤ 2 in the symbols (inertia = mass · length², so no grouping
    // coefficient has a higher degree), fitted on perturbed geometries and verified on others.
    let mut exact = vec![true; candidates.len()];
    let mut expressions: Vec<Poly> = candidates.iter().map(|c| c.expression.clone()).collect();
    let mut rng = seeded(options.seed ^ 0x5B3);
    let most_involved = dependencies.iter().map(|(_, inv)| inv.len()).max().unwrap_or(0);
    let perturbed = perturbed_samples(model, &states, most_involved, &mut rng)?;
    for (c, involved) in &dependencies {
        let coefficients = symbolic_coefficients(&perturbed, &candidates, *c, involved)?;
        for ((b, k), poly) in involved.iter().zip(coefficients) {
            let coeff = match poly {
                Some(p) => p,
                None => {
                    exact[*b] = false;
                    Poly::constant(*k)
                }
            };
            expressions[*b] = expressions[*b].add(&expressions[*c].mul(&coeff));
        }
    }

    let env_values = Env::new().with(VarKind::Param, model.parameters()).with(VarKind::Symbol, &model.symbols().values);
    let parameters: Vec<BaseParameter> = kept
        .iter()
        .map(|&c| {
            let cand = &candidates[c];
            // A base parameter that is one standard parameter keeps its name; a grouped one is named after its
            // joint-frame parameter with Khalil's R.
            let name = match plain_parameter(&expressions[c]) {
                Some(k) => model.layout().parameters[k].name.clone(),
                None => format!("{}R{}", cand.name_base, cand.index),
            };
            BaseParameter {
                name,
                value: expressions[c].eval(&env_values),
                expression: expressions[c].clone(),
                exact: exact[c],
                source: cand.source.clone(),
            }
        })
        .collect();
    let columns: Vec<Vec<(usize, Poly)>> = kept.iter().map(|&c| candidates[c].column.clone()).collect();

    // Standard parameters left without a base parameter of their own.
    let mut used = vec![false; model.layout().len()];
    for p in &parameters {
        if let Ok(lin) = LinExpr::collect(&p.expression) {
            for (k, _) in lin.columns() {
                used[*k] = true;
            }
        }
    }
    let eliminated = (0..model.layout().len()).filter(|&k| !used[k]).collect();

    let mut grouping = Grouping {
        parameters,
        not_acting,
        columns,
        eliminated,
        check_residual: 0.0,
        standard_count: model.layout().len(),
    };
    grouping.check_residual = check(model, robot, &grouping, options.seed ^ 0xC4EC)?;
    Ok(grouping)
}

/// Seeded random states within the limits.
fn sample_states(robot: &Robot, count: usize, seed: u64) -> Vec<[Vec<f64>; 4]> {
    let mut rng = seeded(seed);
    (0..count).map(|_| random_state(robot, &mut rng)).collect()
}

/// The candidate columns `which` from the stacked standard regressor `standard`, with the symbol values `symbols`
/// in their combination coefficients.
fn sample_columns(
    standard: &DMatrix<f64>,
    candidates: &[Candidate],
    which: &[usize],
    symbols: &[f64],
) -> Result<DMatrix<f64>, GroupingError> {
    let w =
        combine_columns(standard, &evaluate_columns(which.iter().map(|&c| candidates[c].column.as_slice()), symbols));
    match w.column_iter().position(|col| col.iter().any(|x| !x.is_finite())) {
        Some(c) => Err(GroupingError::NotFinite { column: candidates[which[c]].name() }),
        None => Ok(w),
    }
}

/// Least-squares coefficients of `col` on the columns `kept` of `w` (Householder QR).
fn least_squares(w: &DMatrix<f64>, kept: &[usize], col: &DVector<f64>) -> DVector<f64> {
    let wk = DMatrix::from_columns(&kept.iter().map(|&b| w.column(b).into_owned()).collect::<Vec<_>>());
    let qr = wk.qr();
    let rhs = qr.q().transpose() * col;
    qr.r().solve_upper_triangular(&rhs).unwrap_or_else(|| DVector::zeros(kept.len()))
}

/// The monomials of degree ≤ 2 in `count` symbols, as exponent lists.
fn monomials_up_to_2(count: usize) -> Vec<Vec<usize>> {
    let mut out = vec![vec![]];
    for a in 0..count {
        out.push(vec![a]);
    }
    for a in 0..count {
        for b in a..count {
            out.push(vec![a, b]);
        }
    }
    out
}

/// The standard regressor at perturbed geometries, shared by every dependency's fit: `fits + checks` random symbol
/// values (each symbol scaled by 0.6–1.4, or drawn from 0.1–1 when zero), each with the regressor stacked over
/// enough of `states` to determine `involved` coefficients. The nominal geometry's coefficients are those already
/// found, so it needs no regressor of its own.
struct Perturbed {
    nominal: Vec<f64>,
    samples: Vec<(Vec<f64>, DMatrix<f64>)>,
    monomials: Vec<Vec<usize>>,
    checks: usize,
}

fn perturbed_samples(
    model: &impl StandardModel,
    states: &[[Vec<f64>; 4]],
    involved: usize,
    rng: &mut ChaCha8Rng,
) -> Result<Perturbed, GroupingError> {
    let nominal = &model.symbols().values;
    let monomials = monomials_up_to_2(nominal.len());
    let checks = 3;
    let mut samples = Vec::new();
    if !nominal.is_empty() && involved > 0 {
        let n = model.dof().max(1);
        let count = (4 * (involved + 1)).div_ceil(n).max(4).min(states.len());
        let subset = &states[..count];
        for _ in 0..monomials.len() + checks {
            let values: Vec<f64> = nominal
                .iter()
                .map(|v| if *v == 0.0 { rng.random_range(0.1..1.0) } else { v * rng.random_range(0.6..1.4) })
                .collect();
            let w = model.stacked_regressor(subset, Some(&values))?;
            samples.push((values, w));
        }
    }
    Ok(Perturbed { nominal: nominal.clone(), samples, monomials, checks })
}

/// The coefficients of dependency `c = Σ κ_b b` as polynomials in the length symbols, or `None` where no
/// polynomial of degree ≤ 2 reproduces them (then the nominal number is used).
fn symbolic_coefficients(
    perturbed: &Perturbed,
    candidates: &[Candidate],
    c: usize,
    involved: &[(usize, f64)],
) -> Result<Vec<Option<Poly>>, GroupingError> {
    if perturbed.samples.is_empty() {
        return Ok(involved.iter().map(|(_, k)| snap(*k).map(Poly::constant)).collect());
    }
    let monomials = &perturbed.monomials;
    let fits = monomials.len();
    let checks = perturbed.checks;
    let mut which: Vec<usize> = involved.iter().map(|(b, _)| *b).collect();
    which.push(c);
    let kept: Vec<usize> = (0..involved.len()).collect();
    let mut samples: Vec<(Vec<f64>, Vec<f64>)> = Vec::with_capacity(perturbed.samples.len() + 1);
    samples.push((perturbed.nominal.clone(), involved.iter().map(|(_, k)| *k).collect()));
    for (values, standard) in &perturbed.samples {
        let w = sample_columns(standard, candidates, &which, values)?;
        let kappa = least_squares(&w, &kept, &w.column(involved.len()).into_owned());
        samples.push((values.clone(), kappa.iter().copied().collect()));
    }
    let basis = |values: &[f64]| -> Vec<f64> {
        monomials.iter().map(|m| m.iter().map(|&a| values[a]).product::<f64>()).collect()
    };
    let (fit_set, check_set) = samples.split_at(samples.len().saturating_sub(checks).max(1));
    let a = DMatrix::from_fn(fit_set.len(), fits, |r, k| basis(&fit_set[r].0)[k]);
    let svd = a.try_svd(true, true, f64::EPSILON, super::SVD_SWEEPS);
    let mut out = Vec::with_capacity(involved.len());
    for (pos, _) in involved.iter().enumerate() {
        let rhs = DVector::from_iterator(fit_set.len(), fit_set.iter().map(|s| s.1[pos]));
        let Some(coef) = svd.as_ref().and_then(|svd| svd.solve(&rhs, 1e-12).ok()) else {
            out.push(None);
            continue;
        };
        let largest = coef.amax();
        let mut poly = Poly::zero();
        for (m, &x) in monomials.iter().zip(coef.iter()) {
            // Fit noise on monomials that do not occur; simple fractions are made exact.
            if x.abs() <= 1e-9 * largest {
                continue;
            }
            let x = snap(x).unwrap_or(x);
            let mut term = Poly::constant(x);
            for &sym in m {
                term = term.mul_var(Var::symbol(sym));
            }
            poly = poly.add(&term);
        }
        let env_of = |values: &[f64]| Env::new().with(VarKind::Symbol, values);
        let verified = check_set.iter().chain(std::iter::once(&samples[0])).all(|(values, kappa)| {
            let got = poly.eval(&env_of(values));
            (got - kappa[pos]).abs() <= 1e-8 * kappa[pos].abs().max(1.0)
        });
        out.push(verified.then_some(poly));
    }
    Ok(out)
}

impl Candidate {
    fn name(&self) -> String {
        format!("{}{}", self.name_base, self.index)
    }
}

/// The index of the standard parameter `p` is, if it is exactly one of them.
fn plain_parameter(p: &Poly) -> Option<usize> {
    match p.terms() {
        [t] if t.coeff == 1.0 && t.mono.len() == 1 && t.mono[0].exp == 1 && t.mono[0].var.kind() == VarKind::Param => {
            Some(t.mono[0].var.index())
        }
        _ => None,
    }
}

/// `Y_b β = Y π` at fresh random states; returns the largest relative residual, or an error above 1e-8.
fn check(model: &impl StandardModel, robot: &Robot, g: &Grouping, seed: u64) -> Result<f64, GroupingError> {
    let mut rng = seeded(seed);
    let n = model.dof();
    let states: Vec<[Vec<f64>; 4]> = (0..20).map(|_| random_state(robot, &mut rng)).collect();
    let standard = model.stacked_regressor(&states, None)?;
    let pi = DVector::from_column_slice(model.parameters());
    let full = &standard * &pi;
    let base = g.stacked_base_regressor(model, &standard);
    let beta = DVector::from_iterator(g.parameters.len(), g.parameters.iter().map(|p| p.value));
    let reduced = &base * &beta;
    let mut worst: f64 = 0.0;
    for s in 0..states.len() {
        let (a, b) = (full.rows(s * n, n), reduced.rows(s * n, n));
        let num = (a - b).norm();
        let den = a.norm().max(1e-9);
        worst = worst.max(num / den);
    }
    if !worst.is_finite() || worst > 1e-8 {
        return Err(GroupingError::CheckFailed { residual: worst });
    }
    Ok(worst)
}

impl Grouping {
    /// The base regressor as polynomials of the expanded model: `[i][b]` is row `i`, column `b`.
    pub fn symbolic_regressor(&self, model: &SymbolicModel) -> Vec<Vec<Poly>> {
        (0..model.dof())
            .map(|i| {
                self.columns
                    .iter()
                    .map(|column| {
                        let mut col = Poly::zero();
                        for (k, coeff) in column {
                            col = col.add(&model.regressor[i].column(*k).mul(coeff));
                        }
                        col
                    })
                    .collect()
            })
            .collect()
    }

    /// The base parameter values `β = K π` for given standard parameter values.
    pub fn base_values(&self, model: &impl StandardModel, standard: &[f64]) -> Vec<f64> {
        let env = Env::new().with(VarKind::Param, standard).with(VarKind::Symbol, &model.symbols().values);
        self.parameters.iter().map(|p| p.expression.eval(&env)).collect()
    }

    /// The matrix `K` (B × P) of `β = K π` at the description's geometry.
    pub fn k_matrix(&self, model: &impl StandardModel) -> DMatrix<f64> {
        let symbols = Env::new().with(VarKind::Symbol, &model.symbols().values);
        let mut k = DMatrix::zeros(self.parameters.len(), model.layout().len());
        for (b, p) in self.parameters.iter().enumerate() {
            if let Ok(lin) = LinExpr::collect(&p.expression) {
                for (col, poly) in lin.columns() {
                    k[(b, *col)] = poly.eval(&symbols);
                }
            }
        }
        k
    }
}

impl BaseColumns for Grouping {
    fn standard_count(&self) -> usize {
        self.standard_count
    }

    fn base_columns(&self, symbols: &[f64]) -> Vec<Vec<(usize, f64)>> {
        evaluate_columns(self.columns.iter().map(Vec::as_slice), symbols)
    }
}
