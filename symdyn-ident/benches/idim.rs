//! Criterion bench of the inverse dynamic identification of the 7-DOF Panda model from 20,000 samples (1 kHz,
//! 20 s along an optimized Fourier trajectory, noisy torques): resampling check, zero-phase filtering,
//! differentiation, the parallel-filtered stacked regressor (69 parameters), ordinary and weighted least squares
//! with the essential-parameter search.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use generated::Panda;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn_control::noise::standard_normal;
use symdyn_ident::idim::{
    ExcitationOptions, FrictionTerms, IdentifyOptions, Layout, Record, design_excitation, identify, simulate,
};
use symdyn_model::RobotModel;

/// The simulated run: 20,000 samples with Gaussian torque noise of 0.1 N m.
fn panda_record() -> Record {
    let options = ExcitationOptions { iterations: 20, periods: 2, seed: 1, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&Panda, &options).expect("designed").trajectory;
    let layout = Layout::new(&Panda, &FrictionTerms::default());
    let theta: Vec<f64> = Panda.nominal_base_parameters().iter().copied().chain([0.1; 7]).collect();
    let record = simulate(&Panda, &layout, &theta, &trajectory, 1000.0).expect("simulated");
    let mut record = record.slice(0..20_000);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for tau in &mut record.tau {
        for v in tau.iter_mut() {
            *v += 0.1 * standard_normal(&mut rng);
        }
    }
    record
}

fn bench(c: &mut Criterion) {
    let record = panda_record();
    assert_eq!(record.len(), 20_000);
    // The estimation alone: the consistency check's iterations depend on the estimate, not on the record's length.
    let options = IdentifyOptions { estimation_fraction: None, consistency: None, ..IdentifyOptions::default() };
    let mut group = c.benchmark_group("idim");
    group.sample_size(10);
    group.bench_function("identify_panda_20000", |b| {
        b.iter(|| identify(&Panda, std::hint::black_box(&record), None, &options).expect("identified"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
