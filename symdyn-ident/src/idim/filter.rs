//! Zero-phase low-pass filtering and differentiation: a digital Butterworth filter as second-order sections,
//! applied forward and backward, and central differences.

use std::f64::consts::PI;

use super::IdimError;

/// One second-order section `(b₀ + b₁z⁻¹ + b₂z⁻²)/(1 + a₁z⁻¹ + a₂z⁻²)` (a first-order one has `b₂ = a₂ = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Section {
    b: [f64; 3],
    a: [f64; 2],
}

impl Section {
    /// Filters `x` in place (transposed direct form II), starting in the steady state of a constant input `x[0]`
    /// (so that a signal with an offset starts without a transient).
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let gain = (b0 + b1 + b2) / (1.0 + a1 + a2);
        let mut z2 = (b2 - a2 * gain) * x0;
        let mut z1 = (b1 - a1 * gain) * x0 + z2;
        for v in x.iter_mut() {
            let input = *v;
            let y = b0 * input + z1;
            z1 = b1 * input - a1 * y + z2;
            z2 = b2 * input - a2 * y;
            *v = y;
        }
    }
}

impl Section {
    /// Filters the columns of the row-major `x` (`width` values per row) in place, rows in order (`forward`) or in
    /// reverse, each column starting in the steady state of its first row's value.
    fn run_rows(&self, x: &mut [f64], width: usize, forward: bool) {
        let n = x.len() / width.max(1);
        if n == 0 {
            return;
        }
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let gain = (b0 + b1 + b2) / (1.0 + a1 + a2);
        let first = if forward { 0 } else { n - 1 };
        let x0 = &x[first * width..(first + 1) * width];
        let mut z2: Vec<f64> = x0.iter().map(|v| (b2 - a2 * gain) * v).collect();
        let mut z1: Vec<f64> = x0.iter().zip(&z2).map(|(v, z)| (b1 - a1 * gain) * v + z).collect();
        for i in 0..n {
            let r = if forward { i } else { n - 1 - i };
            let row = &mut x[r * width..(r + 1) * width];
            for ((v, s1), s2) in row.iter_mut().zip(z1.iter_mut()).zip(z2.iter_mut()) {
                let input = *v;
                let y = b0 * input + *s1;
                *s1 = b1 * input - a1 * y + *s2;
                *s2 = b2 * input - a2 * y;
                *v = y;
            }
        }
    }
}

/// A digital low-pass Butterworth filter of order `order` (bilinear transform with the cutoff prewarped), as a
/// cascade of second-order sections, each with unit gain at zero frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    order: usize,
    cutoff: f64,
    rate: f64,
    sections: Vec<Section>,
}

impl Butterworth {
    /// The filter with `order` poles (1 … 16) and a −3 dB `cutoff` (Hz, below `rate/2`) at the sampling `rate` (Hz).
    pub fn low_pass(order: usize, cutoff: f64, rate: f64) -> Result<Butterworth, IdimError> {
        if !(1..=16).contains(&order) {
            return Err(IdimError::InvalidOption {
                option: "filter order",
                message: format!("{order} is not between 1 and 16"),
            });
        }
        if !(rate.is_finite() && rate > 0.0 && cutoff.is_finite() && cutoff > 0.0 && cutoff < 0.5 * rate) {
            return Err(IdimError::InvalidOption {
                option: "cutoff",
                message: format!("{cutoff} Hz must be positive and below half the sampling rate {rate} Hz"),
            });
        }
        // Prewarped analog cutoff for the bilinear transform s = 2·rate·(1 − z⁻¹)/(1 + z⁻¹).
        let k = 2.0 * rate;
        let wc = k * (PI * cutoff / rate).tan();
        let mut sections = Vec::new();
        for i in 0..order / 2 {
            // Analog pole pair wc·e^{±jθ}, θ in (π/2, π).
            let theta = PI * (2.0 * i as f64 + order as f64 + 1.0) / (2.0 * order as f64);
            let (re, im) = (wc * theta.cos(), wc * theta.sin());
            // z = (k + s)/(k − s).
            let den = (k - re).powi(2) + im * im;
            let zr = ((k * k - re * re - im * im) / den, 2.0 * k * im / den);
            let a1 = -2.0 * zr.0;
            let a2 = zr.0 * zr.0 + zr.1 * zr.1;
            let g = (1.0 + a1 + a2) / 4.0;
            sections.push(Section { b: [g, 2.0 * g, g], a: [a1, a2] });
        }
        if order % 2 == 1 {
            let p = -wc;
            let zp = (k + p) / (k - p);
            let g = (1.0 - zp) / 2.0;
            sections.push(Section { b: [g, g, 0.0], a: [-zp, 0.0] });
        }
        Ok(Butterworth { order, cutoff, rate, sections })
    }

