//! `symdyn converge`: the paper's convergence test of the self-tuning adaptive controller. The plant (the compiled
//! model with the description's parameters as the truth, DC-motor drives, current loops, D/A converters, encoders)
//! runs under Slotine–Li control whose estimates start at `scale` × the true base parameters; the command prints the
//! paper-style table (real, estimated, accuracy = 100·real/estimated), the largest tracking error per joint and the
//! number of saturated samples, and draws the paper's figures (path, error, controller output, parameter histories).
//!
//! Two procedures of the paper beyond the single run: `--multistep` (the 6-DOF PUMA 560 in two steps, the arm with
//! the wrist held first, then the whole robot from the arm's estimates mapped onto its parameters;
//! `symdyn_sim::convergence::multistep`) and `--payload` (a known load on the last link, the robot's parameters
//! frozen and only the load's tuned and recovered; `symdyn_sim::convergence::payload`). Step 1's plant is the
//! 6-DOF robot with its wrist held at rest at 0: the arm model with the true parameters `A β` of the 6-DOF robot
//! (`A` the fitted lock map), which are exactly the arm joints' dynamics of the held robot.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use generated::{Puma560, Puma5603Dof};
use symdyn_control::Strategy;
use symdyn_model::RobotModel;
use symdyn_sim::convergence::report::{JsonReport, multistep_table, payload_table, run_table};
use symdyn_sim::convergence::{
    self, ConvergenceConfig, ConvergenceError, ConvergenceReport, EncoderSensing, MultistepReport, NoiseLevel, Payload,
    Sensing,
};
use symdyn_sim::{Drive, VelocityMeasurement};

