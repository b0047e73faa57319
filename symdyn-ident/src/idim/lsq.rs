//! Least squares by Householder QR, never by the normal equations: the stacked system is reduced block by block to
//! a triangular factor `R` of its column-scaled, row-weighted form, from which every fit on a subset of the columns,
//! the covariances and the singular values follow.

use nalgebra::{DMatrix, DVector};

use super::regressor::Observation;

/// Rows per block of the reduction (the block is copied column-major into a scratch buffer).
const BLOCK: usize = 512;

/// The triangular factor of `Wₛ = diag(w) W diag(1/scale)` and the reduced right-hand side:
/// `‖Wₛ x − y_w‖² = ‖R x − qty‖² + rss` for every `x`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Factor {
    /// Columns.
    pub p: usize,
    /// `R`, `p × p` upper triangular, row-major.
    pub r: Vec<f64>,
    /// The first `p` entries of `Qᵀ y_w`.
    pub qty: Vec<f64>,
    /// The residual sum of squares no choice of parameters can remove.
    pub rss: f64,
    /// `‖y_w‖²`.
    pub yy: f64,
    /// The column scale: the weighted column norms (1 for a zero column).
    pub scale: Vec<f64>,
    /// Rows of the stacked system.
    pub rows: usize,
}

/// Householder reduction of rows, block by block, to an upper triangular `R` and the reduced right-hand side.
struct Triangularizer {
    p: usize,
    r: Vec<f64>,
    qty: Vec<f64>,
    /// The part of `‖y‖²` no parameters can explain.
    rss: f64,
    /// Scratch: a block of rows, column-major, `BLOCK × (p + 1)` (the last column is `y`).
    block: Vec<f64>,
    /// Rows in the block.
    filled: usize,
}

impl Triangularizer {
    fn new(p: usize) -> Triangularizer {
        Triangularizer {
            p,
            r: vec![0.0; p * p],
            qty: vec![0.0; p],
            rss: 0.0,
            block: vec![0.0; BLOCK * (p + 1)],
            filled: 0,
        }
    }

    /// Adds one row `a` with right-hand side `y`.
    fn push(&mut self, a: impl Iterator<Item = f64>, y: f64) {
        let i = self.filled;
        for (c, v) in a.enumerate() {
            self.block[c * BLOCK + i] = v;
        }
        self.block[self.p * BLOCK + i] = y;
        self.filled += 1;
        if self.filled == BLOCK {
            self.reduce();
        }
    }

    /// Folds the block into `R`: for each column a Householder reflection of `R`'s diagonal entry and the block's
    /// column (the entries of `R` below the diagonal are zero), applied to the columns to its right.
    fn reduce(&mut self) {
        let (p, m, mr) = (self.p, BLOCK, self.filled);
        let a = &mut self.block;
        for k in 0..p {
            let (head, tail) = a.split_at_mut((k + 1) * m);
            let col = &mut head[k * m..k * m + mr];
            let s: f64 = col.iter().map(|v| v * v).sum();
            if s == 0.0 {
                continue;
            }
            let x0 = self.r[k * p + k];
            let norm = (x0 * x0 + s).sqrt();
            let alpha = if x0 >= 0.0 { -norm } else { norm };
            let v0 = x0 - alpha;
            let vtv = v0 * v0 + s;
            for j in k + 1..=p {
                let other = &mut tail[(j - k - 1) * m..(j - k - 1) * m + mr];
                let rkj = if j < p { self.r[k * p + j] } else { self.qty[k] };
                let dot = v0 * rkj + col.iter().zip(other.iter()).map(|(u, v)| u * v).sum::<f64>();
                let f = 2.0 * dot / vtv;
                let updated = rkj - f * v0;
                if j < p {
                    self.r[k * p + j] = updated;
                } else {
                    self.qty[k] = updated;
                }
                for (o, u) in other.iter_mut().zip(col.iter()) {
                    *o -= f * u;
                }
            }
            self.r[k * p + k] = alpha;
            col.iter_mut().for_each(|v| *v = 0.0);
        }
        self.rss += a[p * m..p * m + mr].iter().map(|v| v * v).sum::<f64>();
        self.filled = 0;
    }

    fn finish(mut self) -> (Vec<f64>, Vec<f64>, f64) {
        if self.filled > 0 {
            self.reduce();
        }
        (self.r, self.qty, self.rss)
    }
}

