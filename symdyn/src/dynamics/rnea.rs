//! Numeric recursive Newton–Euler inverse dynamics: the independent reference the symbolic model is checked
//! against, and a fallback for users who need torques without generating code.
//!
//! Conventions. Every link is handled in its own link frame with its standard parameters about the link-frame
//! origin (mass `m`, first moments `m·c`, inertia tensor `I_O`), so no centre-of-mass shift is needed:
//!
//! ```text
//! f = m a_O + α × mc + ω × (ω × mc)
//! n_O = I_O α + ω × (I_O ω) + mc × a_O
//! ```
//!
//! The joint transforms come from [`joint_transform`] and the joint axes from [`joint_axis_in_parent`] (for
//! standard DH joint `i` acts along `z(i-1)` through the origin of frame `i-1`; for modified DH and general frames
//! along the axis of frame `i`). Gravity enters as the base acceleration `−g`. The torque of the model is
//! `τ = H(q) q̈ + C(q, q̇) q̇ + D(q) + Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo`, the drive terms only as far as
//! [`Robot::drive_terms`] enables them.
//!
//! ```
//! use symdyn::dynamics::rnea;
//! use symdyn::robot::{DhConvention, Drive, DriveTerms, Geom, Joint, JointGeometry, JointKind, Limits, Robot};
//! use symdyn::robot::{StandardInertia, Transform};
//!
//! // A point mass of 2 kg on a massless rod of 0.5 m, swinging about the base z axis, gravity along −y.
//! let joint = Joint {
//!     name: "q1".into(),
//!     link_name: "rod".into(),
//!     kind: JointKind::Revolute,
//!     geometry: JointGeometry::Dh {
//!         convention: DhConvention::Modified,
//!         a: Geom::num(0.0),
//!         alpha: Geom::num(0.0),
//!         d: Geom::num(0.0),
//!         theta: Geom::num(0.0),
//!     },
//!     inertia: StandardInertia::from_com(2.0, [0.5, 0.0, 0.0], [[0.0; 3]; 3]),
//!     drive: Drive::default(),
//!     limits: Limits { position: (-3.0, 3.0), velocity: 3.0, acceleration: None },
//! };
//! let robot = Robot {
//!     name: "pendulum".into(),
//!     joints: vec![joint],
//!     gravity: [Geom::num(0.0), Geom::num(-9.81), Geom::num(0.0)],
//!     drive_terms: DriveTerms::NONE,
//!     tool: Transform::IDENTITY,
//! };
//! let tau = rnea::inverse_dynamics(&robot, &[0.0], &[0.0], &[1.0])?;
//! // m l² q̈ + m g l cos q
//! assert!((tau[0] - (2.0 * 0.25 + 2.0 * 9.81 * 0.5)).abs() < 1e-12);
//! # Ok::<(), rnea::RneaError>(())
//! ```

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::kinematics::{joint_axis_in_parent, joint_transform};
use crate::robot::{JointKind, Robot};

/// What can be wrong with the input of the Newton–Euler recursion.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RneaError {
    /// A joint vector (or the output buffer) does not have one entry per joint.
    #[error("`{vector}` has {got} entries, the robot has {want} joints")]
    WrongLength {
        /// Which vector: `q`, `qd`, `qdd` or `tau`.
        vector: &'static str,
        /// Its length.
        got: usize,
        /// The number of joints.
        want: usize,
    },
    /// An entry of a joint vector is NaN or infinite.
    #[error("`{vector}` of joint {joint} (`{joint_name}`) is not finite: {value}")]
    NonFinite {
        /// Which vector: `q`, `qd` or `qdd`.
        vector: &'static str,
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        joint_name: String,
        /// The offending value.
        value: f64,
    },
    /// An entry of the gravity vector is NaN or infinite.
    #[error("gravity component {axis} (0 = x, 1 = y, 2 = z) is not finite: {value}")]
    NonFiniteGravity {
        /// 0-based component.
        axis: usize,
        /// The offending value.
        value: f64,
    },
}

/// The gravity vector of `robot` in the base frame (the values of its entries).
pub fn robot_gravity(robot: &Robot) -> [f64; 3] {
    [robot.gravity[0].value, robot.gravity[1].value, robot.gravity[2].value]
}

