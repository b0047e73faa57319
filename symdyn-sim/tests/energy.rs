//! The plant conserves energy with zero torque and no friction: kinetic energy `½ q̇ᵀ H q̇` plus the potential
//! `U(q) = ∫₀¹ D(s q)·q ds` (gravity torques are `∂U/∂q`; the line integral from q = 0 is path-independent and
//! independent of the simulation) stays constant within integration error, for RK4 and the adaptive step.

mod common;

use common::{ZeroTorque, without_friction};
use generated::{Puma5603Dof, Scara};
use symdyn_control::{Phase, Reference, RobotModel, Trajectory};
use symdyn_sim::{Actuation, DivergenceLimits, Integrator, Log, Simulation};

/// A trajectory that only fixes the initial state (the controller ignores it).
struct Start<const N: usize>([f64; N]);

impl<const N: usize> Trajectory<N> for Start<N> {
    fn duration(&self) -> f64 {
        0.0
    }
    fn reference(&self, _t: f64) -> Reference<N> {
        Reference { q: self.0, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill }
    }
}

/// `U(q) = ∫₀¹ D(s q)·q ds` by composite Simpson (D is smooth; 1000 panels are far below the tolerances).
fn potential<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, q: &[f64; N], beta: &[f64; B]) -> f64 {
    let panels = 1000;
    let h = 1.0 / panels as f64;
    let f = |s: f64| {
        let qs: [f64; N] = std::array::from_fn(|j| s * q[j]);
        let d = model.gravity_torques(&qs, beta);
        (0..N).map(|j| d[j] * q[j]).sum::<f64>()
    };
    let mut sum = f(0.0) + f(1.0);
    for k in 1..panels {
        sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

fn energy<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
    beta: &[f64; B],
) -> (f64, f64) {
    let h = model.mass_matrix(q, beta);
    let mut kinetic = 0.0;
    for i in 0..N {
        for j in 0..N {
            kinetic += 0.5 * qd[i] * h[i][j] * qd[j];
        }
    }
    (kinetic, potential(model, q, beta))
}

/// The largest energy change over the run, relative to the largest kinetic energy reached.
fn drift<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, log: &Log<N>, beta: &[f64; B]) -> f64 {
    let (k0, u0) = energy(model, &log.samples[0].q, &log.samples[0].qd, beta);
    let e0 = k0 + u0;
    let mut worst: f64 = 0.0;
    let mut kmax = k0;
    for s in &log.samples {
        let (k, u) = energy(model, &s.q, &s.qd, beta);
        kmax = kmax.max(k);
        worst = worst.max((k + u - e0).abs());
    }
    worst / kmax
}

fn free_run<M: RobotModel<N, B> + Clone, const N: usize, const B: usize>(
    model: M,
    beta: [f64; B],
    q0: [f64; N],
    qd0: [f64; N],
    integrator: Integrator,
    duration: f64,
) -> Log<N> {
    let sim = Simulation::new(model, beta, Actuation::Ideal, 5e-3)
        .expect("valid plant")
        .with_integrator(integrator)
        .with_initial_state(q0, qd0)
        .with_divergence_limits(DivergenceLimits {
            velocity_factor: 100.0,
            current_factor: 10.0,
            position_margin: 10.0,
        });
    sim.run(&mut ZeroTorque, &Start(q0), duration).expect("a free motion does not diverge")
}

#[test]
fn scara_conserves_energy_without_torque_and_friction() {
    let beta = without_friction(&Scara, &Scara.nominal_base_parameters());
    let (q0, qd0) = ([0.3, -0.5, 0.1, 0.2], [1.5, -2.0, 0.3, 3.0]);
    for (integrator, tol) in
        [(Integrator::Rk4 { step: 0.25e-3 }, 1e-10), (Integrator::Adaptive { tolerance: 1e-9 }, 1e-9)]
    {
        let log = free_run(Scara, beta, q0, qd0, integrator, 1.0);
        let d = drift(&Scara, &log, &beta);
        assert!(d < tol, "{integrator:?}: relative energy drift got {d:e}, want < {tol:e}");
        // The motion really exchanges energy between the terms (joint 3 rises and falls).
        assert!((log.samples.last().unwrap().q[2] - q0[2]).abs() > 0.01, "joint 3 moved under gravity");
    }
}

#[test]
fn puma_3dof_conserves_energy_without_torque_and_friction() {
    let beta = without_friction(&Puma5603Dof, &Puma5603Dof.nominal_base_parameters());
    let (q0, qd0) = ([0.2, 0.5, -1.0], [0.5, -0.3, 0.8]);
    for (integrator, tol) in
        [(Integrator::Rk4 { step: 0.25e-3 }, 1e-10), (Integrator::Adaptive { tolerance: 1e-9 }, 1e-9)]
    {
        let log = free_run(Puma5603Dof, beta, q0, qd0, integrator, 1.0);
        let d = drift(&Puma5603Dof, &log, &beta);
        assert!(d < tol, "{integrator:?}: relative energy drift got {d:e}, want < {tol:e}");
        // Gravity did work: the potential changed by a good fraction of the kinetic energy.
        let (k0, u0) = energy(&Puma5603Dof, &q0, &qd0, &beta);
        let last = log.samples.last().unwrap();
        let (k1, u1) = energy(&Puma5603Dof, &last.q, &last.qd, &beta);
        assert!((u1 - u0).abs() > 0.1 * k0.max(k1), "the arm swung: ΔU = {}", u1 - u0);
    }
}

/// With friction left in, the same free motion loses energy: the check above is not vacuous.
#[test]
fn friction_dissipates_energy() {
    let beta = Puma5603Dof.nominal_base_parameters();
    let (q0, qd0) = ([0.2, 0.5, -1.0], [0.5, -0.3, 0.8]);
    let frictionless = without_friction(&Puma5603Dof, &beta);
    let log = free_run(Puma5603Dof, beta, q0, qd0, Integrator::Rk4 { step: 0.25e-3 }, 0.5);
    let d = drift(&Puma5603Dof, &log, &frictionless);
    assert!(d > 1e-2, "relative energy change with friction got {d:e}, want > 1e-2");
}