use crate::args::{RobotArgs, parse_list};
use crate::models::{self, ModelVisitor};
use crate::output::{Outputs, write_atomic};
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
    #[arg(value_name = "ROBOT", long_help = robot_help())]
    pub robot: String,
    /// Controller sampling period in seconds (default: 0.005 for scara, 0.001 otherwise, as in the paper).
    #[arg(long, value_name = "SECONDS", value_parser = crate::d2c::parse_period, allow_hyphen_values = true)]
    pub ts: Option<f64>,
    /// Initial estimates = SCALE × the true base parameters (the paper: 5, "scaled up by 500 %"); with --payload,
    /// the robot's values plus SCALE × the load's contribution.
    #[arg(long, default_value_t = 5.0, value_name = "SCALE", value_parser = positive, allow_hyphen_values = true)]
    pub scale: f64,
    /// Simulated seconds (default: the tuned length for the robot, 60 s); with --multistep, per step (each of the two
    /// runs lasts S seconds).
    #[arg(long, value_name = "S", value_parser = positive, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// A tuning strategy (TOML; see the symdyn_control::strategy docs); default: derived from the parameter graph.
    #[arg(long, value_name = "FILE")]
    pub strategy: Option<PathBuf>,
    /// The paper's multistep procedure, puma560 only: step 1 tunes the arm (the compiled 3-DOF model, puma560_3dof,
    /// whose link 3 carries the locked wrist) on the 6-DOF plant with the wrist held at 0; step 2 tunes the whole
    /// robot from step 1's estimates mapped onto its 58 base parameters (the wrist's from SCALE × true). Prints both
    /// tables and the map's fit residual; --json gives the 6-DOF run. Each step runs the default strategy (not with
    /// --strategy).
    #[arg(long, conflicts_with_all = ["strategy", "payload"])]
    pub multistep: bool,
    /// Payload identification: a known load on the last link, MASS in kg and optionally its centre of mass CX,CY,CZ
    /// in m in the last link's frame (default 0,0,0). The robot's base parameters are frozen at their values, those
    /// the load changes are tuned and the load's ten parameters recovered from them. The load's inertia about its
    /// centre of mass: --payload-inertia, default that of a solid sphere of radius 5 cm (2/5 · MASS · 0.05² on each
    /// axis). The strategy is that split (not with --strategy).
    #[arg(long, value_name = "MASS[,CX,CY,CZ]", allow_hyphen_values = true, conflicts_with = "strategy")]
    pub payload: Option<String>,
    /// The --payload's inertia about its centre of mass, axes of the last link's frame, in kg m²:
    /// IXX,IXY,IXZ,IYY,IYZ,IZZ (products as tensor entries); it must be a body's (positive semi-definite, each
    /// principal moment at most the sum of the other two).
    #[arg(long, value_name = "IXX,IXY,IXZ,IYY,IYZ,IZZ", allow_hyphen_values = true, requires = "payload")]
    pub payload_inertia: Option<String>,
    /// Draw the figures into this directory (created if missing): path.png, error.png, control.png,
    /// parameters.png; with --multistep both steps', as step1_*.png and step2_*.png; with --payload the parameter
    /// histories are those of the tuned parameters.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// The image format of --plot.
    #[arg(long, value_enum, default_value_t = ImageFormat::Png)]
    pub plot_format: ImageFormat,
    /// Write every logged signal at every sampling instant to this CSV file; with --multistep step 2's, and step 1's
    /// to step1_FILE.csv in the same directory.
    #[arg(long, value_name = "FILE.csv")]
    pub log: Option<PathBuf>,
    /// Print exactly one JSON object instead of the tables (with --multistep: of the 6-DOF run; with --payload: the
    /// load's parameters as `parameters`).
    #[arg(long)]
    pub json: bool,
    /// What the controller measures. encoder (the default): the encoder count at each sampling instant and nothing
    /// else — the controller estimates the velocity itself, causally for the law and with a zero-phase delayed fit
    /// for the prediction error; ideal: the encoder positions and the exact velocity (an ideal tachometer).
    #[arg(long, value_enum, default_value_t = SensingArg::Encoder)]
    pub sensing: SensingArg,
    /// With --sensing encoder: white Gaussian noise on the positions before the encoder rounds them, a standard
    /// deviation in rad (m for a prismatic joint), or in each joint's encoder counts with the suffix `counts`
    /// (`1count`, `0.5counts`).
    #[arg(long, value_name = "RAD|Ncounts", value_parser = noise_level, allow_hyphen_values = true)]
    pub position_noise: Option<NoiseLevel>,
    /// With --sensing encoder: the drives report their motor currents with white Gaussian noise of A amperes, and
    /// the prediction error uses the measured currents instead of the D/A codes the controller sends (0: measured
    /// without noise).
    #[arg(long, value_name = "A", value_parser = non_negative, allow_hyphen_values = true)]
    pub current_noise: Option<f64>,
    /// With --sensing ideal: the controller's velocity from the difference of successive encoder positions through a
    /// first-order low-pass at HZ instead of the exact velocity.
    #[arg(long, value_name = "HZ", value_parser = positive, allow_hyphen_values = true)]
    pub velocity_cutoff: Option<f64>,
}

/// The values of `--sensing`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SensingArg {
    /// Positions and the exact velocity.
    Ideal,
    /// The encoder count alone.
    Encoder,
}

/// A `--position-noise`: a non-negative number of rad (m), or of encoder counts with the suffix `count(s)`.
fn noise_level(text: &str) -> Result<NoiseLevel, String> {
    let t = text.trim();
    let (number, counts) = match t.strip_suffix("counts").or_else(|| t.strip_suffix("count")) {
        Some(n) => (n.trim(), true),
        None => (t, false),
    };
    match number.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(if counts { NoiseLevel::Counts(v) } else { NoiseLevel::Absolute(v) }),
        Ok(v) => Err(format!("must be a non-negative number, got {v}")),
        Err(_) => Err(format!("`{text}` is neither a number of rad nor a number of counts (`1count`, `0.5counts`)")),
    }
}

/// The long help of ROBOT: every robot with a compiled model, from the registry.
fn robot_help() -> String {
    format!(
        "A built-in robot with a compiled model: {} (scara is the paper's Table 1, puma560_3dof its Table 2)",
        models::compiled_list()
    )
}

