//! Size-bounded derivation of the symbolic model: the parts a caller prints, derived under a limit on the number of
//! terms with progress reports, stopping early with an estimate of the full size when the model would be larger.
//!
//! # Why
//! For general geometry (twists that are not multiples of π/2, nonzero `a` and `d`) every joint multiplies the number
//! of terms of the fully expanded model by about 3 to 7: a 6-joint chain has a few 10⁴ terms, 9 joints a few 10⁶,
//! 20 joints more than any memory holds. [`derive_bounded`] measures the model as it grows instead of deriving it
//! blindly, so that a model too large is refused with its estimated size instead of exhausting the memory.
//!
//! # Size
//! A term is one coefficient × monomial in one parameter's column ([`LinExpr::term_count`]). The size of a model is
//! the number of terms of the parts derived: those asked for ([`ModelParts`]) and those they need (the Christoffel
//! terms need the inertia terms; the regressor needs all three). The limit bounds the *peak* of the derivation, the
//! most terms it holds at once: the model so far, the kinematics while it is held, and the largest product of two
//! polynomials before its terms merge (a product of `a` and `b` terms first forms all `a·b`), counted
//! [`PRODUCT_WEIGHT`] times. For general geometry the peak is the model itself; for a planar chain, whose products
//! merge into few terms, it is the product (an 11-joint planar chain has a model of 10⁶ terms and a product of 6·10⁶ before merging).
//!
//! # Procedure
//! The model of the first `k` joints (the robot cut after joint `k`) is a complete model of its own, smaller than the
//! whole robot's, whose peak `S_k` grows with `k` like the whole robot's would.
//! 1. The model of the first `k` joints is derived stage by stage ([`Stage`]; the Christoffel terms row by row),
//!    counting the terms after every step; a count above the limit stops the derivation with [`SizeError::TooLarge`].
//! 2. After `k < n` joints, the growth per joint `ρ` is the geometric mean of the last (up to three) ratios
//!    `S_j / S_{j−1}`, and the estimate for the whole robot is `S_n ≈ S_k ρ^(n−k)`, taken as uncertain by a factor of
//!    [`MARGIN_PER_JOINT`] per joint extrapolated (a prismatic joint grows the model less than a revolute one). Then:
//!    - `S_n · margin ≤ limit`: the whole robot surely fits: derive it (`k = n`);
//!    - the next model, `S_k ρ`, is below 1/[`CHEAP_FRACTION`] of the limit or [`CHEAP_TERMS`]: derive it, for a
//!      better estimate at little cost;
//!    - `S_n / margin > limit`: refuse, with the estimate `S_n`;
//!    - otherwise derive the next model (`k + 1`).
//! 3. The model of all `n` joints is the result.
//!
//! A model that fits costs little more than its own derivation (the smaller models before it form a geometric
//! series), a model far over the limit is refused after deriving models of a fraction of the limit, and the
//! derivation never holds much more than the limit (one stage's growth past the last check). Where the estimate is
//! uncertain (within the margins) the next model is tried, and a count over the limit stops it: the refusal then
//! costs the time of deriving up to the limit.
//!
//! The parts of the whole robot's model are those of [`SymbolicModel`](super::SymbolicModel) for the same robot,
//! term for term: they come from the same functions ([`symbolic::derive`], [`inertia_terms`],
//! [`christoffel_term`], [`gravity_terms`], [`slotine_li_regressor`]) in the same order of operations.

use std::fmt;

use super::lagrange::{christoffel_term, gravity_terms, inertia_terms, packed_index};
use super::regressor::slotine_li_regressor;
use crate::expr::{LinExpr, Names, Poly, Var, VarKind};
use crate::kinematics::symbolic::{self, Kinematics, KinematicsError, SymbolTable, Vec3};
use crate::robot::{JointKind, ParameterKind, ParameterLayout, Robot};

/// How many stored terms one term of a product before its terms merge counts for: its monomial is allocated with
/// room for the variables of both factors, and the merge copies the list (measured: about 200 bytes against 100).
pub const PRODUCT_WEIGHT: usize = 2;

