//! The paper's section 2 as a test (Lantos 1993): the plant of eq. 9 run in closed loop under a position
//! controller, with coloured noise, 4000 samples at 1 ms — LS is biased, GLS and the reference-driven IV recover the
//! plant, and their continuous equivalents reproduce eq. 10.
//!
//! # The scenario (seeded, self-contained)
//!
//! - **Plant**: eq. 9, `G(z⁻¹) = B/A` of order 4 without delay, `ts = 1 ms`. It has a slow pole at `z = 0.99978`
//!   (`s = −0.22 rad/s`, the integrator of eq. 10), a real pole at `0.828` (`T1 = 5.29 ms`), a lightly damped pair at
//!   `|z| = 0.846`, 126° (`−167 ± j2202 rad/s`), and a zero outside the unit circle (`z = 1.62`, non-minimum phase).
//! - **Controller**: a discrete PD with the derivative on the measurement (no derivative kick at the reference
//!   steps), `x(t) = K_P (r(t) − y(t)) − K_D (y(t) − y(t−1))` with `K_P = 3`, `K_D = 10`. With the plant's gain
//!   `K ≈ 24.4 s⁻¹` this is a position loop of about 70 rad/s; the derivative damps the pair of closed-loop poles that
//!   the pure P loop puts at `|z| = 0.93`. The closed-loop poles (roots of `A + B (K_P + K_D − K_D z⁻¹)`, see
//!   [`closed_loop_characteristic`]) all lie inside `|z| < 0.89` — checked below.
//! - **Reference**: a composite work cycle like the paper's: holds of 150–350 ms alternating with steps and with
//!   ramps of 150–400 ms between random positions in ±20 (at least 5 apart).
//! - **Noise**: the paper's GLS model (eq. 8), `A y = B x + e/F` with `F = 1 − 0.9 z⁻¹` and white Gaussian `e`,
//!   `σ_e = 0.004` — i.e. the output carries the coloured disturbance `e/(A F)`, a drifting (integrated) noise as a
//!   joint has from its unmodelled forces. The equation error `e/F` is coloured, and the feedback makes it
//!   correlated with the regressors: the situation in which the paper expects LS to be biased.
//!
//! # What is checked, and why these tolerances
//!
//! The thresholds come from a sweep of seeds 0…29 of this scenario (`cargo run --release -p symdyn-ident --example
//! paper_section2 -- --sweep 30`; this test runs seed 1993): the largest parameter error in standard deviations
//! `max |p̂ᵢ − pᵢ|/σᵢ` was 52–62 for LS and at most 3.6 for GLS and 3.3 for the reference IV; the largest relative
//! frequency-response error over 20…1500 rad/s was 8.8–11.2 % for LS and at most 1.4 % (GLS) and 2.2 % (IV). So LS
//! must be off by more than 10 σ and 6 %, GLS and IV within 5 σ and 4 %. The band starts at 20 rad/s because below
//! it the response depends on the exact place of the slow pole near `z = 1`, which closed-loop data do not fix (and
//! which eq. 10 replaces by an integrator anyway). In 24 of the 30 runs LS's model has no continuous equivalent of the
//! form of eq. 10, and where it has one its resonance is 7–9 times too damped.
//!
//! The continuous equivalents (the slow real pole taken as eq. 10's integrator) are checked for bias over 16 seeded
//! runs (seeds 0…15): the mean of each feature (`K`, `T1`, `D`, `T2`, the zeros, the pole pair) must lie within
//! `4 s/√16` of the printed eq. 10, `s` the spread of the runs — the identification error — plus 0.5 % of the value
//! for the printed rounding and the 0.15 % by which the paper's `K` and `T1` differ from the exact conversion of
//! eq. 9 (`tests/linear_tools.rs` checks eq. 9 → eq. 10 itself); `K` and `T1` must moreover be within 5 % in every
//! run. The spread is measured rather than propagated from the estimates' covariances, so that this check does not
//! depend on them (the example's `--sweep` compares both: the spread of the estimates about the truth over the mean
//! reported σ is 0.9–1.25 for every parameter of GLS and of the reference IV with its sandwich covariance, 0.75–1.2
//! for `K` and `D`; the white-noise IV formula `σ̂² (ZᵀH)⁻¹ZᵀZ(HᵀZ)⁻¹` would overstate most parameters' spread 2–4
//! times and understate that of `K` about 3 times).

