//! The reports of the convergence test as the paper prints them: the table of real against estimated base
//! parameters with the paper's accuracy (`100 · real / estimated`, Tables 1 and 2), each parameter's torque share and
//! judged error, the tracking and the saturation, as text ([`run_table`], [`short_table`], [`multistep_table`],
//! [`payload_table`]) and as one serializable object ([`JsonReport`]).
//!
//! ```
//! use generated::Scara;
//! use symdyn_control::RobotModel;
//! use symdyn_sim::Drive;
//! use symdyn_sim::convergence::{self, ConvergenceConfig, report};
//!
//! let gear = Scara.velocity_limits().map(Drive::default_gear);
//! let mut config = ConvergenceConfig::defaults(&Scara, 0.005, gear);
//! config.duration = 0.5;
//! let run = convergence::run(Scara, &config, &mut |_| {}).expect("runs");
//! let text = report::run_table(&run, &Scara.joint_names(), &config, "initial estimates 5 × true");
//! assert!(text.starts_with("robot: scara — Slotine–Li adaptive control, Ts = 0.005 s"));
//! assert_eq!(report::JsonReport::of_run(&run).parameters.len(), 15);
//! ```

use std::fmt::Write as _;

use serde::Serialize;

use super::{ConvergenceConfig, ConvergenceReport, MultistepReport, Payload, PayloadReport, accuracy_percent};

/// One parameter of a [`JsonReport`]: its name, true value, estimate, the paper's accuracy, and for a run's base
/// parameters the torque share, the judged error and the parts of the error from the fit's information. A value
/// that is undefined (a true value of 0, a load's parameter, a run without least-squares adaptation) is left out
/// of the row: the output never holds `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JsonRow {
    /// The parameter's name (a base parameter, or a load's standard parameter).
    pub name: String,
    /// The true value.
    pub real: f64,
    /// The estimate at the end of the run.
    pub estimated: f64,
    /// `100 · real / estimated`; `None` where either is 0 (the JSON row then has no `accuracy_percent`: the output
    /// never holds `null`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy_percent: Option<f64>,
    /// `100 · (estimated − real) / |real|`, the plain relative error with its sign.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_percent: Option<f64>,
    /// The largest share of a joint's RMS torque the parameter carries (%; see [`super::ParameterRow`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_share_percent: Option<f64>,
    /// The judged error (%; see the [`super`] docs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub judged_error_percent: Option<f64>,
    /// The predicted bias, `100 · residual part / |real|` (see [`super::information`]): the error the prediction
    /// rows' residuals at the true parameters leave.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted_bias_percent: Option<f64>,
    /// The whole predicted error (prior + residual + tracking parts), `100 · / |real|`: equal to `error_percent`
    /// where every parameter adapted throughout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted_error_percent: Option<f64>,
    /// The standard error at the residuals' level, `100 · / |real|`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub standard_error_percent: Option<f64>,
}

impl JsonRow {
    /// A row with the name, values and accuracy only.
    fn plain(name: String, real: f64, estimated: f64) -> Self {
        JsonRow {
            name,
            real,
            estimated,
            accuracy_percent: accuracy_percent(real, estimated),
            error_percent: None,
            torque_share_percent: None,
            judged_error_percent: None,
            predicted_bias_percent: None,
            predicted_error_percent: None,
            standard_error_percent: None,
        }
    }
}

/// `100 · x / |real|`, `None` where the true value is 0 or the result is not finite.
fn percent_of(x: f64, real: f64) -> Option<f64> {
    let v = 100.0 * x / real.abs();
    (real != 0.0 && v.is_finite()).then_some(v)
}

/// A run's report as one object (what `symdyn converge --json` prints).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JsonReport {
    /// The robot's name.
    pub robot: String,
    /// The rows of the table: the base parameters, or with [`JsonReport::of_payload`] the load's parameters.
    pub parameters: Vec<JsonRow>,
    /// The largest `|q_d − q|` per joint over the run.
    pub max_tracking_error: Vec<f64>,
    /// Samples in which a drive limit was active.
    pub saturated_samples: usize,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// What the controller measured: `ideal` (positions and exact velocity) or `encoder` (the count alone).
    pub sensing: String,
}

