//! `symdyn graph`: which base parameter acts on which joint torque, through which term, in which motion phase.

use std::io::Write;

use anyhow::{Result, anyhow};
use symdyn::dynamics::NumericModel;
use symdyn::params::graph::numeric_parameter_graph;
use symdyn::params::grouping::{GroupingOptions, group_parameters};

use crate::args::RobotArgs;

/// Output format of the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A readable table and the suggested identification order.
    Text,
    /// Graphviz DOT (`symdyn graph scara --format dot | dot -Tsvg > graph.svg`).
    Dot,
    /// One JSON object: the graph and the identification order.
    Json,
}

/// Arguments of `symdyn graph`.
#[derive(Debug, Clone, clap::Args)]
pub struct GraphArgs {
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Refuse a robot with more than N joints (the time grows with about the fourth power of the number of joints).
    #[arg(long, value_name = "N", default_value_t = crate::args::DEFAULT_MAX_JOINTS)]
    pub max_joints: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Computes the closed-form base parameters and prints their graph, read off the numeric model.
pub fn run(args: &GraphArgs, out: &mut impl Write) -> Result<()> {
    let robot = args.robot.load()?;
    crate::args::check_chain_length(&robot, args.max_joints, "the parameter graph")?;
    let model = NumericModel::new(&robot).map_err(|e| anyhow!("cannot set up the model: {e}"))?;
    let grouping = group_parameters(&model, &robot, &GroupingOptions::default())
        .map_err(|e| anyhow!("cannot group the parameters: {e}"))?;
    let graph =
        numeric_parameter_graph(&model, &robot, &grouping).map_err(|e| anyhow!("cannot evaluate the model: {e}"))?;
    let text = match args.format {
        Format::Text => graph.to_text(),
        Format::Dot => graph.to_dot(),
        Format::Json => graph.to_json(),
    };
    write!(out, "{text}")?;
    if !text.ends_with('\n') {
        writeln!(out)?;
    }
    Ok(())
}
