//! The closed-loop scenario of the paper's section 2 (Lantos 1993), shared by `tests/paper_section2.rs`,
//! `tests/iv_covariance.rs` and `examples/paper_section2.rs`: the plant of eq. 9 run under a PD position controller
//! with coloured noise, 4000 samples at 1 ms, and the printed continuous equivalent eq. 10.
//!
//! Not a test target (it is in a subdirectory of `tests/`): each includer pulls it in with
//! `#[path = "support/section2.rs"] mod section2;` (the example with `#[path = "../tests/support/section2.rs"]`).
//!
//! # The scenario (seeded, self-contained)
//!
//! - **Plant**: eq. 9, `G(z⁻¹) = B/A` of order 4 without delay, `ts = 1 ms`. It has a slow pole at `z = 0.99978`
//!   (`s = −0.22 rad/s`, the integrator of eq. 10), a real pole at `0.828` (`T1 = 5.29 ms`), a lightly damped pair at
//!   `|z| = 0.846`, 126° (`−167 ± j2202 rad/s`), and a zero outside the unit circle (`z = 1.62`, non-minimum phase).
//! - **Controller**: a discrete PD with the derivative on the measurement (no derivative kick at the reference
//!   steps), `x(t) = K_P (r(t) − y(t)) − K_D (y(t) − y(t−1))` with `K_P = 3`, `K_D = 10`. With the plant's gain
//!   `K ≈ 24.4 s⁻¹` this is a position loop of about 70 rad/s; the derivative damps the pair of closed-loop poles that
//!   the pure P loop puts at `|z| = 0.93`. The closed-loop poles (roots of `A + B (K_P + K_D − K_D z⁻¹)`, see
//!   [`closed_loop_characteristic`]) all lie inside `|z| < 0.89` — checked by `tests/paper_section2.rs`.
//! - **Reference**: a composite work cycle like the paper's: holds of 150–350 ms alternating with steps and with
//!   ramps of 150–400 ms between random positions in ±20 (at least 5 apart).
//! - **Noise**: the paper's GLS model (eq. 8), `A y = B x + e/F` with `F = 1 − 0.9 z⁻¹` and white Gaussian `e`,
//!   `σ_e = 0.004` — i.e. the output carries the coloured disturbance `e/(A F)`, a drifting (integrated) noise as a
//!   joint has from its unmodelled forces. The equation error `e/F` is coloured, and the feedback makes it
//!   correlated with the regressors: the situation in which the paper expects LS to be biased.
//!
//! A run draws from one seeded generator: first the whole work cycle ([`work_cycle`]), then one Gaussian sample per
//! time step ([`closed_loop`]).

// Each includer uses only part of the scenario (`tests/iv_covariance.rs` only the simulation, the example not
// `closed_loop_characteristic` directly), and the unused rest would otherwise warn in that target.
#![allow(dead_code)]

use nalgebra::Complex;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use symdyn_ident::joint::arx::{ArxModel, Series};
use symdyn_ident::joint::linear::roots;

/// Sampling period (s).
pub const TS: f64 = 1e-3;
/// Samples, as in the paper.
pub const N: usize = 4000;
/// Eq. 9: `a₁…a₄`.
pub const EQ9_A: [f64; 4] = [-0.828761, -0.281923, -0.481865, 0.592652];
/// Eq. 9: `b₁…b₄`.
pub const EQ9_B: [f64; 4] = [-0.007195, 0.005618, 0.004719, 0.008259];
/// Proportional gain `K_P` of the PD controller.
pub const KP: f64 = 3.0;
/// Derivative gain `K_D` of the PD controller (on the measurement).
pub const KD: f64 = 10.0;
/// Noise: the standard deviation `σ_e` of the white `e`.
pub const SIGMA_E: f64 = 0.004;
/// Noise: the pole of `1/F`, `F = 1 − 0.9 z⁻¹`.
pub const NOISE_POLE: f64 = 0.9;
/// A real continuous pole slower than this (rad/s) counts as eq. 10's integrator.
pub const INTEGRATOR_RATE: f64 = 10.0;