use std::sync::OnceLock;

use nalgebra::Complex;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_ident::arx::gls::{self, GlsOptions};
use symdyn_ident::arx::iv::{self, Instruments, IvOptions};
use symdyn_ident::arx::{ArxModel, Estimate, Series, ls};
use symdyn_ident::linear::{d2c, roots};

/// Sampling period (s).
const TS: f64 = 1e-3;
/// Samples, as in the paper.
const N: usize = 4000;
/// Seed of the run.
const SEED: u64 = 1993;
/// Eq. 9: `a₁…a₄`.
const EQ9_A: [f64; 4] = [-0.828761, -0.281923, -0.481865, 0.592652];
/// Eq. 9: `b₁…b₄`.
const EQ9_B: [f64; 4] = [-0.007195, 0.005618, 0.004719, 0.008259];
/// PD controller gains.
const KP: f64 = 3.0;
const KD: f64 = 10.0;
/// Noise: `σ_e` and the pole of `1/F`.
const SIGMA_E: f64 = 0.004;
const NOISE_POLE: f64 = 0.9;
/// A real continuous pole slower than this (rad/s) counts as eq. 10's integrator.
const INTEGRATOR_RATE: f64 = 10.0;

/// Eq. 10 as printed: `K`, `T1`, `D`, `T2` (`= 1/|pole pair|`; the OCR's "0.000052803" lost a 4), the
/// non-minimum-phase zero, the pole pair and the zero pair.
const EQ10: [(&str, f64); 9] = [
    ("K", 24.3666),
    ("T1 (s)", 0.00528626),
    ("D", 0.0756408),
    ("T2 (s)", 0.000452803),
    ("NMP zero (rad/s)", 469.0),
    ("pole pair Re", -167.0),
    ("pole pair Im", 2202.0),
    ("zero pair Re", -184.0),
    ("zero pair Im", 2043.0),
];

