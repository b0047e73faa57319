//! The generated functions evaluated on their expression graph: the nodes the emitter writes, in the order it
//! writes them, with the same `f64` operations (`sin`, `cos`, `sqrt` of `std`, `sign` with `sign(0) = 0`), so a
//! value is the one the emitted Rust computes, bit for bit (the emitted code has no fused or reassociated
//! operations: Rust does neither on its own).
//!
//! [`Tape`] is the interpreter: a function flattened once into a straight-line list of operations on slots, for
//! evaluating it many times. [`Built::evaluate`] checks the arguments and runs one function; [`Built::evaluate_all`]
//! runs every function at one state with the description's parameters (what `symdyn eval --generated` prints).

use std::collections::BTreeMap;

use super::Built;
use super::emit::Output;
use super::graph::{Graph, Id, Input, Node};

/// A function flattened into a straight-line tape: the nodes of [`Graph::schedule`], operands as slot positions.
#[derive(Debug, Clone)]
pub struct Tape {
    /// The operations in evaluation order; the `Id`s of their operands are slot positions in this list.
    steps: Vec<Node>,
    /// The slot of each output.
    outputs: Vec<usize>,
}

impl Tape {
    /// The tape of `outputs` in `graph`.
    pub fn new(graph: &Graph, outputs: &[Id]) -> Tape {
        let order = graph.schedule(outputs);
        let mut slot = vec![u32::MAX; graph.len()];
        for (k, id) in order.iter().enumerate() {
            slot[id.0 as usize] = k as u32;
        }
        let s = |id: Id| Id(slot[id.0 as usize]);
        let steps = order.iter().map(|&id| graph.node(id).with_operands(s)).collect();
        Tape { steps, outputs: outputs.iter().map(|&o| slot[o.0 as usize] as usize).collect() }
    }

    /// The outputs, in the order given to [`Tape::new`], with each input's value from `input`.
    pub fn eval(&self, input: &impl Fn(Input) -> f64) -> Vec<f64> {
        let mut x = vec![0.0; self.steps.len()];
        for k in 0..self.steps.len() {
            let v = |id: Id| x[id.0 as usize];
            x[k] = match self.steps[k] {
                Node::Const(c) => c,
                Node::Input(i) => input(i),
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
                Node::Sin(a) => v(a).sin(),
                Node::Cos(a) => v(a).cos(),
                Node::Sqrt(a) => v(a).sqrt(),
                Node::Sign(a) => symdyn_model::sign(v(a)),
            };
        }
        self.outputs.iter().map(|&k| x[k]).collect()
    }
}

/// The arguments of generated functions, by name; a function reads the ones it takes (see its `args`), and the
/// others may stay empty.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Inputs {
    /// Joint positions `q`.
    pub q: Vec<f64>,
    /// Joint velocities `qd`.
    pub qd: Vec<f64>,
    /// Joint accelerations `qdd`.
    pub qdd: Vec<f64>,
    /// Reference velocities `qrd` (the regressor's).
    pub qrd: Vec<f64>,
    /// Reference accelerations `qrdd` (the regressor's).
    pub qrdd: Vec<f64>,
    /// Joint torques `tau` (the forward dynamics').
    pub tau: Vec<f64>,
    /// Base parameters `beta`.
    pub beta: Vec<f64>,
    /// Standard parameters `pi` (the standard → base map's).
    pub pi: Vec<f64>,
}

impl Inputs {
    /// The argument called `name` (`q`, `qd`, …), as the emitter names it.
    fn argument(&self, name: &str) -> Option<&[f64]> {
        Some(match name {
            "q" => &self.q,
            "qd" => &self.qd,
            "qdd" => &self.qdd,
            "qrd" => &self.qrd,
            "qrdd" => &self.qrdd,
            "tau" => &self.tau,
            "beta" => &self.beta,
            "pi" => &self.pi,
            _ => return None,
        })
    }

