//! Physical consistency of a base-parameter estimate: whether standard parameters exist that reproduce it with
//! every link physically realizable, and otherwise the nearest consistent estimate.
//!
//! A link's standard parameters (about its frame origin) `XX XY XZ YY YZ ZZ MX MY MZ M` are realizable by a
//! positive mass distribution exactly when its pseudo-inertia matrix
//!
//! ```text
//! J = [ ½ tr(I)·1 − I   h ]      I = [XX XY XZ; XY YY YZ; XZ YZ ZZ],  h = (MX, MY, MZ),  m = M
//!     [ hᵀ              m ]
//! ```
//!
//! is positive semidefinite (Wensing, Kim and Slotine 2017): this implies a positive mass, an inertia about the
//! centre of mass that is positive definite, and the triangle inequalities. Drive terms must satisfy `IA ≥ 0`,
//! `FV ≥ 0`, `FC ≥ 0`; offsets are free.
//!
//! **Detection.** The base parameters are linear in the standard ones, `β = K π` (`K` from
//! `RobotModel::base_parameters_of` on unit vectors). The completion nearest the description's parameters,
//! `π₀ = π_nom + K⁺ (β̂ − K π_nom)`, is checked first; its violations are reported. Many standard parameters
//! reproduce `β̂` (the null space of `K`), so a violation of `π₀` alone does not make the estimate inconsistent.
//!
//! **Consistent estimate.** Minimize the increase of the weighted torque residual, `‖R_u (θ − θ̂)‖²`
//! (`R_u` the estimate's information factor, so this is `‖W_w (θ − θ̂)‖²`), over standard parameters and added
//! friction with every link in the cone `J − diag(ε, ε, ε, m_min) ⪰ 0` (a mass of at least `m_min` at the frame
//! origin plus a realizable rest) and the drive bounds, by the alternating direction method of multipliers
//! (ADMM: a least-squares step, a projection onto the constraints, a multiplier update) started from `π₀`. Each
//! link is expressed as the congruence-scaled `J' = D J D` (`D` from the description's mass and radius of
//! gyration), which keeps the cone a cone and makes its Euclidean projection an eigenvalue clip; the drive and
//! friction variables are scaled to move the torques about as much per unit as the links'.
//! The minimizer `x` is then moved onto the estimate exactly, `x + G⁺(θ̂ − G x)` (`G` the linear map from the
//! variables to the identified parameters): if that point is still physically consistent it certifies that the
//! estimate is consistent, whatever tolerance ADMM stopped at. Otherwise the minimizer is offered as the consistent
//! estimate, with the parameters that moved and by how much (in standard deviations).

use nalgebra::{DMatrix, DVector, Matrix4, SymmetricEigen};
use symdyn_model::RobotModel;

use super::IdimError;
use super::estimate::Estimate;
use super::regressor::{FrictionKind, Layout};

/// The ADMM over-relaxation factor.
const RELAXATION: f64 = 1.6;

/// Khalil's order of a link's standard parameters.
const LINK_PARAMETERS: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];

/// Options of [`check_consistency`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistencyOptions {
    /// The smallest link mass allowed; `None`: `10⁻⁴` × the largest link mass of the description (`10⁻⁶` when all
    /// are zero).
    pub mass_floor: Option<f64>,
    /// ADMM iterations at most. Default 20,000.
    pub max_iterations: usize,
    /// Absolute and relative tolerance of the ADMM residuals (scaled variables). Default `1e-6`.
    pub tolerance: f64,
}

impl Default for ConsistencyOptions {
    fn default() -> ConsistencyOptions {
        ConsistencyOptions { mass_floor: None, max_iterations: 20_000, tolerance: 1e-6 }
    }
}

