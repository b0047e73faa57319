//! `symdyn identify`: the dynamic parameters of a built-in robot from a measured run — the base parameters and
//! friction by weighted least squares on the base regressor (IDIM), their standard deviations, the condition
//! number, the essential parameters, physical consistency, the torque error on held-out or validation data, a plot
//! of measured against predicted torques; or, with `--payload`, a load on the last link of the known robot.
//!
//! The method is `symdyn_ident::idim`'s (its module documentation has the details).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Result, anyhow, bail};
use serde::Serialize;
use symdyn_ident::idim::payload::PAYLOAD_PARAMETERS;
use symdyn_ident::idim::{
    Columns, ConsistencyOptions, CutoffReason, CutoffRule, Estimate, EstimateOptions, FrictionTerms, IdentifyOptions,
    PayloadOptions, Preprocess, Preprocessing, Record, Validation, Velocities, Weighting, identify_payload,
    identify_runs,
};
use symdyn_model::RobotModel;

use crate::format::g5;
use crate::models::{self, ModelVisitor};
use crate::plot::{Chart, Line};

/// The CSV format, shown by `symdyn identify --help`.
const CSV_HELP: &str = "\
CSV input (--data, --validate): a header row, then one row per sample, every cell a number.
  t            time (s), strictly increasing; irregular steps are resampled onto the median step
               (piecewise-cubic Hermite) when any step is more than 1 % off the median
  q1 .. qn     joint positions (rad, or m for a prismatic joint)
  qd1 .. qdn   joint velocities (optional: used when all are present; see --no-velocities)
  tau1 .. taun joint torques (N m, or N for a prismatic joint)
Other columns are ignored. Other names: --time-column, --q-columns, --qd-columns, --tau-columns (one name per
joint, comma-separated) or --torque-column J=NAME for one joint; a torque measured as a voltage takes a gain:
--gain J=GAIN multiplies column J (the EMPS axis: --torque-column 1=u_V --gain 1=35.15065188).

Method: zero-phase Butterworth low-pass (forward and backward) on positions, velocities and torques, its
cutoff (unless --cutoff) 7 times the motion's bandwidth: the frequency below which 99.9 % of the power of the
velocity lies (the measured one, else central differences of the positions), above the noise, for the widest
joint; clamped to [20 fs/n, fs/4] (n the samples of the shortest record filtered) and reported; central
differences; the regressor columns filtered like the torques (parallel filtering); edges dropped; decimation;
the base regressor Y_b(q, q̇, q̇, q̈) plus viscous, Coulomb and offset columns for the friction terms the model
lacks; ordinary, then weighted least squares (per-joint noise variance) by Householder QR. The condition number
is that of the stacked regressor with every column scaled to unit norm. Without --validate the last 20 % of the
run (--holdout) is held out of the estimation and gives the validation error; --holdout 0 uses the whole run
and reports no validation error (null in JSON).

Examples:
  symdyn identify emps --data data_emps.csv --time-column t_s --q-columns q_meas_m \\
      --torque-column 1=u_V --gain 1=35.15065188 --validate data_emps_pulses.csv
  symdyn identify panda --data panda.csv --plot torques.png";

