//! The generated functions built in the expression [`Graph`]: a Newton–Euler recursion and a composite-rigid-body
//! recursion over the joint-frame chain with the base parameters as link parameters, polynomials of the symbolic
//! model, the standard → base map and an unrolled LDLᵀ solve.
//!
//! Why the base parameters can be used as link parameters: every base parameter is (the grouped value of) one
//! standard parameter of a link in its joint frame, or a drive term. A link vector that holds `β_b` at that place and
//! zero elsewhere therefore gives `Y π* = Y_b β`, and the recursions, linear in the link parameters, compute exactly
//! the base model; the zeros fold away in the graph.

use super::graph::{Graph, Id, Input};
use crate::kinematics::joint_frames::JointFrame;
use crate::params::grouping::{BaseColumnSource, Grouping};
use crate::robot::{JointKind, ParameterKind, ParameterLayout};

/// A 3-vector of nodes.
pub type V3 = [Id; 3];
/// A 3 × 3 matrix of nodes, row-major.
pub type M3 = [[Id; 3]; 3];

/// `a × b`.
pub(super) fn cross(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    let x = {
        let p = g.mul(a[1], b[2]);
        let q = g.mul(a[2], b[1]);
        g.sub(p, q)
    };
    let y = {
        let p = g.mul(a[2], b[0]);
        let q = g.mul(a[0], b[2]);
        g.sub(p, q)
    };
    let z = {
        let p = g.mul(a[0], b[1]);
        let q = g.mul(a[1], b[0]);
        g.sub(p, q)
    };
    [x, y, z]
}

/// `a + b`.
pub(super) fn add3(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

/// `a − b`.
pub(super) fn sub3(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    [g.sub(a[0], b[0]), g.sub(a[1], b[1]), g.sub(a[2], b[2])]
}

/// `s a`.
pub(super) fn scale3(g: &mut Graph, s: Id, a: &V3) -> V3 {
    [g.mul(s, a[0]), g.mul(s, a[1]), g.mul(s, a[2])]
}

fn const3(g: &mut Graph, v: [f64; 3]) -> V3 {
    [g.constant(v[0]), g.constant(v[1]), g.constant(v[2])]
}

fn zero3(g: &mut Graph) -> V3 {
    let z = g.zero();
    [z, z, z]
}

/// `r v` for a numeric rotation.
fn rot_num(g: &mut Graph, r: &[[f64; 3]; 3], v: &V3) -> V3 {
    std::array::from_fn(|i| {
        let terms: Vec<Id> = (0..3)
            .map(|k| {
                let c = g.constant(r[i][k]);
                g.mul(c, v[k])
            })
            .collect();
        g.sum(&terms)
    })
}

/// `rᵀ v` for a numeric rotation.
fn rot_num_t(g: &mut Graph, r: &[[f64; 3]; 3], v: &V3) -> V3 {
    let rt: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]));
    rot_num(g, &rt, v)
}

/// `Rz(q) v` given `s = sin q`, `c = cos q`.
fn rz(g: &mut Graph, s: Id, c: Id, v: &V3) -> V3 {
    let a = g.mul(c, v[0]);
    let b = g.mul(s, v[1]);
    let x = g.sub(a, b);
    let a = g.mul(s, v[0]);
    let b = g.mul(c, v[1]);
    let y = g.add(a, b);
    [x, y, v[2]]
}

/// `Rz(q)ᵀ v`.
fn rz_t(g: &mut Graph, s: Id, c: Id, v: &V3) -> V3 {
    let a = g.mul(c, v[0]);
    let b = g.mul(s, v[1]);
    let x = g.add(a, b);
    let a = g.mul(c, v[1]);
    let b = g.mul(s, v[0]);
    let y = g.sub(a, b);
    [x, y, v[2]]
}

/// The motion of one joint in the graph: rotation `R = X_r Rz(q)` (or `X_r`), origin `p` of the joint frame in the
/// previous one.
#[derive(Debug, Clone, Copy)]
pub struct JointMotion {
    kind: JointKind,
    xr: [[f64; 3]; 3],
    q: Id,
    s: Id,
    c: Id,
    p: V3,
}

impl JointMotion {
    /// `R v`: a vector of frame `j` in frame `j−1`.
    fn forward(&self, g: &mut Graph, v: &V3) -> V3 {
        match self.kind {
            JointKind::Revolute => {
                let u = rz(g, self.s, self.c, v);
                rot_num(g, &self.xr, &u)
            }
            JointKind::Prismatic => rot_num(g, &self.xr, v),
        }
    }
    /// `Rᵀ v`: a vector of frame `j−1` in frame `j`.
    fn back(&self, g: &mut Graph, v: &V3) -> V3 {
        let u = rot_num_t(g, &self.xr, v);
        match self.kind {
            JointKind::Revolute => rz_t(g, self.s, self.c, &u),
            JointKind::Prismatic => u,
        }
    }
    /// The full rotation matrix `R` (for transforming inertias).
    fn matrix(&self, g: &mut Graph) -> M3 {
        let mut m = [[g.zero(); 3]; 3];
        let e: [V3; 3] = {
            let (z, o) = (g.zero(), g.one());
            [[o, z, z], [z, o, z], [z, z, o]]
        };
        for (col, ek) in e.iter().enumerate() {
            let c = self.forward(g, ek);
            for row in 0..3 {
                m[row][col] = c[row];
            }
        }
        m
    }
}