/// The triangular factor of each joint's rows of the stacked system (columns scaled by their unweighted norms
/// `s0`): one pass over the data, after which any per-joint weighting is a small reduction of the stacked
/// factors, and each joint's residual for any parameters is `‖R_j s0 θ − qty_j‖² + rss_j`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointFactors {
    p: usize,
    s0: Vec<f64>,
    r: Vec<Vec<f64>>,
    qty: Vec<Vec<f64>>,
    rss: Vec<f64>,
    yy: Vec<f64>,
    rows: usize,
}

impl JointFactors {
    /// Reduces the rows of `obs`, joint by joint.
    pub fn new(obs: &Observation) -> JointFactors {
        let p = obs.columns;
        let joints = obs.joints.max(1);
        let mut sums = vec![0.0; p];
        for row in obs.w.chunks_exact(p.max(1)) {
            for (s, v) in sums.iter_mut().zip(row) {
                *s += v * v;
            }
        }
        let s0: Vec<f64> = sums.into_iter().map(|s| if s > 0.0 { s.sqrt() } else { 1.0 }).collect();
        let mut reducers: Vec<Triangularizer> = (0..joints).map(|_| Triangularizer::new(p)).collect();
        let mut yy = vec![0.0; joints];
        for (g, row) in obs.w.chunks_exact(p.max(1)).enumerate() {
            let j = g % joints;
            let y = obs.y[g];
            yy[j] += y * y;
            reducers[j].push(row.iter().zip(&s0).map(|(v, s)| v / s), y);
        }
        let (mut r, mut qty, mut rss) = (Vec::new(), Vec::new(), Vec::new());
        for t in reducers {
            let (rj, qj, sj) = t.finish();
            r.push(rj);
            qty.push(qj);
            rss.push(sj);
        }
        JointFactors { p, s0, r, qty, rss, yy, rows: obs.rows() }
    }

    /// The factor of `diag(w) W diag(1/scale)`, `w` per joint and `scale` the weighted column norms.
    pub fn combine(&self, joint_weight: &[f64]) -> Factor {
        let p = self.p;
        let mut s1 = vec![0.0; p];
        for (rj, w) in self.r.iter().zip(joint_weight) {
            for row in rj.chunks_exact(p.max(1)) {
                for (s, v) in s1.iter_mut().zip(row) {
                    *s += (w * v).powi(2);
                }
            }
        }
        let s1: Vec<f64> = s1.into_iter().map(|s| if s > 0.0 { s.sqrt() } else { 1.0 }).collect();
        let mut t = Triangularizer::new(p);
        let mut rss = 0.0;
        let mut yy = 0.0;
        for (j, w) in joint_weight.iter().enumerate().take(self.r.len()) {
            for i in 0..p {
                let row = &self.r[j][i * p..(i + 1) * p];
                t.push(row.iter().zip(&s1).map(|(v, s)| w * v / s), w * self.qty[j][i]);
            }
            rss += w * w * self.rss[j];
            yy += w * w * self.yy[j];
        }
        let (r, qty, rest) = t.finish();
        let scale = self.s0.iter().zip(&s1).map(|(a, b)| a * b).collect();
        Factor { p, r, qty, rss: rss + rest, yy, scale, rows: self.rows }
    }

    /// Each joint's residual sum of squares `‖y_j − W_j θ‖²` for parameters `theta`.
    pub fn joint_residuals(&self, theta: &[f64]) -> Vec<f64> {
        let p = self.p;
        let x: Vec<f64> = theta.iter().zip(&self.s0).map(|(t, s)| t * s).collect();
        (0..self.r.len())
            .map(|j| {
                let fit: f64 = (0..p)
                    .map(|i| {
                        let row = &self.r[j][i * p..(i + 1) * p];
                        (row.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>() - self.qty[j][i]).powi(2)
                    })
                    .sum();
                fit + self.rss[j]
            })
            .collect()
    }
}

/// Reduces `diag(w) W diag(1/scale) x ≈ diag(w) y` to its triangular factor, `scale` the weighted column norms.
pub(crate) fn factor(obs: &Observation, joint_weight: &[f64]) -> Factor {
    JointFactors::new(obs).combine(joint_weight)
}

/// A least-squares fit on a subset of the columns, in scaled coordinates.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SubsetFit {
    /// The columns fitted.
    pub columns: Vec<usize>,
    /// The scaled parameters `x = scale · θ` of those columns.
    pub x: DVector<f64>,
    /// `(Rₛᵀ Rₛ)⁻¹`: the covariance of `x` for unit noise variance.
    pub unit_covariance: DMatrix<f64>,
    /// The weighted residual sum of squares.
    pub rss: f64,
}

/// The most sweeps the singular value decomposition of [`Factor::singular`] is given.
pub const SVD_ITERATIONS: usize = 10_000;

