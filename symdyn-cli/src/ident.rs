//! `symdyn ident`: a joint's linear ARX model from measured data — LS, IV and GLS over a range of orders and delays,
//! the structure table, the recommended model with its poles and continuous equivalent, the fit on a validation run,
//! and a plot of measured against simulated output.
//!
//! The fit is `100·(1 − ‖y − ŷ‖/‖y − ȳ‖)` for the output `ŷ` simulated from the input alone, from zero initial
//! conditions, over the whole record ([`fit_percent`]).

use std::io::Write;
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use nalgebra::Complex;
use serde::Serialize;
use symdyn_ident::data::Table;
use symdyn_ident::joint::arx::IdentError;
use symdyn_ident::joint::arx::gls::GlsOptions;
use symdyn_ident::joint::arx::iv::{Instruments, IvOptions};
use symdyn_ident::joint::arx::{ArxModel, Series};
use symdyn_ident::joint::linear::{poles, zeros};
use symdyn_ident::joint::structure::{Method, SelectOptions, StructureTable, fit_percent, select_with_progress};

use crate::d2c::{Continuous, ContinuousJson, continuous_of, parse_period, parse_rate};
use crate::format::{g5, signed_sum, z_power};
use crate::plot::{self, Panel};

/// Which estimation methods to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodChoice {
    /// Least squares (Householder QR).
    Ls,
    /// Instrumental variables: reference-driven instruments with --reference, input-driven ones otherwise.
    Iv,
    /// Generalized least squares with an AR noise filter (order --filter-order).
    Gls,
    /// LS, IV and GLS; the recommendation ranks their choices.
    All,
}

/// Arguments of `symdyn ident`.
///
/// Ranges are inclusive: `--orders 1..8` tries the orders 1 to 8; `1..=8` means the same, and a single number
/// one order (or delay) only.
#[derive(Debug, Clone, clap::Args)]
pub struct IdentArgs {
    /// The measured data: a CSV file with a header row of column names, every cell a number.
    #[arg(value_name = "DATA.csv")]
    pub data: PathBuf,
    /// The column of the plant input (e.g. the voltage or D/A value).
    #[arg(long, value_name = "COL")]
    pub input: String,
    /// The column of the plant output (e.g. the position).
    #[arg(long, value_name = "COL")]
    pub output: String,
    /// Sampling period in seconds.
    #[arg(long, value_name = "SECONDS", value_parser = parse_period)]
    pub ts: f64,
    /// The column of the closed loop's reference signal; IV then uses reference-driven instruments.
    #[arg(long, value_name = "COL")]
    pub reference: Option<String>,
    /// A time column (s): checked to be uniform and to agree with --ts within 1 %; also the plot's time axis.
    #[arg(long, value_name = "COL")]
    pub time: Option<String>,
    /// The estimation method(s).
    #[arg(long, value_enum, default_value_t = MethodChoice::All)]
    pub method: MethodChoice,
    /// Model orders to try: FIRST..LAST, both included (1..8 is 1 to 8; 1..=8 means the same), or one number.
    #[arg(long, value_name = "RANGE", default_value = "1..8")]
    pub orders: String,
    /// Delays in samples to try: FIRST..LAST, both included (0..3 is 0 to 3), or one number.
    #[arg(long, value_name = "RANGE", default_value = "0..3")]
    pub delays: String,
    /// Order of the GLS noise filter.
    #[arg(long, value_name = "N", default_value_t = GlsOptions::default().filter_order)]
    pub filter_order: usize,
    /// A second data set (same column names) on which the chosen model's simulated-output fit is reported.
    #[arg(long, value_name = "OTHER.csv")]
    pub validate: Option<PathBuf>,
    /// Draw measured against simulated output, and the input, to FILE (.png or .svg).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Real poles slower than this (rad/s) count as integrators for the continuous gain K (default: 0.001/ts).
    #[arg(long, value_name = "RAD_PER_S", value_parser = parse_rate)]
    pub integrator_below: Option<f64>,
    /// Print exactly one JSON object on stdout (no table, no progress on stderr): method, order, delay, a, b,
    /// fit_percent, validation_fit_percent (null without --validate) and continuous {gain, poles, zeros}.
    #[arg(long)]
    pub json: bool,
}

