//! The default cutoff of the low-pass filter, from the bandwidth of the measured motion: the frequency below which
//! a stated fraction of the power of each joint's velocity lies, above the measurement noise, times a multiple.
//!
//! The filter must pass the motion undistorted (Gautier's rule of thumb: a cutoff at least 5 to 10 times the
//! motion's bandwidth) but no more: the noise of the positions, twice differentiated, grows with the fifth power
//! of the cutoff in the acceleration, and noise in the regressor biases the inertias towards zero. A fixed fraction
//! of the sampling rate serves one run and fails another: `fs/20` suits the EMPS axis (motion bandwidth 7 Hz at
//! 1 kHz) and is ten times too high for the Panda's exciting trajectory (0.46 Hz at 1 kHz).

use super::IdimError;
use super::filter::central_difference;
use super::record::Uniform;
use super::spectrum::Periodogram;

/// The rule that turns the motion's spectrum into the default cutoff ([`choose_cutoff`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CutoffRule {
    /// The fraction of each joint's velocity power (above the noise) below the joint's bandwidth. Default 0.999.
    pub power_fraction: f64,
    /// The cutoff over the motion's bandwidth (the largest over the joints). Default 7, within Gautier's 5 to 10.
    pub multiple: f64,
    /// A frequency bin counts as motion only where the mean power of the [`DECISION_BINS`] bins around it exceeds
    /// this many times the noise floor. Default 100: real noise is not quite white (the irregular Panda log,
    /// resampled and differentiated, has 10 to 15 times the floor of its upper band at 20 to 200 Hz), and a motion
    /// worth a cutoff stands far higher (10⁴ to 10¹² times on the EMPS and Panda runs).
    pub noise_threshold: f64,
}

impl Default for CutoffRule {
    fn default() -> CutoffRule {
        CutoffRule { power_fraction: 0.999, multiple: 7.0, noise_threshold: 100.0 }
    }
}

/// The signal whose spectrum gave the bandwidth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VelocitySignal {
    /// The measured velocities (noise assumed white in the velocity).
    Measured,
    /// The central differences of the positions (noise assumed white in the position, so `∝ sin²(2πf/fs)` in the
    /// difference).
    Differences,
}

/// Why the cutoff has its value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CutoffReason {
    /// Given by the user.
    Given,
    /// The rule's multiple of the motion's bandwidth, within the range.
    Bandwidth,
    /// Raised to the lower end of the range (the filter's edges would otherwise take more than half the samples).
    RaisedToFloor,
    /// Lowered to the upper end of the range, a quarter of the sampling rate.
    LoweredToCeiling,
    /// No joint moves above the noise: the cutoff is `fs/20` (within the range).
    NoMotion,
}

/// The cutoff of the low-pass filter and how it was found, for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct CutoffChoice {
    /// The cutoff (Hz).
    pub cutoff: f64,
    /// Why it has this value.
    pub reason: CutoffReason,
    /// The rule applied (also for a given cutoff, where it was not used).
    pub rule: CutoffRule,
    /// The signal analysed; `None` for a given cutoff.
    pub signal: Option<VelocitySignal>,
    /// Each joint's bandwidth (Hz): `None` where the joint does not move above the noise (or for a given cutoff).
    pub joint_bandwidths: Vec<Option<f64>>,
    /// The motion's bandwidth (Hz), the largest of the joints', and the (0-based) joint that has it.
    pub bandwidth: Option<(f64, usize)>,
    /// The range the rule's cutoff is clamped to (Hz): above `20 fs/n` (`n` the samples of the shortest record
    /// preprocessed, so that the default edges, `5 fs/cutoff` at each end, leave at least half of it) and below
    /// `fs/4` (half the Nyquist frequency).
    pub range: (f64, f64),
    /// The samples of the shortest record preprocessed, which sets the lower end of the range.
    pub shortest: usize,
}

impl CutoffChoice {
    /// A cutoff given by the user.
    pub fn given(cutoff: f64, rule: CutoffRule) -> CutoffChoice {
        CutoffChoice {
            cutoff,
            reason: CutoffReason::Given,
            rule,
            signal: None,
            joint_bandwidths: Vec::new(),
            bandwidth: None,
            range: (0.0, f64::INFINITY),
            shortest: 0,
        }
    }

