//! The generated functions evaluated directly on their expression graph, and a relative comparison.

use symdyn::codegen::Built;
use symdyn::codegen::graph::Input;

/// Evaluates function `f` of `built` with the input vectors `[q, qd, qdd, qrd, qrdd, tau]`.
pub fn call(built: &Built, f: &str, v: [&[f64]; 6]) -> Vec<f64> {
    let function = built.function(f).unwrap_or_else(|| panic!("no function {f}"));
    let beta: Vec<f64> = built.grouping.parameters.iter().map(|p| p.value).collect();
    let pi = &built.model.parameters;
    let [q, qd, qdd, qrd, qrdd, tau] = v;
    built.graph.eval(&function.output.nodes(), &|i| match i {
        Input::Q(k) => q[k],
        Input::Qd(k) => qd[k],
        Input::Qdd(k) => qdd[k],
        Input::Qrd(k) => qrd[k],
        Input::Qrdd(k) => qrdd[k],
        Input::Tau(k) => tau[k],
        Input::Beta(k) => beta[k],
        Input::Pi(k) => pi[k],
    })
}

pub fn close(got: &[f64], want: &[f64], what: &str) {
    let num: f64 = got.iter().zip(want).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    let den: f64 = want.iter().map(|b| b * b).sum::<f64>().sqrt().max(1e-9);
    assert!(num / den <= 1e-10, "{what}: relative error {:e}\n got  {got:?}\n want {want:?}", num / den);
}

/// A function of a [`Built`] flattened once into a straight-line tape, for evaluating it many times (finite
/// differences): the same nodes in the same order as [`symdyn::codegen::graph::Graph::eval`], on a vector.
pub struct Tape {
    ops: Vec<symdyn::codegen::graph::Node>,
    slot: std::collections::HashMap<symdyn::codegen::graph::Id, usize>,
    outputs: Vec<usize>,
    beta: Vec<f64>,
}

impl Tape {
    /// The tape of function `f` of `built`.
    pub fn new(built: &Built, f: &str) -> Tape {
        let function = built.function(f).unwrap_or_else(|| panic!("no function {f}"));
        let outputs = function.output.nodes();
        let order = built.graph.schedule(&outputs);
        let slot: std::collections::HashMap<_, _> = order.iter().enumerate().map(|(k, id)| (*id, k)).collect();
        let ops = order.iter().map(|id| built.graph.node(*id)).collect();
        let outputs = outputs.iter().map(|o| slot[o]).collect();
        let beta = built.grouping.parameters.iter().map(|p| p.value).collect();
        Tape { ops, slot, outputs, beta }
    }

    /// Evaluates the function with the input vectors `[q, qd, qdd, tau]` and the nominal base parameters.
    pub fn eval(&self, v: [&[f64]; 4]) -> Vec<f64> {
        use symdyn::codegen::graph::Node;
        let [q, qd, qdd, tau] = v;
        let mut x = vec![0.0; self.ops.len()];
        for k in 0..self.ops.len() {
            let s = |id| x[self.slot[&id]];
            x[k] = match self.ops[k] {
                Node::Const(c) => c,
                Node::Input(i) => match i {
                    Input::Q(j) => q[j],
                    Input::Qd(j) => qd[j],
                    Input::Qdd(j) => qdd[j],
                    Input::Tau(j) => tau[j],
                    Input::Beta(j) => self.beta[j],
                    other => panic!("input {other:?} is not an argument of a tape"),
                },
                Node::Add(a, b) => s(a) + s(b),
                Node::Sub(a, b) => s(a) - s(b),
                Node::Mul(a, b) => s(a) * s(b),
                Node::Div(a, b) => s(a) / s(b),
                Node::Neg(a) => -s(a),
                Node::Sin(a) => s(a).sin(),
                Node::Cos(a) => s(a).cos(),
                Node::Sqrt(a) => s(a).sqrt(),
                Node::Sign(a) => symdyn_model::sign(s(a)),
            };
        }
        self.outputs.iter().map(|&k| x[k]).collect()
    }
}
