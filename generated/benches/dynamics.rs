//! Every generated function of the PUMA 560 and the 7-DOF Panda-geometry arm against the numeric Newton–Euler
//! recursion (inverse dynamics) and its column-by-column inertia matrix, in the same run.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use generated::{Panda, Puma560};
use nalgebra::DMatrix;
use std::hint::black_box;
use symdyn::dynamics::rnea::Workspace;
use symdyn::robot::Robot;
use symdyn_model::RobotModel;

fn bench_robot<const N: usize, const B: usize>(c: &mut Criterion, name: &str, model: &impl RobotModel<N, B>) {
    let (robot, _) = Robot::load(name, None, None).expect("built-in robot");
    let beta = model.nominal_base_parameters();
    let q: [f64; N] = std::array::from_fn(|i| 0.3 + 0.1 * i as f64);
    let qd: [f64; N] = std::array::from_fn(|i| 0.5 - 0.2 * i as f64);
    let qdd: [f64; N] = std::array::from_fn(|i| -0.4 + 0.15 * i as f64);
    let tau = model.inverse_dynamics(&q, &qd, &qdd, &beta);
    let mut group = c.benchmark_group(name);
    group.bench_function(format!("inverse_dynamics_{name}"), |b| {
        b.iter(|| model.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd), black_box(&beta)))
    });
    group.bench_function(format!("mass_matrix_{name}"), |b| {
        b.iter(|| model.mass_matrix(black_box(&q), black_box(&beta)))
    });
    group.bench_function(format!("coriolis_matrix_{name}"), |b| {
        b.iter(|| model.coriolis_matrix(black_box(&q), black_box(&qd), black_box(&beta)))
    });
    group.bench_function(format!("gravity_torques_{name}"), |b| {
        b.iter(|| model.gravity_torques(black_box(&q), black_box(&beta)))
    });
    group.bench_function(format!("slotine_li_regressor_{name}"), |b| {
        b.iter(|| model.slotine_li_regressor(black_box(&q), black_box(&qd), black_box(&qd), black_box(&qdd)))
    });
    group.bench_function(format!("forward_dynamics_{name}"), |b| {
        b.iter(|| model.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau), black_box(&beta)))
    });
    let mut ws = Workspace::new(N);
    let mut out = vec![0.0; N];
    group.bench_function(format!("rnea_inverse_dynamics_{name}"), |b| {
        b.iter(|| {
            ws.inverse_dynamics(&robot, black_box(&q), black_box(&qd), black_box(&qdd), &mut out).expect("valid state")
        })
    });
    let mut h = DMatrix::zeros(N, N);
    group.bench_function(format!("rnea_mass_matrix_{name}"), |b| {
        b.iter(|| ws.mass_matrix(&robot, black_box(&q), &mut h).expect("valid state"))
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "puma560", &Puma560);
    bench_robot(c, "panda", &Panda);
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
