//! Small dense linear algebra for the multistep and payload procedures, on nalgebra: least squares by Householder
//! QR, a weighted minimum-norm correction and null spaces by singular value decomposition (of the matrix itself, not
//! of its Gram matrix, which would square its condition). The matrices are a few dozen rows and columns; nothing
//! here runs in a control loop.

use nalgebra::{DMatrix, DVector, Dyn, SVD};

/// A row-major dense matrix.
pub(crate) type Matrix = Vec<Vec<f64>>;

/// Relative size below which a pivot of the QR factor counts as zero (a rank-deficient least-squares problem).
const RANK_TOLERANCE: f64 = 1e-10;

/// Relative size below which an eigenvalue of the Gram matrix `K W² Kᵀ` counts as zero in [`weighted_minimum_norm`].
const PSEUDO_INVERSE_TOLERANCE: f64 = 1e-12;

/// Relative size below which an eigenvalue of `KᵀK` counts as zero in [`null_space`].
const NULL_SPACE_TOLERANCE: f64 = 1e-10;

/// Iterations of the singular value decomposition before it is given up.
const MAX_ITERATIONS: usize = 10_000;

/// The singular value decomposition's test for a converged zero: nalgebra's default (5 ε); with ε alone it ends on
/// some matrices with singular vectors accurate to 1e-8 only.
const SVD_EPSILON: f64 = 5.0 * f64::EPSILON;

/// The nalgebra matrix of the row-major `m` with `cols` columns (missing entries of a short row are 0).
fn to_dmatrix(m: &Matrix, cols: usize) -> DMatrix<f64> {
    DMatrix::from_fn(m.len(), cols, |i, j| m[i].get(j).copied().unwrap_or(0.0))
}

