//! Small dense linear algebra for the multistep and payload procedures: least squares by Householder QR, a
//! weighted minimum-norm correction, and a symmetric eigen-decomposition (cyclic Jacobi) for pseudo-inverses. The
//! matrices are a few dozen rows and columns; nothing here runs in a control loop.

// Dense kernels index rows and columns in lockstep; iterator chains would hide the algebra.
#![allow(clippy::needless_range_loop)]

/// A row-major dense matrix.
pub(crate) type Matrix = Vec<Vec<f64>>;

/// Solves `min ‖X A − Z‖` column by column (`X`: m × n with m ≥ n and full column rank, `Z`: m × p) by Householder
/// QR of the column-scaled `X`; `None` when `X` is rank-deficient (a pivot below `1e-10` of the largest).
pub(crate) fn least_squares(x: &Matrix, z: &Matrix) -> Option<Matrix> {
    let (m, n) = (x.len(), x.first().map_or(0, Vec::len));
    let p = z.first().map_or(0, Vec::len);
    if m < n || z.len() != m {
        return None;
    }
    // Column scaling: the regressor's columns differ by orders of magnitude (gravity against inertia terms).
    let scale: Vec<f64> = (0..n)
        .map(|c| {
            let norm = x.iter().map(|r| r[c] * r[c]).sum::<f64>().sqrt();
            if norm > 0.0 { 1.0 / norm } else { 1.0 }
        })
        .collect();
    let mut a: Matrix = x.iter().map(|r| r.iter().zip(&scale).map(|(v, s)| v * s).collect()).collect();
    let mut b = z.clone();
    let mut diagonal = vec![0.0; n];
    for k in 0..n {
        let norm = (k..m).map(|i| a[i][k] * a[i][k]).sum::<f64>().sqrt();
        if norm == 0.0 {
            return None;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (k..m).map(|i| a[i][k]).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv > 0.0 {
            for c in k..n {
                let dot: f64 = (k..m).map(|i| v[i - k] * a[i][c]).sum::<f64>() * 2.0 / vv;
                for i in k..m {
                    a[i][c] -= dot * v[i - k];
                }
            }
            for c in 0..p {
                let dot: f64 = (k..m).map(|i| v[i - k] * b[i][c]).sum::<f64>() * 2.0 / vv;
                for i in k..m {
                    b[i][c] -= dot * v[i - k];
                }
            }
        }
        diagonal[k] = a[k][k];
    }
    let largest = diagonal.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    if diagonal.iter().any(|d| d.abs() <= 1e-10 * largest) {
        return None;
    }
    let mut out = vec![vec![0.0; p]; n];
    for c in 0..p {
        for k in (0..n).rev() {
            let sum: f64 = ((k + 1)..n).map(|j| a[k][j] * out[j][c]).sum();
            out[k][c] = (b[k][c] - sum) / a[k][k];
        }
    }
    for (k, row) in out.iter_mut().enumerate() {
        for v in row.iter_mut() {
            *v *= scale[k];
        }
    }
    Some(out)
}

/// Eigenvalues and eigenvectors (columns of the returned matrix) of a symmetric matrix, by cyclic Jacobi rotations.
pub(crate) fn symmetric_eigen(s: &Matrix) -> (Vec<f64>, Matrix) {
    let n = s.len();
    let mut a = s.clone();
    let mut v: Matrix = (0..n).map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
    for _ in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let total: f64 = a.iter().flatten().map(|x| x * x).sum();
        if off <= 1e-30 * total.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in (p + 1)..n {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k][p], v[k][q]);
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    ((0..n).map(|i| a[i][i]).collect(), v)
}

/// The minimum-norm solution of `K x = r` in the metric `Σ (x_i / w_i)²` (`K`: k × n), through the
/// eigen-decomposition of `K W² Kᵀ` with eigenvalues below `1e-12` of the largest dropped (so that a
/// rank-deficient `K` gives the least-squares solution of minimum norm).
pub(crate) fn weighted_minimum_norm(k: &Matrix, r: &[f64], w: &[f64]) -> Vec<f64> {
    let rows = k.len();
    let n = w.len();
    let kw: Matrix = k.iter().map(|row| row.iter().zip(w).map(|(a, w)| a * w * w).collect()).collect();
    let gram: Matrix =
        (0..rows).map(|i| (0..rows).map(|j| (0..n).map(|c| kw[i][c] * k[j][c]).sum()).collect()).collect();
    let (values, vectors) = symmetric_eigen(&gram);
    let largest = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // y = (K W² Kᵀ)⁺ r, then x = W² Kᵀ y.
    let mut y = vec![0.0; rows];
    for (e, value) in values.iter().enumerate() {
        if *value > 1e-12 * largest {
            let proj: f64 = (0..rows).map(|i| vectors[i][e] * r[i]).sum::<f64>() / value;
            for i in 0..rows {
                y[i] += proj * vectors[i][e];
            }
        }
    }
    (0..n).map(|c| (0..rows).map(|i| kw[i][c] * y[i]).sum()).collect()
}