/// The radius of the solid sphere whose inertia a `--payload` has unless `--payload-inertia` is given (m).
const PAYLOAD_SPHERE_RADIUS: f64 = 0.05;

/// What the report says of the load's inertia when it is that sphere's.
const PAYLOAD_SPHERE: &str = "a solid sphere of radius 5 cm";

/// The robot `--multistep` runs (its arm with the wrist locked is the compiled `puma560_3dof`).
const MULTISTEP_ROBOT: &str = "puma560";

/// The wrist joints' positions while step 1 of `--multistep` runs (rad): those at which `puma560_3dof` lumps the
/// wrist into link 3.
const MULTISTEP_WRIST: [f64; 3] = [0.0; 3];

/// A finite number that `accept` takes, else the error saying it `must be a {what} number`.
fn number_that(text: &str, accept: fn(f64) -> bool, what: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && accept(v) => Ok(v),
        Ok(v) => Err(format!("must be a {what} number, got {v}")),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// A number ≥ 0.
fn non_negative(text: &str) -> Result<f64, String> {
    number_that(text, |v| v >= 0.0, "non-negative")
}

/// A number > 0.
fn positive(text: &str) -> Result<f64, String> {
    number_that(text, |v| v > 0.0, "positive")
}

/// The load of `--payload MASS[,CX,CY,CZ]` and `--payload-inertia IXX,IXY,IXZ,IYY,IYZ,IZZ`, checked by
/// [`Payload::validate`]; every error names the flag.
fn parse_payload(payload: &str, inertia: Option<&str>) -> Result<Payload> {
    let values = parse_list("--payload", payload)?;
    let (mass, com) = match values.as_slice() {
        [m] => (*m, [0.0; 3]),
        [m, x, y, z] => (*m, [*x, *y, *z]),
        other => bail!(
            "--payload has {} values: give MASS (kg) or MASS,CX,CY,CZ (kg, then the centre of mass in m)",
            other.len()
        ),
    };
    let load = match inertia {
        None => Payload::sphere(mass, com, PAYLOAD_SPHERE_RADIUS),
        Some(text) => {
            let v = parse_list("--payload-inertia", text)?;
            let [ixx, ixy, ixz, iyy, iyz, izz] = v.as_slice().try_into().map_err(|_| {
                anyhow::anyhow!(
                    "--payload-inertia has {} values: give the six IXX,IXY,IXZ,IYY,IYZ,IZZ (kg m²)",
                    v.len()
                )
            })?;
            Payload { mass, com, inertia: [ixx, iyy, izz, ixy, ixz, iyz] }
        }
    };
    load.validate().map_err(|e| explain(e, None))?;
    Ok(load)
}

/// A library error with the options it is about: a setting's error names its option (`--ts`, `--scale`, …), a
/// failed run says which (`run`: "the convergence run of `scara`").
fn explain(e: ConvergenceError, run: Option<&str>) -> anyhow::Error {
    let option = match &e {
        ConvergenceError::BadSetting { setting, .. } => match *setting {
            "sample_period" => Some("--ts"),
            "scale" => Some("--scale"),
            "duration" => Some("--duration"),
            "velocity.cutoff" => Some("--velocity-cutoff"),
            "sensing.position_noise" => Some("--position-noise"),
            "sensing.current_noise" => Some("--current-noise"),
            s if s.starts_with("sensing.") => Some(SENSING_OPTIONS),
            _ => None,
        },
        ConvergenceError::PeriodLongerThanRun { .. } | ConvergenceError::TooLarge(_) => Some("--ts and --duration"),
        ConvergenceError::PeriodTooLong { .. } => Some("--ts"),
        ConvergenceError::BadPayload { what: "inertia", .. } => Some("--payload-inertia"),
        ConvergenceError::BadPayload { .. } => Some("--payload"),
        _ => None,
    };
    match (option, run) {
        (Some(option), _) => anyhow::anyhow!("{option}: {e}"),
        (None, Some(run)) => anyhow::anyhow!("{run} failed: {e}"),
        (None, None) => anyhow::anyhow!("{e}"),
    }
}

/// Runs `symdyn converge`.
pub fn run(args: &ConvergeArgs, out: &mut impl Write) -> Result<()> {
    // Everything that can be wrong with the input is checked before the (long) run.
    if args.multistep && args.robot != MULTISTEP_ROBOT {
        bail!(
            "--multistep runs {MULTISTEP_ROBOT} only: its step 1 needs a compiled model of the arm with the wrist \
             locked (puma560_3dof for {MULTISTEP_ROBOT}), and `{}` has none",
            args.robot
        );
    }
    check_sensing(args)?;
    let payload = args.payload.as_deref().map(|p| parse_payload(p, args.payload_inertia.as_deref())).transpose()?;
    let mut files = Outputs::new().output("--log", args.log.as_deref());
    if let Some(strategy) = &args.strategy {
        files = files.input(strategy);
    }
    let first_log = args.log.as_deref().filter(|_| args.multistep).map(step1_log);
    files.output("--log (step 1)", first_log.as_deref()).check()?;
    if let Some(first) = first_log.as_deref().filter(|p| p.exists()) {
        // The user named step 2's file; step 1's name is derived from it, so say that it will be replaced.
        crate::note!("note: --log: step 1's log {} exists and will be replaced", first.display());
    }
    let robot = RobotArgs { robot: args.robot.clone(), ..RobotArgs::default() }.load()?;
    let strategy_text = match &args.strategy {
        Some(path) => Some((
            path.display().to_string(),
            std::fs::read_to_string(path).with_context(|| format!("cannot read --strategy {}", path.display()))?,
        )),
        None => None,
    };
    if let Some(dir) = &args.plot
        && dir.exists()
        && !dir.is_dir()
    {
        bail!("--plot {} is a file; give a directory (created if missing) for the figures", dir.display());
    }
    // Gear ratios from the description where it gives them, else the sizing rule's default for the joint's speed.
    let gear: Vec<f64> = robot
        .joints
        .iter()
        .map(|j| j.drive.gear_ratio.unwrap_or_else(|| Drive::default_gear(j.limits.velocity)))
        .collect();
    let ts = args.ts.unwrap_or(if robot.name == "scara" { 0.005 } else { 0.001 });
    let started = Instant::now();
    let outcome = if args.multistep {
        multistep(args, ts, &gear)?
    } else {
        models::visit(&args.robot, Converge { args, ts, gear, strategy_text, payload })?
    };
    let elapsed = started.elapsed().as_secs_f64();

    if args.json {
        serde_json::to_writer(&mut *out, &outcome.json)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", outcome.text)?;
        // Short runs are slower than real time in a debug build: two significant digits, never `0×`.
        let ratio = outcome.simulated_seconds / elapsed.max(1e-9);
        let digits = if ratio >= 10.0 { 0 } else { 2 };
        writeln!(out, "wall time: {elapsed:.1} s ({ratio:.digits$}× real time)")?;
    }
    Ok(())
}

/// Creates the `--plot` directory (once every setting has been checked).
fn create_plot_dir(args: &ConvergeArgs) -> Result<()> {
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create --plot directory {}", dir.display()))?;
    }
    Ok(())
}

