//! Measured joint data: the CSV columns, the checks (finite values, increasing time), the split into an estimation
//! and a held-out part, and the resampling of irregular time stamps onto a uniform grid.

use std::path::Path;

use crate::data::Table;

use super::IdimError;

/// Which measured velocities to read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Velocities {
    /// Read these columns (one per joint) if all of them are in the file; differentiate the positions otherwise.
    /// A file with only some of them is an error.
    IfPresent(Vec<String>),
    /// These columns (one per joint) must be in the file.
    Required(Vec<String>),
    /// Do not read velocities: differentiate the positions.
    Ignore,
}

/// The CSV columns of a record, and the gains that turn the torque columns into joint torques.
///
/// The default for `n` joints ([`Columns::standard`]) is `t`, `q1..qn`, `qd1..qdn` (used when present) and
/// `tau1..taun`, every gain 1. A torque given as a measured voltage is the column times its gain: the EMPS axis's
/// force is `35.15065188 N/V · u_V`.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The time column (s).
    pub time: String,
    /// One position column per joint (rad, or m for a prismatic joint).
    pub q: Vec<String>,
    /// The velocity columns.
    pub qd: Velocities,
    /// One torque (or force) column per joint.
    pub tau: Vec<String>,
    /// The gain of each torque column: joint torque `τ_j = gains[j] · column_j`.
    pub gains: Vec<f64>,
}

impl Columns {
    /// The documented default names for `joints` joints: `t`, `q1..qn`, `qd1..qdn` if present, `tau1..taun`.
    pub fn standard(joints: usize) -> Columns {
        let names = |prefix: &str| (1..=joints).map(|j| format!("{prefix}{j}")).collect::<Vec<_>>();
        Columns {
            time: "t".into(),
            q: names("q"),
            qd: Velocities::IfPresent(names("qd")),
            tau: names("tau"),
            gains: vec![1.0; joints],
        }
    }

    /// The number of joints (the number of position columns).
    pub fn joints(&self) -> usize {
        self.q.len()
    }
}

/// A measured run: time stamps, and per joint the positions, optionally the velocities, and the torques.
///
/// Signals are stored joint by joint: `q[j][k]` is joint `j`'s position at sample `k`.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Where the data came from (a file name, or a description), for messages.
    pub source: String,
    /// Time stamps (s), strictly increasing.
    pub time: Vec<f64>,
    /// Positions, per joint.
    pub q: Vec<Vec<f64>>,
    /// Measured velocities, per joint, if any.
    pub qd: Option<Vec<Vec<f64>>>,
    /// Joint torques (forces for prismatic joints), per joint, gains applied.
    pub tau: Vec<Vec<f64>>,
}

impl Record {
    /// A record from sample-major arrays, checked like a file ([`Record::check`]).
    pub fn from_samples<const N: usize>(
        source: &str,
        time: &[f64],
        q: &[[f64; N]],
        qd: Option<&[[f64; N]]>,
        tau: &[[f64; N]],
    ) -> Result<Record, IdimError> {
        let by_joint = |x: &[[f64; N]]| (0..N).map(|j| x.iter().map(|s| s[j]).collect()).collect::<Vec<Vec<f64>>>();
        let record = Record {
            source: source.into(),
            time: time.to_vec(),
            q: by_joint(q),
            qd: qd.map(by_joint),
            tau: by_joint(tau),
        };
        record.check()?;
        Ok(record)
    }

    /// Reads a CSV file with a header row (see [`Columns`]); every cell must be a finite number.
    pub fn read_csv(path: &Path, columns: &Columns) -> Result<Record, IdimError> {
        let table = Table::read(path)?;
        Record::from_table(&table, columns)
    }

    /// Parses CSV text with a header row; `source` names it in messages.
    pub fn parse_csv(text: &str, source: &str, columns: &Columns) -> Result<Record, IdimError> {
        let table = Table::parse(text, source)?;
        Record::from_table(&table, columns)
    }

