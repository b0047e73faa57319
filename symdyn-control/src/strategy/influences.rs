//! The numeric parameter graph: which joint torques each base parameter acts on, through which kind of term, and
//! which motion phases excite it — computed from the Slotine–Li regressor alone at seeded random states.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::PhaseMask;
use crate::{RobotModel, TermKind};

/// How one base parameter enters the joint torques.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterInfluence {
    /// The base parameter's name.
    pub name: String,
    /// Joints (0-based, ascending) whose torque the parameter acts on, through any term.
    pub joints: Vec<usize>,
    /// Joints it acts on through acceleration terms (`H q̈` and the armature), with `q̇ = 0`.
    pub inertia_joints: Vec<usize>,
    /// Joints it acts on through velocity terms (Coriolis, centripetal, friction) at constant velocity.
    pub velocity_joints: Vec<usize>,
    /// Joints it acts on at rest (gravity, constant offsets).
    pub gravity_joints: Vec<usize>,
    /// The motion phases in which it acts along a reference: the union of [`TermKind::phases`] over the kinds of
    /// term it acts through (acceleration for inertia terms, both moving phases for velocity terms, every phase for
    /// gravity terms) — the rule the engine's parameter graph uses too.
    pub phases: PhaseMask,
    /// Root-mean-square of the parameter's regressor column per joint over the sampled states (all terms together).
    pub rms: Vec<f64>,
    /// The outermost joint it acts on (0-based), i.e. the link it belongs to in the backward order; `None` when it
    /// acts on no joint at all.
    pub link: Option<usize>,
}

/// The parameter graph of a model (one entry per base parameter, in the model's order).
#[derive(Debug, Clone, PartialEq)]
pub struct Influences {
    /// The model's joint names.
    pub joint_names: Vec<String>,
    /// One entry per base parameter.
    pub parameters: Vec<ParameterInfluence>,
}

impl Influences {
    /// The base-parameter names, in the model's order.
    pub fn parameter_names(&self) -> Vec<&str> {
        self.parameters.iter().map(|p| p.name.as_str()).collect()
    }
    /// The entry of a base parameter by name.
    pub fn get(&self, name: &str) -> Option<&ParameterInfluence> {
        self.parameters.iter().find(|p| p.name == name)
    }
}

/// Number of random states the graph is evaluated at.
const SAMPLES: usize = 24;
/// A regressor entry counts as acting when its magnitude exceeds this fraction of the column's largest entry (and an
/// absolute floor); the generated regressors have exact structural zeros, so this only guards against round-off.
const RELATIVE_TOLERANCE: f64 = 1e-9;
const ABSOLUTE_TOLERANCE: f64 = 1e-12;

/// Computes the parameter graph of `model` from its regressor alone, at `SAMPLES` random states drawn with `seed`
/// inside the position limits (`[−π, π]` where a limit is not finite) and the velocity limits (1 where missing).
///
/// Per base parameter: the inertia part is `Y(q, 0, 0, q̈_r) − Y(q, 0, 0, 0)` (acceleration phase); the velocity
/// part is `Y(q, q̇, q̇, 0) − Y(q, 0, 0, 0)` (Coriolis, centripetal and friction terms: constant-velocity phase); the
/// gravity part is `Y(q, 0, 0, 0)` (present in every phase, standstill included).
pub fn influences_from_model<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, seed: u64) -> Influences {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let limits = model.position_limits();
    let velocity_limits = model.velocity_limits();
    // Per kind (inertia, velocity, gravity): largest magnitude per joint and parameter; and the sum of squares.
    let mut peak = [[[0.0_f64; B]; N]; 3];
    let mut square_sum = [[0.0_f64; B]; N];
    let zero = [0.0; N];
    for _ in 0..SAMPLES {
        let q: [f64; N] = std::array::from_fn(|j| {
            let [lo, hi] = limits[j];
            let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo < hi {
                (lo, hi)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            rng.random_range(lo..=hi)
        });
        let speed = |j: usize| {
            let v = velocity_limits[j];
            if v.is_finite() && v > 0.0 { v } else { 1.0 }
        };
        let qd: [f64; N] = std::array::from_fn(|j| signed_away_from_zero(&mut rng) * speed(j));
        let qdd: [f64; N] = std::array::from_fn(|j| signed_away_from_zero(&mut rng) * 2.0 * speed(j));
        let gravity = model.slotine_li_regressor(&q, &zero, &zero, &zero);
        let inertia = model.slotine_li_regressor(&q, &zero, &zero, &qdd);
        let velocity = model.slotine_li_regressor(&q, &qd, &qd, &zero);
        let full = model.slotine_li_regressor(&q, &qd, &qd, &qdd);
        for j in 0..N {
            for i in 0..B {
                let g = gravity[j][i];
                for (kind, value) in [inertia[j][i] - g, velocity[j][i] - g, g].into_iter().enumerate() {
                    peak[kind][j][i] = peak[kind][j][i].max(value.abs());
                }
                square_sum[j][i] += full[j][i] * full[j][i];
            }
        }
    }
    let names = model.base_parameter_names();
    let parameters = (0..B)
        .map(|i| {
            let column_peak =
                (0..3).flat_map(|k| (0..N).map(move |j| (k, j))).map(|(k, j)| peak[k][j][i]).fold(0.0, f64::max);
            let threshold = ABSOLUTE_TOLERANCE.max(RELATIVE_TOLERANCE * column_peak);
            let acting = |kind: usize| (0..N).filter(|&j| peak[kind][j][i] > threshold).collect::<Vec<_>>();
            let (inertia_joints, velocity_joints, gravity_joints) = (acting(0), acting(1), acting(2));
            let mut joints: Vec<usize> =
                inertia_joints.iter().chain(&velocity_joints).chain(&gravity_joints).copied().collect();
            joints.sort_unstable();
            joints.dedup();
            // The velocity part holds the Coriolis, viscous and Coulomb terms, the gravity part gravity and offsets:
            // each part's kinds act in the same phases.
            let phases = [
                (&inertia_joints, TermKind::Inertia),
                (&velocity_joints, TermKind::Coriolis),
                (&gravity_joints, TermKind::Gravity),
            ]
            .into_iter()
            .filter(|(joints, _)| !joints.is_empty())
            .flat_map(|(_, kind)| kind.phases().iter().copied())
            .fold(PhaseMask::NONE, |mask, phase| mask.union(PhaseMask::of(phase)));
            ParameterInfluence {
                name: names[i].to_string(),
                link: joints.last().copied(),
                joints,
                inertia_joints,
                velocity_joints,
                gravity_joints,
                phases,
                rms: (0..N).map(|j| (square_sum[j][i] / SAMPLES as f64).sqrt()).collect(),
            }
        })
        .collect();
    Influences { joint_names: model.joint_names().iter().map(|s| s.to_string()).collect(), parameters }
}

/// A number in ±[0.5, 1]: never near zero, so that every velocity and acceleration term shows.
fn signed_away_from_zero(rng: &mut ChaCha8Rng) -> f64 {
    let magnitude = rng.random_range(0.5..=1.0);
    if rng.random_bool(0.5) { magnitude } else { -magnitude }
}
