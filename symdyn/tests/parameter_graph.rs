//! The parameter graph against the SCARA's and the PUMA 560's known structure, against a numeric probe of the
//! regressor that does not look at monomials, and its text, DOT and JSON outputs.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::dynamics::SymbolicModel;
use symdyn::params::graph::{
    BaseColumn, IdentificationOrder, ParameterGraph, Phase, TermKind, kind_colour, parameter_graph,
    standard_parameter_graph,
};
use symdyn::robot::{JointKind, ParameterKind, Robot};

fn model(name: &str) -> (Robot, SymbolicModel) {
    let (robot, _) = Robot::load(name, None, None).unwrap();
    let model = SymbolicModel::derive(&robot).unwrap();
    (robot, model)
}

fn node<'a>(graph: &'a ParameterGraph, name: &str) -> &'a symdyn::params::graph::ParameterNode {
    graph.parameter(name).unwrap_or_else(|| panic!("no parameter {name} in the graph"))
}

#[test]
fn scara_gravity_acts_only_on_the_prismatic_joint() {
    let (robot, model) = model("scara");
    use JointKind::{Prismatic, Revolute};
    assert_eq!(robot.joints.iter().map(|j| j.kind).collect::<Vec<_>>(), [Revolute, Revolute, Prismatic, Revolute]);
    let graph = standard_parameter_graph(&model);
    assert_eq!(graph.joints, 4);
    assert_eq!(graph.parameters.len(), model.layout.len());

    let m3 = node(&graph, "M3");
    assert!(m3.acts_through(3, TermKind::Inertia), "M3 on τ3: {:?}", m3.edge(3));
    assert!(m3.acts_through(3, TermKind::Gravity), "M3 on τ3: {:?}", m3.edge(3));
    assert_eq!(m3.joints_through(TermKind::Gravity), [3], "M3 edges: {:?}", m3.edges);
    // The revolute axes are vertical: no parameter has a gravity term on joints 1, 2, 4.
    for p in &graph.parameters {
        let g = p.joints_through(TermKind::Gravity);
        assert!(g.iter().all(|&j| j == 3), "{} acts through gravity on joints {g:?}", p.name);
    }

    let zz4 = node(&graph, "ZZ4");
    assert_eq!(zz4.edges.iter().map(|e| e.joint).collect::<Vec<_>>(), [1, 2, 4], "ZZ4 edges: {:?}", zz4.edges);
    for e in &zz4.edges {
        assert_eq!(e.kinds, [TermKind::Inertia], "ZZ4 on τ{}", e.joint);
    }
    assert_eq!(zz4.phases, [Phase::Acceleration]);

    let fv2 = node(&graph, "FV2");
    assert_eq!(fv2.edges.len(), 1, "FV2 edges: {:?}", fv2.edges);
    assert_eq!(fv2.edges[0].joint, 2);
    assert_eq!(fv2.edges[0].kinds, [TermKind::Viscous]);
    assert_eq!(fv2.edges[0].terms, Some(1));
    // Friction acts whenever the joint moves, accelerating or not.
    assert_eq!(fv2.phases, [Phase::ConstantVelocity, Phase::Acceleration]);

    // Only ZZ1 of link 1's inertia acts (rotation about a vertical axis): XX1 acts nowhere and is reported so.
    assert!(node(&graph, "XX1").edges.is_empty());
    assert!(graph.identification_order().inactive.contains(&"XX1".to_string()));
}

#[test]
fn puma560_link_6_parameters_act_on_joint_6() {
    let (_, model) = model("puma560");
    let graph = standard_parameter_graph(&model);
    let zz6 = node(&graph, "ZZ6");
    assert!(zz6.acts_through(6, TermKind::Inertia), "ZZ6 edges: {:?}", zz6.edges);
    assert_eq!(zz6.last_joint(), Some(6));
    // The PUMA's shoulder and elbow axes are horizontal: the mass of link 2 carries gravity to joint 2.
    assert!(node(&graph, "M2").acts_through(2, TermKind::Gravity), "M2 edges: {:?}", node(&graph, "M2").edges);
    // Its asymmetric Coulomb friction carries an offset: a constant, acting in every phase (first at standstill).
    let fo3 = node(&graph, "FO3");
    assert_eq!(fo3.edges.len(), 1);
    assert_eq!((fo3.edges[0].joint, fo3.edges[0].kinds.as_slice()), (3, [TermKind::Offset].as_slice()));
    assert_eq!(fo3.phases, Phase::ALL);

    let order = graph.identification_order();
    assert_eq!(order.stages[0].joint, 6);
    assert!(order.stages[0].parameters.contains(&"ZZ6".to_string()), "stage 1: {:?}", order.stages[0]);
    check_order(&graph, &order);
}