    /// Selects the columns of a table.
    pub fn from_table(table: &Table, columns: &Columns) -> Result<Record, IdimError> {
        let joints = columns.joints();
        if joints == 0 {
            return Err(IdimError::InvalidOption { option: "columns", message: "no position column given".into() });
        }
        for (what, len) in [("torque columns", columns.tau.len()), ("gains", columns.gains.len())] {
            if len != joints {
                return Err(IdimError::ColumnCount { input: table.file.clone(), what, got: len, joints });
            }
        }
        if let Some((j, g)) = columns.gains.iter().enumerate().find(|(_, g)| !(g.is_finite() && **g != 0.0)) {
            return Err(IdimError::InvalidOption {
                option: "gains",
                message: format!("joint {}: the gain {g} is not a finite nonzero number", j + 1),
            });
        }
        let take = |names: &[String]| -> Result<Vec<Vec<f64>>, IdimError> {
            names.iter().map(|n| Ok(table.column(n)?.to_vec())).collect()
        };
        let qd = match &columns.qd {
            Velocities::Ignore => None,
            Velocities::Required(names) => {
                if names.len() != joints {
                    return Err(IdimError::ColumnCount {
                        input: table.file.clone(),
                        what: "velocity columns",
                        got: names.len(),
                        joints,
                    });
                }
                Some(take(names)?)
            }
            Velocities::IfPresent(names) => {
                let present: Vec<&String> = names.iter().filter(|n| table.names.contains(n)).collect();
                if present.is_empty() {
                    None
                } else if present.len() == names.len() && names.len() == joints {
                    Some(take(names)?)
                } else {
                    let missing: Vec<&str> =
                        names.iter().filter(|n| !table.names.contains(n)).map(String::as_str).collect();
                    return Err(IdimError::PartialVelocities {
                        input: table.file.clone(),
                        present: present.iter().map(|s| s.to_string()).collect(),
                        missing: missing.iter().map(|s| s.to_string()).collect(),
                    });
                }
            }
        };
        let used = |name: &String| {
            columns.q.contains(name)
                || columns.tau.contains(name)
                || match &columns.qd {
                    Velocities::IfPresent(n) | Velocities::Required(n) => n.contains(name),
                    Velocities::Ignore => false,
                }
        };
        let extra: Vec<String> = extra_joint_columns(&table.names, joints).into_iter().filter(|n| !used(n)).collect();
        if !extra.is_empty() {
            return Err(IdimError::ExtraJoints { input: table.file.clone(), columns: extra, joints });
        }
        let mut tau = take(&columns.tau)?;
        for (column, gain) in tau.iter_mut().zip(&columns.gains) {
            column.iter_mut().for_each(|v| *v *= gain);
        }
        let record = Record {
            source: table.file.clone(),
            time: table.column(&columns.time)?.to_vec(),
            q: take(&columns.q)?,
            qd,
            tau,
        };
        record.check()?;
        Ok(record)
    }