/// `(sin, cos)` of `q₋ + q` when this revolute joint is parallel to the revolute joint `prev` before it (its fixed
/// rotation `X_r` is the identity), so that `R₋ R = X_r₋ Rz(q₋ + q)`: a vector of the frame before `prev` then
/// reaches this frame by one rotation.
fn parallel_pair(prev: &JointMotion, this: &JointMotion, g: &mut Graph) -> Option<(Id, Id)> {
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    if prev.kind != JointKind::Revolute || this.kind != JointKind::Revolute || this.xr != identity {
        return None;
    }
    let sum = g.add(prev.q, this.q);
    Some((g.sin(sum), g.cos(sum)))
}

/// For a rotation that is a permutation of the axes up to signs, the axis it brings to `z` (the row of its last
/// column's nonzero entry).
fn signed_permutation_axis(r: &[[f64; 3]; 3]) -> Option<usize> {
    let unit = |c: usize| {
        let nonzero: Vec<usize> = (0..3).filter(|&i| r[i][c] != 0.0).collect();
        (nonzero.len() == 1 && r[nonzero[0]][c].abs() == 1.0).then(|| nonzero[0])
    };
    let (x, y, z) = (unit(0)?, unit(1)?, unit(2)?);
    (x != y && y != z && x != z).then_some(z)
}

/// The number of nonzero entries among the first two of `v` (what a rotation about `z` multiplies).
fn planar_entries(g: &Graph, v: &V3) -> usize {
    v[..2].iter().filter(|&&x| !g.is_zero(x)).count()
}

/// The joint motions of the chain at the joint positions of the graph's inputs.
pub fn motions(g: &mut Graph, chain: &[JointFrame]) -> Vec<JointMotion> {
    chain
        .iter()
        .enumerate()
        .map(|(j, f)| {
            let q = g.input(Input::Q(j));
            let (s, c) = match f.kind {
                JointKind::Revolute => (g.sin(q), g.cos(q)),
                JointKind::Prismatic => (g.zero(), g.one()),
            };
            let t = const3(g, f.translation);
            let p = match f.kind {
                JointKind::Revolute => t,
                JointKind::Prismatic => {
                    let axis = const3(g, [f.rotation[0][2], f.rotation[1][2], f.rotation[2][2]]);
                    let moved = scale3(g, q, &axis);
                    add3(g, &t, &moved)
                }
            };
            JointMotion { kind: f.kind, xr: f.rotation, q, s, c, p }
        })
        .collect()
}

/// The link parameters (joint frames) and drive parameters as graph nodes.
#[derive(Debug, Clone)]
pub struct LinkParameters {
    /// Per link, `XX XY XZ YY YZ ZZ MX MY MZ M` in its joint frame.
    pub links: Vec<[Id; 10]>,
    /// Per joint, `[IA, FV, FC, FO]` (zero where absent).
    pub drives: Vec<[Id; 4]>,
}

/// The link vector `π*` built from the base parameters `β` (inputs `Beta(b)`): `β_b` at its joint-frame place.
pub fn base_link_parameters(g: &mut Graph, grouping: &Grouping, layout: &ParameterLayout, n: usize) -> LinkParameters {
    let z = g.zero();
    let mut links = vec![[z; 10]; n];
    let mut drives = vec![[z; 4]; n];
    for (b, p) in grouping.parameters.iter().enumerate() {
        let beta = g.input(Input::Beta(b));
        match p.source {
            BaseColumnSource::JointFrame { link, which } => links[link][which] = beta,
            BaseColumnSource::Drive { index } => match layout.parameters[index].kind {
                ParameterKind::Armature { joint } => drives[joint][0] = beta,
                ParameterKind::Viscous { joint } => drives[joint][1] = beta,
                ParameterKind::Coulomb { joint } => drives[joint][2] = beta,
                ParameterKind::Offset { joint } => drives[joint][3] = beta,
                ParameterKind::Inertial { .. } => {}
            },
        }
    }
    LinkParameters { links, drives }
}

/// Joint-space inputs of a recursion: each entry a node (an input or a constant zero).
pub struct JointSignals {
    /// Velocities.
    pub qd: Vec<Id>,
    /// Accelerations.
    pub qdd: Vec<Id>,
}

/// The products of a link's angular velocities that its Newton–Euler terms share, for the velocity `ω`, the
/// reference velocity `ω_r` and the reference angular acceleration `ω̇_r` (`ω` and `ω̇` for the plain recursion):
/// `U = ω̇̂_r + ω̂ ω̂_r` (`U x = ω̇_r × x + ω × (ω_r × x)`), whose entries are `ω_r,a ω_b ± ω̇_r,c` off the diagonal and
/// `−(P_bb + P_cc)` on it, with `P_aa = ω_a ω_r,a`; the symmetric products `P_ab = ½ (U_ab + U_ba)` and
/// `Φ = ω̇_r + ½ ω × ω_r` (`Φ_x = ½ (U₂₁ − U₁₂)`, cyclically). When `ω_r = ω`, `U` is `ω̇̂ + ω̂ω̂`, `P_ab = ω_a ω_b`
/// and `Φ = ω̇`, formed without the halves. Formed once per link, they serve the acceleration of the next origin
/// (`U p`), the first-moment force (`U MS`) and the Euler moment.
struct Rates {
    u: M3,
    sq: V3,
    xy: Halved,
    xz: Halved,
    yz: Halved,
    phi: [Halved; 3],
}