/// A physical violation of standard parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// Link `link` (from 1) has a mass that is not positive.
    Mass {
        /// 1-based link.
        link: usize,
        /// Its mass.
        mass: f64,
    },
    /// Link `link`'s pseudo-inertia is not positive definite (its inertia about the centre of mass is not, or
    /// violates the triangle inequalities).
    Inertia {
        /// 1-based link.
        link: usize,
        /// The smallest eigenvalue of the pseudo-inertia.
        min_eigenvalue: f64,
    },
    /// A drive term that must not be negative is.
    Drive {
        /// Its name (`IAj`, `FVj`, `FCj`).
        name: String,
        /// Its value.
        value: f64,
    },
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Mass { link, mass } => write!(f, "link {link}: mass M{link} = {mass:.6e} is not positive"),
            Violation::Inertia { link, min_eigenvalue } => write!(
                f,
                "link {link}: the pseudo-inertia is not positive definite (smallest eigenvalue {min_eigenvalue:.3e}): \
                 the inertia about the centre of mass is not positive definite or breaks the triangle inequality"
            ),
            Violation::Drive { name, value } => write!(f, "{name} = {value:.6e} is negative"),
        }
    }
}

/// A parameter changed by the consistent estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Moved {
    /// Index into the estimate's parameters.
    pub index: usize,
    /// Its name.
    pub name: String,
    /// The least-squares estimate.
    pub estimate: f64,
    /// The consistent estimate.
    pub consistent: f64,
    /// `consistent − estimate` in standard deviations of the estimate.
    pub change_in_std: f64,
}

/// The result of [`check_consistency`].
#[derive(Debug, Clone, PartialEq)]
pub struct Consistency {
    /// True when physically consistent standard parameters reproduce the estimate exactly (`standard` are such).
    pub consistent: bool,
    /// The violations of the completion nearest the description's parameters (`π₀`).
    pub violations: Vec<Violation>,
    /// Standard parameters (in the model's order) that are physically consistent and reproduce `corrected`.
    pub standard: Vec<f64>,
    /// The consistent estimate of every parameter of the layout (equal to the estimate up to the tolerance when
    /// `consistent`).
    pub corrected: Vec<f64>,
    /// The parameters that moved, largest change (in standard deviations) first; empty when `consistent`.
    pub moved: Vec<Moved>,
    /// `‖W_w (θ_c − θ̂)‖²`: the increase of the weighted residual sum of squares.
    pub weighted_rss_increase: f64,
    /// The same over the estimate's `σ̂²` (about 1 for a weighted estimate): changes well below 1 are not
    /// significant.
    pub increase_in_variances: f64,
    /// ADMM iterations.
    pub iterations: usize,
    /// Whether ADMM met its tolerance.
    pub converged: bool,
}

/// The standard-parameter layout of a model: `links` blocks of 10, then named drive terms.
struct StandardLayout {
    links: usize,
    names: Vec<String>,
}

fn standard_layout<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
) -> Result<StandardLayout, IdimError> {
    let names: Vec<String> = model.standard_parameter_names().iter().map(|s| s.to_string()).collect();
    let is_drive = |n: &str| ["IA", "FV", "FC", "FO"].iter().any(|p| n.starts_with(p));
    let mut links = 0;
    while 10 * (links + 1) <= names.len() && !is_drive(&names[10 * links]) {
        for (k, p) in LINK_PARAMETERS.iter().enumerate() {
            let expected = format!("{p}{}", links + 1);
            let index = 10 * links + k;
            if names[index] != expected {
                return Err(IdimError::StandardLayout {
                    robot: model.name().into(),
                    index,
                    name: names[index].clone(),
                    expected,
                });
            }
        }
        links += 1;
    }
    for (index, name) in names.iter().enumerate().skip(10 * links) {
        if !is_drive(name) {
            return Err(IdimError::StandardLayout {
                robot: model.name().into(),
                index,
                name: name.clone(),
                expected: "a drive term IAj, FVj, FCj or FOj".into(),
            });
        }
    }
    if links == 0 {
        return Err(IdimError::StandardLayout {
            robot: model.name().into(),
            index: 0,
            name: names.first().cloned().unwrap_or_default(),
            expected: "XX1".into(),
        });
    }
    Ok(StandardLayout { links, names })
}

/// The matrix `K` of `β = K π` (`B × S`).
pub fn base_map<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M) -> DMatrix<f64> {
    let s = model.standard_parameter_count();
    let mut k = DMatrix::zeros(B, s);
    let mut unit = vec![0.0; s];
    for c in 0..s {
        unit[c] = 1.0;
        if let Some(beta) = model.base_parameters_of(&unit) {
            for (r, v) in beta.iter().enumerate() {
                k[(r, c)] = *v;
            }
        }
        unit[c] = 0.0;
    }
    k
}

