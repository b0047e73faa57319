//! The parameter graph: which base parameter acts on which joint torque, through which term, in which motion phase.
//!
//! The 1993 paper planned its tuning strategy on such a graph: identify in backward order of the links, and tune a
//! parameter only in the path sections (acceleration, constant velocity, standstill) that excite it. The graph is read
//! off the symbolic Slotine–Li regressor `Y π = H q̈_r + C(q, q̇) q̇_r + D + Ia q̈_r + Fv q̇_r + Fc sign(q̇_r) + Fo`:
//! every term of the column of a parameter in row `i` is classified by the variables of its monomial
//! ([`classify_term`], first match wins):
//!
//! | monomial contains                                 | [`TermKind`]                     | acts in ([`Phase`])     |
//! |---------------------------------------------------|----------------------------------|-------------------------|
//! | `q̈_r` (or `q̈`)                                    | [`Inertia`](TermKind::Inertia)   | acceleration            |
//! | `sign(q̇_r)`                                       | [`Coulomb`](TermKind::Coulomb)   | constant velocity, acc. |
//! | `q̇_r` and `q̇`                                     | [`Coriolis`](TermKind::Coriolis) | constant velocity, acc. |
//! | `q̇_r`, no `q̇`                                     | [`Viscous`](TermKind::Viscous)   | constant velocity, acc. |
//! | only `S`, `C`, sliding `q`, symbols; offset param | [`Offset`](TermKind::Offset)     | every phase             |
//! | the same, any other parameter                     | [`Gravity`](TermKind::Gravity)   | every phase             |
//!
//! The kinds and phases, and which phases a kind acts in ([`TermKind::phases`]), are defined once in `symdyn-model`
//! and shared with the adaptive controller's numeric graph (`symdyn_control::strategy::influences_from_model`): a
//! term acts in a phase when it is not zero along a path in that phase.
//!
//! Base parameters enter as plain data ([`BaseColumn`]): a name and the standard-parameter column `k` whose regressor
//! column is the base regressor column (`Y_b[:, b] = Y[:, k]`). [`standard_columns`] makes every standard parameter
//! its own node, for use before (or instead of) a base-parameter reduction.
//!
//! # Identification order
//!
//! [`ParameterGraph::identification_order`] follows the paper, last link first: stage `j` (from `n` down to 1) holds
//! the parameters whose highest-numbered acted-on joint is `j`, so the last link's parameters come first. Inside a
//! stage the parameters are sorted by the earliest phase that excites them, in the order standstill (gravity,
//! offset) → constant velocity (friction, Coriolis) → acceleration (inertia), ties kept in input order. Parameters
//! that act on no joint are listed in [`IdentificationOrder::inactive`], never dropped.
//!
//! # Output formats
//!
//! - [`ParameterGraph::to_text`]: a table `parameter | acts on | phases`, each joint as `τi kind+kind (terms)`, then
//!   the identification order.
//! - [`ParameterGraph::to_dot`]: Graphviz, left to right: parameter boxes in one rank, torque nodes `τ1 … τn` in
//!   another, one edge per (parameter, joint, kind), labelled and coloured by the kind ([`kind_colour`]). Node
//!   identifiers are `"p:NAME"` and `"j:i"`, quoted and escaped; parameters that act nowhere are dashed grey boxes.
//! - [`ParameterGraph::to_json`]: one object
//!   `{"robot": "...", "joints": n, "parameters": [{"name": "...", "column": k, "edges": [{"joint": i,
//!   "kinds": ["inertia", ...], "terms": t}], "phases": ["standstill", ...]}], "order": {"robot": "...",
//!   "stages": [{"joint": j, "parameters": [...], "phases": [...]}], "inactive": [...]}}`, joints 1-based, kinds
//!   and phases as their lowercase serde names; `order` alone is an [`IdentificationOrder`] the adaptive controller
//!   can load with [`IdentificationOrder::from_json`].