/// A quantity that is `node` or `½ node`: the half is left to the parameter it multiplies, which the graph then
/// halves once per call (a parameter is shared by every link visit and column) instead of once per product.
#[derive(Debug, Clone, Copy)]
struct Halved {
    node: Id,
    half: bool,
}

impl Halved {
    fn whole(node: Id) -> Halved {
        Halved { node, half: false }
    }
    /// `coefficient · self` as one product.
    fn times(self, g: &mut Graph, coefficient: Id) -> Id {
        let c = if self.half {
            let half = g.constant(0.5);
            g.mul(half, coefficient)
        } else {
            coefficient
        };
        g.mul(c, self.node)
    }
}

/// `zz`, where given, is `U₂₂ = −(P_xx + P_yy)` known otherwise (see [`link_wrenches`]).
fn rates(g: &mut Graph, w: &V3, wr: &V3, wrd: &V3, zz: Option<Id>) -> Rates {
    // prod[a][b] = ω_r,a ω_b (symmetric when ω_r = ω, and then shared by hash-consing).
    let prod: [[Id; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| g.mul(wr[a], w[b])));
    let sq = [prod[0][0], prod[1][1], prod[2][2]];
    let diag = |g: &mut Graph, b: usize, c: usize| {
        let s = g.add(sq[b], sq[c]);
        g.neg(s)
    };
    let u = [
        [diag(g, 1, 2), g.sub(prod[0][1], wrd[2]), g.add(prod[0][2], wrd[1])],
        [g.add(prod[1][0], wrd[2]), diag(g, 0, 2), g.sub(prod[1][2], wrd[0])],
        [g.sub(prod[2][0], wrd[1]), g.add(prod[2][1], wrd[0]), zz.unwrap_or_else(|| diag(g, 0, 1))],
    ];
    if w == wr {
        let whole = Halved::whole;
        return Rates {
            u,
            sq,
            xy: whole(prod[0][1]),
            xz: whole(prod[0][2]),
            yz: whole(prod[1][2]),
            phi: [whole(wrd[0]), whole(wrd[1]), whole(wrd[2])],
        };
    }
    // From the entries of U, or from the products where one of them is zero (the ±ω̇_r,c would only cancel).
    let sym = |g: &mut Graph, a: usize, b: usize| {
        let node = if g.is_zero(prod[a][b]) || g.is_zero(prod[b][a]) {
            g.add(prod[a][b], prod[b][a])
        } else {
            g.add(u[a][b], u[b][a])
        };
        Halved { node, half: true }
    };
    // Φ_a = ½ (U_cb − U_bc) = ω̇_r,a + ½ (ω_r,c ω_b − ω_r,b ω_c) for (a, b, c) cyclic.
    let spin = |g: &mut Graph, a: usize, b: usize, c: usize| {
        if g.is_zero(prod[c][b]) && g.is_zero(prod[b][c]) {
            Halved::whole(wrd[a])
        } else {
            Halved { node: g.sub(u[c][b], u[b][c]), half: true }
        }
    };
    let (xy, xz, yz) = (sym(g, 0, 1), sym(g, 0, 2), sym(g, 1, 2));
    let phi = [spin(g, 0, 1, 2), spin(g, 1, 2, 0), spin(g, 2, 0, 1)];
    Rates { u, sq, xy, xz, yz, phi }
}

/// The Euler moment `J Φ + ½ (ω × J ω_r + ω_r × J ω)` (`J ω̇ + ω × J ω` when `ω_r = ω`) of the inertia `J`
/// (`p[0..6]`) from the shared products of [`Rates`]: written out, its `x` component is
/// `XX Φ_x − XY U₂₀ + XZ U₁₀ + YZ (P_yy − P_zz) + (ZZ − YY) P_yz`, and cyclically, so that each inertia entry
/// multiplies one shared quantity.
fn euler_moment(g: &mut Graph, p: &[Id; 10], r: &Rates) -> V3 {
    let [xx, xy, xz, yy, yz, zz] = [p[0], p[1], p[2], p[3], p[4], p[5]];
    let u = &r.u;
    let sum = |g: &mut Graph, plus: &[Id], minus: &[Id]| {
        let mut acc = g.zero();
        for &t in plus {
            acc = g.add(acc, t);
        }
        for &t in minus {
            acc = g.sub(acc, t);
        }
        acc
    };
    let dyz = g.sub(r.sq[1], r.sq[2]);
    let dzx = g.sub(r.sq[2], r.sq[0]);
    let dxy = g.sub(r.sq[0], r.sq[1]);
    let zz_yy = g.sub(zz, yy);
    let xx_zz = g.sub(xx, zz);
    let yy_xx = g.sub(yy, xx);
    let x = {
        let t = [r.phi[0].times(g, xx), g.mul(xz, u[1][0]), g.mul(yz, dyz), r.yz.times(g, zz_yy)];
        let m = g.mul(xy, u[2][0]);
        sum(g, &t, &[m])
    };
    let y = {
        let t = [g.mul(xy, u[2][1]), r.phi[1].times(g, yy), g.mul(xz, dzx), r.xz.times(g, xx_zz)];
        let m = g.mul(yz, u[0][1]);
        sum(g, &t, &[m])
    };
    let z = {
        let t = [g.mul(yz, u[0][2]), r.phi[2].times(g, zz), g.mul(xy, dxy), r.xy.times(g, yy_xx)];
        let m = g.mul(xz, u[1][2]);
        sum(g, &t, &[m])
    };
    [x, y, z]
}

