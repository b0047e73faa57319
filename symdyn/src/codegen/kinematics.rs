//! The kinematic functions built in the expression [`Graph`]: every link frame in the base frame, the tip frame, its
//! geometric Jacobian and `J̇ q̇`, by one forward recursion over the joint-frame chain.
//!
//! The recursion carries the rotation `R_j` and the origin `p_j` of joint frame `J_j` in the base frame:
//! `A_j = R_{j−1} X_j` (a numeric rotation, mostly exact zeros and ones, so most of it folds away), then
//! `R_j = A_j Rz(q_j)` — twelve products for a revolute joint, nothing for a prismatic one — and
//! `p_j = p_{j−1} + R_{j−1} t_j (+ q_j z_j)`. The axis of joint `j` is `z_j = A_j e_z`, through `p_j`. The link
//! frames of the description are `T(0 ← F_j) = T(0 ← J_j) T(J_j ← F_j)` with the fixed
//! [`JointFrame::from_link_rotation`] and translation, the tip `T(0 ← J_{n−1}) T(J_{n−1} ← F_{n−1}) · tool`: the
//! joint-frame chain is only the route, the poses are those of the description's frames.
//!
//! Jacobian columns: `[z_j × (p_tip − p_j); z_j]` (revolute), `[z_j; 0]` (prismatic); rows linear velocity of the
//! tip origin, then angular velocity, both in the base frame.
//!
//! `J̇ q̇` is the tip's acceleration at `q̈ = 0`, by the velocity-product recursion in the base frame (angular
//! velocity `ω`, angular acceleration `α`, acceleration `a` of the joint-frame origin):
//! `a_j = a_{j−1} + α_{j−1} × r_j + ω_{j−1} × (ω_{j−1} × r_j) [+ 2 ω_{j−1} × z_j q̇_j, prismatic]`, `r_j = p_j − p_{j−1}`;
//! `α_j = α_{j−1} + ω_{j−1} × z_j q̇_j`, `ω_j = ω_{j−1} + z_j q̇_j` (revolute). It reuses the rotations and
//! offsets of the pose and costs less than the other way, `Σ_k ∂(J q̇)/∂q_k q̇_k` by [`Graph::derivative`]
//! (PUMA 560: 216 against 356 operations; Panda: 306 against 1075; a unit test compares both).

use super::builders::{M3, V3, add3, cross, scale3, sub3};
use super::graph::{Graph, Id, Input};
use crate::kinematics::joint_frames::JointFrame;
use crate::kinematics::transform::Transform;
use crate::robot::JointKind;

/// The kinematic outputs of a chain.
#[derive(Debug, Clone)]
pub(crate) struct ChainKinematics {
    /// `T(0 ← F_j)` of every link as a homogeneous 4 × 4 matrix, row-major.
    pub(crate) link_poses: Vec<Vec<Vec<Id>>>,
    /// `T(0 ← tip)`, homogeneous 4 × 4.
    pub(crate) tip_pose: Vec<Vec<Id>>,
    /// The geometric Jacobian of the tip, 6 × n.
    pub(crate) tip_jacobian: Vec<Vec<Id>>,
    /// `J̇ q̇`, 6 entries.
    pub(crate) tip_jacobian_dot_qd: Vec<Id>,
}

/// `m v` for a node matrix and a numeric vector.
fn times_vector(g: &mut Graph, m: &M3, v: &[f64; 3]) -> V3 {
    std::array::from_fn(|i| {
        let terms: Vec<Id> = (0..3)
            .map(|k| {
                let c = g.constant(v[k]);
                g.mul(m[i][k], c)
            })
            .collect();
        g.sum(&terms)
    })
}

/// `m r` for a node matrix and a numeric rotation.
fn times_rotation(g: &mut Graph, m: &M3, r: &[[f64; 3]; 3]) -> M3 {
    let mut out = [[g.zero(); 3]; 3];
    for (j, col) in (0..3).map(|j| (j, [r[0][j], r[1][j], r[2][j]])) {
        let c = times_vector(g, m, &col);
        for i in 0..3 {
            out[i][j] = c[i];
        }
    }
    out
}