    /// The value of one input; every index was checked against the function's arguments before.
    fn value(&self, i: Input) -> f64 {
        match i {
            Input::Q(k) => self.q[k],
            Input::Qd(k) => self.qd[k],
            Input::Qdd(k) => self.qdd[k],
            Input::Qrd(k) => self.qrd[k],
            Input::Qrdd(k) => self.qrdd[k],
            Input::Tau(k) => self.tau[k],
            Input::Beta(k) => self.beta[k],
            Input::Pi(k) => self.pi[k],
        }
    }
}

/// Errors of evaluating a generated function.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EvaluateError {
    /// No generated function has this name.
    #[error("no generated function `{name}` (there are: {known})")]
    UnknownFunction {
        /// The name asked for.
        name: String,
        /// The functions there are, comma-separated.
        known: String,
    },
    /// An argument has the wrong length.
    #[error("argument `{argument}` of `{function}` has {got} values, not {want}")]
    ArgumentLength {
        /// The function.
        function: String,
        /// The argument (`q`, `qd`, `beta`, …).
        argument: String,
        /// Its length.
        got: usize,
        /// The length the function takes.
        want: usize,
    },
}

/// One function of a [`Built`] ready to be evaluated many times (finite differences): its tape and arguments.
#[derive(Debug, Clone)]
pub struct FunctionTape {
    name: &'static str,
    args: Vec<(&'static str, usize)>,
    tape: Tape,
}

impl FunctionTape {
    /// The function's outputs at `inputs`, flattened in row-major order (a tuple's matrices one after the other).
    pub fn evaluate(&self, inputs: &Inputs) -> Result<Vec<f64>, EvaluateError> {
        for &(argument, want) in &self.args {
            let got = inputs.argument(argument).map_or(0, <[f64]>::len);
            if got != want {
                return Err(EvaluateError::ArgumentLength {
                    function: self.name.into(),
                    argument: argument.into(),
                    got,
                    want,
                });
            }
        }
        Ok(self.tape.eval(&|i| inputs.value(i)))
    }
}

/// A function's result in its shape (serialized as nested JSON arrays).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A vector.
    Vector(Vec<f64>),
    /// A matrix, row-major.
    Matrix(Vec<Vec<f64>>),
    /// Several matrices: the link poses (all 4 × 4), or a tuple of matrices (the derivative functions).
    Matrices(Vec<Vec<Vec<f64>>>),
}

impl Value {
    /// Every entry, row-major.
    pub fn flat(&self) -> Vec<f64> {
        match self {
            Value::Vector(v) => v.clone(),
            Value::Matrix(m) => m.concat(),
            Value::Matrices(ms) => ms.iter().flat_map(|m| m.concat()).collect(),
        }
    }
}

/// `values` (in the order of [`Output::nodes`]) in the shape of `output`.
fn shaped(output: &Output, values: &[f64]) -> Value {
    let mut next = values.iter().copied();
    let mut take = |m: &[Vec<Id>]| -> Vec<Vec<f64>> {
        m.iter().map(|row| row.iter().map(|_| next.next().unwrap_or(f64::NAN)).collect()).collect()
    };
    match output {
        Output::Vector(v) => Value::Vector(take(std::slice::from_ref(v)).remove(0)),
        Output::Matrix(m) => Value::Matrix(take(m)),
        Output::Matrices(ms) | Output::Tuple(ms) => Value::Matrices(ms.iter().map(|m| take(m)).collect()),
    }
}

/// Every generated function evaluated at one state ([`Built::evaluate_all`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// The arguments the functions were called with: the regressor's `qrd`, `qrdd` are `qd`, `qdd` (so that `Y_b β`
    /// is the inverse dynamics), `tau` is the given one or the generated inverse dynamics at `(q, qd, qdd)` (then the
    /// forward dynamics gives `qdd` back), `beta` the generated `base_parameters` of the standard parameters `pi`.
    pub inputs: Inputs,
    /// Per function name (as in the generated code), its result: vectors, row-major matrices, and for the link
    /// poses and the derivative functions a list of matrices (`(∂τ/∂q, ∂τ/∂q̇)`, `(∂q̈/∂q, ∂q̈/∂q̇, H⁻¹)`).
    pub functions: BTreeMap<String, Value>,
}

