//! Monte-Carlo checks of the reported IV covariance under coloured equation noise: over 200 seeded realizations of an
//! ARX system, the standard deviations that IV reports must match the spread of its estimates.
//!
//! The reported standard deviation of a parameter is summarized by the root mean square of `√cov_ii` over the
//! realizations, the spread by the sample standard deviation of the estimates, and their ratio must lie in
//! [`RATIO_RANGE`]. With 200 realizations the sample standard deviation is itself uncertain by about 5 %
//! (`1/√(2·200)`); the range leaves room for that and for the small-sample bias of a covariance estimate, not for a
//! formula that ignores the colour of the noise. The white-noise IV formula `σ̂² (ZᵀH)⁻¹ ZᵀZ (HᵀZ)⁻¹` — what
//! `iv::estimate` reported before it used the sandwich estimate — fails both tests: run against that version, the
//! ratios were 0.59–1.22 in open loop (it understates the spread of `a₂`) and 1.0–4.1 for the paper's joint in closed
//! loop (it overstates most parameters' spread 2–4 times), where the sandwich gives 0.95–1.02 and 0.93–1.06. The
//! open-loop test recomputes the white-noise formula and checks that it fails.

#[path = "support/section2.rs"]
mod section2;

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use section2::{N, closed_loop, gaussian, work_cycle};
use symdyn_ident::joint::arx::iv::{self, Instruments, IvOptions};
use symdyn_ident::joint::arx::{Estimate, Series, ls};

/// Realizations per test.
const REALIZATIONS: u64 = 200;
/// Accepted range of the reported over the empirical standard deviation.
const RATIO_RANGE: (f64, f64) = (0.7, 1.4);
/// The plant `A = 1 − 1.5z⁻¹ + 0.7z⁻²`, `B = z⁻¹ + 0.5z⁻²`.
const PLANT_A: [f64; 2] = [-1.5, 0.7];
const PLANT_B: [f64; 2] = [1.0, 0.5];
/// The pole of the equation noise `v = e/(1 − 0.9 z⁻¹)`.
const NOISE_POLE: f64 = 0.9;

/// `n` samples of random steps: levels uniform in `[−1, 1]`, each held for a random number of samples in `hold`.
fn random_steps(rng: &mut ChaCha8Rng, n: usize, hold: (usize, usize)) -> Vec<f64> {
    let mut out = Vec::with_capacity(n + hold.1);
    while out.len() < n {
        let level = 2.0 * rng.random::<f64>() - 1.0;
        out.extend(std::iter::repeat_n(level, rng.random_range(hold.0..=hold.1)));
    }
    out.truncate(n);
    out
}

/// `y(t)` of `A y = B x + v` from the past.
fn plant_output(y: &[f64], x: &[f64], v: f64, t: usize) -> f64 {
    (0..2).filter(|i| t > *i).fold(v, |s, i| s - PLANT_A[i] * y[t - i - 1] + PLANT_B[i] * x[t - i - 1])
}

/// 400 samples of the plant in open loop, driven by random steps held 10–30 samples, with equation noise
/// `e/(1 − 0.9 z⁻¹)`, `σ_e = 0.3`.
fn open_loop(rng: &mut ChaCha8Rng) -> Series {
    let n = 400;
    let x = random_steps(rng, n, (10, 30));
    let (mut y, mut v) = (vec![0.0; n], 0.0);
    for t in 0..n {
        v = NOISE_POLE * v + 0.3 * gaussian(rng);
        y[t] = plant_output(&y, &x, v, t);
    }
    Series { input: x, output: y, reference: None, ts: 1e-3 }
}

/// 4000 samples of the paper's eq. 9 joint (SCARA axis 2 at 1 ms) under the PD controller
/// `x(t) = 3 (r − y)(t) − 10 (y(t) − y(t−1))` following the work cycle, with equation noise `e/(1 − 0.9 z⁻¹)`,
/// `σ_e = 0.004`: the scenario of `tests/paper_section2.rs`, set out in `tests/support/section2.rs`.
fn papers_joint(rng: &mut ChaCha8Rng) -> Series {
    let r = work_cycle(rng, N);
    closed_loop(&r, rng)
}