fn mat_vec(g: &mut Graph, m: &M3, v: &V3) -> V3 {
    std::array::from_fn(|r| g.dot(&m[r], v))
}

/// The Newton–Euler recursion in the customized form of Khalil & Kleinfinger: joint forces of the rigid bodies for
/// velocities `qd`, accelerations `qdd` and gravity `gravity` (base frame; `None` for none). Drive terms are not
/// included. It is [`link_wrenches`] with `q̇_r = q̇`, summed by [`joint_forces`].
pub fn newton_euler(
    g: &mut Graph,
    motions: &[JointMotion],
    params: &LinkParameters,
    signals: &JointSignals,
    gravity: Option<[f64; 3]>,
) -> Vec<Id> {
    let wrenches = link_wrenches(g, motions, params, &signals.qd, &signals.qd, &signals.qdd, gravity);
    joint_forces(g, motions, wrenches)
}

/// The backward recursion: each link's wrench plus its child's carried into its frame, and each joint's component.
pub fn joint_forces(g: &mut Graph, motions: &[JointMotion], mut wrenches: Vec<(V3, V3)>) -> Vec<Id> {
    let n = motions.len();
    let mut tau = vec![g.zero(); n];
    for j in (0..n).rev() {
        if j + 1 < n {
            let moved = motions[j + 1].force_forward(g, &wrenches[j + 1]);
            wrenches[j] = add_spatial(g, &wrenches[j], &moved);
        }
        tau[j] = joint_component(motions[j].kind, &wrenches[j]);
    }
    tau
}

