//! Torque prediction with identified parameters, and its error: RMS per joint and the overall relative error.

use symdyn_model::RobotModel;

use super::preprocess::Prepared;
use super::regressor::Layout;

/// Measured against predicted torques on a set of samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation<const N: usize> {
    /// Where the samples came from.
    pub source: String,
    /// Time of each sample (s).
    pub time: Vec<f64>,
    /// The measured (filtered) torques.
    pub measured: Vec<[f64; N]>,
    /// The torques the model predicts from the (filtered) motion.
    pub predicted: Vec<[f64; N]>,
    /// Root-mean-square error per joint.
    pub rms_error: [f64; N],
    /// `100 ‖τ − τ̂‖ / ‖τ‖` over all joints and samples.
    pub relative_error_percent: f64,
}

/// Predicts the torques of `prepared` with parameters `theta` (in the order of `layout.names`) through the model's
/// inverse dynamics plus the added friction terms at every sample, passes them through the same parallel filter
/// as the measured torques, and compares the two at the kept samples.
pub fn validate<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    layout: &Layout,
    theta: &[f64],
    prepared: &Prepared<N>,
) -> Validation<N> {
    let predicted = prepared.parallel_filter(N, |k, out| {
        out.copy_from_slice(&layout.torque(model, &prepared.q[k], &prepared.qd[k], &prepared.qdd[k], theta))
    });
    let samples = prepared.samples();
    let predicted = predicted.chunks_exact(N.max(1)).map(|c| std::array::from_fn(|j| c[j])).collect();
    compare(&prepared.source, &samples.time, &samples.tau, predicted)
}

/// The validations of several runs as one: their samples one after the other, the errors over all of them.
pub fn merge<const N: usize>(runs: Vec<Validation<N>>) -> Validation<N> {
    let source = runs.iter().map(|r| r.source.as_str()).collect::<Vec<_>>().join(" + ");
    let time: Vec<f64> = runs.iter().flat_map(|r| r.time.iter().copied()).collect();
    let measured: Vec<[f64; N]> = runs.iter().flat_map(|r| r.measured.iter().copied()).collect();
    let predicted: Vec<[f64; N]> = runs.into_iter().flat_map(|r| r.predicted).collect();
    compare(&source, &time, &measured, predicted)
}

/// The errors of `predicted` against `measured`.
pub fn compare<const N: usize>(
    source: &str,
    time: &[f64],
    measured: &[[f64; N]],
    predicted: Vec<[f64; N]>,
) -> Validation<N> {
    let mut ss = [0.0; N];
    let mut total = 0.0;
    let mut norm = 0.0;
    for (m, p) in measured.iter().zip(&predicted) {
        for j in 0..N {
            let e = m[j] - p[j];
            ss[j] += e * e;
            total += e * e;
            norm += m[j] * m[j];
        }
    }
    let n = measured.len().max(1) as f64;
    Validation {
        source: source.to_string(),
        time: time.to_vec(),
        measured: measured.to_vec(),
        predicted,
        rms_error: ss.map(|s| (s / n).sqrt()),
        relative_error_percent: 100.0 * (total / norm).sqrt(),
    }
}
