//! Controllers and helpers shared by the simulator's tests: small controllers of the tests' own, written against
//! `symdyn_control::Controller`.
#![allow(dead_code)]

use symdyn_control::motion::{MotionCycle, Profile};
use symdyn_control::{Controller, Measurement, Reference, RobotModel};

/// PD + gravity: `τ = K_P (q_d − q) + K_D (q̇_d − q̇) + D̂(q)` with the controller's own parameter copy.
pub struct PdGravity<M, const N: usize, const B: usize> {
    pub model: M,
    pub beta: [f64; B],
    pub kp: [f64; N],
    pub kd: [f64; N],
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Controller<N> for PdGravity<M, N, B> {
    fn step(&mut self, _t: f64, _dt: f64, m: &Measurement<N>, r: &Reference<N>) -> [f64; N] {
        let g = self.model.gravity_torques(&m.q, &self.beta);
        std::array::from_fn(|j| self.kp[j] * (r.q[j] - m.q[j]) + self.kd[j] * (r.qd[j] - m.qd[j]) + g[j])
    }
}

/// Zero torque.
pub struct ZeroTorque;

impl<const N: usize> Controller<N> for ZeroTorque {
    fn step(&mut self, _t: f64, _dt: f64, _m: &Measurement<N>, _r: &Reference<N>) -> [f64; N] {
        [0.0; N]
    }
}

/// A torque given as a function of the sample index; records every call's time and measurement.
pub struct Scripted<F, const N: usize> {
    pub torque: F,
    pub calls: Vec<(f64, Measurement<N>)>,
}

impl<F: FnMut(usize) -> [f64; N], const N: usize> Controller<N> for Scripted<F, N> {
    fn step(&mut self, t: f64, _dt: f64, m: &Measurement<N>, _r: &Reference<N>) -> [f64; N] {
        let k = self.calls.len();
        self.calls.push((t, *m));
        (self.torque)(k)
    }
}

/// PD + gravity that also reports a fixed estimate vector (to exercise the estimate columns).
pub struct WithEstimates<C> {
    pub inner: C,
    pub estimates: Vec<f64>,
}

impl<C: Controller<N>, const N: usize> Controller<N> for WithEstimates<C> {
    fn step(&mut self, t: f64, dt: f64, m: &Measurement<N>, r: &Reference<N>) -> [f64; N] {
        self.estimates[0] = t;
        self.inner.step(t, dt, m, r)
    }
    fn estimates(&self) -> Option<&[f64]> {
        Some(&self.estimates)
    }
}

/// A copy of `beta` with every friction entry (`FVj`, `FCj`, `FOj`) zeroed, found by name.
pub fn without_friction<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, beta: &[f64; B]) -> [f64; B] {
    let names = model.base_parameter_names();
    let mut b = *beta;
    for (p, name) in names.iter().enumerate() {
        if name.starts_with("FV") || name.starts_with("FC") || name.starts_with("FO") {
            b[p] = 0.0;
        }
    }
    b
}

/// The SCARA's test cycle: joints 1, 2 out and joint 3 up, joint 4 alone, dwells, back home (6.4 s per round).
pub fn scara_cycle(repeats: usize) -> MotionCycle<4> {
    let home = [0.0, 0.0, 0.05, 0.0];
    let ramp = Profile::Trapezoidal { ramp_fraction: 0.25 };
    MotionCycle::builder(home)
        .move_joints(&[(0, 1.0), (1, -0.8)], 1.2, ramp)
        .dwell(0.3)
        .move_joints(&[(2, 0.15)], 0.8, Profile::Quintic)
        .move_joints(&[(3, 1.5)], 0.8, ramp)
        .dwell(0.3)
        .move_to([-0.6, 0.9, 0.1, -1.0], 1.5, ramp)
        .dwell(0.2)
        .move_to(home, 1.3, Profile::Quintic)
        .build(repeats)
        .expect("the SCARA test cycle is valid")
}

/// The PUMA 3-DOF test cycle (3.8 s per round).
pub fn puma_cycle(repeats: usize) -> MotionCycle<3> {
    let home = [0.0, 0.5, -1.0];
    let ramp = Profile::Trapezoidal { ramp_fraction: 0.25 };
    MotionCycle::builder(home)
        .move_joints(&[(0, 0.8), (1, 1.0)], 1.2, ramp)
        .dwell(0.2)
        .move_joints(&[(2, -0.3)], 0.8, Profile::Quintic)
        .dwell(0.2)
        .move_to(home, 1.4, ramp)
        .build(repeats)
        .expect("the PUMA test cycle is valid")
}

/// PD + gravity gains that work for the SCARA with its sized drives.
pub fn scara_pd<const B: usize>(beta: [f64; B]) -> PdGravity<generated::Scara, 4, B>
where
    generated::Scara: RobotModel<4, B>,
{
    PdGravity { model: generated::Scara, beta, kp: [2500.0, 1500.0, 2e5, 400.0], kd: [150.0, 60.0, 1e4, 20.0] }
}

/// PD + gravity gains for the PUMA 3-DOF.
pub fn puma_pd<const B: usize>(beta: [f64; B]) -> PdGravity<generated::Puma5603Dof, 3, B>
where
    generated::Puma5603Dof: RobotModel<3, B>,
{
    PdGravity { model: generated::Puma5603Dof, beta, kp: [2500.0, 4000.0, 1500.0], kd: [150.0, 200.0, 60.0] }
}

/// Asserts `|got − want| ≤ tol`, printing both.
#[track_caller]
pub fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} (tolerance {tol})");
}
