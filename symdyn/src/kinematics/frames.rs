//! Numeric frames of a description: the transform of each joint at a position, the joint axes, the link frames in
//! the base frame, the tip frame and its geometric Jacobian, and a joint's transform rewritten as a general frame
//! (what locking a joint folds into the next).
//! Exact (0, ±1) where the description's angles are multiples of π/2.

use super::transform::exact_sin_cos;
use super::transform::{Transform, axis_rotation};
use crate::robot::{DhConvention, Joint, JointGeometry, JointKind, Robot};

/// The numeric transform from the previous link frame to link frame `i` at joint position `q`.
pub fn joint_transform(robot: &Robot, i: usize, q: f64) -> Transform {
    let joint = &robot.joints[i];
    match &joint.geometry {
        JointGeometry::Dh { convention, a, alpha, d, theta } => {
            let (th, dd) = match joint.kind {
                JointKind::Revolute => (theta.value + q, d.value),
                JointKind::Prismatic => (theta.value, d.value + q),
            };
            match convention {
                DhConvention::Standard => Transform::rot_z(th)
                    .compose(&Transform::translation([0.0, 0.0, dd]))
                    .compose(&Transform::translation([a.value, 0.0, 0.0]))
                    .compose(&Transform::rot_x(alpha.value)),
                DhConvention::Modified => Transform::rot_x(alpha.value)
                    .compose(&Transform::translation([a.value, 0.0, 0.0]))
                    .compose(&Transform::rot_z(th))
                    .compose(&Transform::translation([0.0, 0.0, dd])),
            }
        }
        JointGeometry::Frame { origin, axis } => {
            let motion = match joint.kind {
                JointKind::Revolute => {
                    let (s, c) = exact_sin_cos(q);
                    Transform::rotation(axis_rotation(*axis, s, c))
                }
                JointKind::Prismatic => Transform::translation([axis[0] * q, axis[1] * q, axis[2] * q]),
            };
            origin.compose(&motion)
        }
    }
}

/// The joint axis of joint `i` expressed in the *previous* link frame, and the point where it passes, at `q`:
/// what the numeric Newton–Euler recursion projects on.
///
/// For standard DH the axis is `z(i-1)` through the origin of frame `i-1`; for modified DH and general frames it is
/// the axis of frame `i` (after the fixed part of the transform).
pub fn joint_axis_in_parent(robot: &Robot, i: usize, q: f64) -> ([f64; 3], [f64; 3]) {
    let joint = &robot.joints[i];
    match &joint.geometry {
        JointGeometry::Dh { convention: DhConvention::Standard, .. } => ([0.0, 0.0, 1.0], [0.0; 3]),
        JointGeometry::Dh { convention: DhConvention::Modified, a, alpha, .. } => {
            let (sa, ca) = exact_sin_cos(alpha.value);
            ([0.0, -sa, ca], [a.value, 0.0, 0.0])
        }
        JointGeometry::Frame { origin, axis } => {
            let _ = q;
            let mut w = [0.0; 3];
            for (r, wr) in w.iter_mut().enumerate() {
                *wr = (0..3).map(|k| origin.rotation[r][k] * axis[k]).sum();
            }
            (w, origin.translation)
        }
    }
}

/// The transforms from the base frame to every link frame at the joint positions `q`.
pub fn link_frames(robot: &Robot, q: &[f64]) -> Vec<Transform> {
    let mut frames = Vec::with_capacity(robot.dof());
    let mut t = Transform::IDENTITY;
    for (i, &qi) in q.iter().enumerate().take(robot.dof()) {
        t = t.compose(&joint_transform(robot, i, qi));
        frames.push(t);
    }
    frames
}

/// The transform from the base frame to the tip frame at `q`: the last link frame composed with [`Robot::tool`].
pub fn tip_frame(robot: &Robot, q: &[f64]) -> Transform {
    tip_of(robot, &link_frames(robot, q))
}