/// The pseudo-inertia of a link's 10 standard parameters (Khalil's order).
pub fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = [p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9]];
    Matrix4::new(
        0.5 * (-xx + yy + zz),
        -xy,
        -xz,
        mx,
        -xy,
        0.5 * (xx - yy + zz),
        -yz,
        my,
        -xz,
        -yz,
        0.5 * (xx + yy - zz),
        mz,
        mx,
        my,
        mz,
        m,
    )
}

/// The 10 standard parameters of a pseudo-inertia (its symmetric part).
pub fn link_parameters(j: &Matrix4<f64>) -> [f64; 10] {
    let s = |a: usize, b: usize| 0.5 * (j[(a, b)] + j[(b, a)]);
    [
        s(1, 1) + s(2, 2),
        -s(0, 1),
        -s(0, 2),
        s(0, 0) + s(2, 2),
        -s(1, 2),
        s(0, 0) + s(1, 1),
        s(0, 3),
        s(1, 3),
        s(2, 3),
        s(3, 3),
    ]
}

/// The symmetric-matrix entries in the order of [`svec`].
const SVEC: [(usize, usize); 10] = [(0, 0), (1, 1), (2, 2), (3, 3), (0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// `svec(J)`: the diagonal, then the off-diagonal entries times √2 (so `‖svec J‖ = ‖J‖_F`).
fn svec(j: &Matrix4<f64>) -> [f64; 10] {
    std::array::from_fn(|k| {
        let (a, b) = SVEC[k];
        if a == b { j[(a, a)] } else { std::f64::consts::SQRT_2 * 0.5 * (j[(a, b)] + j[(b, a)]) }
    })
}

/// The inverse of [`svec`].
fn smat(z: &[f64]) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for (k, &(a, b)) in SVEC.iter().enumerate() {
        if a == b {
            j[(a, a)] = z[k];
        } else {
            let v = z[k] / std::f64::consts::SQRT_2;
            j[(a, b)] = v;
            j[(b, a)] = v;
        }
    }
    j
}

/// The variables of the constrained fit and their maps.
struct Problem {
    links: usize,
    /// Per link: the congruence scale `D` (diagonal) and the floor `D diag(ε,ε,ε,m_min) D`.
    d: Vec<[f64; 4]>,
    floor: Vec<Matrix4<f64>>,
    /// Standard drive indices with their lower bound (Some(0) for IA/FV/FC, None for FO) and scale.
    drive: Vec<(usize, Option<f64>, f64)>,
    /// Added friction (θ index) with lower bound and scale.
    extra: Vec<(usize, Option<f64>, f64)>,
    /// Number of standard parameters.
    s: usize,
}

impl Problem {
    fn len(&self) -> usize {
        10 * self.links + self.drive.len() + self.extra.len()
    }

    /// Standard parameters and added friction of variables `x`.
    fn parameters(&self, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mut pi = vec![0.0; self.s];
        for i in 0..self.links {
            let jp = smat(&x[10 * i..10 * i + 10]);
            let d = self.d[i];
            let j = Matrix4::from_fn(|a, b| jp[(a, b)] / (d[a] * d[b]));
            pi[10 * i..10 * i + 10].copy_from_slice(&link_parameters(&j));
        }
        let off = 10 * self.links;
        for (k, &(index, _, scale)) in self.drive.iter().enumerate() {
            pi[index] = x[off + k] * scale;
        }
        let off = off + self.drive.len();
        let extra = self.extra.iter().enumerate().map(|(k, &(_, _, scale))| x[off + k] * scale).collect();
        (pi, extra)
    }

    /// Variables of standard parameters `pi` and added friction `extra`.
    fn variables(&self, pi: &[f64], extra: &[f64]) -> Vec<f64> {
        let mut x = Vec::with_capacity(self.len());
        for i in 0..self.links {
            let j = pseudo_inertia(&pi[10 * i..10 * i + 10]);
            let d = self.d[i];
            x.extend_from_slice(&svec(&Matrix4::from_fn(|a, b| j[(a, b)] * d[a] * d[b])));
        }
        x.extend(self.drive.iter().map(|&(index, _, scale)| pi[index] / scale));
        x.extend(self.extra.iter().zip(extra).map(|(&(_, _, scale), v)| v / scale));
        x
    }

    /// The projection onto the constraint set.
    fn project(&self, x: &mut [f64]) {
        for i in 0..self.links {
            let j = smat(&x[10 * i..10 * i + 10]) - self.floor[i];
            let eig = SymmetricEigen::new(j);
            let clipped = eig.eigenvalues.map(|v| v.max(0.0));
            let back =
                eig.eigenvectors * Matrix4::from_diagonal(&clipped) * eig.eigenvectors.transpose() + self.floor[i];
            x[10 * i..10 * i + 10].copy_from_slice(&svec(&back));
        }
        let off = 10 * self.links;
        for (k, &(_, lower, _)) in self.drive.iter().chain(&self.extra).enumerate() {
            if let Some(lo) = lower {
                x[off + k] = x[off + k].max(lo);
            }
        }
    }
}

/// Checks the physical consistency of `estimate` (of `layout`'s parameters for `model`) and finds the nearest
/// consistent estimate (see the module documentation).
pub fn check_consistency<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    layout: &Layout,
    estimate: &Estimate,
    options: &ConsistencyOptions,
) -> Result<Consistency, IdimError> {
    let std_layout = standard_layout(model)?;
    let p = layout.len();
    if estimate.values.len() != p {
        return Err(IdimError::InvalidOption {
            option: "estimate",
            message: format!("{} values for the {p} parameters of the layout", estimate.values.len()),
        });
    }
    let k = base_map(model);
    let s = k.ncols();
    let nominal = DVector::from_column_slice(model.nominal_standard_parameters());
    let theta = DVector::from_column_slice(&estimate.values);
    let beta = theta.rows(0, B).into_owned();
    let k_pinv = k.clone().pseudo_inverse(1e-12).unwrap_or_else(|_| DMatrix::zeros(s, B));
    let pi0 = &nominal + &k_pinv * (&beta - &k * &nominal);
    let extra0: Vec<f64> = estimate.values[B..].to_vec();
    let violations = violations(&std_layout, pi0.as_slice(), layout, &extra0);

    let links = std_layout.links;
    let largest_mass = (0..links).map(|i| nominal[10 * i + 9]).fold(0.0, f64::max);
    let mass_floor = options.mass_floor.unwrap_or(if largest_mass > 0.0 { 1e-4 * largest_mass } else { 1e-6 });
    let mut d = Vec::with_capacity(links);
    let mut floor = Vec::with_capacity(links);
    for i in 0..links {
        let link = &nominal.as_slice()[10 * i..10 * i + 10];
        let m_s = link[9].max(1e-3 * largest_mass).max(if largest_mass > 0.0 { 0.0 } else { 1.0 });
        let j = pseudo_inertia(link);
        let l2 = (j.fixed_view::<3, 3>(0, 0).trace() / m_s).max(1e-4);
        let inner = 1.0 / (l2 * m_s).sqrt();
        let outer = 1.0 / m_s.sqrt();
        let di = [inner, inner, inner, outer];
        let eps = 1e-6 * m_s * l2;
        let raw = Matrix4::from_diagonal(&nalgebra::Vector4::new(eps, eps, eps, mass_floor));
        floor.push(Matrix4::from_fn(|a, b| raw[(a, b)] * di[a] * di[b]));
        d.push(di);
    }
    let bound = |name: &str| if name.starts_with("FO") { None } else { Some(0.0) };
    let mut problem = Problem {
        links,
        d,
        floor,
        drive: (10 * links..s).map(|i| (i, bound(&std_layout.names[i]), 1.0)).collect(),
        extra: layout
            .extra
            .iter()
            .enumerate()
            .map(|(c, &(_, kind))| (B + c, if kind == FrictionKind::Offset { None } else { Some(0.0) }, 1.0))
            .collect(),
        s,
    };
    // G: variables → θ, column by column (the maps are linear).
    let nx = problem.len();
    let columns = |problem: &Problem| {
        let mut g = DMatrix::zeros(p, nx);
        let mut unit = vec![0.0; nx];
        for c in 0..nx {
            unit[c] = 1.0;
            let (pi, extra) = problem.parameters(&unit);
            let b = &k * DVector::from_column_slice(&pi);
            for r in 0..B {
                g[(r, c)] = b[r];
            }
            for (e, v) in extra.iter().enumerate() {
                g[(B + e, c)] = *v;
            }
            unit[c] = 0.0;
        }
        g
    };
    let r_u = &estimate.information_factor;
    // Scale the drive and friction variables so that their columns of A = R_u G have the median norm of the link
    // variables' columns: every variable then moves the torques about as much per unit.
    let a0 = r_u * columns(&problem);
    let off = 10 * links;
    let mut link_norms: Vec<f64> = (0..off).map(|i| a0.column(i).norm()).filter(|v| *v > 0.0).collect();
    link_norms.sort_by(f64::total_cmp);
    let typical = link_norms.get(link_norms.len() / 2).copied().unwrap_or(1.0);
    for (kk, entry) in problem.drive.iter_mut().chain(problem.extra.iter_mut()).enumerate() {
        let norm = a0.column(off + kk).norm();
        if norm > 0.0 {
            entry.2 = typical / norm;
        }
    }
    let g = columns(&problem);
    let a = r_u * &g;
    let c = r_u * &theta;
    let mut z = DVector::from_vec(problem.variables(pi0.as_slice(), &extra0));
    problem.project(z.as_mut_slice());
    // Below this weighted residual increase ADMM may stop: the certificate below decides.
    let negligible = (1e-6 * estimate.residual_variance).max(1e-14 * c.norm_squared());
    let (iterations, converged) =
        if violations.is_empty() { (0, true) } else { admm(&a, &c, &problem, &mut z, 0.5 * negligible, options) };
    // Certificate: move the feasible iterate onto {G x = θ̂} exactly; if it stays physically consistent, the
    // estimate itself is (whatever tolerance ADMM stopped at).
    let g_pinv = g.clone().pseudo_inverse(1e-12).unwrap_or_else(|_| DMatrix::zeros(nx, p));
    let exact = &z + &g_pinv * (&theta - &g * &z);
    let (exact_pi, exact_extra) = problem.parameters(exact.as_slice());
    let certified = violations.is_empty() || self::violations(&std_layout, &exact_pi, layout, &exact_extra).is_empty();
    let (corrected, standard) = if violations.is_empty() {
        (estimate.values.clone(), pi0.as_slice().to_vec())
    } else if certified {
        (estimate.values.clone(), exact_pi)
    } else {
        let (standard, extra) = problem.parameters(z.as_slice());
        let beta_c = &k * DVector::from_column_slice(&standard);
        (beta_c.iter().copied().chain(extra).collect(), standard)
    };
    let delta = DVector::from_column_slice(&corrected) - &theta;
    let weighted_rss_increase = (r_u * &delta).norm_squared();
    let sigma2 = estimate.residual_variance;
    let consistent = certified;
    let increase_in_variances = if sigma2 > 0.0 { weighted_rss_increase / sigma2 } else { f64::INFINITY };
    let mut moved: Vec<Moved> = if consistent {
        Vec::new()
    } else {
        (0..p)
            .filter(|&i| delta[i].abs() > 1e-6 * estimate.values[i].abs().max(estimate.std[i]))
            .map(|i| Moved {
                index: i,
                name: layout.names[i].clone(),
                estimate: estimate.values[i],
                consistent: corrected[i],
                change_in_std: if estimate.std[i] > 0.0 { delta[i] / estimate.std[i] } else { f64::INFINITY },
            })
            .collect()
    };
    moved.sort_by(|a, b| b.change_in_std.abs().total_cmp(&a.change_in_std.abs()));
    Ok(Consistency {
        consistent,
        violations,
        standard,
        corrected,
        moved,
        weighted_rss_increase,
        increase_in_variances,
        iterations,
        converged,
    })
}

