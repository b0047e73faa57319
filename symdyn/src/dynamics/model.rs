//! `SymbolicModel`: the derived model of one robot — inertia, Christoffel and gravity terms and the Slotine–Li
//! regressor — with evaluation at a state.

use std::time::Instant;

use super::lagrange::{christoffel_terms, gravity_terms, inertia_terms, packed_index};
use super::regressor::slotine_li_regressor;
use super::standard::{ModelError, StandardModel, check_joint_vector, names_of};
use crate::expr::{Env, LinExpr, Names, VarKind};
use crate::kinematics::{self, SymbolTable};
use crate::robot::{JointKind, ParameterKind, ParameterLayout, Robot};
use symdyn_model::sign;

/// The symbolic dynamic model of a robot, linear in its standard parameters.
///
/// `τ = H(q) q̈ + C(q, q̇) q̇ + D(q) + Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo`, `H = [D_ij]` (armature on the diagonal),
/// `C_ij = Σ_k D_ijk q̇_k`, `D = [D_i]`, and `Y(q, q̇, q̇_r, q̈_r) π` the Slotine–Li form.
#[derive(Debug, Clone)]
pub struct SymbolicModel {
    /// Robot name.
    pub name: String,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// The standard parameter vector's layout.
    pub layout: ParameterLayout,
    /// The description's standard parameter values.
    pub parameters: Vec<f64>,
    /// Geometric symbols and their values.
    pub symbols: SymbolTable,
    /// `D_ij`, packed upper triangle ([`packed_index`]).
    pub inertia: Vec<LinExpr>,
    /// `D_ijk`, `[i][packed_index(n, j, k)]` for `j ≤ k` (`D_ikj = D_ijk`).
    pub christoffel: Vec<Vec<LinExpr>>,
    /// `D_i`.
    pub gravity: Vec<LinExpr>,
    /// Rows of the Slotine–Li regressor `Y` over the standard parameters.
    pub regressor: Vec<LinExpr>,
}

/// Time spent in each stage of a derivation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DerivationTimings {
    /// Transforms and partial velocities.
    pub kinematics: f64,
    /// `D_ij`.
    pub inertia: f64,
    /// `D_ijk`.
    pub christoffel: f64,
    /// `D_i`.
    pub gravity: f64,
    /// `Y`.
    pub regressor: f64,
}

impl SymbolicModel {
    /// Derives the model of `robot`.
    pub fn derive(robot: &Robot) -> Result<SymbolicModel, ModelError> {
        Self::derive_timed(robot).map(|(m, _)| m)
    }

    /// Derives the model and reports the time (s) of each stage.
    pub fn derive_timed(robot: &Robot) -> Result<(SymbolicModel, DerivationTimings), ModelError> {
        let mut timings = DerivationTimings::default();
        let mut clock = Instant::now();
        let mut lap = |slot: &mut f64| {
            *slot = clock.elapsed().as_secs_f64();
            clock = Instant::now();
        };
        let layout = robot.parameter_layout();
        let kin = kinematics::symbolic::derive(robot)?;
        lap(&mut timings.kinematics);
        let inertia = inertia_terms(&kin, &layout);
        lap(&mut timings.inertia);
        let christoffel = christoffel_terms(&inertia, robot.dof());
        lap(&mut timings.christoffel);
        let gravity = gravity_terms(&kin);
        lap(&mut timings.gravity);
        let regressor = slotine_li_regressor(&inertia, &christoffel, &gravity, &layout);
        lap(&mut timings.regressor);
        let parameters = layout.values(robot);
        Ok((
            SymbolicModel {
                name: robot.name.clone(),
                kinds: kin.kinds.clone(),
                layout,
                parameters,
                symbols: kin.symbols,
                inertia,
                christoffel,
                gravity,
                regressor,
            },
            timings,
        ))
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.kinds.len()
    }

    /// Names for printing: the geometric symbols and the standard parameters.
    pub fn names(&self) -> Names {
        names_of(&self.symbols, &self.layout)
    }

    /// `D_ij`.
    pub fn inertia_term(&self, i: usize, j: usize) -> &LinExpr {
        &self.inertia[packed_index(self.dof(), i, j)]
    }

    /// `D_ijk`.
    pub fn christoffel_term(&self, i: usize, j: usize, k: usize) -> &LinExpr {
        &self.christoffel[i][packed_index(self.dof(), j, k)]
    }

    fn check(&self, name: &'static str, v: &[f64]) -> Result<(), ModelError> {
        check_joint_vector(name, v, self.dof())
    }

    fn check_params(&self, params: &[f64]) -> Result<(), ModelError> {
        if params.len() != self.layout.len() {
            return Err(ModelError::ParameterLength { got: params.len(), want: self.layout.len() });
        }
        Ok(())
    }

    /// The evaluation environment of a state: elementary functions of `q`, the velocities `qd`, the reference
    /// velocity and acceleration (`qrd`, `qrdd`; pass `qd`, `qdd` for the inverse dynamics), and the signs of `qrd`.
    pub fn env(&self, q: &[f64], qd: &[f64], qrd: &[f64], qrdd: &[f64]) -> Result<Env, ModelError> {
        self.check("q", q)?;
        self.check("qd", qd)?;
        self.check("qrd", qrd)?;
        self.check("qrdd", qrdd)?;
        let mut env = Env::new();
        env.set(VarKind::Sin, &q.iter().map(|x| x.sin()).collect::<Vec<_>>())
            .set(VarKind::Cos, &q.iter().map(|x| x.cos()).collect::<Vec<_>>())
            .set(VarKind::Q, q)
            .set(VarKind::Qd, qd)
            .set(VarKind::Qrd, qrd)
            .set(VarKind::Qrdd, qrdd)
            .set(VarKind::Qdd, qrdd)
            .set(VarKind::Sign, &qrd.iter().map(|&x| sign(x)).collect::<Vec<_>>())
            .set(VarKind::Symbol, &self.symbols.values);
        Ok(env)
    }