/// The JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct IdentJson {
    /// `ls`, `iv` or `gls`.
    pub method: String,
    /// The order `m`.
    pub order: usize,
    /// The delay `d` (samples).
    pub delay: usize,
    /// `a₁ … a_m`.
    pub a: Vec<f64>,
    /// `b₁ … b_m`.
    pub b: Vec<f64>,
    /// Simulated-output fit on the estimation data (%).
    pub fit_percent: f64,
    /// Simulated-output fit on the validation data (%), if given (absent otherwise: the output never holds `null`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation_fit_percent: Option<f64>,
    /// The continuous equivalent; absent when it does not exist (e.g. a negative real discrete pole) or overflows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuous: Option<ContinuousJson>,
}

/// A data file read and checked.
struct Data {
    /// The file.
    path: PathBuf,
    /// The signals.
    series: Series,
    /// The time axis (the time column, or `k·ts`).
    time: Vec<f64>,
}

/// Reads the data, selects the structure, reports and plots.
pub fn run(args: &IdentArgs, out: &mut impl Write) -> Result<()> {
    // Cheap checks first.
    let orders = parse_range("--orders", &args.orders)?;
    let delays = parse_range("--delays", &args.delays)?;
    if *orders.start() == 0 {
        bail!("--orders {}: order 0 is no model; the orders start at 1", args.orders);
    }
    if let Some(path) = &args.plot {
        plot::check_path(path)?;
    }
    let mut files = crate::output::Outputs::new().input(&args.data).output("--plot", args.plot.as_deref());
    if let Some(validate) = &args.validate {
        files = files.input(validate);
    }
    files.check()?;
    let methods = methods(args);
    let options = SelectOptions::default();
    let candidates = methods
        .len()
        .saturating_mul(orders.end() - orders.start() + 1)
        .saturating_mul(delays.end() - delays.start() + 1);
    if candidates > options.max_candidates {
        return Err(anyhow::Error::new(IdentError::TooManyCandidates { candidates, max: options.max_candidates }))
            .with_context(|| format!("--orders {} --delays {}", args.orders, args.delays));
    }
    // The smallest candidate's rows: LS needs 3·order + delay + 1.
    let needed = (
        3 * orders.start() + delays.start() + 1,
        format!("an ARX model of order {} with delay {}", orders.start(), delays.start()),
    );
    let data = read_data(&args.data, args, args.reference.as_deref(), &needed)?;
    let validation = match &args.validate {
        Some(path) => Some(read_data(path, args, None, &(2, "a validation fit".to_string()))?),
        None => None,
    };
    let names: Vec<String> = methods.iter().map(|m| describe(m, args)).collect();
    let samples = data.series.output.len();
    if !args.json {
        crate::note!(
            "identifying {}: {} × orders {}..{} × delays {}..{} = {candidates} candidates on {samples} samples …",
            data.path.display(),
            names.join(", "),
            orders.start(),
            orders.end(),
            delays.start(),
            delays.end(),
        );
    }
    let started = Instant::now();
    let bar = crate::format::progress_bar(candidates as u64, "structure search: candidate", args.json);
    let table =
        select_with_progress(&data.series, &methods, orders.clone(), delays.clone(), &options, &mut |done, _| {
            bar.set_position(done as u64)
        });
    bar.finish_and_clear();
    let table = table.map_err(|e| select_error(e, args, &data.path))?;
    if !args.json {
        crate::note!("done in {:.2} s", started.elapsed().as_secs_f64());
    }
    let Some(row) = table.recommended_row() else {
        bail!("{}: no model could be recommended: {}", data.path.display(), table.reason);
    };
    let Some(model) = row.model.clone() else {
        bail!("{}: the recommended candidate has no model: {}", data.path.display(), table.reason);
    };
    let simulated = model.simulate(&data.series.input);
    let fit = fit_percent(&data.series.output, &simulated);
    let validation_sim = validation.as_ref().map(|v| model.simulate(&v.series.input));
    let validation_fit =
        validation.as_ref().zip(validation_sim.as_ref()).map(|(v, s)| fit_percent(&v.series.output, s));
    let continuous = continuous_of(&model, args.integrator_below);
    if let Err(e) = &continuous {
        crate::note!("warning: {e:#}");
    }

    if let Some(path) = &args.plot {
        let mut panels = vec![Panel {
            title: format!("estimation data: {} (fit {} %)", file_name(&data.path), g5(fit)),
            time: &data.time,
            measured: &data.series.output,
            simulated: &simulated,
            input: &data.series.input,
            output_label: format!("output {}", args.output),
            input_label: format!("input {}", args.input),
        }];
        if let (Some(v), Some(s), Some(f)) = (&validation, &validation_sim, validation_fit) {
            panels.push(Panel {
                title: format!("validation data: {} (fit {} %)", file_name(&v.path), g5(f)),
                time: &v.time,
                measured: &v.series.output,
                simulated: s,
                input: &v.series.input,
                output_label: format!("output {}", args.output),
                input_label: format!("input {}", args.input),
            });
        }
        let title = format!(
            "{} ARX model, order {}, delay {}: measured and simulated output",
            row.method,
            model.order(),
            model.delay
        );
        plot::draw(path, &title, &panels)?;
        if !args.json {
            crate::note!("plot written to {}", path.display());
        }
    }

    if args.json {
        let json = IdentJson {
            method: row.method.to_ascii_lowercase(),
            order: model.order(),
            delay: model.delay,
            a: model.a.clone(),
            b: model.b.clone(),
            fit_percent: fit,
            validation_fit_percent: validation_fit,
            continuous: continuous.as_ref().ok().map(Continuous::json),
        };
        serde_json::to_writer(&mut *out, &json)?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "data: {}, {samples} samples, ts = {} s; input `{}`, output `{}`{}",
        data.path.display(),
        g5(args.ts),
        args.input,
        args.output,
        args.reference.as_ref().map(|r| format!(", reference `{r}`")).unwrap_or_default()
    )?;
    writeln!(out)?;
    write!(out, "{}", table.to_text())?;
    writeln!(out)?;
    write_model(&table, &names, &model, out)?;
    writeln!(out, "  fit (simulated output, estimation data): {} %", g5(fit))?;
    if let (Some(v), Some(f)) = (&validation, validation_fit) {
        writeln!(out, "  fit (simulated output, validation data {}): {} %", v.path.display(), g5(f))?;
    }
    if let Some(hint) = best_fit_hint(&table, fit, args) {
        writeln!(out, "{hint}")?;
    }
    writeln!(out)?;
    match &continuous {
        Ok(c) => {
            writeln!(out, "continuous equivalent (zero-order hold):")?;
            c.write_text("  ", out)?;
        }
        Err(e) => writeln!(out, "continuous equivalent: none ({e:#})")?,
    }
    Ok(())
}

