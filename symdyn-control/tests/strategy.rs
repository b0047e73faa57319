//! Strategy files: a good one parses and is applied inside the Slotine–Li controller (masks per phase, freezing,
//! resuming from the current, the initial and a stored value, gain changes at their times); bad ones give errors that
//! name the problem and its line; the writer's output reads back to the same strategy.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

use generated::Scara;
use symdyn_control::strategy::{Location, PhaseMask, Resume};
use symdyn_control::{
    Controller, Measurement, Phase, Reference, RobotModel, SlotineLi, SlotineLiGains, Strategy, StrategyError,
};

const GOOD: &str = r#"
[groups]
link4 = ["ZZ4", "MX4", "MY4", "IA4", "FV4"]
link3 = ["MR3", "IA3", "FV3"]
friction = ["FV*"]

[[stage]]
name = "last link"
at = 0.0
freeze = ["all"]
enable = { link4 = ["acceleration"] }

[[stage]]
name = "link 3"
at = 0.1
store = "before_link3"
enable = { link3 = ["all"] }
kp = { q3 = 123.0 }

[[stage]]
name = "again"
at = 0.2
enable = { link4 = ["constant_velocity", "standstill"] }
resume = { link4 = "initial", link3 = "before_link3", friction = "current" }
lambda = { q1 = 7.0 }
gamma_inverse = { link3 = 2.0, FV3 = 3.0 }
gamma_inverse_factor = { ZZ4 = 0.5 }
"#;

fn parse(text: &str) -> Result<Strategy, StrategyError> {
    Strategy::for_model(text, &Scara)
}

fn index(name: &str) -> usize {
    Scara.base_parameter_names().iter().position(|n| *n == name).expect("a SCARA parameter")
}

fn gains() -> SlotineLiGains<4, 15> {
    SlotineLiGains { lambda: [10.0; 4], kp: [50.0; 4], kd: [10.0; 4], gamma_inverse: [0.1; 15] }
}

/// A measurement off the reference, so that s ≠ 0 and every excited parameter moves when allowed to.
fn off_reference(phase: Phase) -> (Measurement<4>, Reference<4>) {
    let reference =
        Reference { q: [0.3, -0.4, 0.1, 0.8], qd: [0.5, 0.4, 0.05, -0.6], qdd: [1.0, -2.0, 0.3, 1.5], phase };
    let measured = Measurement { q: [0.25, -0.35, 0.09, 0.7], qd: [0.2, 0.6, 0.0, -0.2], current: None };
    (measured, reference)
}

#[test]
fn a_good_file_parses_into_groups_and_stages() {
    let s = parse(GOOD).expect("a valid strategy");
    let names: Vec<&str> = s.groups().iter().map(|g| g.name.as_str()).collect();
    assert_eq!(names, ["all", "link4", "link3", "friction"], "groups in file order after the predefined one");
    let friction = &s.groups()[3].parameters;
    assert_eq!(friction, &vec![index("FV1"), index("FV2"), index("FV3"), index("FV4")], "pattern FV*");
    assert_eq!(s.stages().len(), 3);
    assert_eq!(s.store_names(), ["before_link3"]);
    let again = &s.stages()[2];
    assert_eq!(again.enable, vec![(1, PhaseMask::CONSTANT_VELOCITY.union(PhaseMask::STANDSTILL))]);
    assert_eq!(again.resume, vec![(1, Resume::Initial), (2, Resume::Stored(0)), (3, Resume::Current)]);
    // Group entry first, then the parameter overrides it.
    let gamma: Vec<(usize, f64)> = again.gamma_inverse.clone();
    assert_eq!(gamma, vec![(index("MR3"), 2.0), (index("IA3"), 2.0), (index("FV3"), 3.0)]);
    assert_eq!(s.stage_label(1), "stage 2 \"link 3\"");
}