    /// One sentence saying which cutoff was chosen and why, with `joints` naming the joints (`joint j` from 1 where
    /// a name is missing).
    pub fn explanation(&self, joints: &[&str]) -> String {
        let c = short(self.cutoff);
        let bandwidth = |b: f64, j: usize| {
            let signal = match self.signal {
                Some(VelocitySignal::Measured) => "the measured velocity",
                _ => "the velocity by central differences",
            };
            let joint = joints.get(j).map_or_else(|| format!("joint {}", j + 1), |s| s.to_string());
            format!(
                "the motion's bandwidth {} Hz (below which {} % of the power of {signal} lies, largest for {joint})",
                short(b),
                100.0 * self.rule.power_fraction
            )
        };
        let m = short(self.rule.multiple);
        match (self.reason, self.bandwidth) {
            (CutoffReason::Given, _) => format!("cutoff {c} Hz as given"),
            (CutoffReason::Bandwidth, Some((b, j))) => format!("cutoff {c} Hz = {m} × {}", bandwidth(b, j)),
            (CutoffReason::RaisedToFloor, Some((b, j))) => format!(
                "cutoff {c} Hz = 20 fs/n for the shortest record filtered ({} samples), so that the filter's edges \
                 leave at least half of it; {m} × {} would be {} Hz",
                self.shortest,
                bandwidth(b, j),
                short(self.rule.multiple * b)
            ),
            (CutoffReason::LoweredToCeiling, Some((b, j))) => format!(
                "cutoff {c} Hz = fs/4 (half the Nyquist frequency); {m} × {} would be {} Hz",
                bandwidth(b, j),
                short(self.rule.multiple * b)
            ),
            _ => format!(
                "cutoff {c} Hz: no joint moves above the measurement noise, so fs/20 (within {} … {} Hz)",
                short(self.range.0),
                short(self.range.1)
            ),
        }
    }
}

/// A number with four significant digits, for messages.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

/// The shape of the measurement noise in a velocity signal's spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseShape {
    /// White: the same power at every frequency (a measured velocity).
    White,
    /// White noise on the positions through the central difference `(x_{k+1} − x_{k−1})/(2h)`: power
    /// `∝ sin²(2πf/fs)`, largest at `fs/4`.
    CentralDifference,
}

impl NoiseShape {
    /// The relative noise power at `frequency` for the sampling `rate`.
    fn at(self, frequency: f64, rate: f64) -> f64 {
        match self {
            NoiseShape::White => 1.0,
            NoiseShape::CentralDifference => (2.0 * std::f64::consts::PI * frequency / rate).sin().powi(2),
        }
    }
}

/// Periodogram bins averaged for the decision whether a bin is motion: the mean of 8 exponentially distributed
/// noise bins exceeds 7 times its expectation with probability below `10⁻¹²`, so that noise a few times above the
/// estimated floor is not taken for motion.
pub const DECISION_BINS: usize = 8;

/// The bandwidth (Hz) of one velocity signal sampled at `rate`: the frequency below which `rule.power_fraction`
/// of its power lies, counting only bins below `rate/4` around which the mean power ([`DECISION_BINS`] bins)
/// exceeds `rule.noise_threshold` times the noise floor there, each bin less the floor ([`Periodogram::of`]:
/// detrended, Hann window).
///
/// The noise floor has the given `noise` shape, scaled to the bins in `[rate/4, rate/2]` where the shape is at
/// least half its peak (the motion is taken to have no power there): their median ratio of power to shape over
/// `ln 2`, the mean of exponentially distributed periodogram bins of Gaussian noise. The Hann window spreads a
/// line over about `±2/T` (`T` the duration): on short records the bandwidth is overestimated by about `1.7/T`,
/// towards a higher cutoff. `None` when no bin passes: the joint does not move above the noise.
pub fn signal_bandwidth(x: &[f64], rate: f64, noise: NoiseShape, rule: &CutoffRule) -> Option<f64> {
    let p = Periodogram::of(x, rate);
    let bins = p.power.len();
    if bins < 8 {
        return None;
    }
    let quarter = (bins - 1) / 2;
    let mut ratios: Vec<f64> = (quarter..bins)
        .filter_map(|k| {
            let shape = noise.at(p.frequency(k), rate);
            (shape >= 0.5).then(|| p.power[k] / shape)
        })
        .collect();
    if ratios.is_empty() {
        return None;
    }
    let middle = ratios.len() / 2;
    let (_, median, _) = ratios.select_nth_unstable_by(middle, f64::total_cmp);
    let level = *median / std::f64::consts::LN_2;
    // Running sums for the mean power of the decision window [k − 3, k + 4] (clipped at the ends).
    let mut sums = Vec::with_capacity(bins + 1);
    sums.push(0.0);
    for v in &p.power {
        sums.push(sums[sums.len() - 1] + v);
    }
    let before = (DECISION_BINS - 1) / 2;
    let motion: Vec<f64> = (1..quarter)
        .map(|k| {
            let floor = level * noise.at(p.frequency(k), rate);
            let (lo, hi) = (k.saturating_sub(before), (k + DECISION_BINS - before).min(bins));
            let mean = (sums[hi] - sums[lo]) / (hi - lo) as f64;
            if mean > rule.noise_threshold * floor { (p.power[k] - floor).max(0.0) } else { 0.0 }
        })
        .collect();
    let total: f64 = motion.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let mut sum = 0.0;
    for (i, m) in motion.iter().enumerate() {
        sum += m;
        if sum >= rule.power_fraction * total {
            return Some(p.frequency(i + 1));
        }
    }
    Some(p.frequency(quarter - 1))
}

