//! Payload identification: with the robot's parameters known (the description's standard parameters), the mass,
//! centre of mass and inertia of a load rigidly fixed to the last link.
//!
//! The load adds its 10 standard parameters `π_L` (about the last link's frame origin, in its axes, Khalil's
//! order `XX XY XZ YY YZ ZZ MX MY MZ M`) to the last link's, so the torques are
//! `τ = Y_b K (π_nom + E π_L) + friction`, `E` placing `π_L` in the last link's block and `K` the base-parameter map
//! (`RobotModel::base_parameters_of`, linear). The load's regressor is `Y_b K E` (10 columns) and its observation
//! `τ − Y_b β_nom`. Known friction stays at the description's values unless
//! [`PayloadOptions::free_friction`] asks to estimate it alongside (the `FVj`, `FCj`, `FOj` base parameters and the
//! added friction columns).
//!
//! **Identifiability.** A load parameter is identifiable when its unit vector is orthogonal to the null space of
//! the column-scaled stacked load regressor (a null-vector component below `10⁻³`); which ones are depends on the
//! robot and the motion: a last joint about a vertical axis, for example, never sees `XX`, `YY`. The estimated
//! columns are the identifiable ones, then greedily (in Khalil's order) every other column that raises the rank:
//! such a column stands for a regrouped combination, reported with the parameters it absorbs. The centre of mass
//! `(MX, MY, MZ)/M` is given when all four are identifiable, the inertia about the centre of mass
//! `I_O − M (‖c‖² 1 − c cᵀ)` when all ten are.

use symdyn_model::RobotModel;

use super::IdimError;
use super::consistency::base_map;
use super::estimate::{Estimate, EstimateOptions, estimate};
use super::lsq::factor;
use super::pipeline::{estimation_and_validation, prepare_both};
use super::preprocess::{Prepared, Preprocess, Preprocessing};
use super::record::Record;
use super::regressor::{FrictionKind, FrictionTerms, Observation};
use super::validation::{Validation, compare};

/// The names of the load's standard parameters (Khalil's order).
pub const PAYLOAD_PARAMETERS: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];

/// Options of [`identify_payload`].
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadOptions {
    /// Filtering, differentiation, decimation.
    pub preprocess: Preprocess,
    /// Least squares (the essential-parameter search is not used).
    pub estimate: EstimateOptions,
    /// Estimate the friction (viscous, Coulomb, offset of [`PayloadOptions::friction`]) together with the load
    /// instead of taking the description's values. Default false.
    pub free_friction: bool,
    /// The friction terms estimated when `free_friction`.
    pub friction: FrictionTerms,
    /// As [`super::IdentifyOptions::estimation_fraction`]. Default `Some(0.8)`.
    pub estimation_fraction: Option<f64>,
}

impl Default for PayloadOptions {
    fn default() -> PayloadOptions {
        PayloadOptions {
            preprocess: Preprocess::default(),
            estimate: EstimateOptions { essential: None, ..EstimateOptions::default() },
            free_friction: false,
            friction: FrictionTerms::default(),
            estimation_fraction: Some(0.8),
        }
    }
}

/// An estimated column of the load model.
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadParameter {
    /// Index into [`PAYLOAD_PARAMETERS`].
    pub index: usize,
    /// Its name.
    pub name: &'static str,
    /// True when the parameter itself is identifiable; false when the value is a regrouped combination.
    pub identifiable: bool,
    /// The other load parameters it absorbs: the value estimates `π_i + Σ c_k π_k` for these `(name, c_k)`.
    pub absorbs: Vec<(&'static str, f64)>,
}

/// The identified load.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    /// The last link's number (from 1): the frame the parameters are expressed in.
    pub link: usize,
    /// For each of [`PAYLOAD_PARAMETERS`]: identifiable from these data.
    pub identifiable: [bool; 10],
    /// The estimated columns, in the order of `estimate.names` (the load's first, then any friction).
    pub parameters: Vec<PayloadParameter>,
    /// The estimate: load parameters (names of [`PAYLOAD_PARAMETERS`]), then any friction parameters.
    pub estimate: Estimate,
    /// The mass (kg), if identifiable, with its standard deviation.
    pub mass: Option<(f64, f64)>,
    /// The centre of mass `(MX, MY, MZ)/M` in the last link's frame (m), with first-order standard deviations.
    pub com: Option<([f64; 3], [f64; 3])>,
    /// The inertia about the centre of mass, in the last link's axes (kg m²).
    pub inertia_com: Option<[[f64; 3]; 3]>,
}