#[test]
fn the_strategy_is_applied_at_its_times_and_phases() {
    let truth = Scara.nominal_base_parameters();
    let initial: [f64; 15] = std::array::from_fn(|i| 2.0 * truth[i] + 0.01);
    let strategy = parse(GOOD).expect("valid");
    let mut c = SlotineLi::new(Scara, gains(), initial).and_then(|c| c.with_strategy(strategy)).expect("valid");
    let link4 = ["ZZ4", "MX4", "MY4", "IA4", "FV4"].map(index);
    let link3 = ["MR3", "IA3", "FV3"].map(index);
    let dt = 0.005;
    let phases = [Phase::Acceleration, Phase::ConstantVelocity, Phase::Standstill];
    // Stage 1 (t < 0.1): only link 4 adapts, and only while accelerating.
    for k in 0..20 {
        let t = k as f64 * dt;
        let phase = phases[k % 3];
        let before = *c.parameter_estimates();
        let (m, r) = off_reference(phase);
        c.step(t, dt, &m, &r);
        assert_eq!(c.gains().kp[2], 50.0, "kp of q3 before its stage, t = {t}");
        for i in 0..15 {
            let moved = c.parameter_estimates()[i] != before[i];
            let want = phase == Phase::Acceleration && link4.contains(&i);
            assert_eq!(moved, want, "t = {t}, {phase:?}: parameter {i} moved = {moved}, want {want}");
        }
    }
    // Stage 2 at t = 0.1 (20 · 0.005, rounded): the store holds the estimates of that instant, kp of q3 changes.
    let at_store = *c.parameter_estimates();
    let (m, r) = off_reference(Phase::Standstill);
    c.step(20.0 * dt, dt, &m, &r);
    assert_eq!(c.strategy_state().stages_applied(), 2);
    assert_eq!(c.strategy_state().stored(0), Some(&at_store), "the store is made before the step's update");
    assert_eq!(c.gains().kp, [50.0, 50.0, 123.0, 50.0]);
    for i in 0..15 {
        let moved = c.parameter_estimates()[i] != at_store[i];
        assert_eq!(moved, link3.contains(&i), "standstill in stage 2: parameter {i} moved = {moved}");
    }
    for k in 21..40 {
        let (m, r) = off_reference(phases[k % 3]);
        c.step(k as f64 * dt, dt, &m, &r);
    }
    // Stage 3 at t = 0.2: link 4 back to its initial values, link 3 to the store, friction as it was.
    let before = *c.parameter_estimates();
    assert_eq!(c.advance_strategy(0.2), 1, "one stage due at t = 0.2");
    let now = c.parameter_estimates();
    for i in 0..15 {
        let want = if link4.contains(&i) {
            initial[i]
        } else if link3.contains(&i) {
            at_store[i]
        } else {
            before[i]
        };
        assert_eq!(now[i], want, "parameter {i} after the resume: got {}, want {want}", now[i]);
    }
    let g = c.gains();
    assert_eq!(g.lambda, [7.0, 10.0, 10.0, 10.0]);
    assert_eq!(g.gamma_inverse[index("MR3")], 2.0);
    assert_eq!(g.gamma_inverse[index("FV3")], 3.0);
    assert_eq!(g.gamma_inverse[index("ZZ4")], 0.05);
    assert_eq!(g.gamma_inverse[index("FV1")], 0.1);
    // Link 4 now adapts at constant velocity and standstill, not while accelerating.
    assert_eq!(c.adaptation_mask(Phase::Acceleration)[index("ZZ4")], 0.0);
    assert_eq!(c.adaptation_mask(Phase::Standstill)[index("ZZ4")], 1.0);
    assert_eq!(c.adaptation_mask(Phase::Standstill)[index("ZZR1")], 0.0, "still frozen since stage 1");
    assert_eq!(c.advance_strategy(10.0), 0, "no stage left");
}

/// Parses `text`, expects an error, and checks its location.
fn error_of(text: &str, line: usize) -> StrategyError {
    let err = parse(text).expect_err("an invalid strategy");
    let at = match &err {
        StrategyError::Syntax { at, .. }
        | StrategyError::UnknownParameter { at, .. }
        | StrategyError::PatternMatchesNothing { at, .. }
        | StrategyError::EmptyGroup { at, .. }
        | StrategyError::ReservedGroupName { at }
        | StrategyError::UnknownGroup { at, .. }
        | StrategyError::BadPhase { at, .. }
        | StrategyError::UnknownJoint { at, .. }
        | StrategyError::UnknownGammaTarget { at, .. }
        | StrategyError::UnknownStore { at, .. }
        | StrategyError::BadStoreName { at, .. }
        | StrategyError::BadTime { at, .. }
        | StrategyError::BadValue { at, .. }
        | StrategyError::FrozenAndEnabled { at, .. }
        | StrategyError::EmptyStage { at, .. } => *at,
        other => panic!("error without a location: {other}"),
    };
    assert_eq!(at.line, line, "line of {err}");
    let place = format!("line {}, column {}: ", at.line, at.column);
    assert!(err.to_string().starts_with(&place), "message {err}");
    err
}

#[test]
fn a_stage_that_changes_nothing_is_an_error_and_late_stages_are_listed() {
    // Only a name and a time: a misspelt key in a table the format does not deny would end up here.
    let err = error_of("[[stage]]\nname = \"wait\"\nat = 1.0\n\n[[stage]]\nat = 2.0\nfreeze = [\"all\"]\n", 3);
    assert!(matches!(&err, StrategyError::EmptyStage { stage, .. } if stage == "stage 1 \"wait\""), "{err}");
    assert!(err.to_string().contains("changes nothing"), "{err}");
    let strategy =
        parse("[[stage]]\nat = 1.0\nfreeze = [\"all\"]\n\n[[stage]]\nat = 90.0\nenable = { all = [\"all\"] }\n")
            .expect("valid");
    assert_eq!(strategy.stages_after(60.0), vec![("stage 2".to_string(), 90.0)]);
    assert!(strategy.stages_after(90.0).is_empty(), "a stage at the last instant applies");
    // A parser message spread over lines is one line in the error.
    let err = error_of("[[stage]]\nat = 0.0\nkp = { q1 = \n", 3);
    assert!(!err.to_string().contains('\n'), "{err}");
}