impl JsonReport {
    /// The object of `report` with its table rows `parameters`.
    fn with_rows<const N: usize>(report: &ConvergenceReport<N>, parameters: Vec<JsonRow>) -> Self {
        JsonReport {
            robot: report.robot.to_string(),
            parameters,
            max_tracking_error: report.max_tracking_error.to_vec(),
            saturated_samples: report.saturated_samples,
            simulated_seconds: report.simulated_seconds,
            sensing: report.sensing.to_string(),
        }
    }

    /// The object of a run, one row per base parameter.
    pub fn of_run<const N: usize>(report: &ConvergenceReport<N>) -> Self {
        let rows = report
            .parameters
            .iter()
            .map(|p| {
                let finite = |v: f64| v.is_finite().then_some(v);
                JsonRow {
                    error_percent: percent_of(p.estimated - p.real, p.real),
                    torque_share_percent: finite(100.0 * p.torque_share),
                    judged_error_percent: finite(100.0 * p.judged_error),
                    predicted_bias_percent: p.bias.and_then(|b| percent_of(b.residual, p.real)),
                    predicted_error_percent: p.bias.and_then(|b| percent_of(b.predicted_error(), p.real)),
                    standard_error_percent: p.bias.and_then(|b| percent_of(b.standard_error, p.real)),
                    ..JsonRow::plain(p.name.to_string(), p.real, p.estimated)
                }
            })
            .collect();
        Self::with_rows(report, rows)
    }

    /// The object of a payload identification: the load's standard parameters as the rows, the run's tracking and
    /// saturation.
    pub fn of_payload<const N: usize>(report: &PayloadReport<N>) -> Self {
        let rows = report.load.iter().map(|l| JsonRow::plain(l.name.clone(), l.real, l.estimated)).collect();
        Self::with_rows(&report.run, rows)
    }
}

/// The paper's accuracy as printed: one decimal and `%`, `—` where it is undefined.
fn accuracy_text(accuracy: Option<f64>) -> String {
    accuracy.map_or("—".to_string(), |a| format!("{a:.1} %"))
}

/// The width of the parameter column: the longest name, at least as wide as its header.
fn name_width<'a>(names: impl Iterator<Item = &'a str>) -> usize {
    names.map(str::len).max().unwrap_or(4).max(9)
}

/// The largest tracking error per joint, one joint a line, and the saturated samples.
fn tracking_lines<const N: usize>(s: &mut String, report: &ConvergenceReport<N>, joints: &[&str; N]) {
    let _ = writeln!(s, "max tracking error per joint:");
    for (name, e) in joints.iter().zip(&report.max_tracking_error) {
        let _ = writeln!(s, "  {name:<6} {e:.3e}");
    }
    let _ = writeln!(s, "saturated samples: {}", report.saturated_samples);
}

/// The paper-style table of a run and its summaries: beside the paper's columns (real, estimated, accuracy), each
/// parameter's share of the joint torque and its judged error (the measure by which convergence is judged, see the
/// [`super`] docs), the worst judged error, the largest tracking error per joint (`joints` names them) and the
/// saturated samples; `start` says where the estimates started (e.g. `initial estimates 5 × true`).
pub fn run_table<const N: usize, const B: usize>(
    report: &ConvergenceReport<N>,
    joints: &[&str; N],
    config: &ConvergenceConfig<N, B>,
    start: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot: {} — Slotine–Li adaptive control, Ts = {} s, {start}, {} s simulated",
        report.robot, config.sample_period, report.simulated_seconds
    );
    let _ = writeln!(s);
    let width = name_width(report.parameters.iter().map(|p| p.name));
    let _ = writeln!(
        s,
        "{:>3}  {:<width$}  {:>14}  {:>14}  {:>10}  {:>12}  {:>8}",
        "P", "parameter", "real", "estimated", "accuracy", "torque share", "judged"
    );
    for (k, p) in report.parameters.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:>3}  {:<width$}  {:>14.6}  {:>14.6}  {:>10}  {:>10.3} %  {:>6.2} %",
            k + 1,
            p.name,
            p.real,
            p.estimated,
            accuracy_text(p.accuracy_percent),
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
    tracking_lines(&mut s, report, joints);
    s
}