/// The log of step 1 of `--multistep` beside the `--log` file of step 2: `step1_` before its name.
fn step1_log(path: &Path) -> PathBuf {
    let name = path.file_name().map_or_else(|| "log.csv".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!("step1_{name}"))
}

/// What a run gives the command.
struct Outcome {
    /// The `--json` object.
    json: JsonReport,
    /// The printed report.
    text: String,
    /// Simulated seconds over every run (both steps of `--multistep`).
    simulated_seconds: f64,
}

/// The sensing options' settings in the configuration's terms (for the errors of [`explain`]).
const SENSING_OPTIONS: &str = "--sensing/--position-noise";

/// The run, generic over the compiled model.
struct Converge<'a> {
    args: &'a ConvergeArgs,
    ts: f64,
    gear: Vec<f64>,
    strategy_text: Option<(String, String)>,
    payload: Option<Payload>,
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
        measurement(self.args, &mut config);
        if let Some(duration) = self.args.duration {
            config.duration = duration;
        }
        config.check(&model).map_err(|e| explain(e, None))?;
        if let Some((file, text)) = &self.strategy_text {
            let strategy = Strategy::for_model(text, &model).map_err(|e| anyhow::anyhow!("--strategy {file}: {e}"))?;
            for (stage, at) in strategy.stages_after(config.duration) {
                crate::note!(
                    "warning: --strategy {file}: {stage} is at t = {at} s, after the end of the run ({} s); it never \
                     applies",
                    config.duration
                );
            }
            config.strategy = Some(strategy);
        }
        create_plot_dir(self.args)?;
        if let Some(payload) = &self.payload {
            return payload_run(self.args, model, &config, payload);
        }
        let report = {
            let bar = progress_bar(config.duration, self.args.json);
            let mut progress = |fraction: f64| bar.set_position((fraction * 1000.0).round() as u64);
            let report = convergence::run(model.clone(), &config, &mut progress);
            bar.finish_and_clear();
            let run = format!("the convergence run of `{}`", model.name());
            report.map_err(|e| explain(e, Some(&run)))?
        };
        if let Some(path) = &self.args.log {
            write_atomic(path, |w| Ok(report.log.write_csv(w)?))?;
        }
        if let Some(dir) = &self.args.plot {
            let all: Vec<usize> = (0..B).collect();
            draw_figures(dir, "", self.args.plot_format, &model, &report, &all, config.scale)?;
        }
        let start = format!("initial estimates {} × true", config.scale);
        let text = run_table(&report, &model.joint_names(), &config, &start);
        Ok(Outcome { json: JsonReport::of_run(&report), text, simulated_seconds: report.simulated_seconds })
    }
}

