//! The tuning strategy of the Slotine–Li controller as data: parameter groups, stages at given times that enable
//! groups per motion phase, freeze them, resume them from the current, the initial or a stored estimate, and change
//! the gains `K_P`, `K_D`, `Λ` and `Γ⁻¹` — read from TOML, or derived from the parameter graph
//! ([`influences_from_model`], [`Strategy::default_for`]).
//!
//! # Semantics
//!
//! Every base parameter has a *phase mask*: the motion phases ([`Phase`]) in which its estimate adapts. Before the
//! first stage every parameter adapts in every phase (the plain adaptation law; a strategy without stages is exactly
//! that). A stage, at its time `at`, changes only what it names, in this order:
//!
//! 1. `store = "NAME"` saves the current estimates (all of them) under `NAME`;
//! 2. `freeze = [GROUP, …]` sets the masks of the groups' parameters to none;
//! 3. `enable = { GROUP = [PHASE, …] }` sets the masks of the groups' parameters to the phases listed
//!    (`acceleration`, `constant_velocity`, `standstill`, or `all`); an empty list freezes;
//! 4. `resume = { GROUP = FROM }` sets the groups' estimates from `current` (no change), `initial` (the controller's
//!    initial estimates) or the name of an earlier `store`;
//! 5. `kp`, `kd`, `lambda` = `{ JOINT = VALUE }` set per-joint gains; `gamma_inverse = { GROUP or PARAMETER = VALUE }`
//!    sets adaptation gains `Γ⁻¹` (the update is `dα̂/dt = Γ⁻¹ Yᵀ s`) and `gamma_inverse_factor` multiplies them; in
//!    both, group entries are applied first and parameter entries after them, so the more specific one wins.
//!
//! The group `all` is predefined (every parameter). Group members are base-parameter names or patterns in which `*`
//! stands for any run of characters (`"FV*"`: every viscous friction; `"*4"`: every name ending in 4); a name that is
//! not a base parameter of the model, or a pattern that matches none, is an error. Stages must be in time order.
//! Every error names the group, parameter, phase, joint or stage at fault and carries the line and column.
//!
//! # Format
//!
//! ```
//! use generated::Scara;
//! use symdyn_control::strategy::{PhaseMask, Strategy};
//!
//! let text = r#"
//! [groups]
//! link4 = ["ZZ4", "MX4", "MY4", "IA4"]
//! friction4 = ["FV4"]
//! link3 = ["MR3", "IA3", "FV3"]
//! arm = ["ZZR1", "ZZR2", "MXR2", "MYR2", "IA2"]
//! friction = ["FV*"]               # a pattern: FV1 FV2 FV3 FV4
//!
//! [[stage]]
//! name = "last link first"
//! at = 0.0
//! freeze = ["all"]
//! enable = { link4 = ["acceleration"], friction4 = ["constant_velocity"] }
//!
//! [[stage]]
//! name = "link 3"
//! at = 4.0
//! store = "after_link4"
//! freeze = ["link4", "friction4"]
//! enable = { link3 = ["all"] }
//! kp = { q3 = 2000.0 }
//!
//! [[stage]]
//! name = "inner links"
//! at = 8.0
//! enable = { arm = ["acceleration", "constant_velocity"], friction = ["constant_velocity"] }
//! lambda = { q1 = 10.0, q2 = 10.0 }
//! gamma_inverse = { arm = 0.5, ZZR1 = 0.2 }
//!
//! [[stage]]
//! name = "everything, link 4 again from its stored value"
//! at = 12.0
//! enable = { link4 = ["acceleration"] }
//! resume = { link4 = "after_link4" }
//! gamma_inverse_factor = { all = 0.5 }
//! "#;
//! let strategy = Strategy::for_model(text, &Scara).expect("a valid strategy");
//! assert_eq!(strategy.stages().len(), 4);
//! assert_eq!(strategy.stages()[2].at, 8.0);
//! let link3 = strategy.group_index("link3").expect("defined");
//! assert_eq!(strategy.stages()[1].enable, vec![(link3, PhaseMask::ALL)]);
//! ```

pub mod default;
mod influences;
mod toml_format;

pub use influences::{ParameterInfluence, influences_from_model};

/// The parameter graph computed from a model's regressor (see [`influences_from_model`]).
pub use influences::Influences;