/// The short table of a run: the paper's columns and the judged error, then the worst judged error, the tracking
/// errors (`joints` names them) and the saturation, one line each.
pub fn short_table<const N: usize>(report: &ConvergenceReport<N>, joints: &[&str; N]) -> String {
    let mut s = String::new();
    let width = name_width(report.parameters.iter().map(|p| p.name));
    let _ = writeln!(
        s,
        "{:>3}  {:<width$}  {:>12}  {:>12}  {:>10}  {:>8}",
        "P", "parameter", "real", "estimated", "accuracy", "judged"
    );
    for (k, p) in report.parameters.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:>3}  {:<width$}  {:>12.6}  {:>12.6}  {:>10}  {:>6.2} %",
            k + 1,
            p.name,
            p.real,
            p.estimated,
            accuracy_text(p.accuracy_percent),
            100.0 * p.judged_error
        );
    }
    if let Some((name, worst)) = report.worst() {
        let _ = writeln!(s, "worst judged error: {:.2} % ({name})", 100.0 * worst);
    }
    let errors: Vec<String> =
        joints.iter().zip(&report.max_tracking_error).map(|(j, e)| format!("{j} {e:.3e}")).collect();
    let _ = writeln!(s, "max tracking error: {}", errors.join(", "));
    let _ = writeln!(s, "saturated samples: {}", report.saturated_samples);
    s
}

/// Joint positions as printed: the one value where all are equal (`0`), else the list.
fn positions_text(locked: &[f64]) -> String {
    match locked.split_first() {
        Some((first, rest)) if rest.iter().all(|v| v == first) => format!("{first}"),
        _ => format!("{locked:?}"),
    }
}

/// The report of the multistep procedure ([`super::run_multistep`]): step 1's short table, the lock map's fit, step
/// 2's full table; `arm_joints` and `full_joints` name the two models' joints, `arm` and `full` are the two steps'
/// settings, `locked` the positions at which step 1 held the wrist (the full robot's joints beyond the arm's).
pub fn multistep_table<const NA: usize, const BA: usize, const NF: usize, const BF: usize>(
    report: &MultistepReport<NA, BA, NF, BF>,
    arm_joints: &[&str; NA],
    full_joints: &[&str; NF],
    arm: &ConvergenceConfig<NA, BA>,
    full: &ConvergenceConfig<NF, BF>,
    locked: &[f64],
) -> String {
    let held = positions_text(locked);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "the multistep procedure on {}: step 1 the arm with the wrist held at {held}, step 2 the whole robot from \
         step 1's estimates",
        report.full.robot
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "step 1: {} (the arm, the wrist lumped into link {NA}) on the {NF}-DOF plant with the wrist held — Ts = {} s, \
         initial estimates {} × true, {} s simulated",
        report.arm.robot, arm.sample_period, arm.scale, report.arm.simulated_seconds
    );
    let _ = write!(s, "{}", short_table(&report.arm, arm_joints));
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "lock map: the arm's {BA} base parameters = A × the {NF}-DOF robot's {BF} (wrist at {held}, at rest), fitted \
         by least squares; largest residual {:.1e} of the largest regressor entry",
        report.map.residual
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "step 2: the whole robot from step 1's values");
    let start = format!(
        "initial estimates: step 1's mapped onto the {NF}-DOF parameters, the smallest change of {} × true that \
         agrees with them",
        full.scale
    );
    let _ = write!(s, "{}", run_table(&report.full, full_joints, full, &start));
    s
}

