//! The generated kinematics of the PUMA 560 and the 7-DOF Panda-geometry arm — tip pose, tip Jacobian, `J̇ q̇` —
//! against the numeric recursion over the description's link frames (`symdyn::kinematics::tip_frame`,
//! `tip_jacobian`), in the same run.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use generated::{Panda, Puma560};
use std::hint::black_box;
use symdyn::kinematics::{tip_frame, tip_jacobian};
use symdyn::robot::Robot;
use symdyn_model::RobotKinematics;

fn bench_robot<const N: usize>(c: &mut Criterion, name: &str, model: &impl RobotKinematics<N>) {
    let (robot, _) = Robot::load(name, None, None).expect("built-in robot");
    let q: [f64; N] = std::array::from_fn(|i| 0.3 + 0.1 * i as f64);
    let qd: [f64; N] = std::array::from_fn(|i| 0.5 - 0.2 * i as f64);
    let mut group = c.benchmark_group(name);
    group.bench_function(format!("tip_pose_{name}"), |b| b.iter(|| model.tip_pose(black_box(&q))));
    group.bench_function(format!("tip_jacobian_{name}"), |b| b.iter(|| model.tip_jacobian(black_box(&q))));
    group.bench_function(format!("tip_jacobian_dot_qd_{name}"), |b| {
        b.iter(|| model.tip_jacobian_dot_qd(black_box(&q), black_box(&qd)))
    });
    group.bench_function(format!("link_poses_{name}"), |b| b.iter(|| model.link_poses(black_box(&q))));
    group.bench_function(format!("numeric_tip_frame_{name}"), |b| b.iter(|| tip_frame(&robot, black_box(&q))));
    group.bench_function(format!("numeric_tip_jacobian_{name}"), |b| b.iter(|| tip_jacobian(&robot, black_box(&q))));
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "puma560", &Puma560);
    bench_robot(c, "panda", &Panda);
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
