//! The joint frames of a chain and standard parameters moved between frames: for every joint a frame `J_j` with its
//! origin on the joint axis and its z axis along it, fixed in link `j` (see [`crate::params::grouping`] for why the
//! base parameters are grouped there), the symbolic change of frame of the 10 standard parameters of a body, and the
//! chain of joint frames at the description's geometry ([`joint_frame_chain`]) that the generated Newton–Euler code
//! runs on.

use super::transform::{IDENTITY_ROTATION, Rotation, frame_with_z, matmul, rot_x, rot_z, transpose};
use crate::dynamics::StandardModel;
use crate::expr::{Env, Poly, Var, VarKind};
use crate::robot::{DhConvention, Geom, JointGeometry, JointKind, Robot};

/// A rigid change of frame `x_new = r · x_old + t` with an exact numeric rotation and a symbolic translation.
#[derive(Debug, Clone)]
pub(crate) struct Change {
    pub(crate) r: Rotation,
    pub(crate) t: [Poly; 3],
}

fn rotate(r: &[[f64; 3]; 3], v: &[Poly; 3]) -> [Poly; 3] {
    std::array::from_fn(|i| v[0].scale(r[i][0]).add(&v[1].scale(r[i][1])).add(&v[2].scale(r[i][2])))
}

impl Change {
    pub(crate) fn identity() -> Change {
        Change { r: IDENTITY_ROTATION, t: [Poly::zero(), Poly::zero(), Poly::zero()] }
    }
    pub(crate) fn rotation(r: [[f64; 3]; 3]) -> Change {
        Change { r, t: [Poly::zero(), Poly::zero(), Poly::zero()] }
    }
    pub(crate) fn translation(t: [Poly; 3]) -> Change {
        Change { r: IDENTITY_ROTATION, t }
    }
    /// `self ∘ other`: apply `other` first.
    pub(crate) fn then_after(&self, other: &Change) -> Change {
        let t = rotate(&self.r, &other.t);
        Change { r: matmul(&self.r, &other.r), t: std::array::from_fn(|i| t[i].add(&self.t[i])) }
    }
    pub(crate) fn inverse(&self) -> Change {
        let rt = transpose(&self.r);
        let t = rotate(&rt, &self.t);
        Change { r: rt, t: std::array::from_fn(|i| t[i].scale(-1.0)) }
    }
}

/// The 10 standard parameters of a body expressed in a new frame, `x_new = r x + t`:
/// `m' = m`, `mc' = r mc + m t`, `I' = r I rᵀ + m(|t|² 1 − t tᵀ) + 2 (t·c') 1 − t c'ᵀ − c' tᵀ` with `c' = r mc`.
pub(crate) fn change_parameters(x: &Change, p: &[Poly; 10]) -> [Poly; 10] {
    let inertia = [[&p[0], &p[1], &p[2]], [&p[1], &p[3], &p[4]], [&p[2], &p[4], &p[5]]];
    let r = &x.r;
    // r I rᵀ
    let rir = |a: usize, b: usize| {
        let mut s = Poly::zero();
        for k in 0..3 {
            for l in 0..3 {
                let c = r[a][k] * r[b][l];
                if c != 0.0 {
                    s = s.add_scaled(inertia[k][l], c);
                }
            }
        }
        s
    };
    let mc = [p[6].clone(), p[7].clone(), p[8].clone()];
    let c = rotate(r, &mc);
    let m = &p[9];
    let t = &x.t;
    let tt = t[0].mul(&t[0]).add(&t[1].mul(&t[1])).add(&t[2].mul(&t[2]));
    let tc = t[0].mul(&c[0]).add(&t[1].mul(&c[1])).add(&t[2].mul(&c[2]));
    let entry = |a: usize, b: usize| {
        let mut e = rir(a, b);
        if a == b {
            e = e.add(&m.mul(&tt)).add(&tc.scale(2.0));
        }
        e.sub(&m.mul(&t[a].mul(&t[b]))).sub(&t[a].mul(&c[b])).sub(&c[a].mul(&t[b]))
    };
    [
        entry(0, 0),
        entry(0, 1),
        entry(0, 2),
        entry(1, 1),
        entry(1, 2),
        entry(2, 2),
        c[0].add(&m.mul(&t[0])),
        c[1].add(&m.mul(&t[1])),
        c[2].add(&m.mul(&t[2])),
        m.clone(),
    ]
}

