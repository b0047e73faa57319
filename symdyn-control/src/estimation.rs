//! Velocity from encoder positions: what a controller that sees only the encoder count at each sampling instant
//! estimates for itself, in two forms for its two uses.
//!
//! - **Causal, for the tracking law** ([`EncoderEstimator::velocity`]): the slope at the newest sample of the
//!   least-squares polynomial through the last `m` positions (degree `d < m`). Degree 1 over 2 samples is the plain
//!   difference `(q_k − q_{k−1})/T_s` (half a period late); degree 2 over 3 samples,
//!   `(3 q_k − 4 q_{k−1} + q_{k−2})/(2 T_s)`, is exact on any quadratic motion, at the price of more quantization
//!   noise. More samples average the noise and add lag for motions above degree `d`.
//! - **Zero-phase, delayed, for the prediction error** ([`EncoderEstimator::delayed`]): position and velocity at
//!   `h` samples in the past from the centred least-squares polynomial over the `2h + 1` samples around it
//!   (Savitzky–Golay). Its error on a smooth motion is of order `(h T_s)^{d+1}` times the `(d+1)`-th derivative,
//!   with no lag at all; quantization noise falls as `h^{-3/2}` (velocity). The price is the delay: whatever uses
//!   it must be delayed to match — the composite adaptation forms its rows at `t − h T_s` with the torque held
//!   then ([`crate::slotine_li::composite`]), so that filter lag never looks like inertia.
//!
//! The weights are computed once (a small normal-equation solve), and an estimate is one dot product per joint.
//!
//! ```
//! use symdyn_control::estimation::{EncoderEstimation, EncoderEstimator};
//!
//! let ts = 1e-3;
//! let settings = EncoderEstimation { tracking_samples: 3, tracking_degree: 2, smoothing_half_width: 5, smoothing_degree: 3 };
//! let mut estimator = EncoderEstimator::<1>::new(settings, ts).unwrap();
//! // q(t) = t³: the causal quadratic fit is late on a cubic, the centred cubic fit is exact.
//! for k in 0..20 {
//!     let t = k as f64 * ts;
//!     estimator.push([t * t * t]);
//! }
//! let (t_now, t_then) = (19.0 * ts, 14.0 * ts);
//! let delayed = estimator.delayed().unwrap();
//! assert!((delayed.qd[0] - 3.0 * t_then * t_then).abs() < 1e-12);
//! assert!((delayed.q[0] - t_then.powi(3)).abs() < 1e-15);
//! assert!((estimator.velocity().unwrap()[0] - 3.0 * t_now * t_now).abs() < 1e-5);
//! ```

use crate::error::ControlError;

/// The settings of [`EncoderEstimator`] (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EncoderEstimation {
    /// `m`: samples of the causal fit (at least 2).
    pub tracking_samples: usize,
    /// `d`: degree of the causal fit (at least 1, below `m`).
    pub tracking_degree: usize,
    /// `h`: half-width of the centred fit, its delay in samples (at least 1).
    pub smoothing_half_width: usize,
    /// Degree of the centred fit (at least 1, below `2h + 1`).
    pub smoothing_degree: usize,
}

impl EncoderEstimation {
    /// The defaults, measured on the convergence test (SCARA at 5 ms, 3-DOF PUMA at 1 ms, with and without position
    /// noise of one encoder count): for the law a straight line through the positions of the last 3 ms (at least
    /// the plain difference of two samples), which averages the quantization and noise of the difference without
    /// the lag of a longer window; for the prediction the centred cubic over ±30 ms (at least ±3 samples) — exact on
    /// the slow reference motion, long enough to average a count of noise, short against the loop's own motion
    /// (±100 ms at 5 ms makes the SCARA's estimates diverge: the fit then smooths the tracking error's dynamics,
    /// which the torque keeps).
    pub fn for_period(sample_period: f64) -> EncoderEstimation {
        let m = 1 + (0.003 / sample_period).round().clamp(1.0, 20.0) as usize;
        let h = (0.03 / sample_period).round().clamp(3.0, 100.0) as usize;
        EncoderEstimation { tracking_samples: m, tracking_degree: 1, smoothing_half_width: h, smoothing_degree: 3 }
    }

