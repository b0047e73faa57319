//! The paper's section 2 (Lantos 1993) as a runnable example: the plant of eq. 9 run in closed loop under a PD
//! position controller with coloured noise (4000 samples at 1 ms), identified by LS, IV (input- and
//! reference-driven instruments) and GLS; the estimates against the truth, and their continuous equivalents against
//! eq. 10.
//!
//! ```text
//! cargo run --release -p symdyn-ident --example paper_section2 [-- --seed S] [-- --sweep N]
//! ```
//!
//! `--seed S` runs one seeded scenario (default 1993, the seed of `tests/paper_section2.rs`) and prints everything;
//! `--sweep N` runs seeds `0 … N−1` and prints one line per seed and the range of each figure — the figures behind the
//! test's thresholds.
//!
//! The scenario — eq. 9, the PD controller `x(t) = 3 (r(t) − y(t)) − 10 (y(t) − y(t−1))`, a work cycle of holds,
//! steps and ramps, and the paper's GLS noise model `A y = B x + e/F` with `F = 1 − 0.9 z⁻¹`, `σ_e = 0.004` — is the
//! one of `tests/paper_section2.rs`, set out in `tests/support/section2.rs` (shared with the tests, see its
//! documentation).

#[path = "../tests/support/section2.rs"]
mod section2;

use std::process::ExitCode;

use nalgebra::Complex;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use section2::{
    EQ10, INTEGRATOR_RATE, KD, KP, N, NOISE_POLE, SIGMA_E, closed_loop, closed_loop_poles, eq9, work_cycle,
};
use symdyn_ident::joint::arx::gls::{self, GlsOptions};
use symdyn_ident::joint::arx::iv::{self, Instruments, IvOptions};
use symdyn_ident::joint::arx::{ArxModel, Estimate, IdentError, Series, ls};
use symdyn_ident::joint::linear::{self, d2c};

/// The default of `--seed`: the seed of `tests/paper_section2.rs`.
const DEFAULT_SEED: u64 = 1993;

/// `G(e^{jωts})` of an ARX model.
fn frequency_response(m: &ArxModel, omega: f64) -> Complex<f64> {
    let zinv = Complex::from_polar(1.0, -omega * m.ts);
    let horner = |c: &[f64]| c.iter().rev().fold(Complex::new(0.0, 0.0), |acc, v| (acc + v) * zinv);
    horner(&m.b) * zinv.powu(m.delay as u32) / (Complex::new(1.0, 0.0) + horner(&m.a))
}

/// The largest `|Ĝ − G|/|G|` over 40 log-spaced frequencies in 20…1500 rad/s.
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

/// `max |p̂ᵢ − pᵢ|/σᵢ`.
fn max_standardized_error(e: &Estimate) -> f64 {
    let truth = eq9().parameters();
    e.model
        .parameters()
        .iter()
        .zip(&truth)
        .enumerate()
        .map(|(i, (p, t))| (p - t).abs() / e.covariance[(i, i)].sqrt())
        .fold(0.0, f64::max)
}

/// The features of eq. 10 (order of [`EQ10`]) of the continuous equivalent, the slow real pole taken as the
/// integrator.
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
            "not the form of eq. 10: (slow poles, integrators, real poles, pairs, real zeros, zero pairs) = {shape:?}"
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

/// The standard deviations of [`eq10_features`] propagated from the estimate's covariance, `√diag(J P Jᵀ)`, with
/// the Jacobian by central differences of step `σᵢ/100`.
fn eq10_sigmas(e: &Estimate) -> Result<[f64; 9], String> {
    let p = e.model.parameters();
    let mut jacobian = nalgebra::DMatrix::zeros(9, p.len());
    for i in 0..p.len() {
        let h = 0.01 * e.covariance[(i, i)].sqrt();
        let at = |delta: f64| {
            let mut q = p.clone();
            q[i] += delta;
            eq10_features(&ArxModel::from_parameters(&q, e.model.delay, e.model.ts))
        };
        let (plus, minus) = (at(h)?, at(-h)?);
        for k in 0..9 {
            jacobian[(k, i)] = (plus[k] - minus[k]) / (2.0 * h);
        }
    }
    let cov = &jacobian * &e.covariance * jacobian.transpose();
    Ok(std::array::from_fn(|k| cov[(k, k)].sqrt()))
}

/// Empirical standard deviation of `v` about `truth` over the mean of the reported `sigma`s.
fn calibration(v: &[f64], sigma: &[f64], truth: f64) -> f64 {
    let n = v.len().max(1) as f64;
    let spread = (v.iter().map(|x| (x - truth).powi(2)).sum::<f64>() / n).sqrt();
    spread / (sigma.iter().sum::<f64>() / n)
}

