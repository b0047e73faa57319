//! The information matrix of the composite least-squares fit along a run, and what its estimate error is made of:
//! the prior, the residuals of the prediction rows at the true parameters, and the tracking term.
//!
//! The least-squares composite law ([`symdyn_control::slotine_li::composite`]) is recursive least squares on the
//! filtered rows `τ_f = W_f α` with weights `R_j dt = dt κ / K_D,j`, started from the prior `α̂(0)` with gain
//! `P(0) = Γ⁻¹`, plus the tracking increment `dt P Yᵀ s`. In information form (`I = P⁻¹`, every parameter adapting,
//! no forgetting) the estimate error after any number of instants is exactly
//!
//! ```text
//! α̂ − α = I⁻¹ (d_prior + d_residual + d_tracking)
//! I = Γ + Σ W_fᵀ R W_f dt                    d_prior = Γ (α̂(0) − α)
//! d_residual = Σ W_fᵀ R r dt,  r = τ_f − W_f α   d_tracking = Σ Yᵀ s dt
//! ```
//!
//! since each row's update adds `W_fᵀ R W_f dt` to `I` and `W_fᵀ R τ_f dt` to `I α̂`, and the tracking increment
//! adds `dt Yᵀ s` to `I α̂`. With the true parameters known (in simulation), [`InformationObserver`] accumulates `I`
//! and the three `d`'s from the controller's own rows ([`SlotineLi::prediction_step`]), so that
//! `I⁻¹ d_residual` is the bias the residuals leave — whatever makes them (the drives' lag, the D/A converter, the
//! encoder, friction the model does not have, the hold) — and `I⁻¹ d_prior`, `I⁻¹ d_tracking` the rest. A change of
//! the rates by the strategy rescales `P` by congruence (`P → F P F`); the observer rescales `I` the same way and
//! keeps each part's error `I⁻¹ d` (what the rescaling leaves unchanged). Where a parameter stops adapting the
//! controller clears its correlations, which the observer does not follow: the parts then no longer add up to the
//! error, which [`Information::unexplained`] shows.
//!
//! The residuals' level gives each parameter a standard error, `σ_i = √(c (2T/dt) (I⁻¹)_ii)` with
//! `c = Σ R r² dt / Σ R dt` the weighted mean square residual: that of white residuals of that level, times
//! `2T/dt` since the filter (time constant `T`) correlates successive rows over about `2T` — a scale for how well
//! the data determine each parameter, not a bound.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use symdyn_control::{Controller, Measurement, PredictionStep, Reference, RobotModel, SlotineLi};

/// Accumulates the information matrix and the parts of the estimate error of a composite least-squares run (see
/// the module docs); feed it every [`PredictionStep`] of the run, or wrap the controller in [`Observed`].
#[derive(Debug, Clone, PartialEq)]
pub struct InformationObserver<const N: usize, const B: usize> {
    truth: [f64; B],
    information: DMatrix<f64>,
    prior: DVector<f64>,
    residual: DVector<f64>,
    tracking: DVector<f64>,
    gamma_seen: [f64; B],
    residual_energy: f64,
    weight_sum: f64,
    rows: u64,
}

impl<const N: usize, const B: usize> InformationObserver<N, B> {
    /// The observer before the first instant of a run that starts from `initial` with rates `gamma_inverse`
    /// (`P(0) = Γ⁻¹`, all positive) on a plant with the true parameters `truth`.
    pub fn new(truth: [f64; B], initial: [f64; B], gamma_inverse: [f64; B]) -> Self {
        let information = DMatrix::from_fn(B, B, |i, k| if i == k { 1.0 / gamma_inverse[i] } else { 0.0 });
        let prior = DVector::from_fn(B, |i, _| (initial[i] - truth[i]) / gamma_inverse[i]);
        InformationObserver {
            truth,
            information,
            prior,
            residual: DVector::zeros(B),
            tracking: DVector::zeros(B),
            gamma_seen: gamma_inverse,
            residual_energy: 0.0,
            weight_sum: 0.0,
            rows: 0,
        }
    }

