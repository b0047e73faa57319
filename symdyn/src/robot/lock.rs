//! Locking joints: a robot with some joints fixed at given positions, the links beyond merged into the last moving
//! link (the paper's 3-DOF PUMA with the wrist fixed).
//!
//! A locked joint's link, and whatever it carries, becomes part of the nearest moving link before it: its
//! parameters are moved into that link's frame with the numeric joint transforms at the locked positions and added
//! ([`StandardInertia::transformed`](super::StandardInertia::transformed),
//! [`StandardInertia::plus`](super::StandardInertia::plus)). Links locked before the first moving joint belong
//! to the base and are dropped.
//!
//! The fixed transforms between two moving joints are folded into the geometry of the later one. A DH row cannot
//! absorb an arbitrary fixed transform, so such a joint becomes a [`JointGeometry::Frame`](crate::robot::JointGeometry::Frame); for a standard DH
//! revolute joint the link frame then moves along its x axis by `−a` onto the joint axis (a frame of
//! [`JointGeometry::Frame`](crate::robot::JointGeometry::Frame) turns about an axis through its origin), its parameters are shifted accordingly and the
//! next moving joint becomes a `Frame` too unless `a = 0`. Joints before the first locked joint keep their
//! geometry, so locking a trailing set of joints (the wrist) changes no DH row. Converted joints lose the symbol
//! names of their DH entries (their values are kept).

use super::{Joint, Robot, Transform};
use crate::kinematics::frames::{folded_geometry, joint_transform};

/// Why a set of joints cannot be locked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LockError {
    /// A joint index is not a joint of the robot.
    #[error("joint index {index} is out of range: the robot has {dof} joints (indices 0..{dof})")]
    OutOfRange {
        /// The 0-based index given.
        index: usize,
        /// The number of joints.
        dof: usize,
    },
    /// The same joint is listed twice.
    #[error("joint {joint} (`{joint_name}`) is listed twice")]
    Duplicate {
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        joint_name: String,
    },
    /// Every joint would be locked, leaving no robot.
    #[error("all {dof} joints are locked: at least one must move")]
    AllLocked {
        /// The number of joints.
        dof: usize,
    },
    /// A locked position is NaN or infinite.
    #[error("joint {joint} (`{joint_name}`): the locked position {position} is not finite")]
    NonFinite {
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        joint_name: String,
        /// The position given.
        position: f64,
    },
    /// A locked position lies outside the joint's position limits.
    #[error("joint {joint} (`{joint_name}`): the locked position {position} is outside the limits [{lower}, {upper}]")]
    OutsideLimits {
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        joint_name: String,
        /// The position given.
        position: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
}

