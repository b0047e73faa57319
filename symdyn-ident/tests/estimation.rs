//! ARX estimation with known truth: LS, IV and GLS on simulated joints in open and closed loop, with white and
//! coloured equation noise (Lantos 1993, section 2), and the errors for bad data.
//!
//! Consistency is judged over a few seeds: the *bias* of a method is the mean of its estimates minus the truth, and it
//! is compared with the spread of single estimates (the standard deviation over the seeds). A consistent method at
//! N = 4000 has a bias far below one standard deviation; a biased one exceeds it by a clear margin.

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_ident::joint::arx::gls::{self, GlsOptions};
use symdyn_ident::joint::arx::iv::{self, Instruments, IvOptions};
use symdyn_ident::joint::arx::{Estimate, IdentError, Series, ls};

/// Samples per data set.
const N: usize = 4000;
/// A stable second-order plant: `A = 1 − 1.5z⁻¹ + 0.7z⁻²`, `B = z⁻¹ + 0.5z⁻²`.
const PLANT_A: [f64; 2] = [-1.5, 0.7];
const PLANT_B: [f64; 2] = [1.0, 0.5];
/// The paper's eq. 9 (SCARA axis 2 at 1 ms): an integrator-like pole at 0.99978, a lightly damped pair.
const EQ9_A: [f64; 4] = [-0.828761, -0.281923, -0.481865, 0.592652];
const EQ9_B: [f64; 4] = [-0.007195, 0.005618, 0.004719, 0.008259];
/// The noise filter of the coloured equation error `v = e/F`, `F = 1 − 0.9z⁻¹`.
const NOISE_F: [f64; 1] = [-0.9];

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Random steps: levels uniform in `[−1, 1]`, each held for a random number of samples in `hold`.
fn random_steps(rng: &mut ChaCha8Rng, hold: (usize, usize)) -> Vec<f64> {
    let mut out = Vec::with_capacity(N + hold.1);
    while out.len() < N {
        let level = 2.0 * rng.random::<f64>() - 1.0;
        out.extend(std::iter::repeat_n(level, rng.random_range(hold.0..=hold.1)));
    }
    out.truncate(N);
    out
}

/// Equation noise `v = e/F` with white Gaussian `e` of standard deviation `sigma` (`f` empty: white).
fn equation_noise(rng: &mut ChaCha8Rng, sigma: f64, f: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; N];
    for t in 0..N {
        let past: f64 = f.iter().enumerate().filter(|(i, _)| t > *i).map(|(i, fi)| fi * v[t - i - 1]).sum();
        v[t] = sigma * gaussian(rng) - past;
    }
    v
}

/// `y(t)` of `A y = B x + v` from the past.
fn plant_output(a: &[f64], b: &[f64], y: &[f64], x: &[f64], v: f64, t: usize) -> f64 {
    (0..a.len()).filter(|i| t > *i).fold(v, |s, i| s - a[i] * y[t - i - 1] + b[i] * x[t - i - 1])
}

/// The plant driven by `x` in open loop.
fn open_loop(a: &[f64], b: &[f64], x: Vec<f64>, v: &[f64]) -> Series {
    let mut y = vec![0.0; N];
    for t in 0..N {
        y[t] = plant_output(a, b, &y, &x, v[t], t);
    }
    Series { input: x, output: y, reference: None, ts: 1e-3 }
}

/// The plant under the proportional position controller `x(t) = kp (r(t) − y(t))`.
fn closed_loop(a: &[f64], b: &[f64], kp: f64, r: Vec<f64>, v: &[f64]) -> Series {
    let (mut x, mut y) = (vec![0.0; N], vec![0.0; N]);
    for t in 0..N {
        y[t] = plant_output(a, b, &y, &x, v[t], t);
        x[t] = kp * (r[t] - y[t]);
    }
    Series { input: x, output: y, reference: Some(r), ts: 1e-3 }
}

/// Bias and spread of one method over the seeds.
struct Spread {
    method: &'static str,
    mean: Vec<f64>,
    sd: Vec<f64>,
    /// `|mean − truth| / sd` per parameter.
    bias_in_sd: Vec<f64>,
    iterations: Vec<usize>,
}