    /// The number of joints.
    pub fn joints(&self) -> usize {
        self.q.len()
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Checks the shapes, that every value is finite (naming the row and the column), that the time increases
    /// strictly (naming the row) and that no position jumps between two samples ([`IdimError::Jump`]). Rows are
    /// counted from 1 after the header. The constructors check; [`Record::uniform`] checks all but the jumps again
    /// (a part of a checked record has none).
    pub fn check(&self) -> Result<(), IdimError> {
        self.check_values()?;
        self.check_jumps()
    }

    /// [`Record::check`] without the jumps.
    fn check_values(&self) -> Result<(), IdimError> {
        let joints = self.joints();
        let signal_counts =
            [("torque signals", self.tau.len()), ("velocity signals", self.qd.as_ref().map_or(joints, Vec::len))];
        for (what, got) in signal_counts {
            if got != joints {
                return Err(IdimError::ColumnCount { input: self.source.clone(), what, got, joints });
            }
        }
        let n = self.len();
        let mut signals: Vec<(String, &[f64])> = vec![("t".into(), &self.time)];
        for (j, x) in self.q.iter().enumerate() {
            signals.push((format!("q{}", j + 1), x));
        }
        if let Some(qd) = &self.qd {
            for (j, x) in qd.iter().enumerate() {
                signals.push((format!("qd{}", j + 1), x));
            }
        }
        for (j, x) in self.tau.iter().enumerate() {
            signals.push((format!("tau{}", j + 1), x));
        }
        for (name, x) in &signals {
            if x.len() != n {
                return Err(IdimError::Length {
                    input: self.source.clone(),
                    signal: name.clone(),
                    got: x.len(),
                    want: n,
                });
            }
            if let Some(k) = x.iter().position(|v| !v.is_finite()) {
                return Err(IdimError::NotFinite {
                    input: self.source.clone(),
                    row: k + 1,
                    signal: name.clone(),
                    value: x[k],
                });
            }
            if let Some(k) = x.iter().position(|v| v.abs() > MAX_MAGNITUDE) {
                return Err(IdimError::Magnitude {
                    input: self.source.clone(),
                    row: k + 1,
                    signal: name.clone(),
                    value: x[k],
                });
            }
        }
        if let Some(k) = self.time.windows(2).position(|w| w[1] <= w[0]) {
            return Err(IdimError::NonMonotonicTime {
                input: self.source.clone(),
                row: k + 2,
                time: self.time[k + 1],
                previous: self.time[k],
            });
        }
        Ok(())
    }

    /// A position that jumps between two samples: a restart, an encoder fault, or runs joined in one file. Each step
    /// `Δq_k` is compared with what the steps on either side predict, `½ (v_{k−1} + v_{k+1}) Δt_k` (`v` the slopes
    /// of the neighbouring steps): the step is a jump when the difference is more than [`JUMP_FACTOR`] times its
    /// median over the record and more than `10⁻³` of the joint's range. Smooth motion, jittered time stamps and
    /// measurement noise stay two orders of magnitude below (the Panda log: at most 142 times the median; the
    /// EMPS runs: 69); the Panda run joined to itself end to end jumps by 3700 to 59000 times. The largest jump is
    /// named, with how many there are.
    fn check_jumps(&self) -> Result<(), IdimError> {
        let n = self.len();
        if n < 4 {
            return Ok(());
        }
        let t = &self.time;
        // Steps of more than 10 median steps are gaps, judged against the cutoff later ([`IdimError::Gap`]): a
        // position may move any amount across one.
        let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let mid = steps.len() / 2;
        let median_step = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
        let gap = |k: usize| t[k + 1] - t[k] > 10.0 * median_step;
        for (j, q) in self.q.iter().enumerate() {
            let (lo, hi) = q.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            if hi <= lo {
                continue;
            }
            let slope = |k: usize| (q[k + 1] - q[k]) / (t[k + 1] - t[k]);
            // Step k as the steps on either side predict it; miss[i] is step i + 1's miss.
            let predicted = |k: usize| 0.5 * (slope(k - 1) + slope(k + 1)) * (t[k + 1] - t[k]);
            let miss: Vec<f64> = (1..n - 2).map(|k| (q[k + 1] - q[k] - predicted(k)).abs()).collect();
            let mut sorted = miss.clone();
            let mid = sorted.len() / 2;
            let median = *sorted.select_nth_unstable_by(mid, f64::total_cmp).1;
            let floor = (JUMP_FACTOR * median).max(1e-3 * (hi - lo));
            let jumps: Vec<usize> =
                (0..miss.len()).filter(|&i| miss[i] > floor && !(gap(i) || gap(i + 1) || gap(i + 2))).collect();
            // A jump also spoils the predictions of the steps beside it: those count with it.
            let count = jumps.iter().enumerate().filter(|&(i, &k)| i == 0 || k > jumps[i - 1] + 2).count();
            if let Some(&worst) = jumps.iter().max_by(|&&a, &&b| miss[a].total_cmp(&miss[b])) {
                let k = worst + 1;
                return Err(IdimError::Jump {
                    input: self.source.clone(),
                    signal: format!("q{}", j + 1),
                    from: t[k],
                    to: t[k + 1],
                    step: q[k + 1] - q[k],
                    predicted: predicted(k),
                    count,
                });
            }
        }
        Ok(())
    }

    /// Samples `range` of the record.
    pub fn slice(&self, range: std::ops::Range<usize>) -> Record {
        let cut = |x: &Vec<Vec<f64>>| x.iter().map(|s| s[range.clone()].to_vec()).collect::<Vec<_>>();
        Record {
            source: format!("{} (samples {}..{})", self.source, range.start + 1, range.end),
            time: self.time[range.clone()].to_vec(),
            q: cut(&self.q),
            qd: self.qd.as_ref().map(cut),
            tau: cut(&self.tau),
        }
    }

    /// Splits the record at `fraction` of its samples: the first part for the estimation, the rest held out.
    pub fn split(&self, fraction: f64) -> Result<(Record, Record), IdimError> {
        if !(fraction > 0.0 && fraction < 1.0) {
            return Err(IdimError::InvalidOption {
                option: "holdout",
                message: format!("the estimation part {fraction} must lie strictly between 0 and 1"),
            });
        }
        let n = self.len();
        let at = ((n as f64) * fraction).round() as usize;
        let at = at.clamp(MIN_SAMPLES, n.saturating_sub(MIN_SAMPLES).max(MIN_SAMPLES));
        if n < 2 * MIN_SAMPLES || n - at < MIN_SAMPLES {
            return Err(IdimError::TooShort {
                input: self.source.clone(),
                samples: n,
                needed: 2 * MIN_SAMPLES,
                reason: "an estimation part and a held-out part (give a longer run, a validation run, or no hold-out)",
            });
        }
        Ok((self.slice(0..at), self.slice(at..self.len())))
    }

    /// The record on a uniform time grid.
    ///
    /// When every step lies within 1 % of the median step, the samples are taken as they are, with the mean step
    /// (`(t_last − t_0)/(n − 1)`). Otherwise (the Panda log: steps of 0.7 … 8.8 ms around 1 ms) every signal is
    /// resampled onto `t_0 + k·h`, `h` the median step, by piecewise-cubic Hermite interpolation: the slopes are
    /// the measured velocities for the positions when given, else the three-point derivative of the nonuniform
    /// samples (exact for parabolas). Interpolation never extrapolates: the grid ends at or before the last sample.
    pub fn uniform(&self) -> Result<Uniform, IdimError> {
        self.check_values()?;
        let n = self.len();
        if n < MIN_SAMPLES {
            return Err(IdimError::TooShort {
                input: self.source.clone(),
                samples: n,
                needed: MIN_SAMPLES,
                reason: "a time grid",
            });
        }
        let mut steps: Vec<f64> = self.time.windows(2).map(|w| w[1] - w[0]).collect();
        let longest_step = steps
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, &s)| LongestStep { from: self.time[k], seconds: s })
            .expect("at least MIN_SAMPLES samples");
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        let uniform = steps.iter().all(|s| (s - median).abs() <= 0.01 * median);
        if uniform {
            return Ok(Uniform {
                source: self.source.clone(),
                start: self.time[0],
                step: (self.time[n - 1] - self.time[0]) / (n - 1) as f64,
                q: self.q.clone(),
                qd: self.qd.clone(),
                tau: self.tau.clone(),
                resampled: false,
                irregular_steps: 0,
                longest_step,
            });
        }
        let irregular_steps = self.time.windows(2).filter(|w| ((w[1] - w[0]) - median).abs() > 0.01 * median).count();
        let span = self.time[n - 1] - self.time[0];
        let count = (span / median * (1.0 + 1e-12)).floor() as usize + 1;
        let grid: Vec<f64> = (0..count).map(|k| self.time[0] + k as f64 * median).collect();
        let resample = |x: &[f64], slopes: Option<&[f64]>| -> Vec<f64> {
            let own;
            let m = match slopes {
                Some(m) => m,
                None => {
                    own = three_point_slopes(&self.time, x);
                    &own
                }
            };
            hermite(&self.time, x, m, &grid)
        };
        let q = match &self.qd {
            Some(qd) => self.q.iter().zip(qd).map(|(x, v)| resample(x, Some(v))).collect(),
            None => self.q.iter().map(|x| resample(x, None)).collect(),
        };
        let qd = self.qd.as_ref().map(|qd| qd.iter().map(|x| resample(x, None)).collect());
        let tau = self.tau.iter().map(|x| resample(x, None)).collect();
        Ok(Uniform {
            source: self.source.clone(),
            start: self.time[0],
            step: median,
            q,
            qd,
            tau,
            resampled: true,
            irregular_steps,
            longest_step,
        })
    }
}

