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