impl Evaluation {
    /// The first entry that is not finite, as `(function, flat index, value)`.
    pub fn first_non_finite(&self) -> Option<(&str, usize, f64)> {
        self.functions.iter().find_map(|(name, value)| {
            value.flat().into_iter().enumerate().find(|(_, x)| !x.is_finite()).map(|(k, x)| (name.as_str(), k, x))
        })
    }

    /// The first joint (from 0) whose diagonal entry of the mass matrix is zero: a joint that moves no inertia
    /// (its link and those after it massless, no armature), for which `H` is singular and the forward dynamics
    /// undefined. `None` when every diagonal entry is nonzero, or the mass matrix was not evaluated.
    pub fn joint_without_inertia(&self) -> Option<usize> {
        match self.functions.get("mass_matrix") {
            Some(Value::Matrix(h)) => h.iter().enumerate().position(|(j, row)| row.get(j) == Some(&0.0)),
            _ => None,
        }
    }
}

impl Built {
    /// The function called `name`, or the error that lists the functions there are.
    fn known(&self, name: &str) -> Result<&super::emit::Function, EvaluateError> {
        self.function(name).ok_or_else(|| EvaluateError::UnknownFunction {
            name: name.into(),
            known: self.functions.iter().map(|f| f.name).collect::<Vec<_>>().join(", "),
        })
    }

    /// Function `name` flattened for repeated evaluation.
    pub fn tape(&self, name: &str) -> Result<FunctionTape, EvaluateError> {
        let f = self.known(name)?;
        Ok(FunctionTape {
            name: f.name,
            args: f.args.iter().map(|a| (a.name, a.len)).collect(),
            tape: Tape::new(&self.graph, &f.output.nodes()),
        })
    }

    /// Function `name` at `inputs`, flattened in row-major order: exactly what the emitted function returns.
    pub fn evaluate(&self, name: &str, inputs: &Inputs) -> Result<Vec<f64>, EvaluateError> {
        self.tape(name)?.evaluate(inputs)
    }

    /// Function `name` at `inputs`, in its shape.
    pub fn evaluate_shaped(&self, name: &str, inputs: &Inputs) -> Result<Value, EvaluateError> {
        let f = self.known(name)?;
        Ok(shaped(&f.output, &self.evaluate(name, inputs)?))
    }

    /// Every generated function at `(q, qd, qdd)` with the description's parameters: `β` is the generated
    /// `base_parameters` of the standard parameters, the regressor takes `q̇_r = q̇`, `q̈_r = q̈`, and the forward
    /// dynamics (and its derivatives) take `tau`, or without it the generated inverse dynamics at that state.
    pub fn evaluate_all(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: Option<&[f64]>,
    ) -> Result<Evaluation, EvaluateError> {
        let mut inputs = Inputs { pi: self.model.parameters.clone(), ..Inputs::default() };
        inputs.beta = self.evaluate("base_parameters", &inputs)?;
        inputs.q = q.to_vec();
        inputs.qd = qd.to_vec();
        inputs.qdd = qdd.to_vec();
        inputs.qrd = qd.to_vec();
        inputs.qrdd = qdd.to_vec();
        inputs.tau = match tau {
            Some(tau) => tau.to_vec(),
            None => self.evaluate("inverse_dynamics", &inputs)?,
        };
        let functions = self
            .functions
            .iter()
            .map(|f| Ok((f.name.to_string(), self.evaluate_shaped(f.name, &inputs)?)))
            .collect::<Result<_, EvaluateError>>()?;
        Ok(Evaluation { inputs, functions })
    }
}