/// Arguments of `symdyn identify`.
#[derive(Debug, Clone, clap::Args)]
#[command(after_long_help = CSV_HELP)]
pub struct IdentifyArgs {
    /// The robot: a built-in robot with a compiled model (`symdyn identify --help` lists them).
    #[arg(value_name = "ROBOT", long_help = format!("A built-in robot with a compiled model: {}", models::compiled_list()))]
    pub robot: String,
    /// The measured run (CSV; see below for the columns). May be repeated: several runs (the trajectories of a
    /// campaign, or a log split at its gaps) are estimated together, each filtered on its own with one cutoff;
    /// without --validate the held-out part is the end of the last.
    #[arg(long, value_name = "FILE.csv", required = true)]
    pub data: Vec<PathBuf>,
    /// A second run (same columns) on which the torque prediction is validated; the whole --data run(s) are then
    /// used for the estimation.
    #[arg(long, value_name = "FILE.csv")]
    pub validate: Option<PathBuf>,
    /// Identify a load on the last link instead, the robot's own parameters being the description's.
    #[arg(long)]
    pub payload: bool,
    /// Draw measured against predicted torques, joint by joint, to FILE (.png or .svg).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Print exactly one JSON object on stdout: robot, parameters [{name, value, std, relative_std_percent}],
    /// condition_number, rms_error (per joint), relative_error_percent, validation_relative_error_percent (or null).
    #[arg(long)]
    pub json: bool,
    /// The time column.
    #[arg(long, value_name = "COL", default_value = "t")]
    pub time_column: String,
    /// The position columns, one per joint (default q1..qn).
    #[arg(long, value_name = "COL,...")]
    pub q_columns: Option<String>,
    /// The velocity columns, one per joint (default qd1..qdn when present).
    #[arg(long, value_name = "COL,...")]
    pub qd_columns: Option<String>,
    /// The torque columns, one per joint (default tau1..taun).
    #[arg(long, value_name = "COL,...")]
    pub tau_columns: Option<String>,
    /// The torque column of one joint (1-based), e.g. 1=u_V; may be repeated.
    #[arg(long = "torque-column", value_name = "J=COL")]
    pub torque_column: Vec<String>,
    /// A gain for one joint's torque column (1-based), e.g. 1=35.15065188 for a force measured as a voltage; may
    /// be repeated.
    #[arg(long = "gain", value_name = "J=GAIN", allow_hyphen_values = true)]
    pub gain: Vec<String>,
    /// Ignore measured velocities: differentiate the positions.
    #[arg(long)]
    pub no_velocities: bool,
    /// Cutoff of the low-pass filter in Hz (default: 7 times the motion's bandwidth, from the spectrum of the
    /// velocities; see below). Choose about 5 to 10 times the highest frequency of the motion: a high cutoff lets
    /// acceleration noise bias the inertias, a low one distorts the motion.
    #[arg(long, value_name = "HZ")]
    pub cutoff: Option<f64>,
    /// Order of the Butterworth low-pass.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub filter_order: usize,
    /// Keep every D-th sample after filtering (default: rate / (2 · cutoff)).
    #[arg(long, value_name = "D")]
    pub decimate: Option<usize>,
    /// Samples dropped at each end after filtering (default: 5 · rate / cutoff).
    #[arg(long, value_name = "SAMPLES")]
    pub edge: Option<usize>,
    /// Friction columns added where the model lacks them: a comma-separated subset of viscous, coulomb, offset,
    /// or none.
    #[arg(long, value_name = "KINDS", default_value = "viscous,coulomb,offset")]
    pub friction: String,
    /// Without --validate: the fraction of the run held out (its end) for the validation error; 0 keeps it all.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.2)]
    pub holdout: f64,
    /// Ordinary least squares instead of weighted least squares.
    #[arg(long)]
    pub ols: bool,
    /// With --payload: estimate the friction (viscous, Coulomb, offset of --friction) together with the load.
    #[arg(long)]
    pub free_friction: bool,
}

/// One parameter in the JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterJson {
    /// Its name.
    pub name: String,
    /// The estimate.
    pub value: f64,
    /// Its standard deviation.
    pub std: f64,
    /// `100 · std / |value|`.
    pub relative_std_percent: f64,
}

/// The JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct IdentifyJson {
    /// The robot's name.
    pub robot: String,
    /// The estimated parameters.
    pub parameters: Vec<ParameterJson>,
    /// Condition number of the column-scaled stacked regressor.
    pub condition_number: f64,
    /// RMS torque error per joint on the estimation data.
    pub rms_error: Vec<f64>,
    /// `100 ‖τ − τ̂‖/‖τ‖` on the estimation data.
    pub relative_error_percent: f64,
    /// The same on the validation data (the held-out part or --validate), if any.
    pub validation_relative_error_percent: Option<f64>,
}

/// Runs the command.
pub fn run(args: &IdentifyArgs, out: &mut impl Write) -> Result<()> {
    if let Some(path) = &args.plot {
        crate::plot::check_path(path)?;
    }
    let mut files = crate::output::Outputs::new().output("--plot", args.plot.as_deref());
    for data in &args.data {
        files = files.input(data);
    }
    if let Some(validate) = &args.validate {
        files = files.input(validate);
    }
    files.check()?;
    models::visit(&args.robot, Identify { args, out })
}

/// The command, generic over the compiled model.
struct Identify<'a, W: Write> {
    args: &'a IdentifyArgs,
    out: &'a mut W,
}

