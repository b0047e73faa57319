//! From a uniform record to the samples the regressor is evaluated at: zero-phase low-pass filtering of positions,
//! velocities and torques alike, differentiation, dropping the edges, decimation.

use super::IdimError;
use super::cutoff::{CutoffChoice, CutoffRule, choose_cutoff};
use super::filter::{Butterworth, central_difference, second_difference};
use super::record::Uniform;

/// The preprocessing options; `None` fields take the documented defaults, which follow the sampling rate `fs`.
#[derive(Debug, Clone, PartialEq)]
pub struct Preprocess {
    /// Cutoff of the Butterworth low-pass (Hz). Default: from the motion's bandwidth by [`Preprocess::rule`]
    /// ([`choose_cutoff`]): 7 times the frequency below which 99.9 % of the velocity's power lies, the widest
    /// joint's, within `[20 fs/n, fs/4]`.
    pub cutoff: Option<f64>,
    /// How the default cutoff follows the motion (unused when [`Preprocess::cutoff`] is given).
    pub rule: CutoffRule,
    /// Order of the Butterworth low-pass (applied twice, forward and backward). Default 4.
    pub order: usize,
    /// Keep every `decimation`-th sample. Default `⌊0.5·fs/cutoff⌋` (at least 1), which puts the Nyquist frequency
    /// of the decimated samples at the cutoff: the filtered measurement noise is then close to white from sample to
    /// sample, as the standard deviations of least squares assume (with more samples per cutoff period they are
    /// correlated, and the standard deviations come out too small). A value that puts the cutoff above the
    /// decimated Nyquist frequency is an error.
    pub decimation: Option<usize>,
    /// Samples dropped at each end after filtering (the filter's edge transients). Default `⌈5·fs/cutoff⌉`.
    pub edge: Option<usize>,
    /// Use the measured velocities when the record has them (filtered, and differentiated once for the
    /// accelerations); otherwise differentiate the filtered positions twice.
    pub use_measured_velocity: bool,
}

impl Default for Preprocess {
    fn default() -> Preprocess {
        Preprocess {
            cutoff: None,
            rule: CutoffRule::default(),
            order: 4,
            decimation: None,
            edge: None,
            use_measured_velocity: true,
        }
    }
}

/// The preprocessing actually done (defaults resolved), for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Preprocessing {
    /// Sampling rate of the uniform record (Hz).
    pub rate: f64,
    /// Whether the record was resampled onto a uniform grid.
    pub resampled: bool,
    /// Butterworth cutoff (Hz).
    pub cutoff: f64,
    /// How the cutoff was chosen.
    pub cutoff_choice: CutoffChoice,
    /// Butterworth order.
    pub order: usize,
    /// Decimation factor.
    pub decimation: usize,
    /// Samples dropped at each end.
    pub edge: usize,
    /// Whether measured velocities were used.
    pub measured_velocity: bool,
    /// Samples of the uniform record.
    pub raw_samples: usize,
    /// Samples kept.
    pub samples: usize,
    /// The runs preprocessed (each on its own, with this cutoff); `raw_samples` and `samples` are their sums, the
    /// rate, the decimation and the edges the first run's.
    pub runs: usize,
}

/// The kept samples of positions, velocities, accelerations (filtered) and torques (filtered in parallel).
#[derive(Debug, Clone, PartialEq)]
pub struct Samples<const N: usize> {
    /// Time of each sample (s).
    pub time: Vec<f64>,
    /// Positions.
    pub q: Vec<[f64; N]>,
    /// Velocities.
    pub qd: Vec<[f64; N]>,
    /// Accelerations.
    pub qdd: Vec<[f64; N]>,
    /// Torques.
    pub tau: Vec<[f64; N]>,
}

impl<const N: usize> Samples<N> {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// `other`'s samples after these: two runs' together.
    pub fn append(&mut self, mut other: Samples<N>) {
        self.time.append(&mut other.time);
        self.q.append(&mut other.q);
        self.qd.append(&mut other.qd);
        self.qdd.append(&mut other.qdd);
        self.tau.append(&mut other.tau);
    }
}

impl Preprocess {
    /// The cutoff for `record`: the given one, or the rule's ([`choose_cutoff`]) from the record's motion, with
    /// `shortest` the samples of the shortest record the cutoff will preprocess (the estimation part, a held-out part
    /// or a validation record; at least this one's).
    pub fn choose_cutoff(&self, record: &Uniform, shortest: usize) -> Result<CutoffChoice, IdimError> {
        match self.cutoff {
            Some(c) => Ok(CutoffChoice::given(c, self.rule)),
            None => choose_cutoff(record, self.use_measured_velocity, &self.rule, shortest),
        }
    }

    /// These options with the cutoff fixed to `choice`'s, so that other records are preprocessed alike.
    pub fn with_cutoff(&self, choice: &CutoffChoice) -> Preprocess {
        Preprocess { cutoff: Some(choice.cutoff), ..self.clone() }
    }