/// The tip frame from the link frames: the last one composed with [`Robot::tool`].
fn tip_of(robot: &Robot, frames: &[Transform]) -> Transform {
    frames.last().copied().unwrap_or(Transform::IDENTITY).compose(&robot.tool)
}

/// The geometric Jacobian of the tip frame at `q`, in the base frame, one column per joint: `[v; ω]` of the tip
/// origin for a unit velocity of that joint — `[z × (p_tip − p); z]` for a revolute joint whose axis `z` passes
/// through `p`, `[z; 0]` for a prismatic one. Computed from the numeric link frames and [`joint_axis_in_parent`]
/// (the reference the generated `tip_jacobian` is checked and timed against).
pub fn tip_jacobian(robot: &Robot, q: &[f64]) -> Vec<[f64; 6]> {
    let frames = link_frames(robot, q);
    let tip = tip_of(robot, &frames).translation;
    (0..frames.len())
        .map(|i| {
            let parent = if i == 0 { Transform::IDENTITY } else { frames[i - 1] };
            let (w, point) = joint_axis_in_parent(robot, i, q[i]);
            let z = parent.rotate(w);
            match robot.joints[i].kind {
                JointKind::Revolute => {
                    let p = parent.apply(point);
                    let r = [tip[0] - p[0], tip[1] - p[1], tip[2] - p[2]];
                    let v = [z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2], z[0] * r[1] - z[1] * r[0]];
                    [v[0], v[1], v[2], z[0], z[1], z[2]]
                }
                JointKind::Prismatic => [z[0], z[1], z[2], 0.0, 0.0, 0.0],
            }
        })
        .collect()
}

/// The geometry `prefix · T(q)` of a joint as a general frame, and the shift `s` from its old link frame to the new
/// one (`x_new = x_old + s`; non-zero only for a standard DH revolute joint with `a ≠ 0`).
pub(crate) fn folded_geometry(joint: &Joint, prefix: &Transform) -> (JointGeometry, [f64; 3]) {
    match &joint.geometry {
        JointGeometry::Frame { origin, axis } => {
            (JointGeometry::Frame { origin: prefix.compose(origin), axis: *axis }, [0.0; 3])
        }
        JointGeometry::Dh { convention, a, alpha, d, theta } => {
            let (sa, ca) = exact_sin_cos(alpha.value);
            let rz = Transform::rot_z(theta.value).compose(&Transform::translation([0.0, 0.0, d.value]));
            let rx = Transform::rot_x(alpha.value);
            let tx = Transform::translation([a.value, 0.0, 0.0]);
            match (convention, joint.kind) {
                // Rx(α) Tx(a) Rz(θ) Tz(d) · motion(q): the motion already comes last, along z.
                (DhConvention::Modified, _) => {
                    let fixed = rx.compose(&tx).compose(&rz);
                    (JointGeometry::Frame { origin: prefix.compose(&fixed), axis: [0.0, 0.0, 1.0] }, [0.0; 3])
                }
                // Rz(θ) Tz(d + q) Tx(a) Rx(α) = Rz(θ) Tz(d) Tx(a) Rx(α) · translation along Rx(α)ᵀ z.
                (DhConvention::Standard, JointKind::Prismatic) => {
                    let fixed = rz.compose(&tx).compose(&rx);
                    (JointGeometry::Frame { origin: prefix.compose(&fixed), axis: [0.0, sa, ca] }, [0.0; 3])
                }
                // Rz(θ + q) Tz(d) Tx(a) Rx(α) = Rz(θ) Tz(d) Rx(α) · Rot(Rx(α)ᵀ z, q) · Tx(a): the new link frame is
                // the old one moved by −a along its x axis, onto the joint axis.
                (DhConvention::Standard, JointKind::Revolute) => {
                    let fixed = rz.compose(&rx);
                    (JointGeometry::Frame { origin: prefix.compose(&fixed), axis: [0.0, sa, ca] }, [a.value, 0.0, 0.0])
                }
            }
        }
    }
}