/// What the controller measures: `--sensing` (with `--position-noise`), and with ideal sensing `--velocity-cutoff`
/// for the filtered encoder difference (the combinations are checked by [`check_sensing`]).
fn measurement<const N: usize, const B: usize>(args: &ConvergeArgs, config: &mut ConvergenceConfig<N, B>) {
    match args.sensing {
        SensingArg::Ideal => {
            config.sensing = Sensing::Ideal;
            if let Some(cutoff) = args.velocity_cutoff {
                config.velocity = VelocityMeasurement::FilteredDifference { cutoff };
            }
        }
        SensingArg::Encoder => {
            let mut e = EncoderSensing::for_period(config.sample_period);
            if let Some(level) = args.position_noise {
                e.position_noise = level;
            }
            e.current_noise = args.current_noise;
            config.sensing = Sensing::Encoder(e);
        }
    }
}

/// Refuses the sensing options that do not go together.
fn check_sensing(args: &ConvergeArgs) -> Result<()> {
    match args.sensing {
        SensingArg::Ideal if args.position_noise.is_some() => {
            bail!("--position-noise needs --sensing encoder (with ideal sensing the positions are the encoder's)")
        }
        SensingArg::Ideal if args.current_noise.is_some() => {
            bail!("--current-noise needs --sensing encoder (with ideal sensing the prediction uses the D/A codes)")
        }
        SensingArg::Encoder if args.velocity_cutoff.is_some() => bail!(
            "--velocity-cutoff filters the velocity sensor of --sensing ideal; with --sensing encoder (the default) \
             the controller estimates the velocity itself: add --sensing ideal"
        ),
        _ => Ok(()),
    }
}