    /// The decimation and edge for sampling rate `rate` and `cutoff`, checked with the cutoff.
    pub fn resolve(&self, rate: f64, cutoff: f64) -> Result<(usize, usize), IdimError> {
        if !(cutoff.is_finite() && cutoff > 0.0 && cutoff < 0.5 * rate) {
            return Err(IdimError::InvalidOption {
                option: "cutoff",
                message: format!("{cutoff} Hz must be positive and below half the sampling rate ({rate} Hz)"),
            });
        }
        let decimation = self.decimation.unwrap_or(((0.5 * rate / cutoff).floor() as usize).max(1));
        if decimation == 0 {
            return Err(IdimError::InvalidOption { option: "decimation", message: "0 keeps no sample".into() });
        }
        let nyquist = 0.5 * rate / decimation as f64;
        if cutoff > nyquist {
            return Err(IdimError::InvalidOption {
                option: "decimation",
                message: format!(
                    "keeping every {decimation}th sample of {rate} Hz puts the Nyquist frequency at {nyquist} Hz, \
                     below \
                     the filter's cutoff {cutoff} Hz: the decimated data would alias (decimate by at most {})",
                    ((0.5 * rate / cutoff).floor() as usize).max(1)
                ),
            });
        }
        let edge = self.edge.unwrap_or((5.0 * rate / cutoff).ceil() as usize);
        Ok((decimation, edge))
    }

    /// Filters and differentiates a uniform record of `N` joints, and chooses the samples kept (edges dropped,
    /// decimated). Velocities and accelerations are central differences of the filtered positions (or the filtered
    /// measured velocities and their central difference). Without a given cutoff, the rule's for this record
    /// ([`Preprocess::choose_cutoff`]).
    pub fn run<const N: usize>(&self, record: &Uniform) -> Result<Prepared<N>, IdimError> {
        let choice = self.choose_cutoff(record, record.len())?;
        self.run_with(record, choice)
    }

    /// [`Preprocess::run`] with the cutoff of `choice` (from [`Preprocess::choose_cutoff`], possibly on another
    /// record), reported with it.
    pub fn run_with<const N: usize>(&self, record: &Uniform, choice: CutoffChoice) -> Result<Prepared<N>, IdimError> {
        if record.q.len() != N {
            return Err(IdimError::ColumnCount {
                input: record.source.clone(),
                what: "position signals",
                got: record.q.len(),
                joints: N,
            });
        }
        let rate = record.rate();
        let cutoff = choice.cutoff;
        // A gap in the time stamps longer than half a period at the cutoff would be filled by the grid's
        // interpolation with motion and torques that were never measured, yet pass the filter.
        let gap = record.longest_step;
        if gap.seconds > 0.5 / cutoff {
            return Err(IdimError::Gap {
                input: record.source.clone(),
                from: gap.from,
                seconds: gap.seconds,
                step: record.step,
                limit: 0.5 / cutoff,
                cutoff,
            });
        }
        let (decimation, edge) = self.resolve(rate, cutoff)?;
        let filter = Butterworth::low_pass(self.order, cutoff, rate)?;
        let n = record.len();
        let needed = 2 * edge + 3;
        if n < needed {
            return Err(IdimError::TooShort {
                input: record.source.clone(),
                samples: n,
                needed,
                reason: "the filter's edges (samples dropped at each end) and differentiation",
            });
        }
        let h = record.step;
        let q: Vec<Vec<f64>> = record.q.iter().map(|x| filter.filtfilt(x)).collect();
        let measured = self.use_measured_velocity && record.qd.is_some();
        let (qd, qdd): (Vec<Vec<f64>>, Vec<Vec<f64>>) = match (&record.qd, measured) {
            (Some(v), true) => v
                .iter()
                .map(|x| {
                    let v = filter.filtfilt(x);
                    let a = central_difference(&v, h);
                    (v, a)
                })
                .unzip(),
            _ => q.iter().map(|x| (central_difference(x, h), second_difference(x, h))).unzip(),
        };
        let by_sample =
            |x: &[Vec<f64>]| -> Vec<[f64; N]> { (0..n).map(|k| std::array::from_fn(|j| x[j][k])).collect() };
        let keep: Vec<usize> = (edge..n - edge).step_by(decimation).collect();
        let report = Preprocessing {
            rate,
            resampled: record.resampled,
            cutoff,
            cutoff_choice: choice,
            order: self.order,
            decimation,
            edge,
            measured_velocity: measured,
            raw_samples: n,
            samples: keep.len(),
            runs: 1,
        };
        // Sample-major, each signal's joint-major copy dropped as soon as it is converted (a long record).
        let convert = |x: Vec<Vec<f64>>| by_sample(&x);
        let (q, qd, qdd) = (convert(q), convert(qd), convert(qdd));
        Ok(Prepared {
            source: record.source.clone(),
            start: record.start,
            step: h,
            q,
            qd,
            qdd,
            tau: by_sample(&record.tau),
            keep,
            filter,
            report,
        })
    }
}

