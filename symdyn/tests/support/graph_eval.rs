//! The generated functions called through the library's evaluator ([`Built::evaluate`]) with the description's
//! parameters, and a relative comparison.

use symdyn::codegen::{Built, FunctionTape, Inputs};

/// The inputs `[q, qd, qdd, qrd, qrdd, tau]` with the nominal base and standard parameters of `built`.
pub fn inputs(built: &Built, v: [&[f64]; 6]) -> Inputs {
    let [q, qd, qdd, qrd, qrdd, tau] = v.map(<[f64]>::to_vec);
    Inputs {
        q,
        qd,
        qdd,
        qrd,
        qrdd,
        tau,
        beta: built.grouping.parameters.iter().map(|p| p.value).collect(),
        pi: built.model.parameters.clone(),
    }
}

/// Evaluates function `f` of `built` with the input vectors `[q, qd, qdd, qrd, qrdd, tau]`.
pub fn call(built: &Built, f: &str, v: [&[f64]; 6]) -> Vec<f64> {
    built.evaluate(f, &inputs(built, v)).unwrap_or_else(|e| panic!("{f}: {e}"))
}

/// Evaluates a flattened function of `built` with the input vectors `[q, qd, qdd, tau]`.
pub fn run(tape: &FunctionTape, built: &Built, v: [&[f64]; 4]) -> Vec<f64> {
    let [q, qd, qdd, tau] = v;
    tape.evaluate(&inputs(built, [q, qd, qdd, &[], &[], tau])).unwrap_or_else(|e| panic!("{e}"))
}

pub fn close(got: &[f64], want: &[f64], what: &str) {
    let num: f64 = got.iter().zip(want).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    let den: f64 = want.iter().map(|b| b * b).sum::<f64>().sqrt().max(1e-9);
    assert!(num / den <= 1e-10, "{what}: relative error {:e}\n got  {got:?}\n want {want:?}", num / den);
}