impl Payload {
    /// The estimated value and standard deviation of load parameter `name` if it is identifiable.
    pub fn value(&self, name: &str) -> Option<(f64, f64)> {
        let i = PAYLOAD_PARAMETERS.iter().position(|n| *n == name)?;
        if !self.identifiable[i] {
            return None;
        }
        let c = self.estimate.index(name)?;
        Some((self.estimate.values[c], self.estimate.std[c]))
    }
}

/// The result of [`identify_payload`].
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadIdentification<const N: usize> {
    /// The load.
    pub payload: Payload,
    /// The preprocessing of the estimation data.
    pub preprocessing: Preprocessing,
    /// Measured against predicted torques (robot plus load) on the estimation data.
    pub fit: Validation<N>,
    /// The same on the validation data, if any.
    pub validation: Option<Validation<N>>,
}

/// The load model's columns at the samples: `Y_b K E`, then the free friction columns; the observation
/// `τ − Y_b β_known`.
struct LoadModel {
    ke: Vec<[f64; 10]>,
    /// The free friction parameters and where their columns come from.
    friction: Vec<(String, Friction)>,
    beta_known: Vec<f64>,
}

#[derive(Debug, Clone, Copy)]
enum Friction {
    /// Base parameter column `i` of `Y_b`.
    Base(usize),
    /// An added column of the layout.
    Added(usize, FrictionKind),
}

impl LoadModel {
    fn columns(&self) -> usize {
        10 + self.friction.len()
    }

    fn observation<M: RobotModel<N, B>, const N: usize, const B: usize>(
        &self,
        model: &M,
        s: &Prepared<N>,
    ) -> Observation {
        let p = self.columns();
        let width = p + 1;
        let rows = s.parallel_filter(N * width, |k, out| {
            let yb = model.slotine_li_regressor(&s.q[k], &s.qd[k], &s.qd[k], &s.qdd[k]);
            for j in 0..N {
                let row = &mut out[j * width..(j + 1) * width];
                for (c, cell) in row[..10].iter_mut().enumerate() {
                    *cell = (0..B).map(|b| yb[j][b] * self.ke[b][c]).sum();
                }
                for (c, (_, f)) in self.friction.iter().enumerate() {
                    row[10 + c] = match *f {
                        Friction::Base(i) => yb[j][i],
                        Friction::Added(joint, kind) => {
                            if joint == j {
                                kind.value(s.qd[k][j])
                            } else {
                                0.0
                            }
                        }
                    };
                }
                let known: f64 = (0..B).map(|b| yb[j][b] * self.beta_known[b]).sum();
                row[p] = s.tau[k][j] - known;
            }
        });
        let w = rows.chunks_exact(width).flat_map(|r| r[..p].iter().copied()).collect();
        let y = rows.chunks_exact(width).map(|r| r[p]).collect();
        Observation { columns: p, joints: N, w, y }
    }
}

