//! The record of a simulation run: every signal at every sampling instant, summaries, and CSV export.

use std::io::Write;
use std::path::Path;

use symdyn_control::Phase;

use crate::integrate::IntegrationStats;

/// Which limits of one joint's drive were active during a sampling interval.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Saturation {
    /// The current set point was beyond the D/A converter's range.
    pub dac: bool,
    /// The amplifier (current-loop output) reached its voltage limit at some instant of the interval.
    pub amplifier: bool,
    /// The set point was clamped to the motor current limit, or the motor current exceeded it.
    pub current: bool,
}

impl Saturation {
    /// True if any limit was active.
    pub fn any(&self) -> bool {
        self.dac || self.amplifier || self.current
    }
}

/// Everything at one sampling instant `t_k = k·T_s`: the reference, the true and measured state, the command and
/// the drive signals that followed from it, and the limits active over `[t_k, t_k + T_s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// The reference's motion phase.
    pub phase: Phase,
    /// Desired positions `q_d`.
    pub q_ref: [f64; N],
    /// Desired velocities `q̇_d`.
    pub qd_ref: [f64; N],
    /// Desired accelerations `q̈_d`.
    pub qdd_ref: [f64; N],
    /// True positions.
    pub q: [f64; N],
    /// True velocities.
    pub qd: [f64; N],
    /// Positions the controller saw (sensor lag, encoder quantization).
    pub q_measured: [f64; N],
    /// Velocities the controller saw.
    pub qd_measured: [f64; N],
    /// The controller's torque command.
    pub torque: [f64; N],
    /// The current set point reaching the current loop (after D/A and current limit; 0 with ideal actuators).
    pub current_set_point: [f64; N],
    /// Motor currents (0 with ideal actuators).
    pub current: [f64; N],
    /// Motor voltages just after the new set point (0 with ideal actuators).
    pub voltage: [f64; N],
    /// Limits active over the interval that starts here.
    pub saturation: [Saturation; N],
}

/// Saturated samples per joint and kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaturationCounts<const N: usize> {
    /// Samples with the D/A converter saturated.
    pub dac: [usize; N],
    /// Samples with the amplifier saturated.
    pub amplifier: [usize; N],
    /// Samples with the current limit active.
    pub current: [usize; N],
}

/// A run's record: one [`Sample`] per sampling instant `0, T_s, …, K·T_s` (the last instant is measured and
/// commanded but not integrated further), the controller's estimates at each instant, and the integrator's work.
#[derive(Debug, Clone, PartialEq)]
pub struct Log<const N: usize> {
    /// The sampling period `T_s` (s).
    pub sample_period: f64,
    /// The samples, in time order.
    pub samples: Vec<Sample<N>>,
    /// The integrator's work over the run.
    pub stats: IntegrationStats,
    /// The fixed internal step (s); `None` for the adaptive integrator.
    pub internal_step: Option<f64>,
    estimate_count: usize,
    estimates: Vec<f64>,
}

impl<const N: usize> Log<N> {
    pub(crate) fn new(sample_period: f64, capacity: usize, internal_step: Option<f64>) -> Self {
        Self {
            sample_period,
            samples: Vec::with_capacity(capacity),
            stats: IntegrationStats::default(),
            internal_step,
            estimate_count: 0,
            estimates: Vec::new(),
        }
    }

    /// Appends a sample with the controller's estimates; returns `Err(count)` of the first sample when the number
    /// of estimates changed.
    pub(crate) fn push(&mut self, sample: Sample<N>, estimates: Option<&[f64]>) -> Result<(), usize> {
        let e = estimates.unwrap_or(&[]);
        if self.samples.is_empty() {
            self.estimate_count = e.len();
            self.estimates.reserve(e.len() * self.samples.capacity());
        } else if e.len() != self.estimate_count {
            return Err(self.estimate_count);
        }
        self.estimates.extend_from_slice(e);
        self.samples.push(sample);
        Ok(())
    }

    /// Number of controller estimates per sample (0 for a controller without estimates).
    pub fn estimate_count(&self) -> usize {
        self.estimate_count
    }

