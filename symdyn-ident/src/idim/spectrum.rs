//! Power spectra of sampled signals: a radix-2 fast Fourier transform and the Hann-windowed periodogram of a
//! detrended signal.

use std::f64::consts::PI;

/// The discrete Fourier transform `X_k = Σ_n x_n e^{−2πi kn/N}` of `(re, im)` in place, `N` a power of two
/// (iterative radix-2, decimation in time). Other lengths are left unchanged.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    if n < 2 || !n.is_power_of_two() || im.len() != n {
        return;
    }
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    // One table of twiddles for the largest stage; smaller stages take every (n/len)-th one.
    let (cos, sin): (Vec<f64>, Vec<f64>) = (0..n / 2)
        .map(|k| {
            let a = -2.0 * PI * k as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .unzip();
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let stride = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..half {
                let (wr, wi) = (cos[k * stride], sin[k * stride]);
                let (a, b) = (start + k, start + k + half);
                let tr = wr * re[b] - wi * im[b];
                let ti = wr * im[b] + wi * re[b];
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len *= 2;
    }
}

/// A one-sided power spectrum on the frequencies `k · resolution`, `k = 0 … len − 1` (up to the Nyquist frequency).
#[derive(Debug, Clone, PartialEq)]
pub struct Periodogram {
    /// The spacing of the frequencies (Hz): the sampling rate over the transform length.
    pub resolution: f64,
    /// `|X_k|²` of the windowed signal (arbitrary but common scale: only ratios are meaningful).
    pub power: Vec<f64>,
}

impl Periodogram {
    /// The periodogram of `x` sampled at `rate` Hz: the least-squares line removed (a constant velocity, or a
    /// constant acceleration of a velocity signal, is not motion bandwidth), a Hann window (so that the ends of a
    /// record that is not periodic do not leak power to high frequencies), zero-padded to the next power of two.
    /// A signal shorter than 4 samples has an empty periodogram.
    pub fn of(x: &[f64], rate: f64) -> Periodogram {
        let n = x.len();
        if n < 4 || !(rate.is_finite() && rate > 0.0) {
            return Periodogram { resolution: rate, power: Vec::new() };
        }
        // Least-squares line through (k, x_k), k centred.
        let mid = (n - 1) as f64 / 2.0;
        let mean = x.iter().sum::<f64>() / n as f64;
        let (sxy, sxx) = x.iter().enumerate().fold((0.0, 0.0), |(sxy, sxx), (k, v)| {
            let d = k as f64 - mid;
            (sxy + d * (v - mean), sxx + d * d)
        });
        let slope = sxy / sxx;
        let len = n.next_power_of_two();
        let mut re = vec![0.0; len];
        let mut im = vec![0.0; len];
        for (k, v) in x.iter().enumerate() {
            let d = k as f64 - mid;
            let hann = 0.5 - 0.5 * (2.0 * PI * k as f64 / (n - 1) as f64).cos();
            re[k] = hann * (v - mean - slope * d);
        }
        fft(&mut re, &mut im);
        let power = re.iter().zip(&im).take(len / 2 + 1).map(|(a, b)| a * a + b * b).collect();
        Periodogram { resolution: rate / len as f64, power }
    }

    /// The frequency of bin `k` (Hz).
    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 * self.resolution
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_matches_the_direct_transform() {
        let n = 64;
        let x: Vec<f64> = (0..n).map(|k| ((k * 37 % 11) as f64 - 5.0) * 0.3 + (k as f64 * 0.2).sin()).collect();
        let mut re = x.clone();
        let mut im = vec![0.0; n];
        fft(&mut re, &mut im);
        for k in 0..n {
            let (mut wr, mut wi) = (0.0, 0.0);
            for (m, v) in x.iter().enumerate() {
                let a = -2.0 * PI * (k * m) as f64 / n as f64;
                wr += v * a.cos();
                wi += v * a.sin();
            }
            assert!(
                (re[k] - wr).abs() < 1e-10 && (im[k] - wi).abs() < 1e-10,
                "bin {k}: got {} {}, want {wr} {wi}",
                re[k],
                im[k]
            );
        }
    }

    #[test]
    fn a_sine_peaks_at_its_frequency_and_a_line_added_changes_nothing() {
        let rate = 1000.0;
        let sine: Vec<f64> = (0..3000).map(|k| (2.0 * PI * 12.5 * k as f64 / rate).sin()).collect();
        let p = Periodogram::of(&sine, rate);
        let (peak, _) = p.power.iter().enumerate().fold((0, 0.0), |b, (k, v)| if *v > b.1 { (k, *v) } else { b });
        let f = p.frequency(peak);
        assert!((f - 12.5).abs() <= p.resolution, "peak at {f} Hz, want 12.5 Hz (resolution {})", p.resolution);
        assert_eq!((p.power.len(), p.resolution), (2049, rate / 4096.0), "bins to the Nyquist frequency");
        let sloped: Vec<f64> = sine.iter().enumerate().map(|(k, v)| v + 2.0 + 0.5 * k as f64).collect();
        let q = Periodogram::of(&sloped, rate);
        let worst = p.power.iter().zip(&q.power).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-9 * p.power[peak], "the line changes a bin by {worst:e} (peak {:e})", p.power[peak]);
    }
}
