//! The `symdyn` command: robot descriptions in, symbolic dynamic models out.
//!
//! Exit codes: 0 success, 1 an error (named on standard error), 2 a usage error (from the argument parser).
//! Messages go to standard error through [`note!`], which never panics; files are written atomically and never onto
//! an input ([`output`]).

// Standard error only through `note!`: `eprintln!` panics when standard error cannot be written.
#![deny(clippy::print_stderr)]

mod args;
mod converge;
mod d2c;
mod eval;
mod format;
mod generate;
mod graph;
mod ident;
mod identify;
mod inspect;
mod list;
mod models;
mod output;
mod params;
mod plot;

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Symbolic robot dynamics: the Lagrangian model of a serial arm from a DH table or URDF.
///
/// Every ROBOT is a built-in name (see `symdyn list`) or a path to a .toml or .urdf description.
#[derive(Debug, Parser)]
#[command(name = "symdyn", version, propagate_version = true)]
struct Cli {
    /// What to do.
    #[command(subcommand)]
    command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
enum Command {
    /// List the built-in robot descriptions.
    List,
    /// Print the symbolic model: inertia terms D_ij, Christoffel terms D_ijk, gravity D_i, regressor Y.
    Inspect(inspect::InspectArgs),
    /// Evaluate the model at one state: mass matrix, Coriolis and gravity torques, inverse dynamics; with
    /// --generated every generated function.
    Eval(eval::EvalArgs),
    /// Generate the model as nonrecursive Rust (inverse dynamics, H, C, D, regressor, forward dynamics).
    Gen(generate::GenArgs),
    /// Base parameters: closed forms over the standard parameters, checked against the numeric reduction.
    Params(params::ParamsArgs),
    /// The parameter graph: which base parameter acts on which joint torque, through which term.
    Graph(graph::GraphArgs),
    /// Identify a joint's linear ARX model from measured data (LS, IV, GLS), with its continuous equivalent.
    Ident(ident::IdentArgs),
    /// The zero-order-hold continuous equivalent of a discrete model given by its coefficients in z⁻¹.
    D2c(d2c::D2cArgs),
    /// Identify a robot's base parameters and friction from a measured run (IDIM, weighted least squares), or with
    /// --payload a load on its last link; validation, physical consistency and a torque plot.
    Identify(identify::IdentifyArgs),
    /// The paper's convergence test of the self-tuning adaptive controller: a simulated run from scaled-up initial
    /// estimates, the table of real against estimated base parameters, tracking errors, saturation, figures.
    Converge(converge::ConvergeArgs),
}

fn main() -> ExitCode {
    // Clap prints its own usage errors and exits with code 2; everything after parsing exits with 1 on error.
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let result = match &cli.command {
        Command::List => list::run(&mut out),
        Command::Inspect(args) => inspect::run(args, &mut out),
        Command::Eval(args) => eval::run(args, &mut out),
        Command::Gen(args) => generate::run(args, &mut out),
        Command::Params(args) => params::run(args, &mut out),
        Command::Graph(args) => graph::run(args, &mut out),
        Command::Ident(args) => ident::run(args, &mut out),
        Command::D2c(args) => d2c::run(args, &mut out),
        Command::Identify(args) => identify::run(args, &mut out),
        Command::Converge(args) => converge::run(args, &mut out),
    }
    .and_then(|()| out.flush().map_err(anyhow::Error::from));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A closed pipe (`symdyn inspect panda | head`) is not an error of ours.
        Err(e) if e.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) => {
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
