//! The principal logarithm of a real matrix by inverse scaling and squaring (Higham, *Functions of Matrices*, ch. 11).
//!
//! Square roots (product-form Denman–Beavers iteration) are taken until `‖X − I‖₁ ≤ 0.25`; then
//! `log(I + Y) = ∫₀¹ Y (I + tY)⁻¹ dt` is evaluated by a Gauss–Legendre rule with [`PADE_NODES`] nodes — which is
//! exactly the diagonal Padé approximant of that degree, accurate to far below rounding for `‖Y‖ ≤ 0.25` — and
//! scaled back by `2ᵏ`.
//!
//! The principal logarithm exists when no eigenvalue lies on the closed negative real axis; the callers check
//! that, and a failing square root iteration is reported as `None`.

use nalgebra::DMatrix;

/// Gauss–Legendre nodes of the Padé step (the `[8/8]` approximant: error about `10⁻²⁰` at `‖Y‖ = 0.25`).
const PADE_NODES: usize = 8;
/// The square roots stop once `‖X − I‖₁` is at most this.
const THETA: f64 = 0.25;
/// At most this many square roots (each halves the logarithm).
const MAX_ROOTS: usize = 64;

/// The principal logarithm of the square matrix `m`, or `None` if an iteration fails (a singular or
/// non-convergent step, e.g. for an eigenvalue on the negative real axis).
pub(crate) fn logm(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    if n == 0 || m.ncols() != n || m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let eye = DMatrix::<f64>::identity(n, n);
    // Balance first: log(D B D⁻¹) = D log(B) D⁻¹ with B = D⁻¹ M D.
    let mut x = m.clone();
    let d = super::roots::balance(&mut x);
    let mut k = 0;
    while norm1(&(&x - &eye)) > THETA {
        if k == MAX_ROOTS {
            return None;
        }
        x = sqrtm(&x)?;
        k += 1;
    }
    let y = &x - &eye;
    let (nodes, weights) = gauss_legendre(PADE_NODES);
    let mut sum = DMatrix::<f64>::zeros(n, n);
    for (t, w) in nodes.iter().zip(&weights) {
        let lhs = &eye + &y * *t;
        let z = lhs.lu().solve(&y)?;
        sum += z * *w;
    }
    let mut out = sum * 2f64.powi(k as i32);
    for i in 0..n {
        for j in 0..n {
            out[(i, j)] *= d[i] / d[j];
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The matrix 1-norm (largest absolute column sum).
fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// The principal square root by the product form of the Denman–Beavers iteration:
/// `M₀ = Y₀ = A`, `Y ← Y (I + M⁻¹)/2`, `M ← (I + (M + M⁻¹)/2)/2`; `Y → A^{1/2}`, `M → I`.
fn sqrtm(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut m = a.clone();
    let mut y = a.clone();
    let mut previous = f64::INFINITY;
    for _ in 0..100 {
        let minv = m.clone().try_inverse()?;
        y = &y * (&eye + &minv) * 0.5;
        m = (&eye + (&m + &minv) * 0.5) * 0.5;
        let err = norm1(&(&m - &eye));
        if !err.is_finite() {
            return None;
        }
        // Quadratic convergence: stop at rounding level, or when the error no longer decreases.
        if err <= 1e-15 * n as f64 || (err >= previous && err < 1e-8) {
            return Some(y);
        }
        previous = err;
    }
    None
}

/// Gauss–Legendre nodes and weights on `[0, 1]` (Newton's method on the Legendre polynomial).
fn gauss_legendre(r: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = Vec::with_capacity(r);
    let mut weights = Vec::with_capacity(r);
    for i in 0..r {
        // Initial guess for the i-th root of P_r on [−1, 1].
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (r as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(r, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(r, x);
        if d.is_finite() && d != 0.0 {
            dp = d;
        }
        // Map from [−1, 1] to [0, 1].
        nodes.push(0.5 * (1.0 - x));
        weights.push(1.0 / ((1.0 - x * x) * dp * dp));
    }
    (nodes, weights)
}

/// `P_r(x)` and `P_r'(x)` by the three-term recurrence.
fn legendre(r: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if r == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=r {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let d = r as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let (x, w) = gauss_legendre(PADE_NODES);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        // ∫₀¹ t¹⁵ dt = 1/16 is exact for 8 nodes.
        let i: f64 = x.iter().zip(&w).map(|(t, w)| w * t.powi(15)).sum();
        assert!((i - 1.0 / 16.0).abs() < 1e-14, "{i}");
    }

    #[test]
    fn log_inverts_exp() {
        let a = DMatrix::from_row_slice(3, 3, &[-0.2, 1.5, 0.0, -1.5, -0.2, 0.3, 0.0, 0.0, -0.001]);
        let l = logm(&a.exp()).unwrap();
        assert!((l - a).norm() < 1e-12);
    }

    #[test]
    fn exp_inverts_log_of_a_badly_scaled_companion_matrix() {
        // Poles 0.9995, 0.98 ± 0.1j, 0.5 ± 0.6j, −0.3 ± 0.8j, 0.1, 0.01, augmented by a unit block as for the hold.
        let den = [
            1.0,
            -3.4695,
            5.223765,
            -5.2329265,
            4.599676348,
            -3.555219314,
            2.00280823794,
            -0.6173321400740001,
            0.0491668563616,
            -0.00043190306044,
        ];
        let n = den.len() - 1;
        let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
        for j in 0..n {
            m[(0, j)] = -den[j + 1];
        }
        for i in 1..n {
            m[(i, i - 1)] = 1.0;
        }
        m[(0, n)] = 1.0;
        m[(n, n)] = 1.0;
        let l = logm(&m).unwrap();
        let residual = (l.exp() - &m).norm() / m.norm();
        assert!(residual < 1e-13, "{residual:e}");
        assert!(l.row(n).iter().all(|v| v.abs() < 1e-14), "the last row of log [[Φ, Γ], [0, 1]] is zero");
    }
}
