//! Time integration over one sampling interval: fixed-step classical Runge–Kutta (RK4) and the error-controlled
//! Dormand–Prince 5(4) pair with PI step-size control; both end exactly on the interval's end.
//!
//! The state is `K` rows of `N` numbers (`[[f64; N]; K]`: the simulator's rows are q, q̇, current, current-loop
//! integrator and sensor output), so every combination of stages is a fixed-size loop and nothing allocates.
//!
//! Discontinuities: the simulator's right-hand side changes at each sampling instant (zero-order hold), so every
//! interval is integrated on its own and no step crosses an instant. Inside an interval the remaining switches are
//! the amplifier and op-amp saturations (continuous, with a kink) and, with exact Coulomb friction, `sign(q̇)`. RK4
//! loses its order on the step that crosses such a point but stays stable; the adaptive pair sees the jump as a large
//! error estimate and shrinks its step around it. See [`crate::simulation::CoulombFriction`] for why the default
//! friction is smoothed.

/// A state of `K` rows of `N` entries.
pub type Rows<const K: usize, const N: usize> = [[f64; N]; K];

/// Work done by an integrator, summed over calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive only).
    pub rejected_steps: u64,
    /// Evaluations of the right-hand side.
    pub evaluations: u64,
}

/// The error-controlled step fell below the smallest step the integrator accepts (a discontinuity it cannot pass,
/// or a state running away).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the error-controlled step fell to {step:e} s at t = {t} s")]
pub struct StepSizeUnderflow {
    /// Time of the failed step (s).
    pub t: f64,
    /// The step size reached (s).
    pub step: f64,
}

/// Error tolerances of the adaptive integrator: a step is accepted when the RMS over all entries of
/// `error / (absolute + relative·max(|y|, |y_new|))` is at most 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance<const K: usize, const N: usize> {
    /// Relative tolerance.
    pub relative: f64,
    /// Absolute tolerance per entry (in the entry's unit).
    pub absolute: Rows<K, N>,
}

/// What the adaptive integrator carries from one interval to the next: the proposed step and the last error
/// (for the PI controller).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepControl {
    /// The next step to try (s); 0 lets the integrator choose a first step.
    pub step: f64,
    /// The previous accepted step's error norm.
    pub previous_error: f64,
}

#[inline]
fn combine<const K: usize, const N: usize>(y: &Rows<K, N>, h: f64, terms: &[(f64, &Rows<K, N>)]) -> Rows<K, N> {
    let mut out = *y;
    for (r, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let mut s = 0.0;
            for (c, k) in terms {
                s += c * k[r][j];
            }
            *v += h * s;
        }
    }
    out
}

/// One classical RK4 step of size `h` from `(t, y)`.
#[inline]
pub fn rk4_step<const K: usize, const N: usize>(
    f: &mut impl FnMut(f64, &Rows<K, N>) -> Rows<K, N>,
    t: f64,
    y: &Rows<K, N>,
    h: f64,
) -> Rows<K, N> {
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add_scaled(y, 0.5 * h, &k1));
    let k3 = f(t + 0.5 * h, &add_scaled(y, 0.5 * h, &k2));
    let k4 = f(t + h, &add_scaled(y, h, &k3));
    let mut out = *y;
    let h6 = h / 6.0;
    for r in 0..K {
        for j in 0..N {
            out[r][j] += h6 * (k1[r][j] + 2.0 * (k2[r][j] + k3[r][j]) + k4[r][j]);
        }
    }
    out
}

#[inline]
fn add_scaled<const K: usize, const N: usize>(y: &Rows<K, N>, h: f64, k: &Rows<K, N>) -> Rows<K, N> {
    let mut out = *y;
    for (o, kr) in out.iter_mut().zip(k) {
        for (v, d) in o.iter_mut().zip(kr) {
            *v += h * d;
        }
    }
    out
}

/// Integrates from `t0` to `t1` in `steps` equal RK4 steps; `on_step(t, y)` sees each new state and may stop the
/// integration with an error. The last step ends exactly at `t1`.
pub fn rk4_interval<const K: usize, const N: usize, E>(
    f: &mut impl FnMut(f64, &Rows<K, N>) -> Rows<K, N>,
    t0: f64,
    t1: f64,
    y0: &Rows<K, N>,
    steps: usize,
    stats: &mut IntegrationStats,
    on_step: &mut impl FnMut(f64, &Rows<K, N>) -> Result<(), E>,
) -> Result<Rows<K, N>, E> {
    let steps = steps.max(1);
    let h = (t1 - t0) / steps as f64;
    let mut y = *y0;
    for k in 0..steps {
        let t = t0 + k as f64 * h;
        y = rk4_step(f, t, &y, h);
        let t_end = if k + 1 == steps { t1 } else { t0 + (k + 1) as f64 * h };
        on_step(t_end, &y)?;
    }
    stats.steps += steps as u64;
    stats.evaluations += 4 * steps as u64;
    Ok(y)
}

