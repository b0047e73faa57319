//! `symdyn eval`: the model evaluated at one state with the description's parameters, by the Newton–Euler
//! recursions of [`NumericModel`] (nothing is expanded, so any chain length is fast), or with `--generated` every
//! generated function evaluated on its expression graph ([`Built::evaluate_all`]: the values the emitted Rust
//! computes).

use std::io::Write;

use anyhow::{Context, Result};
use serde::Serialize;
use symdyn::codegen::{Built, build};
use symdyn::dynamics::NumericModel;
use symdyn::robot::Robot;

use crate::args::{RobotArgs, joint_vector};

/// Arguments of `symdyn eval`.
#[derive(Debug, Clone, clap::Args)]
pub struct EvalArgs {
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Refuse a robot with more than N joints (the time grows with about the fourth power of the number of joints)
    /// [default: 100, or 40 with --generated].
    #[arg(long, value_name = "N")]
    pub max_joints: Option<usize>,
    /// Joint positions, comma-separated, one per joint (rad or m), e.g. `--q=-0.1,0.2,0`.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
    /// Joint velocities, comma-separated (rad/s or m/s).
    #[arg(long, value_name = "QD", allow_hyphen_values = true)]
    pub qd: String,
    /// Joint accelerations, comma-separated (rad/s^2 or m/s^2).
    #[arg(long, value_name = "QDD", allow_hyphen_values = true)]
    pub qdd: String,
    /// Print exactly one JSON object on stdout instead of the text tables.
    #[arg(long)]
    pub json: bool,
    /// Evaluate the rigid-body model only: armature and friction are left out.
    #[arg(long)]
    pub no_drives: bool,
    /// Evaluate every generated function (`symdyn gen`'s code, on its expression graph) instead of the numeric
    /// recursions: the base parameters from the description's standard parameters through `base_parameters`, the
    /// regressor at qrd = qd, qrdd = qdd, the forward dynamics at --tau.
    #[arg(long)]
    pub generated: bool,
    /// With --generated: the joint torques of the forward dynamics and its derivatives, comma-separated [default:
    /// the generated inverse dynamics at q, qd, qdd, so that the forward dynamics gives qdd back].
    #[arg(long, value_name = "TAU", allow_hyphen_values = true, requires = "generated")]
    pub tau: Option<String>,
}

/// The evaluated model, also the JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// Number of joints.
    pub dof: usize,
    /// `H(q)`, armature included when the model carries it; row-major.
    pub mass_matrix: Vec<Vec<f64>>,
    /// `C(q, q̇) q̇`.
    pub coriolis: Vec<f64>,
    /// `D(q)`.
    pub gravity: Vec<f64>,
    /// The inverse-dynamics torque with the drive terms the model carries.
    pub tau: Vec<f64>,
}

/// Loads the robot, parses the state, evaluates and prints.
pub fn run(args: &EvalArgs, out: &mut impl Write) -> Result<()> {
    let loaded = args.robot.load()?;
    let robot = if args.no_drives { loaded.without_drives() } else { loaded };
    let default_limit =
        if args.generated { crate::args::DEFAULT_MAX_JOINTS } else { crate::args::DEFAULT_MAX_JOINTS_EVAL };
    let what = if args.generated { "the generated functions" } else { "the evaluation" };
    crate::args::check_chain_length(&robot, args.max_joints.unwrap_or(default_limit), what)?;
    let q = joint_vector("--q", &args.q, &robot)?;
    let qd = joint_vector("--qd", &args.qd, &robot)?;
    let qdd = joint_vector("--qdd", &args.qdd, &robot)?;
    if args.generated {
        let tau = args.tau.as_deref().map(|t| joint_vector("--tau", t, &robot)).transpose()?;
        let built = build(&robot).with_context(|| format!("cannot build the generated model of `{}`", robot.name))?;
        return run_generated(&robot, &built, [&q, &qd, &qdd], tau.as_deref(), args.json, out);
    }
    let model = NumericModel::new(&robot).with_context(|| format!("cannot set up the model of `{}`", robot.name))?;
    let evaluation = evaluate(&model, &q, &qd, &qdd).with_context(|| format!("cannot evaluate `{}`", robot.name))?;
    if args.json {
        serde_json::to_writer(&mut *out, &evaluation)?;
        writeln!(out)?;
    } else {
        write_text(&robot, &q, &qd, &qdd, &evaluation, out)?;
    }
    Ok(())
}