impl Spread {
    fn new(method: &'static str, estimates: &[Estimate], truth: &[f64]) -> Spread {
        let k = estimates.len() as f64;
        let column = |i: usize| estimates.iter().map(move |e| e.model.parameters()[i]);
        let mean: Vec<f64> = (0..truth.len()).map(|i| column(i).sum::<f64>() / k).collect();
        let sd: Vec<f64> = (0..truth.len())
            .map(|i| (column(i).map(|v| (v - mean[i]).powi(2)).sum::<f64>() / (k - 1.0)).sqrt())
            .collect();
        let bias_in_sd = (0..truth.len()).map(|i| (mean[i] - truth[i]).abs() / sd[i]).collect();
        Spread { method, mean, sd, bias_in_sd, iterations: estimates.iter().map(|e| e.iterations).collect() }
    }

    fn worst(&self) -> f64 {
        self.bias_in_sd.iter().fold(0.0, |m, v| m.max(*v))
    }

    fn report(&self, truth: &[f64]) -> String {
        let cells: Vec<String> = (0..truth.len())
            .map(|i| {
                format!(
                    "{:+.5} (bias {:+.5} = {:.1} sd, sd {:.5})",
                    self.mean[i],
                    self.mean[i] - truth[i],
                    self.bias_in_sd[i],
                    self.sd[i]
                )
            })
            .collect();
        format!("{:>6}: {} iterations {:?}", self.method, cells.join(", "), self.iterations)
    }
}

/// Runs `estimate` on the data of every seed.
fn over_seeds(
    seeds: u64,
    data: impl Fn(&mut ChaCha8Rng) -> Series,
    estimate: impl Fn(&Series) -> Result<Estimate, IdentError>,
) -> Vec<Estimate> {
    (0..seeds)
        .map(|seed| {
            let series = data(&mut ChaCha8Rng::seed_from_u64(seed));
            estimate(&series).unwrap_or_else(|e| panic!("seed {seed}: the estimation failed: {e}"))
        })
        .collect()
}

fn truth(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().chain(b).copied().collect()
}

fn reference_iv() -> IvOptions {
    IvOptions { instruments: Instruments::Reference, ..IvOptions::default() }
}

#[test]
fn ls_is_consistent_with_white_equation_noise() {
    let p = truth(&PLANT_A, &PLANT_B);
    for seed in 0..4 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = random_steps(&mut rng, (1, 5));
        let v = equation_noise(&mut rng, 0.5, &[]);
        let e = ls::estimate(&open_loop(&PLANT_A, &PLANT_B, x, &v), 2, 0).expect("LS");
        let got = e.model.parameters();
        let z: Vec<f64> = (0..4).map(|i| (got[i] - p[i]) / e.covariance[(i, i)].sqrt()).collect();
        assert!(
            z.iter().all(|z| z.abs() < 4.0),
            "seed {seed}: LS {got:?}, truth {p:?}: errors in its own standard deviations {z:?} (want all below 4)"
        );
        assert!((e.loss - 0.25).abs() < 0.03, "seed {seed}: loss {} (want the noise variance 0.25)", e.loss);
        assert_eq!(e.residuals.len(), N - 2);
    }
}

#[test]
fn ls_covariance_is_the_noise_variance_times_the_inverse_gram_matrix() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let x = random_steps(&mut rng, (1, 5));
    let v = equation_noise(&mut rng, 0.5, &NOISE_F);
    let series = open_loop(&PLANT_A, &PLANT_B, x, &v);
    let (order, delay) = (3, 1);
    let e = ls::estimate(&series, order, delay).expect("LS");
    let (h, y) = ls::regression(&series.output, &series.input, order, delay);
    assert_eq!((h.nrows(), h.ncols()), (N - order - delay, 2 * order));
    assert_eq!(h[(0, 0)], -series.output[order + delay - 1], "first row starts with −y(t−1)");
    assert_eq!(h[(0, order)], series.input[order - 1], "then x(t−d−1)");
    // An independent solution: the SVD of H.
    let p = h.clone().svd(true, true).solve(&y, 1e-14).expect("SVD solve");
    let residual = &y - &h * &p;
    let sigma2 = residual.norm_squared() / (h.nrows() - 2 * order) as f64;
    let gram_inverse: DMatrix<f64> = (h.transpose() * &h).try_inverse().expect("HᵀH invertible");
    let want = gram_inverse * sigma2;
    let got = e.model.parameters();
    for i in 0..2 * order {
        assert!((got[i] - p[i]).abs() < 1e-9 * p[i].abs().max(1.0), "p[{i}]: got {}, SVD {}", got[i], p[i]);
        for j in 0..2 * order {
            let (g, w) = (e.covariance[(i, j)], want[(i, j)]);
            assert!(
                (g - w).abs() < 1e-6 * want[(i, i)].abs().max(want[(j, j)].abs()),
                "cov[{i},{j}]: got {g}, want {w}"
            );
        }
    }
}