impl Factor {
    /// `R` as a matrix.
    pub fn r_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.p, self.p, &self.r)
    }

    /// The singular values of the column-scaled weighted system (descending) and its right singular vectors (as
    /// the columns of a `p × p` matrix).
    ///
    /// The decomposition is given at most [`SVD_ITERATIONS`] sweeps (nalgebra's default never gives up, and some
    /// badly scaled records made it spin forever); when it does not converge, every singular value is reported as
    /// 0, so that the caller refuses the system as not identifiable instead of waiting.
    pub fn singular(&self) -> (Vec<f64>, DMatrix<f64>) {
        let Some(svd) = self.r_matrix().try_svd(false, true, 5.0 * f64::EPSILON, SVD_ITERATIONS) else {
            return (vec![0.0; self.p], DMatrix::identity(self.p, self.p));
        };
        let v = svd.v_t.map(|vt| vt.transpose()).unwrap_or_else(|| DMatrix::identity(self.p, self.p));
        let mut order: Vec<usize> = (0..self.p).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let values = order.iter().map(|&i| svd.singular_values[i]).collect();
        let mut sorted = DMatrix::zeros(self.p, self.p);
        for (to, &from) in order.iter().enumerate() {
            sorted.set_column(to, &v.column(from));
        }
        (values, sorted)
    }

    /// The least-squares fit on `columns` (must have full column rank: the caller checks the singular values).
    pub fn fit(&self, columns: &[usize]) -> SubsetFit {
        let s = columns.len();
        let mut rs = DMatrix::zeros(self.p, s);
        for (c, &i) in columns.iter().enumerate() {
            for row in 0..self.p {
                rs[(row, c)] = self.r[row * self.p + i];
            }
        }
        let qr = rs.qr();
        let mut c = DVector::from_column_slice(&self.qty);
        qr.q_tr_mul(&mut c);
        let r = qr.r();
        let top = c.rows(0, s).into_owned();
        let x = r.solve_upper_triangular(&top).unwrap_or_else(|| DVector::zeros(s));
        let rinv = r.solve_upper_triangular(&DMatrix::identity(s, s)).unwrap_or_else(|| DMatrix::zeros(s, s));
        let unit_covariance = &rinv * rinv.transpose();
        let rest: f64 = c.rows(s, self.p - s).iter().map(|v| v * v).sum();
        SubsetFit { columns: columns.to_vec(), x, unit_covariance, rss: self.rss + rest }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocked_householder_matches_a_dense_solution() {
        // 1300 rows (three blocks) of 2 joints × 3 columns with different weights per joint.
        let joints = 2;
        let p = 3;
        let rows = 1300;
        let mut w = Vec::new();
        let mut y = Vec::new();
        let truth = [1.5, -0.25, 4.0];
        for g in 0..rows {
            let t = g as f64 * 0.01;
            let row = [t.sin(), (1.0 + t).cos() * 3.0, if g % 2 == 0 { 1.0 } else { t }];
            let noise = 0.01 * ((g * 7919) % 13) as f64 - 0.06;
            y.push(row.iter().zip(&truth).map(|(a, b)| a * b).sum::<f64>() + noise);
            w.extend_from_slice(&row);
        }
        let obs = Observation { columns: p, joints, w: w.clone(), y: y.clone() };
        let weights = [1.0, 3.0];
        let f = factor(&obs, &weights);
        let fit = f.fit(&[0, 1, 2]);
        // Dense reference: nalgebra's QR on the weighted system.
        let mut a = DMatrix::zeros(rows, p);
        let mut b = DVector::zeros(rows);
        for g in 0..rows {
            for c in 0..p {
                a[(g, c)] = weights[g % joints] * w[g * p + c];
            }
            b[g] = weights[g % joints] * y[g];
        }
        let qr = a.clone().qr();
        let mut qtb = b.clone();
        qr.q_tr_mul(&mut qtb);
        let theta = qr.r().solve_upper_triangular(&qtb.rows(0, p).into_owned()).expect("full rank");
        for c in 0..p {
            let got = fit.x[c] / f.scale[c];
            assert!((got - theta[c]).abs() < 1e-10 * theta[c].abs().max(1.0), "θ{c}: got {got}, want {}", theta[c]);
        }
        let residual = (&a * &theta - &b).norm_squared();
        assert!((fit.rss - residual).abs() < 1e-9 * residual, "rss: got {}, want {residual}", fit.rss);
        assert!((f.yy - b.norm_squared()).abs() < 1e-9 * f.yy, "‖y‖²");
    }
}