/// Uncertainty factor of the estimate per joint extrapolated (step 2 of the procedure).
pub const MARGIN_PER_JOINT: f64 = 2.0;

/// A model of the first joints is derived to refine the estimate while it is predicted below
/// `limit / CHEAP_FRACTION` …
pub const CHEAP_FRACTION: f64 = 8.0;

/// … or below this many terms (a fraction of a second to derive).
pub const CHEAP_TERMS: f64 = 100_000.0;

/// Which parts of the model to derive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ModelParts {
    /// The inertia terms `D_ij`.
    pub inertia: bool,
    /// The Christoffel terms `D_ijk` (they need the inertia terms, which are then derived too).
    pub christoffel: bool,
    /// The gravity terms `D_i`.
    pub gravity: bool,
    /// The rows of the Slotine–Li regressor (they need the three others, which are then derived too).
    pub regressor: bool,
}

impl ModelParts {
    /// Every part.
    pub const ALL: ModelParts = ModelParts { inertia: true, christoffel: true, gravity: true, regressor: true };

    fn needs_christoffel(&self) -> bool {
        self.christoffel || self.regressor
    }

    fn needs_inertia(&self) -> bool {
        self.inertia || self.needs_christoffel()
    }

    fn needs_gravity(&self) -> bool {
        self.gravity || self.regressor
    }
}

/// A stage of the derivation of one model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Link transforms, partial velocities and gravity in every link frame.
    Kinematics,
    /// The inertia terms `D_ij`.
    Inertia,
    /// The gravity terms `D_i`.
    Gravity,
    /// The Christoffel terms `D_ijk`, row `i` by row.
    Christoffel,
    /// The regressor rows.
    Regressor,
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Kinematics => "kinematics",
            Stage::Inertia => "inertia terms",
            Stage::Gravity => "gravity terms",
            Stage::Christoffel => "Christoffel terms",
            Stage::Regressor => "regressor",
        })
    }
}

/// A progress report of [`derive_bounded`], sent after every step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// The model being derived is that of the first `joints` joints (fewer than `dof` while estimating).
    pub joints: usize,
    /// The robot's number of joints.
    pub dof: usize,
    /// The stage the step belongs to.
    pub stage: Stage,
    /// Steps of the stage done: Christoffel rows, or 1 for the other stages.
    pub done: usize,
    /// Steps of the stage: `joints` Christoffel rows, or 1 for the other stages.
    pub steps: usize,
    /// Terms held after the step.
    pub terms: usize,
}

/// Errors of [`derive_bounded`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizeError {
    /// The derivation of the model would hold more terms than the limit (see the module docs for the count).
    /// `estimate` is extrapolated from the models of the first `joints` joints (never below `reached`); `stopped` is
    /// the stage a count over the limit interrupted, or `None` when the estimate alone ended the derivation after a
    /// complete model of the first `joints` joints.
    #[error(
        "model too large: ~{} terms (limit {limit}); {}",
        approximate(*estimate),
        match stopped {
            Some(stage) => format!("{reached} terms reached in the {stage} of the first {joints} of {dof} joints"),
            None => format!("the model of the first {joints} of {dof} joints takes {reached}"),
        }
    )]
    TooLarge {
        /// The estimated number of terms of the whole model (saturating).
        estimate: u64,
        /// The limit.
        limit: usize,
        /// The number of terms the derivation held, or would have held, when it stopped (its peak when `stopped` is
        /// `None`).
        reached: usize,
        /// The number of joints of the last model derived (the first joints of the robot).
        joints: usize,
        /// The robot's number of joints.
        dof: usize,
        /// The stage a count over the limit interrupted; `None` after a complete model.
        stopped: Option<Stage>,
    },
    /// The kinematics failed (a symbol given two values).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// `1234567` as `1.2e6`; numbers below a million as they are.
fn approximate(n: u64) -> String {
    if n < 1_000_000 { n.to_string() } else { format!("{:.1e}", n as f64) }
}

