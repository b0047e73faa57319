//! Polynomials with real coefficients: roots (companion-matrix eigenvalues polished by Newton steps), evaluation,
//! and the polynomial of given roots.
//!
//! Coefficients are given **highest power first** throughout: `[c₀, c₁, …, c_n]` is `c₀ xⁿ + c₁ xⁿ⁻¹ + … + c_n`.

use nalgebra::{Complex, DMatrix, Schur};

/// Newton steps tried per root after the eigenvalue solution.
const POLISH_STEPS: usize = 4;

/// The roots of the real polynomial `c₀ xⁿ + c₁ xⁿ⁻¹ + … + c_n` (`coeffs_highest_first = [c₀, …, c_n]`).
///
/// Leading zero coefficients are dropped (they lower the degree), so the result has one root per degree of the
/// remaining polynomial; an empty, all-zero or constant polynomial has none. Trailing zero coefficients give roots
/// exactly at `0`.
///
/// The method: eigenvalues of the balanced companion matrix (real Schur form), then a few Newton steps on the
/// polynomial itself, each kept only if it lowers `|p(x)|` and moves the root by less than half the distance to its
/// nearest neighbour (so a cluster is never merged). Should the Schur iteration not converge, Aberth's simultaneous
/// iteration is used instead.
///
/// **Order and form of the result:** real roots have an imaginary part of exactly `0.0`; complex roots come in
/// exactly conjugate pairs. The roots are sorted by descending modulus, then descending real part, then descending
/// imaginary part — so of a conjugate pair the one with positive imaginary part comes first.
///
/// Non-finite coefficients (or a leading coefficient so small that the others overflow when divided by it) give
/// roots that are all NaN (one per degree).
pub fn roots(coeffs_highest_first: &[f64]) -> Vec<Complex<f64>> {
    let first = coeffs_highest_first.iter().position(|&c| c != 0.0);
    let Some(first) = first else { return Vec::new() };
    let c = &coeffs_highest_first[first..];
    let degree = c.len() - 1;
    if c.iter().any(|v| !v.is_finite()) {
        return vec![Complex::new(f64::NAN, f64::NAN); degree];
    }
    // Exact roots at the origin.
    let nonzero_end = c.iter().rposition(|&v| v != 0.0).map_or(0, |i| i + 1);
    let at_origin = c.len() - nonzero_end;
    let lead = c[0];
    let monic: Vec<f64> = c[..nonzero_end].iter().map(|v| v / lead).collect();
    if monic.iter().any(|v| !v.is_finite()) {
        return vec![Complex::new(f64::NAN, f64::NAN); degree];
    }
    let mut out = nonzero_roots(&monic);
    out.extend(std::iter::repeat_n(Complex::new(0.0, 0.0), at_origin));
    sort_roots(&mut out);
    out
}

/// Sorts roots by descending modulus, then descending real part, then descending imaginary part.
pub(crate) fn sort_roots(r: &mut [Complex<f64>]) {
    r.sort_by(|x, y| y.norm().total_cmp(&x.norm()).then(y.re.total_cmp(&x.re)).then(y.im.total_cmp(&x.im)));
}

/// Roots of a monic polynomial (highest first, leading 1) whose constant term is not zero.
fn nonzero_roots(p: &[f64]) -> Vec<Complex<f64>> {
    let n = p.len() - 1;
    match n {
        0 => Vec::new(),
        1 => vec![Complex::new(-p[1], 0.0)],
        2 => quadratic(p[1], p[2]),
        _ => {
            let initial = companion_eigenvalues(p).unwrap_or_else(|| aberth(p));
            polish(p, initial)
        }
    }
}

/// Roots of `x² + b x + c` without cancellation.
fn quadratic(b: f64, c: f64) -> Vec<Complex<f64>> {
    let h = -0.5 * b;
    let disc = h * h - c;
    if disc >= 0.0 {
        // `q` is not 0: `disc ≥ 0` with `h = 0` means `c < 0` (`c ≠ 0` here), so `disc > 0`.
        let q = h + h.signum() * disc.sqrt();
        vec![Complex::new(q, 0.0), Complex::new(c / q, 0.0)]
    } else {
        let w = (-disc).sqrt();
        vec![Complex::new(h, w), Complex::new(h, -w)]
    }
}

/// Eigenvalues of the balanced companion matrix of the monic polynomial `p`, `None` if the Schur iteration fails.
fn companion_eigenvalues(p: &[f64]) -> Option<Vec<Complex<f64>>> {
    let n = p.len() - 1;
    let mut m = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        m[(0, j)] = -p[j + 1];
    }
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    balance(&mut m);
    let schur = Schur::try_new(m, f64::EPSILON, 1000 * n)?;
    let ev = schur.complex_eigenvalues();
    let ev: Vec<Complex<f64>> = ev.iter().copied().collect();
    ev.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(ev)
}