#[test]
fn scara_order_starts_with_the_last_joint() {
    let (_, model) = model("scara");
    let graph = standard_parameter_graph(&model);
    let order = graph.identification_order();
    assert_eq!(order.robot, "scara");
    assert_eq!(order.stages[0].joint, 4);
    for name in ["ZZ4", "IA4", "FV4"] {
        assert!(order.stages[0].parameters.contains(&name.to_string()), "{name} not in {:?}", order.stages[0]);
    }
    // M3's last joint is 3 (the revolute joint 4 does not see it: the link-4 axis passes through its mass centre
    // and joint 3 only translates).
    let stage3 = order.stages.iter().find(|s| s.joint == 3).unwrap();
    assert!(stage3.parameters.contains(&"M3".to_string()), "{stage3:?}");
    // Gravity terms are identified at standstill: M3 comes before the inertia-only parameters of stage 3.
    let pos = |n: &str| stage3.parameters.iter().position(|p| p == n);
    assert!(pos("M3").unwrap() < pos("IA3").unwrap(), "{stage3:?}");
    check_order(&graph, &order);
}

/// Every active parameter in exactly one stage, the stage of its highest joint; stages from joint n downwards; inside
/// a stage by earliest phase; inactive parameters exactly those without edges.
fn check_order(graph: &ParameterGraph, order: &IdentificationOrder) {
    assert!(order.stages.windows(2).all(|w| w[0].joint > w[1].joint), "stage joints {:?}", order.stages);
    let mut seen = Vec::new();
    for stage in &order.stages {
        let mut previous = None;
        for name in &stage.parameters {
            let p = node(graph, name);
            assert_eq!(p.last_joint(), Some(stage.joint), "{name} in stage of joint {}", stage.joint);
            let first = p.phases.first().copied();
            assert!(previous <= first, "{name} ({first:?}) after a parameter of phase {previous:?}");
            previous = first;
            for ph in &p.phases {
                assert!(stage.phases.contains(ph), "stage {} lacks phase {ph:?} of {name}", stage.joint);
            }
            seen.push(name.clone());
        }
    }
    let mut active: Vec<String> =
        graph.parameters.iter().filter(|p| !p.edges.is_empty()).map(|p| p.name.clone()).collect();
    active.sort();
    seen.sort();
    assert_eq!(seen, active);
    let inactive: Vec<String> =
        graph.parameters.iter().filter(|p| p.edges.is_empty()).map(|p| p.name.clone()).collect();
    assert_eq!(order.inactive, inactive);
}

