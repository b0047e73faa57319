//! The numeric parameter graph of the SCARA and the PUMA 560 against the known structure and against the model's
//! mass matrix and gravity torques; the default strategy derived from it, in the backward order of the links.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

use generated::{Puma560, Scara};
use symdyn_control::strategy::{Influences, PhaseMask, influences_from_model};
use symdyn_control::{RobotModel, Strategy, StrategyError};

fn scara() -> Influences {
    influences_from_model(&Scara, 7)
}

#[test]
fn scara_frictions_act_on_their_own_joint_through_velocity_only() {
    let graph = scara();
    for j in 0..4 {
        let p = graph.get(&format!("FV{}", j + 1)).expect("a SCARA parameter");
        assert_eq!(p.joints, vec![j], "{} joints", p.name);
        assert_eq!(p.velocity_joints, vec![j], "{} velocity joints", p.name);
        assert!(p.inertia_joints.is_empty() && p.gravity_joints.is_empty(), "{}: {p:?}", p.name);
        assert_eq!(p.phases, PhaseMask::ACCELERATION.union(PhaseMask::CONSTANT_VELOCITY), "{}", p.name);
        assert_eq!(p.link, Some(j));
    }
    for j in 1..4 {
        let p = graph.get(&format!("IA{}", j + 1)).expect("a SCARA parameter");
        assert_eq!((p.joints.clone(), p.inertia_joints.clone()), (vec![j], vec![j]), "{}", p.name);
        assert_eq!(p.phases, PhaseMask::ACCELERATION, "{}", p.name);
    }
}

#[test]
fn scara_mass_of_links_3_and_4_acts_on_joint_3_through_gravity() {
    let graph = scara();
    let mr3 = graph.get("MR3").expect("a SCARA parameter");
    assert_eq!(mr3.gravity_joints, vec![2], "MR3 gravity joints");
    assert_eq!(mr3.phases, PhaseMask::ALL);
    assert_eq!(mr3.link, Some(2));
    // No other parameter acts through gravity: the arm is horizontal except the vertical slide.
    for p in graph.parameters.iter().filter(|p| p.name != "MR3") {
        assert!(p.gravity_joints.is_empty(), "{} acts through gravity on {:?}", p.name, p.gravity_joints);
    }
}

#[test]
fn scara_link_4_parameters_act_on_joint_4() {
    let graph = scara();
    for name in ["ZZ4", "MX4", "MY4", "IA4", "FV4"] {
        let p = graph.get(name).expect("a SCARA parameter");
        assert!(p.joints.contains(&3), "{name} joints {:?}", p.joints);
        assert_eq!(p.link, Some(3), "{name} link");
        assert!(!p.joints.contains(&2), "{name} acts on the slide (joint 3): {:?}", p.joints);
    }
    // The link-1 inertia acts on joint 1 alone.
    assert_eq!(graph.get("ZZR1").map(|p| p.joints.clone()), Some(vec![0]));
}

#[test]
fn inertia_and_gravity_joints_agree_with_the_mass_matrix_and_gravity_torques() {
    // Independent evaluation: the mass matrix and gravity torques of a unit parameter vector e_i at random states.
    check_against_model(&Scara, &scara());
    check_against_model(&Puma560, &influences_from_model(&Puma560, 3));
}

fn check_against_model<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, graph: &Influences) {
    let states: Vec<[f64; N]> =
        (0..8).map(|k| std::array::from_fn(|j| 0.3 + 0.7 * ((k * N + j) as f64 * 1.618).sin())).collect();
    for i in 0..B {
        let mut e = [0.0; B];
        e[i] = 1.0;
        let mut inertia = [false; N];
        let mut gravity = [false; N];
        for q in &states {
            let h = model.mass_matrix(q, &e);
            let g = model.gravity_torques(q, &e);
            for j in 0..N {
                inertia[j] |= h[j].iter().any(|x| x.abs() > 1e-12);
                gravity[j] |= g[j].abs() > 1e-12;
            }
        }
        let p = &graph.parameters[i];
        let want_inertia: Vec<usize> = (0..N).filter(|&j| inertia[j]).collect();
        assert_eq!(p.inertia_joints, want_inertia, "{} inertia joints: graph vs mass matrix", p.name);
        // Gravity from the graph also counts constant offsets (FOj), which gravity_torques leaves out.
        let want_gravity: Vec<usize> = (0..N).filter(|&j| gravity[j]).collect();
        if p.name.starts_with("FO") {
            assert!(want_gravity.is_empty() && p.gravity_joints.len() == 1, "{}: {:?}", p.name, p.gravity_joints);
        } else {
            assert_eq!(p.gravity_joints, want_gravity, "{} gravity joints: graph vs gravity torques", p.name);
        }
    }
}