impl<W: Write> ModelVisitor for Identify<'_, W> {
    type Output = ();

    fn visit<M, const N: usize, const B: usize>(self, model: M) -> Result<()>
    where
        M: RobotModel<N, B> + Clone + Send + 'static,
    {
        run_model(&model, self.args, self.out)
    }
}

/// Parses `J=VALUE` entries of option `flag` into (0-based joint, value), checking `1 ≤ J ≤ joints`.
fn joint_entries(flag: &str, entries: &[String], joints: usize) -> Result<Vec<(usize, String)>> {
    entries
        .iter()
        .map(|entry| {
            let (j, value) =
                entry.split_once('=').ok_or_else(|| anyhow!("{flag} {entry}: write JOINT=VALUE, e.g. {flag} 1=…"))?;
            let j: usize =
                j.trim().parse().map_err(|_| anyhow!("{flag} {entry}: `{}` is not a joint number", j.trim()))?;
            if j == 0 || j > joints {
                bail!("{flag} {entry}: joint {j} does not exist (the robot has {joints} joints, numbered from 1)");
            }
            Ok((j - 1, value.trim().to_string()))
        })
        .collect()
}

/// A comma-separated list of `joints` column names for option `flag`.
fn name_list(flag: &str, text: &str, joints: usize) -> Result<Vec<String>> {
    let names: Vec<String> = text.split(',').map(|s| s.trim().to_string()).collect();
    if names.len() != joints || names.iter().any(String::is_empty) {
        bail!("{flag} {text}: give {joints} comma-separated column names, one per joint");
    }
    Ok(names)
}

/// The columns of the data files for `joints` joints.
fn columns(args: &IdentifyArgs, joints: usize) -> Result<Columns> {
    let mut c = Columns::standard(joints);
    c.time = args.time_column.clone();
    if let Some(text) = &args.q_columns {
        c.q = name_list("--q-columns", text, joints)?;
    }
    if let Some(text) = &args.tau_columns {
        c.tau = name_list("--tau-columns", text, joints)?;
    }
    for (j, name) in joint_entries("--torque-column", &args.torque_column, joints)? {
        c.tau[j] = name;
    }
    for (j, text) in joint_entries("--gain", &args.gain, joints)? {
        let gain: f64 = text.parse().map_err(|_| anyhow!("--gain {}={text}: `{text}` is not a number", j + 1))?;
        if !(gain.is_finite() && gain != 0.0) {
            bail!("--gain {}={text}: the gain must be a finite nonzero number", j + 1);
        }
        c.gains[j] = gain;
    }
    c.qd = match (&args.qd_columns, args.no_velocities) {
        (Some(_), true) => bail!("--qd-columns and --no-velocities contradict each other"),
        (Some(text), false) => Velocities::Required(name_list("--qd-columns", text, joints)?),
        (None, true) => Velocities::Ignore,
        (None, false) => c.qd,
    };
    Ok(c)
}

/// The friction kinds of `--friction`.
fn friction(text: &str) -> Result<FrictionTerms> {
    let mut f = FrictionTerms::none();
    for kind in text.split(',').map(str::trim) {
        match kind {
            "viscous" => f.viscous = true,
            "coulomb" => f.coulomb = true,
            "offset" => f.offset = true,
            "none" => {}
            other => bail!("--friction {text}: `{other}` is not one of viscous, coulomb, offset, none"),
        }
    }
    Ok(f)
}

/// The preprocessing options.
fn preprocess(args: &IdentifyArgs) -> Result<Preprocess> {
    if let Some(c) = args.cutoff
        && !(c.is_finite() && c > 0.0)
    {
        bail!("--cutoff {c}: the cutoff must be a positive number of Hz");
    }
    Ok(Preprocess {
        cutoff: args.cutoff,
        rule: CutoffRule::default(),
        order: args.filter_order,
        decimation: args.decimate,
        edge: args.edge,
        use_measured_velocity: !args.no_velocities,
    })
}

/// The estimation fraction of `--holdout` (None: no hold-out).
fn estimation_fraction(args: &IdentifyArgs) -> Result<Option<f64>> {
    let h = args.holdout;
    if !(0.0..0.9).contains(&h) {
        bail!("--holdout {h}: the held-out fraction must be at least 0 and below 0.9");
    }
    Ok(if h == 0.0 { None } else { Some(1.0 - h) })
}

/// Bytes per sample and joint the identification holds besides the table at the full rate: the record, its
/// uniform copy, the filtered motion, velocities, accelerations and torques (an upper estimate).
const FULL_RATE_BYTES_PER_JOINT: u64 = 12 * 8;