use std::collections::BTreeSet;
use std::fmt::Write as _;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::dynamics::{NumericModel, StandardModel, SymbolicModel};
use crate::expr::{Factor, Poly, VarKind};
use crate::robot::ParameterKind;
use crate::robot::Robot;
use crate::robot::sampling::{random_state, seeded};

use super::base_regressor::BaseColumns;
use super::grouping::{BaseColumnSource, Grouping};

/// One base parameter as the graph needs it: a name and the standard-parameter column that represents it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BaseColumn {
    /// The base parameter's name (e.g. `ZZ1R`, `P5`, or a standard name such as `XX2`).
    pub name: String,
    /// 0-based index `k` of the standard parameter whose regressor column is the base column: `Y_b[:, b] = Y[:, k]`.
    pub column: usize,
}

/// Every standard parameter of `model` as its own node (names from the layout, column `k` for parameter `k`).
pub fn standard_columns(model: &SymbolicModel) -> Vec<BaseColumn> {
    model.layout.parameters.iter().enumerate().map(|(k, p)| BaseColumn { name: p.name.clone(), column: k }).collect()
}

pub use symdyn_model::{Phase, TermKind};

/// The colour of a kind's edges in [`ParameterGraph::to_dot`] (`#rrggbb`).
pub fn kind_colour(kind: TermKind) -> &'static str {
    match kind {
        TermKind::Inertia => "#1f77b4",
        TermKind::Coriolis => "#ff7f0e",
        TermKind::Gravity => "#2ca02c",
        TermKind::Viscous => "#9467bd",
        TermKind::Coulomb => "#8c564b",
        TermKind::Offset => "#7f7f7f",
    }
}

/// The classification of one regressor term: its monomial and the kind of the parameter whose column it is in
/// (`None` when unknown, which is treated as a non-offset parameter). See the table in the module docs.
pub fn classify_term(mono: &[Factor], parameter: Option<ParameterKind>) -> TermKind {
    let has = |kind: VarKind| mono.iter().any(|f| f.var.kind() == kind);
    let qd_degree: u32 = mono.iter().filter(|f| f.var.kind() == VarKind::Qd).map(|f| f.exp).sum();
    if has(VarKind::Qrdd) || has(VarKind::Qdd) {
        TermKind::Inertia
    } else if has(VarKind::Sign) {
        TermKind::Coulomb
    } else if has(VarKind::Qrd) {
        if qd_degree > 0 { TermKind::Coriolis } else { TermKind::Viscous }
    } else if qd_degree >= 2 {
        // The inverse-dynamics form (q̇_r = q̇ substituted): q̇ q̇ is centripetal/Coriolis, a lone q̇ viscous.
        TermKind::Coriolis
    } else if qd_degree == 1 {
        TermKind::Viscous
    } else if matches!(parameter, Some(ParameterKind::Offset { .. })) {
        TermKind::Offset
    } else {
        TermKind::Gravity
    }
}

/// The action of one parameter on one joint torque.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Edge {
    /// 1-based joint number `i` of the torque `τ_i`.
    pub joint: usize,
    /// The kinds of the terms through which the parameter acts, sorted, each once.
    pub kinds: Vec<TermKind>,
    /// Number of terms of the parameter's column in row `i` of the expanded regressor; `None` for a graph read off
    /// the numeric model ([`numeric_parameter_graph`]), which never expands it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terms: Option<usize>,
}

/// One parameter of the graph.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParameterNode {
    /// The parameter's name.
    pub name: String,
    /// Its representative standard-parameter column (0-based).
    pub column: usize,
    /// The joints it acts on, by increasing joint number; empty when it acts nowhere.
    pub edges: Vec<Edge>,
    /// The phases that excite it (the union over its edges' kinds), in [`Phase`] order.
    pub phases: Vec<Phase>,
}

impl ParameterNode {
    /// The edge to joint `joint` (1-based), if the parameter acts on it.
    pub fn edge(&self, joint: usize) -> Option<&Edge> {
        self.edges.iter().find(|e| e.joint == joint)
    }