/// The error of the structure search with the option or the file it is about.
fn select_error(e: IdentError, args: &IdentArgs, path: &Path) -> anyhow::Error {
    let context = match &e {
        IdentError::RangeTooLarge { what: "order", .. } | IdentError::OrderBeyondLimit { .. } => {
            format!("--orders {}", args.orders)
        }
        IdentError::RangeTooLarge { .. } => format!("--delays {}", args.delays),
        IdentError::TooManyCandidates { .. } => format!("--orders {} --delays {}", args.orders, args.delays),
        _ => format!(
            "{}: cannot identify a model of the output `{}` from the input `{}`",
            path.display(),
            args.output,
            args.input
        ),
    };
    anyhow::Error::new(e).context(context)
}

/// Bytes per sample the structure search holds besides the table: the series, and an estimator's regressions,
/// filtered copies, residuals and simulation (measured: 344 MB at 10⁶ rows of three columns).
const SEARCH_BYTES_PER_SAMPLE: u64 = 48 * 8;

/// Reads one data file: the columns, the time check, the series check.
fn read_data(path: &Path, args: &IdentArgs, reference: Option<&str>, needed: &(usize, String)) -> Result<Data> {
    let file = path.display().to_string();
    if let Ok((rows, columns)) = symdyn_ident::data::estimate_shape(path) {
        let needed = rows.saturating_mul(columns as u64 * 8 + SEARCH_BYTES_PER_SAMPLE);
        symdyn_ident::data::check_memory(&file, &format!("the structure search on about {rows} rows"), needed)?;
    }
    let size = std::fs::metadata(path).map_or(0, |m| m.len());
    let bar = crate::format::progress_bar(size, &format!("reading {file}: byte"), args.json);
    let table = Table::read_with_progress(path, &mut |done, _| bar.set_position(done));
    bar.finish_and_clear();
    let table = table?;
    table.require_rows(needed.0, &needed.1)?;
    let series = Series::from_table(&table, &args.input, &args.output, reference, args.ts)?;
    let time = match &args.time {
        Some(col) => {
            let step = table.uniform_step(col)?;
            let diff = (step - args.ts).abs() / args.ts;
            if diff > 0.01 {
                bail!(
                    "{}: the time column `{col}` has a step of {} s, but --ts is {} s (they differ by {:.1} %, more \
                     than 1 %)",
                    path.display(),
                    g5(step),
                    g5(args.ts),
                    100.0 * diff
                );
            }
            table.column(col)?.to_vec()
        }
        None => (0..series.output.len()).map(|k| k as f64 * args.ts).collect(),
    };
    series.validate().with_context(|| {
        let reference = reference.map(|r| format!(", reference `{r}`")).unwrap_or_default();
        format!("{}: the columns input `{}`, output `{}`{reference}", path.display(), args.input, args.output)
    })?;
    let y = &series.output;
    if y.iter().all(|v| *v == y[0]) {
        bail!("{}: the output column `{}` is constant: there is nothing to fit", path.display(), args.output);
    }
    let x = &series.input;
    if x.iter().all(|v| *v == x[0]) {
        bail!(
            "{}: the input is constant (column `{}`): it excites nothing, so no model can be told from the data",
            path.display(),
            args.input
        );
    }
    Ok(Data { path: path.to_path_buf(), series, time })
}