/// The parts of a robot's symbolic model derived by [`derive_bounded`], indexed as in
/// [`SymbolicModel`](super::SymbolicModel); a part neither asked for nor needed by one asked for is empty.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundedModel {
    /// Robot name.
    pub name: String,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// The standard parameter vector's layout.
    pub layout: ParameterLayout,
    /// Geometric symbols and their values.
    pub symbols: SymbolTable,
    /// `D_ij`, packed upper triangle ([`packed_index`]).
    pub inertia: Vec<LinExpr>,
    /// `D_ijk`, `[i][packed_index(n, j, k)]` for `j ≤ k`.
    pub christoffel: Vec<Vec<LinExpr>>,
    /// `D_i`.
    pub gravity: Vec<LinExpr>,
    /// Rows of the Slotine–Li regressor.
    pub regressor: Vec<LinExpr>,
    /// The number of terms of the parts derived.
    pub terms: usize,
}

impl BoundedModel {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.kinds.len()
    }

    /// Names for printing: the geometric symbols and the standard parameters.
    pub fn names(&self) -> Names {
        super::standard::names_of(&self.symbols, &self.layout)
    }

    /// `D_ij`; `None` when the inertia terms were not derived.
    pub fn inertia_term(&self, i: usize, j: usize) -> Option<&LinExpr> {
        self.inertia.get(packed_index(self.dof(), i, j))
    }

    /// `D_ijk`; `None` when the Christoffel terms were not derived.
    pub fn christoffel_term(&self, i: usize, j: usize, k: usize) -> Option<&LinExpr> {
        self.christoffel.get(i).and_then(|row| row.get(packed_index(self.dof(), j, k)))
    }
}

/// Derives `parts` of the symbolic model of `robot` with at most about `max_terms` terms held at once, calling
/// `progress` after every step; see the module docs for the procedure.
///
/// A model larger than `max_terms` is [`SizeError::TooLarge`], with its estimated size.
pub fn derive_bounded(
    robot: &Robot,
    parts: ModelParts,
    max_terms: usize,
    mut progress: impl FnMut(&Progress),
) -> Result<BoundedModel, SizeError> {
    let n = robot.dof();
    // Peaks of the derivations of the complete models of the first 1, 2, … joints.
    let mut sizes: Vec<usize> = Vec::new();
    let mut k = n.min(1);
    loop {
        let mut meter = Meter::new(max_terms, &sizes, k, n, &mut progress);
        if k == n {
            return derive_model(robot, parts, true, &mut meter);
        }
        derive_model(&first_joints(robot, k), parts, false, &mut meter)?;
        sizes.push(meter.peak);
        k = next_joints(&sizes, n, max_terms)?;
    }
}

/// Step 2 of the procedure: how many joints the next model has, or the refusal.
fn next_joints(sizes: &[usize], n: usize, limit: usize) -> Result<usize, SizeError> {
    let k = sizes.len();
    let (Some(&last), Some(rho)) = (sizes.last(), growth(sizes)) else { return Ok(k + 1) };
    let remaining = (n - k) as i32;
    let estimate = last as f64 * rho.powi(remaining);
    let margin = MARGIN_PER_JOINT.powi(remaining);
    let limit_f = limit as f64;
    if estimate * margin <= limit_f {
        Ok(n)
    } else if last as f64 * rho <= (limit_f / CHEAP_FRACTION).max(CHEAP_TERMS) {
        Ok(k + 1)
    } else if estimate / margin > limit_f {
        Err(SizeError::TooLarge {
            estimate: (estimate as u64).max(last as u64),
            limit,
            reached: last,
            joints: k,
            dof: n,
            stopped: None,
        })
    } else {
        Ok(k + 1)
    }
}

/// The growth of the model per joint: the geometric mean of the last (up to three) ratios of consecutive sizes, at
/// least 1; `None` with fewer than two sizes.
fn growth(sizes: &[usize]) -> Option<f64> {
    let ratios: Vec<f64> =
        sizes.windows(2).rev().take(3).map(|w| (w[1].max(1) as f64 / w[0].max(1) as f64).max(1.0)).collect();
    if ratios.is_empty() {
        return None;
    }
    Some((ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64).exp())
}