    /// True when the parameter acts on `τ_joint` (1-based) through a term of `kind`.
    pub fn acts_through(&self, joint: usize, kind: TermKind) -> bool {
        self.edge(joint).is_some_and(|e| e.kinds.contains(&kind))
    }

    /// The 1-based joints it acts on through a term of `kind`.
    pub fn joints_through(&self, kind: TermKind) -> Vec<usize> {
        self.edges.iter().filter(|e| e.kinds.contains(&kind)).map(|e| e.joint).collect()
    }

    /// The highest-numbered joint it acts on (its identification stage), `None` when it acts nowhere.
    pub fn last_joint(&self) -> Option<usize> {
        self.edges.iter().map(|e| e.joint).max()
    }
}

/// Which parameter acts on which joint torque through which term; see the module docs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParameterGraph {
    /// Robot name.
    pub robot: String,
    /// Number of joints `n` (torque nodes `τ1 … τn`).
    pub joints: usize,
    /// The parameters, in the order they were given.
    pub parameters: Vec<ParameterNode>,
}

/// A suggested order of identification: the paper's backward order of the links, as data the adaptive controller can
/// load.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct IdentificationOrder {
    /// Robot name.
    pub robot: String,
    /// The stages, from the last joint to the first; joints no parameter ends on have no stage.
    pub stages: Vec<Stage>,
    /// Parameters that act on no joint torque (nothing identifies them).
    #[serde(default)]
    pub inactive: Vec<String>,
}

/// One stage of an [`IdentificationOrder`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stage {
    /// 1-based joint: the stage identifies the parameters whose highest-numbered acted-on joint this is.
    pub joint: usize,
    /// The parameters, sorted by the earliest phase that excites them (standstill, constant velocity, acceleration).
    pub parameters: Vec<String>,
    /// The phases that excite any parameter of the stage, in [`Phase`] order.
    pub phases: Vec<Phase>,
}

impl IdentificationOrder {
    /// The order as pretty-printed JSON (the `order` member of [`ParameterGraph::to_json`]).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an identification order always serializes")
    }

    /// Reads an order written by [`IdentificationOrder::to_json`] (or the `order` member of the graph's JSON).
    pub fn from_json(text: &str) -> Result<IdentificationOrder, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// The parameter graph of `model` for the parameters `base`.
///
/// For each parameter and joint `i`, the terms of row `i` of the regressor in the parameter's column are classified
/// with [`classify_term`], using the layout kind of the representative column. A column outside the layout has no
/// regressor terms, so such a parameter acts nowhere and is reported in [`IdentificationOrder::inactive`].
pub fn parameter_graph(model: &SymbolicModel, base: &[BaseColumn]) -> ParameterGraph {
    let nodes = base.iter().map(|b| {
        let kind = model.layout.parameters.get(b.column).map(|p| p.kind);
        let rows: Vec<Poly> = model.regressor.iter().map(|row| row.column(b.column)).collect();
        (b.name.clone(), b.column, kind, rows)
    });
    graph_of_columns(model, nodes)
}

/// The graph of the closed-form base parameters of a [`Grouping`]: each node's regressor column is the grouping's
/// base regressor column (for a standard-DH link a combination of the link's standard columns); `column` is the
/// slot of its joint-frame parameter in the standard numbering (`10·link + which`) or the drive parameter's index.
pub fn grouped_parameter_graph(model: &SymbolicModel, grouping: &Grouping) -> ParameterGraph {
    let regressor = grouping.symbolic_regressor(model);
    let nodes = grouping.parameters.iter().enumerate().map(|(b, p)| {
        let (column, kind) = match p.source {
            BaseColumnSource::JointFrame { link, which } => (10 * link + which, None),
            BaseColumnSource::Drive { index } => (index, model.layout.parameters.get(index).map(|q| q.kind)),
        };
        let rows: Vec<Poly> = regressor.iter().map(|row| row[b].clone()).collect();
        (p.name.clone(), column, kind, rows)
    });
    graph_of_columns(model, nodes)
}