/// The regressor column's contributions by kind, numerically: `[gravity+offset, inertia, viscous, coulomb,
/// coriolis]` for every (joint, column), from evaluations of `Y` at one random posture with chosen velocities.
fn probe(model: &SymbolicModel, robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<Vec<[f64; 5]>> {
    let n = model.dof();
    let q: Vec<f64> = robot
        .joints
        .iter()
        .map(|j| {
            let (lo, hi) = j.limits.position;
            rng.random_range(lo..hi)
        })
        .collect();
    let mut random = || -> Vec<f64> {
        (0..n).map(|_| rng.random_range(0.3..2.0) * if rng.random_bool(0.5) { 1.0 } else { -1.0 }).collect()
    };
    let (a, v, w) = (random(), random(), random());
    let v2: Vec<f64> = v.iter().map(|x| 2.0 * x).collect();
    let zero = vec![0.0; n];
    let y = |qd: &[f64], qrd: &[f64], qrdd: &[f64]| model.slotine_li_regressor(&q, qd, qrd, qrdd).unwrap();
    let y0 = y(&zero, &zero, &zero); // standstill: gravity and offset (sign(0) = 0)
    let ya = y(&zero, &zero, &a); // + inertia
    let yv = y(&zero, &v, &zero); // + viscous + coulomb
    let yv2 = y(&zero, &v2, &zero); // + 2 viscous + coulomb
    let yc = y(&w, &v, &zero); // + coriolis
    (0..n)
        .map(|i| {
            (0..model.layout.len())
                .map(|k| {
                    let (s, v1, v2) = (y0[i][k], yv[i][k] - y0[i][k], yv2[i][k] - y0[i][k]);
                    [s, ya[i][k] - s, v2 - v1, 2.0 * v1 - v2, yc[i][k] - yv[i][k]]
                })
                .collect()
        })
        .collect()
}

fn check_against_probe(name: &str, seed: u64) {
    let (robot, model) = model(name);
    let graph = standard_parameter_graph(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let probes: Vec<_> = (0..3).map(|_| probe(&model, &robot, &mut rng)).collect();
    let scale = probes.iter().flatten().flatten().flat_map(|c| c.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
    let tol = 1e-9 * scale;
    let kinds = ["gravity/offset", "inertia", "viscous", "coulomb", "coriolis"];
    for (k, p) in graph.parameters.iter().enumerate() {
        assert_eq!(p.column, k);
        let is_offset = matches!(model.layout.parameters[k].kind, ParameterKind::Offset { .. });
        for i in 0..model.dof() {
            let joint = i + 1;
            let says = [
                p.acts_through(joint, TermKind::Gravity) || p.acts_through(joint, TermKind::Offset),
                p.acts_through(joint, TermKind::Inertia),
                p.acts_through(joint, TermKind::Viscous),
                p.acts_through(joint, TermKind::Coulomb),
                p.acts_through(joint, TermKind::Coriolis),
            ];
            for (c, kind) in kinds.iter().enumerate() {
                let got = probes.iter().map(|pr| pr[i][k][c].abs()).fold(0.0f64, f64::max);
                assert_eq!(
                    got > tol,
                    says[c],
                    "{name}: {} on τ{joint} through {kind}: probe {got:e} (tol {tol:e}), graph {:?}",
                    p.name,
                    p.edge(joint)
                );
            }
            if says[0] {
                assert_eq!(p.acts_through(joint, TermKind::Offset), is_offset, "{name}: {} on τ{joint}", p.name);
            }
            assert_eq!(p.edge(joint).is_some(), says.iter().any(|&s| s), "{name}: {} on τ{joint}", p.name);
        }
    }
}

#[test]
fn scara_graph_matches_numeric_probe() {
    check_against_probe("scara", 31);
}

#[test]
fn puma560_graph_matches_numeric_probe() {
    check_against_probe("puma560", 32);
}

#[test]
fn base_columns_take_name_and_representative_column() {
    let (_, model) = model("scara");
    let standard = standard_parameter_graph(&model);
    let zz1 = model.layout.parameters.iter().position(|p| p.name == "ZZ1").unwrap();
    let base = [
        BaseColumn { name: "ZZ1R".into(), column: zz1 },
        BaseColumn { name: "P11".into(), column: model.layout.parameters.iter().position(|p| p.name == "M3").unwrap() },
        BaseColumn { name: "beyond".into(), column: model.layout.len() + 3 },
    ];
    let graph = parameter_graph(&model, &base);
    assert_eq!(graph.parameters.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(), ["ZZ1R", "P11", "beyond"]);
    assert_eq!(graph.parameters[0].edges, node(&standard, "ZZ1").edges);
    assert_eq!(graph.parameters[1].edges, node(&standard, "M3").edges);
    assert!(graph.parameters[2].edges.is_empty());
    let order = graph.identification_order();
    assert_eq!(order.inactive, ["beyond"]);
    assert_eq!(order.stages.iter().map(|s| s.joint).collect::<Vec<_>>(), [3, 1]);
}

#[test]
fn text_table_lists_every_parameter() {
    let (_, model) = model("scara");
    let graph = standard_parameter_graph(&model);
    let text = graph.to_text();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].contains("scara") && lines[0].contains("4 joints"), "{}", lines[0]);
    assert!(lines[1].starts_with("parameter") && lines[1].contains("phases"), "{}", lines[1]);
    for p in &graph.parameters {
        assert!(lines.iter().any(|l| l.split(" | ").next().map(str::trim) == Some(p.name.as_str())), "{}", p.name);
    }
    let m3 = lines.iter().find(|l| l.starts_with("M3 ")).unwrap();
    assert!(m3.contains("τ3 inertia+gravity"), "{m3}");
    assert!(m3.contains("standstill, constant velocity, acceleration"), "{m3}");
    let fv2 = lines.iter().find(|l| l.starts_with("FV2 ")).unwrap();
    assert!(fv2.contains("τ2 viscous (1)") && !fv2.contains("τ1"), "{fv2}");
    assert!(text.contains("stage 1: joint 4"), "{text}");
}

/// Reads a DOT quoted string at the start of `s`: (unescaped content, rest).
fn read_quoted(s: &str) -> Option<(String, &str)> {
    let mut chars = s.strip_prefix('"')?.char_indices();
    let mut out = String::new();
    while let Some((i, c)) = chars.next() {
        match c {
            '"' => return Some((out, &s[i + 2..])),
            '\\' => out.push(chars.next()?.1),
            c => out.push(c),
        }
    }
    None
}

/// Braces balance outside quoted strings.
fn balanced_braces(dot: &str) -> bool {
    let (mut depth, mut quoted, mut escaped) = (0i64, false, false);
    for c in dot.chars() {
        if quoted {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => quoted = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => quoted = true,
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth < 0 {
                    return false;
                }
            }
            _ => {}
        }
    }
    depth == 0 && !quoted
}

