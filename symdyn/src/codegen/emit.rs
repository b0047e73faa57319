//! Rust emission: straight-line functions from the expression graph, as a `proc_macro2::TokenStream`.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::graph::{Graph, Id, Input, Node};

/// The shape of a function's result.
#[derive(Debug, Clone)]
pub enum Output {
    /// `[f64; N]`.
    Vector(Vec<Id>),
    /// `[[f64; C]; R]`, row-major.
    Matrix(Vec<Vec<Id>>),
    /// `[[[f64; C]; R]; K]`: `K` matrices, each row-major.
    Matrices(Vec<Vec<Vec<Id>>>),
    /// A tuple of matrices `([[f64; C]; R], …)`, each row-major, of any shapes.
    Tuple(Vec<Vec<Vec<Id>>>),
}

impl Output {
    /// Every output node.
    pub fn nodes(&self) -> Vec<Id> {
        match self {
            Output::Vector(v) => v.clone(),
            Output::Matrix(m) => m.iter().flatten().copied().collect(),
            Output::Matrices(ms) | Output::Tuple(ms) => ms.iter().flatten().flatten().copied().collect(),
        }
    }

    /// The same shape with the nodes replaced, in the order of [`Output::nodes`].
    pub fn with_nodes(&self, nodes: &[Id]) -> Output {
        let mut next = nodes.iter().copied();
        let mut take = |m: &[Vec<Id>]| -> Vec<Vec<Id>> {
            m.iter()
                .map(|row| row.iter().map(|_| next.next().expect("as many nodes as the output")).collect())
                .collect()
        };
        match self {
            Output::Vector(v) => Output::Vector(take(std::slice::from_ref(v)).remove(0)),
            Output::Matrix(m) => Output::Matrix(take(m)),
            Output::Matrices(ms) => Output::Matrices(ms.iter().map(|m| take(m)).collect()),
            Output::Tuple(ms) => Output::Tuple(ms.iter().map(|m| take(m)).collect()),
        }
    }
}

/// An argument: its name, which inputs it carries, its length.
#[derive(Debug, Clone, Copy)]
pub struct Arg {
    /// Rust name (`q`, `qd`, `beta`, …).
    pub name: &'static str,
    /// Length of the array.
    pub len: usize,
}

/// One function to emit.
#[derive(Debug, Clone)]
pub struct Function {
    /// Its name.
    pub name: &'static str,
    /// Its doc comment.
    pub doc: String,
    /// Its arguments, in order.
    pub args: Vec<Arg>,
    /// Its result.
    pub output: Output,
}

/// Which math functions the code calls: the inherent `f64` methods (std) or `libm` (no_std).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MathLib {
    /// `x.sin()`.
    Std,
    /// `libm::sin(x)`.
    Libm,
}

