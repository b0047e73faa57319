//! The linear model of a real axis: the EMPS benchmark (a DC motor driving a prismatic joint through a ball screw,
//! measured at 1 kHz under its position controller) identified as in the paper's section 2 — structure selection
//! over LS, reference-driven IV and GLS, the fit of the simulated output on the estimation run and on a validation
//! run, and the continuous equivalent.
//!
//! ```text
//! cargo run --release -p symdyn-ident --example emps [-- ESTIMATION.csv [VALIDATION.csv]] [--decimate D] [--no-raw]
//! ```
//!
//! `--no-raw` skips the comparison with the same selection on the raw position (printed last).
//!
//! The files default to `../shared/data/emps/data_emps.csv` and `data_emps_pulses.csv` relative to the workspace
//! root (columns `t_s`, `q_ref_m`, `q_meas_m`, `u_V`; see `../shared/data/README.md`).
//!
//! # What is identified, and how the data are prepared
//!
//! The plant seen by the position controller is the voltage `u_V` → the position `q_meas_m`: an integrator times
//! the velocity dynamics (`M q̈ = g_τ u − F_v q̇ − F_c sign q̇ − offset`). Identified on the raw position, every
//! candidate must place a pole at `z = 1` from data that do not fix it, and any constant force offset in `u`
//! becomes a drift of the simulated output. On the EMPS runs the raw selection's model (printed last) fits well only
//! because that pole lands just outside the unit circle: the slowly growing mode absorbs the drift. With the paper's
//! correction of the pole its fit collapses. So:
//!
//! 1. **Differences.** The velocity `v = Δq/ts` is identified from `u` (the position reference `q_ref_m`, with its
//!    mean removed, drives the reference IV's instruments: it is independent of the noise, and the closed loop's
//!    map from it to `u` is stable). The integrator is known exactly — `q` is the sum of `ts·v` — and is put back
//!    afterwards: `G_q(z) = G_v(z) · T/(1 − z⁻¹)`, `T` the period. The position offset disappears with the
//!    difference.
//! 2. **Input offset.** The mean of `u` over the estimation run is removed (the same value from the validation run):
//!    with an integrator, a constant input offset (the force offset and the asymmetry of the friction) would make
//!    the simulated position drift without bound.
//! 3. **Decimation** (`--decimate D`, default 3). Block `i` of `D` samples gives one sample: the mean velocity over
//!    the block, `(q((i+1)D) − q(iD))/(D ts)`, and the mean of `u` over the next block — aligned like a zero-order
//!    hold, so that the ARX term `b₁ x(i−1)` pairs the velocity over a block with the input over the same block, as
//!    `q(t) − q(t−1)` pairs with `u(t−1)` at the full rate (`D = 1`). Averaging is one linear filter applied to input
//!    and output alike, and a simple anti-aliasing filter. Two reasons: the dead time, and the oversampling. The EMPS
//!    responds to `u` about 6 ms late (the Coulomb friction delays every start, on top of any delay of the drive);
//!    delays 0…3 at 1 kHz reach only 3 ms — the selection then takes the edge of the range, 3 ms — while at `D = 3`
//!    they span 0…9 ms and the 6 ms found lies inside. And at 1 kHz the velocity pole is at `z ≈ 0.996`: the velocity
//!    changes by less per sample than its measurement noise, and the equation error that LS, IV and GLS minimize
//!    weighs the low frequencies — the ones that matter for the position — little. Larger `D` give much the same
//!    model (`K` within 2 %, `T` within 5 %, for `D` from 1 to 10).
//!
//! The fits are of the **simulated** output, from `u` alone: `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)`, for the velocity (the
//! output the structure selection works on) and for the position `q̂ = q(0) + G_q u` at the block ends (the block
//! velocities integrate exactly to them) — the plant the controller sees. The linear model cannot follow the
//! Coulomb friction (about half the force at the cycle's speeds), which bounds both fits.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use symdyn_ident::data::Table;
use symdyn_ident::joint::arx::gls::GlsOptions;
use symdyn_ident::joint::arx::iv::{Instruments, IvOptions};
use symdyn_ident::joint::arx::{ArxModel, Series};
use symdyn_ident::joint::linear::{self, d2c};
use symdyn_ident::joint::structure::{Method, SelectOptions, select};

/// Motor force per volt of the EMPS (`../shared/data/README.md`), to read the model physically.
const GTAU: f64 = 35.15065188;

/// One measured run.
struct Run {
    file: String,
    ts: f64,
    u: Vec<f64>,
    q: Vec<f64>,
    r: Vec<f64>,
}

