//! `symdyn params`: the base parameters of a robot in closed form, checked against the numeric reduction.

use std::io::Write;

use anyhow::{Result, anyhow};
use serde::Serialize;
use symdyn::dynamics::NumericModel;
use symdyn::expr::poly_to_string;
use symdyn::params::base_params::{BaseOptions, numeric_base_parameters};
use symdyn::params::{BaseParameters, base_parameters};

use crate::args::RobotArgs;

/// Arguments of `symdyn params`.
#[derive(Debug, Clone, clap::Args)]
pub struct ParamsArgs {
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Refuse a robot with more than N joints (the time grows with about the fourth power of the number of joints).
    #[arg(long, value_name = "N", default_value_t = crate::args::DEFAULT_MAX_JOINTS)]
    pub max_joints: usize,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One base parameter in the JSON output.
#[derive(Debug, Serialize)]
struct Entry {
    name: String,
    expression: String,
    value: f64,
}

/// The JSON output.
#[derive(Debug, Serialize)]
struct Document {
    standard: usize,
    base: usize,
    inertial_base: usize,
    parameters: Vec<Entry>,
}

/// Sets up the model, computes both reductions and prints the base parameters.
pub fn run(args: &ParamsArgs, out: &mut impl Write) -> Result<()> {
    let robot = args.robot.load()?;
    crate::args::check_chain_length(&robot, args.max_joints, "the base parameters")?;
    let model = NumericModel::new(&robot).map_err(|e| anyhow!("cannot set up the model: {e}"))?;
    let base = base_parameters(&model, &robot).map_err(|e| anyhow!("cannot compute the base parameters: {e}"))?;
    // `inertial_base`: the same model with its drive terms removed, reduced numerically.
    let rigid = robot.without_drives();
    let rigid_model = NumericModel::new(&rigid).map_err(|e| anyhow!("cannot set up the rigid-body model: {e}"))?;
    let inertial = numeric_base_parameters(&rigid_model, &rigid, &BaseOptions::default())
        .map_err(|e| anyhow!("cannot reduce the rigid-body model: {e}"))?;
    for note in &base.agreement.notes {
        crate::note!("warning: {note}; the numeric reduction decides");
    }
    let entries = entries(&model, &base);
    if args.json {
        let doc = Document {
            standard: model.layout.len(),
            base: base.numeric.base_count(),
            inertial_base: inertial.base_count(),
            parameters: entries,
        };
        serde_json::to_writer(&mut *out, &doc)?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "robot: {} — {} standard parameters, {} base parameters ({} without the drive terms)",
        robot.name,
        model.layout.len(),
        base.numeric.base_count(),
        inertial.base_count()
    )?;
    let width = entries.iter().map(|e| e.name.len()).max().unwrap_or(4);
    for e in &entries {
        writeln!(out, "{:<width$} = {:>12}   = {}", e.name, crate::format::fixed6(e.value), e.expression)?;
    }
    let g = &base.grouping;
    if base.agree() {
        writeln!(out, "closed forms and the numeric reduction agree (count and span)")?;
    }
    let approximate: Vec<&str> = g.parameters.iter().filter(|p| !p.exact).map(|p| p.name.as_str()).collect();
    if !approximate.is_empty() {
        writeln!(out, "grouped with numeric coefficients valid for this geometry only: {}", approximate.join(", "))?;
    }
    if !g.not_acting.is_empty() {
        let names: Vec<&str> = g.not_acting.iter().map(|n| n.name.as_str()).collect();
        writeln!(out, "do not act on any joint torque (joint-frame combinations): {}", names.join(", "))?;
    }
    let unidentifiable = base.numeric.unidentifiable_names(&model.layout);
    if !unidentifiable.is_empty() {
        writeln!(out, "standard parameters that never act: {}", unidentifiable.join(", "))?;
    }
    Ok(())
}

/// The printed base parameters: the closed forms when they agree with the numeric reduction, the numeric
/// combinations otherwise.
fn entries(model: &NumericModel, base: &BaseParameters) -> Vec<Entry> {
    if base.agree() {
        let names = model.names();
        base.parameters()
            .iter()
            .map(|p| Entry { name: p.name.clone(), expression: poly_to_string(&p.expression, &names), value: p.value })
            .collect()
    } else {
        let names = base.numeric.base_names(&model.layout);
        let values = base.numeric.base_values(&model.parameters);
        (0..base.numeric.base_count())
            .map(|b| Entry {
                name: names[b].clone(),
                expression: base.numeric.combination_string(b, &model.layout),
                value: values[b],
            })
            .collect()
    }
}
