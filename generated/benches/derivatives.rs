//! The derivative functions of the PUMA 560 and the 7-DOF Panda-geometry arm against central finite differences of
//! the generated inverse and forward dynamics (`4N` and `6N` calls), in the same run.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use generated::{Panda, Puma560};
use std::hint::black_box;
use symdyn_model::RobotDerivatives;

/// `∂f/∂x` by central differences, `[i][j] = ∂f_i/∂x_j`.
fn central_difference<const N: usize>(x: &[f64; N], at: impl Fn(&[f64; N]) -> [f64; N]) -> [[f64; N]; N] {
    let mut m = [[0.0; N]; N];
    for j in 0..N {
        let h = 1e-5 * x[j].abs().max(1.0);
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        let (fp, fm) = (at(&plus), at(&minus));
        for i in 0..N {
            m[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    m
}

fn bench_robot<const N: usize, const B: usize>(c: &mut Criterion, name: &str, model: &impl RobotDerivatives<N, B>) {
    let beta = model.nominal_base_parameters();
    let q: [f64; N] = std::array::from_fn(|i| 0.3 + 0.1 * i as f64);
    let qd: [f64; N] = std::array::from_fn(|i| 0.5 - 0.2 * i as f64 + 0.05);
    let qdd: [f64; N] = std::array::from_fn(|i| -0.4 + 0.15 * i as f64);
    let tau = model.inverse_dynamics(&q, &qd, &qdd, &beta);
    let mut group = c.benchmark_group(name);
    group.bench_function(format!("inverse_dynamics_derivatives_{name}"), |b| {
        b.iter(|| model.inverse_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&qdd), black_box(&beta)))
    });
    group.bench_function(format!("inverse_dynamics_central_differences_{name}"), |b| {
        b.iter(|| {
            let (q, qd, qdd, beta) = (black_box(&q), black_box(&qd), black_box(&qdd), black_box(&beta));
            let dq = central_difference(q, |x| model.inverse_dynamics(x, qd, qdd, beta));
            let dqd = central_difference(qd, |x| model.inverse_dynamics(q, x, qdd, beta));
            (dq, dqd)
        })
    });
    group.bench_function(format!("forward_dynamics_derivatives_{name}"), |b| {
        b.iter(|| model.forward_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&tau), black_box(&beta)))
    });
    group.bench_function(format!("forward_dynamics_central_differences_{name}"), |b| {
        b.iter(|| {
            let (q, qd, tau, beta) = (black_box(&q), black_box(&qd), black_box(&tau), black_box(&beta));
            let dq = central_difference(q, |x| model.forward_dynamics(x, qd, tau, beta));
            let dqd = central_difference(qd, |x| model.forward_dynamics(q, x, tau, beta));
            let dtau = central_difference(tau, |x| model.forward_dynamics(q, qd, x, beta));
            (dq, dqd, dtau)
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "puma560", &Puma560);
    bench_robot(c, "panda", &Panda);
}

criterion_group!(derivatives, benches);
criterion_main!(derivatives);