/// The methods to run.
fn methods(args: &IdentArgs) -> Vec<Method> {
    let iv = IvOptions {
        instruments: if args.reference.is_some() { Instruments::Reference } else { Instruments::Input },
        ..IvOptions::default()
    };
    let gls = GlsOptions { filter_order: args.filter_order, ..GlsOptions::default() };
    match args.method {
        MethodChoice::Ls => vec![Method::Ls],
        MethodChoice::Iv => vec![Method::Iv(iv)],
        MethodChoice::Gls => vec![Method::Gls(gls)],
        MethodChoice::All => vec![Method::Ls, Method::Iv(iv), Method::Gls(gls)],
    }
}

/// A method with its options, for people.
fn describe(method: &Method, args: &IdentArgs) -> String {
    match method {
        Method::Ls => "LS".into(),
        Method::Iv(o) => match o.instruments {
            Instruments::Reference => {
                format!("IV (instruments driven by the reference `{}`)", args.reference.as_deref().unwrap_or("?"))
            }
            Instruments::Input => "IV (instruments driven by the input)".into(),
        },
        Method::Gls(o) => format!("GLS (noise filter of order {})", o.filter_order),
    }
}

/// The chosen model: equations, parameters with standard deviations, poles and zeros.
fn write_model(table: &StructureTable, names: &[String], model: &ArxModel, out: &mut impl Write) -> Result<()> {
    let Some(row) = table.recommended_row() else { return Ok(()) };
    let method = names.get(row.method_index).map_or(row.method, String::as_str);
    writeln!(
        out,
        "chosen model: {method}, order m = {}, delay d = {}, ts = {} s",
        model.order(),
        model.delay,
        g5(model.ts)
    )?;
    let a: Vec<f64> = std::iter::once(1.0).chain(model.a.iter().copied()).collect();
    writeln!(out, "  A(z⁻¹) = {}", z_poly(&a, 0))?;
    writeln!(out, "  B(z⁻¹) = {}", z_poly(&model.b, 1))?;
    if model.delay > 0 {
        writeln!(out, "  A(z⁻¹) y(t) = B(z⁻¹) x(t − {})", model.delay)?;
    } else {
        writeln!(out, "  A(z⁻¹) y(t) = B(z⁻¹) x(t)")?;
    }
    let estimate = row.estimate.as_ref();
    writeln!(out, "  {:<6} {:>14} {:>12}", "param", "estimate", "std. dev.")?;
    let parameters = model.parameters();
    let m = model.order();
    for (i, p) in parameters.iter().enumerate() {
        let name = if i < m { format!("a{}", i + 1) } else { format!("b{}", i - m + 1) };
        let sd = estimate
            .and_then(|e| e.covariance.get((i, i)).copied())
            .filter(|v| v.is_finite() && *v >= 0.0)
            .map_or_else(|| "-".to_string(), |v| format!("{:.3e}", v.sqrt()));
        writeln!(out, "  {name:<6} {p:>14.8} {sd:>12}")?;
    }
    if let Some(e) = estimate {
        if !e.noise_filter.is_empty() {
            let f: Vec<f64> = std::iter::once(1.0).chain(e.noise_filter.iter().copied()).collect();
            writeln!(out, "  noise filter F(z⁻¹) = {}", z_poly(&f, 0))?;
        }
        if e.iterations > 1 || !e.converged {
            writeln!(
                out,
                "  iterations: {}{}",
                e.iterations,
                if e.converged { " (converged)" } else { " (NOT converged: the last iterate is shown)" }
            )?;
        }
    }
    let p = poles(model);
    writeln!(out, "  poles (z):")?;
    for z in &p {
        writeln!(out, "    {}", z_root(*z))?;
    }
    let unstable: Vec<&Complex<f64>> = p.iter().filter(|z| z.norm() >= 1.0).collect();
    if !unstable.is_empty() {
        writeln!(
            out,
            "  note: {} pole(s) on or outside the unit circle: the simulated output drifts or diverges; a pole that \
             drifted just past z = 1 is an integrator estimated slightly unstable (the paper corrects it)",
            unstable.len()
        )?;
    }
    let z = zeros(model);
    if z.is_empty() {
        writeln!(out, "  zeros (z): none")?;
    } else {
        writeln!(out, "  zeros (z):")?;
        for v in &z {
            writeln!(out, "    {}", z_root(*v))?;
        }
    }
    Ok(())
}