/// The white-noise IV covariance `σ̂² (ZᵀH)⁻¹ ZᵀZ (HᵀZ)⁻¹` of an estimate with input instruments, for the
/// instruments of its final model (those of the last IV step, up to the iteration's tolerance).
fn white_noise_covariance(series: &Series, e: &Estimate) -> DMatrix<f64> {
    let (order, delay) = (e.model.order(), e.model.delay);
    let (h, y) = ls::regression(&series.output, &series.input, order, delay);
    let (z, _) = ls::regression(&e.model.simulate(&series.input), &series.input, order, delay);
    let p = DVector::from_vec(e.model.parameters());
    let sigma2 = (&y - &h * &p).norm_squared() / (h.nrows() - h.ncols()) as f64;
    let zh_inverse = (z.transpose() * &h).try_inverse().expect("ZᵀH is invertible");
    &zh_inverse * (z.transpose() * &z) * zh_inverse.transpose() * sigma2
}

/// The ratios, per parameter, of the RMS reported standard deviation to the empirical one, for each kind of
/// covariance in `covariances` (one list of kinds per realization).
fn ratios(estimates: &[Vec<f64>], covariances: &[Vec<DMatrix<f64>>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (k, n) = (estimates.len() as f64, estimates[0].len());
    let sd: Vec<f64> = (0..n)
        .map(|i| {
            let mean = estimates.iter().map(|p| p[i]).sum::<f64>() / k;
            (estimates.iter().map(|p| (p[i] - mean).powi(2)).sum::<f64>() / (k - 1.0)).sqrt()
        })
        .collect();
    let ratios = (0..covariances[0].len())
        .map(|c| (0..n).map(|i| (covariances.iter().map(|cs| cs[c][(i, i)]).sum::<f64>() / k).sqrt() / sd[i]).collect())
        .collect();
    (sd, ratios)
}

/// Estimates every realization of `data` by IV of order `order` with `instruments`; per realization, the parameters
/// and the covariances `[reported, extra(series, estimate)…]`.
fn monte_carlo(
    order: usize,
    instruments: Instruments,
    data: impl Fn(&mut ChaCha8Rng) -> Series,
    extra: impl Fn(&Series, &Estimate) -> Vec<DMatrix<f64>>,
) -> (Vec<Vec<f64>>, Vec<Vec<DMatrix<f64>>>) {
    let options = IvOptions { instruments, ..IvOptions::default() };
    (0..REALIZATIONS)
        .map(|seed| {
            let series = data(&mut ChaCha8Rng::seed_from_u64(seed));
            let e =
                iv::estimate(&series, order, 0, &options).unwrap_or_else(|err| panic!("seed {seed}: IV failed: {err}"));
            let covariances = [e.covariance.clone()].into_iter().chain(extra(&series, &e)).collect();
            (e.model.parameters(), covariances)
        })
        .unzip()
}

fn inside(ratio: &f64) -> bool {
    (RATIO_RANGE.0..=RATIO_RANGE.1).contains(ratio)
}

#[test]
fn iv_standard_deviations_match_the_spread_of_the_estimates_in_open_loop() {
    let (estimates, covariances) =
        monte_carlo(2, Instruments::Input, open_loop, |series, e| vec![white_noise_covariance(series, e)]);
    let (sd, ratios) = ratios(&estimates, &covariances);
    let table = format!(
        "empirical sd {sd:.4?}\nreported / empirical: {:.2?}\nwhite-noise formula: {:.2?}",
        ratios[0], ratios[1]
    );
    println!("{table}");
    assert!(ratios[0].iter().all(inside), "reported sd outside {RATIO_RANGE:?} of the empirical sd:\n{table}");
    assert!(!ratios[1].iter().all(inside), "the white-noise formula should fail this test:\n{table}");
}

#[test]
fn reference_iv_standard_deviations_match_the_spread_of_the_estimates_for_the_papers_joint_in_closed_loop() {
    let (estimates, covariances) = monte_carlo(4, Instruments::Reference, papers_joint, |_, _| Vec::new());
    let (sd, ratios) = ratios(&estimates, &covariances);
    let table = format!("empirical sd {sd:.5?}\nreported / empirical: {:.2?}", ratios[0]);
    println!("{table}");
    assert!(ratios[0].iter().all(inside), "reported sd outside {RATIO_RANGE:?} of the empirical sd:\n{table}");
}
