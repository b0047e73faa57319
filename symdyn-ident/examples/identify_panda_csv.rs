//! Converts the Panda exciting-trajectory log of Gaz et al. (RA-L 2019) to the identification's CSV format.
//!
//! ```text
//! cargo run -p symdyn-ident --example identify_panda_csv [-- DIR [OUT.csv]]
//! symdyn identify panda --data OUT.csv
//! ```
//!
//! `DIR` (default `../shared/data/panda-gaz2019` relative to the workspace root) holds `exciting_traj_time.txt`
//! (one time stamp a line) and `exciting_traj_positions.txt`, `exciting_traj_velocity.txt`,
//! `exciting_traj_torques.txt` (one value a line, seven lines per sample: joints 1 to 7). `OUT.csv` (default
//! `panda_exciting.csv` in the current directory) gets the columns `t, q1..q7, qd1..qd7, tau1..tau7`, one row per
//! time stamp, values copied unchanged: the time stamps stay irregular (about 1 ms, with gaps up to 9 ms), and
//! `symdyn identify` resamples them onto a uniform grid.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Joints of the Panda.
const JOINTS: usize = 7;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = args
        .first()
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/panda-gaz2019"));
    let out = args.get(1).map(PathBuf::from).unwrap_or_else(|| PathBuf::from("panda_exciting.csv"));
    match convert(&dir, &out) {
        Ok(rows) => {
            eprintln!("{rows} samples written to {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The numbers of a file with one value a line (blank lines skipped); errors name the file and line.
fn numbers(path: &Path) -> Result<Vec<f64>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            l.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{}: line {}: `{}` is not a finite number", path.display(), i + 1, l.trim()))
        })
        .collect()
}

/// Reads the four files of `dir`, writes the CSV to `out`, returns the number of samples.
fn convert(dir: &Path, out: &Path) -> Result<usize, String> {
    let time = numbers(&dir.join("exciting_traj_time.txt"))?;
    let signals = ["exciting_traj_positions.txt", "exciting_traj_velocity.txt", "exciting_traj_torques.txt"]
        .map(|name| (name, numbers(&dir.join(name))));
    let mut values = Vec::new();
    for (name, v) in signals {
        let v = v?;
        if v.len() != JOINTS * time.len() {
            return Err(format!(
                "{}: {} values, expected {JOINTS} per time stamp ({} time stamps)",
                dir.join(name).display(),
                v.len(),
                time.len()
            ));
        }
        values.push(v);
    }
    let names = |p: &str| (1..=JOINTS).map(|j| format!("{p}{j}")).collect::<Vec<_>>().join(",");
    let mut csv = format!("t,{},{},{}\n", names("q"), names("qd"), names("tau"));
    for (k, t) in time.iter().enumerate() {
        let _ = write!(csv, "{t}");
        for signal in &values {
            for v in &signal[JOINTS * k..JOINTS * (k + 1)] {
                let _ = write!(csv, ",{v}");
            }
        }
        csv.push('\n');
    }
    std::fs::write(out, csv).map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
    Ok(time.len())
}