/// Identifies a load on the last link of `model` (see the module documentation).
pub fn identify_payload<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    data: &Record,
    validation: Option<&Record>,
    options: &PayloadOptions,
) -> Result<PayloadIdentification<N>, IdimError> {
    let (estimation, check) = estimation_and_validation(data, validation, options.estimation_fraction)?;
    let (prepared, other) = prepare_both::<N>(&estimation, check.as_ref(), &options.preprocess)?;
    let names = model.standard_parameter_names();
    let links = (0..).take_while(|i| names.get(10 * i + 9).is_some_and(|n| *n == format!("M{}", i + 1))).count();
    if links == 0 {
        return Err(IdimError::StandardLayout {
            robot: model.name().into(),
            index: 9,
            name: names.get(9).map(|s| s.to_string()).unwrap_or_default(),
            expected: "M1".into(),
        });
    }
    let k = base_map(model);
    let last = 10 * (links - 1);
    let ke: Vec<[f64; 10]> = (0..B).map(|b| std::array::from_fn(|c| k[(b, last + c)])).collect();
    let mut beta_known = model.nominal_base_parameters().to_vec();
    let mut friction = Vec::new();
    if options.free_friction {
        let base_names = model.base_parameter_names();
        for j in 0..N {
            let kinds = [
                (options.friction.viscous, FrictionKind::Viscous),
                (options.friction.coulomb, FrictionKind::Coulomb),
                (options.friction.offset, FrictionKind::Offset),
            ];
            for (wanted, kind) in kinds {
                let name = format!("{}{}", kind.prefix(), j + 1);
                if !wanted {
                    continue;
                }
                if let Some(i) = base_names.iter().position(|n| *n == name) {
                    beta_known[i] = 0.0;
                    friction.push((name, Friction::Base(i)));
                } else {
                    friction.push((name, Friction::Added(j, kind)));
                }
            }
        }
    }
    let load = LoadModel { ke, friction, beta_known };
    let obs = load.observation(model, &prepared);
    let p = load.columns();
    let all_names: Vec<String> =
        PAYLOAD_PARAMETERS.iter().map(|s| s.to_string()).chain(load.friction.iter().map(|(n, _)| n.clone())).collect();
    if obs.rows() < 2 * p {
        return Err(IdimError::TooShort {
            input: estimation.source.clone(),
            samples: obs.rows(),
            needed: 2 * p,
            reason: "rows for the payload parameters (at least twice as many rows as parameters)",
        });
    }
    // Identifiability from the null space of the column-scaled stacked regressor.
    let f = factor(&obs, &vec![1.0; N]);
    let (singular, v) = f.singular();
    let tol = options.estimate.rank_tolerance;
    let null: Vec<usize> = (0..p).filter(|&i| singular[i].is_nan() || singular[i] <= tol * singular[0]).collect();
    let in_null = |i: usize| null.iter().map(|&n| v[(i, n)].powi(2)).sum::<f64>().sqrt();
    let identifiable: Vec<bool> = (0..p).map(|i| in_null(i) < 1e-3).collect();
    if let Some(i) = (10..p).find(|&i| !identifiable[i]) {
        return Err(IdimError::RankDeficient {
            rank: p - null.len(),
            columns: p,
            parameters: vec![all_names[i].clone()],
            directions: vec![format!("the friction parameter {} is not excited", all_names[i])],
        });
    }
    // The columns to estimate: identifiable first, then any that raises the rank.
    let rank_of = |cols: &[usize]| -> usize {
        if cols.is_empty() {
            return 0;
        }
        let sub = nalgebra::DMatrix::from_fn(p, cols.len(), |r, c| f.r[r * p + cols[c]]);
        // Capped like the estimate's own decomposition: one that does not converge counts as rank 0 (refused).
        let Some(svd) = sub.try_svd(false, false, 5.0 * f64::EPSILON, super::lsq::SVD_ITERATIONS) else { return 0 };
        let sv = svd.singular_values;
        let max = sv.iter().copied().fold(0.0, f64::max);
        sv.iter().filter(|s| **s > tol * singular[0].max(max) && **s > 0.0).count()
    };
    let mut selected: Vec<usize> = (0..p).filter(|&i| identifiable[i]).collect();
    for i in (0..10).filter(|&i| !identifiable[i]) {
        let mut trial = selected.clone();
        trial.push(i);
        if rank_of(&trial) == trial.len() {
            selected = trial;
        }
    }
    selected.sort_unstable();
    if !selected.iter().any(|&i| i < 10) {
        return Err(IdimError::Payload {
            message: format!(
                "no parameter of a load on link {links} is excited by these data: its torques are zero (does the \
                 motion move the load?)"
            ),
        });
    }
    // Regrouping: an unselected column k = Σ c_i (selected columns) in scaled coordinates.
    let rs = nalgebra::DMatrix::from_fn(p, selected.len(), |r, c| f.r[r * p + selected[c]]);
    let mut absorbs: Vec<Vec<(&'static str, f64)>> = vec![Vec::new(); selected.len()];
    for kk in (0..10).filter(|kk| !selected.contains(kk)) {
        let col = nalgebra::DVector::from_fn(p, |r, _| f.r[r * p + kk]);
        let svd = rs.clone().try_svd(true, true, 5.0 * f64::EPSILON, super::lsq::SVD_ITERATIONS);
        if let Some(Ok(c)) = svd.map(|svd| svd.solve(&col, 1e-14)) {
            for (s, &i) in selected.iter().enumerate() {
                let coefficient = c[s] * f.scale[kk] / f.scale[i];
                if coefficient.abs() > 1e-9 {
                    absorbs[s].push((PAYLOAD_PARAMETERS[kk], coefficient));
                }
            }
        }
    }
    let sub = Observation {
        columns: selected.len(),
        joints: N,
        w: obs.w.chunks_exact(p).flat_map(|row| selected.iter().map(move |&i| row[i])).collect(),
        y: obs.y.clone(),
    };
    let sub_names: Vec<String> = selected.iter().map(|&i| all_names[i].clone()).collect();
    let est = estimate(&sub, &sub_names, &EstimateOptions { essential: None, ..options.estimate })?;
    let parameters: Vec<PayloadParameter> = selected
        .iter()
        .enumerate()
        .filter(|(_, i)| **i < 10)
        .map(|(s, &i)| PayloadParameter {
            index: i,
            name: PAYLOAD_PARAMETERS[i],
            identifiable: identifiable[i],
            absorbs: absorbs[s].clone(),
        })
        .collect();
    let mut ident = [false; 10];
    ident.copy_from_slice(&identifiable[..10]);
    let get = |name: &str| -> Option<(usize, f64)> {
        let i = PAYLOAD_PARAMETERS.iter().position(|n| *n == name)?;
        if !ident[i] {
            return None;
        }
        let c = est.index(name)?;
        Some((c, est.values[c]))
    };
    let mass = get("M").map(|(c, m)| (m, est.std[c]));
    let com = match (get("M"), get("MX"), get("MY"), get("MZ")) {
        (Some((cm, m)), Some(x), Some(y), Some(z)) if m != 0.0 => {
            let first = [x, y, z];
            let c = first.map(|(_, v)| v / m);
            let sd: [f64; 3] = std::array::from_fn(|a| {
                // c_a = MX_a / M: gradient (1/M, −MX_a/M²).
                let (ci, v) = first[a];
                let g = [(ci, 1.0 / m), (cm, -v / (m * m))];
                let cov = &est.covariance;
                let var: f64 = g.iter().flat_map(|&(i, gi)| g.iter().map(move |&(j, gj)| gi * gj * cov[(i, j)])).sum();
                var.max(0.0).sqrt()
            });
            Some((c, sd))
        }
        _ => None,
    };
    let inertia_com = match (com, mass, ["XX", "XY", "XZ", "YY", "YZ", "ZZ"].map(|n| get(n).map(|(_, v)| v))) {
        (Some((c, _)), Some((m, _)), [Some(xx), Some(xy), Some(xz), Some(yy), Some(yz), Some(zz)]) => {
            let io = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
            let c2 = c.iter().map(|v| v * v).sum::<f64>();
            Some(std::array::from_fn(|a| {
                std::array::from_fn(|b| io[a][b] - m * (if a == b { c2 } else { 0.0 } - c[a] * c[b]))
            }))
        }
        _ => None,
    };
    let predict = |s: &Prepared<N>| -> Validation<N> {
        // Measured torque minus the observation is the known robot's torque (both filtered alike).
        let o = load.observation(model, s);
        let sub_w: Vec<f64> = o.w.chunks_exact(p).flat_map(|row| selected.iter().map(move |&i| row[i])).collect();
        let sub = Observation { columns: selected.len(), joints: N, w: sub_w, y: o.y.clone() };
        let load_tau = sub.predict(&est.values);
        let samples = s.samples();
        let predicted: Vec<[f64; N]> = (0..samples.len())
            .map(|k| std::array::from_fn(|j| samples.tau[k][j] - o.y[k * N + j] + load_tau[k * N + j]))
            .collect();
        compare(&s.source, &samples.time, &samples.tau, predicted)
    };
    let fit = predict(&prepared);
    // As in `identify`: the held-out error at every sample between the edges.
    let validation = other.map(|o| predict(&o.every_sample()));
    Ok(PayloadIdentification {
        payload: Payload { link: links, identifiable: ident, parameters, estimate: est, mass, com, inertia_com },
        preprocessing: prepared.report.clone(),
        fit,
        validation,
    })
}
