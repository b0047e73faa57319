//! The paper's multistep procedure for a robot too large to tune at once: (1) the arm alone with the wrist held
//! fixed, (2) the whole robot starting from step 1's values mapped onto its parameters.
//!
//! # The map between the two models
//!
//! With the wrist joints locked at `q_w` and at rest, the arm joints' torques of the full robot are those of the arm
//! model with the wrist lumped into its last link, so the arm's base parameters are a linear function of the full
//! robot's, `β_arm = A β_full`. [`LockMap::fit`] finds `A` numerically from the two regressors alone: at seeded
//! random arm states `(q, q̇, q̇_r, q̈_r)` (wrist at `q_w`, its rates 0), `Y_arm A = Y_full,arm rows` is stacked and
//! solved by least squares; the largest residual relative to the full regressor's size is reported (rounding, or
//! the evidence that the two models do not describe the same robot).
//!
//! Step 2 starts from the paper's initial estimates (`scale` × the true full parameters) corrected by the smallest
//! change that makes them agree with step 1: `β₀ + Δ` with `A Δ = β̂_arm − A β₀`, smallest in `Σ (Δ_i / w_i)²` with
//! `w_i = |β₀,i|` (floored at 10⁻³ of the largest) — the correction goes to the parameters that are large, the
//! "dominant values" of step 1, rather than spreading over the wrist's tiny ones.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_control::RobotModel;

use super::linear::{least_squares, weighted_minimum_norm};
use super::{ConvergenceConfig, ConvergenceError, ConvergenceReport, run};

/// States sampled for the fit of [`LockMap`].
const FIT_STATES: usize = 64;

/// `β_arm = A β_full` for a full robot whose joints after the arm's are locked.
#[derive(Debug, Clone, PartialEq)]
pub struct LockMap<const BA: usize, const BF: usize> {
    /// `A`, `BA` rows and `BF` columns.
    pub matrix: Vec<[f64; BF]>,
    /// The largest `|Y_arm A − Y_full|` over the fitted states, relative to the largest `|Y_full|` entry.
    pub residual: f64,
}