/// The wrench (moment, force) of every link about its frame origin, in its own frame, in the Slotine–Li form of the
/// Newton–Euler recursion (`q̇_r = q̇` gives the plain recursion), customized after Khalil & Kleinfinger.
///
/// Forward, for a revolute joint: `ω = Rᵀω₋ + q̇ z`, `ω_r = Rᵀω_r₋ + q̇_r z`, `ω̇_r = Rᵀω̇_r₋ + q̈_r z + Rᵀω_r₋ × q̇ z`,
/// `Φ = ω̇_r + ½ ω × ω_r`, and the acceleration of the origin `V̇_r = Rᵀ(V̇_r₋ + U₋ p)` (`V̇_r = −g` at the base)
/// with `U` of [`Rates`]; a prismatic joint adds `q̈_r z + ω_r × q̇ z + ω × q̇_r z` to `V̇_r` instead. The link's
/// wrench is `F = M V̇_r + U MS`, `N = J Φ + ½ (ω × J ω_r + ω_r × J ω) + MS × V̇_r`.
///
/// Why this is the Christoffel-consistent Slotine–Li recursion: the spatial form `f = I (a_r + ½ v × v_r) +
/// ½ v ×* I v_r + ½ v_r ×* I v` (Echeandia & Wensing, 2021, carried into link coordinates) splits into these
/// moments and forces by the Jacobi identity, with `V̇_r = a_r,lin + ω × v_r,lin`; the linear reference velocity
/// then drops out, and `V̇_r` obeys the recursion above because `ω̇_r × x + ω × (ω_r × x) = U x` (Jacobi again).
pub fn link_wrenches(
    g: &mut Graph,
    motions: &[JointMotion],
    params: &LinkParameters,
    qd: &[Id],
    qrd: &[Id],
    qrdd: &[Id],
    gravity: Option<[f64; 3]>,
) -> Vec<(V3, V3)> {
    let n = motions.len();
    let mut w = zero3(g);
    let mut wr = zero3(g);
    let mut wrd = zero3(g);
    let mut u = [zero3(g); 3];
    let mut a = match gravity {
        Some(gv) => const3(g, [-gv[0], -gv[1], -gv[2]]),
        None => zero3(g),
    };
    let mut wrenches = Vec::with_capacity(n);
    // (ω, ω_r, ω̇_r) of every link so far, for the shortcut across parallel joints.
    let mut history: Vec<(V3, V3, V3)> = Vec::with_capacity(n);
    for (j, m) in motions.iter().enumerate() {
        // Acceleration of the new origin, in the previous frame, then in this one.
        let up = mat_vec(g, &u, &m.p);
        let ap = add3(g, &a, &up);
        let a_prev = m.back(g, &ap);
        let mut w_prev = m.back(g, &w);
        let mut wr_prev = if wr == w { w_prev } else { m.back(g, &wr) };
        let wrd_prev = m.back(g, &wrd);
        let (qd_j, qrd, qrdd) = (qd[j], qrd[j], qrdd[j]);
        // Across parallel joints j−1, j the angular quantities of link j−2 reach this frame by one rotation by
        // `q_{j−1} + q_j` (Rz(q_j)ᵀ z = z), fewer operations where they have fewer nonzero entries than those of
        // link j−1: `Rᵀω₋ = Rz(q₋ + q)ᵀ X_r₋ᵀ ω₋₋ + q̇₋ z`, and `Rᵀω̇_r₋ + Rᵀω_r₋ × q̇ z` has the planar part of
        // `Rz(q₋ + q)ᵀ X_r₋ᵀ ω̇_r₋₋ + ω_r × (q̇₋ + q̇) z` (the z parts are unchanged).
        let mut shortcut_wrd = None;
        if j >= 2
            && let Some((s, c)) = parallel_pair(&motions[j - 1], m, g)
        {
            let xr = motions[j - 1].xr;
            let (w2, wr2, wrd2) = history[j - 2];
            let planar = |g: &mut Graph, v2: &V3, now: &mut V3| {
                let t = rot_num_t(g, &xr, v2);
                if planar_entries(g, &t) < planar_entries(g, now) {
                    let r = rz_t(g, s, c, &t);
                    now[0] = r[0];
                    now[1] = r[1];
                    true
                } else {
                    false
                }
            };
            let same = wr_prev == w_prev;
            planar(g, &w2, &mut w_prev);
            if same {
                wr_prev = w_prev;
            } else {
                planar(g, &wr2, &mut wr_prev);
            }
            let mut rotated = wrd_prev;
            if planar(g, &wrd2, &mut rotated) {
                shortcut_wrd = Some((rotated, g.add(qd[j - 1], qd_j)));
            }
        }
        let qd = qd_j;
        let (w_j, wr_j, wrd_j, a_j) = match m.kind {
            JointKind::Revolute => {
                let w_j = [w_prev[0], w_prev[1], g.add(w_prev[2], qd)];
                let wr_j = if wr == w && qrd == qd { w_j } else { [wr_prev[0], wr_prev[1], g.add(wr_prev[2], qrd)] };
                let wrd_j = match shortcut_wrd {
                    Some((rotated, both)) => {
                        // ω_r × (q̇₋ + q̇) z: products that U shares when ω_z = q̇₋ + q̇.
                        let cx = g.mul(wr_j[1], both);
                        let cy = g.mul(wr_j[0], both);
                        [g.add(rotated[0], cx), g.sub(rotated[1], cy), g.add(wrd_prev[2], qrdd)]
                    }
                    None => {
                        // Rᵀω_r₋ × q̇ z = (ω_r,y q̇, −ω_r,x q̇, 0).
                        let cx = g.mul(wr_prev[1], qd);
                        let cy = g.mul(wr_prev[0], qd);
                        [g.add(wrd_prev[0], cx), g.sub(wrd_prev[1], cy), g.add(wrd_prev[2], qrdd)]
                    }
                };
                (w_j, wr_j, wrd_j, a_prev)
            }
            JointKind::Prismatic => {
                // ω_r × q̇ z + ω × q̇_r z + q̈_r z (2 ω × q̇ z + q̈ z when q̇_r = q̇).
                let cx = {
                    let x = g.mul(wr_prev[1], qd);
                    let y = g.mul(w_prev[1], qrd);
                    g.add(x, y)
                };
                let cy = {
                    let x = g.mul(wr_prev[0], qd);
                    let y = g.mul(w_prev[0], qrd);
                    g.add(x, y)
                };
                let a_j = [g.add(a_prev[0], cx), g.sub(a_prev[1], cy), g.add(a_prev[2], qrdd)];
                (w_prev, wr_prev, wrd_prev, a_j)
            }
        };
        // Φ = ω̇_r + ½ ω × ω_r (ω̇ when ω_r = ω: the cross product folds to zero).
        // About a revolute joint whose fixed rotation permutes the axes (up to signs), `ω_r,x ω_x + ω_r,y ω_y` is
        // that of the two axes of the previous link the rotation brings to x and y (the rotation about z keeps the
        // planar dot product): `U₂₂` is the previous link's `U_kk`, with `k` the axis brought to z.
        let zz = match (m.kind, signed_permutation_axis(&m.xr)) {
            (JointKind::Revolute, Some(k)) if j > 0 => Some(u[k][k]),
            _ => None,
        };
        let r = rates(g, &w_j, &wr_j, &wrd_j, zz);
        let p = &params.links[j];
        let ms = [p[6], p[7], p[8]];
        let ma = scale3(g, p[9], &a_j);
        let ums = mat_vec(g, &r.u, &ms);
        let f = add3(g, &ma, &ums);
        let euler = euler_moment(g, p, &r);
        let msxa = cross(g, &ms, &a_j);
        let nn = add3(g, &euler, &msxa);
        wrenches.push((nn, f));
        history.push((w_j, wr_j, wrd_j));
        w = w_j;
        wr = wr_j;
        wrd = wrd_j;
        a = a_j;
        u = r.u;
    }
    wrenches
}

