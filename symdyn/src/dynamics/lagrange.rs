//! The Lagrangian model in parameter-linear form: inertia terms `D_ij(q)`, Christoffel terms `D_ijk(q)` and gravity
//! terms `D_i(q)`, each a [`LinExpr`] over the standard parameters.
//!
//! With the partial velocities of [`kinematics`](crate::kinematics) (`J_ω`, `J_v` of link frame `s` in its own
//! coordinates) and the link's standard parameters about its frame origin (`I_O`, `m c`, `m`):
//!
//! - `D_ij = Σ_s  J_ωiᵀ I_O J_ωj + m c · (J_vi × J_ωj + J_vj × J_ωi) + m J_vi · J_vj`  (+ armature on the diagonal);
//! - `D_ijk = ½ (∂D_ij/∂q_k + ∂D_ik/∂q_j − ∂D_jk/∂q_i)` (Christoffel symbols of the first kind, so that with
//!   `C_ij = Σ_k D_ijk q̇_k` the matrix `Ḣ − 2C` is skew-symmetric);
//! - `D_i = −Σ_s  m (g_s · J_vi) + m c · (g_s × J_ωi)`, `g_s` the gravity vector in frame `s` (the derivative of
//!   the potential energy `−Σ_s g · (m p_s + R_s m c)`).

use crate::expr::LinExpr;
use crate::kinematics::Kinematics;
use crate::kinematics::symbolic::{add3, cross, dot};
use crate::robot::{ParameterKind, ParameterLayout};

use crate::expr::Poly;

/// Index of `(i, j)`, `i ≤ j`, in a packed upper triangle of an `n × n` symmetric matrix (row-major).
pub fn packed_index(n: usize, i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    i * n - i * (i + 1) / 2 + j
}

/// The inertia matrix `H = [D_ij]` as a packed upper triangle (see [`packed_index`]), armature included when the
/// layout has it.
pub fn inertia_terms(kin: &Kinematics, layout: &ParameterLayout) -> Vec<LinExpr> {
    let n = kin.kinds.len();
    let mut h = vec![LinExpr::zero(); n * (n + 1) / 2];
    for s in 0..n {
        let base = 10 * s;
        let (w, v) = (&kin.omega[s], &kin.velocity[s]);
        for i in 0..=s {
            for j in i..=s {
                let (wi, wj, vi, vj) = (&w[i], &w[j], &v[i], &v[j]);
                let sym = |a: usize, b: usize| {
                    if a == b { wi[a].mul(&wj[a]) } else { wi[a].mul(&wj[b]).add(&wi[b].mul(&wj[a])) }
                };
                let first = add3(&cross(vi, wj), &cross(vj, wi));
                let [mx, my, mz] = first;
                let cols = [
                    (base, sym(0, 0)),
                    (base + 1, sym(0, 1)),
                    (base + 2, sym(0, 2)),
                    (base + 3, sym(1, 1)),
                    (base + 4, sym(1, 2)),
                    (base + 5, sym(2, 2)),
                    (base + 6, mx),
                    (base + 7, my),
                    (base + 8, mz),
                    (base + 9, dot(vi, vj)),
                ];
                let k = packed_index(n, i, j);
                h[k] = h[k].add(&LinExpr::from_columns(cols));
            }
        }
    }
    for i in 0..n {
        if let Some(p) = layout.index_of(ParameterKind::Armature { joint: i }) {
            let k = packed_index(n, i, i);
            h[k] = h[k].add(&LinExpr::param_times(p, Poly::one()));
        }
    }
    h
}

/// The Christoffel terms `D_ijk` for all `i` and `j ≤ k`, indexed `[i][packed_index(n, j, k)]`.
pub fn christoffel_terms(h: &[LinExpr], n: usize) -> Vec<Vec<LinExpr>> {
    // dh[packed(i,j)][k] = ∂D_ij/∂q_k
    let dh: Vec<Vec<LinExpr>> = h.iter().map(|hij| (0..n).map(|k| hij.d_dq(k)).collect()).collect();
    let d = |i: usize, j: usize, k: usize| &dh[packed_index(n, i, j)][k];
    (0..n)
        .map(|i| {
            let mut row = vec![LinExpr::zero(); n * (n + 1) / 2];
            for j in 0..n {
                for k in j..n {
                    row[packed_index(n, j, k)] = d(i, j, k).add(d(i, k, j)).sub(d(j, k, i)).scale(0.5);
                }
            }
            row
        })
        .collect()
}

/// One Christoffel term `D_ijk = ½ (∂D_ij/∂q_k + ∂D_ik/∂q_j − ∂D_jk/∂q_i)` of the packed inertia matrix `h` of an
/// `n`-joint robot, computed on its own: the same value as `christoffel_terms(h, n)[i][packed_index(n, j, k)]`,
/// without holding the derivative of every `D_ij` at once (which takes `n` times the memory of `h`).
pub fn christoffel_term(h: &[LinExpr], n: usize, i: usize, j: usize, k: usize) -> LinExpr {
    let d = |a: usize, b: usize, c: usize| h[packed_index(n, a, b)].d_dq(c);
    d(i, j, k).add(&d(i, k, j)).sub(&d(j, k, i)).scale(0.5)
}

/// The gravity terms `D_i`.
pub fn gravity_terms(kin: &Kinematics) -> Vec<LinExpr> {
    let n = kin.kinds.len();
    (0..n)
        .map(|i| {
            let mut di = LinExpr::zero();
            for s in i..n {
                let g = &kin.gravity[s];
                let gxw = cross(g, &kin.omega[s][i]);
                let base = 10 * s;
                let [gx, gy, gz] = gxw;
                let cols = [(base + 6, gx), (base + 7, gy), (base + 8, gz), (base + 9, dot(g, &kin.velocity[s][i]))];
                di = di.sub(&LinExpr::from_columns(cols));
            }
            di
        })
        .collect()
}
