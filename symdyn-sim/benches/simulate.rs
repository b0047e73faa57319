//! Closed-loop simulation with drives: 10 s of the SCARA at T_s = 5 ms and 1 s of the PUMA 560 3-DOF at
//! T_s = 1 ms, each under a PD + gravity controller of this file, on a composite motion cycle. The default RK4
//! internal step is printed once per robot.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use generated::{Puma5603Dof, Scara};
use std::hint::black_box;
use symdyn_control::motion::{MotionCycle, Profile};
use symdyn_control::{Controller, Measurement, Reference, RobotModel};
use symdyn_sim::{Actuation, Drive, Drives, Simulation};

/// PD + gravity with the controller's own parameter copy.
struct PdGravity<M, const N: usize, const B: usize> {
    model: M,
    beta: [f64; B],
    kp: [f64; N],
    kd: [f64; N],
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Controller<N> for PdGravity<M, N, B> {
    fn step(&mut self, _t: f64, _dt: f64, m: &Measurement<N>, r: &Reference<N>) -> [f64; N] {
        let g = self.model.gravity_torques(&m.q, &self.beta);
        std::array::from_fn(|j| self.kp[j] * (r.q[j] - m.q[j]) + self.kd[j] * (r.qd[j] - m.qd[j]) + g[j])
    }
}

const RAMP: Profile = Profile::Trapezoidal { ramp_fraction: 0.25 };

fn scara(c: &mut Criterion) {
    let beta = Scara.nominal_base_parameters();
    let home = [0.0, 0.0, 0.05, 0.0];
    // Joint groups in turn, dwells, back home: 5 s per round, run twice.
    let cycle = MotionCycle::builder(home)
        .move_joints(&[(0, 1.0), (1, -0.8)], 1.2, RAMP)
        .dwell(0.3)
        .move_joints(&[(2, 0.15), (3, 1.5)], 0.8, RAMP)
        .dwell(0.3)
        .move_to([-0.6, 0.9, 0.1, -1.0], 1.2, RAMP)
        .move_to(home, 1.2, Profile::Quintic)
        .build(2)
        .expect("valid cycle");
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    let drives = Drives::sized_for_motion(&Scara, &beta, &cycle, 0.01, gear).expect("sizable");
    let sim = Simulation::new(Scara, beta, Actuation::Drives(drives), 5e-3).expect("valid plant");
    let controller =
        || PdGravity { model: Scara, beta, kp: [2500.0, 1500.0, 2e5, 400.0], kd: [150.0, 60.0, 1e4, 20.0] };
    let log = sim.run(&mut controller(), &cycle, 10.0).expect("runs");
    eprintln!(
        "simulate_scara_10s_drives: internal step {:?} s, {} RHS evaluations, max tracking error {:?}, {} saturated samples",
        log.internal_step,
        log.stats.evaluations,
        log.max_tracking_error(),
        log.saturated_samples()
    );
    c.bench_function("simulate_scara_10s_drives", |b| {
        b.iter(|| sim.run(&mut controller(), black_box(&cycle), 10.0).expect("runs"))
    });
}

fn puma(c: &mut Criterion) {
    let beta = Puma5603Dof.nominal_base_parameters();
    let home = [0.0, 0.5, -1.0];
    let cycle = MotionCycle::builder(home)
        .move_joints(&[(0, 0.8), (1, 1.0)], 0.4, RAMP)
        .dwell(0.1)
        .move_joints(&[(2, -0.3)], 0.2, Profile::Quintic)
        .move_to(home, 0.3, RAMP)
        .build(1)
        .expect("valid cycle");
    // The gear ratios of the PUMA 560 description.
    let gear = [-62.6111, 107.815, -53.7063];
    let drives = Drives::sized_for_motion(&Puma5603Dof, &beta, &cycle, 0.005, gear).expect("sizable");
    let sim = Simulation::new(Puma5603Dof, beta, Actuation::Drives(drives), 1e-3).expect("valid plant");
    let controller = || PdGravity { model: Puma5603Dof, beta, kp: [2500.0, 4000.0, 1500.0], kd: [150.0, 200.0, 60.0] };
    let log = sim.run(&mut controller(), &cycle, 1.0).expect("runs");
    eprintln!(
        "simulate_puma560_3dof_1s_drives: internal step {:?} s, {} RHS evaluations, max tracking error {:?}, {} saturated samples",
        log.internal_step,
        log.stats.evaluations,
        log.max_tracking_error(),
        log.saturated_samples()
    );
    c.bench_function("simulate_puma560_3dof_1s_drives", |b| {
        b.iter(|| sim.run(&mut controller(), black_box(&cycle), 1.0).expect("runs"))
    });
}

criterion_group! {
    name = simulate;
    config = Criterion::default().sample_size(20);
    targets = scara, puma
}
criterion_main!(simulate);