#[test]
fn coloured_noise_in_open_loop_biases_ls_but_not_iv_or_gls() {
    let p = truth(&PLANT_A, &PLANT_B);
    let data = |rng: &mut ChaCha8Rng| {
        let x = random_steps(rng, (1, 5));
        let v = equation_noise(rng, 0.5, &NOISE_F);
        open_loop(&PLANT_A, &PLANT_B, x, &v)
    };
    let seeds = 6;
    let ls = Spread::new("LS", &over_seeds(seeds, data, |s| ls::estimate(s, 2, 0)), &p);
    let iv = Spread::new("IV", &over_seeds(seeds, data, |s| iv::estimate(s, 2, 0, &IvOptions::default())), &p);
    let gls = Spread::new("GLS", &over_seeds(seeds, data, |s| gls::estimate(s, 2, 0, &GlsOptions::default())), &p);
    let table = format!("truth {p:?}\n{}\n{}\n{}", ls.report(&p), iv.report(&p), gls.report(&p));
    println!("{table}");
    assert!(ls.worst() > 10.0, "LS should be biased by more than 10 sd:\n{table}");
    assert!(iv.worst() < 1.0 && gls.worst() < 1.0, "IV and GLS should be unbiased (below 1 sd):\n{table}");
}

#[test]
fn closed_loop_biases_ls_and_input_iv_but_not_reference_iv_or_gls() {
    let p = truth(&PLANT_A, &PLANT_B);
    let data = |rng: &mut ChaCha8Rng| {
        let r = random_steps(rng, (10, 50));
        let v = equation_noise(rng, 0.2, &NOISE_F);
        closed_loop(&PLANT_A, &PLANT_B, 0.4, r, &v)
    };
    let seeds = 6;
    let ls = Spread::new("LS", &over_seeds(seeds, data, |s| ls::estimate(s, 2, 0)), &p);
    let iv_x = Spread::new("IV(x)", &over_seeds(seeds, data, |s| iv::estimate(s, 2, 0, &IvOptions::default())), &p);
    let iv_r = Spread::new("IV(r)", &over_seeds(seeds, data, |s| iv::estimate(s, 2, 0, &reference_iv())), &p);
    let gls = Spread::new("GLS", &over_seeds(seeds, data, |s| gls::estimate(s, 2, 0, &GlsOptions::default())), &p);
    let table = format!("truth {p:?}\n{}\n{}\n{}\n{}", ls.report(&p), iv_x.report(&p), iv_r.report(&p), gls.report(&p));
    println!("{table}");
    assert!(ls.worst() > 4.0, "LS should be biased by more than 4 sd:\n{table}");
    assert!(iv_x.worst() > 2.5, "IV with input instruments should be biased by more than 2.5 sd:\n{table}");
    assert!(iv_r.worst() < 1.0 && gls.worst() < 1.0, "reference IV and GLS should be unbiased:\n{table}");
}

#[test]
fn the_papers_joint_in_closed_loop_is_recovered_by_reference_iv_and_gls() {
    let p = truth(&EQ9_A, &EQ9_B);
    let data = |rng: &mut ChaCha8Rng| {
        let r = random_steps(rng, (20, 80));
        let v = equation_noise(rng, 0.005, &NOISE_F);
        closed_loop(&EQ9_A, &EQ9_B, 2.0, r, &v)
    };
    let seeds = 4;
    let ls = Spread::new("LS", &over_seeds(seeds, data, |s| ls::estimate(s, 4, 0)), &p);
    let iv_r = Spread::new("IV(r)", &over_seeds(seeds, data, |s| iv::estimate(s, 4, 0, &reference_iv())), &p);
    let gls_runs = over_seeds(seeds, data, |s| gls::estimate(s, 4, 0, &GlsOptions::default()));
    let gls = Spread::new("GLS", &gls_runs, &p);
    let table = format!("truth {p:?}\n{}\n{}\n{}", ls.report(&p), iv_r.report(&p), gls.report(&p));
    println!("{table}");
    assert!(ls.worst() > 10.0, "LS should be biased by more than 10 sd:\n{table}");
    assert!(iv_r.worst() < 1.5 && gls.worst() < 1.5, "reference IV and GLS should be unbiased:\n{table}");
    for e in &gls_runs {
        let f1 = e.noise_filter[0];
        assert!((f1 - NOISE_F[0]).abs() < 0.05, "GLS noise filter {:?}, want f1 ≈ {}", e.noise_filter, NOISE_F[0]);
    }
}