/// The memory the identification of a file of `rows` rows and `columns` columns needs, estimated: the table, the
/// full-rate signals, and the stacked regressor (`rows / decimation` samples of `N` rows of `P` parameters, held
/// twice by the least squares).
fn estimated_bytes(rows: u64, columns: usize, joints: usize, parameters: usize, decimation: usize) -> u64 {
    let full = rows.saturating_mul(columns as u64 * 8 + joints as u64 * FULL_RATE_BYTES_PER_JOINT + 8);
    let stacked = (rows / decimation.max(1) as u64).saturating_mul((joints * (parameters + 1) * 8 * 2) as u64);
    full.saturating_add(stacked)
}

/// Reads one data file, refusing first one whose identification cannot fit into the machine's memory; a progress
/// bar on a long file.
fn read(path: &Path, columns: &Columns, args: &IdentifyArgs, parameters: usize) -> Result<Record> {
    let file = path.display().to_string();
    if let Ok((rows, width)) = symdyn_ident::data::estimate_shape(path) {
        // The default decimation follows the cutoff, unknown before the data are read: 4 is a low guess.
        let needed = estimated_bytes(rows, width, columns.joints(), parameters, args.decimate.unwrap_or(4));
        symdyn_ident::data::check_memory(&file, &format!("the identification on about {rows} rows"), needed)?;
    }
    let size = std::fs::metadata(path).map_or(0, |m| m.len());
    let bar = crate::format::progress_bar(size, &format!("reading {file}: byte"), args.json);
    let table = symdyn_ident::data::Table::read_with_progress(path, &mut |done, _| bar.set_position(done));
    bar.finish_and_clear();
    Ok(Record::from_table(&table?, columns)?)
}

/// An error of the identification with `what` and, unless the message names it already, the file.
fn in_file(e: symdyn_ident::idim::IdimError, file: &Path, what: String) -> anyhow::Error {
    let file = file.display().to_string();
    if e.to_string().contains(&file) {
        anyhow::Error::new(e).context(what)
    } else {
        anyhow::Error::new(e).context(format!("{file}: {what}"))
    }
}