fn eq9() -> ArxModel {
    ArxModel { a: EQ9_A.to_vec(), b: EQ9_B.to_vec(), delay: 0, ts: TS }
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The work cycle: holds alternating with steps and ramps between random positions in ±20.
fn work_cycle(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    let mut r = Vec::with_capacity(n + 800);
    let mut level = 0.0f64;
    let mut step = true;
    while r.len() < n {
        let hold = rng.random_range(150..350);
        r.extend(std::iter::repeat_n(level, hold));
        let mut target = level;
        while (target - level).abs() < 5.0 {
            target = 20.0 * (2.0 * rng.random::<f64>() - 1.0);
        }
        if !step {
            let len = rng.random_range(150..400);
            r.extend((1..len).map(|k| level + (target - level) * k as f64 / len as f64));
        }
        level = target;
        step = !step;
    }
    r.truncate(n);
    r
}

/// Runs eq. 9 under the PD controller: `A y = B x + e/F`, `x(t) = K_P (r − y)(t) − K_D (y(t) − y(t−1))`.
fn closed_loop(r: &[f64], rng: &mut ChaCha8Rng) -> Series {
    let n = r.len();
    let (mut x, mut y) = (vec![0.0; n], vec![0.0; n]);
    let mut v = 0.0;
    for t in 0..n {
        v = NOISE_POLE * v + SIGMA_E * gaussian(rng);
        let mut yt = v;
        for i in 0..4 {
            if t > i {
                yt += -EQ9_A[i] * y[t - i - 1] + EQ9_B[i] * x[t - i - 1];
            }
        }
        y[t] = yt;
        let previous = if t > 0 { y[t - 1] } else { 0.0 };
        x[t] = KP * (r[t] - yt) - KD * (yt - previous);
    }
    Series { input: x, output: y, reference: Some(r.to_vec()), ts: TS }
}

/// The closed-loop characteristic polynomial in `z⁻¹` (lowest power first): with `x = K_P r − (K_P + K_D) y +
/// K_D z⁻¹ y`, it is `A + B (K_P + K_D − K_D z⁻¹)`.
fn closed_loop_characteristic() -> Vec<f64> {
    let mut c = vec![1.0, EQ9_A[0], EQ9_A[1], EQ9_A[2], EQ9_A[3], 0.0];
    for (i, b) in EQ9_B.iter().enumerate() {
        c[i + 1] += (KP + KD) * b;
        c[i + 2] -= KD * b;
    }
    c
}

/// `G(e^{jωts})` of an ARX model.
fn frequency_response(m: &ArxModel, omega: f64) -> Complex<f64> {
    let zinv = Complex::from_polar(1.0, -omega * m.ts);
    let horner = |c: &[f64]| c.iter().rev().fold(Complex::new(0.0, 0.0), |acc, v| (acc + v) * zinv);
    let delay = zinv.powu(m.delay as u32);
    horner(&m.b) * delay / (Complex::new(1.0, 0.0) + horner(&m.a))
}

/// The largest `|Ĝ − G| / |G|` over 40 log-spaced frequencies in 20…1500 rad/s.
fn frequency_response_error(m: &ArxModel) -> f64 {
    let truth = eq9();
    (0..40)
        .map(|k| 20.0 * (1500.0f64 / 20.0).powf(k as f64 / 39.0))
        .map(|w| {
            let g = frequency_response(&truth, w);
            ((frequency_response(m, w) - g) / g).norm()
        })
        .fold(0.0, f64::max)
}

/// The largest parameter error in standard deviations of the estimate, and its index.
fn max_standardized_error(e: &Estimate) -> (f64, usize) {
    let truth = eq9().parameters();
    e.model
        .parameters()
        .iter()
        .zip(&truth)
        .enumerate()
        .map(|(i, (p, t))| ((p - t).abs() / e.covariance[(i, i)].sqrt(), i))
        .fold((0.0, 0), |best, c| if c.0 > best.0 { c } else { best })
}

/// The features of eq. 10 (in the order of [`EQ10`]) of a model's continuous equivalent, with the slow real pole
/// taken as the integrator.
fn eq10_features(m: &ArxModel) -> Result<[f64; 9], String> {
    let g = d2c(m).map_err(|e| e.to_string())?;
    let (gi, replaced) = g.with_integrators(INTEGRATOR_RATE);
    let f = gi.factorized();
    let shape = (
        replaced.len(),
        f.integrators,
        f.time_constants.len(),
        f.second_order.len(),
        f.zero_time_constants.len(),
        f.zero_second_order.len(),
    );
    if shape != (1, 1, 1, 1, 1, 1) {
        return Err(format!(
            "not the form of eq. 10: (slow poles, integrators, real poles, pole pairs, real zeros, zero pairs) = \
             {shape:?}, want (1, 1, 1, 1, 1, 1); poles {:?}, zeros {:?}",
            g.poles(),
            g.zeros()
        ));
    }
    let (pair, zpair) = (f.second_order[0], f.zero_second_order[0]);
    Ok([
        f.gain,
        f.time_constants[0].t,
        pair.damping,
        pair.t,
        f.zero_time_constants[0].root,
        pair.root.re,
        pair.root.im,
        zpair.root.re,
        zpair.root.im,
    ])
}

/// The simulated run and the three estimates, computed once for all the tests.
struct Identified {
    series: Series,
    ls: Estimate,
    iv: Estimate,
    gls: Estimate,
}

fn identified() -> &'static Identified {
    static CELL: OnceLock<Identified> = OnceLock::new();
    CELL.get_or_init(|| {
        let mut rng = ChaCha8Rng::seed_from_u64(SEED);
        let r = work_cycle(&mut rng, N);
        let series = closed_loop(&r, &mut rng);
        let ls = ls::estimate(&series, 4, 0).expect("LS estimate");
        let iv_options = IvOptions { instruments: Instruments::Reference, ..IvOptions::default() };
        let iv = iv::estimate(&series, 4, 0, &iv_options).expect("reference-driven IV estimate");
        let gls = gls::estimate(&series, 4, 0, &GlsOptions::default()).expect("GLS estimate");
        Identified { series, ls, iv, gls }
    })
}