use crate::Phase;
use crate::gains::SlotineLiGains;

/// A position in a strategy file, 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, counted in characters.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

impl Location {
    /// The location of byte offset `offset` in `text` (clamped to the text's end).
    pub fn of_offset(text: &str, offset: usize) -> Location {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Location { line, column: text[line_start..offset].chars().count() + 1 }
    }
}

/// A strategy file or a derived strategy does not fit the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrategyError {
    /// The TOML is malformed or has a field the format does not know (message from the TOML parser).
    #[error("{at}: {message}")]
    Syntax {
        /// Where the parser stopped.
        at: Location,
        /// The parser's message.
        message: String,
    },
    /// A group lists a name that is not a base parameter of the model.
    #[error("{at}: group {group:?} lists {name:?}, which is not a base parameter of the model")]
    UnknownParameter {
        /// The unknown name.
        name: String,
        /// The group that lists it.
        group: String,
        /// Where the name is.
        at: Location,
    },
    /// A pattern in a group matches no base parameter.
    #[error("{at}: pattern {pattern:?} in group {group:?} matches no base parameter of the model")]
    PatternMatchesNothing {
        /// The pattern.
        pattern: String,
        /// The group that lists it.
        group: String,
        /// Where the pattern is.
        at: Location,
    },
    /// A group has no members.
    #[error("{at}: group {group:?} is empty")]
    EmptyGroup {
        /// The group.
        group: String,
        /// Where the group is defined.
        at: Location,
    },
    /// A group definition uses the predefined name `all`.
    #[error("{at}: the group name \"all\" is predefined (every parameter) and cannot be redefined")]
    ReservedGroupName {
        /// Where the definition is.
        at: Location,
    },
    /// A stage names a group that is not defined.
    #[error("{at}: {stage} names group {name:?}, which is not defined in [groups]")]
    UnknownGroup {
        /// The unknown group name.
        name: String,
        /// The stage (number from 1, and its name when it has one).
        stage: String,
        /// Where the name is.
        at: Location,
    },
    /// A phase name in `enable` is not one of `acceleration`, `constant_velocity`, `standstill`, `all`.
    #[error(
        "{at}: {stage} enables group {group:?} in phase {phase:?}; the phases are acceleration, constant_velocity, \
         standstill and all"
    )]
    BadPhase {
        /// The bad phase name.
        phase: String,
        /// The group it was given for.
        group: String,
        /// The stage.
        stage: String,
        /// Where the phase name is.
        at: Location,
    },
    /// A gain table names a joint the model does not have.
    #[error("{at}: {stage} sets {gain} of joint {name:?}, which the model does not have")]
    UnknownJoint {
        /// The unknown joint name.
        name: String,
        /// The gain table (`kp`, `kd`, `lambda`).
        gain: &'static str,
        /// The stage.
        stage: String,
        /// Where the name is.
        at: Location,
    },
    /// A `gamma_inverse` entry names neither a group nor a base parameter.
    #[error("{at}: {stage} sets {gain} of {name:?}, which is neither a group nor a base parameter")]
    UnknownGammaTarget {
        /// The unknown name.
        name: String,
        /// `gamma_inverse` or `gamma_inverse_factor`.
        gain: &'static str,
        /// The stage.
        stage: String,
        /// Where the name is.
        at: Location,
    },
    /// A `resume` names a store that no earlier (or the same) stage made.
    #[error(
        "{at}: {stage} resumes group {group:?} from {name:?}, which is neither current, initial nor a store made \
         by this or an earlier stage"
    )]
    UnknownStore {
        /// The unknown store name.
        name: String,
        /// The group being resumed.
        group: String,
        /// The stage.
        stage: String,
        /// Where the name is.
        at: Location,
    },
    /// Two stages store under the same name, or a store uses `current` or `initial`.
    #[error("{at}: {stage} stores under {name:?}, which is {reason}")]
    BadStoreName {
        /// The store name.
        name: String,
        /// "already used by an earlier stage" or "reserved".
        reason: &'static str,
        /// The stage.
        stage: String,
        /// Where the name is.
        at: Location,
    },
    /// A stage's time is negative, not finite, or earlier than the previous stage's.
    #[error("{at}: {stage} is at t = {value} s; {reason}")]
    BadTime {
        /// The stage.
        stage: String,
        /// The time given.
        value: f64,
        /// What is wrong ("times must be finite and non-negative", "stages must be in time order (previous at …)").
        reason: String,
        /// Where the time is.
        at: Location,
    },
    /// A gain value is not positive and finite.
    #[error("{at}: {stage} sets {gain} of {name:?} to {value}; it must be positive and finite")]
    BadValue {
        /// The gain table (`kp`, `kd`, `lambda`, `gamma_inverse`, `gamma_inverse_factor`).
        gain: &'static str,
        /// The joint, group or parameter.
        name: String,
        /// The value given.
        value: f64,
        /// The stage.
        stage: String,
        /// Where the value is.
        at: Location,
    },
    /// A stage changes nothing (it has only its time and name): most likely a misspelt or misplaced key.
    #[error(
        "{at}: {stage} changes nothing; give it store, freeze, enable, resume, kp, kd, lambda, gamma_inverse or \
         gamma_inverse_factor"
    )]
    EmptyStage {
        /// The stage.
        stage: String,
        /// Where the stage's time is.
        at: Location,
    },
    /// A stage both freezes and enables the same group.
    #[error("{at}: {stage} both freezes and enables group {group:?}")]
    FrozenAndEnabled {
        /// The group.
        group: String,
        /// The stage.
        stage: String,
        /// Where the enable entry is.
        at: Location,
    },
    /// The names given to [`Strategy::default_for`] differ from those of the parameter graph.
    #[error("parameter {index} is {name:?} but the parameter graph has {graph:?} there")]
    GraphMismatch {
        /// Position (0-based) of the first difference; the count when the lengths differ.
        index: usize,
        /// The name given (empty when missing).
        name: String,
        /// The graph's name (empty when missing).
        graph: String,
    },
    /// The duration given to [`Strategy::default_for`] is not positive and finite.
    #[error("the default strategy needs a positive, finite duration; got {duration} s")]
    BadDuration {
        /// The duration given.
        duration: f64,
    },
}