    /// The order.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The cutoff (Hz).
    pub fn cutoff(&self) -> f64 {
        self.cutoff
    }

    /// The magnitude of the (one-pass) frequency response at `frequency` (Hz).
    pub fn magnitude(&self, frequency: f64) -> f64 {
        let w = 2.0 * PI * frequency / self.rate;
        let (c1, s1, c2, s2) = (w.cos(), w.sin(), (2.0 * w).cos(), (2.0 * w).sin());
        self.sections
            .iter()
            .map(|s| {
                let num = (s.b[0] + s.b[1] * c1 + s.b[2] * c2, -s.b[1] * s1 - s.b[2] * s2);
                let den = (1.0 + s.a[0] * c1 + s.a[1] * c2, -s.a[0] * s1 - s.a[1] * s2);
                (num.0.hypot(num.1)) / (den.0.hypot(den.1))
            })
            .product()
    }

    /// The number of samples reflected at each end by [`Butterworth::filtfilt`]: three periods of the cutoff, at
    /// least `3·(order + 1)`.
    pub fn padding(&self) -> usize {
        ((3.0 * self.rate / self.cutoff).ceil() as usize).max(3 * (self.order + 1))
    }

    /// Samples after which the impulse response has decayed below `10⁻¹⁰` of its peak: `ln(10¹⁰)` time constants
    /// of the slowest (least damped) analog pole pair, `1/(ζ ω_c)` with `ζ = sin(π/2n)`.
    pub fn settling(&self) -> usize {
        let zeta = (PI / (2.0 * self.order as f64)).sin();
        let seconds = (1e10f64).ln() / (zeta * 2.0 * PI * self.cutoff);
        (seconds * self.rate).ceil() as usize
    }

    /// Zero-phase filtering: the signal, extended at both ends by its odd reflection ([`Butterworth::padding`]
    /// samples, fewer for a short signal), filtered forward, then backward. The magnitude response is the square of
    /// the one-pass response; there is no phase shift. A signal shorter than 2 samples is returned as is.
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = self.padding().min(n - 1);
        let mut y = Vec::with_capacity(n + 2 * pad);
        y.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
        y.extend_from_slice(x);
        y.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        for s in &self.sections {
            s.run(&mut y);
        }
        y.reverse();
        for s in &self.sections {
            s.run(&mut y);
        }
        y.reverse();
        y[pad..pad + n].to_vec()
    }
}

impl Butterworth {
    /// [`Butterworth::filtfilt`] of every column of the row-major `x` (`width` values per row, one row per
    /// sample) at once: the same result column by column. The columns are filtered side by side in blocks of
    /// [`COLUMN_BLOCK`], so that a block's padded signals stay in cache through the four passes.
    pub fn filtfilt_rows(&self, x: &[f64], width: usize) -> Vec<f64> {
        let n = x.len().checked_div(width).unwrap_or(0);
        if n < 2 {
            return x.to_vec();
        }
        let pad = self.padding().min(n - 1);
        let mut out = vec![0.0; n * width];
        let mut y = vec![0.0; (n + 2 * pad) * COLUMN_BLOCK.min(width)];
        for start in (0..width).step_by(COLUMN_BLOCK) {
            let bw = COLUMN_BLOCK.min(width - start);
            let y = &mut y[..(n + 2 * pad) * bw];
            let at = |r: usize, c: usize| x[r * width + start + c];
            for r in 0..pad + n + pad {
                for c in 0..bw {
                    y[r * bw + c] = if r < pad {
                        2.0 * at(0, c) - at(pad - r, c)
                    } else if r < pad + n {
                        at(r - pad, c)
                    } else {
                        let i = r - (pad + n - 1);
                        2.0 * at(n - 1, c) - at(n - 1 - i, c)
                    };
                }
            }
            for s in &self.sections {
                s.run_rows(y, bw, true);
            }
            for s in &self.sections {
                s.run_rows(y, bw, false);
            }
            for r in 0..n {
                out[r * width + start..r * width + start + bw].copy_from_slice(&y[(pad + r) * bw..(pad + r + 1) * bw]);
            }
        }
        out
    }
}