    /// Adds one instant of the least-squares update, in the controller's order: the rescaling by changed rates, the
    /// tracking increment, then the rows.
    pub fn observe(&mut self, step: &PredictionStep<N, B>) {
        if step.gamma_inverse != self.gamma_seen {
            self.rescale(&step.gamma_inverse);
        }
        let mask: [f64; B] = std::array::from_fn(|i| if step.active[i] { 1.0 } else { 0.0 });
        for (i, m) in mask.iter().enumerate() {
            self.tracking[i] += step.dt * m * step.tracking[i];
        }
        for j in (0..N).filter(|&j| step.weight[j] > 0.0) {
            let weight = step.weight[j];
            let row = &step.rows[j];
            let w: [f64; B] = std::array::from_fn(|k| mask[k] * row[k]);
            let predicted: f64 = row.iter().zip(&self.truth).map(|(a, b)| a * b).sum();
            let r = step.tau_f[j] - predicted;
            for i in 0..B {
                if w[i] == 0.0 {
                    continue;
                }
                self.residual[i] += weight * w[i] * r;
                for k in 0..B {
                    self.information[(i, k)] += weight * w[i] * w[k];
                }
            }
            self.residual_energy += weight * r * r;
            self.weight_sum += weight;
            self.rows += 1;
        }
    }

    /// `P → F P F` with `F = diag(√(γ⁻¹_new / γ⁻¹_old))`, as the controller does: `I → F⁻¹ I F⁻¹`, each part's error
    /// kept.
    fn rescale(&mut self, gamma_inverse: &[f64; B]) {
        let errors = [&self.prior, &self.residual, &self.tracking].map(|d| solve(&self.information, d));
        let f: [f64; B] = std::array::from_fn(|i| (gamma_inverse[i] / self.gamma_seen[i]).sqrt());
        for i in 0..B {
            for k in 0..B {
                self.information[(i, k)] /= f[i] * f[k];
            }
        }
        let [prior, residual, tracking] = errors.map(|e| &self.information * e);
        (self.prior, self.residual, self.tracking) = (prior, residual, tracking);
        self.gamma_seen = *gamma_inverse;
    }

    /// The information gathered so far, with the filter time constant `filter_time_constant` (s) and the sampling
    /// period `dt` (s) for the standard errors.
    pub fn information(&self, filter_time_constant: f64, dt: f64) -> Information<B> {
        let part = |d: &DVector<f64>| -> [f64; B] {
            let e = solve(&self.information, d);
            std::array::from_fn(|i| e[i])
        };
        let covariance =
            self.information.clone().try_inverse().unwrap_or_else(|| DMatrix::from_element(B, B, f64::NAN));
        let mean_square = if self.weight_sum > 0.0 { self.residual_energy / self.weight_sum } else { 0.0 };
        let correlation = if dt > 0.0 { (2.0 * filter_time_constant / dt).max(1.0) } else { 1.0 };
        Information {
            truth: self.truth,
            matrix: std::array::from_fn(|i| std::array::from_fn(|k| self.information[(i, k)])),
            prior: part(&self.prior),
            residual: part(&self.residual),
            tracking: part(&self.tracking),
            standard_error: std::array::from_fn(|i| (mean_square * correlation * covariance[(i, i)].max(0.0)).sqrt()),
            residual_rms: mean_square.sqrt(),
            rows: self.rows,
        }
    }
}

/// `m⁻¹ d` for the symmetric positive definite `m` (Cholesky; an LU for a matrix that is not, NaN if singular).
fn solve(m: &DMatrix<f64>, d: &DVector<f64>) -> DVector<f64> {
    match m.clone().cholesky() {
        Some(c) => c.solve(d),
        None => m.clone().lu().solve(d).unwrap_or_else(|| DVector::from_element(d.len(), f64::NAN)),
    }
}