/// The robot cut after joint `k`.
fn first_joints(robot: &Robot, k: usize) -> Robot {
    Robot {
        name: robot.name.clone(),
        joints: robot.joints[..k].to_vec(),
        gravity: robot.gravity.clone(),
        drive_terms: robot.drive_terms,
        // The cut robot's tip is its last link frame: the description's tool hangs off a link it no longer has.
        tool: crate::robot::Transform::IDENTITY,
    }
}

/// Counts the terms of one model's derivation against the limit and reports progress.
struct Meter<'a, P: FnMut(&Progress)> {
    limit: usize,
    /// The estimate of the whole model from the complete models so far (0 with fewer than two).
    prior: f64,
    joints: usize,
    dof: usize,
    /// The most terms held so far.
    peak: usize,
    progress: &'a mut P,
}

impl<'a, P: FnMut(&Progress)> Meter<'a, P> {
    fn new(limit: usize, sizes: &[usize], joints: usize, dof: usize, progress: &'a mut P) -> Self {
        let prior = match (sizes.last(), growth(sizes)) {
            (Some(&last), Some(rho)) => last as f64 * rho.powi((dof - sizes.len()) as i32),
            _ => 0.0,
        };
        Meter { limit, prior, joints, dof, peak: 0, progress }
    }

    /// Reports a finished step holding `terms` and checks them against the limit.
    fn step(&mut self, stage: Stage, done: usize, steps: usize, terms: usize) -> Result<(), SizeError> {
        (self.progress)(&Progress { joints: self.joints, dof: self.dof, stage, done, steps, terms });
        self.check(stage, terms)
    }

    /// Checks that holding `terms` stays within the limit.
    fn check(&mut self, stage: Stage, terms: usize) -> Result<(), SizeError> {
        self.peak = self.peak.max(terms);
        if terms <= self.limit {
            return Ok(());
        }
        Err(SizeError::TooLarge {
            estimate: (self.prior as u64).max(terms as u64),
            limit: self.limit,
            reached: terms,
            joints: self.joints,
            dof: self.dof,
            stopped: Some(stage),
        })
    }
}

/// Derives the model of `robot` (the regressor only predicted, not derived, unless `whole`).
fn derive_model<P: FnMut(&Progress)>(
    robot: &Robot,
    parts: ModelParts,
    whole: bool,
    meter: &mut Meter<'_, P>,
) -> Result<BoundedModel, SizeError> {
    let n = robot.dof();
    let layout = robot.parameter_layout();
    let kin = symbolic::derive(robot)?;
    let kinematics = kinematics_terms(&kin);
    meter.step(Stage::Kinematics, 1, 1, kinematics)?;
    let mut held = kinematics;
    if parts.needs_inertia() || parts.needs_gravity() {
        let next = if parts.needs_inertia() { Stage::Inertia } else { Stage::Gravity };
        meter.check(next, held.saturating_add(largest_product(&kin).saturating_mul(PRODUCT_WEIGHT)))?;
    }
    let mut inertia = Vec::new();
    if parts.needs_inertia() {
        inertia = inertia_terms(&kin, &layout);
        held += terms(&inertia);
        meter.step(Stage::Inertia, 1, 1, held)?;
    }
    let mut gravity = Vec::new();
    if parts.needs_gravity() {
        gravity = gravity_terms(&kin);
        held += terms(&gravity);
        meter.step(Stage::Gravity, 1, 1, held)?;
    }
    let Kinematics { symbols, kinds, .. } = kin;
    held -= kinematics;
    let mut christoffel = Vec::new();
    if parts.needs_christoffel() {
        for i in 0..n {
            let mut row = vec![LinExpr::zero(); n * (n + 1) / 2];
            for j in 0..n {
                for k in j..n {
                    row[packed_index(n, j, k)] = christoffel_term(&inertia, n, i, j, k);
                }
            }
            held += terms(&row);
            christoffel.push(row);
            meter.step(Stage::Christoffel, i + 1, n, held)?;
        }
    }
    let mut regressor = Vec::new();
    if parts.regressor {
        let predicted = regressor_terms(&inertia, &christoffel, &gravity, &layout);
        if whole {
            meter.check(Stage::Regressor, held + predicted)?;
            regressor = slotine_li_regressor(&inertia, &christoffel, &gravity, &layout);
            held += terms(&regressor);
        } else {
            held += predicted;
        }
        meter.step(Stage::Regressor, 1, 1, held)?;
    }
    Ok(BoundedModel {
        name: robot.name.clone(),
        kinds,
        layout,
        symbols,
        inertia,
        christoffel,
        gravity,
        regressor,
        terms: held,
    })
}