/// Reusable buffers for the recursion: after the first call for a robot, evaluations allocate nothing.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// Per link: rotation link frame → parent frame, translation of the link origin in the parent frame.
    rotation: Vec<Matrix3<f64>>,
    translation: Vec<Vector3<f64>>,
    /// Per link, in its own frame: angular velocity, angular acceleration, linear acceleration of the origin.
    omega: Vec<Vector3<f64>>,
    alpha: Vec<Vector3<f64>>,
    accel: Vec<Vector3<f64>>,
    /// Per link, in its own frame: force and moment about the origin exerted by the parent on the link.
    force: Vec<Vector3<f64>>,
    moment: Vec<Vector3<f64>>,
    /// Scratch joint vectors for the mass matrix.
    zeros: Vec<f64>,
    unit: Vec<f64>,
    column: Vec<f64>,
}

impl Workspace {
    /// A workspace sized for `dof` joints (it grows by itself for a larger robot).
    pub fn new(dof: usize) -> Self {
        let mut ws = Workspace::default();
        ws.resize(dof);
        ws
    }

    fn resize(&mut self, n: usize) {
        if self.rotation.len() == n {
            return;
        }
        self.rotation.resize(n, Matrix3::identity());
        self.translation.resize(n, Vector3::zeros());
        self.omega.resize(n, Vector3::zeros());
        self.alpha.resize(n, Vector3::zeros());
        self.accel.resize(n, Vector3::zeros());
        self.force.resize(n, Vector3::zeros());
        self.moment.resize(n, Vector3::zeros());
        self.zeros.resize(n, 0.0);
        self.unit.resize(n, 0.0);
        self.column.resize(n, 0.0);
    }

    /// The rigid-body torques `H(q) q̈ + C(q, q̇) q̇` plus the gravity torques for the gravity vector `gravity`
    /// (base frame), written to `tau`. No drive terms.
    pub fn rigid_body_torques(
        &mut self,
        robot: &Robot,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: [f64; 3],
        tau: &mut [f64],
    ) -> Result<(), RneaError> {
        check_state(robot, q, qd, qdd)?;
        check_length("tau", tau.len(), robot.dof())?;
        check_gravity(gravity)?;
        self.recursion(robot, q, qd, qdd, gravity, tau);
        Ok(())
    }

    /// The full model torque `τ` (rigid body, gravity of the robot, enabled drive terms), written to `tau`.
    pub fn inverse_dynamics(
        &mut self,
        robot: &Robot,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), RneaError> {
        self.rigid_body_torques(robot, q, qd, qdd, robot_gravity(robot), tau)?;
        add_drive_torques(robot, qd, qdd, tau);
        Ok(())
    }

    /// The joint-space inertia matrix `H(q)` (plus the armature on the diagonal when enabled), written to `h`.
    pub fn mass_matrix(&mut self, robot: &Robot, q: &[f64], h: &mut DMatrix<f64>) -> Result<(), RneaError> {
        let n = robot.dof();
        check_length("q", q.len(), n)?;
        check_finite(robot, "q", q)?;
        self.resize(n);
        if h.nrows() != n || h.ncols() != n {
            *h = DMatrix::zeros(n, n);
        }
        let mut zeros = std::mem::take(&mut self.zeros);
        let mut unit = std::mem::take(&mut self.unit);
        let mut column = std::mem::take(&mut self.column);
        zeros.iter_mut().for_each(|z| *z = 0.0);
        unit.iter_mut().for_each(|u| *u = 0.0);
        for j in 0..n {
            // Column j of H is the torque for q̈ = e_j at rest without gravity.
            unit[j] = 1.0;
            self.recursion(robot, q, &zeros, &unit, [0.0; 3], &mut column);
            unit[j] = 0.0;
            for (i, c) in column.iter().enumerate() {
                h[(i, j)] = *c;
            }
            if robot.drive_terms.armature {
                h[(j, j)] += robot.joints[j].drive.armature;
            }
        }
        self.zeros = zeros;
        self.unit = unit;
        self.column = column;
        Ok(())
    }