// Dormand–Prince 5(4) coefficients (Hairer, Nørsett & Wanner, Solving ODEs I, Table 5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: fifth- minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// PI step control (Hairer's DOPRI5 defaults): h_new = h · safety · err^(−α) · err_prev^β.
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;
const SAFETY: f64 = 0.9;
const MAX_GROWTH: f64 = 10.0;
const MAX_SHRINK: f64 = 0.2;

fn error_norm<const K: usize, const N: usize>(
    err: &Rows<K, N>,
    y: &Rows<K, N>,
    y_new: &Rows<K, N>,
    tol: &Tolerance<K, N>,
) -> f64 {
    let mut sum = 0.0;
    for r in 0..K {
        for j in 0..N {
            let sk = tol.absolute[r][j] + tol.relative * y[r][j].abs().max(y_new[r][j].abs());
            let e = err[r][j] / sk;
            sum += e * e;
        }
    }
    (sum / (K * N).max(1) as f64).sqrt()
}

fn initial_step<const K: usize, const N: usize>(
    f: &mut impl FnMut(f64, &Rows<K, N>) -> Rows<K, N>,
    t: f64,
    y: &Rows<K, N>,
    f0: &Rows<K, N>,
    tol: &Tolerance<K, N>,
    max_step: f64,
    stats: &mut IntegrationStats,
) -> f64 {
    // Hairer's starting-step heuristic (Solving ODEs I, II.4).
    let zero = [[0.0; N]; K];
    let d0 = error_norm(y, &zero, y, tol);
    let d1 = error_norm(f0, &zero, y, tol);
    let h0 = if d0 < 1e-10 || d1 < 1e-10 { 1e-6 } else { 0.01 * d0 / d1 }.min(max_step);
    let y1 = combine(y, h0, &[(1.0, f0)]);
    let f1 = f(t + h0, &y1);
    stats.evaluations += 1;
    let mut df = f1;
    for r in 0..K {
        for j in 0..N {
            df[r][j] -= f0[r][j];
        }
    }
    let d2 = error_norm(&df, &zero, y, tol) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / dm).powf(0.2) };
    (100.0 * h0).min(h1).min(max_step)
}