#[test]
fn bad_files_name_the_problem_and_its_line() {
    let err = error_of("[groups]\nlink4 = [\"ZZ4\"]\n\n[[stage]]\nat = 0.0\nfreeze = [\"link5\"]\n", 6);
    assert!(
        matches!(&err, StrategyError::UnknownGroup { name, stage, .. } if name == "link5" && stage == "stage 1"),
        "got {err}"
    );
    assert_eq!(err.to_string(), "line 6, column 11: stage 1 names group \"link5\", which is not defined in [groups]");

    let err = error_of("[groups]\nlink4 = [\"ZZ4\",\n  \"ZZ9\"]\n", 3);
    assert!(
        matches!(&err, StrategyError::UnknownParameter { name, group, .. } if name == "ZZ9" && group == "link4"),
        "{err}"
    );

    let err = error_of("[groups]\ng = [\"ZZ4\"]\n[[stage]]\nname = \"x\"\nat = 1\nenable = { g = [\"cruise\"] }\n", 6);
    assert!(
        matches!(&err, StrategyError::BadPhase { phase, stage, .. } if phase == "cruise" && stage == "stage 1 \"x\""),
        "{err}"
    );

    let err = error_of("[groups]\ng = [\"ZZ4\"\n[[stage]]\n", 3);
    assert!(matches!(&err, StrategyError::Syntax { .. }), "malformed TOML: {err}");

    let err = error_of("[[stage]]\nat = 0.0\nenabel = { all = [\"all\"] }\n", 3);
    assert!(err.to_string().contains("enabel"), "the unknown field is named: {err}");

    let err = error_of("[groups]\ng = [\"XX*\"]\n", 2);
    assert!(matches!(&err, StrategyError::PatternMatchesNothing { pattern, .. } if pattern == "XX*"), "{err}");

    let err = error_of("[groups]\nall = [\"ZZ4\"]\n", 2);
    assert!(matches!(&err, StrategyError::ReservedGroupName { .. }), "{err}");

    let err = error_of("[[stage]]\nat = 0.0\nresume = { all = \"later\" }\n", 3);
    assert!(matches!(&err, StrategyError::UnknownStore { name, .. } if name == "later"), "{err}");

    let err = error_of("[[stage]]\nat = 2.0\nfreeze = [\"all\"]\n[[stage]]\nat = 1.0\n", 5);
    assert!(
        matches!(&err, StrategyError::BadTime { stage, value, .. } if stage == "stage 2" && *value == 1.0),
        "{err}"
    );

    let err = error_of("[[stage]]\nat = 0.0\nkp = { q9 = 1.0 }\n", 3);
    assert!(matches!(&err, StrategyError::UnknownJoint { name, gain: "kp", .. } if name == "q9"), "{err}");

    let err = error_of("[[stage]]\nat = 0.0\n\nkd = { q1 = -1.0 }\n", 4);
    assert!(matches!(&err, StrategyError::BadValue { gain: "kd", name, .. } if name == "q1"), "{err}");

    let err = error_of("[[stage]]\nat = 0.0\ngamma_inverse = { ZZ9 = 1.0 }\n", 3);
    assert!(matches!(&err, StrategyError::UnknownGammaTarget { name, .. } if name == "ZZ9"), "{err}");

    let err = error_of("[[stage]]\nat = 0.0\nstore = \"a\"\n[[stage]]\nat = 1.0\nstore = \"a\"\n", 6);
    assert!(matches!(&err, StrategyError::BadStoreName { name, .. } if name == "a"), "{err}");

    let err = error_of("[[stage]]\nat = 0.0\nfreeze = [\"all\"]\nenable = { all = [\"all\"] }\n", 4);
    assert!(matches!(&err, StrategyError::FrozenAndEnabled { group, .. } if group == "all"), "{err}");
}

#[test]
fn locations_count_lines_and_characters() {
    let text = "ab\nçd\n";
    assert_eq!(Location::of_offset(text, 0), Location { line: 1, column: 1 });
    assert_eq!(Location::of_offset(text, 3), Location { line: 2, column: 1 });
    // 'ç' is two bytes; the offset after it is column 2.
    assert_eq!(Location::of_offset(text, 5), Location { line: 2, column: 2 });
    assert_eq!(Location::of_offset(text, 100), Location { line: 3, column: 1 });
}

#[test]
fn the_writer_reads_back_to_the_same_strategy() {
    let s = parse(GOOD).expect("valid");
    let written = s.to_toml();
    let back = parse(&written).unwrap_or_else(|e| panic!("{e}\n{written}"));
    assert_eq!(back, s, "written:\n{written}");
}

#[test]
fn a_strategy_for_another_model_is_refused() {
    let s = Strategy::tune_all(&["A", "B"], &["q1"]);
    let err = SlotineLi::new(Scara, gains(), Scara.nominal_base_parameters())
        .and_then(|c| c.with_strategy(s))
        .expect_err("names differ");
    assert!(err.to_string().contains("parameter 0"), "got {err}");
}