/// Eq. 10 as printed: `K`, `T1`, `D`, `T2` (`= 1/|pole pair|`; the OCR's "0.000052803" lost a 4), the
/// non-minimum-phase zero, the pole pair and the zero pair.
pub const EQ10: [(&str, f64); 9] = [
    ("K", 24.3666),
    ("T1 (s)", 0.00528626),
    ("D", 0.0756408),
    ("T2 (s)", 0.000452803),
    ("NMP zero (rad/s)", 469.0),
    ("pole pair Re", -167.0),
    ("pole pair Im", 2202.0),
    ("zero pair Re", -184.0),
    ("zero pair Im", 2043.0),
];

/// The plant of eq. 9 as an ARX model (order 4, no delay, `ts = 1 ms`).
pub fn eq9() -> ArxModel {
    ArxModel { a: EQ9_A.to_vec(), b: EQ9_B.to_vec(), delay: 0, ts: TS }
}

/// A standard normal sample (Box–Muller, two uniform draws, the cosine branch only).
pub fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `n` samples of the work cycle: holds of 150–350 samples alternating with steps and ramps (150–400 samples)
/// between random positions in ±20, at least 5 apart.
pub fn work_cycle(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    let mut r = Vec::with_capacity(n + 800);
    let mut level = 0.0f64;
    let mut step = true;
    while r.len() < n {
        let hold = rng.random_range(150..350);
        r.extend(std::iter::repeat_n(level, hold));
        let mut target = level;
        while (target - level).abs() < 5.0 {
            target = 20.0 * (2.0 * rng.random::<f64>() - 1.0);
        }
        if !step {
            let len = rng.random_range(150..400);
            r.extend((1..len).map(|k| level + (target - level) * k as f64 / len as f64));
        }
        level = target;
        step = !step;
    }
    r.truncate(n);
    r
}

/// Runs eq. 9 under the PD controller following the reference `r`: `A y = B x + e/F`,
/// `x(t) = K_P (r − y)(t) − K_D (y(t) − y(t−1))`, drawing one [`gaussian`] `e(t)` per sample from `rng`.
pub fn closed_loop(r: &[f64], rng: &mut ChaCha8Rng) -> Series {
    let n = r.len();
    let (mut x, mut y) = (vec![0.0; n], vec![0.0; n]);
    let mut v = 0.0;
    for t in 0..n {
        v = NOISE_POLE * v + SIGMA_E * gaussian(rng);
        let mut yt = v;
        for i in 0..4 {
            if t > i {
                yt += -EQ9_A[i] * y[t - i - 1] + EQ9_B[i] * x[t - i - 1];
            }
        }
        y[t] = yt;
        let previous = if t > 0 { y[t - 1] } else { 0.0 };
        x[t] = KP * (r[t] - yt) - KD * (yt - previous);
    }
    Series { input: x, output: y, reference: Some(r.to_vec()), ts: TS }
}

/// The closed-loop characteristic polynomial in `z⁻¹` (lowest power first): with `x = K_P r − (K_P + K_D) y +
/// K_D z⁻¹ y`, it is `A + B (K_P + K_D − K_D z⁻¹)`.
pub fn closed_loop_characteristic() -> Vec<f64> {
    let mut c = vec![1.0, EQ9_A[0], EQ9_A[1], EQ9_A[2], EQ9_A[3], 0.0];
    for (i, b) in EQ9_B.iter().enumerate() {
        c[i + 1] += (KP + KD) * b;
        c[i + 2] -= KD * b;
    }
    c
}

/// The closed-loop poles in `z`: the roots of [`closed_loop_characteristic`] (times `z⁵`, the coefficient of `z⁻ᵏ`
/// becomes that of `z⁵⁻ᵏ`, so the list is already highest power first in `z`).
pub fn closed_loop_poles() -> Vec<Complex<f64>> {
    roots(&closed_loop_characteristic())
}
