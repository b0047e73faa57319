//! The partial derivatives of the inverse and forward dynamics built in the expression [`Graph`]: `∂τ/∂q`,
//! `∂τ/∂q̇` of the inverse dynamics, and `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ = H⁻¹` of the forward dynamics.
//!
//! The forward-dynamics derivatives follow from differentiating `τ = ID(q, q̇, FD(q, q̇, τ))`: `∂q̈/∂x =
//! −H⁻¹ ∂ID/∂x` at `q̈ = FD(q, q̇, τ)` for `x = q, q̇`, and `∂q̈/∂τ = H⁻¹`. `H⁻¹` comes from the same unrolled LDLᵀ as
//! the forward dynamics, solved for the identity's columns (the graph shares the factorization).
//!
//! The Coulomb term `Fc sign(q̇)` is differentiated as the exact sign: its derivative is 0 wherever `q̇_j ≠ 0`
//! (at `q̇_j = 0` the torque jumps and no derivative exists; the functions return the same expression there).
//!
//! `∂τ/∂q` and `∂τ/∂q̇` are formed in both modes of the graph's automatic differentiation and the cheaper is kept.
//! Forward mode takes one pass per `q_j` and one per `q̇_j`: folding keeps only the links from `j` on, hash-consing
//! shares the kinematics and the rotation's derivative (the rotated vector turned by a quarter turn), and the
//! derivative wrench carried back to joint `j` gives the rows above by projection on the transported axes. Reverse
//! mode takes one pass per joint torque for all of `q` and `q̇` at once; there a product with `sin q_k` or `cos q_k`
//! hands its adjoint to `q_k` directly, grouped by adjoint, so that a rotation's derivative is again its other
//! output. Reverse mode is the cheaper (PUMA 560: 2714 against 2893 forward, Panda: 4253 against 5346, the
//! three-joint PUMA: 432 against 438).

use super::builders::{self, JointMotion, JointSignals, LinkParameters, V3};
use super::graph::{Graph, Id, Input, Node};

/// The expressions `outputs` with every input `i` for which `replace(i)` is `Some(x)` replaced by the node `x`
/// (rebuilt through the folding constructors, so the result is hash-consed with the rest of the graph).
fn substitute(g: &mut Graph, outputs: &[Id], replace: impl Fn(Input) -> Option<Id>) -> Vec<Id> {
    let order = g.schedule(outputs);
    let mut new: std::collections::HashMap<Id, Id> = std::collections::HashMap::with_capacity(order.len());
    for id in order {
        let value = match g.node(id) {
            Node::Input(i) => replace(i).unwrap_or(id),
            _ => g.rebuild(id, |a| new[&a]),
        };
        new.insert(id, value);
    }
    outputs.iter().map(|o| new[o]).collect()
}

/// A node's derivative's share of an input's adjoint: `adjoint · (± partner)`.
type Term = (Id, bool, Id);

