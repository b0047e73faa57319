//! Payload identification, the paper's third step: with the robot's parameters known and frozen, only the
//! parameters that a load carried by the last link changes are tuned, and the load is recovered from them.
//!
//! The load (mass, centre of mass, inertia about it, in the last link's frame) adds to the last link's standard
//! parameters `XX … M` (about the frame origin: `XX += I_xx + m (y² + z²)`, `XY += I_xy − m x y`, …, `MX += m x`,
//! `M += m`); the plant's true base parameters are the model's `base_parameters_of` the loaded standard parameters.
//! The base parameters that change are linear in the load, `Δβ = K_L π_L` (`K_L` from `base_parameters_of` on unit
//! loads); those are tuned (the strategy freezes the others at the robot's values), starting from the robot's values
//! plus `scale` × the load's true contribution. The estimated load is the least-squares `π̂_L` of minimum norm with
//! `K_L π̂_L = β̂ − β_robot`; the combinations of `π_L` that `K_L` does not see (its null space) cannot be recovered by
//! any identification and are reported as such.

use symdyn_control::{RobotModel, Strategy};

use super::linear::{Matrix, null_space, weighted_minimum_norm};
use super::{ConvergenceConfig, ConvergenceError, ConvergenceReport, run};

/// A rigid load on the last link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the last link's frame (m).
    pub com: [f64; 3],
    /// Inertia about the centre of mass, axes of the link frame: `xx, yy, zz, xy, xz, yz` (kg m²; products as
    /// tensor entries).
    pub inertia: [f64; 6],
}

/// The names of a load's standard parameters, in the model's order for a link (`XX XY XZ YY YZ ZZ MX MY MZ M`).
pub const LOAD_PARAMETERS: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];

/// The farthest a payload's centre of mass may lie from the last link's frame origin (m): a load held by the last
/// link, not a distant mass.
pub const MAX_PAYLOAD_DISTANCE: f64 = 2.0;

/// The heaviest payload relative to the robot's own mass (the sum of its links' masses).
pub const MAX_PAYLOAD_RATIO: f64 = 10.0;

impl Payload {
    /// A load of `mass` kg with its centre of mass at `com` (m, the last link's frame) and the inertia of a solid
    /// sphere of radius `radius` (m) about it.
    pub fn sphere(mass: f64, com: [f64; 3], radius: f64) -> Payload {
        let i = 0.4 * mass * radius * radius;
        Payload { mass, com, inertia: [i, i, i, 0.0, 0.0, 0.0] }
    }