/// Evaluates and prints every generated function of `built` at `[q, qd, qdd]` (and `tau`).
fn run_generated(
    robot: &Robot,
    built: &Built,
    [q, qd, qdd]: [&[f64]; 3],
    tau: Option<&[f64]>,
    json: bool,
    out: &mut impl Write,
) -> Result<()> {
    let evaluation = built
        .evaluate_all(q, qd, qdd, tau)
        .with_context(|| format!("cannot evaluate the generated functions of `{}`", robot.name))?;
    if let Some((function, k, x)) = evaluation.first_non_finite() {
        // A joint that moves no inertia: the solve with H, not the inputs, fails.
        if let Some(j) = evaluation.joint_without_inertia()
            && function.starts_with("forward_dynamics")
        {
            anyhow::bail!(
                "{function} is not finite ({x}) at this state: the mass matrix H(q) is singular, its diagonal entry \
                 for joint {} (`{}`) is 0 (the joint moves no inertia), so no accelerations answer the torques; the \
                 inverse dynamics, H, C, D and the regressor are defined (`symdyn eval` without --generated prints \
                 them)",
                j + 1,
                robot.joints[j].name
            );
        }
        anyhow::bail!(
            "{function}, entry {k} (row-major, from 0) is not finite ({x}, an overflow) at this state: the values of \
             --q, --qd, --qdd, --tau or of the description are too large"
        );
    }
    if json {
        serde_json::to_writer(&mut *out, &evaluation)?;
        writeln!(out)?;
        return Ok(());
    }
    let i = &evaluation.inputs;
    writeln!(out, "robot: {}, {} joints, {} base parameters (generated functions)", robot.name, q.len(), i.beta.len())?;
    for (name, values) in [("q", &i.q), ("qd", &i.qd), ("qdd", &i.qdd), ("tau", &i.tau), ("beta", &i.beta)] {
        writeln!(out, "  {name:<28} {}", list(values))?;
    }
    writeln!(out)?;
    for (name, value) in &evaluation.functions {
        writeln!(out, "  {name:<28} {}", list(&value.flat()))?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "every matrix row-major; tau of the forward dynamics {}",
        match tau {
            Some(_) => "as given",
            None => "= inverse_dynamics(q, qd, qdd)",
        }
    )?;
    Ok(())
}

/// A compact list: scientific notation with 6 decimals, comma-separated (zero without a sign).
fn list(values: &[f64]) -> String {
    values.iter().map(|&x| format!("{:.6e}", if x == 0.0 { 0.0 } else { x })).collect::<Vec<_>>().join(", ")
}