/// The gradient of `output` with respect to the inputs `wrt`, by reverse accumulation over its schedule.
///
/// A product `t · u` passes its adjoint `a` on to `t` as the term `a · u`, and a node's terms are summed grouped by
/// their adjoint (`a · (u + v)` for `a · u + a · v`) once all its users are done. With `t = sin q` or `cos q` the
/// term goes to `q` itself, as `a · (∂t/∂q) u`: a rotation `(c u₀ + s u₁, c u₁ − s u₀)` thereby gives
/// `a · (c u₁ − s u₀)`, its own other output, as the derivative's factor (what forward mode gets from the quarter
/// turn) instead of carrying `a u₀, a u₁` to `c` and `s`.
fn gradient(g: &mut Graph, output: Id, wrt: &[Input]) -> Vec<Id> {
    use std::collections::{HashMap, HashSet};
    let order = g.schedule(&[output]);
    // The nodes that depend on an input of `wrt`: only they need adjoints.
    let mut active: HashSet<Id> = HashSet::new();
    for &id in &order {
        let on = match g.node(id) {
            Node::Const(_) => false,
            Node::Input(i) => wrt.contains(&i),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                active.contains(&a) || active.contains(&b)
            }
            Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) => active.contains(&a),
        };
        if on {
            active.insert(id);
        }
    }
    // `sin q` or `cos q` of an input `q` of `wrt`: (q, the derivative's sign, the partner function).
    let trig = |g: &Graph, t: Id| -> Option<(Input, bool, Id)> {
        let (x, positive) = match g.node(t) {
            Node::Sin(x) => (x, true),
            Node::Cos(x) => (x, false),
            _ => return None,
        };
        match g.node(x) {
            Node::Input(i) if wrt.contains(&i) => Some((i, positive, x)),
            _ => None,
        }
    };
    let mut adj: HashMap<Id, Id> = HashMap::new();
    adj.insert(output, g.one());
    let mut terms: HashMap<Input, Vec<Term>> = HashMap::new();
    let mut inputs: HashMap<Input, Id> = HashMap::new();
    let acc = |g: &mut Graph, adj: &mut HashMap<Id, Id>, x: Id, v: Id| {
        if g.is_zero(v) || !active.contains(&x) {
            return;
        }
        let new = match adj.get(&x) {
            Some(&a) => g.add(a, v),
            None => v,
        };
        adj.insert(x, new);
    };
    let mut pending: HashMap<Id, Vec<(Id, Id)>> = HashMap::new();
    for &id in order.iter().rev() {
        if let Some(list) = pending.remove(&id) {
            for (a, us) in grouped(list) {
                let s = g.sum(&us);
                let v = g.mul(a, s);
                acc(g, &mut adj, id, v);
            }
        }
        let Some(&a_id) = adj.get(&id) else { continue };
        match g.node(id) {
            Node::Const(_) | Node::Sign(_) => {}
            Node::Input(i) => {
                inputs.insert(i, a_id);
            }
            Node::Add(a, b) => {
                acc(g, &mut adj, a, a_id);
                acc(g, &mut adj, b, a_id);
            }
            Node::Sub(a, b) => {
                acc(g, &mut adj, a, a_id);
                let m = g.neg(a_id);
                acc(g, &mut adj, b, m);
            }
            Node::Mul(a, b) => {
                for (t, u) in [(a, b), (b, a)] {
                    if let Some((q, positive, x)) = trig(g, t) {
                        // ∂(sin x)/∂x = cos x, ∂(cos x)/∂x = −sin x.
                        let dt = if positive { g.cos(x) } else { g.sin(x) };
                        let partner = g.mul(dt, u);
                        terms.entry(q).or_default().push((a_id, positive, partner));
                    } else if active.contains(&t) {
                        pending.entry(t).or_default().push((a_id, u));
                    }
                }
            }
            Node::Div(a, b) => {
                let x = g.div(a_id, b);
                acc(g, &mut adj, a, x);
                let q = g.div(id, b);
                let y = g.mul(a_id, q);
                let y = g.neg(y);
                acc(g, &mut adj, b, y);
            }
            Node::Neg(a) => {
                let m = g.neg(a_id);
                acc(g, &mut adj, a, m);
            }
            Node::Sin(a) | Node::Cos(a) => {
                // The adjoint from users other than products.
                let positive = matches!(g.node(id), Node::Sin(_));
                let dt = if positive { g.cos(a) } else { g.sin(a) };
                match g.node(a) {
                    Node::Input(q) if trig(g, id).is_some() => {
                        terms.entry(q).or_default().push((a_id, positive, dt));
                    }
                    _ => {
                        let x = g.mul(a_id, dt);
                        let x = if positive { x } else { g.neg(x) };
                        acc(g, &mut adj, a, x);
                    }
                }
            }
            Node::Sqrt(a) => {
                let two = g.constant(2.0);
                let d = g.mul(two, id);
                let x = g.div(a_id, d);
                acc(g, &mut adj, a, x);
            }
        }
    }
    let zero = g.zero();
    wrt.iter()
        .map(|i| {
            let mut total = inputs.get(i).copied().unwrap_or(zero);
            // Grouped by adjoint, in the order of first appearance.
            let list = terms.remove(i).unwrap_or_default();
            for (a, parts) in grouped(list.into_iter().map(|(a, positive, partner)| (a, (positive, partner)))) {
                let pos: Vec<Id> = parts.iter().filter(|p| p.0).map(|p| p.1).collect();
                let neg: Vec<Id> = parts.iter().filter(|p| !p.0).map(|p| p.1).collect();
                let (p, m) = (g.sum(&pos), g.sum(&neg));
                let inner = g.sub(p, m);
                let t = g.mul(a, inner);
                total = g.add(total, t);
            }
            total
        })
        .collect()
}

