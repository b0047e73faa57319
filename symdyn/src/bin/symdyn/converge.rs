//! `symdyn converge`: the paper's convergence test of the self-tuning adaptive controller. The plant (the compiled
//! model with the description's parameters as the truth, DC-motor drives, current loops, D/A converters, encoders)
//! runs under Slotine–Li control whose estimates start at `scale` × the true base parameters; the command prints the
//! paper-style table (real, estimated, accuracy = 100·real/estimated), the largest tracking error per joint and the
//! number of saturated samples, and draws the paper's figures (path, error, controller output, parameter histories).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use serde::Serialize;
use symdyn_control::Strategy;
use symdyn_model::RobotModel;
use symdyn_sim::Drive;
use symdyn_sim::convergence::{self, ConvergenceConfig, ConvergenceReport};

use crate::args::RobotArgs;
use crate::models::{self, ModelVisitor};
use crate::plot::{self, Chart, Line};

/// The image format of `--plot`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImageFormat {
    /// Portable Network Graphics.
    Png,
    /// Scalable Vector Graphics.
    Svg,
}

/// Arguments of `symdyn converge`.
#[derive(Debug, Clone, clap::Args)]
pub struct ConvergeArgs {
    /// A built-in robot with a compiled model: scara (the paper's Table 1), puma560_3dof (Table 2), puma560, …
    #[arg(value_name = "ROBOT")]
    pub robot: String,
    /// Controller sampling period in seconds (default: 0.005 for scara, 0.001 otherwise, as in the paper).
    #[arg(long, value_name = "SECONDS", value_parser = crate::d2c::parse_period)]
    pub ts: Option<f64>,
    /// Initial estimates = SCALE × the true base parameters (the paper: 5, "scaled up by 500 %").
    #[arg(long, default_value_t = 5.0, value_name = "SCALE", value_parser = positive)]
    pub scale: f64,
    /// Simulated seconds (default: the tuned length for the robot).
    #[arg(long, value_name = "S", value_parser = positive)]
    pub duration: Option<f64>,
    /// A tuning strategy (TOML; see the symdyn_control::strategy docs); default: derived from the parameter graph.
    #[arg(long, value_name = "FILE")]
    pub strategy: Option<PathBuf>,
    /// Draw the figures into this directory (created if missing): path.png, error.png, control.png,
    /// parameters.png.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// The image format of --plot.
    #[arg(long, value_enum, default_value_t = ImageFormat::Png)]
    pub plot_format: ImageFormat,
    /// Write every logged signal at every sampling instant to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub log: Option<PathBuf>,
    /// Print exactly one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// A number > 0.
fn positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a positive number, got {v}")),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// One row of `--json`'s `parameters`.
#[derive(Debug, Serialize)]
struct ParameterJson {
    name: String,
    real: f64,
    estimated: f64,
    accuracy_percent: Option<f64>,
}

/// The `--json` object.
#[derive(Debug, Serialize)]
struct ConvergeJson {
    robot: String,
    parameters: Vec<ParameterJson>,
    max_tracking_error: Vec<f64>,
    saturated_samples: usize,
    simulated_seconds: f64,
}

/// Runs `symdyn converge`.
pub fn run(args: &ConvergeArgs, out: &mut impl Write) -> Result<()> {
    // Everything that can be wrong with the input is checked before the (long) run.
    let robot = RobotArgs { robot: args.robot.clone(), base: None, tip: None }.load()?;
    let strategy_text = match &args.strategy {
        Some(path) => Some((
            path.display().to_string(),
            std::fs::read_to_string(path).with_context(|| format!("cannot read --strategy {}", path.display()))?,
        )),
        None => None,
    };
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create --plot directory {}", dir.display()))?;
    }
    // Gear ratios from the description where it gives them, else the sizing rule's default for the joint's speed.
    let gear: Vec<f64> = robot
        .joints
        .iter()
        .map(|j| j.drive.gear_ratio.unwrap_or_else(|| Drive::default_gear(j.limits.velocity)))
        .collect();
    let ts = args.ts.unwrap_or(if robot.name == "scara" { 0.005 } else { 0.001 });
    let visitor = Converge { args, ts, gear, strategy_text };
    let started = Instant::now();
    let outcome = models::visit(&args.robot, visitor)?;
    let elapsed = started.elapsed().as_secs_f64();