/// The four estimates of one run, by name.
fn estimates(series: &Series) -> Vec<(&'static str, Result<Estimate, IdentError>)> {
    let iv_input = IvOptions::default();
    let iv_reference = IvOptions { instruments: Instruments::Reference, ..IvOptions::default() };
    vec![
        ("LS", ls::estimate(series, 4, 0)),
        ("IV (input)", iv::estimate(series, 4, 0, &iv_input)),
        ("IV (reference)", iv::estimate(series, 4, 0, &iv_reference)),
        ("GLS", gls::estimate(series, 4, 0, &GlsOptions::default())),
    ]
}

fn run(seed: u64) -> Series {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = work_cycle(&mut rng, N);
    closed_loop(&r, &mut rng)
}

fn report(seed: u64) {
    let truth = eq9();
    println!("Plant (eq. 9), ts = 1 ms: a = {:?}, b = {:?}", truth.a, truth.b);
    let fmt_roots =
        |r: &[Complex<f64>]| r.iter().map(|p| format!("{:.5}{:+.5}j", p.re, p.im)).collect::<Vec<_>>().join(", ");
    println!("  poles {}; zeros {}", fmt_roots(&linear::poles(&truth)), fmt_roots(&linear::zeros(&truth)));
    let cl = closed_loop_poles();
    let largest = cl.iter().map(|p| p.norm()).fold(0.0, f64::max);
    println!(
        "Controller x(t) = {KP} (r − y)(t) − {KD} (y(t) − y(t−1)); closed-loop poles {} (largest |z| = {largest:.4})",
        fmt_roots(&cl)
    );
    let series = run(seed);
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let r = series.reference.as_deref().unwrap_or_default();
    let e: Vec<f64> = r.iter().zip(&series.output).map(|(r, y)| r - y).collect();
    println!(
        "Run (seed {seed}): {N} samples; rms input {:.3}, rms output {:.3}, rms tracking error {:.3}; noise e/F, σ_e = \
         {SIGMA_E}, F = 1 − {NOISE_POLE} z⁻¹\n",
        rms(&series.input),
        rms(&series.output),
        rms(&e)
    );

    let results = estimates(&series);
    println!("Parameters (standardized error (p̂ − p)/σ in brackets):");
    print!("  {:<15}", "");
    for i in 1..=4 {
        print!(" {:>19}", format!("a{i}"));
    }
    for i in 1..=4 {
        print!(" {:>19}", format!("b{i}"));
    }
    println!();
    print!("  {:<15}", "truth");
    for p in truth.parameters() {
        print!(" {p:>19.6}");
    }
    println!();
    for (name, e) in &results {
        print!("  {name:<15}");
        match e {
            Ok(e) => {
                for (i, (p, t)) in e.model.parameters().iter().zip(truth.parameters()).enumerate() {
                    let z = (p - t) / e.covariance[(i, i)].sqrt();
                    print!(" {:>19}", format!("{p:.6} [{z:+.1}]"));
                }
                println!();
            }
            Err(err) => println!(" failed: {err}"),
        }
    }
    println!();
    for (name, e) in &results {
        if let Ok(e) = e {
            println!(
                "  {name:<15} max |p̂ − p|/σ = {:>5.1}, frequency-response error (20…1500 rad/s) {:>5.2} %, {} \
                 iteration(s){}{}",
                max_standardized_error(e),
                100.0 * frequency_response_error(&e.model),
                e.iterations,
                if e.converged { "" } else { " (NOT converged)" },
                if e.noise_filter.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", noise filter F: {:?}",
                        e.noise_filter.iter().map(|f| format!("{f:.3}")).collect::<Vec<_>>()
                    )
                }
            );
        }
    }

    println!("\nContinuous equivalents (zero-order hold, the slow real pole taken as the integrator of eq. 10):");
    let mut columns: Vec<(&str, Result<[f64; 9], String>)> =
        vec![("eq. 10", Ok(EQ10.map(|(_, v)| v))), ("d2c(eq. 9)", eq10_features(&truth))];
    for (name, e) in &results {
        columns.push((name, e.as_ref().map_err(|e| e.to_string()).and_then(|e| eq10_features(&e.model))));
    }
    print!("  {:<18}", "");
    for (name, _) in &columns {
        print!(" {name:>14}");
    }
    println!();
    for (k, (label, _)) in EQ10.iter().enumerate() {
        print!("  {label:<18}");
        for (_, c) in &columns {
            match c {
                Ok(f) => print!(" {:>14.6e}", f[k]),
                Err(_) => print!(" {:>14}", "—"),
            }
        }
        println!();
    }
    for (name, c) in &columns {
        if let Err(err) = c {
            println!("  {name}: no continuous equivalent of the form of eq. 10: {err}");
        }
    }
}