/// `(adjoint, item)` pairs grouped by adjoint, in the order of each adjoint's first appearance.
fn grouped<T>(list: impl IntoIterator<Item = (Id, T)>) -> Vec<(Id, Vec<T>)> {
    let mut groups: Vec<(Id, Vec<T>)> = Vec::new();
    for (a, item) in list {
        match groups.iter_mut().find(|(x, _)| *x == a) {
            Some((_, v)) => v.push(item),
            None => groups.push((a, vec![item])),
        }
    }
    groups
}

/// A joint's derivative column of `∂τ/∂x` (`x = q` or `q̇`, `wrt` = `x_j`) by forward mode: the link wrenches'
/// derivatives (nonzero from link `j` on) carried back to joint `j` give the rows `i ≥ j`; the accumulated derivative
/// `g` at joint `j`, with `S_j ×* f_j` added for `x = q` (the derivative of the joint's own transform applied to the
/// total wrench `f_j` there), gives the rows above as `∂τ_i/∂x_j = (S_i in frame j) · g`. The drive terms'
/// derivative is added.
struct ForwardColumns<'a> {
    motions: &'a [JointMotion],
    /// The link wrenches, flattened (moment, force) per link.
    wrenches: Vec<Id>,
    /// The total wrench at every joint frame.
    totals: Vec<(V3, V3)>,
    /// [`builders::transported_axes`].
    axes: Vec<Vec<(V3, V3)>>,
    drives: Vec<Id>,
}

impl ForwardColumns<'_> {
    fn column(&self, g: &mut Graph, j: usize, wrt: Input) -> Vec<Id> {
        let n = self.motions.len();
        let d = g.derivative(&self.wrenches, wrt);
        let dw: Vec<(V3, V3)> = (0..n)
            .map(|k| ([d[6 * k], d[6 * k + 1], d[6 * k + 2]], [d[6 * k + 3], d[6 * k + 4], d[6 * k + 5]]))
            .collect();
        let mut col = g.derivative(&self.drives, wrt);
        let mut acc = dw[n - 1];
        for k in (j..n).rev() {
            if k + 1 < n {
                let moved = builders::wrench_to_parent(g, &self.motions[k + 1], &acc);
                acc = add_wrench(g, &dw[k], &moved);
            }
            let t = builders::joint_force(&self.motions[k], &acc);
            col[k] = g.add(col[k], t);
        }
        if matches!(wrt, Input::Q(_)) {
            let turn = builders::axis_cross_wrench(g, &self.motions[j], &self.totals[j]);
            acc = add_wrench(g, &acc, &turn);
        }
        for i in 0..j {
            let t = builders::project(g, &self.axes[i][j - i], &acc);
            col[i] = g.add(col[i], t);
        }
        col
    }
}

fn add_wrench(g: &mut Graph, a: &(V3, V3), b: &(V3, V3)) -> (V3, V3) {
    (builders::add3(g, &a.0, &b.0), builders::add3(g, &a.1, &b.1))
}