    if args.json {
        serde_json::to_writer(&mut *out, &outcome.json)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", outcome.text)?;
        writeln!(out, "wall time: {elapsed:.1} s ({:.0}× real time)", outcome.json.simulated_seconds / elapsed)?;
    }
    Ok(())
}

/// What a run gives the command.
struct Outcome {
    /// The `--json` object (also the source of the table).
    json: ConvergeJson,
    /// The printed report.
    text: String,
}

/// The run, generic over the compiled model.
struct Converge<'a> {
    args: &'a ConvergeArgs,
    ts: f64,
    gear: Vec<f64>,
    strategy_text: Option<(String, String)>,
}

impl ModelVisitor for Converge<'_> {
    type Output = Outcome;

    fn visit<M, const N: usize, const B: usize>(self, model: M) -> Result<Outcome>
    where
        M: RobotModel<N, B> + Clone + Send + 'static,
    {
        let gear: [f64; N] =
            self.gear.as_slice().try_into().context("the description's joints and the model differ")?;
        let mut config = ConvergenceConfig::defaults(&model, self.ts, gear);
        config.scale = self.args.scale;
        if let Some(duration) = self.args.duration {
            config.duration = duration;
        }
        if let Some((file, text)) = &self.strategy_text {
            let strategy = Strategy::for_model(text, &model).with_context(|| format!("--strategy {file}"))?;
            config.strategy = Some(strategy);
        }
        let report = {
            let bar = progress_bar(config.duration, self.args.json);
            let mut progress = |fraction: f64| bar.set_position((fraction * 1000.0).round() as u64);
            let report = convergence::run(model.clone(), &config, &mut progress);
            bar.finish_and_clear();
            report.with_context(|| format!("the convergence run of `{}` failed", model.name()))?
        };
        if let Some(path) = &self.args.log {
            report.log.save_csv(path).with_context(|| format!("cannot write --log {}", path.display()))?;
        }
        if let Some(dir) = &self.args.plot {
            draw_figures(dir, self.args.plot_format, &model, &report, config.scale)?;
        }
        let json = ConvergeJson {
            robot: report.robot.to_string(),
            parameters: report
                .parameters
                .iter()
                .map(|p| ParameterJson {
                    name: p.name.to_string(),
                    real: p.real,
                    estimated: p.estimated,
                    accuracy_percent: p.accuracy_percent,
                })
                .collect(),
            max_tracking_error: report.max_tracking_error.to_vec(),
            saturated_samples: report.saturated_samples,
            simulated_seconds: report.simulated_seconds,
        };
        let text = table(&report, &model.joint_names(), &config);
        Ok(Outcome { json, text })
    }
}

/// A progress bar on stderr (hidden when stderr is not a terminal, and with --json).
fn progress_bar(duration: f64, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{spinner}} simulating {duration:.0} s [{{bar:40}}] {{percent:>3}}% eta {{eta}}"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// The paper-style table and the summaries; beside the paper's columns, each parameter's share of the joint torque
/// and its judged error (relative error where the parameter carries at least 1 % of a joint's torque, else its error's
/// torque share over 1 %), the measure by which convergence is judged.
fn table<const N: usize, const B: usize>(
    report: &ConvergenceReport<N>,
    joints: &[&str; N],
    config: &ConvergenceConfig<N, B>,
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot: {} — Slotine–Li adaptive control, Ts = {} s, initial estimates {} × true, {} s simulated",
        report.robot, config.sample_period, config.scale, report.simulated_seconds
    );
    let _ = writeln!(s);
    let width = report.parameters.iter().map(|p| p.name.len()).max().unwrap_or(4).max(9);
    let _ = writeln!(
        s,
        "{:>3}  {:<width$}  {:>14}  {:>14}  {:>10}  {:>12}  {:>8}",
        "P", "parameter", "real", "estimated", "accuracy", "torque share", "judged"
    );
    for (k, p) in report.parameters.iter().enumerate() {
        let accuracy = p.accuracy_percent.map_or("—".to_string(), |a| format!("{a:.1} %"));
        let _ = writeln!(
            s,
            "{:>3}  {:<width$}  {:>14.6}  {:>14.6}  {:>10}  {:>10.3} %  {:>6.2} %",
            k + 1,
            p.name,
            p.real,
            p.estimated,
            accuracy,
            100.0 * p.torque_share,
            100.0 * p.judged_error
        );
    }
    let _ = writeln!(s, "accuracy = 100 · real / estimated (— where either is 0), as in the paper's tables");
    let _ = writeln!(
        s,
        "torque share: the largest share of a joint's RMS torque the parameter carries along the motion; judged: the \
         relative error where that share is ≥ 1 %, else the error's torque share over 1 %"
    );
    if let Some((name, worst)) = report.worst() {
        let _ = writeln!(s, "worst judged error: {:.2} % ({name})", 100.0 * worst);
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "max tracking error per joint:");
    for (name, e) in joints.iter().zip(&report.max_tracking_error) {
        let _ = writeln!(s, "  {name:<6} {e:.3e}");
    }
    let _ = writeln!(s, "saturated samples: {}", report.saturated_samples);
    s
}