/// A set of motion phases (in which a parameter adapts), as bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct PhaseMask(u8);

impl PhaseMask {
    /// No phase: the parameter is frozen.
    pub const NONE: PhaseMask = PhaseMask(0);
    /// The acceleration phase only.
    pub const ACCELERATION: PhaseMask = PhaseMask(1);
    /// The constant-velocity phase only.
    pub const CONSTANT_VELOCITY: PhaseMask = PhaseMask(2);
    /// Standstill only.
    pub const STANDSTILL: PhaseMask = PhaseMask(4);
    /// Every phase.
    pub const ALL: PhaseMask = PhaseMask(7);

    /// The mask of one phase.
    pub const fn of(phase: Phase) -> PhaseMask {
        match phase {
            Phase::Acceleration => PhaseMask::ACCELERATION,
            Phase::ConstantVelocity => PhaseMask::CONSTANT_VELOCITY,
            Phase::Standstill => PhaseMask::STANDSTILL,
        }
    }
    /// Whether the mask contains `phase`.
    pub const fn contains(self, phase: Phase) -> bool {
        self.0 & PhaseMask::of(phase).0 != 0
    }
    /// The union of two masks.
    pub const fn union(self, other: PhaseMask) -> PhaseMask {
        PhaseMask(self.0 | other.0)
    }
    /// Whether no phase is in the mask.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// The phases in the mask, in the order acceleration, constant velocity, standstill.
    pub fn phases(self) -> impl Iterator<Item = Phase> {
        [Phase::Acceleration, Phase::ConstantVelocity, Phase::Standstill].into_iter().filter(move |p| self.contains(*p))
    }
    /// Parses a phase name of strategy files (`acceleration`, `constant_velocity`, `standstill`, `all`).
    pub fn parse(name: &str) -> Option<PhaseMask> {
        if name == "all" {
            return Some(PhaseMask::ALL);
        }
        Phase::ALL.into_iter().find(|p| p.key() == name).map(PhaseMask::of)
    }
}

impl std::fmt::Display for PhaseMask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_empty() {
            return f.write_str("frozen");
        }
        let names: Vec<&str> = self.phases().map(Phase::key).collect();
        f.write_str(&names.join("+"))
    }
}