/// Per-seed summary and the ranges over seeds `0 … n−1`.
fn sweep(n: u64) {
    let truth = eq10_features(&eq9()).expect("eq. 9 has the form of eq. 10");
    let names = ["LS", "IV (input)", "IV (reference)", "GLS"];
    // Per method: max z, frequency-response error, K, T1, D relative errors (vs d2c(eq. 9)), d2c failures, no convergence.
    let mut ranges = vec![[(f64::INFINITY, f64::NEG_INFINITY); 5]; names.len()];
    let mut failures = vec![(0usize, 0usize); names.len()];
    // Per method: parameter estimates and their reported σ; K and D with their propagated σ.
    let mut parameters: Vec<Vec<(Vec<f64>, Vec<f64>)>> = vec![Vec::new(); names.len()];
    let mut features: Vec<Vec<([f64; 2], [f64; 2])>> = vec![Vec::new(); names.len()];
    println!("seed | per method: max |p̂ − p|/σ, frequency-response error, K, T1, D errors against d2c(eq. 9)");
    for seed in 0..n {
        let series = run(seed);
        let mut line = format!("{seed:4}");
        for (m, (name, e)) in estimates(&series).iter().enumerate() {
            let Ok(e) = e else {
                line += &format!(" | {name}: failed");
                failures[m].0 += 1;
                continue;
            };
            let mut figures =
                [max_standardized_error(e), 100.0 * frequency_response_error(&e.model), f64::NAN, f64::NAN, f64::NAN];
            let sigmas = (0..e.covariance.nrows()).map(|i| e.covariance[(i, i)].sqrt()).collect();
            parameters[m].push((e.model.parameters(), sigmas));
            match eq10_features(&e.model) {
                Ok(f) => {
                    for (j, k) in [(2, 0), (3, 1), (4, 2)] {
                        figures[j] = 100.0 * (f[k] / truth[k] - 1.0);
                    }
                    if let Ok(sf) = eq10_sigmas(e) {
                        features[m].push(([f[0], f[2]], [sf[0], sf[2]]));
                    }
                }
                Err(_) => failures[m].0 += 1,
            }
            if !e.converged {
                failures[m].1 += 1;
            }
            for (range, v) in ranges[m].iter_mut().zip(figures) {
                if v.is_finite() {
                    *range = (range.0.min(v), range.1.max(v));
                }
            }
            line += &format!(
                " | {name} {:5.1} {:5.1}% K{:+5.1}% T1{:+5.1}% D{:+6.1}%{}",
                figures[0],
                figures[1],
                figures[2],
                figures[3],
                figures[4],
                if e.converged { "" } else { " !" }
            );
        }
        println!("{line}");
    }
    println!("\nranges over {n} seeds (! = not converged):");
    for (m, name) in names.iter().enumerate() {
        let [z, fr, k, t1, d] = ranges[m];
        println!(
            "  {name:<15} max|z| {:.1}…{:.1}, FR error {:.1}…{:.1} %, K {:+.1}…{:+.1} %, T1 {:+.1}…{:+.1} %, D {:+.1}…{:+.1} %; \
             no eq. 10 form {} times, not converged {} times",
            z.0, z.1, fr.0, fr.1, k.0, k.1, t1.0, t1.1, d.0, d.1, failures[m].0, failures[m].1
        );
    }
    println!(
        "\ncovariance check — spread of the estimates about the truth over the mean reported σ (1 = well calibrated):"
    );
    let p_truth = eq9().parameters();
    for (m, name) in names.iter().enumerate() {
        let ratios: Vec<String> = (0..p_truth.len())
            .map(|i| {
                let v: Vec<f64> = parameters[m].iter().map(|(p, _)| p[i]).collect();
                let s: Vec<f64> = parameters[m].iter().map(|(_, s)| s[i]).collect();
                format!("{:.2}", calibration(&v, &s, p_truth[i]))
            })
            .collect();
        let feature = |j: usize| {
            let v: Vec<f64> = features[m].iter().map(|(f, _)| f[j]).collect();
            let s: Vec<f64> = features[m].iter().map(|(_, s)| s[j]).collect();
            calibration(&v, &s, truth[if j == 0 { 0 } else { 2 }])
        };
        println!(
            "  {name:<15} parameters a1…b4 [{}]; K {:.2}, D {:.2} ({} runs with a continuous equivalent)",
            ratios.join(", "),
            feature(0),
            feature(1),
            features[m].len()
        );
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| -> Result<Option<u64>, String> {
        match args.iter().position(|a| a == flag) {
            None => Ok(None),
            Some(i) => args
                .get(i + 1)
                .and_then(|v| v.parse().ok())
                .map(Some)
                .ok_or_else(|| format!("{flag} needs a non-negative integer")),
        }
    };
    if let Some(bad) = args.iter().find(|a| a.starts_with("--") && *a != "--seed" && *a != "--sweep") {
        eprintln!("unknown option {bad}; usage: paper_section2 [--seed S] [--sweep N]");
        return ExitCode::FAILURE;
    }
    match (value("--seed"), value("--sweep")) {
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("{e}; usage: paper_section2 [--seed S] [--sweep N]");
            ExitCode::FAILURE
        }
        (Ok(_), Ok(Some(n))) => {
            sweep(n);
            ExitCode::SUCCESS
        }
        (Ok(seed), Ok(None)) => {
            report(seed.unwrap_or(DEFAULT_SEED));
            ExitCode::SUCCESS
        }
    }
}