/// Evaluates `H`, `C q̇`, `D` and `τ` with the model's own parameter values.
pub fn evaluate(model: &NumericModel, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Evaluation> {
    let params = &model.parameters;
    let mass_matrix = model.mass_matrix(q, params)?;
    let c = model.coriolis_matrix(q, qd, params)?;
    let coriolis = c.iter().map(|row| row.iter().zip(qd).map(|(cij, qdj)| cij * qdj).sum()).collect();
    let gravity = model.gravity_torques(q, params)?;
    let tau = model.inverse_dynamics(q, qd, qdd, params)?;
    let evaluation = Evaluation { dof: model.dof(), mass_matrix, coriolis, gravity, tau };
    evaluation.check_finite()?;
    Ok(evaluation)
}

impl Evaluation {
    /// An error naming the first quantity and entry that is not finite: finite inputs can still overflow (velocities
    /// of 1e200 square to infinity), and no result is printed with `null` or `inf` in it.
    fn check_finite(&self) -> Result<()> {
        let matrix = self.mass_matrix.iter().enumerate().flat_map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(move |(j, &x)| (x, format!("the mass matrix H(q), entry ({}, {})", i + 1, j + 1)))
        });
        let vector = |values: &[f64], what: &str| -> Vec<(f64, String)> {
            values.iter().enumerate().map(|(i, &x)| (x, format!("{what}, joint {}", i + 1))).collect()
        };
        let all = matrix
            .chain(vector(&self.coriolis, "the Coriolis torques C(q, qd) qd"))
            .chain(vector(&self.gravity, "the gravity torques D(q)"))
            .chain(vector(&self.tau, "the inverse-dynamics torques tau"));
        for (x, what) in all {
            if !x.is_finite() {
                anyhow::bail!(
                    "{what} is not finite ({x}, an overflow) at this state: the values of --q, --qd, --qdd or of the \
                     description are too large"
                );
            }
        }
        Ok(())
    }
}

/// Numbers in the text tables: fixed 6 decimals.
fn num(x: f64) -> String {
    // `-0.000000` reads as a sign error; print zero without a sign.
    let s = format!("{x:.6}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// The text output: the mass matrix, then one row per joint with the state, `C q̇`, `D` and `τ`.
fn write_text(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], e: &Evaluation, out: &mut impl Write) -> Result<()> {
    writeln!(out, "robot: {}, {} joints", robot.name, e.dof)?;
    writeln!(out)?;
    writeln!(out, "mass matrix H(q):")?;
    let cells: Vec<Vec<String>> = e.mass_matrix.iter().map(|row| row.iter().map(|&x| num(x)).collect()).collect();
    let width = cells.iter().flatten().map(String::len).max().unwrap_or(1);
    for row in &cells {
        let row: Vec<String> = row.iter().map(|c| format!("{c:>width$}")).collect();
        writeln!(out, "  {}", row.join("  "))?;
    }
    writeln!(out)?;
    let headers = ["joint", "q", "qd", "qdd", "C(q,qd) qd", "D(q)", "tau"];
    let rows: Vec<Vec<String>> = (0..e.dof)
        .map(|i| {
            vec![
                (i + 1).to_string(),
                num(q[i]),
                num(qd[i]),
                num(qdd[i]),
                num(e.coriolis[i]),
                num(e.gravity[i]),
                num(e.tau[i]),
            ]
        })
        .collect();
    let widths: Vec<usize> = (0..headers.len())
        .map(|c| rows.iter().map(|r| r[c].len()).chain([headers[c].len()]).max().unwrap_or(0))
        .collect();
    let line = |cells: &[String]| -> String {
        cells.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect::<Vec<_>>().join("  ")
    };
    writeln!(out, "  {}", line(&headers.map(str::to_string)))?;
    for row in &rows {
        writeln!(out, "  {}", line(row))?;
    }
    writeln!(out)?;
    writeln!(out, "{}", torque_note(robot))?;
    Ok(())
}

/// What `tau` is made of, for the drive terms the model carries.
fn torque_note(robot: &Robot) -> String {
    let t = robot.drive_terms;
    let mut terms = vec!["H(q) qdd", "C(q,qd) qd", "D(q)"];
    for (on, term) in [(t.viscous, "Fv qd"), (t.coulomb, "Fc sgn(qd)"), (t.offset, "Fo")] {
        if on {
            terms.push(term);
        }
    }
    let armature = if t.armature { " (H includes the armature Ia)" } else { "" };
    let rigid = if t == symdyn::robot::DriveTerms::NONE { " (rigid body, no drive terms)" } else { "" };
    format!("tau = {}{armature}{rigid}", terms.join(" + "))
}