/// A note when another candidate of the table simulates the output clearly better (by more than 5 points) than the
/// recommended one, with the options that keep it — the recommendation weighs residual tests and FPE, which coloured
/// or nonlinear real data (friction, quantization) can defeat.
fn best_fit_hint(table: &StructureTable, fit: f64, args: &IdentArgs) -> Option<String> {
    let (row, best) = table.best_fit_row()?;
    if !(best > fit + 5.0 || (!fit.is_finite() && best.is_finite())) {
        return None;
    }
    let method = row.method.to_ascii_lowercase();
    let reference = args.reference.as_ref().map(|r| format!(" --reference {r}")).unwrap_or_default();
    Some(format!(
        "  note: {} m={} d={} simulates the output better (fit {} %); to keep it: --method {method} --orders {} \
         --delays {}{}",
        row.method,
        row.order,
        row.delay,
        g5(best),
        row.order,
        row.delay,
        if method == "iv" { reference } else { String::new() }
    ))
}

/// A discrete root with its modulus.
fn z_root(z: Complex<f64>) -> String {
    let value = if z.im == 0.0 {
        g5(z.re)
    } else {
        format!("{} {} {}j", g5(z.re), if z.im < 0.0 { '−' } else { '+' }, g5(z.im.abs()))
    };
    format!("{value:<28} |z| = {}", g5(z.norm()))
}

/// `c₀ + c₁ z⁻¹ + …` for coefficients starting at the power `z^-first`.
fn z_poly(c: &[f64], first: usize) -> String {
    signed_sum(c.iter().enumerate().map(|(i, &v)| {
        let power = first + i;
        let magnitude = format!("{:.8}", v.abs());
        (v < 0.0, if power == 0 { magnitude } else { format!("{magnitude} {}", z_power(power)) })
    }))
}

/// The file name of `path` for titles.
fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// Parses `FIRST..LAST` (inclusive), `FIRST..=LAST` or a single number for option `flag`.
pub fn parse_range(flag: &str, text: &str) -> Result<RangeInclusive<usize>> {
    let number = |s: &str| -> Result<usize> {
        s.trim().parse::<usize>().with_context(|| {
            format!("{flag} {text}: `{}` is not a whole number (write FIRST..LAST, e.g. 1..8, or one number)", s.trim())
        })
    };
    let (first, last) = match text.split_once("..") {
        Some((a, b)) => (number(a)?, number(b.strip_prefix('=').unwrap_or(b))?),
        None => {
            let v = number(text)?;
            (v, v)
        }
    };
    if first > last {
        bail!("{flag} {text}: the range is empty; give the smaller bound first, e.g. {last}..{first}");
    }
    Ok(first..=last)
}

#[cfg(test)]
mod tests {
    use super::parse_range;

    #[test]
    fn ranges_are_inclusive() {
        assert_eq!(parse_range("--orders", "1..8").expect("range"), 1..=8);
        assert_eq!(parse_range("--orders", "2..=4").expect("range"), 2..=4);
        assert_eq!(parse_range("--delays", " 3 ").expect("one number"), 3..=3);
        let e = parse_range("--orders", "8..1").expect_err("reversed").to_string();
        assert!(e.contains("empty") && e.contains("1..8"), "{e}");
        let e = parse_range("--orders", "1..x").expect_err("not a number").to_string();
        assert!(e.contains("`x` is not a whole number"), "{e}");
    }
}