    /// Checks that the load is a body: a positive finite mass, a finite centre of mass within
    /// [`MAX_PAYLOAD_DISTANCE`] of the frame origin, and an inertia about the centre of mass that a body has
    /// (finite, positive semi-definite, each principal moment at most the sum of the other two).
    ///
    /// # Errors
    /// [`ConvergenceError::BadPayload`] naming what is wrong.
    pub fn validate(&self) -> Result<(), ConvergenceError> {
        let bad = |what, value, requirement: &str| {
            Err(ConvergenceError::BadPayload { what, value, requirement: requirement.to_string() })
        };
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return bad("mass", self.mass, "positive (kg)");
        }
        if let Some(c) = self.com.iter().find(|c| !c.is_finite()) {
            return bad("centre of mass", *c, "finite");
        }
        let distance = self.com.iter().map(|c| c * c).sum::<f64>().sqrt();
        if distance > MAX_PAYLOAD_DISTANCE {
            return bad(
                "distance of the centre of mass from the last link's frame",
                distance,
                &format!("at most {MAX_PAYLOAD_DISTANCE} m"),
            );
        }
        if let Some(v) = self.inertia.iter().find(|v| !v.is_finite()) {
            return bad("inertia", *v, "finite");
        }
        // A body's inertia about its centre of mass is I = tr(Σ)·1 − Σ with Σ = ∫ r rᵀ dm positive
        // semi-definite; so Σ = tr(I)/2·1 − I must be, which also gives I ⪰ 0 and the triangle inequalities.
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        let half = 0.5 * (ixx + iyy + izz);
        let (sxx, syy, szz) = (half - ixx, half - iyy, half - izz);
        let (sxy, sxz, syz) = (-ixy, -ixz, -iyz);
        // The principal minors of Σ, each with its degree (for a tolerance of its size).
        let minors = [
            (sxx, 1),
            (syy, 1),
            (szz, 1),
            (sxx * syy - sxy * sxy, 2),
            (sxx * szz - sxz * sxz, 2),
            (syy * szz - syz * syz, 2),
            (sxx * (syy * szz - syz * syz) - sxy * (sxy * szz - syz * sxz) + sxz * (sxy * syz - syy * sxz), 3),
        ];
        let size = half.abs().max(f64::MIN_POSITIVE);
        if let Some(&(m, _)) = minors.iter().find(|&&(m, degree)| m < -1e-12 * size.powi(degree)) {
            return bad(
                "inertia",
                m,
                "positive semi-definite with each principal moment at most the sum of the other two (this is not \
                 the inertia of a body about its centre of mass)",
            );
        }
        Ok(())
    }

    /// The load's standard parameters about the link frame's origin, in the order of [`LOAD_PARAMETERS`].
    pub fn standard_parameters(&self) -> [f64; 10] {
        let m = self.mass;
        let [x, y, z] = self.com;
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        [
            ixx + m * (y * y + z * z),
            ixy - m * x * y,
            ixz - m * x * z,
            iyy + m * (x * x + z * z),
            iyz - m * y * z,
            izz + m * (x * x + y * y),
            m * x,
            m * y,
            m * z,
            m,
        ]
    }
}

/// One of the load's standard parameters, true and recovered.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadRow {
    /// `XX6`, …, `M6`.
    pub name: String,
    /// The true value.
    pub real: f64,
    /// The minimum-norm estimate.
    pub estimated: f64,
    /// Whether the parameter is identifiable on its own (its unit vector lies in the row space of `K_L`).
    pub identifiable: bool,
}

/// The outcome of a payload identification.
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadReport<const N: usize> {
    /// The run: every base parameter against the loaded robot's (the frozen ones stay at the robot's values).
    pub run: ConvergenceReport<N>,
    /// Indices of the base parameters the load changes (the tuned ones).
    pub tuned: Vec<usize>,
    /// The load's standard parameters.
    pub load: Vec<LoadRow>,
    /// The number of independent load combinations the base parameters see (the rank of `K_L`).
    pub identifiable_combinations: usize,
    /// The largest change of a frozen (robot) parameter over the run.
    pub frozen_drift: f64,
}