/// The fewest samples a record (or each part of a split one) may have: the time grid needs three.
pub const MIN_SAMPLES: usize = 3;

/// The largest magnitude a measured value may have: beyond it the sums of squares of the least squares overflow
/// (`1e100² · 10⁷` rows is still finite); no physical signal in SI units comes near it.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// How many times the median miss of the neighbours' prediction a position step must miss it by to be a jump
/// ([`Record::check`]).
pub const JUMP_FACTOR: f64 = 1000.0;

/// The columns of a header that look like the signals of a joint beyond the robot's `joints`: `qK`, `qdK`, `tauK`
/// with `K > joints` (the 7-joint Panda's `q7`, `tau7` given to a 6-joint robot).
pub fn extra_joint_columns(names: &[String], joints: usize) -> Vec<String> {
    names
        .iter()
        .filter(|name| {
            ["tau", "qd", "q"].iter().any(|prefix| {
                name.strip_prefix(prefix).is_some_and(|rest| {
                    !rest.is_empty()
                        && rest.bytes().all(|b| b.is_ascii_digit())
                        && rest.parse::<usize>().map_or(true, |k| k > joints)
                })
            })
        })
        .cloned()
        .collect()
}

/// A record on a uniform time grid `start + k·step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Uniform {
    /// Where the data came from.
    pub source: String,
    /// Time of the first sample (s).
    pub start: f64,
    /// Sampling period (s).
    pub step: f64,
    /// Positions, per joint.
    pub q: Vec<Vec<f64>>,
    /// Measured velocities, per joint, if any.
    pub qd: Option<Vec<Vec<f64>>>,
    /// Torques, per joint.
    pub tau: Vec<Vec<f64>>,
    /// True when the samples were interpolated onto the grid.
    pub resampled: bool,
    /// How many steps of the original time stamps were more than 1 % off the median step.
    pub irregular_steps: usize,
    /// The longest step of the original time stamps: a gap, when it is long against the motion, that the grid
    /// would fill by interpolation ([`crate::idim::Preprocess::run_with`] refuses it).
    pub longest_step: LongestStep,
}