    /// The settings that are out of range, as `(setting, value, requirement)`, the first one found.
    fn first_bad_setting(&self) -> Option<(&'static str, usize, &'static str)> {
        let bad = [
            ("tracking_samples", self.tracking_samples, self.tracking_samples >= 2, "at least 2"),
            (
                "tracking_degree",
                self.tracking_degree,
                self.tracking_degree >= 1 && self.tracking_degree < self.tracking_samples,
                "at least 1, below tracking_samples, at most MAX_DEGREE",
            ),
            ("smoothing_half_width", self.smoothing_half_width, self.smoothing_half_width >= 1, "at least 1"),
            (
                "smoothing_degree",
                self.smoothing_degree,
                self.smoothing_degree >= 1 && self.smoothing_degree < 2 * self.smoothing_half_width + 1,
                "at least 1, below 2 × smoothing_half_width + 1, at most MAX_DEGREE",
            ),
        ];
        let too_large = |setting: &str, v: usize| {
            if setting.ends_with("degree") { v > MAX_DEGREE } else { v > MAX_WINDOW }
        };
        bad.into_iter().find(|(s, v, ok, _)| !ok || too_large(s, *v)).map(|(s, v, _, r)| (s, v, r))
    }
}

/// The longest window (samples) the estimator takes; no controller needs more.
pub const MAX_WINDOW: usize = 401;

/// The highest degree of a fit: beyond it the normal equations lose their accuracy (and a velocity estimate gains
/// nothing from it).
pub const MAX_DEGREE: usize = 6;

/// Position and velocity at an instant in the past.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delayed<const N: usize> {
    /// How many samples back.
    pub delay: usize,
    /// Smoothed positions.
    pub q: [f64; N],
    /// Velocities.
    pub qd: [f64; N],
}

/// The sliding windows of encoder positions and the fits' weights (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct EncoderEstimator<const N: usize> {
    settings: EncoderEstimation,
    sample_period: f64,
    /// The last positions, oldest first once full: a ring of `capacity` entries starting at `head`.
    ring: Vec<[f64; N]>,
    head: usize,
    len: usize,
    /// Weights of the causal slope, newest sample first (already divided by `T_s`).
    slope: Vec<f64>,
    /// Weights of the centred value and slope, oldest sample first (slope divided by `T_s`).
    centre_value: Vec<f64>,
    centre_slope: Vec<f64>,
}