impl<const BA: usize, const BF: usize> LockMap<BA, BF> {
    /// Fits `A` (see the module docs) for the arm model `arm` and the full model `full`, with the full robot's
    /// joints `NA..NF` at `locked` (`NF − NA` entries) and seeded random arm states.
    pub fn fit<MA, MF, const NA: usize, const NF: usize>(
        arm: &MA,
        full: &MF,
        locked: &[f64],
        seed: u64,
    ) -> Result<Self, ConvergenceError>
    where
        MA: RobotModel<NA, BA>,
        MF: RobotModel<NF, BF>,
    {
        if NF < NA || locked.len() != NF - NA {
            return Err(ConvergenceError::BadSetting {
                setting: "locked joint positions",
                value: locked.len() as f64,
                requirement: "one per joint of the full model beyond the arm's",
            });
        }
        if let Some(v) = locked.iter().find(|v| !v.is_finite()) {
            return Err(ConvergenceError::BadSetting {
                setting: "locked joint positions",
                value: *v,
                requirement: "finite",
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let limits = arm.position_limits();
        let (mut x, mut z) = (Vec::new(), Vec::new());
        for _ in 0..FIT_STATES {
            let q: [f64; NA] = std::array::from_fn(|j| {
                let [lo, hi] = limits[j];
                if lo.is_finite() && hi.is_finite() && lo < hi {
                    rng.random_range(lo..=hi)
                } else {
                    rng.random_range(-3.0..=3.0)
                }
            });
            let mut draw = || -> [f64; NA] { std::array::from_fn(|_| rng.random_range(-2.0..=2.0)) };
            let (qd, qrd, qrdd) = (draw(), draw(), draw());
            let widen = |a: &[f64; NA], rest: &[f64]| -> [f64; NF] {
                std::array::from_fn(|j| if j < NA { a[j] } else { rest.get(j - NA).copied().unwrap_or(0.0) })
            };
            let zero = [0.0; NF];
            let ya = arm.slotine_li_regressor(&q, &qd, &qrd, &qrdd);
            let yf = full.slotine_li_regressor(
                &widen(&q, locked),
                &widen(&qd, &zero),
                &widen(&qrd, &zero),
                &widen(&qrdd, &zero),
            );
            for j in 0..NA {
                x.push(ya[j].to_vec());
                z.push(yf[j].to_vec());
            }
        }
        let a = least_squares(&x, &z).ok_or(ConvergenceError::BadSetting {
            setting: "arm regressor rank (lock map)",
            value: BA as f64,
            requirement: "full column rank over the sampled states",
        })?;
        let largest = z.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
        let mut residual = 0.0_f64;
        for (xr, zr) in x.iter().zip(&z) {
            for c in 0..BF {
                let fitted: f64 = (0..BA).map(|i| xr[i] * a[i][c]).sum();
                residual = residual.max((fitted - zr[c]).abs() / largest);
            }
        }
        let matrix = a.iter().map(|row| std::array::from_fn(|c| row[c])).collect();
        Ok(LockMap { matrix, residual })
    }

    /// `A β_full`.
    pub fn arm_parameters(&self, full: &[f64; BF]) -> [f64; BA] {
        std::array::from_fn(|i| (0..BF).map(|c| self.matrix[i][c] * full[c]).sum())
    }

    /// `prior` changed as little as possible (see the module docs) to agree with the arm estimates `arm`.
    pub fn lift(&self, arm: &[f64; BA], prior: &[f64; BF]) -> [f64; BF] {
        let mapped = self.arm_parameters(prior);
        let r: Vec<f64> = (0..BA).map(|i| arm[i] - mapped[i]).collect();
        let largest = prior.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let w: Vec<f64> = prior.iter().map(|v| v.abs().max(1e-3 * largest).max(f64::MIN_POSITIVE)).collect();
        let k: Vec<Vec<f64>> = self.matrix.iter().map(|row| row.to_vec()).collect();
        let delta = weighted_minimum_norm(&k, &r, &w);
        std::array::from_fn(|c| prior[c] + delta[c])
    }
}

/// The outcome of the two steps.
#[derive(Debug, Clone, PartialEq)]
pub struct MultistepReport<const NA: usize, const BA: usize, const NF: usize, const BF: usize> {
    /// Step 1: the arm with the wrist fixed.
    pub arm: ConvergenceReport<NA>,
    /// The map from the full parameters to the arm's.
    pub map: LockMap<BA, BF>,
    /// Step 2's initial estimates: `scale` × the true full parameters, corrected to agree with step 1.
    pub initial: [f64; BF],
    /// Step 2: the whole robot.
    pub full: ConvergenceReport<NF>,
}

/// Runs step 1 on `arm` with `arm_config`, maps its estimates onto `full`'s parameters (wrist joints at `locked`),
/// and runs step 2 on `full` with `full_config` from them (`full_config.initial_estimates` is replaced). The true
/// parameters of the arm are taken as `A β_full` when `arm_config.true_parameters` is `None`, so that both steps
/// run the same robot. `progress` gets the fraction of both steps done, weighted by their simulated time.
#[allow(clippy::too_many_arguments)] // two models and two configurations
pub fn run_multistep<MA, MF, const NA: usize, const BA: usize, const NF: usize, const BF: usize>(
    arm: MA,
    arm_config: &ConvergenceConfig<NA, BA>,
    full: MF,
    full_config: &ConvergenceConfig<NF, BF>,
    locked: &[f64],
    progress: &mut dyn FnMut(f64),
) -> Result<MultistepReport<NA, BA, NF, BF>, ConvergenceError>
where
    MA: RobotModel<NA, BA> + Clone,
    MF: RobotModel<NF, BF> + Clone,
{
    // Both steps' settings before step 1 runs: a bad step 2 is not found a minute later.
    arm_config.check(&arm)?;
    full_config.check(&full)?;
    let map = LockMap::fit(&arm, &full, locked, arm_config.seed)?;
    let full_truth = full_config.true_parameters.unwrap_or_else(|| full.nominal_base_parameters());
    let mut arm_config = arm_config.clone();
    if arm_config.true_parameters.is_none() {
        arm_config.true_parameters = Some(map.arm_parameters(&full_truth));
    }
    let total = arm_config.duration + full_config.duration;
    let first = arm_config.duration / total;
    let arm_report = run(arm, &arm_config, &mut |f| progress(first * f))?;
    let arm_estimates: [f64; BA] = std::array::from_fn(|i| arm_report.parameters[i].estimated);
    let prior = full_config.initial_estimates.unwrap_or_else(|| full_truth.map(|b| full_config.scale * b));
    let initial = map.lift(&arm_estimates, &prior);
    let mut full_config = full_config.clone();
    full_config.initial_estimates = Some(initial);
    let full_report = run(full, &full_config, &mut |f| progress(first + (1.0 - first) * f))?;
    Ok(MultistepReport { arm: arm_report, map, initial, full: full_report })
}