fn input_tokens(i: Input) -> TokenStream {
    let (name, k) = match i {
        Input::Q(k) => ("q", k),
        Input::Qd(k) => ("qd", k),
        Input::Qdd(k) => ("qdd", k),
        Input::Qrd(k) => ("qrd", k),
        Input::Qrdd(k) => ("qrdd", k),
        Input::Tau(k) => ("tau", k),
        Input::Beta(k) => ("beta", k),
        Input::Pi(k) => ("pi", k),
    };
    let name = format_ident!("{}", name);
    let k = Literal::usize_unsuffixed(k);
    quote!(#name[#k])
}

/// A float literal; negative values are written `(-x)` so that they are always a single operand.
pub fn float(c: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(c.abs());
    if c.is_sign_negative() && c != 0.0 { quote!((-#lit)) } else { quote!(#lit) }
}

/// Emits a function body: `let` bindings in evaluation order, then the result expression.
pub fn function(graph: &Graph, f: &Function, math: MathLib) -> TokenStream {
    let outputs = f.output.nodes();
    let order = graph.schedule(&outputs);
    let mut names: std::collections::HashMap<Id, TokenStream> = std::collections::HashMap::new();
    // Temporaries live in one array of registers, reused once a value is dead (linear scan over the straight-line
    // schedule): one binding per function instead of one nested `let` scope per operation, which keeps debug builds
    // of large models within the compiler's limits, and the array stays small enough to live in registers.
    let last_use = last_uses(graph, &order, &outputs);
    let mut free: std::collections::BTreeSet<usize> = std::collections::BTreeSet::new();
    let mut register_of: std::collections::HashMap<Id, usize> = std::collections::HashMap::new();
    let mut registers = 0usize;
    let mut lets = Vec::new();
    for (position, id) in order.iter().copied().enumerate() {
        let node = graph.node(id);
        let atom = match node {
            Node::Const(c) => Some(float(c)),
            Node::Input(i) => Some(input_tokens(i)),
            _ => None,
        };
        if let Some(a) = atom {
            names.insert(id, a);
            continue;
        }
        let op = |x: Id| names[&x].clone();
        let expr = match node {
            Node::Add(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a + #b)
            }
            Node::Sub(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a - #b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a * #b)
            }
            Node::Div(a, b) => {
                let (a, b) = (op(a), op(b));
                quote!(#a / #b)
            }
            Node::Neg(a) => {
                let a = op(a);
                quote!(-#a)
            }
            Node::Sin(a) => {
                let a = op(a);
                match math {
                    MathLib::Std => quote!(#a.sin()),
                    MathLib::Libm => quote!(libm::sin(#a)),
                }
            }
            Node::Cos(a) => {
                let a = op(a);
                match math {
                    MathLib::Std => quote!(#a.cos()),
                    MathLib::Libm => quote!(libm::cos(#a)),
                }
            }
            Node::Sqrt(a) => {
                let a = op(a);
                match math {
                    MathLib::Std => quote!(#a.sqrt()),
                    MathLib::Libm => quote!(libm::sqrt(#a)),
                }
            }
            Node::Sign(a) => {
                let a = op(a);
                quote!(Self::sign(#a))
            }
            Node::Const(_) | Node::Input(_) => unreachable!("atoms are handled above"),
        };
        // Operands whose last use is here give their registers back before the result takes one.
        for operand in operands(node) {
            if last_use.get(&operand) == Some(&position)
                && let Some(r) = register_of.remove(&operand)
            {
                free.insert(r);
            }
        }
        let r = match free.pop_first() {
            Some(r) => r,
            None => {
                registers += 1;
                registers - 1
            }
        };
        register_of.insert(id, r);
        let index = Literal::usize_unsuffixed(r);
        lets.push(quote!(r[#index] = #expr;));
        names.insert(id, quote!(r[#index]));
    }
    let matrix = |m: &[Vec<Id>]| {
        let rows = m.iter().map(|row| {
            let items = row.iter().map(|id| names[id].clone());
            quote!([#(#items),*])
        });
        quote!([#(#rows),*])
    };
    let result = match &f.output {
        Output::Vector(v) => {
            let items = v.iter().map(|id| names[id].clone());
            quote!([#(#items),*])
        }
        Output::Matrix(m) => matrix(m),
        Output::Matrices(ms) => {
            let items = ms.iter().map(|m| matrix(m));
            quote!([#(#items),*])
        }
        Output::Tuple(ms) => {
            let items = ms.iter().map(|m| matrix(m));
            quote!((#(#items),*))
        }
    };
    let name = format_ident!("{}", f.name);
    let doc = &f.doc;
    let args = f.args.iter().map(|a| {
        let n = format_ident!("{}", a.name);
        let len = Literal::usize_unsuffixed(a.len);
        quote!(#n: &[f64; #len])
    });
    let ret = match &f.output {
        Output::Vector(v) => {
            let len = Literal::usize_unsuffixed(v.len());
            quote!([f64; #len])
        }
        Output::Matrix(m) => matrix_type(m),
        Output::Tuple(ms) => {
            let items = ms.iter().map(|m| matrix_type(m));
            quote!((#(#items),*))
        }
        Output::Matrices(ms) => {
            let count = Literal::usize_unsuffixed(ms.len());
            let rows = Literal::usize_unsuffixed(ms.first().map_or(0, Vec::len));
            let cols = Literal::usize_unsuffixed(ms.first().and_then(|m| m.first()).map_or(0, Vec::len));
            quote!([[[f64; #cols]; #rows]; #count])
        }
    };
    let registers = Literal::usize_unsuffixed(registers.max(1));
    quote! {
        #[doc = #doc]
        #[allow(unused_variables, unused_mut, clippy::all)]
        #[inline]
        pub fn #name(#(#args),*) -> #ret {
            let mut r = [0.0_f64; #registers];
            #(#lets)*
            #result
        }
    }
}

/// `[[f64; C]; R]` of a matrix of nodes.
fn matrix_type(m: &[Vec<Id>]) -> TokenStream {
    let rows = Literal::usize_unsuffixed(m.len());
    let cols = Literal::usize_unsuffixed(m.first().map_or(0, Vec::len));
    quote!([[f64; #cols]; #rows])
}

/// The operands of a node.
fn operands(node: Node) -> Vec<Id> {
    match node {
        Node::Const(_) | Node::Input(_) => vec![],
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
        Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) => vec![a],
    }
}

/// For every computed node, the schedule position of its last use; outputs are used after the end and never freed.
fn last_uses(graph: &Graph, order: &[Id], outputs: &[Id]) -> std::collections::HashMap<Id, usize> {
    let mut last = std::collections::HashMap::new();
    for (position, &id) in order.iter().enumerate() {
        for operand in operands(graph.node(id)) {
            last.insert(operand, position);
        }
    }
    for o in outputs {
        last.insert(*o, usize::MAX);
    }
    last
}