/// Total terms of a list of expressions.
fn terms(exprs: &[LinExpr]) -> usize {
    exprs.iter().map(LinExpr::term_count).sum()
}

/// Terms of the kinematics: transforms, partial (angular) velocities and gravity vectors.
fn kinematics_terms(kin: &Kinematics) -> usize {
    let of = |v: &Vec3| v.iter().map(Poly::term_count).sum::<usize>();
    let transforms: usize = kin
        .transforms
        .iter()
        .map(|t| t.rotation.iter().map(of).sum::<usize>() + of(&t.translation) + of(&t.axis) + of(&t.axis_point))
        .sum();
    let velocities: usize = kin.omega.iter().chain(&kin.velocity).flatten().map(of).sum();
    transforms + velocities + kin.gravity.iter().map(of).sum::<usize>()
}

/// An estimate of the most terms one product of the inertia and gravity formulas forms before they merge: per link
/// frame, the widest of its partial (angular) velocity components times itself and times the widest component of
/// its gravity vector, the largest products those formulas form (counted by [`product_terms`]).
fn largest_product(kin: &Kinematics) -> usize {
    let widest = |vs: &mut dyn Iterator<Item = &Vec3>| vs.flatten().max_by_key(|p| p.term_count()).cloned();
    let mut largest = 0;
    for s in 0..kin.kinds.len() {
        let Some(top) = widest(&mut kin.omega[s].iter().chain(&kin.velocity[s])) else { continue };
        largest = largest.max(product_terms(&top, &top));
        if let Some(g) = widest(&mut std::iter::once(&kin.gravity[s])) {
            largest = largest.max(product_terms(&g, &top));
        }
    }
    largest
}