/// A record filtered and differentiated at its full rate, with the samples to keep: the input of the stacked
/// regressor.
///
/// The regressor is a nonlinear function of the motion, so the torques and the regressor columns are both passed
/// through the same zero-phase filter as the positions before decimation ([`Prepared::parallel_filter`],
/// Gautier's parallel filtering): `W_f θ = (W θ)_f = τ_f` then holds sample by sample, even where the torque jumps
/// (Coulomb friction at a velocity reversal) and the filtered torque could not follow `sign(q̇)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared<const N: usize> {
    /// Where the data came from.
    pub source: String,
    /// Time of sample 0 (s).
    pub start: f64,
    /// Sampling period (s).
    pub step: f64,
    /// Filtered positions at every sample.
    pub q: Vec<[f64; N]>,
    /// Velocities at every sample.
    pub qd: Vec<[f64; N]>,
    /// Accelerations at every sample.
    pub qdd: Vec<[f64; N]>,
    /// Measured torques at every sample (not filtered).
    pub tau: Vec<[f64; N]>,
    /// The samples kept (edges dropped, decimated).
    pub keep: Vec<usize>,
    /// The zero-phase filter.
    pub filter: Butterworth,
    /// What was done.
    pub report: Preprocessing,
}

impl<const N: usize> Prepared<N> {
    /// The number of samples at the full rate.
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// The same preprocessing with every sample between the edges kept (no decimation): for a torque-error figure
    /// that does not depend on which samples the decimation happens to keep.
    pub fn every_sample(mut self) -> Prepared<N> {
        let n = self.len();
        let edge = self.report.edge;
        self.keep = (edge..n.saturating_sub(edge)).collect();
        self.report.decimation = 1;
        self.report.samples = self.keep.len();
        self
    }

    /// The signals `produce(k, out)` writes (`width` values for sample `k`), zero-phase filtered at the full rate
    /// and taken at the kept samples: row-major, one row of `width` per kept sample.
    ///
    /// Long records are filtered in overlapping windows (the signals of a window are produced, filtered and
    /// dropped), so memory stays proportional to the window, not the record. A window extends its kept samples by
    /// the filter's settling length on both sides (the impulse response decays below `10⁻¹⁰` of its peak), so the
    /// windows' own edges do not reach the kept samples. Signals that are zero throughout a window are not filtered.
    pub fn parallel_filter(&self, width: usize, mut produce: impl FnMut(usize, &mut [f64])) -> Vec<f64> {
        let n = self.len();
        let margin = self.filter.settling();
        let chunk = (4 * margin).max(2048);
        let mut out = vec![0.0; self.keep.len() * width];
        let mut first = 0;
        while first < self.keep.len() {
            let a = self.keep[first];
            let mut last = first;
            while last + 1 < self.keep.len() && self.keep[last + 1] < a + chunk {
                last += 1;
            }
            let lo = a.saturating_sub(margin);
            let hi = (self.keep[last] + 1 + margin).min(n);
            let window = hi - lo;
            let mut rows = vec![0.0; width * window];
            for (s, block) in (lo..hi).zip(rows.chunks_exact_mut(width.max(1))) {
                produce(s, block);
            }
            // Columns that are zero throughout the window (a joint's row of a parameter that cannot act on it) stay
            // zero: filter only the others.
            let active: Vec<usize> =
                (0..width).filter(|&c| rows.iter().skip(c).step_by(width.max(1)).any(|v| *v != 0.0)).collect();
            let compact: Vec<f64> =
                rows.chunks_exact(width.max(1)).flat_map(|r| active.iter().map(move |&c| r[c])).collect();
            let filtered = self.filter.filtfilt_rows(&compact, active.len());
            let na = active.len();
            for kk in first..=last {
                let r = self.keep[kk] - lo;
                for (a, &c) in active.iter().enumerate() {
                    out[kk * width + c] = filtered[r * na + a];
                }
            }
            first = last + 1;
        }
        out
    }

    /// The kept samples: filtered motion, and the measured torques through the parallel filter.
    pub fn samples(&self) -> Samples<N> {
        let tau = self.parallel_filter(N, |k, out| out.copy_from_slice(&self.tau[k]));
        Samples {
            time: self.keep.iter().map(|&k| self.start + k as f64 * self.step).collect(),
            q: self.keep.iter().map(|&k| self.q[k]).collect(),
            qd: self.keep.iter().map(|&k| self.qd[k]).collect(),
            qdd: self.keep.iter().map(|&k| self.qdd[k]).collect(),
            tau: tau.chunks_exact(N.max(1)).map(|c| std::array::from_fn(|j| c[j])).collect(),
        }
    }
}
