//! Any trajectory sampled at a fixed period, and written as CSV with or without the phase column.

use std::io::Write;
use std::path::Path;

use super::{Reference, Trajectory, TrajectoryError};

/// The most samples [`sample`] gives (100 million: several GB of references).
pub const MAX_SAMPLES: usize = 100_000_000;

/// The trajectory sampled every `dt` seconds from 0 to its duration (the last sample at the first multiple of
/// `dt` not before the end).
pub fn sample<const N: usize, T: Trajectory<N> + ?Sized>(
    trajectory: &T,
    dt: f64,
) -> Result<Vec<(f64, Reference<N>)>, TrajectoryError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TrajectoryError::BadSamplePeriod { value: dt });
    }
    let duration = trajectory.duration().max(0.0);
    let n = (duration / dt - 1e-9).ceil().max(0.0);
    // Infinite for a trajectory without end or a period tiny against the duration.
    if n.is_nan() || n >= MAX_SAMPLES as f64 {
        return Err(TrajectoryError::TooMany { what: "samples", count: n + 1.0, limit: MAX_SAMPLES });
    }
    let n = n as usize;
    Ok((0..=n).map(|k| (k as f64 * dt, trajectory.reference(k as f64 * dt))).collect())
}

/// The trajectory CSV's column names: `t, q1…qN, qd1…qdN, qdd1…qddN, phase`.
pub fn csv_header(joints: usize) -> Vec<String> {
    let mut h = motion_header(joints);
    h.push("phase".to_string());
    h
}

/// `t, q1…qN, qd1…qdN, qdd1…qddN`.
fn motion_header(joints: usize) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for name in ["q", "qd", "qdd"] {
        h.extend((1..=joints).map(|j| format!("{name}{j}")));
    }
    h
}

/// Writes the trajectory sampled every `dt` seconds (see [`sample`]) as CSV with the header of [`csv_header`].
pub fn write_csv<const N: usize, T: Trajectory<N> + ?Sized, W: Write>(
    trajectory: &T,
    dt: f64,
    w: W,
) -> Result<(), TrajectoryError> {
    write_rows(trajectory, dt, true, w)
}

/// Writes the trajectory sampled every `dt` seconds (see [`sample`]) as CSV without the phase column:
/// `t, q1…qN, qd1…qdN, qdd1…qddN`, every cell a number (the identification's input format, torques aside).
pub fn write_motion_csv<const N: usize, T: Trajectory<N> + ?Sized, W: Write>(
    trajectory: &T,
    dt: f64,
    w: W,
) -> Result<(), TrajectoryError> {
    write_rows(trajectory, dt, false, w)
}

/// [`write_csv`] into a file.
pub fn save_csv<const N: usize, T: Trajectory<N> + ?Sized>(
    trajectory: &T,
    dt: f64,
    path: &Path,
) -> Result<(), TrajectoryError> {
    save(trajectory, dt, true, path)
}

/// [`write_motion_csv`] into a file.
pub fn save_motion_csv<const N: usize, T: Trajectory<N> + ?Sized>(
    trajectory: &T,
    dt: f64,
    path: &Path,
) -> Result<(), TrajectoryError> {
    save(trajectory, dt, false, path)
}

fn write_rows<const N: usize, T: Trajectory<N> + ?Sized, W: Write>(
    trajectory: &T,
    dt: f64,
    phase: bool,
    mut w: W,
) -> Result<(), TrajectoryError> {
    let samples = sample(trajectory, dt)?;
    let io = |e: std::io::Error| TrajectoryError::Io { file: "<writer>".to_string(), message: e.to_string() };
    let header = if phase { csv_header(N) } else { motion_header(N) };
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    for (t, r) in samples {
        let mut line = format!("{t}");
        for v in r.q.iter().chain(&r.qd).chain(&r.qdd) {
            line.push(',');
            line.push_str(&v.to_string());
        }
        if phase {
            line.push(',');
            line.push_str(r.phase.key());
        }
        writeln!(w, "{line}").map_err(io)?;
    }
    Ok(())
}

fn save<const N: usize, T: Trajectory<N> + ?Sized>(
    trajectory: &T,
    dt: f64,
    phase: bool,
    path: &Path,
) -> Result<(), TrajectoryError> {
    let io = |e: std::io::Error| TrajectoryError::Io { file: path.display().to_string(), message: e.to_string() };
    let file = std::fs::File::create(path).map_err(io)?;
    let mut w = std::io::BufWriter::new(file);
    write_rows(trajectory, dt, phase, &mut w).map_err(|e| match e {
        TrajectoryError::Io { message, .. } => TrajectoryError::Io { file: path.display().to_string(), message },
        other => other,
    })?;
    w.flush().map_err(io)
}