/// `Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo` of every joint (entries whose parameter is zero fold away).
pub fn drive_terms(g: &mut Graph, params: &LinkParameters, qd: &[Id], qdd: &[Id], sign_of: &[Id]) -> Vec<Id> {
    (0..params.drives.len())
        .map(|j| {
            let [ia, fv, fc, fo] = params.drives[j];
            let a = g.mul(ia, qdd[j]);
            let b = g.mul(fv, qd[j]);
            let s = g.sign(sign_of[j]);
            let c = g.mul(fc, s);
            g.sum(&[a, b, c, fo])
        })
        .collect()
}

/// The standard parameters of a body in a new frame, `x_new = r x + t`, with `r` and `t` as nodes.
fn change_parameters(g: &mut Graph, r: &M3, t: &V3, p: &[Id; 10]) -> [Id; 10] {
    let inertia = [[p[0], p[1], p[2]], [p[1], p[3], p[4]], [p[2], p[4], p[5]]];
    let mut rir = [[g.zero(); 3]; 3];
    for a in 0..3 {
        for b in a..3 {
            let mut terms = Vec::new();
            for k in 0..3 {
                for l in 0..3 {
                    let x = g.mul(r[a][k], inertia[k][l]);
                    terms.push(g.mul(x, r[b][l]));
                }
            }
            rir[a][b] = g.sum(&terms);
            rir[b][a] = rir[a][b];
        }
    }
    let ms = [p[6], p[7], p[8]];
    let c: V3 = std::array::from_fn(|i| {
        let t3: Vec<Id> = (0..3).map(|k| g.mul(r[i][k], ms[k])).collect();
        g.sum(&t3)
    });
    let m = p[9];
    let tt = g.dot(t, t);
    let tc = g.dot(t, &c);
    let two = g.constant(2.0);
    let mut out = [g.zero(); 10];
    let slots = [(0, 0, 0), (1, 0, 1), (2, 0, 2), (3, 1, 1), (4, 1, 2), (5, 2, 2)];
    for (slot, a, b) in slots {
        let mut e = rir[a][b];
        if a == b {
            let mtt = g.mul(m, tt);
            let tc2 = g.mul(two, tc);
            e = g.add(e, mtt);
            e = g.add(e, tc2);
        }
        let tab = g.mul(t[a], t[b]);
        let mtab = g.mul(m, tab);
        let tacb = g.mul(t[a], c[b]);
        let catb = g.mul(c[a], t[b]);
        e = g.sub(e, mtab);
        e = g.sub(e, tacb);
        e = g.sub(e, catb);
        out[slot] = e;
    }
    for i in 0..3 {
        let mt = g.mul(m, t[i]);
        out[6 + i] = g.add(c[i], mt);
    }
    out[9] = m;
    out
}

/// The inertia matrix by the composite-rigid-body recursion, armature on the diagonal; `h[i][j]`.
pub fn composite_inertia(g: &mut Graph, motions: &[JointMotion], params: &LinkParameters) -> Vec<Vec<Id>> {
    let n = motions.len();
    let mut composite = params.links.clone();
    for j in (0..n.saturating_sub(1)).rev() {
        let m = &motions[j + 1];
        let r = m.matrix(g);
        let moved = change_parameters(g, &r, &m.p, &composite[j + 1]);
        for k in 0..10 {
            composite[j][k] = g.add(composite[j][k], moved[k]);
        }
    }
    let mut h = vec![vec![g.zero(); n]; n];
    for j in 0..n {
        let c = &composite[j];
        let z = g.zero();
        let (mut f, mut nn) = match motions[j].kind {
            JointKind::Revolute => {
                let fx = g.neg(c[7]);
                ([fx, c[6], z], [c[2], c[4], c[5]])
            }
            JointKind::Prismatic => {
                let ny = g.neg(c[6]);
                ([z, z, c[9]], [c[7], ny, z])
            }
        };
        let diag = match motions[j].kind {
            JointKind::Revolute => nn[2],
            JointKind::Prismatic => f[2],
        };
        h[j][j] = g.add(diag, params.drives[j][0]);
        for i in (0..j).rev() {
            let m = &motions[i + 1];
            let rf = m.forward(g, &f);
            let rn = m.forward(g, &nn);
            let pxrf = cross(g, &m.p, &rf);
            f = rf;
            nn = add3(g, &rn, &pxrf);
            h[i][j] = match motions[i].kind {
                JointKind::Revolute => nn[2],
                JointKind::Prismatic => f[2],
            };
            h[j][i] = h[i][j];
        }
    }
    h
}

