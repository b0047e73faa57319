//! `NumericModel`: the model of a robot evaluated by recursions on numbers, never expanded into sums of terms — the
//! path `gen`, `params`, `graph`, `eval` and `robot_model!` take, with a cost polynomial in the number of joints.
//!
//! The Slotine–Li regressor over the standard parameters comes from a spatial Newton–Euler recursion in link
//! coordinates. With the spatial velocity `v_k = (ω, v_O)` of link frame `k` (from `q̇`), the reference velocity
//! `v_r,k` (from `q̇_r`) and the reference acceleration `a_r,k = X a_r,k−1 + S q̈_r + v_r,k × S q̇_k`, the body force
//! of link `k` is `f_k = I a_r,k + ½ [v ×* I v_r + I (v × v_r) + v_r ×* I v]` (the Christoffel-consistent form, see
//! the generator's `slotine_li_newton_euler`); `f_k` is linear in the 10
//! standard parameters of link `k`, so one recursion gives the 6 × 10 block of every link, and carrying the blocks
//! down the chain with `X*` and projecting on each joint's motion `S_i` gives the columns. `S` is constant in the
//! child link's coordinates: for a revolute joint with unit axis `u` through the point `c`, `S = (u, c × u)`; for a
//! prismatic one `S = (0, u)`. Gravity enters as the base acceleration `−g`. Cost per state: `O(n²)` with `n` joints.
//!
//! [`StandardModel`] is what the base-parameter reduction, the grouping and the parameter graph need of a model:
//! the standard regressor stacked over a set of states, for the description's geometry or other values of its
//! length symbols. [`SymbolicModel`](super::SymbolicModel) implements it by evaluating its expanded expressions,
//! [`NumericModel`] by the recursion, so the two cross-check each other.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::standard::{ModelError, StandardModel};
use crate::kinematics::symbolic::{SymbolTable, symbol_table};
use crate::kinematics::{joint_axis_in_parent, joint_transform};
use crate::robot::{JointGeometry, JointKind, ParameterKind, ParameterLayout, Robot};

/// The model of a robot evaluated numerically (see the module docs).
#[derive(Debug, Clone)]
pub struct NumericModel {
    /// The description.
    pub robot: Robot,
    /// The standard parameter vector's layout.
    pub layout: ParameterLayout,
    /// The description's standard parameter values.
    pub parameters: Vec<f64>,
    /// Geometric symbols and their values (the same table, in the same order, as the symbolic derivation's).
    pub symbols: SymbolTable,
    /// Per joint, the columns of its drive parameters `[IA, FV, FC, FO]` (looked up once, not at every state).
    drive_columns: Vec<[Option<usize>; 4]>,
}

/// One joint's fixed data in link coordinates: motion subspace `S = (s_w, s_v)`.
#[derive(Debug, Clone, Copy)]
struct Motion {
    s_w: Vector3<f64>,
    s_v: Vector3<f64>,
}

/// A spatial vector in link coordinates: angular (or moment) part, linear (or force) part.
type Spatial = (Vector3<f64>, Vector3<f64>);

fn cross_motion(a: &Spatial, b: &Spatial) -> Spatial {
    (a.0.cross(&b.0), a.0.cross(&b.1) + a.1.cross(&b.0))
}

fn cross_force(m: &Spatial, f: &Spatial) -> Spatial {
    (m.0.cross(&f.0) + m.1.cross(&f.1), m.0.cross(&f.1))
}

/// `I m` for standard parameters `p` (about the link-frame origin).
fn inertia_motion(p: &[f64; 10], m: &Spatial) -> Spatial {
    let i = Matrix3::new(p[0], p[1], p[2], p[1], p[3], p[4], p[2], p[4], p[5]);
    let h = Vector3::new(p[6], p[7], p[8]);
    (i * m.0 + h.cross(&m.1), m.1 * p[9] - h.cross(&m.0))
}

