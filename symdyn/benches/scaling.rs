//! How the paths that never expand the model grow with the chain: code generation (what `symdyn gen` and
//! `robot_model!` run), base parameters (`symdyn params`: numeric reduction and closed forms) and evaluation
//! (`symdyn eval`: H, C, D and τ by the recursions), for TOML chains of 2 to 20 mixed revolute/prismatic joints with
//! general geometry and for two published-style 7-DOF URDFs (vendor rounding and residues; general rotations).
//! Names carry the robot: `gen_chain12`, `params_arm7_vendor`.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use symdyn::codegen::{CodegenOptions, generate};
use symdyn::dynamics::NumericModel;
use symdyn::params::base_parameters;
use symdyn::robot::Robot;
use symdyn::robot::urdf::{UrdfOptions, from_urdf_str};

#[path = "../tests/support/chains.rs"]
mod chains;

fn robots() -> Vec<Robot> {
    let mut all: Vec<Robot> = (2..=20)
        .step_by(2)
        .map(|n| Robot::from_toml_str(&chains::chain_toml(n, n as u64), "chain.toml").expect("parses").0)
        .collect();
    for (file, tip) in [("arm7_vendor.urdf", Some("link7")), ("arm7_general.urdf", None)] {
        let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("test description");
        let options = UrdfOptions { tip: tip.map(str::to_string), ..Default::default() };
        all.push(from_urdf_str(&text, file, &options).expect("loads").0);
    }
    all
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for robot in robots() {
        let name = robot.name.clone();
        let n = robot.dof();
        group.bench_function(format!("gen_{name}"), |b| {
            b.iter(|| generate(std::hint::black_box(&robot), &CodegenOptions::default()).expect("generates"))
        });
        group.bench_function(format!("params_{name}"), |b| {
            b.iter(|| {
                let model = NumericModel::new(std::hint::black_box(&robot)).expect("model");
                base_parameters(&model, &robot).expect("base parameters")
            })
        });
        let model = NumericModel::new(&robot).expect("model");
        let state: Vec<f64> = (0..n).map(|i| 0.1 + 0.01 * i as f64).collect();
        group.bench_function(format!("eval_{name}"), |b| {
            b.iter(|| {
                let p = &model.parameters;
                let h = model.mass_matrix(&state, p).expect("H");
                let c = model.coriolis_matrix(&state, &state, p).expect("C");
                let g = model.gravity_torques(&state, p).expect("D");
                let tau = model.inverse_dynamics(&state, &state, &state, p).expect("tau");
                (h, c, g, tau)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
