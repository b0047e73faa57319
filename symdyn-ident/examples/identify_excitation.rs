//! Designs an excitation trajectory for a built-in robot and writes it as CSV, ready for a robot, the simulator
//! (a `symdyn_control::motion::FourierTrajectory`, so a `Trajectory`) or `symdyn identify` once the torques are
//! measured.
//!
//! ```text
//! cargo run --release -p symdyn-ident --example identify_excitation [-- ROBOT [OUT.csv]]
//! ```
//!
//! `ROBOT` is `puma560_3dof` (default), `puma560` or `panda`; `OUT.csv` (default `excitation.csv`) gets the
//! columns `t, q1..qn, qd1..qdn, qdd1..qddn` every millisecond. Five harmonics of 0.1 Hz per joint within the
//! model's position and velocity limits and 10 rad/s² of acceleration, optimized for the condition number of the
//! stacked base regressor with viscous, Coulomb and offset friction columns.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use symdyn_control::Trajectory;
use symdyn_control::motion::save_motion_csv;
use symdyn_ident::idim::{ExcitationOptions, design_excitation};
use symdyn_model::RobotModel;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let robot = args.first().map_or("puma560_3dof", String::as_str);
    let out = args.get(1).map(PathBuf::from).unwrap_or_else(|| PathBuf::from("excitation.csv"));
    let result = match robot {
        "puma560_3dof" => run(&generated::Puma5603Dof, &out),
        "puma560" => run(&generated::Puma560, &out),
        "panda" => run(&generated::Panda, &out),
        other => Err(format!("`{other}`: choose puma560_3dof, puma560 or panda")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, out: &Path) -> Result<(), String> {
    let options = ExcitationOptions::<N> { iterations: 300, ..ExcitationOptions::default() };
    let ex = design_excitation(model, &options).map_err(|e| e.to_string())?;
    eprintln!(
        "{}: condition number {:.3} (random start {:.3}) after {} evaluations; {} s of motion",
        model.name(),
        ex.condition_number,
        ex.initial_condition_number,
        ex.evaluations,
        ex.trajectory.duration()
    );
    save_motion_csv(&ex.trajectory, 1e-3, out).map_err(|e| e.to_string())?;
    eprintln!("written to {}", out.display());
    Ok(())
}