/// `--multistep`: the two steps on the PUMA 560 (see [`ConvergeArgs::multistep`]).
fn multistep(args: &ConvergeArgs, ts: f64, gear: &[f64]) -> Result<Outcome> {
    let gear: [f64; 6] = gear.try_into().context("the description's joints and the 6-DOF model differ")?;
    let mut arm = ConvergenceConfig::defaults(&Puma5603Dof, ts, [gear[0], gear[1], gear[2]]);
    let mut full = ConvergenceConfig::defaults(&Puma560, ts, gear);
    for scale in [&mut arm.scale, &mut full.scale] {
        *scale = args.scale;
    }
    measurement(args, &mut arm);
    measurement(args, &mut full);
    if let Some(duration) = args.duration {
        (arm.duration, full.duration) = (duration, duration);
    }
    arm.check(&Puma5603Dof).map_err(|e| explain(e, None))?;
    full.check(&Puma560).map_err(|e| explain(e, None))?;
    create_plot_dir(args)?;
    let report: MultistepReport<3, 25, 6, 58> = {
        let bar = progress_bar(arm.duration + full.duration, args.json);
        let mut progress = |fraction: f64| bar.set_position((fraction * 1000.0).round() as u64);
        let report = convergence::run_multistep(Puma5603Dof, &arm, Puma560, &full, &MULTISTEP_WRIST, &mut progress);
        bar.finish_and_clear();
        report.map_err(|e| explain(e, Some("the multistep run of `puma560`")))?
    };
    if let Some(path) = &args.log {
        let first = step1_log(path);
        write_atomic(&first, |w| Ok(report.arm.log.write_csv(w)?))?;
        write_atomic(path, |w| Ok(report.full.log.write_csv(w)?))?;
    }
    if let Some(dir) = &args.plot {
        let (arm_all, full_all): (Vec<usize>, Vec<usize>) = ((0..25).collect(), (0..58).collect());
        draw_figures(dir, "step1_", args.plot_format, &Puma5603Dof, &report.arm, &arm_all, arm.scale)?;
        draw_figures(dir, "step2_", args.plot_format, &Puma560, &report.full, &full_all, full.scale)?;
    }
    let text =
        multistep_table(&report, &Puma5603Dof.joint_names(), &Puma560.joint_names(), &arm, &full, &MULTISTEP_WRIST);
    let simulated_seconds = report.arm.simulated_seconds + report.full.simulated_seconds;
    Ok(Outcome { json: JsonReport::of_run(&report.full), text, simulated_seconds })
}

/// `--payload`: the load identified on `model`'s last link with the robot frozen.
fn payload_run<M, const N: usize, const B: usize>(
    args: &ConvergeArgs,
    model: M,
    config: &ConvergenceConfig<N, B>,
    payload: &Payload,
) -> Result<Outcome>
where
    M: RobotModel<N, B> + Clone,
{
    let report = {
        let bar = progress_bar(config.duration, args.json);
        let mut progress = |fraction: f64| bar.set_position((fraction * 1000.0).round() as u64);
        let report = convergence::run_payload(model.clone(), config, payload, &mut progress);
        bar.finish_and_clear();
        let run = format!("the payload run of `{}`", model.name());
        report.map_err(|e| explain(e, Some(&run)))?
    };
    if let Some(path) = &args.log {
        write_atomic(path, |w| Ok(report.run.log.write_csv(w)?))?;
    }
    if let Some(dir) = &args.plot {
        draw_figures(dir, "", args.plot_format, &model, &report.run, &report.tuned, config.scale)?;
    }
    let json = JsonReport::of_payload(&report);
    let note = args.payload_inertia.is_none().then_some(PAYLOAD_SPHERE);
    let text = payload_table(&report, &model.joint_names(), config, payload, note);
    Ok(Outcome { json, text, simulated_seconds: report.run.simulated_seconds })
}