/// The unit parameter vector `e_l`.
fn unit(l: usize) -> [f64; 10] {
    let mut e = [0.0; 10];
    e[l] = 1.0;
    e
}

impl NumericModel {
    /// The model of `robot` (nothing is derived: this only checks the symbols and sets up the layout).
    pub fn new(robot: &Robot) -> Result<NumericModel, ModelError> {
        let layout = robot.parameter_layout();
        let parameters = layout.values(robot);
        let symbols = symbol_table(robot)?;
        let drive_columns = (0..robot.dof())
            .map(|joint| {
                [
                    ParameterKind::Armature { joint },
                    ParameterKind::Viscous { joint },
                    ParameterKind::Coulomb { joint },
                    ParameterKind::Offset { joint },
                ]
                .map(|kind| layout.index_of(kind))
            })
            .collect();
        Ok(NumericModel { robot: robot.clone(), layout, parameters, symbols, drive_columns })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// Names for printing: the geometric symbols and the standard parameters.
    pub fn names(&self) -> crate::expr::Names {
        super::standard::names_of(&self.symbols, &self.layout)
    }

    /// The description with the geometric symbols set to `values` (order of [`NumericModel::symbols`]).
    pub fn robot_with_symbols(&self, values: &[f64]) -> Robot {
        let mut robot = self.robot.clone();
        let value_of = |name: &Option<String>, old: f64| -> f64 {
            match name {
                Some(s) => self.symbols.names.iter().position(|n| n == s).map(|k| values[k]).unwrap_or(old),
                None => old,
            }
        };
        for joint in &mut robot.joints {
            if let JointGeometry::Dh { a, d, .. } = &mut joint.geometry {
                a.value = value_of(&a.symbol, a.value);
                d.value = value_of(&d.symbol, d.value);
            }
        }
        for g in &mut robot.gravity {
            g.value = value_of(&g.symbol, g.value);
        }
        robot
    }

    fn check(&self, name: &'static str, v: &[f64]) -> Result<(), ModelError> {
        super::standard::check_joint_vector(name, v, self.dof())
    }

    /// The Slotine–Li regressor `Y(q, q̇, q̇_r, q̈_r)` over the standard parameters: `n` rows of
    /// [`ParameterLayout::len`] columns, `Y π = H q̈_r + C(q, q̇) q̇_r + D + Ia q̈_r + Fv q̇_r + Fc sign(q̇_r) + Fo`.
    pub fn slotine_li_regressor(
        &self,
        q: &[f64],
        qd: &[f64],
        qrd: &[f64],
        qrdd: &[f64],
    ) -> Result<Vec<Vec<f64>>, ModelError> {
        for (name, v) in [("q", q), ("qd", qd), ("qrd", qrd), ("qrdd", qrdd)] {
            self.check(name, v)?;
        }
        let (n, p) = (self.dof(), self.layout.len());
        let mut out = vec![0.0; n * p];
        self.regressor_into(&self.robot, self.gravity(), [q, qd, qrd, qrdd], &mut out);
        Ok(out.chunks(p).map(<[f64]>::to_vec).collect())
    }

    /// The inverse dynamics `τ = Y(q, q̇, q̇, q̈) π` for standard parameters `params`.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], params: &[f64]) -> Result<Vec<f64>, ModelError> {
        self.check_params(params)?;
        let y = self.slotine_li_regressor(q, qd, qd, qdd)?;
        Ok(y.iter().map(|row| row.iter().zip(params).map(|(a, b)| a * b).sum()).collect())
    }

    /// `H(q)` (armature included when the model has it), row-major `n × n`: column `j` is `Y(q, 0, 0, e_j) π`
    /// without gravity and without the drive columns that do not multiply `q̈_r`.
    pub fn mass_matrix(&self, q: &[f64], params: &[f64]) -> Result<Vec<Vec<f64>>, ModelError> {
        self.check("q", q)?;
        let zeros = vec![0.0; self.dof()];
        self.unit_columns(q, &zeros, true, params)
    }