/// The identification for one compiled model.
fn run_model<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    args: &IdentifyArgs,
    out: &mut impl Write,
) -> Result<()> {
    let columns = columns(args, N)?;
    let friction = friction(&args.friction)?;
    let preprocess = preprocess(args)?;
    let fraction = estimation_fraction(args)?;
    let parameters = B + 3 * N;
    if args.payload && args.data.len() > 1 {
        anyhow::bail!(
            "--payload identifies a load from one run: {} --data files given (pass one, and another as --validate)",
            args.data.len()
        );
    }
    let runs = args.data.iter().map(|path| read(path, &columns, args, parameters)).collect::<Result<Vec<_>>>()?;
    let first = &args.data[0];
    let validation = match &args.validate {
        Some(path) => Some(read(path, &columns, args, parameters)?),
        None => None,
    };
    let estimate_options = EstimateOptions {
        weighting: if args.ols { Weighting::Ordinary } else { Weighting::Weighted },
        ..EstimateOptions::default()
    };
    let started = Instant::now();
    if !args.json {
        crate::note!(
            "identifying {}{} from {} …",
            model.name(),
            if args.payload { " payload" } else { "" },
            args.data.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        );
    }
    let split = match (&validation, fraction) {
        (Some(v), _) => format!("validation on {}", v.source),
        (None, Some(f)) => format!(
            "estimation on the first {:.0} % of the {}, the last {:.0} % held out",
            100.0 * f,
            if runs.len() > 1 { "last run (and the earlier runs whole)" } else { "run" },
            100.0 * (1.0 - f)
        ),
        (None, None) => "estimation on the whole run, no validation".into(),
    };
    if args.payload {
        let options = PayloadOptions {
            preprocess,
            estimate: EstimateOptions { essential: None, ..estimate_options },
            free_friction: args.free_friction,
            friction,
            estimation_fraction: fraction,
        };
        let spinner = crate::format::spinner(&format!("identifying a payload of {}", model.name()), args.json);
        let id = identify_payload(model, &runs[0], validation.as_ref(), &options);
        spinner.finish_and_clear();
        let id = id.map_err(|e| in_file(e, first, format!("cannot identify a payload of {}", model.name())))?;
        if !args.json {
            crate::note!("done in {:.2} s", started.elapsed().as_secs_f64());
        }
        if let Some(path) = &args.plot {
            let title = format!("{} with the identified payload: measured and predicted torques", model.name());
            draw(path, &title, model.joint_names().as_slice(), &id.fit, id.validation.as_ref())?;
            if !args.json {
                crate::note!("plot written to {}", path.display());
            }
        }
        let e = &id.payload.estimate;
        if args.json {
            note_cutoff(&id.preprocessing, model.joint_names().as_slice());
            return write_json(out, model.name(), e, id.validation.as_ref().map(|v| v.relative_error_percent));
        }
        writeln!(
            out,
            "robot {}: payload on link {} (the description's parameters are taken as known)",
            model.name(),
            id.payload.link
        )?;
        write_data(out, &runs, &id.preprocessing, model.joint_names().as_slice(), &split)?;
        let seen: Vec<&str> =
            PAYLOAD_PARAMETERS.iter().zip(&id.payload.identifiable).filter(|(_, b)| **b).map(|(n, _)| *n).collect();
        let unseen: Vec<&str> =
            PAYLOAD_PARAMETERS.iter().zip(&id.payload.identifiable).filter(|(_, b)| !**b).map(|(n, _)| *n).collect();
        writeln!(
            out,
            "identifiable load parameters (link {} frame, about its origin): {}{}",
            id.payload.link,
            seen.join(" "),
            if unseen.is_empty() { String::new() } else { format!("; not identifiable: {}", unseen.join(" ")) }
        )?;
        writeln!(out, "condition number (column-scaled stacked load regressor): {}", g5(e.condition_number))?;
        writeln!(out)?;
        write_table(out, e, None)?;
        for p in id.payload.parameters.iter().filter(|p| !p.absorbs.is_empty()) {
            let terms: Vec<String> = p.absorbs.iter().map(|(n, c)| format!("{} {n}", g5(*c))).collect();
            writeln!(out, "  {} is regrouped: it estimates {} + {}", p.name, p.name, terms.join(" + "))?;
        }
        writeln!(out)?;
        match id.payload.mass {
            Some((m, s)) => writeln!(out, "mass: {} ± {} kg", g5(m), g5(s))?,
            None => writeln!(out, "mass: not identifiable from these data")?,
        }
        match id.payload.com {
            Some((c, s)) => writeln!(
                out,
                "centre of mass (MX, MY, MZ)/M: ({}, {}, {}) ± ({}, {}, {}) m",
                g5(c[0]),
                g5(c[1]),
                g5(c[2]),
                g5(s[0]),
                g5(s[1]),
                g5(s[2])
            )?,
            None => writeln!(out, "centre of mass: not identifiable (needs M, MX, MY, MZ)")?,
        }
        match id.payload.inertia_com {
            Some(i) => {
                writeln!(out, "inertia about the centre of mass (kg m²):")?;
                for row in i {
                    writeln!(out, "  [{:>12} {:>12} {:>12}]", g5(row[0]), g5(row[1]), g5(row[2]))?;
                }
            }
            None => writeln!(out, "inertia about the centre of mass: not identifiable (needs all ten parameters)")?,
        }
        writeln!(out)?;
        return write_errors(out, model.joint_names().as_slice(), e, &id.fit, id.validation.as_ref());
    }

    let options = IdentifyOptions {
        preprocess,
        friction,
        estimate: estimate_options,
        estimation_fraction: fraction,
        consistency: Some(ConsistencyOptions::default()),
    };
    let spinner = crate::format::spinner(&format!("identifying {}", model.name()), args.json);
    let id = identify_runs(model, &runs, validation.as_ref(), &options);
    spinner.finish_and_clear();
    let id = id.map_err(|e| in_file(e, first, format!("cannot identify {}", model.name())))?;
    if !args.json {
        crate::note!("done in {:.2} s", started.elapsed().as_secs_f64());
    }
    if let Some(path) = &args.plot {
        let title = format!("{}: measured and predicted torques", model.name());
        draw(path, &title, model.joint_names().as_slice(), &id.fit, id.validation.as_ref())?;
        if !args.json {
            crate::note!("plot written to {}", path.display());
        }
    }
    let e = &id.estimate;
    if args.json {
        note_cutoff(&id.preprocessing, model.joint_names().as_slice());
        return write_json(out, model.name(), e, id.validation.as_ref().map(|v| v.relative_error_percent));
    }
    let added: Vec<&str> = id.layout.names[id.layout.base..].iter().map(String::as_str).collect();
    writeln!(
        out,
        "robot {}: {N} joint{}, {B} base parameters{}",
        model.name(),
        if N == 1 { "" } else { "s" },
        if added.is_empty() {
            String::new()
        } else {
            format!(" + {} friction parameters added ({})", added.len(), added.join(" "))
        }
    )?;
    write_data(out, &runs, &id.preprocessing, model.joint_names().as_slice(), &split)?;
    writeln!(
        out,
        "estimation: {}; condition number (column-scaled stacked regressor): {}",
        match e.weighting {
            Weighting::Ordinary => "ordinary least squares",
            Weighting::Weighted => "weighted least squares (rows of joint j weighted by 1/σ_j)",
        },
        g5(e.condition_number)
    )?;
    writeln!(out)?;
    write_table(out, e, e.essential.as_ref().map(|s| s.kept.as_slice()))?;
    writeln!(out)?;
    if let Some(s) = &e.essential {
        let names: Vec<&str> = s.kept.iter().map(|&i| e.names[i].as_str()).collect();
        writeln!(
            out,
            "essential parameters (*): {} of {} (weighted relative error {} % against {} % with all): {}",
            s.kept.len(),
            e.names.len(),
            g5(s.relative_error_percent),
            g5(s.full_relative_error_percent),
            names.join(" ")
        )?;
    }
    write_joint_values(
        out,
        "residual std per joint (σ̂_j of the weights)",
        model.joint_names().as_slice(),
        &e.joint_noise_std,
    )?;
    write_errors(out, model.joint_names().as_slice(), e, &id.fit, id.validation.as_ref())?;
    writeln!(out)?;
    let Some(report) = &id.consistency else { return Ok(()) };
    let consistency = &report.check;
    if consistency.consistent {
        writeln!(
            out,
            "physical consistency: consistent (standard parameters with positive definite pseudo-inertias reproduce \
             the estimate)"
        )?;
    } else {
        writeln!(out, "physical consistency: NOT consistent; the completion nearest the description's parameters has")?;
        for v in &consistency.violations {
            writeln!(out, "  {v}")?;
        }
        writeln!(
            out,
            "  and no other standard parameters reproduce the estimate with every link realizable. The nearest \
             consistent estimate (weighted residual up by {} σ²{}) moves:",
            g5(consistency.increase_in_variances),
            if consistency.converged { "" } else { ", ADMM stopped at its iteration limit" }
        )?;
        for m in consistency.moved.iter().take(15) {
            writeln!(
                out,
                "  {:<8} {:>12} → {:>12}  ({} σ)",
                m.name,
                g5(m.estimate),
                g5(m.consistent),
                g5(m.change_in_std)
            )?;
        }
        if consistency.moved.len() > 15 {
            writeln!(out, "  … and {} more", consistency.moved.len() - 15)?;
        }
        if let (Some(v), Some(c)) = (&id.validation, &report.validation) {
            writeln!(
                out,
                "  validation relative error with the consistent estimate: {} % (least squares: {} %)",
                g5(c.relative_error_percent),
                g5(v.relative_error_percent)
            )?;
        }
    }
    Ok(())
}

