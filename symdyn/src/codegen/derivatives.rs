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
//! `∂τ/∂q` and `∂τ/∂q̇` are the graph's forward-mode derivatives of the Newton–Euler inverse dynamics, one pass per
//! joint: folding keeps only the links a joint moves in the forward recursion (those from it on), and hash-consing
//! shares what the passes have in common (the kinematics, and the rotation's derivative, which is the rotated vector
//! turned by a quarter turn).

use super::builders::{self, JointMotion, JointSignals, LinkParameters};
use super::graph::{Graph, Id, Input, Node};

/// `m[i][j]` from columns `cols[j][i]`.
fn transpose(cols: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let rows = cols.first().map_or(0, Vec::len);
    (0..rows).map(|i| cols.iter().map(|c| c[i]).collect()).collect()
}

/// The expressions `outputs` with every input `i` for which `replace(i)` is `Some(x)` replaced by the node `x`
/// (rebuilt through the folding constructors, so the result is hash-consed with the rest of the graph).
fn substitute(g: &mut Graph, outputs: &[Id], replace: impl Fn(Input) -> Option<Id>) -> Vec<Id> {
    let order = g.schedule(outputs);
    let mut new: std::collections::HashMap<Id, Id> = std::collections::HashMap::with_capacity(order.len());
    for id in order {
        let value = match g.node(id) {
            Node::Const(_) => id,
            Node::Input(i) => replace(i).unwrap_or(id),
            Node::Add(a, b) => g.add(new[&a], new[&b]),
            Node::Sub(a, b) => g.sub(new[&a], new[&b]),
            Node::Mul(a, b) => g.mul(new[&a], new[&b]),
            Node::Div(a, b) => g.div(new[&a], new[&b]),
            Node::Neg(a) => g.neg(new[&a]),
            Node::Sin(a) => g.sin(new[&a]),
            Node::Cos(a) => g.cos(new[&a]),
            Node::Sqrt(a) => g.sqrt(new[&a]),
            Node::Sign(a) => g.sign(new[&a]),
        };
        new.insert(id, value);
    }
    outputs.iter().map(|o| new[o]).collect()
}

/// `(∂τ/∂q, ∂τ/∂q̇)` of the inverse dynamics with drive terms, `[i][j] = ∂τ_i/∂x_j`, at joint velocities `qd`
/// (inputs) and accelerations `qdd` (any nodes: the inputs `Qdd`, or the forward dynamics' result, which is then
/// held fixed: the derivative is the partial one at that `q̈`).
pub fn inverse_dynamics_derivatives(
    g: &mut Graph,
    motions: &[JointMotion],
    params: &LinkParameters,
    qd: &[Id],
    qdd: &[Id],
    gravity: [f64; 3],
) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
    let n = motions.len();
    let qdd_in: Vec<Id> = (0..n).map(|i| g.input(Input::Qdd(i))).collect();
    let signals = JointSignals { qd: qd.to_vec(), qdd: qdd_in.clone() };
    let rigid = builders::newton_euler(g, motions, params, &signals, Some(gravity));
    let drives = builders::drive_terms(g, params, qd, &qdd_in, qd);
    let tau: Vec<Id> = rigid.iter().zip(&drives).map(|(&a, &d)| g.add(a, d)).collect();
    let jac = |g: &mut Graph, make: fn(usize) -> Input| {
        let cols: Vec<Vec<Id>> = (0..n).map(|j| g.derivative(&tau, make(j))).collect();
        let m = transpose(&cols);
        if qdd == qdd_in.as_slice() {
            m
        } else {
            m.iter()
                .map(|row| {
                    substitute(g, row, |i| match i {
                        Input::Qdd(k) => Some(qdd[k]),
                        _ => None,
                    })
                })
                .collect()
        }
    };
    let dq = jac(g, Input::Q);
    let dqd = jac(g, Input::Qd);
    (dq, dqd)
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