/// Columns filtered side by side by [`Butterworth::filtfilt_rows`].
pub const COLUMN_BLOCK: usize = 32;

/// The derivative of samples `x` spaced `step` apart: central differences `(x_{k+1} − x_{k−1})/(2·step)`, one-sided
/// at the two ends.
pub fn central_difference(x: &[f64], step: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| match (k, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x[1] - x[0]) / step,
            (k, n) if k == n - 1 => (x[n - 1] - x[n - 2]) / step,
            (k, _) => (x[k + 1] - x[k - 1]) / (2.0 * step),
        })
        .collect()
}

/// The second derivative: `(x_{k+1} − 2x_k + x_{k−1})/step²`, the neighbour's value at the two ends.
pub fn second_difference(x: &[f64], step: f64) -> Vec<f64> {
    let n = x.len();
    if n < 3 {
        return vec![0.0; n];
    }
    let inner = |k: usize| (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (step * step);
    (0..n).map(|k| inner(k.clamp(1, n - 2))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_has_unit_dc_gain_and_minus_3_db_at_the_cutoff() {
        for order in 1..=6 {
            let f = Butterworth::low_pass(order, 50.0, 1000.0).expect("valid");
            let dc = f.magnitude(0.0);
            let cut = f.magnitude(50.0);
            assert!((dc - 1.0).abs() < 1e-12, "order {order}: DC gain {dc}");
            assert!((cut - 0.5f64.sqrt()).abs() < 1e-9, "order {order}: gain at cutoff {cut}, want 0.7071");
            // Butterworth: |H|² = 1/(1 + (Ω/Ωc)^(2n)) with prewarped frequencies.
            let warp = |x: f64| (PI * x / 1000.0).tan();
            let want = 1.0 / (1.0 + (warp(120.0) / warp(50.0)).powi(2 * order as i32)).sqrt();
            let got = f.magnitude(120.0);
            assert!((got - want).abs() < 1e-9, "order {order} at 120 Hz: got {got}, want {want}");
        }
        assert!(Butterworth::low_pass(4, 600.0, 1000.0).is_err(), "cutoff above Nyquist");
    }

    #[test]
    fn filtfilt_has_no_phase_shift() {
        let rate = 1000.0;
        let f = Butterworth::low_pass(4, 40.0, rate).expect("valid");
        let w = 2.0 * PI * 3.0;
        let x: Vec<f64> = (0..3000).map(|k| 0.7 + (w * k as f64 / rate).sin()).collect();
        let y = f.filtfilt(&x);
        let gain = f.magnitude(3.0).powi(2);
        for (k, got) in y.iter().enumerate().take(2800).skip(200) {
            let want = 0.7 + gain * (w * k as f64 / rate).sin();
            assert!((got - want).abs() < 1e-6, "sample {k}: got {got}, want {want}");
        }
    }

    #[test]
    fn filtering_rows_side_by_side_equals_filtering_each_column() {
        let f = Butterworth::low_pass(5, 30.0, 1000.0).expect("valid");
        let width = 3;
        let x: Vec<f64> =
            (0..900 * width).map(|i| ((i * 7919) % 101) as f64 * 0.01 + (i / width) as f64 * 1e-3).collect();
        let rows = f.filtfilt_rows(&x, width);
        for c in 0..width {
            let column: Vec<f64> = x.iter().skip(c).step_by(width).copied().collect();
            let want = f.filtfilt(&column);
            for (k, w) in want.iter().enumerate() {
                let got = rows[k * width + c];
                assert!((got - w).abs() < 1e-12, "column {c}, sample {k}: got {got}, want {w}");
            }
        }
    }

    #[test]
    fn differences_are_exact_for_parabolas() {
        let x: Vec<f64> = (0..10).map(|k| 2.0 + 0.5 * k as f64 + 0.25 * (k * k) as f64).collect();
        let d = central_difference(&x, 1.0);
        let dd = second_difference(&x, 1.0);
        for k in 1..9 {
            assert!((d[k] - (0.5 + 0.5 * k as f64)).abs() < 1e-12, "d[{k}] = {}", d[k]);
            assert!((dd[k] - 0.5).abs() < 1e-12, "dd[{k}] = {}", dd[k]);
        }
    }
}
