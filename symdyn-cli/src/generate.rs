//! `symdyn gen`: the robot's model as formatted, nonrecursive Rust.

use std::io::Write;

use anyhow::{Result, anyhow};
use symdyn::codegen::{CodegenError, CodegenOptions, generate, render_file};
use symdyn::robot::Robot;

use crate::args::RobotArgs;
use crate::output::{Outputs, write_atomic};

/// Arguments of `symdyn gen`.
#[derive(Debug, Clone, clap::Args)]
pub struct GenArgs {
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Refuse a robot with more than N joints (the time grows with about the fourth power of the number of joints).
    #[arg(long, value_name = "N", default_value_t = crate::args::DEFAULT_MAX_JOINTS)]
    pub max_joints: usize,
    /// Write the code to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<std::path::PathBuf>,
    /// Print the operation counts of the generated functions (instead of the code when no -o is given).
    #[arg(long)]
    pub stats: bool,
    /// With --stats: print exactly one JSON object.
    #[arg(long, requires = "stats")]
    pub json: bool,
    /// The generated type's name (default: the robot's name in CamelCase).
    #[arg(long, value_name = "NAME")]
    pub type_name: Option<String>,
    /// Emit no_std code (libm for sin/cos/sqrt; the runtime traits of symdyn-model implemented as in std code).
    #[arg(long)]
    pub no_std: bool,
}

/// Generates the code and writes it and/or the statistics.
pub fn run(args: &GenArgs, out: &mut impl Write) -> Result<()> {
    Outputs::new().input(&args.robot.robot).output("--output", args.output.as_deref()).check()?;
    let robot = args.robot.load()?;
    crate::args::check_chain_length(&robot, args.max_joints, "the generated code")?;
    let options = CodegenOptions { type_name: args.type_name.clone(), no_std: args.no_std };
    let generated = generate(&robot, &options).map_err(|e| match e {
        CodegenError::RobotNameNotAType { .. } => {
            let written = if Robot::is_urdf_spec(&args.robot.robot) {
                format!("<robot name=\"{}\">", robot.name)
            } else {
                format!("name = \"{}\"", robot.name)
            };
            anyhow!("cannot generate the model: {e} (the name comes from `{written}` in the description); `--type-name NAME` chooses another")
        }
        // The message of `e` holds its causes: no chain that would repeat them.
        other => anyhow!("cannot generate the model: {other}"),
    })?;
    // Formatting the code is most of the time on big models: only when it is written somewhere.
    if args.output.is_some() || !args.stats {
        let code = render_file(&generated, &gen_command(args));
        if let Some(path) = &args.output {
            write_atomic(path, |w| Ok(w.write_all(code.as_bytes())?))?;
        } else {
            out.write_all(code.as_bytes())?;
        }
    }
    if args.stats {
        if args.json {
            serde_json::to_writer(&mut *out, &generated.stats)?;
            writeln!(out)?;
        } else {
            let s = &generated.stats;
            writeln!(out, "{}: {} joints, {} base parameters", s.robot, s.dof, s.base)?;
            writeln!(out, "{:<28} {:>8} {:>8} {:>8}", "function", "add", "mul", "total")?;
            for (name, c) in &s.functions {
                writeln!(out, "{:<28} {:>8} {:>8} {:>8}", name, c.add, c.mul, c.total)?;
            }
            match &s.largest_dropped {
                Some(d) => writeln!(
                    out,
                    "negligible constants dropped (below {:e} of their scale); the largest: {:.2e}, {}",
                    symdyn::codegen::NEGLIGIBLE,
                    d.relative,
                    d.place
                )?,
                None => writeln!(out, "no constant dropped as negligible")?,
            }
        }
    }
    Ok(())
}

/// The command line recorded in the generated file's header (robot and code-shaping options only).
fn gen_command(args: &GenArgs) -> String {
    let mut cmd = format!("symdyn gen {}", args.robot.robot);
    if let Some(b) = &args.robot.base {
        cmd.push_str(&format!(" --base {b}"));
    }
    if let Some(t) = &args.robot.tip {
        cmd.push_str(&format!(" --tip {t}"));
    }
    if let Some(t) = &args.type_name {
        cmd.push_str(&format!(" --type-name {t}"));
    }
    if args.no_std {
        cmd.push_str(" --no-std");
    }
    cmd
}