#[test]
fn gls_with_filter_order_zero_is_ls() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let x = random_steps(&mut rng, (1, 5));
    let v = equation_noise(&mut rng, 0.5, &NOISE_F);
    let series = open_loop(&PLANT_A, &PLANT_B, x, &v);
    let ls = ls::estimate(&series, 2, 1).expect("LS");
    let gls = gls::estimate(&series, 2, 1, &GlsOptions { filter_order: 0, ..GlsOptions::default() }).expect("GLS");
    assert_eq!(gls, ls);
}

/// Clean data for the error tests: plant 1 in closed loop, with a reference.
fn good_series() -> Series {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let r = random_steps(&mut rng, (10, 50));
    let v = equation_noise(&mut rng, 0.2, &[]);
    closed_loop(&PLANT_A, &PLANT_B, 0.4, r, &v)
}

/// The error of each method (LS, IV, reference IV, GLS) on `series`.
fn all_methods(series: &Series, order: usize, delay: usize) -> Vec<(&'static str, Result<Estimate, IdentError>)> {
    vec![
        ("LS", ls::estimate(series, order, delay)),
        ("IV", iv::estimate(series, order, delay, &IvOptions::default())),
        ("IV(r)", iv::estimate(series, order, delay, &reference_iv())),
        ("GLS", gls::estimate(series, order, delay, &GlsOptions::default())),
    ]
}

#[test]
fn a_nan_is_reported_with_its_sample() {
    let mut series = good_series();
    series.output[123] = f64::NAN;
    for (method, result) in all_methods(&series, 2, 0) {
        match result {
            Err(IdentError::NotFinite { signal: "output", sample: 123, .. }) => {}
            other => panic!("{method}: got {other:?}, want NotFinite for output sample 123"),
        }
    }
}

#[test]
fn too_few_samples_for_the_order_are_reported() {
    let mut series = good_series();
    let (order, delay) = (2, 1);
    // N − m − d − 2m ≥ 1 is needed: 3m + d + 1 = 8 samples.
    for s in [&mut series.output, &mut series.input] {
        s.truncate(7);
    }
    series.reference.as_mut().expect("reference").truncate(7);
    for (method, result) in all_methods(&series, order, delay) {
        match result {
            Err(IdentError::TooFewSamples { samples: 7, needed, .. }) if needed >= 8 => {}
            other => panic!("{method}: got {other:?}, want TooFewSamples with 7 samples"),
        }
    }
    let mut series = good_series();
    for s in [&mut series.output, &mut series.input] {
        s.truncate(8);
    }
    series.reference = None;
    let e = ls::estimate(&series, order, delay);
    assert!(e.is_ok(), "8 samples are enough for order 2, delay 1: got {e:?}");
}

#[test]
fn a_constant_input_or_output_is_not_exciting() {
    let mut series = good_series();
    series.input.iter_mut().for_each(|x| *x = 0.25);
    for (method, result) in all_methods(&series, 2, 0) {
        match result {
            Err(IdentError::NotExciting { reason }) if reason.contains("input is constant") => {}
            other => panic!("{method}: got {other:?}, want NotExciting: the input is constant"),
        }
    }
    let mut series = good_series();
    series.output.iter_mut().for_each(|y| *y = -3.0);
    match ls::estimate(&series, 2, 0) {
        Err(IdentError::NotExciting { reason }) if reason.contains("output is constant") => {}
        other => panic!("got {other:?}, want NotExciting: the output is constant"),
    }
}