/// Solves `H x = b` by an unrolled LDLᵀ factorization (`H` symmetric positive definite).
pub fn ldlt_solve(g: &mut Graph, h: &[Vec<Id>], b: &[Id]) -> Vec<Id> {
    let n = b.len();
    let mut l = vec![vec![g.zero(); n]; n];
    let mut d = vec![g.zero(); n];
    let mut dinv = vec![g.zero(); n];
    for j in 0..n {
        let mut dj = h[j][j];
        for k in 0..j {
            let x = g.mul(l[j][k], l[j][k]);
            let x = g.mul(x, d[k]);
            dj = g.sub(dj, x);
        }
        d[j] = dj;
        let one = g.one();
        dinv[j] = g.div(one, dj);
        for i in j + 1..n {
            let mut v = h[i][j];
            for k in 0..j {
                let x = g.mul(l[i][k], l[j][k]);
                let x = g.mul(x, d[k]);
                v = g.sub(v, x);
            }
            l[i][j] = g.mul(v, dinv[j]);
        }
    }
    let mut y = vec![g.zero(); n];
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            let x = g.mul(l[i][k], y[k]);
            v = g.sub(v, x);
        }
        y[i] = v;
    }
    let mut x = vec![g.zero(); n];
    for i in (0..n).rev() {
        let mut v = g.mul(y[i], dinv[i]);
        for k in i + 1..n {
            let t = g.mul(l[k][i], x[k]);
            v = g.sub(v, t);
        }
        x[i] = v;
    }
    x
}

/// A spatial motion or force vector in link coordinates: angular (or moment) part, linear (or force) part.
type Spatial = (V3, V3);

fn add_spatial(g: &mut Graph, a: &Spatial, b: &Spatial) -> Spatial {
    (add3(g, &a.0, &b.0), add3(g, &a.1, &b.1))
}

impl JointMotion {
    /// A motion vector of the previous link frame expressed in this one (`X m`).
    fn motion_back(&self, g: &mut Graph, m: &Spatial) -> Spatial {
        let wxp = cross(g, &m.0, &self.p);
        let v = add3(g, &m.1, &wxp);
        (self.back(g, &m.0), self.back(g, &v))
    }
    /// A force vector of this link frame expressed in the previous one (`Xᵀ f`).
    fn force_forward(&self, g: &mut Graph, f: &Spatial) -> Spatial {
        let rf = self.forward(g, &f.1);
        let rn = self.forward(g, &f.0);
        let pxrf = cross(g, &self.p, &rf);
        (add3(g, &rn, &pxrf), rf)
    }
    /// `S x` of the joint.
    fn axis_motion(&self, g: &mut Graph, x: Id) -> Spatial {
        let z = g.zero();
        match self.kind {
            JointKind::Revolute => ([z, z, x], [z, z, z]),
            JointKind::Prismatic => ([z, z, z], [z, z, x]),
        }
    }
}

/// The component of a wrench of a joint's own frame that is that joint's force: the moment about `z` (revolute)
/// or the force along `z` (prismatic).
fn joint_component(kind: JointKind, f: &Spatial) -> Id {
    match kind {
        JointKind::Revolute => f.0[2],
        JointKind::Prismatic => f.1[2],
    }
}

/// The unit axis of every joint carried down the chain: `axes[i][k − i]` is joint `i`'s `S_i` expressed in frame
/// `k ≥ i` (the velocity of link `k` for `q̇ = e_i`). A wrench `f` of frame `k` contributes `axes[i][k − i] · f` to
/// joint `i`'s force, without carrying `f` itself up the chain.
pub fn transported_axes(g: &mut Graph, motions: &[JointMotion]) -> Vec<Vec<(V3, V3)>> {
    let n = motions.len();
    (0..n)
        .map(|i| {
            let one = g.one();
            let mut axis = motions[i].axis_motion(g, one);
            let mut out = vec![axis];
            for m in &motions[i + 1..] {
                axis = m.motion_back(g, &axis);
                out.push(axis);
            }
            out
        })
        .collect()
}

/// `axis · f` of a transported axis and a wrench (moment with the angular part, force with the linear part).
pub fn project(g: &mut Graph, axis: &(V3, V3), f: &(V3, V3)) -> Id {
    let a = g.dot(&axis.0, &f.0);
    let b = g.dot(&axis.1, &f.1);
    g.add(a, b)
}

/// The Coriolis matrix `C(q, q̇)` column by column: column `j` is `C(q, q̇) e_j`, the Slotine–Li torque for the
/// reference velocity `e_j`, no reference acceleration and no gravity ([`coriolis_column`]). The Christoffel symbols
/// `c_ikl` of `C_ik(q, v) = Σ_l c_ikl v_l` are symmetric in `k, l`, so `C(q, v) w = C(q, w) v` (the recursion
/// computes the Christoffel `C`, see [`link_wrenches`]), and the column is also `C(q, e_j) q̇`: the recursion with the
/// velocity `e_j` and the reference velocity `q̇`, where every link's dense angular velocity is the reference one,
/// shared by all columns. The rows above `j` come from the accumulated wrench of link `j`, either projected on the
/// transported axes or carried on down the chain by the backward recursion. Each column is built the four ways and
/// the one that adds the fewest operations to the columns before it, once factored, is kept: on the PUMA 560 the
/// first three columns take the velocity `e_j`, the last four carry the wrench down (1309 operations, against 1367
/// with `q̇_r = e_j` and projections throughout); on the Panda 2451 against 2577.
pub fn coriolis_matrix(g: &mut Graph, motions: &[JointMotion], params: &LinkParameters, qd: &[Id]) -> Vec<Vec<Id>> {
    let n = motions.len();
    let axes = transported_axes(g, motions);
    let mut chosen: Vec<Id> = Vec::new();
    let mut c = vec![vec![g.zero(); n]; n];
    for j in 0..n {
        let mut best: Option<(usize, Vec<Id>)> = None;
        for (unit_velocity, carry) in [(false, false), (true, false), (false, true), (true, true)] {
            let form = ColumnForm { unit_velocity, carry };
            let column = coriolis_column(g, motions, params, &axes, qd, j, form);
            let with: Vec<Id> = chosen.iter().chain(&column).copied().collect();
            let factored = g.factor(&with);
            let cost = g.count(&factored).total;
            if best.as_ref().is_none_or(|(least, _)| cost < *least) {
                best = Some((cost, column));
            }
        }
        if let Some((_, column)) = best {
            for (i, &x) in column.iter().enumerate() {
                c[i][j] = x;
            }
            chosen.extend(column);
        }
    }
    c
}