    /// The forward (velocities, accelerations) and backward (forces, torques) passes; inputs already checked.
    fn recursion(&mut self, robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], gravity: [f64; 3], tau: &mut [f64]) {
        let n = robot.dof();
        self.resize(n);
        let mut w_p = Vector3::zeros();
        let mut dw_p = Vector3::zeros();
        // The base accelerates upwards by −g: gravity then needs no separate term.
        let mut a_p = -Vector3::from(gravity);
        for i in 0..n {
            let t = joint_transform(robot, i, q[i]);
            let rot = Matrix3::from_fn(|r, c| t.rotation[r][c]);
            let r = Vector3::from(t.translation);
            let (axis, point) = joint_axis_in_parent(robot, i, q[i]);
            let z = Vector3::from(axis);
            // Everything below is in the parent frame until the final rotation into frame i.
            let (w, dw, v_rel, a_rel) = match robot.joints[i].kind {
                JointKind::Revolute => {
                    let s = r - Vector3::from(point);
                    let zs = z.cross(&s);
                    (
                        w_p + z * qd[i],
                        dw_p + z * qdd[i] + w_p.cross(&z) * qd[i],
                        zs * qd[i],
                        zs * qdd[i] + z.cross(&zs) * (qd[i] * qd[i]),
                    )
                }
                JointKind::Prismatic => (w_p, dw_p, z * qd[i], z * qdd[i]),
            };
            let a = a_p + dw_p.cross(&r) + w_p.cross(&w_p.cross(&r)) + w_p.cross(&v_rel) * 2.0 + a_rel;
            let rt = rot.transpose();
            w_p = rt * w;
            dw_p = rt * dw;
            a_p = rt * a;
            self.rotation[i] = rot;
            self.translation[i] = r;
            self.omega[i] = w_p;
            self.alpha[i] = dw_p;
            self.accel[i] = a_p;
        }
        for i in (0..n).rev() {
            let p = &robot.joints[i].inertia.0;
            let m = p[9];
            let mc = Vector3::new(p[6], p[7], p[8]);
            let io = Matrix3::new(p[0], p[1], p[2], p[1], p[3], p[4], p[2], p[4], p[5]);
            let (w, dw, a) = (self.omega[i], self.alpha[i], self.accel[i]);
            let mut f = a * m + dw.cross(&mc) + w.cross(&w.cross(&mc));
            let mut nm = io * dw + w.cross(&(io * w)) + mc.cross(&a);
            if i + 1 < n {
                let fc = self.rotation[i + 1] * self.force[i + 1];
                f += fc;
                nm += self.rotation[i + 1] * self.moment[i + 1] + self.translation[i + 1].cross(&fc);
            }
            self.force[i] = f;
            self.moment[i] = nm;
            // Project on the joint axis in the parent frame, moments taken about a point of the axis.
            let (axis, point) = joint_axis_in_parent(robot, i, q[i]);
            let z = Vector3::from(axis);
            let f_par = self.rotation[i] * f;
            tau[i] = match robot.joints[i].kind {
                JointKind::Revolute => {
                    let n_par = self.rotation[i] * nm + self.translation[i].cross(&f_par);
                    z.dot(&(n_par - Vector3::from(point).cross(&f_par)))
                }
                JointKind::Prismatic => z.dot(&f_par),
            };
        }
    }
}

/// The rigid-body torques `H(q) q̈ + C(q, q̇) q̇ + D(q)` for the gravity vector `gravity` (base frame), without
/// drive terms.
pub fn rigid_body_torques(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: [f64; 3],
) -> Result<Vec<f64>, RneaError> {
    let mut tau = vec![0.0; robot.dof()];
    Workspace::new(robot.dof()).rigid_body_torques(robot, q, qd, qdd, gravity, &mut tau)?;
    Ok(tau)
}

