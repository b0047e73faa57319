//! The stacked observation matrix: the model's base regressor `Y_b(q, q̇, q̇, q̈)` at every sample with the friction
//! columns the model lacks, and the stacked torques.

use symdyn_model::RobotModel;

use super::preprocess::Prepared;

/// Friction terms added per joint where the model's base parameters lack them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrictionTerms {
    /// Viscous friction `FVj · q̇_j`.
    pub viscous: bool,
    /// Coulomb friction `FCj · sign(q̇_j)`.
    pub coulomb: bool,
    /// A constant torque offset `FOj` (drive or sensor offset).
    pub offset: bool,
}

impl Default for FrictionTerms {
    /// All three.
    fn default() -> FrictionTerms {
        FrictionTerms { viscous: true, coulomb: true, offset: true }
    }
}

impl FrictionTerms {
    /// No friction columns added.
    pub fn none() -> FrictionTerms {
        FrictionTerms { viscous: false, coulomb: false, offset: false }
    }
}

/// A kind of friction column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FrictionKind {
    /// `q̇_j` (parameter `FVj`).
    Viscous,
    /// `sign(q̇_j)` (parameter `FCj`).
    Coulomb,
    /// `1` (parameter `FOj`).
    Offset,
}

impl FrictionKind {
    /// The parameter name prefix: `FV`, `FC` or `FO`.
    pub fn prefix(self) -> &'static str {
        match self {
            FrictionKind::Viscous => "FV",
            FrictionKind::Coulomb => "FC",
            FrictionKind::Offset => "FO",
        }
    }

    /// The column's value at joint velocity `qd`.
    pub fn value(self, qd: f64) -> f64 {
        match self {
            FrictionKind::Viscous => qd,
            FrictionKind::Coulomb => symdyn_model::sign(qd),
            FrictionKind::Offset => 1.0,
        }
    }
}

/// The identified parameters: the model's `B` base parameters, then the added friction parameters.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// The robot's name.
    pub robot: String,
    /// Parameter names: the base parameter names, then `FVj`, `FCj`, `FOj` for the added columns.
    pub names: Vec<String>,
    /// The number of base parameters `B` (the first `B` names).
    pub base: usize,
    /// The added friction columns: (joint index from 0, kind), in the order of `names[base..]`.
    pub extra: Vec<(usize, FrictionKind)>,
}

impl Layout {
    /// The parameters of `model` plus, for each joint, the friction terms of `friction` whose parameter (`FVj`,
    /// `FCj`, `FOj`, `j` from 1) is not a base parameter of the model.
    pub fn new<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, friction: &FrictionTerms) -> Layout {
        let base = model.base_parameter_names();
        let mut names: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        let mut extra = Vec::new();
        for j in 0..N {
            let kinds = [
                (friction.viscous, FrictionKind::Viscous),
                (friction.coulomb, FrictionKind::Coulomb),
                (friction.offset, FrictionKind::Offset),
            ];
            for (wanted, kind) in kinds {
                let name = format!("{}{}", kind.prefix(), j + 1);
                if wanted && !base.contains(&name.as_str()) {
                    names.push(name);
                    extra.push((j, kind));
                }
            }
        }
        Layout { robot: model.name().to_string(), names, base: B, extra }
    }

    /// The number of parameters.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when there are no parameters.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The rows of one sample: `out` (length `N·len()`, row-major, row `j` = joint `j`) receives the base regressor
    /// `Y_b(q, q̇, q̇, q̈)` and the friction columns.
    pub fn rows<M: RobotModel<N, B>, const N: usize, const B: usize>(
        &self,
        model: &M,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
        out: &mut [f64],
    ) {
        let p = self.len();
        let y = model.slotine_li_regressor(q, qd, qd, qdd);
        out.iter_mut().for_each(|v| *v = 0.0);
        for (j, row) in y.iter().enumerate() {
            out[j * p..j * p + B].copy_from_slice(row);
        }
        for (c, &(j, kind)) in self.extra.iter().enumerate() {
            out[j * p + B + c] = kind.value(qd[j]);
        }
    }

    /// The torques predicted by parameters `theta` (in the order of [`Layout::names`]) at one sample.
    pub fn torque<M: RobotModel<N, B>, const N: usize, const B: usize>(
        &self,
        model: &M,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
        theta: &[f64],
    ) -> [f64; N] {
        let beta: [f64; B] = std::array::from_fn(|i| theta[i]);
        let mut tau = model.inverse_dynamics(q, qd, qdd, &beta);
        for (c, &(j, kind)) in self.extra.iter().enumerate() {
            tau[j] += theta[B + c] * kind.value(qd[j]);
        }
        tau
    }
}

/// The stacked system `W θ = y`: for every sample its `joints` rows, row `k·joints + j` the torque of joint `j` at
/// sample `k`.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Parameters per row (columns of `W`).
    pub columns: usize,
    /// Rows per sample (the joints).
    pub joints: usize,
    /// `W`, row-major.
    pub w: Vec<f64>,
    /// `y`, the stacked torques.
    pub y: Vec<f64>,
}

impl Observation {
    /// The stacked base regressor with the friction columns of `layout`, and the torques, at the kept samples of
    /// `prepared` — both through the parallel filter ([`Prepared::parallel_filter`]).
    pub fn build<M: RobotModel<N, B>, const N: usize, const B: usize>(
        model: &M,
        layout: &Layout,
        prepared: &Prepared<N>,
    ) -> Observation {
        let p = layout.len();
        let w = prepared.parallel_filter(N * p, |k, out| {
            layout.rows(model, &prepared.q[k], &prepared.qd[k], &prepared.qdd[k], out)
        });
        let y = prepared.parallel_filter(N, |k, out| out.copy_from_slice(&prepared.tau[k]));
        Observation { columns: p, joints: N, w, y }
    }

    /// The number of rows.
    pub fn rows(&self) -> usize {
        self.y.len()
    }

    /// `other`'s rows after these (the same parameters and joints): the system of two runs together.
    pub fn append(&mut self, other: &Observation) {
        debug_assert_eq!((self.columns, self.joints), (other.columns, other.joints));
        self.w.extend_from_slice(&other.w);
        self.y.extend_from_slice(&other.y);
    }

    /// The number of samples (rows / joints).
    pub fn samples(&self) -> usize {
        self.y.len() / self.joints.max(1)
    }

    /// `W θ`.
    pub fn predict(&self, theta: &[f64]) -> Vec<f64> {
        self.w.chunks_exact(self.columns).map(|row| row.iter().zip(theta).map(|(a, b)| a * b).sum()).collect()
    }
}
