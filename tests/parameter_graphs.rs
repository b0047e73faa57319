//! One parameter graph: the engine's graph read term by term off the symbolic base regressor, and the adaptive
//! controller's graph measured numerically on the compiled model (`symdyn_control::strategy::influences_from_model`),
//! give the same joints per kind of term and the same phases for every base parameter of every compiled robot.

use std::collections::BTreeSet;

use symdyn::dynamics::{NumericModel, SymbolicModel};
use symdyn::params::graph::{ParameterGraph, TermKind, grouped_parameter_graph};
use symdyn::params::grouping::{GroupingOptions, group_parameters};
use symdyn_control::strategy::{PhaseMask, influences_from_model};
use symdyn_model::RobotModel;
use symdyn_tests::builtin;

/// The engine's graph of the base parameters the code generator uses (the grouping of the numeric model).
fn symbolic_graph(name: &str) -> ParameterGraph {
    let robot = builtin(name);
    let numeric = NumericModel::new(&robot).expect("numeric model");
    let grouping = group_parameters(&numeric, &robot, &GroupingOptions::default()).expect("grouping");
    let symbolic = SymbolicModel::derive(&robot).expect("symbolic model");
    grouped_parameter_graph(&symbolic, &grouping)
}

fn check<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, name: &str) {
    let want = symbolic_graph(name);
    let got = influences_from_model(model, 7);
    assert_eq!(got.parameter_names(), want.parameters.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(), "{name}");
    for (g, w) in got.parameters.iter().zip(&want.parameters) {
        // Joints (0-based) the symbolic column reaches through any of `kinds`.
        let through = |kinds: &[TermKind]| -> Vec<usize> {
            w.edges.iter().filter(|e| e.kinds.iter().any(|k| kinds.contains(k))).map(|e| e.joint - 1).collect()
        };
        let at = || format!("{name}: {}", g.name);
        assert_eq!(g.inertia_joints, through(&[TermKind::Inertia]), "{}: inertia", at());
        assert_eq!(
            g.velocity_joints,
            through(&[TermKind::Coriolis, TermKind::Viscous, TermKind::Coulomb]),
            "{}: velocity terms",
            at()
        );
        assert_eq!(g.gravity_joints, through(&[TermKind::Gravity, TermKind::Offset]), "{}: gravity", at());
        let phases: BTreeSet<_> = g.phases.phases().collect();
        assert_eq!(phases, w.phases.iter().copied().collect::<BTreeSet<_>>(), "{}: phases", at());
        let mask = w.phases.iter().fold(PhaseMask::NONE, |m, &p| m.union(PhaseMask::of(p)));
        assert_eq!(g.phases, mask, "{}: phase mask", at());
    }
}

#[test]
fn scara_graphs_agree() {
    check(&generated::Scara, "scara");
}

#[test]
fn puma560_graphs_agree() {
    check(&generated::Puma560, "puma560");
}

#[test]
fn puma560_3dof_graphs_agree() {
    check(&generated::Puma5603Dof, "puma560_3dof");
}

#[test]
fn panda_graphs_agree() {
    check(&generated::Panda, "panda");
}

#[test]
fn puma560_urdf_graphs_agree() {
    check(&generated::Puma560Urdf, "puma560_urdf");
}

#[test]
fn emps_graphs_agree() {
    check(&generated::Emps, "emps");
}