#[test]
fn puma_coulomb_friction_and_offsets() {
    let graph = influences_from_model(&Puma560, 3);
    for j in 0..6 {
        let fc = graph.get(&format!("FC{}", j + 1)).expect("a PUMA parameter");
        assert_eq!((fc.joints.clone(), fc.velocity_joints.clone()), (vec![j], vec![j]), "FC{}", j + 1);
        let fo = graph.get(&format!("FO{}", j + 1)).expect("a PUMA parameter");
        assert_eq!((fo.gravity_joints.clone(), fo.phases), (vec![j], PhaseMask::ALL), "FO{}", j + 1);
    }
}

#[test]
fn the_default_strategy_goes_from_the_last_link_backwards() {
    let graph = scara();
    let names = Scara.base_parameter_names();
    let s = Strategy::default_for(&names, &graph, 40.0).expect("a default strategy");
    // Groups (after the predefined "all") are ordered from link 4 down to link 1.
    let links: Vec<u32> = s.groups()[1..]
        .iter()
        .map(|g| g.name.trim_start_matches("link").chars().next().and_then(|c| c.to_digit(10)).expect("linkN_…"))
        .collect();
    assert!(links.windows(2).all(|w| w[0] >= w[1]), "group links {links:?} not from the last backwards");
    assert_eq!(links.first(), Some(&4));
    assert_eq!(links.last(), Some(&1));
    // Every parameter is in exactly one group besides "all".
    for i in 0..15 {
        let count = s.groups()[1..].iter().filter(|g| g.parameters.contains(&i)).count();
        assert_eq!(count, 1, "{} in {count} groups", names[i]);
    }
    // The first stage enables every group under its mask: gravity-type always, the rest while moving.
    let first = &s.stages()[0];
    assert_eq!(first.at, 0.0);
    assert_eq!(first.enable.len(), s.groups().len() - 1);
    let mask_of = |name: &str| {
        let i = names.iter().position(|n| *n == name).expect("a parameter");
        first.enable.iter().find(|(g, _)| s.groups()[*g].parameters.contains(&i)).map(|(_, m)| *m)
    };
    assert_eq!(mask_of("MR3"), Some(PhaseMask::ALL));
    assert_eq!(mask_of("FV1"), Some(PhaseMask::ACCELERATION.union(PhaseMask::CONSTANT_VELOCITY)));
    assert_eq!(mask_of("ZZ4"), Some(PhaseMask::ACCELERATION.union(PhaseMask::CONSTANT_VELOCITY)));
    // Then one finishing stage per link: 4, 3, 2, 1, at increasing times from mid-run.
    let finishing: Vec<(&str, f64)> =
        s.stages()[1..].iter().map(|st| (st.name.as_deref().unwrap_or(""), st.at)).collect();
    let want = [
        ("finishing link 4", 20.0),
        ("finishing link 3", 25.0),
        ("finishing link 2", 30.0),
        ("finishing link 1", 35.0),
    ];
    assert_eq!(finishing, want);
    // The derived strategy is a valid file.
    let back = Strategy::for_model(&s.to_toml(), &Scara).expect("the default strategy written as TOML reads back");
    assert_eq!(back, s);
}

#[test]
fn default_strategy_input_errors() {
    let graph = scara();
    let mut names = Scara.base_parameter_names();
    names[3] = "XX";
    let err = Strategy::default_for(&names, &graph, 10.0).expect_err("names differ");
    assert!(matches!(&err, StrategyError::GraphMismatch { index: 3, name, .. } if name == "XX"), "got {err}");
    let err = Strategy::default_for(&Scara.base_parameter_names(), &graph, 0.0).expect_err("no duration");
    assert!(matches!(err, StrategyError::BadDuration { .. }), "got {err}");
}

#[test]
fn the_graph_is_reproducible_from_its_seed() {
    assert_eq!(scara(), scara(), "same seed, same graph");
}