/// A named set of base parameters (indices into the model's base parameters, ascending).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The group's name.
    pub name: String,
    /// Base-parameter indices, ascending, without repetition.
    pub parameters: Vec<usize>,
}

/// Where a group's estimates continue from at a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resume {
    /// The estimates as they are (no change).
    Current,
    /// The controller's initial estimates.
    Initial,
    /// A stored set of estimates (index into [`Strategy::store_names`]).
    Stored(usize),
}

/// One stage of a strategy: what changes at time `at` (see the module docs for the order of application).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Stage {
    /// An optional name, for messages and logs.
    pub name: Option<String>,
    /// The time (s) at which the stage takes effect: at the first sampling instant `t ≥ at`.
    pub at: f64,
    /// Store the current estimates under this store (index into [`Strategy::store_names`]).
    pub store: Option<usize>,
    /// Groups frozen (indices into [`Strategy::groups`]).
    pub freeze: Vec<usize>,
    /// Groups enabled, each with its phase mask.
    pub enable: Vec<(usize, PhaseMask)>,
    /// Groups whose estimates are reset.
    pub resume: Vec<(usize, Resume)>,
    /// New `K_P` entries (joint index, value).
    pub kp: Vec<(usize, f64)>,
    /// New `K_D` entries (joint index, value).
    pub kd: Vec<(usize, f64)>,
    /// New `Λ` entries (joint index, value, 1/s).
    pub lambda: Vec<(usize, f64)>,
    /// New adaptation gains `Γ⁻¹` (parameter index, value), group entries expanded; one entry per parameter, the more
    /// specific one when a group and a parameter both set it.
    pub gamma_inverse: Vec<(usize, f64)>,
    /// Factors on the adaptation gains `Γ⁻¹` (parameter index, factor), applied after `gamma_inverse`; one entry per
    /// parameter, as for `gamma_inverse`.
    pub gamma_inverse_factor: Vec<(usize, f64)>,
}

/// A validated tuning strategy for one model (its base-parameter and joint names).
#[derive(Debug, Clone, PartialEq)]
pub struct Strategy {
    parameter_names: Vec<String>,
    joint_names: Vec<String>,
    groups: Vec<Group>,
    stages: Vec<Stage>,
    store_names: Vec<String>,
}

/// The name of the predefined group of every parameter.
pub const ALL_GROUP: &str = "all";

impl Strategy {
    /// The plain adaptation law: every parameter adapts in every phase, no stages.
    pub fn tune_all(parameter_names: &[&str], joint_names: &[&str]) -> Strategy {
        Strategy {
            parameter_names: parameter_names.iter().map(|s| s.to_string()).collect(),
            joint_names: joint_names.iter().map(|s| s.to_string()).collect(),
            groups: vec![Group { name: ALL_GROUP.to_string(), parameters: (0..parameter_names.len()).collect() }],
            stages: Vec::new(),
            store_names: Vec::new(),
        }
    }

    /// Parses a strategy file (see the module docs) for a model with these base-parameter and joint names.
    pub fn from_toml(text: &str, parameter_names: &[&str], joint_names: &[&str]) -> Result<Strategy, StrategyError> {
        toml_format::parse(text, parameter_names, joint_names)
    }

    /// Parses a strategy file for `model`.
    pub fn for_model<M: crate::RobotModel<N, B>, const N: usize, const B: usize>(
        text: &str,
        model: &M,
    ) -> Result<Strategy, StrategyError> {
        Strategy::from_toml(text, &model.base_parameter_names(), &model.joint_names())
    }

    /// Writes the strategy in the file format; [`Strategy::from_toml`] reads it back to an equal strategy (group
    /// members are written as names, gains per parameter).
    pub fn to_toml(&self) -> String {
        toml_format::write(self)
    }