/// The model torque `τ = H q̈ + C q̇ + D + Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo` with the robot's gravity and the drive
/// terms enabled in [`Robot::drive_terms`].
pub fn inverse_dynamics(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>, RneaError> {
    let mut tau = vec![0.0; robot.dof()];
    Workspace::new(robot.dof()).inverse_dynamics(robot, q, qd, qdd, &mut tau)?;
    Ok(tau)
}

/// The inertia matrix `H(q)`, its columns from the recursion at rest without gravity and with unit accelerations;
/// the armature `Ia` is on the diagonal when [`DriveTerms::armature`](crate::robot::DriveTerms::armature) is set.
pub fn mass_matrix(robot: &Robot, q: &[f64]) -> Result<DMatrix<f64>, RneaError> {
    let mut h = DMatrix::zeros(robot.dof(), robot.dof());
    Workspace::new(robot.dof()).mass_matrix(robot, q, &mut h)?;
    Ok(h)
}

/// The gravity torques `D(q)` for the robot's gravity vector (rigid body only: no drive terms, no offset).
pub fn gravity_torques(robot: &Robot, q: &[f64]) -> Result<Vec<f64>, RneaError> {
    let zeros = vec![0.0; robot.dof()];
    check_length("q", q.len(), robot.dof())?;
    rigid_body_torques(robot, q, &zeros, &zeros, robot_gravity(robot))
}

/// The velocity torques `C(q, q̇) q̇` (zero acceleration, no gravity, no friction).
pub fn coriolis_torques(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, RneaError> {
    let zeros = vec![0.0; robot.dof()];
    check_length("q", q.len(), robot.dof())?;
    rigid_body_torques(robot, q, qd, &zeros, [0.0; 3])
}

/// The drive torques `Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo` of the terms enabled in [`Robot::drive_terms`]
/// (`sign(0) = 0`).
pub fn drive_torques(robot: &Robot, qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>, RneaError> {
    let n = robot.dof();
    check_length("qd", qd.len(), n)?;
    check_length("qdd", qdd.len(), n)?;
    check_finite(robot, "qd", qd)?;
    check_finite(robot, "qdd", qdd)?;
    let mut tau = vec![0.0; n];
    add_drive_torques(robot, qd, qdd, &mut tau);
    Ok(tau)
}

fn add_drive_torques(robot: &Robot, qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    let terms = robot.drive_terms;
    for (i, joint) in robot.joints.iter().enumerate() {
        let d = &joint.drive;
        if terms.armature {
            tau[i] += d.armature * qdd[i];
        }
        if terms.viscous {
            tau[i] += d.viscous * qd[i];
        }
        if terms.coulomb {
            tau[i] += d.coulomb * symdyn_model::sign(qd[i]);
        }
        if terms.offset {
            tau[i] += d.offset;
        }
    }
}

fn check_length(vector: &'static str, got: usize, want: usize) -> Result<(), RneaError> {
    if got == want { Ok(()) } else { Err(RneaError::WrongLength { vector, got, want }) }
}

fn check_finite(robot: &Robot, vector: &'static str, values: &[f64]) -> Result<(), RneaError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(RneaError::NonFinite {
            vector,
            joint: i + 1,
            joint_name: robot.joints[i].name.clone(),
            value: values[i],
        }),
    }
}

fn check_gravity(gravity: [f64; 3]) -> Result<(), RneaError> {
    match gravity.iter().position(|g| !g.is_finite()) {
        None => Ok(()),
        Some(axis) => Err(RneaError::NonFiniteGravity { axis, value: gravity[axis] }),
    }
}