/// With `--json`: the cutoff chosen and why, as a note on stderr (stdout has only the JSON object).
fn note_cutoff(p: &Preprocessing, joints: &[&str]) {
    if p.cutoff_choice.reason != CutoffReason::Given {
        crate::note!("note: low-pass {}", p.cutoff_choice.explanation(joints));
    }
}

/// The data and preprocessing lines of the report.
fn write_data(out: &mut impl Write, runs: &[Record], p: &Preprocessing, joints: &[&str], split: &str) -> Result<()> {
    let run = |data: &Record| {
        let t = &data.time;
        format!("{}, {} samples, t = {} … {} s", data.source, data.len(), g5(t[0]), g5(t[t.len() - 1]))
    };
    let resampled =
        if p.resampled { format!("; irregular time stamps resampled to {} Hz", g5(p.rate)) } else { String::new() };
    match runs {
        [one] => writeln!(out, "data: {}{resampled}", run(one))?,
        _ => {
            writeln!(out, "data: {} runs, each filtered on its own{resampled}", runs.len())?;
            for r in runs {
                writeln!(out, "  {}", run(r))?;
            }
        }
    }
    writeln!(
        out,
        "preprocessing: Butterworth order {} at {} Hz forward and backward, {}; {} samples dropped at each end; \
         decimation by {} → {} samples",
        p.order,
        g5(p.cutoff),
        if p.measured_velocity { "measured velocities" } else { "velocities by central differences" },
        p.edge,
        p.decimation,
        p.samples
    )?;
    writeln!(out, "low-pass {}", p.cutoff_choice.explanation(joints))?;
    writeln!(out, "split: {split}")?;
    Ok(())
}