    /// The Coriolis/centripetal matrix `C(q, q̇)` in Christoffel form, row-major: column `j` is `Y(q, q̇, e_j, 0) π`
    /// without gravity and drive terms.
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64], params: &[f64]) -> Result<Vec<Vec<f64>>, ModelError> {
        self.check("q", q)?;
        self.check("qd", qd)?;
        self.unit_columns(q, qd, false, params)
    }

    /// Column `j` of `Y(q, q̇, e_j, 0) π` (`acceleration` false) or `Y(q, q̇, 0, e_j) π` (true), without gravity and
    /// with the drive parameters other than the armature left out.
    fn unit_columns(
        &self,
        q: &[f64],
        qd: &[f64],
        acceleration: bool,
        params: &[f64],
    ) -> Result<Vec<Vec<f64>>, ModelError> {
        self.check_params(params)?;
        let (n, p) = (self.dof(), self.layout.len());
        let rigid = self.without_friction(params);
        let zeros = vec![0.0; n];
        let mut out = vec![0.0; n * p];
        let mut m = vec![vec![0.0; n]; n];
        for j in 0..n {
            let mut e = zeros.clone();
            e[j] = 1.0;
            let (qrd, qrdd) = if acceleration { (&zeros, &e) } else { (&e, &zeros) };
            self.regressor_into(&self.robot, [0.0; 3], [q, qd, qrd, qrdd], &mut out);
            for i in 0..n {
                m[i][j] = out[i * p..(i + 1) * p].iter().zip(&rigid).map(|(a, b)| a * b).sum();
            }
        }
        Ok(m)
    }

    /// The gravity torques `D(q)` (no drive terms).
    pub fn gravity_torques(&self, q: &[f64], params: &[f64]) -> Result<Vec<f64>, ModelError> {
        self.check_params(params)?;
        self.check("q", q)?;
        let n = self.dof();
        let zeros = vec![0.0; n];
        let rigid = self.without_friction(params);
        let y = self.slotine_li_regressor(q, &zeros, &zeros, &zeros)?;
        Ok(y.iter().map(|row| row.iter().zip(&rigid).map(|(a, b)| a * b).sum()).collect())
    }

    fn check_params(&self, params: &[f64]) -> Result<(), ModelError> {
        if params.len() != self.layout.len() {
            return Err(ModelError::ParameterLength { got: params.len(), want: self.layout.len() });
        }
        Ok(())
    }

    /// The parameters with the drive terms that are not an armature set to zero.
    fn without_friction(&self, params: &[f64]) -> Vec<f64> {
        params
            .iter()
            .zip(&self.layout.parameters)
            .map(|(&v, p)| match p.kind {
                ParameterKind::Inertial { .. } | ParameterKind::Armature { .. } => v,
                _ => 0.0,
            })
            .collect()
    }

    /// The description's gravity vector (base frame).
    fn gravity(&self) -> [f64; 3] {
        self.robot.gravity.each_ref().map(|g| g.value)
    }

    /// [`StandardModel::stacked_regressor`], with the gravity vector `gravity` in place of the description's when
    /// given.
    pub(crate) fn stacked_regressor_with_gravity(
        &self,
        states: &[[Vec<f64>; 4]],
        symbols: Option<&[f64]>,
        gravity: Option<[f64; 3]>,
    ) -> Result<DMatrix<f64>, ModelError> {
        let robot = match symbols {
            Some(values) => std::borrow::Cow::Owned(self.robot_with_symbols(values)),
            None => std::borrow::Cow::Borrowed(&self.robot),
        };
        // Gravity entries named as symbols take their new values with the rest of the geometry.
        let gravity = gravity.unwrap_or_else(|| robot.gravity.each_ref().map(|g| g.value));
        let (n, p) = (self.dof(), self.layout.len());
        let mut w = DMatrix::<f64>::zeros(states.len() * n, p);
        let mut out = vec![0.0; n * p];
        for (s, [q, qd, qrd, qrdd]) in states.iter().enumerate() {
            for (name, v) in [("q", q), ("qd", qd), ("qrd", qrd), ("qrdd", qrdd)] {
                self.check(name, v)?;
            }
            self.regressor_into(&robot, gravity, [q, qd, qrd, qrdd], &mut out);
            for i in 0..n {
                for k in 0..p {
                    w[(s * n + i, k)] = out[i * p + k];
                }
            }
        }
        Ok(w)
    }
}

