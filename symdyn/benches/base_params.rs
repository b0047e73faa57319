//! Base parameters of the 6-DOF PUMA 560 and the 7-DOF panda, with their drive terms: the numeric reduction
//! (random states, stacked regressor, greedy selection, SVD check, `K`), the closed-form grouping (joint frames,
//! backward transfer, numeric finish, final check), and both with their comparison. The model is derived once,
//! outside the timing.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use symdyn::dynamics::SymbolicModel;
use symdyn::params::base_parameters;
use symdyn::params::base_params::{BaseOptions, numeric_base_parameters};
use symdyn::params::grouping::{GroupingOptions, group_parameters};
use symdyn::robot::Robot;

fn base_params(c: &mut Criterion) {
    let mut group = c.benchmark_group("base_params");
    group.sample_size(10);
    for name in ["puma560", "panda"] {
        let (robot, _) = Robot::load(name, None, None).expect("built-in robot");
        let model = SymbolicModel::derive(&robot).expect("derivation succeeds");
        let options = BaseOptions::default();
        group.bench_function(format!("numeric_base_parameters_{name}"), |b| {
            b.iter(|| numeric_base_parameters(std::hint::black_box(&model), &robot, &options).expect("reduces"))
        });
        group.bench_function(format!("closed_form_base_parameters_{name}"), |b| {
            b.iter(|| {
                group_parameters(std::hint::black_box(&model), &robot, &GroupingOptions::default()).expect("groups")
            })
        });
        group.bench_function(format!("base_parameters_{name}"), |b| {
            b.iter(|| base_parameters(std::hint::black_box(&model), &robot).expect("both agree"))
        });
    }
    group.finish();
}

criterion_group!(benches, base_params);
criterion_main!(benches);
