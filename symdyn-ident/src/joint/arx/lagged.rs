//! Cross products of lagged signals from one correlation per lag difference: `Σ_t a(t − α) b(t − β)` for all lags
//! `α`, `β` of a regression at the cost of one dot product per difference `β − α`.
//!
//! The columns of ARX regressions and of their instruments are the same few signals at several lags, so the entries
//! of a cross-product matrix `ZᵀH` with equal lag difference `δ = β − α` are sums of the same products `a(u) b(u − δ)`
//! over windows that are shifts of each other: they share one long core sum and differ by a few terms at its ends.
//! Computing the core once per `δ` turns the `m²` dot products of an `m × m` block into `2m − 1` (plus `O(m³)` edge
//! terms). The sums agree with the direct dot products up to rounding.

use nalgebra::DMatrix;
use std::ops::Range;

use super::ls::dot;

/// `P[(α − alphas.start, β − betas.start)] = Σ_{t = start}^{end − 1} a(t − α) b(t − β)` for `α ∈ alphas`,
/// `β ∈ betas`.
///
/// Needs `start ≥ α` and `start ≥ β` for every lag, and `end ≤ len a, len b` (the callers' regressions satisfy both).
pub(crate) fn lagged_products(
    a: &[f64],
    b: &[f64],
    start: usize,
    end: usize,
    alphas: Range<usize>,
    betas: Range<usize>,
) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(alphas.len(), betas.len());
    if alphas.is_empty() || betas.is_empty() {
        return out;
    }
    // δ = β − α runs over [betas.start − (alphas.end − 1), betas.end − 1 − alphas.start].
    let (d_lo, d_hi) =
        (betas.start as isize - (alphas.end as isize - 1), betas.end as isize - 1 - alphas.start as isize);
    for delta in d_lo..=d_hi {
        // The α with α + δ ∈ betas.
        let lo = (alphas.start as isize).max(betas.start as isize - delta) as usize;
        let hi = ((alphas.end - 1) as isize).min(betas.end as isize - 1 - delta) as usize;
        let sums = shifted_sums(a, b, delta, start, end, lo..hi + 1);
        for (alpha, sum) in (lo..=hi).zip(sums) {
            let beta = (alpha as isize + delta) as usize;
            out[(alpha - alphas.start, beta - betas.start)] = sum;
        }
    }
    out
}

/// `Σ_{t = start}^{end − 1} a(t − l)²` for `l ∈ lags` (needs `start ≥ l`, `end ≤ len a`).
pub(crate) fn lagged_energies(a: &[f64], start: usize, end: usize, lags: Range<usize>) -> Vec<f64> {
    if lags.is_empty() {
        return Vec::new();
    }
    shifted_sums(a, a, 0, start, end, lags)
}

/// `Σ_{t = start}^{end − 1} a(t − α) b(t − α − δ)` for `α ∈ alphas`: one core sum over the window common to all `α`,
/// then the few terms at its two ends for each `α`.
fn shifted_sums(a: &[f64], b: &[f64], delta: isize, start: usize, end: usize, alphas: Range<usize>) -> Vec<f64> {
    // The sum for α runs over u = t − α ∈ [start − α, end − α), with b at u − δ.
    let product = |u: usize| a[u] * b[(u as isize - delta) as usize];
    let (lo, hi) = (alphas.start, alphas.end - 1);
    let (core_start, core_end) = (start - lo, end.saturating_sub(hi));
    if core_end <= core_start {
        // Shorter data than the lag range: direct sums.
        return alphas.map(|alpha| (start - alpha..end - alpha).map(product).sum()).collect();
    }
    let shift = |u: usize| (u as isize - delta) as usize;
    let core = dot(&a[core_start..core_end], &b[shift(core_start)..shift(core_end)]);
    alphas
        .map(|alpha| {
            let head: f64 = (start - alpha..core_start).map(product).sum();
            let tail: f64 = (core_end..end - alpha).map(product).sum();
            core + head + tail
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic, irregular signal.
    fn signal(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    #[test]
    fn lagged_products_match_direct_sums() {
        let (a, b) = (signal(300, 1), signal(300, 2));
        for (start, end, alphas, betas) in [(9, 300, 1..5, 0..5), (9, 280, 3..9, 1..4), (6, 12, 1..7, 0..7)] {
            let got = lagged_products(&a, &b, start, end, alphas.clone(), betas.clone());
            for (i, alpha) in alphas.clone().enumerate() {
                for (j, beta) in betas.clone().enumerate() {
                    let want: f64 = (start..end).map(|t| a[t - alpha] * b[t - beta]).sum();
                    assert!(
                        (got[(i, j)] - want).abs() < 1e-12 * (end - start) as f64,
                        "α {alpha}, β {beta} over {start}..{end}: got {}, want {want}",
                        got[(i, j)]
                    );
                }
            }
        }
        let energies = lagged_energies(&a, 8, 300, 2..7);
        for (l, got) in (2..7).zip(energies) {
            let want: f64 = (8..300).map(|t| a[t - l] * a[t - l]).sum();
            assert!((got - want).abs() < 1e-12 * 300.0, "lag {l}: got {got}, want {want}");
        }
    }
}