/// Every node and edge of the graph present in the DOT text, every edge line well-formed and matching the graph.
fn check_dot(graph: &ParameterGraph, dot: &str) {
    assert!(dot.trim_start().starts_with("digraph "), "{dot}");
    assert!(balanced_braces(dot), "unbalanced braces:\n{dot}");
    let mut nodes = Vec::new();
    let mut edges = Vec::new();
    for line in dot.lines().map(str::trim) {
        if !line.starts_with('"') {
            continue;
        }
        let (id, rest) = read_quoted(line).unwrap_or_else(|| panic!("bad id in {line}"));
        if let Some(rest) = rest.strip_prefix(" -> ") {
            let (to, rest) = read_quoted(rest).unwrap_or_else(|| panic!("bad target in {line}"));
            let rest = rest.strip_prefix(" [label=").unwrap_or_else(|| panic!("no label in {line}"));
            let (label, rest) = read_quoted(rest).unwrap_or_else(|| panic!("bad label in {line}"));
            let rest = rest.strip_prefix(", color=").unwrap_or_else(|| panic!("no colour in {line}"));
            let (colour, rest) = read_quoted(rest).unwrap_or_else(|| panic!("bad colour in {line}"));
            assert!(rest.starts_with(", fontcolor=") && rest.ends_with("];"), "{line}");
            let kind = TermKind::ALL.into_iter().find(|k| k.name() == label).unwrap_or_else(|| panic!("{line}"));
            assert_eq!(colour, kind_colour(kind), "{line}");
            edges.push((id, to, kind));
        } else {
            assert!(rest.starts_with(" [label=") && rest.ends_with("];"), "bad node line {line}");
            nodes.push(id);
        }
    }
    for p in &graph.parameters {
        assert!(nodes.contains(&format!("p:{}", p.name)), "node of {} missing", p.name);
    }
    for j in 1..=graph.joints {
        assert!(nodes.contains(&format!("j:{j}")), "node of τ{j} missing");
    }
    let mut want: Vec<(String, String, TermKind)> = graph
        .parameters
        .iter()
        .flat_map(|p| {
            p.edges
                .iter()
                .flat_map(move |e| e.kinds.iter().map(move |&k| (format!("p:{}", p.name), format!("j:{}", e.joint), k)))
        })
        .collect();
    want.sort();
    edges.sort();
    assert_eq!(edges, want);
}