    /// `H(q)` (armature included when the model has it), row-major `n × n`.
    pub fn mass_matrix(&self, q: &[f64], params: &[f64]) -> Result<Vec<Vec<f64>>, ModelError> {
        self.check_params(params)?;
        let zeros = vec![0.0; self.dof()];
        let env = self.env(q, &zeros, &zeros, &zeros)?;
        let n = self.dof();
        let mut h = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in i..n {
                let x = self.inertia_term(i, j).eval(&env, params);
                h[i][j] = x;
                h[j][i] = x;
            }
        }
        Ok(h)
    }

    /// `Ḣ(q, q̇)`, row-major.
    pub fn mass_matrix_derivative(&self, q: &[f64], qd: &[f64], params: &[f64]) -> Result<Vec<Vec<f64>>, ModelError> {
        self.check_params(params)?;
        let zeros = vec![0.0; self.dof()];
        let env = self.env(q, qd, &zeros, &zeros)?;
        let n = self.dof();
        let mut h = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in i..n {
                let x = (0..n).map(|k| self.inertia_term(i, j).d_dq(k).eval(&env, params) * qd[k]).sum();
                h[i][j] = x;
                h[j][i] = x;
            }
        }
        Ok(h)
    }

    /// The Coriolis/centripetal matrix `C(q, q̇)` in Christoffel form, row-major.
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64], params: &[f64]) -> Result<Vec<Vec<f64>>, ModelError> {
        self.check_params(params)?;
        let zeros = vec![0.0; self.dof()];
        let env = self.env(q, qd, &zeros, &zeros)?;
        let n = self.dof();
        let mut c = vec![vec![0.0; n]; n];
        for (i, row) in c.iter_mut().enumerate() {
            for j in 0..n {
                for k in 0..n {
                    if qd[k] != 0.0 {
                        row[j] += self.christoffel_term(i, j, k).eval(&env, params) * qd[k];
                    }
                }
            }
        }
        Ok(c)
    }

    /// The gravity torques `D(q)`.
    pub fn gravity_torques(&self, q: &[f64], params: &[f64]) -> Result<Vec<f64>, ModelError> {
        self.check_params(params)?;
        let zeros = vec![0.0; self.dof()];
        let env = self.env(q, &zeros, &zeros, &zeros)?;
        Ok(self.gravity.iter().map(|d| d.eval(&env, params)).collect())
    }

    /// The inverse dynamics `τ(q, q̇, q̈)` with the drive terms the model carries.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], params: &[f64]) -> Result<Vec<f64>, ModelError> {
        self.check_params(params)?;
        let env = self.env(q, qd, qd, qdd)?;
        Ok(self.regressor.iter().map(|row| row.eval(&env, params)).collect())
    }

    /// The Slotine–Li regressor `Y(q, q̇, q̇_r, q̈_r)`, `n` rows of [`ParameterLayout::len`] columns.
    pub fn slotine_li_regressor(
        &self,
        q: &[f64],
        qd: &[f64],
        qrd: &[f64],
        qrdd: &[f64],
    ) -> Result<Vec<Vec<f64>>, ModelError> {
        let env = self.env(q, qd, qrd, qrdd)?;
        let p = self.layout.len();
        Ok(self
            .regressor
            .iter()
            .map(|row| {
                let mut y = vec![0.0; p];
                row.eval_columns(&env, &mut y);
                y
            })
            .collect())
    }

    /// The parameter values with every drive term set to zero (the rigid-body model).
    pub fn rigid_body_parameters(&self, params: &[f64]) -> Vec<f64> {
        params
            .iter()
            .zip(&self.layout.parameters)
            .map(|(&v, p)| if matches!(p.kind, ParameterKind::Inertial { .. }) { v } else { 0.0 })
            .collect()
    }
}

impl StandardModel for SymbolicModel {
    fn name(&self) -> &str {
        &self.name
    }
    fn dof(&self) -> usize {
        self.kinds.len()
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
    fn stacked_regressor(
        &self,
        states: &[[Vec<f64>; 4]],
        symbols: Option<&[f64]>,
    ) -> Result<nalgebra::DMatrix<f64>, ModelError> {
        let (n, p) = (self.dof(), self.layout.len());
        let mut w = nalgebra::DMatrix::<f64>::zeros(states.len() * n, p);
        let mut row = vec![0.0; p];
        for (s, [q, qd, qrd, qrdd]) in states.iter().enumerate() {
            let mut env = self.env(q, qd, qrd, qrdd)?;
            if let Some(values) = symbols {
                env.set(VarKind::Symbol, values);
            }
            for (i, expr) in self.regressor.iter().enumerate() {
                row.fill(0.0);
                expr.eval_columns(&env, &mut row);
                for (k, &x) in row.iter().enumerate() {
                    w[(s * n + i, k)] = x;
                }
            }
        }
        Ok(w)
    }
}