/// The default cutoff for `record` ([`CutoffRule`]): per joint the bandwidth of the measured velocity (when
/// `use_measured_velocity` and the record has velocities, [`NoiseShape::White`]) or of the central differences of
/// the positions ([`NoiseShape::CentralDifference`]) by [`signal_bandwidth`]; the largest over the joints times `rule.multiple`, clamped to
/// `[20 fs/shortest, fs/4]` (`shortest`: the samples of the shortest record the cutoff will preprocess, at least
/// this one's). Without a joint moving above the noise, `fs/20` within the same range.
pub fn choose_cutoff(
    record: &Uniform,
    use_measured_velocity: bool,
    rule: &CutoffRule,
    shortest: usize,
) -> Result<CutoffChoice, IdimError> {
    if !(rule.power_fraction > 0.0 && rule.power_fraction < 1.0) {
        return Err(IdimError::InvalidOption {
            option: "cutoff power fraction",
            message: format!("{} must lie strictly between 0 and 1", rule.power_fraction),
        });
    }
    if !(rule.multiple.is_finite() && rule.multiple > 0.0) {
        return Err(IdimError::InvalidOption {
            option: "cutoff multiple",
            message: format!("{} must be a positive number", rule.multiple),
        });
    }
    if !(rule.noise_threshold.is_finite() && rule.noise_threshold >= 1.0) {
        return Err(IdimError::InvalidOption {
            option: "cutoff noise threshold",
            message: format!("{} must be at least 1", rule.noise_threshold),
        });
    }
    let rate = record.rate();
    let n = record.len().min(shortest.max(1));
    let ceiling = 0.25 * rate;
    let floor = (20.0 * rate / n as f64).min(ceiling);
    let (signal, joint_bandwidths): (VelocitySignal, Vec<Option<f64>>) = match (&record.qd, use_measured_velocity) {
        (Some(v), true) => {
            (VelocitySignal::Measured, v.iter().map(|x| signal_bandwidth(x, rate, NoiseShape::White, rule)).collect())
        }
        _ => (
            VelocitySignal::Differences,
            record
                .q
                .iter()
                .map(|x| {
                    let v = central_difference(x, record.step);
                    // The one-sided differences at the two ends are not central: leave them out.
                    let inner = if v.len() > 2 { &v[1..v.len() - 1] } else { &v[..] };
                    signal_bandwidth(inner, rate, NoiseShape::CentralDifference, rule)
                })
                .collect(),
        ),
    };
    let bandwidth = joint_bandwidths.iter().enumerate().filter_map(|(j, b)| b.map(|b| (b, j))).fold(
        None,
        |best: Option<(f64, usize)>, (b, j)| match best {
            Some((c, _)) if c >= b => best,
            _ => Some((b, j)),
        },
    );
    let (cutoff, reason) = match bandwidth {
        None => ((rate / 20.0).clamp(floor, ceiling), CutoffReason::NoMotion),
        Some((b, _)) => {
            let want = rule.multiple * b;
            if want < floor {
                (floor, CutoffReason::RaisedToFloor)
            } else if want > ceiling {
                (ceiling, CutoffReason::LoweredToCeiling)
            } else {
                (want, CutoffReason::Bandwidth)
            }
        }
    };
    Ok(CutoffChoice {
        cutoff,
        reason,
        rule: *rule,
        signal: Some(signal),
        joint_bandwidths,
        bandwidth,
        range: (floor, ceiling),
        shortest: n,
    })
}