impl StandardModel for NumericModel {
    fn name(&self) -> &str {
        &self.robot.name
    }
    fn dof(&self) -> usize {
        self.robot.dof()
    }
    fn layout(&self) -> &ParameterLayout {
        &self.layout
    }
    fn parameters(&self) -> &[f64] {
        &self.parameters
    }
    fn symbols(&self) -> &SymbolTable {
        &self.symbols
    }
    fn stacked_regressor(&self, states: &[[Vec<f64>; 4]], symbols: Option<&[f64]>) -> Result<DMatrix<f64>, ModelError> {
        self.stacked_regressor_with_gravity(states, symbols, None)
    }
}

impl NumericModel {
    /// The regressor at one state `[q, q̇, q̇_r, q̈_r]` (checked) for the geometry of `robot` (this model's, or with
    /// other symbol values) and the gravity vector `g`, row-major `n × layout.len()`, written to `out`.
    fn regressor_into(&self, robot: &Robot, g: [f64; 3], [q, qd, qrd, qrdd]: [&[f64]; 4], out: &mut [f64]) {
        let n = robot.dof();
        let p = self.layout.len();
        out.iter_mut().for_each(|x| *x = 0.0);
        let zero = Vector3::zeros();
        let mut v: Spatial = (zero, zero);
        let mut vr: Spatial = (zero, zero);
        let mut ar: Spatial = (zero, -Vector3::from(g));
        let mut rotations = Vec::with_capacity(n);
        let mut translations = Vec::with_capacity(n);
        let mut motions = Vec::with_capacity(n);
        // blocks[k][l]: the body force of link k for π = e_l (link k's parameter l), in link-k coordinates.
        let mut blocks: Vec<[Spatial; 10]> = Vec::with_capacity(n);
        for k in 0..n {
            let t = joint_transform(robot, k, q[k]);
            let rot = Matrix3::from_fn(|r, c| t.rotation[r][c]);
            let pos = Vector3::from(t.translation);
            let rt = rot.transpose();
            let (axis, point) = joint_axis_in_parent(robot, k, q[k]);
            let u = rt * Vector3::from(axis);
            let c = rt * (Vector3::from(point) - pos);
            let kind = robot.joints[k].kind;
            let m = match kind {
                JointKind::Revolute => Motion { s_w: u, s_v: c.cross(&u) },
                JointKind::Prismatic => Motion { s_w: zero, s_v: u },
            };
            let back = |x: &Spatial| -> Spatial { (rt * x.0, rt * (x.1 + x.0.cross(&pos))) };
            let s_qd: Spatial = (m.s_w * qd[k], m.s_v * qd[k]);
            let vb = back(&v);
            v = (vb.0 + s_qd.0, vb.1 + s_qd.1);
            let vrb = back(&vr);
            vr = (vrb.0 + m.s_w * qrd[k], vrb.1 + m.s_v * qrd[k]);
            let arb = back(&ar);
            let bias = cross_motion(&vr, &s_qd);
            ar = (arb.0 + m.s_w * qrdd[k] + bias.0, arb.1 + m.s_v * qrdd[k] + bias.1);
            let vxvr = cross_motion(&v, &vr);
            let block: [Spatial; 10] = std::array::from_fn(|l| {
                let e = unit(l);
                let ia = inertia_motion(&e, &ar);
                let t1 = cross_force(&v, &inertia_motion(&e, &vr));
                let t2 = inertia_motion(&e, &vxvr);
                let t3 = cross_force(&vr, &inertia_motion(&e, &v));
                (ia.0 + (t1.0 + t2.0 + t3.0) * 0.5, ia.1 + (t1.1 + t2.1 + t3.1) * 0.5)
            });
            blocks.push(block);
            rotations.push(rot);
            translations.push(pos);
            motions.push(m);
        }
        // Carry each link's block down the chain, projecting on every joint on the way.
        for k in 0..n {
            let mut block = blocks[k];
            // The layout puts link k's parameters at 10 k .. 10 k + 10 (ParameterLayout::new).
            let cols: [usize; 10] = std::array::from_fn(|l| 10 * k + l);
            for i in (0..=k).rev() {
                let m = &motions[i];
                for l in 0..10 {
                    let (nm, f) = &block[l];
                    out[i * p + cols[l]] = m.s_w.dot(nm) + m.s_v.dot(f);
                }
                if i > 0 {
                    let (rot, pos) = (&rotations[i], &translations[i]);
                    for b in block.iter_mut() {
                        let rf = rot * b.1;
                        *b = (rot * b.0 + pos.cross(&rf), rf);
                    }
                }
            }
        }
        for (i, columns) in self.drive_columns.iter().enumerate() {
            let values = [qrdd[i], qrd[i], symdyn_model::sign(qrd[i]), 1.0];
            for (column, x) in columns.iter().zip(values) {
                if let Some(k) = column {
                    out[i * p + k] = x;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{SymbolicModel, rnea};
    use crate::robot::sampling::{random_state, seeded};

    /// The recursion's regressor equals the expanded Lagrangian regressor, and `Y(q, q̇, q̇, q̈) π` the independent
    /// Newton–Euler torque, on every built-in robot.
    #[test]
    fn regressor_equals_the_symbolic_one_and_rnea() {
        for name in robots::names() {
            let (robot, _) = Robot::load(name, None, None).unwrap();
            let numeric = NumericModel::new(&robot).unwrap();
            let symbolic = SymbolicModel::derive(&robot).unwrap();
            assert_eq!(numeric.symbols, symbolic.symbols, "{name}: symbol table");
            let mut rng = seeded(7);
            let states: Vec<[Vec<f64>; 4]> = (0..10).map(|_| random_state(&robot, &mut rng)).collect();
            let a = numeric.stacked_regressor(&states, None).unwrap();
            let b = symbolic.stacked_regressor(&states, None).unwrap();
            let scale = b.amax().max(1.0);
            let diff = (&a - &b).amax();
            assert!(diff <= 1e-11 * scale, "{name}: regressor differs by {diff:e} (scale {scale})");
            for [q, qd, _, qdd] in &states {
                let tau = numeric.inverse_dynamics(q, qd, qdd, &numeric.parameters).unwrap();
                let want = rnea::inverse_dynamics(&robot, q, qd, qdd).unwrap();
                for (g, w) in tau.iter().zip(&want) {
                    assert!((g - w).abs() <= 1e-10 * (1.0 + w.abs()), "{name}: tau {g} vs rnea {w}");
                }
                let h = numeric.mass_matrix(q, &numeric.parameters).unwrap();
                let hs = symbolic.mass_matrix(q, &symbolic.parameters).unwrap();
                let c = numeric.coriolis_matrix(q, qd, &numeric.parameters).unwrap();
                let cs = symbolic.coriolis_matrix(q, qd, &symbolic.parameters).unwrap();
                for i in 0..robot.dof() {
                    for j in 0..robot.dof() {
                        assert!((h[i][j] - hs[i][j]).abs() <= 1e-10 * (1.0 + hs[i][j].abs()), "{name}: H");
                        assert!((c[i][j] - cs[i][j]).abs() <= 1e-10 * (1.0 + cs[i][j].abs()), "{name}: C");
                    }
                }
            }
        }
    }
}