fn check_state(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<(), RneaError> {
    let n = robot.dof();
    check_length("q", q.len(), n)?;
    check_length("qd", qd.len(), n)?;
    check_length("qdd", qdd.len(), n)?;
    check_finite(robot, "q", q)?;
    check_finite(robot, "qd", qd)?;
    check_finite(robot, "qdd", qdd)
}

#[cfg(test)]
mod tests {
    //! Closed-form textbook equations of small arms, written out independently of the recursion.

    use super::*;
    use crate::robot::{
        DhConvention, Drive, DriveTerms, Geom, Joint, JointGeometry, Limits, StandardInertia, Transform,
    };
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const G: f64 = 9.81;

    fn joint(kind: JointKind, geometry: JointGeometry, inertia: StandardInertia) -> Joint {
        Joint {
            name: "j".into(),
            link_name: "l".into(),
            kind,
            geometry,
            inertia,
            drive: Drive::default(),
            limits: Limits { position: (-10.0, 10.0), velocity: 3.0, acceleration: None },
        }
    }

    fn robot(joints: Vec<Joint>, gravity: [f64; 3]) -> Robot {
        Robot {
            name: "test".into(),
            joints,
            gravity: gravity.map(Geom::num),
            drive_terms: DriveTerms::NONE,
            tool: Transform::IDENTITY,
        }
    }

    fn diag(x: f64, y: f64, z: f64) -> [[f64; 3]; 3] {
        [[x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, z]]
    }

    fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
        assert_eq!(got.len(), want.len(), "{what}: length");
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!((g - w).abs() <= tol * (1.0 + w.abs()), "{what}, joint {}: got {g}, want {w}", i + 1);
        }
    }

    fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
        rng.random_range(lo..hi)
    }

    #[test]
    fn revolute_pendulum_standard_dh() {
        // Rod of length l about z0, COM at lc from the axis: frame 1 sits at the tip, so c = (lc − l, 0, 0).
        let (m, l, lc, ic) = (3.2, 0.7, 0.45, 0.08);
        // The off-axis tensor entries must not show up in the torque about z0.
        let mut inertia = StandardInertia::from_com(m, [lc - l, 0.0, 0.0], diag(0.02, 0.05, ic));
        inertia.0[2] += 0.01;
        inertia.0[4] -= 0.02;
        let r = robot(
            vec![joint(JointKind::Revolute, JointGeometry::dh(DhConvention::Standard, l, 0.0, 0.0, 0.0), inertia)],
            [0.0, -G, 0.0],
        );
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..20 {
            let (q, qd, qdd) =
                (uniform(&mut rng, -3.0, 3.0), uniform(&mut rng, -2.0, 2.0), uniform(&mut rng, -5.0, 5.0));
            let want = (ic + m * lc * lc) * qdd + m * G * lc * q.cos();
            let got = inverse_dynamics(&r, &[q], &[qd], &[qdd]).unwrap();
            assert_close(&got, &[want], 1e-12, "pendulum");
        }
    }

    #[test]
    fn prismatic_slider_standard_and_modified_dh() {
        // A slider carries its mass along its axis: τ = m (q̈ − u·g) whatever the rest of the geometry.
        let m = 1.7;
        let gravity = [0.3, -1.2, -9.5];
        let inertia = StandardInertia::from_com(m, [0.1, -0.2, 0.05], diag(0.01, 0.02, 0.03));
        let std = robot(
            vec![joint(JointKind::Prismatic, JointGeometry::dh(DhConvention::Standard, 0.2, 0.5, 0.1, 0.3), inertia)],
            gravity,
        );
        let alpha: f64 = 0.4;
        let modified = robot(
            vec![joint(JointKind::Prismatic, JointGeometry::dh(DhConvention::Modified, 0.2, alpha, 0.1, 0.3), inertia)],
            gravity,
        );
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..20 {
            let (q, qd, qdd) =
                (uniform(&mut rng, -1.0, 1.0), uniform(&mut rng, -2.0, 2.0), uniform(&mut rng, -5.0, 5.0));
            // Standard DH slides along z0; modified DH along z1 = (0, −sin α, cos α) in frame 0.
            let want_std = m * (qdd - gravity[2]);
            let u = [0.0, -alpha.sin(), alpha.cos()];
            let want_mod = m * (qdd - (u[1] * gravity[1] + u[2] * gravity[2]));
            assert_close(&inverse_dynamics(&std, &[q], &[qd], &[qdd]).unwrap(), &[want_std], 1e-12, "standard");
            assert_close(&inverse_dynamics(&modified, &[q], &[qd], &[qdd]).unwrap(), &[want_mod], 1e-12, "modified");
        }
    }

    /// The planar RR arm (Spong, Hutchinson & Vidyasagar, §7.4): link lengths l1, COM distances lc1, lc2, moments
    /// I1, I2 about the COM, gravity −g along y.
    struct PlanarRr {
        m1: f64,
        m2: f64,
        l1: f64,
        lc1: f64,
        lc2: f64,
        i1: f64,
        i2: f64,
    }

    impl PlanarRr {
        fn torques(&self, q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
            let PlanarRr { m1, m2, l1, lc1, lc2, i1, i2 } = *self;
            let (c1, c2, c12) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos());
            let d11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
            let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
            let d22 = m2 * lc2 * lc2 + i2;
            let h = -m2 * l1 * lc2 * q[1].sin();
            let phi1 = (m1 * lc1 + m2 * l1) * G * c1 + m2 * lc2 * G * c12;
            let phi2 = m2 * lc2 * G * c12;
            [
                d11 * qdd[0] + d12 * qdd[1] + h * qd[1] * qd[1] + 2.0 * h * qd[0] * qd[1] + phi1,
                d12 * qdd[0] + d22 * qdd[1] - h * qd[0] * qd[0] + phi2,
            ]
        }
    }

    fn check_planar_rr(r: &Robot, arm: &PlanarRr, seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..30 {
            let mut s = [0.0; 6];
            s.iter_mut().for_each(|x| *x = uniform(&mut rng, -3.0, 3.0));
            let want = arm.torques([s[0], s[1]], [s[2], s[3]], [s[4], s[5]]);
            let got = inverse_dynamics(r, &s[0..2], &s[2..4], &s[4..6]).unwrap();
            assert_close(&got, &want, 1e-11, "planar RR");
        }
    }

    #[test]
    fn planar_rr_standard_dh() {
        let arm = PlanarRr { m1: 2.3, m2: 1.4, l1: 0.8, lc1: 0.35, lc2: 0.3, i1: 0.12, i2: 0.07 };
        let l2 = 0.6;
        // Standard DH frames sit at the link tips: the COMs are at lc − l along x.
        let r = robot(
            vec![
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Standard, arm.l1, 0.0, 0.0, 0.0),
                    StandardInertia::from_com(arm.m1, [arm.lc1 - arm.l1, 0.0, 0.0], diag(0.01, 0.2, arm.i1)),
                ),
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Standard, l2, 0.0, 0.0, 0.0),
                    StandardInertia::from_com(arm.m2, [arm.lc2 - l2, 0.0, 0.0], diag(0.03, 0.1, arm.i2)),
                ),
            ],
            [0.0, -G, 0.0],
        );
        check_planar_rr(&r, &arm, 3);
    }

    #[test]
    fn planar_rr_modified_dh() {
        let arm = PlanarRr { m1: 1.1, m2: 2.9, l1: 0.5, lc1: 0.2, lc2: 0.45, i1: 0.05, i2: 0.2 };
        // Modified DH frames sit on the joint axes: the COMs are at lc along x.
        let r = robot(
            vec![
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Modified, 0.0, 0.0, 0.0, 0.0),
                    StandardInertia::from_com(arm.m1, [arm.lc1, 0.0, 0.0], diag(0.01, 0.2, arm.i1)),
                ),
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Modified, arm.l1, 0.0, 0.0, 0.0),
                    StandardInertia::from_com(arm.m2, [arm.lc2, 0.0, 0.0], diag(0.03, 0.1, arm.i2)),
                ),
            ],
            [0.0, -G, 0.0],
        );
        check_planar_rr(&r, &arm, 4);
    }

    /// The planar RP arm: joint 1 about the base z axis, joint 2 sliding in the plane at angle q1 + π/2 from the
    /// base x axis. Link 1: mass m1 at lc1 along x1, moment j1 about the joint axis at its COM; link 2: mass m2 at
    /// distance r = q2 + e from the axis, moment j2 about its COM. Lagrange with gravity −g along y:
    /// τ1 = (j1 + m1 lc1² + j2 + m2 r²) q̈1 + 2 m2 r q̇2 q̇1 + m1 g lc1 cos q1 − m2 g r sin q1,
    /// τ2 = m2 (q̈2 − r q̇1²) + m2 g cos q1.
    fn planar_rp_torques(p: [f64; 6], q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
        let [m1, lc1, j1, m2, e, j2] = p;
        let r = q[1] + e;
        let (s1, c1) = q[0].sin_cos();
        [
            (j1 + m1 * lc1 * lc1 + j2 + m2 * r * r) * qdd[0] + 2.0 * m2 * r * qd[1] * qd[0] + m1 * G * lc1 * c1
                - m2 * G * r * s1,
            m2 * (qdd[1] - r * qd[0] * qd[0]) + m2 * G * c1,
        ]
    }

    #[test]
    fn planar_rp_standard_and_modified_dh() {
        let p = [1.3, 0.25, 0.04, 0.9, -0.15, 0.03];
        let [m1, lc1, j1, m2, e, j2] = p;
        let half_pi = std::f64::consts::FRAC_PI_2;
        // Standard: α1 = −π/2 turns z1 into the in-plane direction at q1 + π/2; frame 2 keeps the axes of frame 1,
        // where the base z axis is −y, so the moments about it are the YY entries.
        let standard = robot(
            vec![
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Standard, 0.0, -half_pi, 0.0, 0.0),
                    StandardInertia::from_com(m1, [lc1, 0.0, 0.0], diag(0.5, j1, 0.7)),
                ),
                joint(
                    JointKind::Prismatic,
                    JointGeometry::dh(DhConvention::Standard, 0.0, 0.0, 0.0, 0.0),
                    StandardInertia::from_com(m2, [0.0, 0.0, e], diag(0.2, j2, 0.6)),
                ),
            ],
            [0.0, -G, 0.0],
        );
        // Modified: frame 1 is the base rotated by q1 (moment ZZ); frame 2 = Rx(−π/2) Tz(q2) slides along y1,
        // and the base z axis is −y2 (moment YY).
        let modified = robot(
            vec![
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Modified, 0.0, 0.0, 0.0, 0.0),
                    StandardInertia::from_com(m1, [lc1, 0.0, 0.0], diag(0.5, 0.7, j1)),
                ),
                joint(
                    JointKind::Prismatic,
                    JointGeometry::dh(DhConvention::Modified, 0.0, -half_pi, 0.0, 0.0),
                    StandardInertia::from_com(m2, [0.0, 0.0, e], diag(0.2, j2, 0.6)),
                ),
            ],
            [0.0, -G, 0.0],
        );
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..30 {
            let mut s = [0.0; 6];
            s.iter_mut().for_each(|x| *x = uniform(&mut rng, -2.0, 2.0));
            let want = planar_rp_torques(p, [s[0], s[1]], [s[2], s[3]], [s[4], s[5]]);
            for (name, r) in [("standard", &standard), ("modified", &modified)] {
                let got = inverse_dynamics(r, &s[0..2], &s[2..4], &s[4..6]).unwrap();
                assert_close(&got, &want, 1e-11, name);
            }
        }
    }

    fn normalized(v: [f64; 3]) -> [f64; 3] {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[test]
    fn frame_joint_with_arbitrary_axis() {
        // A body turning about a fixed axis u through point P: τ = (uᵀ I_P u) q̈ − u·((c − P) × m g), with q̇ not
        // entering; a body sliding along u: τ = m (q̈ − u·g).
        let origin = Transform::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]);
        let axis = normalized([0.3, -0.5, 0.8]);
        let (m, c) = (2.1, [0.15, 0.05, -0.1]);
        let inertia =
            StandardInertia::from_com(m, c, [[0.05, 0.004, -0.002], [0.004, 0.03, 0.001], [-0.002, 0.001, 0.04]]);
        let gravity = [0.5, 1.0, -9.7];
        let frame = JointGeometry::Frame { origin, axis };
        let revolute = robot(vec![joint(JointKind::Revolute, frame.clone(), inertia)], gravity);
        let prismatic = robot(vec![joint(JointKind::Prismatic, frame, inertia)], gravity);
        let io = inertia.inertia_origin();
        let io_u = [dot(io[0], axis), dot(io[1], axis), dot(io[2], axis)];
        let j_axis = dot(axis, io_u);
        let u_base = [dot(origin.rotation[0], axis), dot(origin.rotation[1], axis), dot(origin.rotation[2], axis)];
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for _ in 0..20 {
            let (q, qd, qdd) =
                (uniform(&mut rng, -3.0, 3.0), uniform(&mut rng, -2.0, 2.0), uniform(&mut rng, -5.0, 5.0));
            // COM in the base frame, by Rodrigues' formula written out here.
            let (s, co) = q.sin_cos();
            let uxc = cross(axis, c);
            let udc = dot(axis, c);
            let c_rot: [f64; 3] = std::array::from_fn(|k| c[k] * co + uxc[k] * s + axis[k] * udc * (1.0 - co));
            let c_base = origin.apply(c_rot);
            let arm: [f64; 3] = std::array::from_fn(|k| c_base[k] - origin.translation[k]);
            let want_rev = j_axis * qdd - dot(u_base, cross(arm, gravity.map(|g| m * g)));
            let want_pri = m * (qdd - dot(u_base, gravity));
            assert_close(&inverse_dynamics(&revolute, &[q], &[qd], &[qdd]).unwrap(), &[want_rev], 1e-12, "revolute");
            assert_close(&inverse_dynamics(&prismatic, &[q], &[qd], &[qdd]).unwrap(), &[want_pri], 1e-12, "prismatic");
        }
    }

    fn three_link() -> Robot {
        let mut r = robot(
            vec![
                joint(
                    JointKind::Revolute,
                    JointGeometry::dh(DhConvention::Standard, 0.1, 1.2, 0.3, 0.2),
                    StandardInertia::from_com(1.5, [0.1, 0.02, -0.05], diag(0.02, 0.03, 0.04)),
                ),
                joint(
                    JointKind::Prismatic,
                    JointGeometry::dh(DhConvention::Modified, 0.2, -0.6, 0.1, 0.4),
                    StandardInertia::from_com(0.9, [-0.03, 0.1, 0.07], diag(0.01, 0.015, 0.02)),
                ),
                joint(
                    JointKind::Revolute,
                    JointGeometry::Frame {
                        origin: Transform::from_xyz_rpy([0.1, 0.2, -0.1], [0.3, 0.2, -0.5]),
                        axis: normalized([1.0, 2.0, -0.5]),
                    },
                    StandardInertia::from_com(0.6, [0.05, -0.04, 0.12], diag(0.005, 0.007, 0.004)),
                ),
            ],
            [0.0, 0.0, -G],
        );
        for (k, j) in r.joints.iter_mut().enumerate() {
            let k = k as f64;
            j.drive = Drive {
                armature: 0.3 + k,
                viscous: 0.7 + k,
                coulomb: 0.2 * (k + 1.0),
                offset: -0.1 * k,
                ..Drive::default()
            };
        }
        r
    }

    #[test]
    fn decomposition_and_drive_terms() {
        let mut r = three_link();
        r.drive_terms = DriveTerms { armature: true, viscous: true, coulomb: true, offset: true };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut ws = Workspace::new(0);
        let mut tau_ws = vec![0.0; 3];
        for _ in 0..10 {
            let q: Vec<f64> = (0..3).map(|_| uniform(&mut rng, -2.0, 2.0)).collect();
            let mut qd: Vec<f64> = (0..3).map(|_| uniform(&mut rng, -2.0, 2.0)).collect();
            qd[1] = 0.0; // sign(0) = 0: no Coulomb term on joint 2
            let qdd: Vec<f64> = (0..3).map(|_| uniform(&mut rng, -2.0, 2.0)).collect();
            let h = mass_matrix(&r, &q).unwrap();
            let c = coriolis_torques(&r, &q, &qd).unwrap();
            let g = gravity_torques(&r, &q).unwrap();
            let tau = inverse_dynamics(&r, &q, &qd, &qdd).unwrap();
            let hq = &h * nalgebra::DVector::from_column_slice(&qdd);
            let want: Vec<f64> = (0..3)
                .map(|i| {
                    let d = &r.joints[i].drive;
                    let sign = if qd[i] > 0.0 {
                        1.0
                    } else if qd[i] < 0.0 {
                        -1.0
                    } else {
                        0.0
                    };
                    hq[i] + c[i] + g[i] + d.viscous * qd[i] + d.coulomb * sign + d.offset
                })
                .collect();
            assert_close(&tau, &want, 1e-12, "H q̈ + C q̇ + D + drives");
            ws.inverse_dynamics(&r, &q, &qd, &qdd, &mut tau_ws).unwrap();
            assert_close(&tau_ws, &tau, 0.0, "workspace");
            assert!((&h - h.transpose()).amax() < 1e-12, "H not symmetric: {h}");
            assert!(h.clone().cholesky().is_some(), "H not positive definite: {h}");
            // Without drive terms the armature leaves the diagonal.
            let bare = mass_matrix(&r.without_drives(), &q).unwrap();
            for i in 0..3 {
                assert!((h[(i, i)] - bare[(i, i)] - r.joints[i].drive.armature).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let r = three_link();
        let ok = [0.1, 0.2, 0.3];
        assert_eq!(
            inverse_dynamics(&r, &ok, &[0.0; 2], &ok),
            Err(RneaError::WrongLength { vector: "qd", got: 2, want: 3 })
        );
        assert_eq!(mass_matrix(&r, &[0.0; 4]), Err(RneaError::WrongLength { vector: "q", got: 4, want: 3 }));
        let err = inverse_dynamics(&r, &ok, &ok, &[0.0, f64::INFINITY, 0.0]).unwrap_err();
        assert_eq!(err, RneaError::NonFinite { vector: "qdd", joint: 2, joint_name: "j".into(), value: f64::INFINITY });
        assert!(matches!(
            rigid_body_torques(&r, &ok, &ok, &ok, [0.0, f64::NAN, 0.0]),
            Err(RneaError::NonFiniteGravity { axis: 1, .. })
        ));
        assert!(matches!(
            coriolis_torques(&r, &[f64::NAN; 3], &ok),
            Err(RneaError::NonFinite { vector: "q", joint: 1, .. })
        ));
        let mut short = vec![0.0; 2];
        assert_eq!(
            Workspace::new(3).inverse_dynamics(&r, &ok, &ok, &ok, &mut short),
            Err(RneaError::WrongLength { vector: "tau", got: 2, want: 3 })
        );
    }
}