/// Identifies `payload` on `model`'s last link from `config` (its `strategy`, `true_parameters` and
/// `initial_estimates` are replaced; see the module docs).
pub fn run_payload<M: RobotModel<N, B> + Clone, const N: usize, const B: usize>(
    model: M,
    config: &ConvergenceConfig<N, B>,
    payload: &Payload,
    progress: &mut dyn FnMut(f64),
) -> Result<PayloadReport<N>, ConvergenceError> {
    config.check(&model)?;
    payload.validate()?;
    let pi_load = payload.standard_parameters();
    if let Some(v) = pi_load.iter().find(|v| !v.is_finite()) {
        return Err(ConvergenceError::BadSetting { setting: "payload", value: *v, requirement: "finite" });
    }
    let names = model.standard_parameter_names();
    let columns: Vec<usize> = LOAD_PARAMETERS
        .iter()
        .map(|p| names.iter().position(|n| *n == format!("{p}{N}")))
        .collect::<Option<_>>()
        .ok_or(ConvergenceError::BadSetting {
            setting: "payload link parameters",
            value: N as f64,
            requirement: "the model's standard parameters XX…M of its last link",
        })?;
    let pi = model.nominal_standard_parameters().to_vec();
    let robot_mass: f64 =
        (1..=N).filter_map(|j| names.iter().position(|n| *n == format!("M{j}"))).map(|i| pi[i].abs()).sum();
    if robot_mass > 0.0 && payload.mass > MAX_PAYLOAD_RATIO * robot_mass {
        return Err(ConvergenceError::BadPayload {
            what: "mass",
            value: payload.mass,
            requirement: format!(
                "at most {MAX_PAYLOAD_RATIO} × the robot's own mass ({robot_mass} kg): {} kg",
                MAX_PAYLOAD_RATIO * robot_mass
            ),
        });
    }
    let base_of = |pi: &[f64]| {
        model.base_parameters_of(pi).ok_or(ConvergenceError::BadSetting {
            setting: "standard parameter count",
            value: pi.len() as f64,
            requirement: "the model's",
        })
    };
    let robot = base_of(&pi)?;
    // K_L column by column: the base parameters of the robot with a unit load entry, minus the robot's.
    let mut k: Matrix = vec![vec![0.0; 10]; B];
    for (c, &col) in columns.iter().enumerate() {
        let mut unit = pi.clone();
        unit[col] += 1.0;
        let b = base_of(&unit)?;
        for i in 0..B {
            k[i][c] = b[i] - robot[i];
        }
    }
    let scale = robot.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    let tuned: Vec<usize> = (0..B).filter(|&i| k[i].iter().any(|v| v.abs() > 1e-12 * scale)).collect();
    let mut loaded = pi.clone();
    for (c, &col) in columns.iter().enumerate() {
        loaded[col] += pi_load[c];
    }
    let truth = base_of(&loaded)?;
    let initial: [f64; B] = std::array::from_fn(|i| robot[i] + config.scale * (truth[i] - robot[i]));

    let base_names = model.base_parameter_names();
    let frozen: Vec<&str> = (0..B).filter(|i| !tuned.contains(i)).map(|i| base_names[i]).collect();
    let strategy = if frozen.is_empty() {
        Strategy::tune_all(&base_names, &model.joint_names())
    } else {
        let list: Vec<String> = frozen.iter().map(|n| format!("{n:?}")).collect();
        let text = format!(
            "[groups]\nrobot = [{}]\n\n[[stage]]\nname = \"robot frozen, load tuned\"\nat = 0.0\n\
             freeze = [\"robot\"]\n",
            list.join(", ")
        );
        Strategy::for_model(&text, &model)?
    };
    let mut config = config.clone();
    config.strategy = Some(strategy);
    config.true_parameters = Some(truth);
    config.initial_estimates = Some(initial);
    let report = run(model, &config, progress)?;

    // The load from the tuned estimates: minimum-norm least squares on K_L restricted to the tuned rows.
    let k_tuned: Matrix = tuned.iter().map(|&i| k[i].clone()).collect();
    let r: Vec<f64> = tuned.iter().map(|&i| report.parameters[i].estimated - robot[i]).collect();
    // Unweighted on the load's parameters (all in kg, kg m, kg m²); the lengths are below a metre.
    let estimated = least_squares_min_norm(&k_tuned, &r);
    let (rank, null) = null_space(&k_tuned, 10);
    let load = (0..10)
        .map(|c| {
            let leak: f64 = null.iter().map(|v| v[c] * v[c]).sum::<f64>();
            LoadRow {
                name: format!("{}{N}", LOAD_PARAMETERS[c]),
                real: pi_load[c],
                estimated: estimated[c],
                identifiable: leak < 1e-9,
            }
        })
        .collect();
    let frozen_drift = (0..B)
        .filter(|i| !tuned.contains(i))
        .map(|i| (report.parameters[i].estimated - robot[i]).abs())
        .fold(0.0, f64::max);
    Ok(PayloadReport { run: report, tuned, load, identifiable_combinations: rank, frozen_drift })
}

/// `min ‖x‖` among the least-squares solutions of `K x = r` (`K`: k × 10).
fn least_squares_min_norm(k: &Matrix, r: &[f64]) -> Vec<f64> {
    // x = Kᵀ (K Kᵀ)⁺ r is the minimum-norm least-squares solution.
    weighted_minimum_norm(k, r, &[1.0; 10])
}
