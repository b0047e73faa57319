//! The motion phases of a path and the kinds of term through which a parameter acts on a joint torque: the one
//! definition that the parameter graph of the engine, the tuning strategy of the adaptive controller and the
//! trajectories share.

/// A section of a path, as the tuning strategy switches parameters on and off. The declaration order —
/// standstill, constant velocity, acceleration — is the order in which a stage identifies its parameters: each
/// phase adds the terms of one more kind to those of the phases before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Phase {
    /// `q̇ = q̈ = 0`: gravity and offsets only.
    Standstill,
    /// `q̈ = 0`, `q̇ ≠ 0`: Coriolis/centripetal, viscous and Coulomb terms join gravity.
    ConstantVelocity,
    /// `q̈ ≠ 0`: inertia joins every other term.
    Acceleration,
}

impl Phase {
    /// All phases, in their order.
    pub const ALL: [Phase; 3] = [Phase::Standstill, Phase::ConstantVelocity, Phase::Acceleration];

    /// The readable name (`constant velocity`).
    pub fn name(self) -> &'static str {
        match self {
            Phase::Standstill => "standstill",
            Phase::ConstantVelocity => "constant velocity",
            Phase::Acceleration => "acceleration",
        }
    }

    /// The identifier used in files (`constant_velocity`, the serde name).
    pub fn key(self) -> &'static str {
        match self {
            Phase::Standstill => "standstill",
            Phase::ConstantVelocity => "constant_velocity",
            Phase::Acceleration => "acceleration",
        }
    }
}

/// The term of the joint torque `τ = H q̈ + C q̇ + D + Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo` through which a parameter acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum TermKind {
    /// `H q̈` and `Ia q̈`: proportional to an acceleration.
    Inertia,
    /// `C(q, q̇) q̇`: centripetal and Coriolis terms, quadratic in the velocities.
    Coriolis,
    /// `D(q)`: depends on the posture only, of a parameter that is not an offset.
    Gravity,
    /// `Fv q̇`: proportional to a velocity.
    Viscous,
    /// `Fc sign(q̇)`: the sign of a velocity.
    Coulomb,
    /// `Fo`: a constant of an offset parameter.
    Offset,
}

impl TermKind {
    /// All kinds, in their order.
    pub const ALL: [TermKind; 6] = [
        TermKind::Inertia,
        TermKind::Coriolis,
        TermKind::Gravity,
        TermKind::Viscous,
        TermKind::Coulomb,
        TermKind::Offset,
    ];

    /// The lowercase name (the serde name).
    pub fn name(self) -> &'static str {
        match self {
            TermKind::Inertia => "inertia",
            TermKind::Coriolis => "coriolis",
            TermKind::Gravity => "gravity",
            TermKind::Viscous => "viscous",
            TermKind::Coulomb => "coulomb",
            TermKind::Offset => "offset",
        }
    }

    /// The phases in which a term of this kind is not zero along a path, in [`Phase`] order: an inertia term only
    /// while accelerating; a velocity term (Coriolis, viscous, Coulomb) whenever the joints move, accelerating or
    /// not; a gravity or offset term in every phase. The first of them is the phase that isolates the term from the
    /// kinds that come later (a stage identifies gravity at standstill, friction at constant velocity, inertia
    /// while accelerating).
    pub fn phases(self) -> &'static [Phase] {
        match self {
            TermKind::Inertia => &[Phase::Acceleration],
            TermKind::Coriolis | TermKind::Viscous | TermKind::Coulomb => {
                &[Phase::ConstantVelocity, Phase::Acceleration]
            }
            TermKind::Gravity | TermKind::Offset => &Phase::ALL,
        }
    }

    /// The first phase in which a term of this kind acts (see [`TermKind::phases`]).
    pub fn first_phase(self) -> Phase {
        self.phases()[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_acts_in_the_phases_after_its_first_one() {
        for kind in TermKind::ALL {
            let phases = kind.phases();
            let first = kind.first_phase();
            let want: &[Phase] = match first {
                Phase::Standstill => &Phase::ALL,
                Phase::ConstantVelocity => &Phase::ALL[1..],
                Phase::Acceleration => &Phase::ALL[2..],
            };
            assert_eq!(phases, want, "{kind:?}");
        }
    }
}