/// The paper's Figs 2–5: path (reference and actual per joint), tracking error, controller output (torque command
/// and motor current), and parameter histories (each estimate over its true value).
fn draw_figures<M: RobotModel<N, B>, const N: usize, const B: usize>(
    dir: &Path,
    format: ImageFormat,
    model: &M,
    report: &ConvergenceReport<N>,
    scale: f64,
) -> Result<()> {
    let ext = match format {
        ImageFormat::Png => "png",
        ImageFormat::Svg => "svg",
    };
    let log = &report.log;
    let time: Vec<f64> = log.samples.iter().map(|s| s.t).collect();
    let joints = model.joint_names();
    let columns = if N > 3 { 2 } else { N };
    let per_joint = |f: &dyn Fn(&symdyn_sim::Sample<N>, usize) -> f64, j: usize| -> Vec<f64> {
        log.samples.iter().map(|s| f(s, j)).collect()
    };

    let path: Vec<Chart> = (0..N)
        .map(|j| Chart {
            title: format!("path of {}", joints[j]),
            y_label: "position".into(),
            lines: vec![
                Line { label: "reference q_d".into(), time: &time, values: per_joint(&|s, j| s.q_ref[j], j) },
                Line { label: "actual q".into(), time: &time, values: per_joint(&|s, j| s.q[j], j) },
            ],
            y_range: None,
        })
        .collect();
    let error: Vec<Chart> = (0..N)
        .map(|j| Chart {
            title: format!("tracking error of {}", joints[j]),
            y_label: "q_d − q".into(),
            lines: vec![Line { label: "error".into(), time: &time, values: per_joint(&|s, j| s.q_ref[j] - s.q[j], j) }],
            y_range: None,
        })
        .collect();
    let control: Vec<Chart> = (0..N)
        .map(|j| Chart {
            title: format!("controller output of {}", joints[j]),
            y_label: "torque command".into(),
            lines: vec![Line { label: "τ".into(), time: &time, values: per_joint(&|s, j| s.torque[j], j) }],
            y_range: None,
        })
        .collect();
    let names = model.base_parameter_names();
    // Parameter histories, one chart per link group of at most 6 parameters, each estimate over its true value
    // (1 = converged); parameters whose true value is 0 are drawn as the estimate itself.
    let mut parameters = Vec::new();
    for chunk in (0..B).collect::<Vec<_>>().chunks(6) {
        let lines = chunk
            .iter()
            .map(|&b| {
                let real = report.parameters[b].real;
                let values = (0..log.samples.len())
                    .map(|k| {
                        let e = log.estimates(k).get(b).copied().unwrap_or(f64::NAN);
                        if real != 0.0 { e / real } else { e }
                    })
                    .collect();
                let label = if real != 0.0 { format!("{} / real", names[b]) } else { names[b].to_string() };
                Line { label, time: &time, values }
            })
            .collect();
        // The axis spans the initial ratio and a margin; a small parameter's wild excursions are drawn clipped.
        let y_range = Some(-1.0f64.min(1.0 - scale)..(scale.max(1.0) + 1.0));
        parameters.push(Chart {
            title: format!("estimates {}…", names[chunk[0]]),
            y_label: "estimate / real".into(),
            lines,
            y_range,
        });
    }
    let title = |what: &str| format!("{} — {what}", report.robot);
    let figures: [(&str, &str, &Vec<Chart>, usize); 4] = [
        ("path", "path", &path, columns),
        ("error", "tracking error", &error, columns),
        ("control", "controller output", &control, columns),
        ("parameters", "parameter histories", &parameters, 2),
    ];
    for (file, what, charts, columns) in figures {
        let path = dir.join(format!("{file}.{ext}"));
        plot::draw_charts(&path, &title(what), charts, columns)?;
    }
    if log.samples.is_empty() {
        bail!("the run logged no samples");
    }
    Ok(())
}
