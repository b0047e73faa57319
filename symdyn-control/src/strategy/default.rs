//! The default strategy derived from the parameter graph: everything tuned from the start under phase masks that
//! match what excites each parameter, then the links finished from the last one backwards by lowering their rates.
//!
//! # Reasoning
//!
//! 1. *Phase masks.* At standstill the regressor columns of inertia and velocity terms are made of the error signals
//!    only (`q̇_r = Λe`, `q̈_r = −Λq̇`), so their update correlates errors with errors and drifts, picking up noise,
//!    quantisation and the gravity terms' errors. Gravity and offset terms are the only ones the reference excites
//!    there, the cleanest signal they get: they adapt in every phase, everything else only while moving.
//!    Masking the inertia-only terms out of the constant-velocity sections as well (the graph's strict reading) was
//!    tried on the SCARA and made the estimates worse (mean relative error 4.2 against 2.1 after 60 s from 5×
//!    estimates): the transients of the moves carry inertia errors into those sections, which the remaining
//!    parameters then absorb.
//! 2. *Everything together first.* All groups adapt from the start (half the run): the coupled errors of 5× initial
//!    estimates shrink fastest when every parameter takes its share of the correction. Tuning the last link alone
//!    first does not work with the Slotine–Li update, whose `Yᵀ s` carries the inner joints' errors into the outer
//!    parameters too.
//! 3. *Backward order of the links.* The last joint's torque depends on the last link's parameters only, so they are
//!    the best determined and settle first; from mid-run the links are finished from the last one backwards, one per
//!    stage, by lowering their rates `Γ⁻¹` (factor 0.25): the estimates then average their fluctuation down. This is
//!    a soft freeze: freezing a link outright at that point was tried as well and was worse (after 300 s of the
//!    SCARA's work cycle, mean relative error 1.2 against 0.5 with the lowered rates, 0.8 for the plain law), since
//!    a link is frozen with whatever error it still has and the inner links then absorb it. Strategy files can
//!    still `freeze` where a run shows a group finished.
//! 4. Parameters that act on no joint (unidentifiable columns) are frozen from the start.

use super::{Group, Influences, PhaseMask, Stage, Strategy, StrategyError};

/// The group label of a phase mask in the default strategy.
fn kind_label(mask: PhaseMask) -> &'static str {
    if mask == PhaseMask::ALL { "always" } else { "moving" }
}

/// The rate factor a link gets when it is finished.
const FINISHING_FACTOR: f64 = 0.25;

impl Strategy {
    /// The default strategy for base parameters `names` from their parameter graph `influences` (made by
    /// [`super::influences_from_model`]) over a run of `duration` seconds (see [`super::default`] for the
    /// reasoning): groups `link{j}_always` (gravity-type: every phase) and `link{j}_moving` (acceleration and constant
    /// velocity), and `unexcited` (frozen); a first stage enabling every group under its mask; from `duration / 2`
    /// one stage per link, from the last one backwards, lowering its rates `Γ⁻¹` by 0.25.
    pub fn default_for(names: &[&str], influences: &Influences, duration: f64) -> Result<Strategy, StrategyError> {
        let graph = influences.parameter_names();
        for index in 0..names.len().max(graph.len()) {
            let (a, b) = (names.get(index).copied(), graph.get(index).copied());
            if a != b {
                return Err(StrategyError::GraphMismatch {
                    index,
                    name: a.unwrap_or("").to_string(),
                    graph: b.unwrap_or("").to_string(),
                });
            }
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(StrategyError::BadDuration { duration });
        }
        let joint_names: Vec<&str> = influences.joint_names.iter().map(String::as_str).collect();
        let mut strategy = Strategy::tune_all(names, &joint_names);
        let n = joint_names.len();
        let moving = PhaseMask::ACCELERATION.union(PhaseMask::CONSTANT_VELOCITY);
        // Gravity-type parameters adapt always, every other excited one while moving (see the module docs).
        let mask_of = |i: usize| {
            if influences.parameters[i].phases.contains(crate::Phase::Standstill) { PhaseMask::ALL } else { moving }
        };
        let kinds = [PhaseMask::ALL, moving];
        // Groups per link, last link first, and per kind of excitation.
        let mut link_groups: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut first =
            Stage { name: Some("everything, masked by excitation".to_string()), at: 0.0, ..Stage::default() };
        for link in (0..n).rev() {
            for mask in kinds {
                let parameters: Vec<usize> = (0..names.len())
                    .filter(|&i| influences.parameters[i].link == Some(link) && mask_of(i) == mask)
                    .collect();
                if parameters.is_empty() {
                    continue;
                }
                strategy.groups.push(Group { name: format!("link{}_{}", link + 1, kind_label(mask)), parameters });
                let group = strategy.groups.len() - 1;
                link_groups[link].push(group);
                first.enable.push((group, mask));
            }
        }
        let unexcited: Vec<usize> = (0..names.len()).filter(|&i| influences.parameters[i].link.is_none()).collect();
        if !unexcited.is_empty() {
            strategy.groups.push(Group { name: "unexcited".to_string(), parameters: unexcited });
            first.freeze.push(strategy.groups.len() - 1);
        }
        strategy.stages.push(first);

        // From mid-run, one stage per link from the last backwards: lower its rates.
        let links: Vec<usize> = (0..n).rev().filter(|&l| !link_groups[l].is_empty()).collect();
        let stage_length = 0.5 * duration / links.len().max(1) as f64;
        for (k, &link) in links.iter().enumerate() {
            let parameters = link_groups[link].iter().flat_map(|&g| strategy.groups[g].parameters.iter().copied());
            strategy.stages.push(Stage {
                name: Some(format!("finishing link {}", link + 1)),
                at: 0.5 * duration + k as f64 * stage_length,
                gamma_inverse_factor: parameters.map(|p| (p, FINISHING_FACTOR)).collect(),
                ..Stage::default()
            });
        }
        Ok(strategy)
    }
}