/// What a run's composite least-squares fit knew at its end (see the module docs): the information matrix and the
/// estimate error split into its parts.
#[derive(Debug, Clone, PartialEq)]
pub struct Information<const B: usize> {
    /// The true parameters the residuals were taken at.
    pub truth: [f64; B],
    /// `I = Γ + Σ W_fᵀ R W_f dt` (the inverse of the controller's `P`).
    pub matrix: [[f64; B]; B],
    /// `I⁻¹ Γ (α̂(0) − α)`: what is left of the initial error.
    pub prior: [f64; B],
    /// `I⁻¹ Σ W_fᵀ R r dt`: the bias the rows' residuals at the true parameters leave.
    pub residual: [f64; B],
    /// `I⁻¹ Σ Yᵀ s dt`: the tracking term's pull.
    pub tracking: [f64; B],
    /// Each parameter's standard error at the residuals' level (see the module docs).
    pub standard_error: [f64; B],
    /// The weighted RMS residual `√(Σ R r² dt / Σ R dt)` (N m or N).
    pub residual_rms: f64,
    /// The rows used.
    pub rows: u64,
}

/// One eigen-direction of the information matrix in relative units (see [`Information::weakest_directions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Direction<const B: usize> {
    /// The eigenvalue of `S I S`: the information on a unit relative change along the direction.
    pub eigenvalue: f64,
    /// The unit eigenvector (per parameter, a relative change `δα_i / s_i`).
    pub vector: [f64; B],
}

impl<const B: usize> Information<B> {
    /// The predicted estimate error, `prior + residual + tracking` (equal to the actual error where every parameter
    /// adapted throughout, see the module docs).
    pub fn predicted_error(&self) -> [f64; B] {
        std::array::from_fn(|i| self.prior[i] + self.residual[i] + self.tracking[i])
    }

    /// The part of the actual error `estimated − truth` that the three parts do not explain.
    pub fn unexplained(&self, estimated: &[f64; B]) -> [f64; B] {
        let predicted = self.predicted_error();
        std::array::from_fn(|i| estimated[i] - self.truth[i] - predicted[i])
    }

    /// The `count` eigen-directions of the information matrix with the least information, in units relative to
    /// `scale` (`S I S` with `S = diag(scale)`, e.g. each parameter's true magnitude), weakest first.
    pub fn weakest_directions(&self, scale: &[f64; B], count: usize) -> Vec<Direction<B>> {
        let m = DMatrix::from_fn(B, B, |i, k| scale[i] * self.matrix[i][k] * scale[k]);
        let eigen = SymmetricEigen::new(m);
        let mut order: Vec<usize> = (0..B).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        order
            .into_iter()
            .take(count)
            .map(|c| Direction {
                eigenvalue: eigen.eigenvalues[c],
                vector: std::array::from_fn(|i| eigen.eigenvectors[(i, c)]),
            })
            .collect()
    }
}

/// A [`SlotineLi`] controller whose every least-squares update is fed to an [`InformationObserver`] (the controller
/// keeps the record of its updates: [`SlotineLi::with_prediction_record`]).
#[derive(Debug)]
pub struct Observed<'a, M: RobotModel<N, B>, const N: usize, const B: usize> {
    /// The controller.
    pub controller: &'a mut SlotineLi<M, N, B>,
    /// The observer.
    pub observer: &'a mut InformationObserver<N, B>,
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Controller<N> for Observed<'_, M, N, B> {
    fn step(&mut self, t: f64, dt: f64, measured: &Measurement<N>, reference: &Reference<N>) -> [f64; N] {
        let tau = self.controller.step(t, dt, measured, reference);
        // The controller updates (and records) only for a positive period.
        if dt > 0.0
            && dt.is_finite()
            && let Some(step) = self.controller.prediction_step()
        {
            self.observer.observe(step);
        }
        tau
    }

    fn estimates(&self) -> Option<&[f64]> {
        self.controller.estimates()
    }
}