fn column(m: &M3, j: usize) -> V3 {
    [m[0][j], m[1][j], m[2][j]]
}

/// The homogeneous 4 × 4 matrix of a rotation and an origin.
fn homogeneous(g: &mut Graph, r: &M3, p: &V3) -> Vec<Vec<Id>> {
    let (zero, one) = (g.zero(), g.one());
    let mut rows: Vec<Vec<Id>> = (0..3).map(|i| vec![r[i][0], r[i][1], r[i][2], p[i]]).collect();
    rows.push(vec![zero, zero, zero, one]);
    rows
}

/// One joint frame in the base frame.
struct Placed {
    kind: JointKind,
    /// `R_j`.
    rotation: M3,
    /// `p_j`.
    origin: V3,
    /// `p_j − p_{j−1}`.
    offset: V3,
    /// `z_j`.
    axis: V3,
}

/// Builds the kinematic functions of `chain` (joint positions `Input::Q`, velocities `qd`) with the tip at `tool` in
/// the last link frame.
pub(crate) fn chain_kinematics(g: &mut Graph, chain: &[JointFrame], tool: &Transform, qd: &[Id]) -> ChainKinematics {
    let (zero, one) = (g.zero(), g.one());
    let mut rotation: M3 = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    let mut origin: V3 = [zero; 3];
    let mut placed: Vec<Placed> = Vec::with_capacity(chain.len());
    for (j, f) in chain.iter().enumerate() {
        let q = g.input(Input::Q(j));
        let a = times_rotation(g, &rotation, &f.rotation);
        let axis = column(&a, 2);
        let mut offset = times_vector(g, &rotation, &f.translation);
        let r = match f.kind {
            JointKind::Revolute => {
                let (s, c) = (g.sin(q), g.cos(q));
                let mut r = a;
                for i in 0..3 {
                    // Rz(q) mixes the first two columns.
                    let (x, y) = (a[i][0], a[i][1]);
                    let (xc, ys) = (g.mul(x, c), g.mul(y, s));
                    let (yc, xs) = (g.mul(y, c), g.mul(x, s));
                    r[i][0] = g.add(xc, ys);
                    r[i][1] = g.sub(yc, xs);
                }
                r
            }
            JointKind::Prismatic => {
                let moved = scale3(g, q, &axis);
                offset = add3(g, &offset, &moved);
                a
            }
        };
        origin = add3(g, &origin, &offset);
        rotation = r;
        placed.push(Placed { kind: f.kind, rotation: r, origin, offset, axis });
    }

    let link_poses: Vec<Vec<Vec<Id>>> = chain
        .iter()
        .zip(&placed)
        .map(|(f, p)| {
            let r = times_rotation(g, &p.rotation, &f.from_link_rotation);
            let shift = times_vector(g, &p.rotation, &f.from_link_translation);
            let o = add3(g, &p.origin, &shift);
            homogeneous(g, &r, &o)
        })
        .collect();

    // T(J_{n−1} ← tip) = T(J_{n−1} ← F_{n−1}) · tool, one numeric transform.
    let (last_frame, last) = match (chain.last(), placed.last()) {
        (Some(f), Some(p)) => (f, p),
        _ => {
            let identity = homogeneous(g, &rotation, &origin);
            return ChainKinematics {
                link_poses,
                tip_pose: identity,
                tip_jacobian: vec![Vec::new(); 6],
                tip_jacobian_dot_qd: vec![zero; 6],
            };
        }
    };
    let to_tip = Transform { rotation: last_frame.from_link_rotation, translation: last_frame.from_link_translation }
        .compose(tool);
    let tip_rotation = times_rotation(g, &last.rotation, &to_tip.rotation);
    let tip_offset = times_vector(g, &last.rotation, &to_tip.translation);
    let tip = add3(g, &last.origin, &tip_offset);
    let tip_pose = homogeneous(g, &tip_rotation, &tip);

    let mut tip_jacobian: Vec<Vec<Id>> = (0..6).map(|_| Vec::with_capacity(chain.len())).collect();
    for p in &placed {
        let col: [Id; 6] = match p.kind {
            JointKind::Revolute => {
                let r = sub3(g, &tip, &p.origin);
                let v = cross(g, &p.axis, &r);
                [v[0], v[1], v[2], p.axis[0], p.axis[1], p.axis[2]]
            }
            JointKind::Prismatic => [p.axis[0], p.axis[1], p.axis[2], zero, zero, zero],
        };
        for (row, x) in tip_jacobian.iter_mut().zip(col) {
            row.push(x);
        }
    }

    // J̇ q̇: the velocity-product recursion (module docs).
    let (mut omega, mut alpha, mut acc) = ([zero; 3], [zero; 3], [zero; 3]);
    let transport = |g: &mut Graph, acc: &V3, omega: &V3, alpha: &V3, r: &V3| {
        let tangential = cross(g, alpha, r);
        let u = cross(g, omega, r);
        let centripetal = cross(g, omega, &u);
        let a = add3(g, acc, &tangential);
        add3(g, &a, &centripetal)
    };
    for (p, &qd_j) in placed.iter().zip(qd) {
        acc = transport(g, &acc, &omega, &alpha, &p.offset);
        let w = scale3(g, qd_j, &p.axis);
        let coriolis = cross(g, &omega, &w);
        match p.kind {
            JointKind::Revolute => {
                alpha = add3(g, &alpha, &coriolis);
                omega = add3(g, &omega, &w);
            }
            JointKind::Prismatic => {
                let twice = add3(g, &coriolis, &coriolis);
                acc = add3(g, &acc, &twice);
            }
        }
    }
    acc = transport(g, &acc, &omega, &alpha, &tip_offset);
    let tip_jacobian_dot_qd = vec![acc[0], acc[1], acc[2], alpha[0], alpha[1], alpha[2]];

    ChainKinematics { link_poses, tip_pose, tip_jacobian, tip_jacobian_dot_qd }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::NumericModel;
    use crate::kinematics::joint_frames::joint_frame_chain;
    use crate::robot::Robot;

    /// `J̇ q̇` the other way, `Σ_k ∂(J q̇)/∂q_k q̇_k` by [`Graph::derivative`]: the recursion gives the same values at
    /// fewer operations.
    #[test]
    fn the_velocity_product_recursion_equals_the_derivative_of_j_qd_and_costs_less() {
        for name in ["puma560", "panda", "scara"] {
            let (robot, _) = Robot::load(name, None, None).unwrap();
            let model = NumericModel::new(&robot).unwrap();
            let chain = joint_frame_chain(&model, &robot);
            let n = chain.len();
            let mut g = Graph::new();
            let qd: Vec<Id> = (0..n).map(|i| g.input(Input::Qd(i))).collect();
            let kin = chain_kinematics(&mut g, &chain, &robot.tool, &qd);
            let jqd: Vec<Id> = kin.tip_jacobian.iter().map(|row| g.dot(row, &qd)).collect();
            let mut by_derivative = vec![g.zero(); 6];
            for k in 0..n {
                let d = g.derivative(&jqd, Input::Q(k));
                for (acc, dk) in by_derivative.iter_mut().zip(d) {
                    let t = g.mul(dk, qd[k]);
                    *acc = g.add(*acc, t);
                }
            }
            let value = |i: Input| match i {
                Input::Q(k) => 0.3 + 0.2 * k as f64,
                Input::Qd(k) => 0.7 - 0.3 * k as f64,
                _ => 0.0,
            };
            let (a, b) = (g.eval(&kin.tip_jacobian_dot_qd, &value), g.eval(&by_derivative, &value));
            let scale = b.iter().map(|x| x.abs()).fold(1.0, f64::max);
            assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 1e-12 * scale), "{name}: {a:?} vs {b:?}");
            let (recursion, derivative) = (g.count(&kin.tip_jacobian_dot_qd), g.count(&by_derivative));
            eprintln!("{name}: recursion {} derivative {}", recursion.total, derivative.total);
            assert!(recursion.total < derivative.total, "{name}: {recursion:?} vs {derivative:?}");
        }
    }
}