/// The row-major matrix of `m`.
fn from_dmatrix(m: &DMatrix<f64>) -> Matrix {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// Solves `min ‖X A − Z‖` column by column (`X`: m × n with m ≥ n and full column rank, `Z`: m × p) by Householder
/// QR of the column-scaled `X`; `None` when `X` is rank-deficient (a pivot below `1e-10` of the largest) or the
/// sizes do not fit.
pub(crate) fn least_squares(x: &Matrix, z: &Matrix) -> Option<Matrix> {
    let (m, n) = (x.len(), x.first().map_or(0, Vec::len));
    let p = z.first().map_or(0, Vec::len);
    if m < n || z.len() != m {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    let mut a = to_dmatrix(x, n);
    // Column scaling: the regressor's columns differ by orders of magnitude (gravity against inertia terms).
    let scale: Vec<f64> = a
        .column_iter()
        .map(|c| {
            let norm = c.norm();
            if norm > 0.0 { 1.0 / norm } else { 1.0 }
        })
        .collect();
    for (mut column, s) in a.column_iter_mut().zip(&scale) {
        column *= *s;
    }
    let qr = a.qr();
    let r = qr.r();
    let largest = r.diagonal().iter().fold(0.0_f64, |l, d| l.max(d.abs()));
    if r.diagonal().iter().any(|d| d.abs() <= RANK_TOLERANCE * largest) {
        return None;
    }
    let mut b = to_dmatrix(z, p);
    qr.q_tr_mul(&mut b);
    let mut solution = r.solve_upper_triangular(&b.rows(0, n))?;
    for (k, mut row) in solution.row_iter_mut().enumerate() {
        row *= scale[k];
    }
    Some(from_dmatrix(&solution))
}

/// The singular value decomposition of `m`, with `U` and `Vᵀ`; `None` where an entry is not finite or it does not
/// converge.
fn svd(m: DMatrix<f64>) -> Option<SVD<f64, Dyn, Dyn>> {
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    SVD::try_new_unordered(m, true, true, SVD_EPSILON, MAX_ITERATIONS)
}

/// The minimum-norm solution of `K x = r` in the metric `Σ (x_i / w_i)²` (`K`: k × n): `x = W (K W)⁺ r`, with
/// singular values of `K W` below `1e-6` of the largest dropped (the eigenvalues of `K W² Kᵀ` below `1e-12` of the
/// largest), so that a rank-deficient `K` gives the least-squares solution of minimum norm; every entry `NaN` where
/// an input is not finite or the sizes do not fit.
pub(crate) fn weighted_minimum_norm(k: &Matrix, r: &[f64], w: &[f64]) -> Vec<f64> {
    let n = w.len();
    let nan = || vec![f64::NAN; n];
    if r.len() != k.len() || r.iter().any(|v| !v.is_finite()) {
        return nan();
    }
    let mut kw = to_dmatrix(k, n);
    for (mut column, w) in kw.column_iter_mut().zip(w) {
        column *= *w;
    }
    let Some(decomposition) = svd(kw) else {
        return nan();
    };
    let largest = decomposition.singular_values.iter().fold(0.0_f64, |m, v| m.max(*v));
    let tolerance = PSEUDO_INVERSE_TOLERANCE.sqrt() * largest;
    match decomposition.solve(&DVector::from_column_slice(r), tolerance) {
        Ok(y) => y.iter().zip(w).map(|(y, w)| y * w).collect(),
        Err(_) => nan(),
    }
}

/// The rank of `K` (k × `cols`) and an orthonormal basis of its null space: the eigenvectors of `KᵀK` whose
/// eigenvalues are below `1e-10` of the largest (the right singular vectors of `K` with singular values below
/// `1e-5` of the largest, and those beyond its rows); rank 0 and the whole space where `K` is not finite.
pub(crate) fn null_space(k: &Matrix, cols: usize) -> (usize, Matrix) {
    let whole = || (0..cols).map(|i| (0..cols).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
    // Zero rows up to `cols` give all `cols` right singular vectors.
    let rows = k.len().max(cols);
    let padded = DMatrix::from_fn(rows, cols, |i, j| k.get(i).and_then(|row| row.get(j)).copied().unwrap_or(0.0));
    let Some(decomposition) = svd(padded) else {
        return (0, whole());
    };
    let Some(v_t) = decomposition.v_t else {
        return (0, whole());
    };
    let largest = decomposition.singular_values.iter().fold(0.0_f64, |m, v| m.max(*v));
    let tolerance = NULL_SPACE_TOLERANCE.sqrt() * largest;
    let mut rank = 0;
    let mut null = Vec::new();
    for (value, vector) in decomposition.singular_values.iter().zip(v_t.row_iter()) {
        if *value > tolerance {
            rank += 1;
        } else {
            null.push(vector.iter().copied().collect());
        }
    }
    (rank, null)
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    fn random(rows: usize, cols: usize, rng: &mut ChaCha8Rng) -> Matrix {
        (0..rows).map(|_| (0..cols).map(|_| rng.random_range(-1.0..=1.0)).collect()).collect()
    }

    fn largest_difference(a: &Matrix, b: &Matrix) -> f64 {
        a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn least_squares_solves_the_normal_equations() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut x = random(40, 6, &mut rng);
        // Columns of very different sizes, as in a regressor.
        for row in &mut x {
            row[2] *= 1e3;
            row[4] *= 1e-3;
        }
        let z = random(40, 3, &mut rng);
        let got = least_squares(&x, &z).expect("full column rank");
        // Independently: (XᵀX) A = Xᵀ Z by LU.
        let (xm, zm) = (to_dmatrix(&x, 6), to_dmatrix(&z, 3));
        let want = (xm.transpose() * &xm).lu().solve(&(xm.transpose() * zm)).expect("invertible");
        let want = from_dmatrix(&want);
        for (g, w) in got.iter().flatten().zip(want.iter().flatten()) {
            assert!((g - w).abs() <= 1e-8 * w.abs().max(1e-3), "got {got:?}\nwant {want:?}");
        }
    }

    #[test]
    fn least_squares_refuses_rank_deficiency_and_bad_sizes() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut x = random(10, 3, &mut rng);
        for row in &mut x {
            row[2] = 2.0 * row[0] - row[1];
        }
        let z = random(10, 2, &mut rng);
        assert_eq!(least_squares(&x, &z), None, "a dependent column");
        assert_eq!(least_squares(&random(2, 3, &mut rng), &random(2, 1, &mut rng)), None, "fewer rows than columns");
        assert_eq!(least_squares(&random(4, 3, &mut rng), &random(5, 1, &mut rng)), None, "rows of X and Z differ");
        assert_eq!(least_squares(&vec![vec![0.0; 2]; 3], &random(3, 1, &mut rng)), None, "zero matrix");
    }

    #[test]
    fn the_null_space_is_orthonormal_annihilated_and_complements_the_rank() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        // Rank 4 of 10 columns in 6 rows (two rows combinations of the others), and 3 rows of 10.
        let mut k = random(6, 10, &mut rng);
        k[4] = k[0].iter().zip(&k[1]).map(|(a, b)| 2.0 * a - b).collect();
        k[5] = k[2].iter().zip(&k[3]).map(|(a, b)| a + 1e3 * b).collect();
        for (k, rank) in [(k, 4), (random(3, 10, &mut rng), 3)] {
            let (got, null) = null_space(&k, 10);
            assert_eq!((got, null.len()), (rank, 10 - rank));
            let (km, v) = (to_dmatrix(&k, 10), to_dmatrix(&null, 10).transpose());
            let annihilated = &km * &v;
            assert!(annihilated.amax() < 1e-12 * km.amax(), "K N = {annihilated}");
            let orthonormal = v.transpose() * &v - DMatrix::identity(10 - rank, 10 - rank);
            assert!(orthonormal.amax() < 1e-12, "NᵀN − 1 = {orthonormal}");
        }
        let (rank, null) = null_space(&vec![vec![f64::NAN; 10]], 10);
        assert_eq!((rank, null.len()), (0, 10), "not finite: nothing is determined");
    }

    #[test]
    fn the_weighted_minimum_norm_solution_solves_and_is_smallest() {
        let mut rng = ChaCha8Rng::seed_from_u64(10);
        let k = random(4, 9, &mut rng);
        let r: Vec<f64> = (0..4).map(|_| rng.random_range(-1.0..=1.0)).collect();
        let w: Vec<f64> = (0..9).map(|_| rng.random_range(0.1..=3.0)).collect();
        let x = weighted_minimum_norm(&k, &r, &w);
        let (km, xv) = (to_dmatrix(&k, 9), DVector::from_vec(x.clone()));
        let solves = &km * &xv - DVector::from_vec(r.clone());
        assert!(solves.amax() < 1e-12, "K x − r = {solves}");
        // Independently: x = W² Kᵀ (K W² Kᵀ)⁻¹ r by LU.
        let w2 = DMatrix::from_diagonal(&DVector::from_iterator(9, w.iter().map(|w| w * w)));
        let y = (&km * &w2 * km.transpose()).lu().solve(&DVector::from_vec(r.clone())).expect("full row rank");
        let want = w2 * km.transpose() * y;
        assert!((&xv - &want).amax() < 1e-12, "got {xv}, want {want}");
        // A repeated row (rank deficiency) leaves the solution as it is.
        let mut doubled = k.clone();
        doubled.push(k[0].clone());
        let mut r2 = r.clone();
        r2.push(r[0]);
        let again = weighted_minimum_norm(&doubled, &r2, &w);
        assert!(largest_difference(&vec![again], &vec![x.clone()]) < 1e-10);
        // An inconsistent repeat: least squares fits the mean of the two right-hand sides.
        r2[4] = r[0] + 0.5;
        let mut mean = r.clone();
        mean[0] += 0.25;
        let fitted = weighted_minimum_norm(&doubled, &r2, &w);
        let want = weighted_minimum_norm(&k, &mean, &w);
        assert!(largest_difference(&vec![fitted.clone()], &vec![want.clone()]) < 1e-10, "{fitted:?} vs {want:?}");
        assert!(weighted_minimum_norm(&k, &[f64::NAN, 0.0, 0.0, 0.0], &w).iter().all(|v| v.is_nan()));
    }
}