/// A copy of `robot` with the joints `locked` (0-based index, position) fixed; see the module docs for how links
/// and transforms are merged. Drives of locked joints are dropped; the robot's name, gravity and drive terms are
/// kept; the [tool](Robot::tool) is carried into the new last link frame, so the tip stays the same body frame.
pub fn lock_joints(robot: &Robot, locked: &[(usize, f64)]) -> Result<Robot, LockError> {
    let n = robot.dof();
    let mut position: Vec<Option<f64>> = vec![None; n];
    for &(index, q) in locked {
        let joint = robot.joints.get(index).ok_or(LockError::OutOfRange { index, dof: n })?;
        let (number, joint_name) = (index + 1, joint.name.clone());
        if position[index].is_some() {
            return Err(LockError::Duplicate { joint: number, joint_name });
        }
        if !q.is_finite() {
            return Err(LockError::NonFinite { joint: number, joint_name, position: q });
        }
        let (lower, upper) = joint.limits.position;
        if !(lower <= q && q <= upper) {
            return Err(LockError::OutsideLimits { joint: number, joint_name, position: q, lower, upper });
        }
        position[index] = Some(q);
    }
    if position.iter().all(Option::is_some) {
        return Err(LockError::AllLocked { dof: n });
    }

    let mut joints: Vec<Joint> = Vec::with_capacity(n - locked.len());
    // Maps coordinates of the original frame of the joint just walked to the new frame of the last moving link
    // (or the base frame before the first moving joint).
    let mut pending = Transform::IDENTITY;
    for (k, joint) in robot.joints.iter().enumerate() {
        match position[k] {
            Some(q) => {
                pending = pending.compose(&joint_transform(robot, k, q));
                if let Some(carrier) = joints.last_mut() {
                    let moved = joint.inertia.transformed(&pending.rotation, pending.translation);
                    carrier.inertia = carrier.inertia.plus(&moved);
                }
            }
            None => {
                let mut joint = joint.clone();
                if pending != Transform::IDENTITY {
                    let (geometry, shift) = folded_geometry(&joint, &pending);
                    joint.geometry = geometry;
                    if shift != [0.0; 3] {
                        joint.inertia = joint.inertia.transformed(&Transform::IDENTITY.rotation, shift);
                    }
                    pending = Transform::translation(shift);
                } else {
                    pending = Transform::IDENTITY;
                }
                joints.push(joint);
            }
        }
    }
    // The tip keeps its place: after the last moving joint, `pending` maps the frame of the last joint walked (a
    // locked one, or the moved frame of the last moving one) to the new last link frame.
    Ok(Robot { joints, tool: pending.compose(&robot.tool), ..robot.clone() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::rnea;
    use crate::robot::{DhConvention, Drive, DriveTerms, Geom, JointGeometry, JointKind, Limits, StandardInertia};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn joint(k: usize, kind: JointKind, geometry: JointGeometry) -> Joint {
        let x = k as f64;
        let ic = [[0.02 + 0.01 * x, 0.002, -0.001], [0.002, 0.03, 0.003 * x], [-0.001, 0.003 * x, 0.025]];
        Joint {
            name: format!("q{}", k + 1),
            link_name: format!("link{}", k + 1),
            kind,
            geometry,
            inertia: StandardInertia::from_com(1.0 + 0.3 * x, [0.05 * x - 0.1, 0.04, 0.02 * x], ic),
            drive: Drive { armature: 0.1 + x, viscous: 0.5 * x, coulomb: 0.3, offset: 0.01, ..Drive::default() },
            limits: Limits { position: (-3.0, 3.0), velocity: 3.0, acceleration: None },
        }
    }

    fn robot(joints: Vec<Joint>) -> Robot {
        Robot {
            name: "arm".into(),
            joints,
            gravity: [Geom::num(0.3), Geom::num(-0.5), Geom::num(-9.81)],
            drive_terms: DriveTerms { armature: true, viscous: true, coulomb: true, offset: true },
            tool: Transform::IDENTITY,
        }
    }

    /// A 3-link standard DH arm with every DH entry non-zero.
    fn standard_arm() -> Robot {
        robot(vec![
            joint(0, JointKind::Revolute, JointGeometry::dh(DhConvention::Standard, 0.1, 0.9, 0.3, 0.2)),
            joint(1, JointKind::Revolute, JointGeometry::dh(DhConvention::Standard, 0.4, -0.5, 0.15, -0.3)),
            joint(2, JointKind::Revolute, JointGeometry::dh(DhConvention::Standard, 0.25, 1.3, -0.1, 0.6)),
        ])
    }

    /// Every kind of geometry, with prismatic joints.
    fn mixed_arm() -> Robot {
        robot(vec![
            joint(0, JointKind::Revolute, JointGeometry::dh(DhConvention::Modified, 0.1, 0.4, 0.2, 0.1)),
            joint(1, JointKind::Prismatic, JointGeometry::dh(DhConvention::Standard, 0.3, -0.7, 0.1, 0.5)),
            joint(2, JointKind::Revolute, JointGeometry::dh(DhConvention::Standard, 0.2, 0.3, 0.05, -0.2)),
            joint(
                3,
                JointKind::Revolute,
                JointGeometry::Frame {
                    origin: Transform::from_xyz_rpy([0.1, -0.05, 0.2], [0.2, -0.4, 0.9]),
                    axis: [0.6, 0.0, 0.8],
                },
            ),
            joint(4, JointKind::Prismatic, JointGeometry::dh(DhConvention::Modified, 0.15, 0.8, 0.0, 0.3)),
            joint(5, JointKind::Revolute, JointGeometry::dh(DhConvention::Standard, 0.1, -1.1, 0.2, 0.0)),
        ])
    }

    /// The locked robot's torques equal the full robot's moving-joint torques with the locked joints at rest.
    fn check_lock(full: &Robot, locked: &[(usize, f64)], seed: u64) -> Robot {
        let reduced = lock_joints(full, locked).unwrap();
        let moving: Vec<usize> = (0..full.dof()).filter(|k| !locked.iter().any(|(i, _)| i == k)).collect();
        assert_eq!(reduced.dof(), moving.len());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..20 {
            let mut q = vec![0.0; full.dof()];
            let mut qd = vec![0.0; full.dof()];
            let mut qdd = vec![0.0; full.dof()];
            for &(i, p) in locked {
                q[i] = p;
            }
            for &k in &moving {
                q[k] = rng.random_range(-3.0..3.0);
                qd[k] = rng.random_range(-2.0..2.0);
                qdd[k] = rng.random_range(-4.0..4.0);
            }
            let pick = |v: &[f64]| moving.iter().map(|&k| v[k]).collect::<Vec<f64>>();
            let want = pick(&rnea::inverse_dynamics(full, &q, &qd, &qdd).unwrap());
            let got = rnea::inverse_dynamics(&reduced, &pick(&q), &pick(&qd), &pick(&qdd)).unwrap();
            let scale = want.iter().fold(0.0f64, |m, w| m.max(w.abs()));
            for (j, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!((g - w).abs() <= 1e-10 * scale, "locked {locked:?}, moving joint {j}: got {g}, want {w}");
            }
        }
        reduced
    }

    #[test]
    fn middle_joint_of_a_standard_arm() {
        let reduced = check_lock(&standard_arm(), &[(1, 0.7)], 1);
        assert_eq!(reduced.joints[0].geometry, standard_arm().joints[0].geometry);
        assert!(matches!(reduced.joints[1].geometry, JointGeometry::Frame { .. }));
        assert_eq!(reduced.joints[1].name, "q3");
    }

    #[test]
    fn leading_trailing_and_scattered_joints() {
        let full = mixed_arm();
        let reduced = check_lock(&full, &[(4, 0.2), (5, -1.0)], 2);
        // A trailing lock keeps every remaining row.
        for k in 0..4 {
            assert_eq!(reduced.joints[k].geometry, full.joints[k].geometry, "joint {k}");
        }
        let last = &reduced.joints[3].inertia;
        let sum = full.joints[3..].iter().map(|j| j.inertia.mass()).sum::<f64>();
        assert!((last.mass() - sum).abs() < 1e-12, "merged mass: got {}, want {sum}", last.mass());
        check_lock(&full, &[(0, 0.4)], 3);
        check_lock(&full, &[(0, 0.4), (1, -0.3)], 4);
        check_lock(&full, &[(2, 1.1)], 5);
        check_lock(&full, &[(1, 0.2), (3, -2.0)], 6);
        check_lock(&full, &[(3, 0.5), (1, 0.0), (5, 2.5)], 7);
        check_lock(&full, &[(2, 0.3), (3, 0.1), (4, -0.2)], 8);
    }

    #[test]
    fn bad_locks_are_errors() {
        let full = standard_arm();
        assert_eq!(lock_joints(&full, &[(3, 0.0)]), Err(LockError::OutOfRange { index: 3, dof: 3 }));
        assert_eq!(
            lock_joints(&full, &[(1, 0.0), (1, 0.1)]),
            Err(LockError::Duplicate { joint: 2, joint_name: "q2".into() })
        );
        assert_eq!(lock_joints(&full, &[(0, 0.0), (1, 0.0), (2, 0.0)]), Err(LockError::AllLocked { dof: 3 }));
        assert_eq!(
            lock_joints(&full, &[(2, 3.5)]),
            Err(LockError::OutsideLimits { joint: 3, joint_name: "q3".into(), position: 3.5, lower: -3.0, upper: 3.0 })
        );
        assert!(matches!(lock_joints(&full, &[(0, f64::NAN)]), Err(LockError::NonFinite { joint: 1, .. })));
        assert_eq!(lock_joints(&full, &[]).as_ref(), Ok(&full));
    }
}