/// Runs `dot -Tsvg` when Graphviz is installed; returns without checking otherwise.
fn render_if_dot_exists(dot: &str) {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let Ok(mut child) =
        Command::new("dot").arg("-Tsvg").stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()
    else {
        return;
    };
    child.stdin.take().unwrap().write_all(dot.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "dot failed: {}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("<svg"));
}

#[test]
fn dot_output_is_well_formed() {
    let (_, model) = model("scara");
    let graph = standard_parameter_graph(&model);
    let dot = graph.to_dot();
    check_dot(&graph, &dot);
    render_if_dot_exists(&dot);

    // Names that need escaping survive quoting.
    let zz4 = model.layout.parameters.iter().position(|p| p.name == "ZZ4").unwrap();
    let odd = parameter_graph(
        &model,
        &[
            BaseColumn { name: r#"we"ird\name {x}"#.into(), column: zz4 },
            BaseColumn { name: "XX2".into(), column: 10 },
            BaseColumn { name: "ZZ1R".into(), column: 5 },
        ],
    );
    let dot = odd.to_dot();
    check_dot(&odd, &dot);
    render_if_dot_exists(&dot);
}

#[test]
fn json_output_has_the_documented_shape() {
    let (_, model) = model("scara");
    let graph = standard_parameter_graph(&model);
    let value: serde_json::Value = serde_json::from_str(&graph.to_json()).unwrap();
    assert_eq!(value["robot"], "scara");
    assert_eq!(value["joints"], 4);
    let params = value["parameters"].as_array().unwrap();
    assert_eq!(params.len(), graph.parameters.len());
    let kind_names: Vec<&str> = TermKind::ALL.iter().map(|k| k.name()).collect();
    for (p, node) in params.iter().zip(&graph.parameters) {
        assert_eq!(p["name"], node.name.as_str());
        let edges = p["edges"].as_array().unwrap();
        assert_eq!(edges.len(), node.edges.len());
        for (e, edge) in edges.iter().zip(&node.edges) {
            assert_eq!(e["joint"], edge.joint);
            assert_eq!(e["terms"].as_u64(), edge.terms.map(|t| t as u64));
            for k in e["kinds"].as_array().unwrap() {
                assert!(kind_names.contains(&k.as_str().unwrap()), "{k}");
            }
        }
        for ph in p["phases"].as_array().unwrap() {
            assert!(["standstill", "constant_velocity", "acceleration"].contains(&ph.as_str().unwrap()), "{ph}");
        }
    }
    let m3 = params.iter().find(|p| p["name"] == "M3").unwrap();
    let e3 = m3["edges"].as_array().unwrap().iter().find(|e| e["joint"] == 3).unwrap();
    assert_eq!(e3["kinds"], serde_json::json!(["inertia", "gravity"]));
    // The order member loads back as the controller would read it.
    let order: IdentificationOrder = serde_json::from_value(value["order"].clone()).unwrap();
    assert_eq!(order, graph.identification_order());
    assert_eq!(value["order"]["stages"][0]["joint"], 4);
    // A graph round-trips through serde as well.
    let back: ParameterGraph = serde_json::from_str(&serde_json::to_string(&graph).unwrap()).unwrap();
    assert_eq!(back, graph);
}

/// The graph read off the numeric model (no expansion) has the same edges and kinds as the one read term by term off
/// the expanded regressor, for the closed-form base parameters of every built-in robot.
#[test]
fn numeric_graph_equals_the_symbolic_graph_on_every_builtin_robot() {
    use symdyn::dynamics::NumericModel;
    use symdyn::params::graph::{grouped_parameter_graph, numeric_parameter_graph};
    use symdyn::params::grouping::{GroupingOptions, group_parameters};
    for name in robots::names() {
        let (robot, symbolic) = model(name);
        let numeric = NumericModel::new(&robot).unwrap();
        let grouping = group_parameters(&numeric, &robot, &GroupingOptions::default()).unwrap();
        let want = grouped_parameter_graph(&symbolic, &grouping);
        let got = numeric_parameter_graph(&numeric, &robot, &grouping).unwrap();
        assert_eq!(got.parameters.len(), want.parameters.len(), "{name}");
        for (g, w) in got.parameters.iter().zip(&want.parameters) {
            assert_eq!(g.name, w.name, "{name}");
            assert_eq!(g.column, w.column, "{name}: {}", g.name);
            let edges = |n: &symdyn::params::graph::ParameterNode| -> Vec<(usize, Vec<TermKind>)> {
                n.edges.iter().map(|e| (e.joint, e.kinds.clone())).collect()
            };
            assert_eq!(edges(g), edges(w), "{name}: edges of {}", g.name);
            assert_eq!(g.phases, w.phases, "{name}: phases of {}", g.name);
        }
        assert_eq!(got.identification_order(), want.identification_order(), "{name}");
    }
}