impl<const N: usize> EncoderEstimator<N> {
    /// An empty estimator for positions sampled every `sample_period` seconds.
    pub fn new(settings: EncoderEstimation, sample_period: f64) -> Result<Self, ControlError> {
        if let Some((setting, value, requirement)) = settings.first_bad_setting() {
            return Err(ControlError::BadEstimationSetting { setting, value, requirement });
        }
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(ControlError::BadSamplePeriod { value: sample_period });
        }
        let m = settings.tracking_samples;
        let h = settings.smoothing_half_width;
        // Causal: abscissae 0, −1, …, −(m−1) (newest first); the slope at 0 is the fit's coefficient 1.
        let causal: Vec<f64> = (0..m).map(|i| -(i as f64)).collect();
        let slope = fit_weights(&causal, settings.tracking_degree)[1].iter().map(|w| w / sample_period).collect();
        let centred: Vec<f64> = (0..2 * h + 1).map(|i| i as f64 - h as f64).collect();
        let rows = fit_weights(&centred, settings.smoothing_degree);
        let capacity = m.max(2 * h + 1);
        Ok(EncoderEstimator {
            settings,
            sample_period,
            ring: vec![[0.0; N]; capacity],
            head: 0,
            len: 0,
            slope,
            centre_value: rows[0].clone(),
            centre_slope: rows[1].iter().map(|w| w / sample_period).collect(),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &EncoderEstimation {
        &self.settings
    }

    /// Adds the positions of the newest sampling instant.
    pub fn push(&mut self, q: [f64; N]) {
        let capacity = self.ring.len();
        let slot = (self.head + self.len) % capacity;
        self.ring[slot] = q;
        if self.len < capacity {
            self.len += 1;
        } else {
            self.head = (self.head + 1) % capacity;
        }
    }

    /// The `i`-th newest positions (`i = 0`: the last pushed); `i < len`.
    fn back(&self, i: usize) -> &[f64; N] {
        let capacity = self.ring.len();
        &self.ring[(self.head + self.len - 1 - i) % capacity]
    }

    /// The causal velocity at the newest sample; with fewer samples than the fit needs, the plain difference of the
    /// ones there are; `None` before the second sample.
    pub fn velocity(&self) -> Option<[f64; N]> {
        let m = self.slope.len();
        if self.len >= m {
            return Some(std::array::from_fn(|j| (0..m).map(|i| self.slope[i] * self.back(i)[j]).sum()));
        }
        if self.len < 2 {
            return None;
        }
        Some(std::array::from_fn(|j| (self.back(0)[j] - self.back(1)[j]) / self.sample_period))
    }

    /// The causal estimate's lag (s): on a motion of constant acceleration `a` it reads `v(t) − a · lag`
    /// (`(m − 1) T_s / 2` for the straight line through `m` samples, 0 for a fit of degree 2 or more), so that
    /// `velocity + lag · a` with a known acceleration (the reference's) puts it back at the instant.
    pub fn velocity_lag(&self) -> f64 {
        let ts = self.sample_period;
        -0.5 * self.slope.iter().enumerate().map(|(i, w)| w * (i as f64 * ts).powi(2)).sum::<f64>()
    }

    /// Position and velocity `h` samples back from the centred fit, once `2h + 1` samples are in.
    pub fn delayed(&self) -> Option<Delayed<N>> {
        let w = self.centre_value.len();
        if self.len < w {
            return None;
        }
        // Oldest of the window first: back(w − 1) … back(0).
        let sample = |i: usize, j: usize| self.back(w - 1 - i)[j];
        Some(Delayed {
            delay: self.settings.smoothing_half_width,
            q: std::array::from_fn(|j| (0..w).map(|i| self.centre_value[i] * sample(i, j)).sum()),
            qd: std::array::from_fn(|j| (0..w).map(|i| self.centre_slope[i] * sample(i, j)).sum()),
        })
    }

    /// Forgets every sample (a new run).
    pub fn reset(&mut self) {
        self.head = 0;
        self.len = 0;
    }
}

/// The least-squares weights of a polynomial fit of degree `degree` through samples at `x`: row `k` gives the
/// fit's coefficient of `x^k` as `Σ_i row[i] · y_i`. The abscissae are small integers (the windows are centred or
/// start at 0), so the normal equations `AᵀA` stay well conditioned for the degrees used.
fn fit_weights(x: &[f64], degree: usize) -> Vec<Vec<f64>> {
    let p = degree + 1;
    // Scale the abscissae to [−1, 1] for conditioning; coefficient k then scales by 1/s^k.
    let s = x.iter().fold(0.0_f64, |a, v| a.max(v.abs())).max(1.0);
    let a: Vec<Vec<f64>> = x.iter().map(|v| (0..p).map(|k| (v / s).powi(k as i32)).collect()).collect();
    // (AᵀA | Aᵀ), Gauss–Jordan with partial pivoting.
    let n = x.len();
    let mut m: Vec<Vec<f64>> = (0..p)
        .map(|r| {
            let mut row: Vec<f64> = (0..p).map(|c| (0..n).map(|i| a[i][r] * a[i][c]).sum()).collect();
            row.extend((0..n).map(|i| a[i][r]));
            row
        })
        .collect();
    for col in 0..p {
        let pivot = (col..p).max_by(|&i, &k| m[i][col].abs().total_cmp(&m[k][col].abs())).unwrap_or(col);
        m.swap(col, pivot);
        let d = m[col][col];
        for v in m[col].iter_mut() {
            *v /= d;
        }
        for r in 0..p {
            if r != col {
                let f = m[r][col];
                if f != 0.0 {
                    let pivot_row = m[col].clone();
                    for (v, pv) in m[r].iter_mut().zip(&pivot_row) {
                        *v -= f * pv;
                    }
                }
            }
        }
    }
    m.into_iter().enumerate().map(|(k, row)| row[p..].iter().map(|w| w / s.powi(k as i32)).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fits_reproduce_polynomials_of_their_degree() {
        let ts = 2e-3;
        for (m, d, h, dc) in [(2, 1, 1, 1), (3, 2, 4, 3), (6, 2, 10, 4), (5, 4, 7, 2)] {
            let settings = EncoderEstimation {
                tracking_samples: m,
                tracking_degree: d,
                smoothing_half_width: h,
                smoothing_degree: dc,
            };
            let mut e = EncoderEstimator::<2>::new(settings, ts).unwrap();
            let f = |t: f64, deg: usize| (0..=deg).map(|k| (k as f64 + 1.0) * t.powi(k as i32)).sum::<f64>();
            let df =
                |t: f64, deg: usize| (1..=deg).map(|k| (k as f64 + 1.0) * k as f64 * t.powi(k as i32 - 1)).sum::<f64>();
            let n = 3 * (2 * h + 1) + m;
            for k in 0..n {
                let t = 0.1 + k as f64 * ts;
                e.push([f(t, d), f(t, dc)]);
            }
            let now = 0.1 + (n - 1) as f64 * ts;
            let then = now - h as f64 * ts;
            let v = e.velocity().unwrap();
            assert!((v[0] - df(now, d)).abs() < 1e-8 * df(now, d).abs().max(1.0), "causal m={m} d={d}: {v:?}");
            let late = e.delayed().unwrap();
            assert_eq!(late.delay, h);
            assert!((late.q[1] - f(then, dc)).abs() < 1e-10, "centred value h={h}: {late:?}");
            assert!((late.qd[1] - df(then, dc)).abs() < 1e-7, "centred slope h={h}: {late:?}");
        }
    }

    #[test]
    fn the_plain_difference_is_degree_one_over_two_samples() {
        let settings =
            EncoderEstimation { tracking_samples: 2, tracking_degree: 1, smoothing_half_width: 1, smoothing_degree: 1 };
        let mut e = EncoderEstimator::<1>::new(settings, 0.5).unwrap();
        assert_eq!(e.velocity(), None);
        e.push([1.0]);
        assert_eq!(e.velocity(), None);
        assert!(e.delayed().is_none());
        e.push([2.0]);
        assert!((e.velocity().unwrap()[0] - 2.0).abs() < 1e-15);
        e.push([4.0]);
        assert!((e.velocity().unwrap()[0] - 4.0).abs() < 1e-15);
        // Centred line through 1, 2, 4 at the middle: value 7/3, slope (4 − 1)/(2 · 0.5).
        let d = e.delayed().unwrap();
        assert!((d.q[0] - 7.0 / 3.0).abs() < 1e-14 && (d.qd[0] - 3.0).abs() < 1e-14, "{d:?}");
    }

    #[test]
    fn bad_settings_are_named() {
        let good = EncoderEstimation::for_period(1e-3);
        assert_eq!((good.tracking_samples, good.smoothing_half_width), (4, 30));
        let slow = EncoderEstimation::for_period(5e-3);
        assert_eq!((slow.tracking_samples, slow.smoothing_half_width), (2, 6));
        for (bad, name) in [
            (EncoderEstimation { tracking_samples: 1, ..good }, "tracking_samples"),
            (EncoderEstimation { tracking_degree: 4, ..good }, "tracking_degree"),
            (EncoderEstimation { tracking_samples: 20, tracking_degree: 9, ..good }, "tracking_degree"),
            (EncoderEstimation { smoothing_half_width: 0, ..good }, "smoothing_half_width"),
            (EncoderEstimation { smoothing_half_width: 2, smoothing_degree: 5, ..good }, "smoothing_degree"),
            (EncoderEstimation { smoothing_degree: 7, ..good }, "smoothing_degree"),
            (EncoderEstimation { smoothing_half_width: 1000, ..good }, "smoothing_half_width"),
        ] {
            match EncoderEstimator::<1>::new(bad, 1e-3) {
                Err(ControlError::BadEstimationSetting { setting, .. }) => assert_eq!(setting, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(matches!(EncoderEstimator::<1>::new(good, f64::NAN), Err(ControlError::BadSamplePeriod { .. })));
    }
}