/// The symbols of a model, looked up by name.
pub(crate) struct SymbolLookup<'a>(pub(crate) &'a [String]);

impl SymbolLookup<'_> {
    pub(crate) fn poly(&self, g: &Geom) -> Poly {
        match &g.symbol {
            Some(name) => match self.0.iter().position(|n| n == name) {
                Some(k) => Poly::var(Var::symbol(k)),
                None => Poly::constant(g.value),
            },
            None => Poly::constant(g.value),
        }
    }
}

/// `T(J_j ← F_j)`: link frame to joint frame, and `T(F_{j−1} ← J_j)` at `q_j = 0`.
pub(crate) fn joint_frames(robot: &Robot, j: usize, sym: &SymbolLookup) -> (Change, Change) {
    let joint = &robot.joints[j];
    let zero = Poly::zero;
    match &joint.geometry {
        JointGeometry::Dh { convention: DhConvention::Standard, a, alpha, d, theta } => {
            let a = sym.poly(a);
            match joint.kind {
                JointKind::Revolute => (
                    Change { r: rot_x(alpha.value), t: [a, zero(), sym.poly(d)] },
                    Change::rotation(rot_z(theta.value)),
                ),
                JointKind::Prismatic => (
                    Change { r: rot_x(alpha.value), t: [a, zero(), zero()] },
                    Change { r: rot_z(theta.value), t: [zero(), zero(), sym.poly(d)] },
                ),
            }
        }
        JointGeometry::Dh { convention: DhConvention::Modified, a, alpha, d, theta } => {
            // F_{j−1} ← F_j(0) = Rx(α) Tx(a) Rz(θ) Tz(d)
            let tx = Change::translation([sym.poly(a), zero(), zero()]);
            let tz = Change::translation([zero(), zero(), sym.poly(d)]);
            let parent = Change::rotation(rot_x(alpha.value))
                .then_after(&tx)
                .then_after(&Change::rotation(rot_z(theta.value)))
                .then_after(&tz);
            (Change::identity(), parent)
        }
        JointGeometry::Frame { origin, axis } => {
            let a = frame_with_z(*axis);
            let o = Change { r: origin.rotation, t: std::array::from_fn(|i| Poly::constant(origin.translation[i])) };
            (Change::rotation(transpose(&a)), o.then_after(&Change::rotation(a)))
        }
    }
}

/// One link of the joint-frame chain at the description's geometry (see [`joint_frame_chain`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFrame {
    /// Rotation of `X_j = T(J_{j−1} ← J_j(q_j = 0))`.
    pub rotation: [[f64; 3]; 3],
    /// Translation of `X_j`.
    pub translation: [f64; 3],
    /// Rotation of `T(J_j ← F_j)`: link frame to joint frame.
    pub from_link_rotation: [[f64; 3]; 3],
    /// Translation of `T(J_j ← F_j)`.
    pub from_link_translation: [f64; 3],
    /// Revolute (`Rz(q)` after `X_j`) or prismatic (`Tz(q)`).
    pub kind: JointKind,
}

/// The chain of joint frames `J_j` of the grouping, evaluated at the description's geometry: the motion of joint `j`
/// is `T(J_{j−1} ← J_j(q)) = X_j · Rz(q_j)` (revolute) or `X_j · Tz(q_j)` (prismatic), `J_{−1}` being the base frame.
/// The closed-form base parameters of [`group_parameters`](crate::params::grouping::group_parameters) are standard parameters of links in these frames, so a
/// Newton–Euler recursion over this chain with those parameters reproduces the model.
pub fn joint_frame_chain(model: &impl StandardModel, robot: &Robot) -> Vec<JointFrame> {
    let sym = SymbolLookup(&model.symbols().names);
    let env = Env::new().with(VarKind::Symbol, &model.symbols().values);
    let frames: Vec<(Change, Change)> = (0..robot.dof()).map(|j| joint_frames(robot, j, &sym)).collect();
    let value = |t: &[Poly; 3]| -> [f64; 3] { std::array::from_fn(|i| t[i].eval(&env)) };
    (0..robot.dof())
        .map(|j| {
            let x = if j == 0 { frames[0].1.clone() } else { frames[j - 1].0.then_after(&frames[j].1) };
            JointFrame {
                rotation: x.r,
                translation: value(&x.t),
                from_link_rotation: frames[j].0.r,
                from_link_translation: value(&frames[j].0.t),
                kind: robot.joints[j].kind,
            }
        })
        .collect()
}