#[test]
fn the_pd_controller_stabilizes_eq9() {
    // Times z⁵, the coefficient of z⁻ᵏ becomes that of z⁵⁻ᵏ: the list is already highest power first in z.
    let poles = roots(&closed_loop_characteristic());
    let largest = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    println!("closed-loop poles: {poles:?} (largest |z| = {largest:.4})");
    assert!(largest < 0.9, "closed-loop poles: got largest |z| = {largest:.4}, want < 0.9 (stable, well damped)");

    let s = &identified().series;
    let spread = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err: Vec<f64> = s.reference.as_ref().unwrap().iter().zip(&s.output).map(|(r, y)| r - y).collect();
    let rms = (err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt();
    println!("run: |x| ≤ {:.2}, |y| ≤ {:.2}, rms tracking error {rms:.3}", spread(&s.input), spread(&s.output));
    assert!(spread(&s.output) < 30.0, "the output stays bounded: got max |y| = {:.2}, want < 30", spread(&s.output));
}

#[test]
fn least_squares_is_biased_on_closed_loop_coloured_noise() {
    let id = identified();
    let (z, i) = max_standardized_error(&id.ls);
    let fr = frequency_response_error(&id.ls.model);
    println!(
        "LS: {:?}\n    max |p̂ − p|/σ = {z:.1} (parameter {i}), frequency-response error {:.1} %",
        id.ls.model,
        100.0 * fr
    );
    match eq10_features(&id.ls.model) {
        Ok(f) => println!("    continuous equivalent: {f:?}"),
        Err(e) => println!("    continuous equivalent: {e}"),
    }
    assert!(z > 10.0, "LS bias: got max |p̂ − p|/σ = {z:.1}, want > 10 (a bias far beyond the noise)");
    assert!(fr > 0.06, "LS bias: got a frequency-response error of {:.1} %, want > 6 %", 100.0 * fr);
}

/// The checks shared by the consistent estimators.
fn assert_recovers_the_plant(name: &str, e: &Estimate, max_fr: f64) {
    let (z, i) = max_standardized_error(e);
    let fr = frequency_response_error(&e.model);
    println!(
        "{name}: {:?}\n    {} iterations (converged: {}), max |p̂ − p|/σ = {z:.2} (parameter {i}), frequency-response \
         error {:.2} %",
        e.model,
        e.iterations,
        e.converged,
        100.0 * fr
    );
    assert!(e.converged, "{name}: got no convergence in {} iterations, want convergence", e.iterations);
    assert!(z < 5.0, "{name}: got max |p̂ − p|/σ = {z:.2} (parameter {i}), want < 5 (consistent)");
    assert!(
        fr < max_fr,
        "{name}: got a frequency-response error of {:.2} %, want < {:.0} %",
        100.0 * fr,
        100.0 * max_fr
    );
}

#[test]
fn gls_recovers_the_plant() {
    let e = &identified().gls;
    assert_recovers_the_plant("GLS", e, 0.04);
    println!("    noise filter F: {:?} (the truth: [-0.9], padded with zeros)", e.noise_filter);
    assert!(
        (e.noise_filter[0] + NOISE_POLE).abs() < 0.1,
        "GLS noise filter: got f₁ = {:.3}, want −0.9 ± 0.1",
        e.noise_filter[0]
    );
}

#[test]
fn reference_driven_iv_recovers_the_plant() {
    assert_recovers_the_plant("IV (reference)", &identified().iv, 0.04);
}

/// Runs of the Monte Carlo check of the continuous equivalents (seeds `0 … MC_RUNS − 1`).
const MC_RUNS: u64 = 16;

/// Per method (name), the eq. 10 features of each Monte Carlo run.
type FeatureRuns = Vec<(&'static str, Vec<[f64; 9]>)>;

/// The eq. 10 features of GLS and of the reference IV for each Monte Carlo run.
fn monte_carlo() -> &'static FeatureRuns {
    static CELL: OnceLock<FeatureRuns> = OnceLock::new();
    CELL.get_or_init(|| {
        let mut gls_runs = Vec::new();
        let mut iv_runs = Vec::new();
        for seed in 0..MC_RUNS {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let r = work_cycle(&mut rng, N);
            let series = closed_loop(&r, &mut rng);
            let features = |name: &str, e: Estimate| {
                eq10_features(&e.model)
                    .unwrap_or_else(|err| panic!("seed {seed}, {name}: continuous equivalent: {err}"))
            };
            let g = gls::estimate(&series, 4, 0, &GlsOptions::default()).expect("GLS estimate");
            gls_runs.push(features("GLS", g));
            let iv_options = IvOptions { instruments: Instruments::Reference, ..IvOptions::default() };
            let v = iv::estimate(&series, 4, 0, &iv_options).expect("reference-driven IV estimate");
            iv_runs.push(features("IV (reference)", v));
        }
        vec![("GLS", gls_runs), ("IV (reference)", iv_runs)]
    })
}

#[test]
fn continuous_equivalents_of_gls_and_reference_iv_match_eq10() {
    let truth = eq10_features(&eq9()).expect("eq. 9 has the form of eq. 10");
    let n = MC_RUNS as f64;
    let mut failures = Vec::new();
    for (name, runs) in monte_carlo() {
        println!("{name}: continuous equivalents over {MC_RUNS} runs against eq. 10");
        println!(
            "    {:<18} {:>13} {:>13} {:>11} {:>11} {:>13}",
            "", "mean", "eq. 10", "std", "tolerance", "d2c(eq. 9)"
        );
        for (k, (label, want)) in EQ10.iter().enumerate() {
            let mean = runs.iter().map(|f| f[k]).sum::<f64>() / n;
            let std = (runs.iter().map(|f| (f[k] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let tol = 4.0 * std / n.sqrt() + 0.005 * want.abs();
            println!("    {label:<18} {mean:>13.6e} {want:>13.6e} {std:>11.3e} {tol:>11.3e} {:>13.6e}", truth[k]);
            let err = (mean - want).abs();
            if err.is_nan() || err > tol {
                failures.push(format!(
                    "{name} {label}: got a mean of {mean:.6e}, want {want:.6e} ± {tol:.3e} (4 std/√{MC_RUNS} = {:.3e})",
                    4.0 * std / n.sqrt()
                ));
            }
        }
        // "A few percent" in every single run for the gain and the time constant.
        for (seed, f) in runs.iter().enumerate() {
            for (k, label) in [(0, "K"), (1, "T1")] {
                let rel = (f[k] / EQ10[k].1 - 1.0).abs();
                if rel.is_nan() || rel >= 0.05 {
                    failures.push(format!(
                        "{name} seed {seed} {label}: got {:.6e}, want {:.6e} within 5 % (off by {:.1} %)",
                        f[k],
                        EQ10[k].1,
                        100.0 * rel
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "continuous equivalents differ from eq. 10:\n{}", failures.join("\n"));
}