/// How a column of the Coriolis matrix is built ([`coriolis_column`]).
#[derive(Debug, Clone, Copy)]
struct ColumnForm {
    /// The recursion with the velocity `e_j` and the reference velocity `q̇` (else `q̇` and `e_j`).
    unit_velocity: bool,
    /// The rows above `j` by the backward recursion carried on to joint 0 (else by projections on the transported
    /// axes).
    carry: bool,
}

/// Column `j` of the Coriolis matrix, `C(q, q̇) e_j`: the Slotine–Li recursion with the reference velocity `e_j`
/// and the velocity `qd`, or with the velocity `e_j` and the reference velocity `qd` (the same column, see
/// [`coriolis_matrix`]); no reference acceleration, no gravity. Its link wrenches vanish above link `j`, so the
/// backward recursion starts at the last link and gives the rows `i ≥ j`; the rows above take the accumulated wrench
/// of link `j` against joint `i`'s transported axis (`axes`, [`transported_axes`]), or the backward recursion
/// carried on with no further link wrenches.
fn coriolis_column(
    g: &mut Graph,
    motions: &[JointMotion],
    params: &LinkParameters,
    axes: &[Vec<(V3, V3)>],
    qd: &[Id],
    j: usize,
    form: ColumnForm,
) -> Vec<Id> {
    let n = motions.len();
    let zeros = vec![g.zero(); n];
    let mut unit = zeros.clone();
    unit[j] = g.one();
    let wrenches = if form.unit_velocity {
        link_wrenches(g, motions, params, &unit, qd, &zeros, None)
    } else {
        link_wrenches(g, motions, params, qd, &unit, &zeros, None)
    };
    let mut column = zeros;
    let mut acc = wrenches[n - 1];
    for k in (j..n).rev() {
        if k + 1 < n {
            let moved = motions[k + 1].force_forward(g, &acc);
            acc = add_spatial(g, &wrenches[k], &moved);
        }
        column[k] = joint_component(motions[k].kind, &acc);
    }
    if form.carry {
        for i in (0..j).rev() {
            acc = motions[i + 1].force_forward(g, &acc);
            column[i] = joint_component(motions[i].kind, &acc);
        }
    } else {
        for i in 0..j {
            column[i] = project(g, &axes[i][j - i], &acc);
        }
    }
    column
}

/// The total wrench (moment, force) at every joint frame: each link's wrench plus its child's carried into its
/// frame, the backward recursion of [`joint_forces`] with its intermediate results kept.
pub fn accumulated_wrenches(g: &mut Graph, motions: &[JointMotion], mut wrenches: Vec<(V3, V3)>) -> Vec<(V3, V3)> {
    for j in (0..motions.len().saturating_sub(1)).rev() {
        let moved = motions[j + 1].force_forward(g, &wrenches[j + 1]);
        wrenches[j] = add_spatial(g, &wrenches[j], &moved);
    }
    wrenches
}

/// A wrench of joint `j`'s frame expressed in the previous frame (`Xᵀ f`, `motion` the joint's motion).
pub fn wrench_to_parent(g: &mut Graph, motion: &JointMotion, f: &(V3, V3)) -> (V3, V3) {
    motion.force_forward(g, f)
}

/// The joint's force in a wrench of its own frame (the moment about `z`, or the force along `z`).
pub fn joint_force(motion: &JointMotion, f: &(V3, V3)) -> Id {
    joint_component(motion.kind, f)
}

/// `S ×* f` for the joint's unit axis `S` and a wrench `f` of its frame: `(z × n, z × f)` (revolute) or
/// `(z × f, 0)` (prismatic). `Xᵀ (S ×* f)` is the derivative of `Xᵀ f` with respect to the joint's position.
pub fn axis_cross_wrench(g: &mut Graph, motion: &JointMotion, f: &(V3, V3)) -> (V3, V3) {
    let z = g.zero();
    let turn = |g: &mut Graph, v: &V3| [g.neg(v[1]), v[0], z];
    match motion.kind {
        JointKind::Revolute => (turn(g, &f.0), turn(g, &f.1)),
        JointKind::Prismatic => (turn(g, &f.1), [z, z, z]),
    }
}
