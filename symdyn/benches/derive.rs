//! Deriving the whole symbolic model (transforms, partial velocities, D_ij, D_ijk, D_i and the Slotine–Li
//! regressor) from the description text, for the built-in robots.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use symdyn::dynamics::SymbolicModel;
use symdyn::robot::Robot;

fn derive_from_text(name: &str) -> SymbolicModel {
    let d = robots::get(name).expect("built-in robot");
    let (robot, _) = Robot::from_toml_str(d.text, d.file_name).expect("description parses");
    SymbolicModel::derive(&robot).expect("derivation succeeds")
}

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive");
    group.sample_size(20);
    for name in ["puma560", "panda", "puma560_3dof", "scara"] {
        group.bench_function(format!("derive_{name}"), |b| b.iter(|| derive_from_text(std::hint::black_box(name))));
    }
    group.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