/// A run prepared for identification (see the module documentation).
struct Prepared {
    /// Velocity series: input `u − offset`, output `v`, reference `q_ref − mean`, block-averaged, period `D ts`.
    series: Series,
    /// The measured position at the block ends.
    q_end: Vec<f64>,
    /// The position before the first block.
    q0: f64,
}

fn load(path: &Path) -> Result<Run, String> {
    let table = Table::read(path).map_err(|e| e.to_string())?;
    let ts = table.uniform_step("t_s").map_err(|e| e.to_string())?;
    let column = |name: &str| table.column(name).map(<[f64]>::to_vec).map_err(|e| e.to_string());
    let file = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()).display().to_string();
    let run = Run { file, ts, u: column("u_V")?, q: column("q_meas_m")?, r: column("q_ref_m")? };
    if run.u.len() < 100 {
        return Err(format!("{}: only {} samples", run.file, run.u.len()));
    }
    Ok(run)
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Differences, offset removal and block averaging over `d` samples, aligned like a zero-order hold: sample `i`
/// of the output is the mean velocity over block `i` (samples `i d … (i+1) d`), sample `i` of the input the mean of
/// `u` over block `i + 1`, so that the ARX term `b₁ x(i−1)` pairs the velocity over a block with the input over the
/// same block — as `q(t) − q(t−1)` pairs with `u(t−1)` at the full rate (`d = 1`).
fn prepare(run: &Run, offset: f64, d: usize) -> Result<Prepared, String> {
    let blocks = (run.u.len() / d).saturating_sub(1);
    if blocks < 100 {
        return Err(format!("{}: {} samples make only {blocks} blocks of {d}: decimate less", run.file, run.u.len()));
    }
    let block_mean = |s: &[f64], i: usize| s[i * d..(i + 1) * d].iter().sum::<f64>() / d as f64;
    let input = (0..blocks).map(|i| block_mean(&run.u, i + 1) - offset).collect();
    let output = (0..blocks).map(|i| (run.q[(i + 1) * d] - run.q[i * d]) / (d as f64 * run.ts)).collect();
    let r_mean = mean(&run.r);
    let reference = (0..blocks).map(|i| block_mean(&run.r, i + 1) - r_mean).collect();
    let q_end = (0..blocks).map(|i| run.q[(i + 1) * d]).collect();
    Ok(Prepared {
        series: Series { input, output, reference: Some(reference), ts: run.ts * d as f64 },
        q_end,
        q0: run.q[0],
    })
}

/// `G_q = G_v · T/(1 − z⁻¹)` with `T` the (decimated) period: `A_q = A_v (1 − z⁻¹)`, `B_q = T B_v`.
fn position_model(velocity: &ArxModel) -> ArxModel {
    // A_v = [1, a₁, …, a_m] (coefficients of z⁰ … z⁻ᵐ); A_v (1 − z⁻¹) has the coefficient c_k − c_{k−1} at z⁻ᵏ.
    let c: Vec<f64> = std::iter::once(1.0).chain(velocity.a.iter().copied()).chain(std::iter::once(0.0)).collect();
    let a = (1..c.len()).map(|k| c[k] - c[k - 1]).collect();
    let b = velocity.b.iter().map(|v| v * velocity.ts).chain(std::iter::once(0.0)).collect();
    ArxModel { a, b, delay: velocity.delay, ts: velocity.ts }
}

/// `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)`.
fn fit_percent(y: &[f64], y_hat: &[f64]) -> f64 {
    let m = mean(y);
    let err = y.iter().zip(y_hat).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    let spread = y.iter().map(|a| (a - m).powi(2)).sum::<f64>().sqrt();
    let f = 100.0 * (1.0 - err / spread);
    if f.is_finite() { f } else { f64::NEG_INFINITY }
}

/// A fit for the table: two decimals, or "diverges" below −999 % (an unstable model's simulation).
fn percent(f: f64) -> String {
    if f >= -999.0 { format!("{f:.2}") } else { "diverges".to_string() }
}

/// The velocity and position fits of the simulated outputs of a velocity model on a prepared run.
fn fits(velocity: &ArxModel, run: &Prepared) -> (f64, f64) {
    let v_hat = velocity.simulate(&run.series.input);
    let q_hat: Vec<f64> = position_model(velocity).simulate(&run.series.input).iter().map(|q| q + run.q0).collect();
    (fit_percent(&run.series.output, &v_hat), fit_percent(&run.q_end, &q_hat))
}

fn default_path(name: &str) -> PathBuf {
    // The workspace root is the parent of this crate's directory.
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("../shared/data/emps").join(name)
}