/// The graph of the closed-form base parameters of a [`Grouping`] read off the numeric model, nothing expanded:
/// at seeded random states, each base column is evaluated in three parts — `H q̈_r` (no velocity, no gravity),
/// `C(q, q̇) q̇_r` (no acceleration, no gravity) and `D(q)` (at rest) — and a part that is nonzero in row `i`
/// (above `1e-10` of the column's largest entry) makes an edge of kind inertia, Coriolis or gravity. A drive
/// parameter acts on its own joint through its own kind (armature: inertia). The same classification as
/// [`grouped_parameter_graph`] gives term by term, without the term counts ([`Edge::terms`] is `None`).
pub fn numeric_parameter_graph(
    model: &NumericModel,
    robot: &Robot,
    grouping: &Grouping,
) -> Result<ParameterGraph, crate::dynamics::ModelError> {
    let n = model.dof();
    let mut rng = seeded(0x6A1F);
    let states: Vec<[Vec<f64>; 4]> = (0..6).map(|_| random_state(robot, &mut rng)).collect();
    let zeros = vec![0.0; n];
    let part = |which: usize| -> Vec<[Vec<f64>; 4]> {
        states
            .iter()
            .map(|[q, qd, qrd, qrdd]| match which {
                0 => [q.clone(), zeros.clone(), zeros.clone(), qrdd.clone()],
                1 => [q.clone(), qd.clone(), qrd.clone(), zeros.clone()],
                _ => [q.clone(), zeros.clone(), zeros.clone(), zeros.clone()],
            })
            .collect()
    };
    let flat = |states: &[[Vec<f64>; 4]]| model.stacked_regressor_with_gravity(states, None, Some([0.0; 3]));
    let inertia = grouping.stacked_base_regressor(model, &flat(&part(0))?);
    let coriolis = grouping.stacked_base_regressor(model, &flat(&part(1))?);
    let gravity = grouping.stacked_base_regressor(model, &model.stacked_regressor(&part(2), None)?);
    let parts = [(TermKind::Inertia, &inertia), (TermKind::Coriolis, &coriolis), (TermKind::Gravity, &gravity)];
    let parameters = grouping
        .parameters
        .iter()
        .enumerate()
        .map(|(b, p)| {
            let (column, edges) = match p.source {
                BaseColumnSource::Drive { index } => {
                    let edge = match model.layout.parameters.get(index).map(|q| q.kind) {
                        Some(ParameterKind::Armature { joint }) => Some((joint, TermKind::Inertia)),
                        Some(ParameterKind::Viscous { joint }) => Some((joint, TermKind::Viscous)),
                        Some(ParameterKind::Coulomb { joint }) => Some((joint, TermKind::Coulomb)),
                        Some(ParameterKind::Offset { joint }) => Some((joint, TermKind::Offset)),
                        _ => None,
                    };
                    let edges = edge
                        .map(|(joint, kind)| vec![Edge { joint: joint + 1, kinds: vec![kind], terms: None }])
                        .unwrap_or_default();
                    (index, edges)
                }
                BaseColumnSource::JointFrame { link, which } => {
                    let scale = parts.iter().map(|(_, w)| w.column(b).amax()).fold(0.0, f64::max);
                    let acts = |w: &DMatrix<f64>, i: usize| {
                        scale > 0.0 && (0..states.len()).any(|s| w[(s * n + i, b)].abs() > 1e-10 * scale)
                    };
                    let edges = (0..n)
                        .filter_map(|i| {
                            let kinds: Vec<TermKind> =
                                parts.iter().filter(|(_, w)| acts(w, i)).map(|(k, _)| *k).collect();
                            (!kinds.is_empty()).then_some(Edge { joint: i + 1, kinds, terms: None })
                        })
                        .collect();
                    (10 * link + which, edges)
                }
            };
            let phases: BTreeSet<Phase> =
                edges.iter().flat_map(|e: &Edge| e.kinds.iter().flat_map(|k| k.phases().iter().copied())).collect();
            ParameterNode { name: p.name.clone(), column, edges, phases: phases.into_iter().collect() }
        })
        .collect();
    Ok(ParameterGraph { robot: model.robot.name.clone(), joints: n, parameters })
}

