//! Criterion benches of ARX estimation: LS, IV and GLS over orders 1..8 (delay 0) on 25,000 closed-loop samples of
//! the paper's eq. 9 joint model with coloured equation noise.

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_ident::joint::arx::gls::{self, GlsOptions};
use symdyn_ident::joint::arx::iv::{self, IvOptions};
use symdyn_ident::joint::arx::{Series, ls};

/// Samples per data set.
const SAMPLES: usize = 25_000;
/// The paper's eq. 9: `A` and `B` of SCARA axis 2 (1 ms sampling).
const A: [f64; 4] = [-0.828761, -0.281923, -0.481865, 0.592652];
const B: [f64; 4] = [-0.007195, 0.005618, 0.004719, 0.008259];

/// The eq. 9 plant under a proportional position controller `x = 2 (r − y)`, random-step reference, equation noise
/// `e / (1 − 0.9 z⁻¹)`.
fn closed_loop_data() -> Series {
    let mut rng = ChaCha8Rng::seed_from_u64(25_000);
    let (mut x, mut y, mut r, mut v) = (vec![0.0; SAMPLES], vec![0.0; SAMPLES], vec![0.0; SAMPLES], 0.0);
    let mut level = 0.0;
    for t in 0..SAMPLES {
        if t % 50 == 0 {
            level = rng.random_range(-1.0..1.0);
        }
        r[t] = level;
        v = 0.9 * v + 0.002 * (rng.random::<f64>() - 0.5) * 12f64.sqrt();
        let mut s = v;
        for i in 0..4 {
            if t > i {
                s += -A[i] * y[t - i - 1] + B[i] * x[t - i - 1];
            }
        }
        y[t] = s;
        x[t] = 2.0 * (r[t] - y[t]);
    }
    Series { input: x, output: y, reference: Some(r), ts: 1e-3 }
}

fn arx_order_sweep(c: &mut Criterion) {
    let series = closed_loop_data();
    let mut group = c.benchmark_group("arx_order_sweep_25000");
    group.sample_size(10);
    group.bench_function("ls_orders_1_to_8", |bench| {
        bench.iter(|| (1..=8).map(|m| ls::estimate(&series, m, 0).map(|e| e.loss).unwrap_or(f64::NAN)).sum::<f64>())
    });
    let iv_options = IvOptions::default();
    group.bench_function("iv_orders_1_to_8", |bench| {
        bench.iter(|| {
            (1..=8).map(|m| iv::estimate(&series, m, 0, &iv_options).map(|e| e.loss).unwrap_or(f64::NAN)).sum::<f64>()
        })
    });
    let gls_options = GlsOptions::default();
    group.bench_function("gls_orders_1_to_8", |bench| {
        bench.iter(|| {
            (1..=8).map(|m| gls::estimate(&series, m, 0, &gls_options).map(|e| e.loss).unwrap_or(f64::NAN)).sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, arx_order_sweep);
criterion_main!(benches);