/// A progress bar on stderr (hidden when stderr is not a terminal, and with --json).
fn progress_bar(duration: f64, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{spinner}} simulating {duration} s [{{bar:40}}] {{percent:>3}}% eta {{eta}}"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// The paper's Figs 2–5: path (reference and actual per joint), tracking error, controller output (torque command
/// and motor current), and parameter histories (each estimate over its true value) of the base parameters `which`;
/// the files' names start with `prefix`.
fn draw_figures<M: RobotModel<N, B>, const N: usize, const B: usize>(
    dir: &Path,
    prefix: &str,
    format: ImageFormat,
    model: &M,
    report: &ConvergenceReport<N>,
    which: &[usize],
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
    for chunk in which.iter().copied().filter(|&b| b < B).collect::<Vec<_>>().chunks(6) {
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
        let y_range = Some((scale.min(0.0) - 1.0)..(scale.max(1.0) + 1.0));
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
        let path = dir.join(format!("{prefix}{file}.{ext}"));
        plot::draw_charts(&path, &title(what), charts, columns)?;
    }
    if log.samples.is_empty() {
        bail!("the run logged no samples");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::parse_payload;

    /// The inertia about the centre of a box of sides `a, b, c` rotated by `angle` about z, as
    /// `IXX,IXY,IXZ,IYY,IYZ,IZZ` (tensor entries), computed from the principal moments: `R diag(I) Rᵀ`.
    fn rotated_box(mass: f64, [a, b, c]: [f64; 3], angle: f64) -> String {
        let principal = [mass / 12.0 * (b * b + c * c), mass / 12.0 * (a * a + c * c), mass / 12.0 * (a * a + b * b)];
        let (s, co) = angle.sin_cos();
        let r = [[co, -s, 0.0], [s, co, 0.0], [0.0, 0.0, 1.0]];
        let i = |p: usize, q: usize| (0..3).map(|k| r[p][k] * principal[k] * r[q][k]).sum::<f64>();
        format!("{},{},{},{},{},{}", i(0, 0), i(0, 1), i(0, 2), i(1, 1), i(1, 2), i(2, 2))
    }

    #[test]
    fn a_rotated_box_is_a_body_and_a_broken_triangle_is_not() {
        let text = rotated_box(2.0, [0.1, 0.2, 0.3], 0.7);
        let load = parse_payload("2,0.01,0,0.05", Some(&text)).expect("a box's inertia");
        let want: Vec<f64> = text.split(',').map(|v| v.parse().unwrap()).collect();
        // Payload keeps xx, yy, zz, xy, xz, yz.
        let got = load.inertia;
        let reordered = [want[0], want[3], want[5], want[1], want[2], want[4]];
        assert_eq!(got, reordered, "got {got:?}, want {reordered:?}");
        assert_eq!((load.mass, load.com), (2.0, [0.01, 0.0, 0.05]));
        // A thin rod (one principal moment 0, the others equal) is the limiting body, still accepted.
        assert!(parse_payload("1", Some("0,0,0,0.1,0,0.1")).is_ok());
        // Principal moments (0.25, 0.1, 0.1) break 0.25 ≤ 0.1 + 0.1; a negative one breaks semi-definiteness.
        for bad in ["0.25,0,0,0.1,0,0.1", "-0.01,0,0,0.1,0,0.1", "0.1,0.2,0,0.1,0,0.1"] {
            let e = parse_payload("1", Some(bad)).expect_err(bad).to_string();
            assert!(e.contains("--payload-inertia: ") && e.contains("not the inertia of a body"), "{bad}: {e}");
        }
    }

    #[test]
    fn the_default_inertia_is_a_solid_sphere_of_five_centimetres() {
        let load = parse_payload("3", None).expect("a mass alone");
        let want = 0.4 * 3.0 * 0.05 * 0.05;
        assert_eq!(load.inertia, [want, want, want, 0.0, 0.0, 0.0], "got {:?}", load.inertia);
        assert_eq!(load.com, [0.0; 3]);
        for (text, words) in [
            ("0", "the payload's mass must be positive (kg), got 0.0"),
            ("-2", "the payload's mass must be positive (kg), got -2.0"),
            ("1,3,0,0", "the payload's distance of the centre of mass from the last link's frame must be at most 2 m"),
            ("1,2", "--payload has 2 values"),
            ("1,0,0,inf", "is not a finite number (entry 4)"),
        ] {
            let e = parse_payload(text, None).expect_err(text).to_string();
            assert!(e.contains("--payload") && e.contains(words), "{text}: got {e}, want `{words}`");
        }
    }
}