struct Args {
    estimation: PathBuf,
    validation: PathBuf,
    decimate: usize,
    skip_raw: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut files = Vec::new();
    let mut decimate = 3;
    let mut skip_raw = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--decimate" => {
                decimate = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|d| *d >= 1)
                    .ok_or("--decimate needs a positive integer")?;
            }
            "--no-raw" => skip_raw = true,
            "-h" | "--help" => return Err(String::new()),
            s if s.starts_with("--") => return Err(format!("unknown option {s}")),
            _ => files.push(PathBuf::from(a)),
        }
    }
    if files.len() > 2 {
        return Err(format!("at most two files (estimation, validation), got {}", files.len()));
    }
    let mut files = files.into_iter();
    let estimation = files.next().unwrap_or_else(|| default_path("data_emps.csv"));
    let validation = files.next().unwrap_or_else(|| default_path("data_emps_pulses.csv"));
    for (what, p) in [("estimation", &estimation), ("validation", &validation)] {
        if !p.is_file() {
            return Err(format!(
                "the {what} file {} does not exist: pass the EMPS files as arguments (ESTIMATION.csv VALIDATION.csv)",
                p.display()
            ));
        }
    }
    Ok(Args { estimation, validation, decimate, skip_raw })
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("error: {e}");
            }
            eprintln!("usage: emps [ESTIMATION.csv [VALIDATION.csv]] [--decimate D] [--no-raw]");
            return if e.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE };
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    let estimation = load(&args.estimation)?;
    let validation = load(&args.validation)?;
    if (validation.ts / estimation.ts - 1.0).abs() > 0.01 {
        return Err(format!("the runs have different periods: {} s and {} s", estimation.ts, validation.ts));
    }
    let d = args.decimate;
    let offset = mean(&estimation.u);
    let est = prepare(&estimation, offset, d)?;
    let val = prepare(&validation, offset, d)?;
    println!("estimation: {} ({} samples, ts = {:.6} s)", estimation.file, estimation.u.len(), estimation.ts);
    println!("validation: {} ({} samples)", validation.file, validation.u.len());
    println!(
        "identified: u_V − ({offset:+.5} V, the estimation run's mean) → velocity Δq_meas/ts, block-averaged over {d} \
         sample(s) (period {:.3} ms); the position model is the velocity model times {:.3} ms/(1 − z⁻¹)\n",
        1e3 * estimation.ts * d as f64,
        1e3 * estimation.ts * d as f64
    );

    let methods = vec![
        Method::Ls,
        Method::Iv(IvOptions { instruments: Instruments::Reference, ..IvOptions::default() }),
        Method::Gls(GlsOptions::default()),
    ];
    let started = std::time::Instant::now();
    let table = select(&est.series, &methods, 1..=6, 0..=3, &SelectOptions::default()).map_err(|e| e.to_string())?;
    let elapsed = started.elapsed();
    println!("{}", table.to_text());
    println!("({} candidates in {:.2} s)\n", table.rows.len(), elapsed.as_secs_f64());

    println!("simulated-output fits of every candidate (velocity / position, %):");
    println!("  {:<4} {:>2} {:>2}  {:>17}  {:>17}", "meth", "m", "d", "estimation", "validation");
    for row in &table.rows {
        if let Some(m) = &row.model {
            let (ve, qe) = fits(m, &est);
            let (vv, qv) = fits(m, &val);
            println!(
                "  {:<4} {:>2} {:>2}  {:>8} {:>8}  {:>8} {:>8}",
                row.method,
                row.order,
                row.delay,
                percent(ve),
                percent(qe),
                percent(vv),
                percent(qv)
            );
        }
    }

    let row = table.recommended_row().ok_or("no structure was recommended")?;
    let velocity = row.model.as_ref().ok_or("the recommended row has no model")?;
    let (ve, qe) = fits(velocity, &est);
    let (vv, qv) = fits(velocity, &val);
    println!(
        "\nchosen structure: {} order {} delay {} (period {:.3} ms)",
        row.method,
        row.order,
        row.delay,
        1e3 * velocity.ts
    );
    println!("  velocity model: a = {:?}\n                  b = {:?}", velocity.a, velocity.b);
    if !linear::is_stable(velocity) {
        println!("  WARNING: the recommended velocity model is unstable: poles {:?}", linear::poles(velocity));
    }
    println!("  fit of the simulated velocity: estimation {ve:.2} %, validation {vv:.2} %");
    println!("  fit of the simulated position: estimation {qe:.2} %, validation {qv:.2} %");

    let position = position_model(velocity);
    match d2c(&position) {
        Ok(g) => {
            let f = g.factorized();
            println!("\ncontinuous equivalent of the position model u_V → q_meas_m (zero-order hold):");
            println!("  num(s) = {:?}\n  den(s) = {:?}, dead time {:.4} s", g.num, g.den, g.dead_time);
            println!("  K = {:.5} m/s per V, {} integrator(s)", f.gain, f.integrators);
            for p in &f.time_constants {
                println!("  real pole {:.3} rad/s (T = {:.5} s)", p.root, p.t);
            }
            for p in &f.second_order {
                println!(
                    "  pole pair {:.3} ± j{:.3} rad/s (ω₀ = {:.3} rad/s, D = {:.4})",
                    p.root.re,
                    p.root.im,
                    1.0 / p.t,
                    p.damping
                );
            }
            for z in &f.zero_time_constants {
                println!("  real zero {:.3} rad/s (T = {:.5} s)", z.root, z.t);
            }
            for z in &f.zero_second_order {
                println!(
                    "  zero pair {:.3} ± j{:.3} rad/s (ω₀ = {:.3} rad/s, D = {:.4})",
                    z.root.re,
                    z.root.im,
                    1.0 / z.t,
                    z.damping
                );
            }
            if let ([p], 1) = (f.time_constants.as_slice(), f.integrators) {
                // G = K/(s (1 + T s)) ⇔ M q̈ + F q̇ = g_τ u with F = g_τ/K, M = T g_τ/K.
                println!(
                    "  with g_τ = {GTAU} N/V (the data README): apparent mass g_τ T/K = {:.1} kg, apparent viscous \
                     friction g_τ/K = {:.1} N·s/m (the Coulomb friction lumped into it)",
                    GTAU * p.t / f.gain,
                    GTAU / f.gain
                );
            }
            if d > 1 {
                match linear::c2d(&g, estimation.ts) {
                    Ok(m) => println!(
                        "  at the controller's {:.0} Hz: a = {:?}\n  b = {:?}, delay {}",
                        1.0 / estimation.ts,
                        m.a,
                        m.b,
                        m.delay
                    ),
                    Err(e) => println!("  no {:.0} Hz discrete equivalent: {e}", 1.0 / estimation.ts),
                }
            }
        }
        Err(e) => println!("\nno continuous equivalent of the position model: {e}"),
    }
    if !args.skip_raw {
        raw_comparison(&estimation, &validation, &methods)?;
    }
    Ok(())
}