    /// The base-parameter names the strategy was validated against.
    pub fn parameter_names(&self) -> &[String] {
        &self.parameter_names
    }
    /// The joint names the strategy was validated against.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }
    /// The groups; the first is the predefined `all`.
    pub fn groups(&self) -> &[Group] {
        &self.groups
    }
    /// The index of a group by name.
    pub fn group_index(&self, name: &str) -> Option<usize> {
        self.groups.iter().position(|g| g.name == name)
    }
    /// The stages in time order.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }
    /// The names of the stores, in the order stages make them.
    pub fn store_names(&self) -> &[String] {
        &self.store_names
    }
    /// The labels and times of the stages that start after `duration` seconds: in a run of that length they never
    /// apply (a caller warns of them).
    pub fn stages_after(&self, duration: f64) -> Vec<(String, f64)> {
        (0..self.stages.len())
            .filter(|&i| self.stages[i].at > duration)
            .map(|i| (self.stage_label(i), self.stages[i].at))
            .collect()
    }

    /// The label of stage `index` in messages: `stage 2 "link 3"` (numbered from 1).
    pub fn stage_label(&self, index: usize) -> String {
        stage_label(index, self.stages.get(index).and_then(|s| s.name.as_deref()))
    }
}

pub(crate) fn stage_label(index: usize, name: Option<&str>) -> String {
    match name {
        Some(name) => format!("stage {} {:?}", index + 1, name),
        None => format!("stage {}", index + 1),
    }
}

/// The run-time state of a strategy inside a controller: the phase masks in force, the next stage, the stores.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyState<const B: usize> {
    masks: [PhaseMask; B],
    next_stage: usize,
    stored: Vec<[f64; B]>,
}

/// A tolerance on stage times, so that a stage at 1.0 s fires at a sampling instant computed as 0.999999999999.
const TIME_TOLERANCE: f64 = 1e-9;

impl<const B: usize> StrategyState<B> {
    /// The state before the first stage: every parameter adapts in every phase.
    pub fn new(strategy: &Strategy) -> StrategyState<B> {
        StrategyState { masks: [PhaseMask::ALL; B], next_stage: 0, stored: vec![[0.0; B]; strategy.store_names.len()] }
    }
    /// The phase masks in force.
    pub fn masks(&self) -> &[PhaseMask; B] {
        &self.masks
    }
    /// The number of stages applied so far.
    pub fn stages_applied(&self) -> usize {
        self.next_stage
    }
    /// A stored set of estimates (index into [`Strategy::store_names`]), if it has been made.
    pub fn stored(&self, index: usize) -> Option<&[f64; B]> {
        self.stored.get(index)
    }

    /// Applies every stage due at time `t` that has not been applied yet; returns how many were applied.
    /// Allocation-free.
    pub fn advance<const N: usize>(
        &mut self,
        strategy: &Strategy,
        t: f64,
        estimates: &mut [f64; B],
        initial: &[f64; B],
        gains: &mut SlotineLiGains<N, B>,
    ) -> usize {
        let mut applied = 0;
        while let Some(stage) = strategy.stages.get(self.next_stage) {
            if stage.at > t + TIME_TOLERANCE * t.abs().max(1.0) {
                break;
            }
            self.apply(strategy, stage, estimates, initial, gains);
            self.next_stage += 1;
            applied += 1;
        }
        applied
    }

    fn apply<const N: usize>(
        &mut self,
        strategy: &Strategy,
        stage: &Stage,
        estimates: &mut [f64; B],
        initial: &[f64; B],
        gains: &mut SlotineLiGains<N, B>,
    ) {
        if let Some(store) = stage.store {
            self.stored[store] = *estimates;
        }
        for &group in &stage.freeze {
            for &p in &strategy.groups[group].parameters {
                self.masks[p] = PhaseMask::NONE;
            }
        }
        for &(group, mask) in &stage.enable {
            for &p in &strategy.groups[group].parameters {
                self.masks[p] = mask;
            }
        }
        for &(group, resume) in &stage.resume {
            for &p in &strategy.groups[group].parameters {
                match resume {
                    Resume::Current => {}
                    Resume::Initial => estimates[p] = initial[p],
                    Resume::Stored(k) => estimates[p] = self.stored[k][p],
                }
            }
        }
        for &(j, v) in &stage.kp {
            gains.kp[j] = v;
        }
        for &(j, v) in &stage.kd {
            gains.kd[j] = v;
        }
        for &(j, v) in &stage.lambda {
            gains.lambda[j] = v;
        }
        for &(p, v) in &stage.gamma_inverse {
            gains.gamma_inverse[p] = v;
        }
        for &(p, v) in &stage.gamma_inverse_factor {
            gains.gamma_inverse[p] *= v;
        }
    }
}