/// Balances `m` in place by a diagonal similarity `m ← D⁻¹ m D` with powers of two (Parlett–Reinsch, 1-norms)
/// and returns the diagonal of `D`. At most 100 sweeps, and rows or columns whose norms are zero or not finite are
/// left alone, so it always terminates.
pub(crate) fn balance(m: &mut DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut d = vec![1.0; n];
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let mut f = 1.0;
            let mut cc = c;
            let mut rr = r;
            while cc < rr / 2.0 && f < 1e150 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 && f > 1e-150 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * (c + r) {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    m[(j, i)] *= f;
                    m[(i, j)] /= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}

/// `p(z)` and `p'(z)` by Horner's scheme (`p` highest first).
fn horner(p: &[f64], z: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    let mut v = Complex::new(0.0, 0.0);
    let mut d = Complex::new(0.0, 0.0);
    for &c in p {
        d = d * z + v;
        v = v * z + c;
    }
    (v, d)
}

/// Newton polishing of root estimates, keeping real roots real and conjugate pairs exactly conjugate.
fn polish(p: &[f64], initial: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    // Work on the real roots and the upper half-plane members of the pairs.
    let reals: Vec<f64> = initial.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
    let uppers: Vec<Complex<f64>> = initial.iter().filter(|z| z.im > 0.0).copied().collect();
    let lowers = initial.iter().filter(|z| z.im < 0.0).count();
    if lowers != uppers.len() {
        // Not conjugate-symmetric (can only come from the fallback): polish each as it is.
        let mut r = initial;
        for i in 0..r.len() {
            let others: Vec<Complex<f64>> = r.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, z)| *z).collect();
            r[i] = polish_one(p, r[i], &others);
        }
        return r;
    }
    let mut all: Vec<Complex<f64>> = reals.iter().map(|&x| Complex::new(x, 0.0)).collect();
    for z in &uppers {
        all.push(*z);
        all.push(z.conj());
    }
    let mut out = Vec::with_capacity(all.len());
    for (i, &z) in all.iter().enumerate() {
        if z.im < 0.0 {
            continue;
        }
        let others: Vec<Complex<f64>> = all.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, w)| *w).collect();
        let mut polished = polish_one(p, z, &others);
        if z.im == 0.0 {
            polished.im = 0.0;
            out.push(polished);
        } else if polished.im > 0.0 {
            out.push(polished);
            out.push(polished.conj());
        } else {
            out.push(z);
            out.push(z.conj());
        }
    }
    out
}

/// A few guarded Newton steps from `z`; `others` are the other roots' estimates.
fn polish_one(p: &[f64], z: Complex<f64>, others: &[Complex<f64>]) -> Complex<f64> {
    let real = z.im == 0.0;
    let gap = others.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min);
    let mut z = z;
    let (mut v, mut d) = horner(p, z);
    for _ in 0..POLISH_STEPS {
        if v.norm() == 0.0 || d.norm() == 0.0 {
            break;
        }
        let mut step = v / d;
        if real {
            step.im = 0.0;
        }
        let trial = z - step;
        let (tv, td) = horner(p, trial);
        let better = tv.norm() < v.norm();
        if !better || (trial - z).norm() > 0.5 * gap {
            break;
        }
        z = trial;
        v = tv;
        d = td;
    }
    z
}

/// Aberth–Ehrlich simultaneous iteration for the monic polynomial `p` (fallback when the Schur form fails).
fn aberth(p: &[f64]) -> Vec<Complex<f64>> {
    let n = p.len() - 1;
    // Cauchy bound on the root moduli, and initial points spread on a circle of about the geometric-mean modulus.
    let radius = p[n].abs().powf(1.0 / n as f64).max(f64::MIN_POSITIVE);
    let bound = 1.0 + p[1..].iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let r0 = radius.min(bound);
    let mut z: Vec<Complex<f64>> = (0..n)
        .map(|k| Complex::from_polar(r0, 2.0 * std::f64::consts::PI * (k as f64 + 0.25) / n as f64 + 0.4))
        .collect();
    for _ in 0..500 {
        let mut moved = 0.0_f64;
        for i in 0..n {
            let (v, d) = horner(p, z[i]);
            if v.norm() == 0.0 {
                continue;
            }
            let ratio = v / d;
            let sum: Complex<f64> = (0..n).filter(|&j| j != i).map(|j| Complex::new(1.0, 0.0) / (z[i] - z[j])).sum();
            let w = ratio / (Complex::new(1.0, 0.0) - ratio * sum);
            if w.re.is_finite() && w.im.is_finite() {
                z[i] -= w;
                moved = moved.max(w.norm() / z[i].norm().max(f64::MIN_POSITIVE));
            }
        }
        if moved < 1e-15 {
            break;
        }
    }
    // Clean up: nearly real roots become real.
    for w in &mut z {
        if w.im.abs() <= 1e-12 * w.norm() {
            w.im = 0.0;
        }
    }
    z
}

/// The value of the real polynomial `p` (highest first) at the complex point `z`.
pub fn polyval(coeffs_highest_first: &[f64], z: Complex<f64>) -> Complex<f64> {
    horner(coeffs_highest_first, z).0
}

/// The monic real polynomial (highest first, leading `1.0`) with the given roots.
///
/// Real roots (imaginary part exactly `0.0`) give the factor `x − r`; every root with positive imaginary part gives,
/// together with its conjugate, the real factor `x² − 2 Re z · x + |z|²`; roots with negative imaginary part are
/// taken to be those conjugates and ignored. The output of [`roots`] satisfies this convention.
pub fn poly_from_roots(r: &[Complex<f64>]) -> Vec<f64> {
    let mut p = vec![1.0];
    for z in r {
        if z.im == 0.0 {
            p = poly_mul(&p, &[1.0, -z.re]);
        } else if z.im > 0.0 {
            p = poly_mul(&p, &[1.0, -2.0 * z.re, z.norm_sqr()]);
        }
    }
    p
}

/// The product of two polynomials (highest first).
pub(crate) fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    if p.is_empty() || q.is_empty() {
        return Vec::new();
    }
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}