/// For comparison, the same selection on the raw data (`u_V` → `q_meas_m` at the full rate, no preparation).
fn raw_comparison(estimation: &Run, validation: &Run, methods: &[Method]) -> Result<(), String> {
    let series =
        |run: &Run| Series { input: run.u.clone(), output: run.q.clone(), reference: Some(run.r.clone()), ts: run.ts };
    let (est, val) = (series(estimation), series(validation));
    let table = select(&est, methods, 1..=6, 0..=3, &SelectOptions::default()).map_err(|e| e.to_string())?;
    let row = table.recommended_row().ok_or("raw data: no structure was recommended")?;
    let model = row.model.as_ref().ok_or("raw data: the recommended row has no model")?;
    let fit_est = fit_percent(&est.output, &model.simulate(&est.input));
    let fit_val = fit_percent(&val.output, &model.simulate(&val.input));
    println!(
        "\nfor comparison, the same selection on the raw position (u_V → q_meas_m at {:.0} Hz, no preparation): {} order \
         {} delay {}; fit of the simulated position: estimation {} %, validation {} %",
        1.0 / est.ts,
        row.method,
        row.order,
        row.delay,
        percent(fit_est),
        percent(fit_val)
    );
    let poles = linear::poles(model);
    if let Some(p) = poles.iter().find(|p| p.norm() >= 1.0) {
        let (corrected, _) = linear::stabilize(model, 0.0);
        println!(
            "  its pole nearest z = 1 is at z = {:.7}{:+.7}j, outside the unit circle (s = {:+.4} rad/s): the model is \
             unstable. With the paper's correction of that pole (linear::stabilize, reflected into the circle) the \
             fit is {} % (estimation), {} % (validation)",
            p.re,
            p.im,
            p.norm().ln() / est.ts,
            percent(fit_percent(&est.output, &corrected.simulate(&est.input))),
            percent(fit_percent(&val.output, &corrected.simulate(&val.input)))
        );
    } else if let Some(p) = poles.first() {
        println!("  its pole nearest z = 1 is at z = {:.7} (s = {:+.4} rad/s)", p.re, p.norm().ln() / est.ts);
    }
    Ok(())
}