/// Builds the graph from named regressor columns (one polynomial per joint row).
fn graph_of_columns(
    model: &SymbolicModel,
    nodes: impl Iterator<Item = (String, usize, Option<ParameterKind>, Vec<Poly>)>,
) -> ParameterGraph {
    let parameters = nodes
        .map(|(name, column, kind, rows)| {
            let mut phases = BTreeSet::new();
            let edges: Vec<Edge> = rows
                .iter()
                .enumerate()
                .filter(|(_, col)| !col.is_zero())
                .map(|(i, col)| {
                    let kinds: BTreeSet<TermKind> = col.terms().iter().map(|t| classify_term(&t.mono, kind)).collect();
                    phases.extend(kinds.iter().flat_map(|k| k.phases().iter().copied()));
                    Edge { joint: i + 1, kinds: kinds.into_iter().collect(), terms: Some(col.term_count()) }
                })
                .collect();
            ParameterNode { name, column, edges, phases: phases.into_iter().collect() }
        })
        .collect();
    ParameterGraph { robot: model.name.clone(), joints: model.dof(), parameters }
}

/// The graph of all standard parameters, every column its own node ([`standard_columns`]).
pub fn standard_parameter_graph(model: &SymbolicModel) -> ParameterGraph {
    parameter_graph(model, &standard_columns(model))
}

/// The JSON document of [`ParameterGraph::to_json`].
#[derive(Serialize)]
struct GraphDocument<'a> {
    robot: &'a str,
    joints: usize,
    parameters: &'a [ParameterNode],
    order: IdentificationOrder,
}