/// The report of a payload identification ([`super::run_payload`]): the load's parameters (real, estimated,
/// accuracy, identifiable), the tuned base parameters, the frozen ones' drift, tracking and saturation; `joints`
/// names the joints, `config` is the run's settings, `payload` the true load, and `inertia_note` (e.g. `a solid
/// sphere of radius 5 cm`) says, when given, where the load's inertia came from.
pub fn payload_table<const N: usize, const B: usize>(
    report: &PayloadReport<N>,
    joints: &[&str; N],
    config: &ConvergenceConfig<N, B>,
    payload: &Payload,
    inertia_note: Option<&str>,
) -> String {
    let run = &report.run;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot: {} — payload identification on link {N}: the robot's base parameters frozen at their values, the {} \
         the load changes tuned; Ts = {} s, initial estimates the robot's values + {} × the load's contribution, {} \
         s simulated",
        run.robot,
        report.tuned.len(),
        config.sample_period,
        config.scale,
        run.simulated_seconds
    );
    let [ixx, iyy, izz, ixy, ixz, iyz] = payload.inertia;
    let [x, y, z] = payload.com;
    let note = inertia_note.map_or(String::new(), |n| format!(" ({n})"));
    let _ = writeln!(
        s,
        "load: {} kg, centre of mass ({x}, {y}, {z}) m in the link {N} frame, inertia about it IXX {ixx:.6}, IXY \
         {ixy:.6}, IXZ {ixz:.6}, IYY {iyy:.6}, IYZ {iyz:.6}, IZZ {izz:.6} kg m²{note}",
        payload.mass
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "the load's standard parameters about the link {N} frame's origin (XX = IXX + M (CY² + CZ²), XY = IXY − M CX \
         CY, …, MX = M CX, …, M):"
    );
    let _ = writeln!(s, "{:<9}  {:>12}  {:>12}  {:>10}  identifiable", "load", "real", "estimated", "accuracy");
    for l in &report.load {
        let accuracy = accuracy_text(accuracy_percent(l.real, l.estimated));
        let identifiable = if l.identifiable { "yes" } else { "no" };
        let _ = writeln!(s, "{:<9}  {:>12.6}  {:>12.6}  {:>10}  {identifiable}", l.name, l.real, l.estimated, accuracy);
    }
    let _ = writeln!(
        s,
        "the base parameters see {} independent combination(s) of the load's {} parameters; identifiable: yes where \
         they determine the parameter on its own, no where they see it only in combinations with others or not at \
         all; estimated: the least-squares load of minimum norm; accuracy = 100 · real / estimated",
        report.identifiable_combinations,
        report.load.len()
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "tuned base parameters (real: the robot's with the load):");
    let width = name_width(report.tuned.iter().map(|&i| run.parameters[i].name));
    let _ = writeln!(
        s,
        "{:<width$}  {:>14}  {:>14}  {:>10}  {:>8}",
        "parameter", "real", "estimated", "accuracy", "judged"
    );
    for &i in &report.tuned {
        let p = &run.parameters[i];
        let _ = writeln!(
            s,
            "{:<width$}  {:>14.6}  {:>14.6}  {:>10}  {:>6.2} %",
            p.name,
            p.real,
            p.estimated,
            accuracy_text(p.accuracy_percent),
            100.0 * p.judged_error
        );
    }
    let worst = report
        .tuned
        .iter()
        .map(|&i| (run.parameters[i].name, run.parameters[i].judged_error))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((name, e)) = worst {
        let _ = writeln!(s, "worst judged error of the tuned: {:.2} % ({name})", 100.0 * e);
    }
    let _ = writeln!(
        s,
        "frozen parameters ({}): largest change over the run {:.3e}",
        run.parameters.len().saturating_sub(report.tuned.len()),
        report.frozen_drift
    );
    let _ = writeln!(s);
    tracking_lines(&mut s, run, joints);
    s
}