/// Minimizes `½‖A x − c‖²` over the constraint set of `problem` by ADMM (scaled form, Boyd et al. 2011) from `z`:
/// `x ← (AᵀA + ρI)⁻¹ (Aᵀc + ρ(z − u))` (by a QR factor of `[A; √ρ I]`), `x̂ = αx + (1 − α)z` (over-relaxation,
/// `α = 1.6`), `z ← P(x̂ + u)`, `u ← u + x̂ − z`, with `ρ` (from `10⁻²` on the problem scaled to `‖A‖ = 1`)
/// rebalanced at most 20 times, checked every 50 iterations, when the primal and dual residuals differ by more
/// than a factor 10. Stops early once the feasible iterate `z` has an objective of at most `good_enough`. On return
/// `z` is the feasible iterate. Returns the iterations and whether the residuals (or the objective) met the
/// tolerance.
fn admm(
    a: &DMatrix<f64>,
    c: &DVector<f64>,
    problem: &Problem,
    z: &mut DVector<f64>,
    good_enough: f64,
    options: &ConsistencyOptions,
) -> (usize, bool) {
    let n = a.ncols();
    // Work on A/s, c/s with s the largest singular value of A, so that ρ and the tolerances are on a unit scale.
    let s = a
        .clone()
        .try_svd(false, false, 5.0 * f64::EPSILON, super::lsq::SVD_ITERATIONS)
        .map_or(f64::NAN, |svd| svd.singular_values.max());
    if s.is_nan() || s <= 0.0 {
        return (0, true);
    }
    let a = a / s;
    let c = c / s;
    let good_enough = good_enough / (s * s);
    let atc = a.transpose() * &c;
    let mut rho = 1e-2;
    let factor = |rho: f64| {
        let m = a.nrows();
        let mut stacked = DMatrix::zeros(m + n, n);
        stacked.view_mut((0, 0), (m, n)).copy_from(&a);
        for i in 0..n {
            stacked[(m + i, i)] = rho.sqrt();
        }
        stacked.qr().r()
    };
    let solve = |r: &DMatrix<f64>, rhs: &DVector<f64>| -> DVector<f64> {
        let y = r.tr_solve_upper_triangular(rhs).unwrap_or_else(|| rhs.clone());
        r.solve_upper_triangular(&y).unwrap_or(y)
    };
    let mut r = factor(rho);
    let mut u = DVector::zeros(n);
    let eps = options.tolerance;
    let root_n = (n as f64).sqrt();
    let mut changes = 0;
    for iteration in 1..=options.max_iterations {
        let x = solve(&r, &(&atc + (&*z - &u) * rho));
        // Over-relaxation speeds ADMM up without changing its fixed points.
        let relaxed = &x * RELAXATION + &*z * (1.0 - RELAXATION);
        let mut next = &relaxed + &u;
        problem.project(next.as_mut_slice());
        let primal = (&x - &next).norm();
        let dual = rho * (&next - &*z).norm();
        u += &relaxed - &next;
        *z = next;
        let eps_pri = root_n * eps + eps * x.norm().max(z.norm());
        let eps_dual = root_n * eps + eps * rho * u.norm();
        let objective = 0.5 * (&a * &*z - &c).norm_squared();
        if objective <= good_enough || (primal <= eps_pri && dual <= eps_dual) {
            return (iteration, true);
        }
        // Residual balancing, a bounded number of times (unbounded changes of ρ can keep ADMM from converging).
        if iteration % 50 == 0 && changes < 20 && (primal > 10.0 * dual || dual > 10.0 * primal) {
            let change = if primal > dual { 2.0 } else { 0.5 };
            rho *= change;
            u /= change;
            r = factor(rho);
            changes += 1;
        }
    }
    (options.max_iterations, false)
}

/// The violations of standard parameters `pi` and added friction `extra`.
fn violations(layout: &StandardLayout, pi: &[f64], params: &Layout, extra: &[f64]) -> Vec<Violation> {
    let mut out = Vec::new();
    for i in 0..layout.links {
        let link = &pi[10 * i..10 * i + 10];
        if link[9] <= 0.0 {
            out.push(Violation::Mass { link: i + 1, mass: link[9] });
            continue;
        }
        let min = SymmetricEigen::new(pseudo_inertia(link)).eigenvalues.min();
        if min <= 0.0 {
            out.push(Violation::Inertia { link: i + 1, min_eigenvalue: min });
        }
    }
    for (i, name) in layout.names.iter().enumerate().skip(10 * layout.links) {
        if !name.starts_with("FO") && pi[i] < 0.0 {
            out.push(Violation::Drive { name: name.clone(), value: pi[i] });
        }
    }
    for (c, &(_, kind)) in params.extra.iter().enumerate() {
        if kind != FrictionKind::Offset && extra[c] < 0.0 {
            out.push(Violation::Drive { name: params.names[params.base + c].clone(), value: extra[c] });
        }
    }
    out
}