    /// The controller's estimates at sample `k` (empty if none or `k` out of range).
    pub fn estimates(&self, k: usize) -> &[f64] {
        let n = self.estimate_count;
        self.estimates.get(k * n..(k + 1) * n).unwrap_or(&[])
    }

    /// The last sample's estimates, `None` when the controller has none.
    pub fn final_estimates(&self) -> Option<&[f64]> {
        if self.estimate_count == 0 || self.samples.is_empty() {
            None
        } else {
            Some(self.estimates(self.samples.len() - 1))
        }
    }

    /// Simulated time: the last sample's time (s).
    pub fn simulated_seconds(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// The largest `|q_d − q|` per joint over the run (true positions).
    pub fn max_tracking_error(&self) -> [f64; N] {
        let mut m = [0.0_f64; N];
        for s in &self.samples {
            for (j, m) in m.iter_mut().enumerate() {
                *m = m.max((s.q_ref[j] - s.q[j]).abs());
            }
        }
        m
    }

    /// The number of samples in which any limit of any joint was active.
    pub fn saturated_samples(&self) -> usize {
        self.samples.iter().filter(|s| s.saturation.iter().any(Saturation::any)).count()
    }

    /// Saturated samples per joint and kind.
    pub fn saturation_counts(&self) -> SaturationCounts<N> {
        let mut c = SaturationCounts { dac: [0; N], amplifier: [0; N], current: [0; N] };
        for s in &self.samples {
            for j in 0..N {
                c.dac[j] += s.saturation[j].dac as usize;
                c.amplifier[j] += s.saturation[j].amplifier as usize;
                c.current[j] += s.saturation[j].current as usize;
            }
        }
        c
    }

    /// The CSV column names: `t, phase`, then per signal one column per joint (`qref1 … qrefN`, `qdref…`,
    /// `qddref…`, `q…`, `qd…`, `qmeas…`, `qdmeas…`, `tau…`, `iset…`, `i…`, `u…`, `sat_dac…`, `sat_amp…`,
    /// `sat_cur…`), then the estimates `est1 … estP`.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h = vec!["t".to_string(), "phase".to_string()];
        for name in [
            "qref", "qdref", "qddref", "q", "qd", "qmeas", "qdmeas", "tau", "iset", "i", "u", "sat_dac", "sat_amp",
            "sat_cur",
        ] {
            h.extend((1..=N).map(|j| format!("{name}{j}")));
        }
        h.extend((1..=self.estimate_count).map(|p| format!("est{p}")));
        h
    }

    /// Writes the log as CSV: the header of [`Log::csv_header`], then one row per sample (flags as 0/1, the phase
    /// as `acceleration` / `constant_velocity` / `standstill`).
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "{}", self.csv_header().join(","))?;
        let mut line = String::new();
        for (k, s) in self.samples.iter().enumerate() {
            use std::fmt::Write as _;
            line.clear();
            let _ = write!(line, "{},{}", s.t, s.phase.key());
            for signal in [
                &s.q_ref,
                &s.qd_ref,
                &s.qdd_ref,
                &s.q,
                &s.qd,
                &s.q_measured,
                &s.qd_measured,
                &s.torque,
                &s.current_set_point,
                &s.current,
                &s.voltage,
            ] {
                for v in signal {
                    let _ = write!(line, ",{v}");
                }
            }
            for flag in [|x: &Saturation| x.dac, |x: &Saturation| x.amplifier, |x: &Saturation| x.current] {
                for sat in &s.saturation {
                    let _ = write!(line, ",{}", flag(sat) as u8);
                }
            }
            for v in self.estimates(k) {
                let _ = write!(line, ",{v}");
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    }

    /// Writes the CSV to a file.
    pub fn save_csv(&self, path: &Path) -> Result<(), crate::SimError> {
        let io = |e: std::io::Error| crate::SimError::Io { file: path.display().to_string(), message: e.to_string() };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        self.write_csv(&mut w).map_err(io)?;
        w.flush().map_err(io)
    }
}