/// The number of terms `a · b` forms before they merge: every pair of terms, twice for each `S_j` both contain
/// (`S_j² → 1 − C_j²` splits the product in two; no `S_j` of a canonical polynomial is squared). A constant factor
/// only scales the other polynomial. Saturates at `usize::MAX`.
fn product_terms(a: &Poly, b: &Poly) -> usize {
    if a.as_constant().is_some() || b.as_constant().is_some() {
        return a.term_count().max(b.term_count());
    }
    // Terms grouped by the set of their sine variables: the pairs of two groups split alike.
    let groups = |p: &Poly| {
        let mut sines: Vec<Vec<Var>> = p
            .terms()
            .iter()
            .map(|t| t.mono.iter().filter(|f| f.var.kind() == VarKind::Sin).map(|f| f.var).collect())
            .collect();
        sines.sort_unstable();
        let mut out: Vec<(Vec<Var>, f64)> = Vec::new();
        for set in sines {
            match out.last_mut() {
                Some((last, count)) if *last == set => *count += 1.0,
                _ => out.push((set, 1.0)),
            }
        }
        out
    };
    let (ga, gb) = (groups(a), groups(b));
    let shared = |x: &[Var], y: &[Var]| {
        let (mut i, mut j, mut n) = (0, 0, 0);
        while i < x.len() && j < y.len() {
            match x[i].cmp(&y[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => (i, j, n) = (i + 1, j + 1, n + 1),
            }
        }
        n
    };
    let total: f64 =
        ga.iter().map(|(x, cx)| gb.iter().map(|(y, cy)| cx * cy * 2f64.powi(shared(x, y))).sum::<f64>()).sum();
    // `as` saturates: an impossible product reads as usize::MAX.
    total as usize
}

/// The exact number of terms of the regressor rows built from `inertia`, `christoffel` and `gravity`: row `i` is
/// `D_i + Σ_j D_ij q̈_r,j + Σ_j Σ_k D_ijk q̇_k q̇_r,j` plus the drive columns, and no two of these share a monomial
/// in one column (the velocity factors differ), so nothing merges.
fn regressor_terms(
    inertia: &[LinExpr],
    christoffel: &[Vec<LinExpr>],
    gravity: &[LinExpr],
    layout: &ParameterLayout,
) -> usize {
    let n = gravity.len();
    (0..n)
        .map(|i| {
            let drives = [
                ParameterKind::Viscous { joint: i },
                ParameterKind::Coulomb { joint: i },
                ParameterKind::Offset { joint: i },
            ]
            .into_iter()
            .filter(|&kind| layout.index_of(kind).is_some())
            .count();
            let coriolis: usize = (0..n)
                .flat_map(|j| (0..n).map(move |k| (j, k)))
                .map(|(j, k)| christoffel[i][packed_index(n, j, k)].term_count())
                .sum();
            let inertial: usize = (0..n).map(|j| inertia[packed_index(n, i, j)].term_count()).sum();
            gravity[i].term_count() + inertial + coriolis + drives
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::SymbolicModel;

    fn load(name: &str) -> Robot {
        Robot::load(name, None, None).expect("built-in robot").0
    }

    #[test]
    fn the_whole_model_equals_the_symbolic_model() {
        for name in ["scara", "puma560", "panda"] {
            let robot = load(name);
            let want = SymbolicModel::derive(&robot).expect("derive");
            let got = derive_bounded(&robot, ModelParts::ALL, usize::MAX, |_| {}).expect("within the limit");
            assert_eq!(got.inertia, want.inertia, "{name}: inertia");
            assert_eq!(got.christoffel, want.christoffel, "{name}: Christoffel");
            assert_eq!(got.gravity, want.gravity, "{name}: gravity");
            assert_eq!(got.regressor, want.regressor, "{name}: regressor");
            assert_eq!(got.symbols, want.symbols, "{name}: symbols");
            assert_eq!(got.layout, want.layout, "{name}: layout");
        }
    }

    #[test]
    fn the_predicted_regressor_size_is_exact() {
        for name in ["scara", "puma560"] {
            let m = derive_bounded(&load(name), ModelParts::ALL, usize::MAX, |_| {}).expect("within the limit");
            let predicted = regressor_terms(&m.inertia, &m.christoffel, &m.gravity, &m.layout);
            assert_eq!(predicted, terms(&m.regressor), "{name}");
        }
    }

    #[test]
    fn only_the_parts_asked_for_are_derived() {
        let parts = ModelParts { gravity: true, ..ModelParts::default() };
        let m = derive_bounded(&load("puma560"), parts, usize::MAX, |_| {}).expect("within the limit");
        assert!(m.inertia.is_empty() && m.christoffel.is_empty() && m.regressor.is_empty());
        assert_eq!((m.gravity.len(), m.terms), (6, terms(&m.gravity)));
    }

    #[test]
    fn a_small_limit_stops_with_the_count_and_an_estimate() {
        let mut reports = Vec::new();
        let err = derive_bounded(&load("puma560"), ModelParts::ALL, 100, |p| reports.push(*p)).expect_err("limit 100");
        let SizeError::TooLarge { estimate, limit, reached, joints, dof, .. } = err else {
            panic!("want TooLarge, got {err:?}")
        };
        assert_eq!((limit, dof), (100, 6));
        assert!(reached > 100 && estimate >= reached as u64 && joints <= 6, "{err:?}");
        let last = reports.last().expect("progress reported");
        assert!(last.terms > 100, "the last report shows the count over the limit: {last:?}");
    }

    #[test]
    fn product_terms_counts_the_terms_before_they_merge() {
        let (s1, c1, s2) = (Poly::var(Var::sin(0)), Poly::var(Var::cos(0)), Poly::var(Var::sin(1)));
        let a = s1.add(&c1).add(&s2); // S1 + C1 + S2
        // 9 pairs; S1·S1 and S2·S2 split in two: 11 terms before merging.
        assert_eq!(product_terms(&a, &a), 11);
        let b = s1.mul(&s2); // S1 S2
        assert_eq!(product_terms(&b, &b), 4);
        assert_eq!(product_terms(&b, &Poly::constant(2.0)), 1);
    }
}