/// `(∂τ/∂q, ∂τ/∂q̇)` of the inverse dynamics with drive terms, `[i][j] = ∂τ_i/∂x_j`, at joint velocities `qd`
/// (inputs) and the input accelerations `Qdd` ([`at_accelerations`] moves them to other accelerations).
///
/// Both are formed, and the one that takes fewer operations once factored is kept: forward mode
/// ([`ForwardColumns`], one pass per `q_j` and one per `q̇_j`, each through the links from `j` on) and reverse mode
/// ([`gradient`], one pass per joint torque for all of `q` and `q̇` at once, through the links from the torque's
/// joint on and the kinematics of all). Reverse mode wins on every built-in robot (by a few operations on the
/// three-joint arm, where forward mode won before the adjoint terms were grouped); forward mode is the fallback.
/// (Forward columns for the first joints and reverse rows for the others never win: the two halves share little.)
pub fn inverse_dynamics_derivatives(
    g: &mut Graph,
    motions: &[JointMotion],
    params: &LinkParameters,
    qd: &[Id],
    gravity: [f64; 3],
) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
    let n = motions.len();
    let qdd_in: Vec<Id> = (0..n).map(|i| g.input(Input::Qdd(i))).collect();
    let signals = JointSignals { qd: qd.to_vec(), qdd: qdd_in.clone() };
    let rigid = builders::newton_euler(g, motions, params, &signals, Some(gravity));
    let drives = builders::drive_terms(g, params, qd, &qdd_in, qd);
    let tau: Vec<Id> = rigid.iter().zip(&drives).map(|(&a, &d)| g.add(a, d)).collect();
    // The same link wrenches as the Newton–Euler recursion's (shared nodes).
    let link = builders::link_wrenches(g, motions, params, qd, qd, &qdd_in, Some(gravity));
    let forward = ForwardColumns {
        motions,
        wrenches: link.iter().flat_map(|(m, f)| [m[0], m[1], m[2], f[0], f[1], f[2]]).collect(),
        totals: builders::accumulated_wrenches(g, motions, link),
        axes: builders::transported_axes(g, motions),
        drives,
    };
    let zero = g.zero();
    let mut forward_mode = (vec![vec![zero; n]; n], vec![vec![zero; n]; n]);
    for j in 0..n {
        let a = forward.column(g, j, Input::Q(j));
        let b = forward.column(g, j, Input::Qd(j));
        for i in 0..n {
            forward_mode.0[i][j] = a[i];
            forward_mode.1[i][j] = b[i];
        }
    }
    let wrt: Vec<Input> = (0..n).map(Input::Q).chain((0..n).map(Input::Qd)).collect();
    let rows: Vec<Vec<Id>> = (0..n).map(|i| gradient(g, tau[i], &wrt)).collect();
    let reverse_mode: (Vec<Vec<Id>>, Vec<Vec<Id>>) =
        (rows.iter().map(|r| r[..n].to_vec()).collect(), rows.iter().map(|r| r[n..].to_vec()).collect());
    let mut cost = |m: &(Vec<Vec<Id>>, Vec<Vec<Id>>)| {
        let all: Vec<Id> = m.0.iter().chain(&m.1).flatten().copied().collect();
        let factored = g.factor(&all);
        g.count(&factored).total
    };
    if cost(&reverse_mode) <= cost(&forward_mode) { reverse_mode } else { forward_mode }
}

/// The matrix `m` of expressions in the input accelerations `Qdd` with those replaced by the nodes `qdd` (the
/// forward dynamics' result, held fixed: the derivative stays the partial one at that `q̈`).
pub fn at_accelerations(g: &mut Graph, m: &[Vec<Id>], qdd: &[Id]) -> Vec<Vec<Id>> {
    m.iter()
        .map(|row| {
            substitute(g, row, |i| match i {
                Input::Qdd(k) => Some(qdd[k]),
                _ => None,
            })
        })
        .collect()
}

/// `H⁻¹` by the unrolled LDLᵀ of [`builders::ldlt_solve`] solved for the identity's columns; only the lower
/// triangle is solved for, the upper one is its mirror.
pub fn inverse_inertia(g: &mut Graph, h: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let n = h.len();
    let (zero, one) = (g.zero(), g.one());
    let cols: Vec<Vec<Id>> = (0..n)
        .map(|j| {
            let mut e = vec![zero; n];
            e[j] = one;
            builders::ldlt_solve(g, h, &e)
        })
        .collect();
    (0..n).map(|i| (0..n).map(|j| if i >= j { cols[j][i] } else { cols[i][j] }).collect()).collect()
}

/// `(∂q̈/∂q, ∂q̈/∂q̇)` from the inverse dynamics' derivatives at `q̈ = FD(q, q̇, τ)` and `H⁻¹`: `−H⁻¹ ∂τ/∂x`.
pub fn forward_dynamics_derivatives(
    g: &mut Graph,
    hinv: &[Vec<Id>],
    dtau_dq: &[Vec<Id>],
    dtau_dqd: &[Vec<Id>],
) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
    let n = hinv.len();
    let times = |g: &mut Graph, m: &[Vec<Id>]| -> Vec<Vec<Id>> {
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let col: Vec<Id> = (0..n).map(|k| m[k][j]).collect();
                        let p = g.dot(&hinv[i], &col);
                        g.neg(p)
                    })
                    .collect()
            })
            .collect()
    };
    let dq = times(g, dtau_dq);
    let dqd = times(g, dtau_dqd);
    (dq, dqd)
}