/// The parameter table; `essential` marks those kept.
fn write_table(out: &mut impl Write, e: &Estimate, essential: Option<&[usize]>) -> Result<()> {
    writeln!(out, "  {:<8} {:>14} {:>12} {:>12}", "param", "value", "std", "rel. std %")?;
    for (i, name) in e.names.iter().enumerate() {
        let mark = if essential.is_some_and(|k| k.contains(&i)) { " *" } else { "" };
        writeln!(
            out,
            "  {name:<8} {:>14} {:>12} {:>12}{mark}",
            g5(e.values[i]),
            g5(e.std[i]),
            g5(e.relative_std_percent[i])
        )?;
    }
    Ok(())
}

/// One value per joint on a line.
fn write_joint_values(out: &mut impl Write, what: &str, joints: &[&str], values: &[f64]) -> Result<()> {
    let cells: Vec<String> = joints.iter().zip(values).map(|(j, v)| format!("{j} {}", g5(*v))).collect();
    writeln!(out, "{what}: {}", cells.join(", "))?;
    Ok(())
}

/// The torque errors on the estimation and validation data.
fn write_errors<const N: usize>(
    out: &mut impl Write,
    joints: &[&str],
    e: &Estimate,
    fit: &Validation<N>,
    validation: Option<&Validation<N>>,
) -> Result<()> {
    write_joint_values(out, "RMS torque error per joint (estimation)", joints, &e.rms_error)?;
    writeln!(out, "relative error (estimation): {} %", g5(fit.relative_error_percent))?;
    match validation {
        Some(v) => {
            write_joint_values(out, "RMS torque error per joint (validation)", joints, &v.rms_error)?;
            writeln!(out, "relative error (validation, {}): {} %", v.source, g5(v.relative_error_percent))?;
        }
        None => writeln!(out, "validation: none (--holdout 0 and no --validate)")?,
    }
    Ok(())
}

/// The JSON object.
fn write_json(out: &mut impl Write, robot: &str, e: &Estimate, validation: Option<f64>) -> Result<()> {
    let json = IdentifyJson {
        robot: robot.to_string(),
        parameters: e
            .names
            .iter()
            .enumerate()
            .map(|(i, name)| ParameterJson {
                name: name.clone(),
                value: e.values[i],
                std: e.std[i],
                relative_std_percent: e.relative_std_percent[i],
            })
            .collect(),
        condition_number: e.condition_number,
        rms_error: e.rms_error.clone(),
        relative_error_percent: e.relative_error_percent,
        validation_relative_error_percent: validation,
    };
    serde_json::to_writer(&mut *out, &json)?;
    writeln!(out)?;
    Ok(())
}

/// Measured against predicted torque, one row of charts per joint, one column per data set (estimation, then
/// validation), drawn by the shared plotting module.
fn draw<const N: usize>(
    path: &Path,
    title: &str,
    joints: &[&str],
    fit: &Validation<N>,
    validation: Option<&Validation<N>>,
) -> Result<()> {
    let mut sets = vec![("estimation", fit)];
    if let Some(v) = validation {
        sets.push(("validation", v));
    }
    let mut charts = Vec::with_capacity(N * sets.len());
    for j in 0..N {
        for (what, v) in &sets {
            let joint = joints.get(j).copied().unwrap_or("?");
            charts.push(Chart {
                title: format!("{joint} {what}: RMS error {}", g5(v.rms_error[j])),
                y_label: "torque".into(),
                lines: vec![
                    Line { label: "measured".into(), time: &v.time, values: v.measured.iter().map(|m| m[j]).collect() },
                    Line {
                        label: "predicted".into(),
                        time: &v.time,
                        values: v.predicted.iter().map(|m| m[j]).collect(),
                    },
                ],
                y_range: None,
            });
        }
    }
    crate::plot::draw_charts(path, title, &charts, sets.len())
}