#[test]
fn an_order_above_the_noise_free_plant_is_collinear() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let x = random_steps(&mut rng, (1, 5));
    let series = open_loop(&PLANT_A, &PLANT_B, x, &[0.0; N]);
    let exact = ls::estimate(&series, 2, 0).expect("the true order");
    let p = exact.model.parameters();
    let want = truth(&PLANT_A, &PLANT_B);
    assert!(p.iter().zip(&want).all(|(g, w)| (g - w).abs() < 1e-9), "noise-free LS {p:?}, want {want:?}");
    match ls::estimate(&series, 3, 0) {
        Err(IdentError::NotExciting { reason }) if reason.contains("collinear") && reason.contains("order 3") => {}
        other => panic!("got {other:?}, want NotExciting: the regressors are collinear (order 3)"),
    }
}

#[test]
fn reference_iv_needs_a_reference_and_a_varying_one() {
    let mut series = good_series();
    series.reference = None;
    match iv::estimate(&series, 2, 0, &reference_iv()) {
        Err(IdentError::NeedsReference { .. }) => {}
        other => panic!("got {other:?}, want NeedsReference"),
    }
    let mut series = good_series();
    series.reference = Some(vec![1.0; N]);
    match iv::estimate(&series, 2, 0, &reference_iv()) {
        Err(IdentError::NotExciting { reason }) if reason.contains("reference is constant") => {}
        other => panic!("got {other:?}, want NotExciting: the reference is constant"),
    }
}

#[test]
fn invalid_options_and_orders_are_rejected() {
    let series = good_series();
    let checks: Vec<(&str, Result<Estimate, IdentError>)> = vec![
        ("order 0", ls::estimate(&series, 0, 0)),
        ("IV max_iterations 0", iv::estimate(&series, 2, 0, &IvOptions { max_iterations: 0, ..IvOptions::default() })),
        ("IV tolerance NaN", iv::estimate(&series, 2, 0, &IvOptions { tolerance: f64::NAN, ..IvOptions::default() })),
        (
            "GLS max_iterations 0",
            gls::estimate(&series, 2, 0, &GlsOptions { max_iterations: 0, ..GlsOptions::default() }),
        ),
        ("GLS tolerance −1", gls::estimate(&series, 2, 0, &GlsOptions { tolerance: -1.0, ..GlsOptions::default() })),
    ];
    for (what, result) in checks {
        assert!(matches!(result, Err(IdentError::InvalidOption(_))), "{what}: got {result:?}, want InvalidOption");
    }
}

#[test]
fn a_delayed_plant_is_recovered_by_iv_and_gls() {
    let (p, delay) = (truth(&PLANT_A, &PLANT_B), 3);
    for seed in 0..3 {
        let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
        let x = random_steps(&mut rng, (1, 5));
        let v = equation_noise(&mut rng, 0.5, &NOISE_F);
        // B z⁻ᵈ x is B applied to the input delayed by d samples.
        let delayed: Vec<f64> = (0..N).map(|t| if t >= delay { x[t - delay] } else { 0.0 }).collect();
        let mut series = open_loop(&PLANT_A, &PLANT_B, delayed, &v);
        series.input = x;
        let iv = iv::estimate(&series, 2, delay, &IvOptions::default()).expect("IV");
        let gls = gls::estimate(&series, 2, delay, &GlsOptions::default()).expect("GLS");
        let ls = ls::estimate(&series, 2, delay).expect("LS");
        // IV is the least efficient of the three here; LS is off by about 40 %.
        for (method, e, at_most) in [("IV", &iv, 0.08), ("GLS", &gls, 0.05), ("LS", &ls, f64::INFINITY)] {
            let got = e.model.parameters();
            let error: f64 = got.iter().zip(&p).map(|(g, w)| (g - w).powi(2)).sum::<f64>().sqrt();
            let norm: f64 = p.iter().map(|w| w * w).sum::<f64>().sqrt();
            println!("seed {seed} {method}: {got:?}, relative error {:.4}", error / norm);
            let relative = error / norm;
            assert!(relative < at_most, "seed {seed} {method}: {got:?}, truth {p:?}, relative error {relative}");
            if method == "LS" {
                assert!(relative > 0.2, "seed {seed}: LS {got:?} should be biased, relative error {relative}");
            }
            assert_eq!(e.model.delay, delay);
        }
    }
}