/// A DOT quoted string: `"` and `\` escaped, line breaks as `\n`.
fn dot_quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn join_phases(phases: &[Phase]) -> String {
    if phases.is_empty() { "—".to_string() } else { phases.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ") }
}

impl ParameterGraph {
    /// The node of the parameter named `name`.
    pub fn parameter(&self, name: &str) -> Option<&ParameterNode> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// The suggested identification order (module docs): stages from joint `n` down to 1, each parameter in the
    /// stage of its highest-numbered acted-on joint, sorted inside the stage by its earliest exciting phase.
    pub fn identification_order(&self) -> IdentificationOrder {
        let mut stages = Vec::new();
        for joint in (1..=self.joints).rev() {
            let mut members: Vec<(usize, &ParameterNode)> =
                self.parameters.iter().enumerate().filter(|(_, p)| p.last_joint() == Some(joint)).collect();
            if members.is_empty() {
                continue;
            }
            // Stable by input position for equal first phases.
            members.sort_by_key(|&(pos, p)| (p.phases.first().copied(), pos));
            let phases: BTreeSet<Phase> = members.iter().flat_map(|(_, p)| p.phases.iter().copied()).collect();
            stages.push(Stage {
                joint,
                parameters: members.iter().map(|(_, p)| p.name.clone()).collect(),
                phases: phases.into_iter().collect(),
            });
        }
        let inactive = self.parameters.iter().filter(|p| p.edges.is_empty()).map(|p| p.name.clone()).collect();
        IdentificationOrder { robot: self.robot.clone(), stages, inactive }
    }

    /// A readable table `parameter | acts on | phases` followed by the identification order (module docs).
    pub fn to_text(&self) -> String {
        let rows: Vec<[String; 3]> = self
            .parameters
            .iter()
            .map(|p| {
                let acts = if p.edges.is_empty() {
                    "—".to_string()
                } else {
                    p.edges
                        .iter()
                        .map(|e| {
                            let kinds: Vec<&str> = e.kinds.iter().map(|k| k.name()).collect();
                            match e.terms {
                                Some(t) => format!("τ{} {} ({t})", e.joint, kinds.join("+")),
                                None => format!("τ{} {}", e.joint, kinds.join("+")),
                            }
                        })
                        .collect::<Vec<_>>()
                        .join("; ")
                };
                [p.name.clone(), acts, join_phases(&p.phases)]
            })
            .collect();
        let header = ["parameter".to_string(), "acts on: τi kinds (terms)".to_string(), "phases".to_string()];
        let width =
            |c: usize| rows.iter().chain(std::iter::once(&header)).map(|r| r[c].chars().count()).max().unwrap_or(0);
        let (w0, w1) = (width(0), width(1));
        let pad = |s: &str, w: usize| format!("{s}{}", " ".repeat(w.saturating_sub(s.chars().count())));
        let inactive = self.parameters.iter().filter(|p| p.edges.is_empty()).count();
        let mut out = format!(
            "parameter graph of `{}`: {} joints, {} parameters ({} act on no joint)\n",
            self.robot,
            self.joints,
            self.parameters.len(),
            inactive
        );
        for r in std::iter::once(&header).chain(&rows) {
            let line = format!("{} | {} | {}", pad(&r[0], w0), pad(&r[1], w1), r[2]);
            out.push_str(line.trim_end());
            out.push('\n');
            if std::ptr::eq(r, &header) {
                let _ = writeln!(out, "{}-+-{}-+-{}", "-".repeat(w0), "-".repeat(w1), "-".repeat(width(2)));
            }
        }
        let order = self.identification_order();
        out.push_str("\nidentification order (last link first):\n");
        for (s, stage) in order.stages.iter().enumerate() {
            let _ = writeln!(
                out,
                "stage {}: joint {} ({}): {}",
                s + 1,
                stage.joint,
                join_phases(&stage.phases),
                stage.parameters.join(", ")
            );
        }
        if !order.inactive.is_empty() {
            let _ = writeln!(out, "act on no joint: {}", order.inactive.join(", "));
        }
        out
    }

    /// Graphviz DOT, left to right: parameters, then torques `τ1 … τn`; one edge per (parameter, joint, kind),
    /// labelled by the kind and coloured by [`kind_colour`]. Renders with `dot -Tsvg`.
    pub fn to_dot(&self) -> String {
        let pid = |name: &str| dot_quote(&format!("p:{name}"));
        let jid = |j: usize| dot_quote(&format!("j:{j}"));
        let mut out = String::new();
        let _ = writeln!(out, "digraph {} {{", dot_quote(&format!("parameter graph of {}", self.robot)));
        let _ = writeln!(
            out,
            "  graph [rankdir=LR, ranksep=3, nodesep=0.08, labelloc=t, label={}];",
            dot_quote(&format!("parameter graph of {}", self.robot))
        );
        out.push_str("  node [fontname=\"Helvetica\", fontsize=10];\n");
        out.push_str("  edge [fontname=\"Helvetica\", fontsize=8, arrowsize=0.5];\n");
        out.push_str("  {\n    rank=same;\n");
        for p in &self.parameters {
            let style =
                if p.edges.is_empty() { ", style=dashed, color=\"#aaaaaa\", fontcolor=\"#aaaaaa\"" } else { "" };
            let _ = writeln!(out, "    {} [label={}, shape=box{style}];", pid(&p.name), dot_quote(&p.name));
        }
        out.push_str("  }\n  {\n    rank=same;\n");
        for j in 1..=self.joints {
            let _ = writeln!(out, "    {} [label={}, shape=ellipse];", jid(j), dot_quote(&format!("τ{j}")));
        }
        out.push_str("  }\n");
        for p in &self.parameters {
            for e in &p.edges {
                for &k in &e.kinds {
                    let _ = writeln!(
                        out,
                        "  {} -> {} [label={}, color={c}, fontcolor={c}];",
                        pid(&p.name),
                        jid(e.joint),
                        dot_quote(k.name()),
                        c = dot_quote(kind_colour(k))
                    );
                }
            }
        }
        out.push_str("}\n");
        out
    }

    /// The graph and its identification order as one pretty-printed JSON object (format in the module docs).
    pub fn to_json(&self) -> String {
        let doc = GraphDocument {
            robot: &self.robot,
            joints: self.joints,
            parameters: &self.parameters,
            order: self.identification_order(),
        };
        serde_json::to_string_pretty(&doc).expect("a parameter graph always serializes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Var;
    use smallvec::smallvec;

    fn f(var: Var, exp: u32) -> Factor {
        Factor { var, exp }
    }

    #[test]
    fn classification_follows_the_monomial_variables() {
        let offset = Some(ParameterKind::Offset { joint: 0 });
        let inertial = Some(ParameterKind::Inertial { link: 0, which: 5 });
        let cases: Vec<(crate::expr::Monomial, Option<ParameterKind>, TermKind)> = vec![
            (smallvec![f(Var::cos(1), 1), f(Var::qrdd(0), 1)], inertial, TermKind::Inertia),
            (smallvec![f(Var::sin(1), 1), f(Var::qd(1), 1), f(Var::qrd(0), 1)], inertial, TermKind::Coriolis),
            (smallvec![f(Var::qrd(0), 1)], inertial, TermKind::Viscous),
            (smallvec![f(Var::sign(0), 1)], inertial, TermKind::Coulomb),
            (smallvec![], offset, TermKind::Offset),
            (smallvec![], inertial, TermKind::Gravity),
            (smallvec![f(Var::symbol(0), 1), f(Var::cos(0), 1), f(Var::q(2), 1)], inertial, TermKind::Gravity),
            (smallvec![f(Var::qd(0), 2)], None, TermKind::Coriolis),
            (smallvec![f(Var::qdd(0), 1)], None, TermKind::Inertia),
        ];
        for (mono, kind, want) in cases {
            assert_eq!(classify_term(&mono, kind), want, "{mono:?} of {kind:?}");
        }
    }

    #[test]
    fn dot_quoting_escapes_quotes_and_backslashes() {
        assert_eq!(dot_quote(r#"a"b\c"#), r#""a\"b\\c""#);
        assert_eq!(dot_quote("ZZ1R"), "\"ZZ1R\"");
    }

    #[test]
    fn order_puts_standstill_first_within_a_stage_and_lists_inactive() {
        let node = |name: &str, joint: usize, kinds: Vec<TermKind>| {
            let phases: BTreeSet<Phase> = kinds.iter().flat_map(|k| k.phases().iter().copied()).collect();
            ParameterNode {
                name: name.to_string(),
                column: 0,
                edges: vec![Edge { joint, kinds, terms: Some(1) }],
                phases: phases.into_iter().collect(),
            }
        };
        let graph = ParameterGraph {
            robot: "toy".into(),
            joints: 2,
            parameters: vec![
                node("A", 2, vec![TermKind::Inertia]),
                node("B", 2, vec![TermKind::Viscous]),
                node("C", 1, vec![TermKind::Inertia]),
                node("D", 2, vec![TermKind::Gravity, TermKind::Inertia]),
                ParameterNode { name: "E".into(), column: 0, edges: vec![], phases: vec![] },
            ],
        };
        let order = graph.identification_order();
        assert_eq!(order.stages.len(), 2);
        assert_eq!(order.stages[0].joint, 2);
        assert_eq!(order.stages[0].parameters, ["D", "B", "A"]);
        assert_eq!(order.stages[0].phases, [Phase::Standstill, Phase::ConstantVelocity, Phase::Acceleration]);
        assert_eq!(order.stages[1].parameters, ["C"]);
        assert_eq!(order.inactive, ["E"]);
        assert_eq!(IdentificationOrder::from_json(&order.to_json()).unwrap(), order);
    }
}