/// Integrates from `t0` to `t1` by Dormand–Prince 5(4) with PI step control, steps at most `max_step`; the last step
/// is shortened to end exactly at `t1` (and the one before split so that no sliver remains). `control` carries the
/// proposed step across calls. `on_step(t, y)` sees each accepted state and may stop with an error.
#[allow(clippy::too_many_arguments)]
pub fn dormand_prince_interval<const K: usize, const N: usize, E: From<StepSizeUnderflow>>(
    f: &mut impl FnMut(f64, &Rows<K, N>) -> Rows<K, N>,
    t0: f64,
    t1: f64,
    y0: &Rows<K, N>,
    tol: &Tolerance<K, N>,
    max_step: f64,
    control: &mut StepControl,
    stats: &mut IntegrationStats,
    on_step: &mut impl FnMut(f64, &Rows<K, N>) -> Result<(), E>,
) -> Result<Rows<K, N>, E> {
    let max_step = max_step.min(t1 - t0);
    let min_step = (1e-9 * (t1 - t0)).max(4.0 * f64::EPSILON * t1.abs());
    let mut t = t0;
    let mut y = *y0;
    let mut k1 = f(t, &y);
    stats.evaluations += 1;
    let mut h = if control.step > 0.0 && control.step.is_finite() {
        control.step.min(max_step)
    } else {
        initial_step(f, t, &y, &k1, tol, max_step, stats)
    };
    let mut previous_error = if control.previous_error > 0.0 { control.previous_error } else { 1e-4 };
    let mut rejected = false;
    while t < t1 {
        let remaining = t1 - t;
        let (h_try, lands) = if h >= remaining {
            (remaining, true)
        } else if 2.0 * h > remaining {
            (0.5 * remaining, false)
        } else {
            (h, false)
        };
        if h_try < min_step || !h_try.is_finite() {
            return Err(StepSizeUnderflow { t, step: h_try }.into());
        }
        let k2 = f(t + C2 * h_try, &combine(&y, h_try, &[(A21, &k1)]));
        let k3 = f(t + C3 * h_try, &combine(&y, h_try, &[(A31, &k1), (A32, &k2)]));
        let k4 = f(t + C4 * h_try, &combine(&y, h_try, &[(A41, &k1), (A42, &k2), (A43, &k3)]));
        let k5 = f(t + C5 * h_try, &combine(&y, h_try, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = f(t + h_try, &combine(&y, h_try, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]));
        let y_new = combine(&y, h_try, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        let k7 = f(t + h_try, &y_new);
        stats.evaluations += 6;
        let err = combine(&[[0.0; N]; K], h_try, &[(E1, &k1), (E3, &k3), (E4, &k4), (E5, &k5), (E6, &k6), (E7, &k7)]);
        let norm = error_norm(&err, &y, &y_new, tol);
        if norm.is_finite() && norm <= 1.0 {
            t = if lands { t1 } else { t + h_try };
            y = y_new;
            k1 = k7;
            stats.steps += 1;
            on_step(t, &y)?;
            let fac = (norm.max(1e-16).powf(ALPHA) / previous_error.powf(BETA) / SAFETY)
                .clamp(1.0 / MAX_GROWTH, 1.0 / MAX_SHRINK);
            let mut h_new = h_try / fac;
            if rejected {
                h_new = h_new.min(h_try);
            }
            previous_error = norm.max(1e-4);
            // A step shortened to land on t1 says nothing against the longer proposal.
            h = if h_try < h { h_new.max(h) } else { h_new }.min(max_step);
            rejected = false;
        } else {
            stats.rejected_steps += 1;
            let shrink = if norm.is_finite() { (norm.powf(ALPHA) / SAFETY).min(1.0 / MAX_SHRINK) } else { 10.0 };
            h = h_try / shrink.max(1.0);
            rejected = true;
        }
    }
    control.step = h;
    control.previous_error = previous_error;
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = −y and the harmonic oscillator against their exact solutions.
    #[test]
    fn rk4_and_dormand_prince_follow_exact_solutions() {
        let mut f = |_t: f64, y: &Rows<2, 1>| [[y[1][0]], [-y[0][0]]];
        let y0 = [[1.0], [0.0]];
        let mut stats = IntegrationStats::default();
        let mut ok = |_t: f64, _y: &Rows<2, 1>| Ok::<(), StepSizeUnderflow>(());
        let y = rk4_interval(&mut f, 0.0, 1.0, &y0, 100, &mut stats, &mut ok).expect("rk4");
        let (want0, want1) = (1.0_f64.cos(), -(1.0_f64.sin()));
        assert!((y[0][0] - want0).abs() < 1e-9, "rk4 got {} want {want0}", y[0][0]);
        assert!((y[1][0] - want1).abs() < 1e-9, "rk4 got {} want {want1}", y[1][0]);
        let tol = Tolerance { relative: 1e-10, absolute: [[1e-10], [1e-10]] };
        let mut control = StepControl::default();
        let mut t_last = 0.0;
        let mut track = |t: f64, _y: &Rows<2, 1>| {
            t_last = t;
            Ok::<(), StepSizeUnderflow>(())
        };
        let y = dormand_prince_interval(&mut f, 0.0, 1.0, &y0, &tol, 1.0, &mut control, &mut stats, &mut track)
            .expect("dp");
        assert_eq!(t_last, 1.0, "the last step lands on t1");
        assert!((y[0][0] - want0).abs() < 1e-8, "dp got {} want {want0}", y[0][0]);
        assert!((y[1][0] - want1).abs() < 1e-8, "dp got {} want {want1}", y[1][0]);
    }

    /// RK4's global error falls by 2⁴ when the step halves.
    #[test]
    fn rk4_is_fourth_order() {
        let mut f = |_t: f64, y: &Rows<1, 1>| [[-2.0 * y[0][0]]];
        let mut stats = IntegrationStats::default();
        let mut ok = |_t: f64, _y: &Rows<1, 1>| Ok::<(), StepSizeUnderflow>(());
        let exact = (-2.0_f64).exp();
        let e1 = (rk4_interval(&mut f, 0.0, 1.0, &[[1.0]], 10, &mut stats, &mut ok).expect("rk4")[0][0] - exact).abs();
        let e2 = (rk4_interval(&mut f, 0.0, 1.0, &[[1.0]], 20, &mut stats, &mut ok).expect("rk4")[0][0] - exact).abs();
        let ratio = e1 / e2;
        assert!((ratio - 16.0).abs() < 1.5, "error ratio got {ratio} want ≈ 16");
    }
}