/// The longest step between two time stamps of a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongestStep {
    /// The time stamp it starts from (s): a place in the file whatever part of it the record is.
    pub from: f64,
    /// Its length (s).
    pub seconds: f64,
}

impl Uniform {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.q.first().map_or(0, Vec::len)
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The sampling rate (Hz).
    pub fn rate(&self) -> f64 {
        1.0 / self.step
    }
}

/// The derivative at each nonuniform sample: the weighted mean of the neighbouring secant slopes (second-order
/// accurate), one-sided at the ends.
fn three_point_slopes(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len();
    let secant = |i: usize| (x[i + 1] - x[i]) / (t[i + 1] - t[i]);
    (0..n)
        .map(|i| {
            if i == 0 {
                secant(0)
            } else if i == n - 1 {
                secant(n - 2)
            } else {
                let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
                (h1 * secant(i - 1) + h0 * secant(i)) / (h0 + h1)
            }
        })
        .collect()
}

/// Piecewise-cubic Hermite interpolation of `(t, x)` with slopes `m` at the increasing times `grid` (all within
/// `[t_0, t_last]`).
fn hermite(t: &[f64], x: &[f64], m: &[f64], grid: &[f64]) -> Vec<f64> {
    let mut i = 0;
    grid.iter()
        .map(|&g| {
            while i + 2 < t.len() && t[i + 1] < g {
                i += 1;
            }
            let h = t[i + 1] - t[i];
            let s = ((g - t[i]) / h).clamp(0.0, 1.0);
            let (s2, s3) = (s * s, s * s * s);
            let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
            let h10 = s3 - 2.0 * s2 + s;
            let h01 = -2.0 * s3 + 3.0 * s2;
            let h11 = s3 - s2;
            h00 * x[i] + h10 * h * m[i] + h01 * x[i + 1] + h11 * h * m[i + 1]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_a_cubic_with_exact_slopes_and_a_parabola_with_three_point_slopes() {
        let t = [0.0, 0.1, 0.35, 0.4, 0.9, 1.0];
        let cubic = |s: f64| 1.0 - 2.0 * s + 0.5 * s * s + 3.0 * s * s * s;
        let slope = |s: f64| -2.0 + s + 9.0 * s * s;
        let x: Vec<f64> = t.iter().map(|&s| cubic(s)).collect();
        let m: Vec<f64> = t.iter().map(|&s| slope(s)).collect();
        let grid: Vec<f64> = (0..=20).map(|k| k as f64 * 0.05).collect();
        for (g, y) in grid.iter().zip(hermite(&t, &x, &m, &grid)) {
            assert!((y - cubic(*g)).abs() < 1e-12, "cubic at {g}: got {y}, want {}", cubic(*g));
        }
        let parabola = |s: f64| 0.3 + s - 4.0 * s * s;
        let x: Vec<f64> = t.iter().map(|&s| parabola(s)).collect();
        let m = three_point_slopes(&t, &x);
        for (i, &s) in t.iter().enumerate().take(t.len() - 1).skip(1) {
            assert!((m[i] - (1.0 - 8.0 * s)).abs() < 1e-12, "slope at {s}: got {}, want {}", m[i], 1.0 - 8.0 * s);
        }
    }

    #[test]
    fn irregular_time_is_resampled_and_bad_time_is_named() {
        let t: Vec<f64> = vec![0.0, 0.001, 0.0017, 0.003, 0.004, 0.0088, 0.0098, 0.0108];
        let q: Vec<[f64; 1]> = t.iter().map(|&s| [s * s]).collect();
        let tau = vec![[1.0]; t.len()];
        let rec = Record::from_samples("memory", &t, &q, None, &tau).expect("valid");
        let u = rec.uniform().expect("resampled");
        assert!(u.resampled && (u.step - 0.001).abs() < 1e-15, "step {}", u.step);
        assert_eq!(u.len(), 11, "0 … 10 ms");
        let bad_t = [0.0, 0.001, 0.001, 0.002];
        let e = Record::from_samples("memory", &bad_t, &[[0.0]; 4], None, &[[0.0]; 4]).expect_err("not increasing");
        assert!(e.to_string().contains("row 3"), "{e}");
        let e = Record::from_samples("memory", &[0.0, 1.0], &[[0.0], [f64::NAN]], None, &[[0.0]; 2]).expect_err("NaN");
        assert!(e.to_string().contains("row 2") && e.to_string().contains("q1"), "{e}");
    }
}
