//! `Graph`: the straight-line expression graph that generated functions are built in — hash-consed, so that a
//! common subexpression is one node however many outputs use it, and folded, so that the exact zeros and ones of
//! the geometry and the absent parameters disappear before any code is written.

// The folding rules compare with 0 and ±1 in guards next to the general arms, which reads as the algebra does.
#![allow(clippy::redundant_guards)]

use std::collections::HashMap;

/// A node handle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// An input of a generated function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Input {
    /// Joint position `q[i]`.
    Q(usize),
    /// Joint velocity `qd[i]`.
    Qd(usize),
    /// Joint acceleration `qdd[i]`.
    Qdd(usize),
    /// Reference velocity `qrd[i]`.
    Qrd(usize),
    /// Reference acceleration `qrdd[i]`.
    Qrdd(usize),
    /// Joint torque `tau[i]`.
    Tau(usize),
    /// Base parameter `beta[k]`.
    Beta(usize),
    /// Standard parameter `pi[k]`.
    Pi(usize),
}

/// A node: a constant, an input or an operation on earlier nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Node {
    /// A constant.
    Const(f64),
    /// A function input.
    Input(Input),
    /// `a + b`.
    Add(Id, Id),
    /// `a − b`.
    Sub(Id, Id),
    /// `a · b`.
    Mul(Id, Id),
    /// `a / b`.
    Div(Id, Id),
    /// `−a`.
    Neg(Id),
    /// `sin a` (not counted as an operation).
    Sin(Id),
    /// `cos a` (not counted).
    Cos(Id),
    /// `sqrt a` (counted as a multiplication/division).
    Sqrt(Id),
    /// `sign a` (−1, 0, 1; not counted).
    Sign(Id),
}

impl Node {
    /// The same operation on the operands `map` gives (a constant or an input is itself).
    pub fn with_operands(self, map: impl Fn(Id) -> Id) -> Node {
        match self {
            Node::Const(_) | Node::Input(_) => self,
            Node::Add(a, b) => Node::Add(map(a), map(b)),
            Node::Sub(a, b) => Node::Sub(map(a), map(b)),
            Node::Mul(a, b) => Node::Mul(map(a), map(b)),
            Node::Div(a, b) => Node::Div(map(a), map(b)),
            Node::Neg(a) => Node::Neg(map(a)),
            Node::Sin(a) => Node::Sin(map(a)),
            Node::Cos(a) => Node::Cos(map(a)),
            Node::Sqrt(a) => Node::Sqrt(map(a)),
            Node::Sign(a) => Node::Sign(map(a)),
        }
    }
}

/// The hash key of a node (constants by their bit pattern, so that `-0.0` and `0.0` are told apart only where they
/// are never created: every zero is folded to `Const(0.0)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Const(u64),
    Input(Input),
    Op(u8, Id, Id),
}

fn key(node: &Node) -> Key {
    match *node {
        Node::Const(c) => Key::Const(c.to_bits()),
        Node::Input(i) => Key::Input(i),
        Node::Add(a, b) => Key::Op(0, a, b),
        Node::Sub(a, b) => Key::Op(1, a, b),
        Node::Mul(a, b) => Key::Op(2, a, b),
        Node::Div(a, b) => Key::Op(3, a, b),
        Node::Neg(a) => Key::Op(4, a, a),
        Node::Sin(a) => Key::Op(5, a, a),
        Node::Cos(a) => Key::Op(6, a, a),
        Node::Sqrt(a) => Key::Op(7, a, a),
        Node::Sign(a) => Key::Op(8, a, a),
    }
}

/// Floating-point operation counts: additions/subtractions and multiplications/divisions (square roots counted with
/// the latter); sine, cosine, sign and negation are not counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications, divisions and square roots.
    pub mul: usize,
    /// `add + mul`.
    pub total: usize,
}

/// A term of a sum being factored: its sign, its (rebuilt) node and, for a product used only in this sum, its factors.
#[derive(Debug, Clone, Copy)]
struct Term {
    positive: bool,
    node: Id,
    factors: Option<(Id, Id)>,
}

/// A hash-consed, constant-folded expression graph.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Key, Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// The node behind a handle.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.0 as usize]
    }

    /// The node `id` rebuilt through the folding constructors with its operands replaced by `map` (a constant or an
    /// input is itself), so that the result is hash-consed with the rest of the graph.
    pub fn rebuild(&mut self, id: Id, map: impl Fn(Id) -> Id) -> Id {
        match self.node(id) {
            Node::Const(_) | Node::Input(_) => id,
            Node::Add(a, b) => self.add(map(a), map(b)),
            Node::Sub(a, b) => self.sub(map(a), map(b)),
            Node::Mul(a, b) => self.mul(map(a), map(b)),
            Node::Div(a, b) => self.div(map(a), map(b)),
            Node::Neg(a) => self.neg(map(a)),
            Node::Sin(a) => self.sin(map(a)),
            Node::Cos(a) => self.cos(map(a)),
            Node::Sqrt(a) => self.sqrt(map(a)),
            Node::Sign(a) => self.sign(map(a)),
        }
    }

    /// Number of nodes (reachable or not).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the graph has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn intern(&mut self, node: Node) -> Id {
        let k = key(&node);
        if let Some(&id) = self.index.get(&k) {
            return id;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node);
        self.index.insert(k, id);
        id
    }

    /// The value of a constant node.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(c) => Some(c),
            _ => None,
        }
    }

    /// A constant (`-0.0` is stored as `0.0`).
    pub fn constant(&mut self, c: f64) -> Id {
        self.intern(Node::Const(if c == 0.0 { 0.0 } else { c }))
    }

    /// The constant 0.
    pub fn zero(&mut self) -> Id {
        self.constant(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> Id {
        self.constant(1.0)
    }

    /// An input.
    pub fn input(&mut self, i: Input) -> Id {
        self.intern(Node::Input(i))
    }

    /// True for the constant 0.
    pub fn is_zero(&self, id: Id) -> bool {
        self.as_const(id) == Some(0.0)
    }

    /// `a + b`, folded: constants combine, `x + 0 = x`, `x + (−y) = x − y`; operands ordered for sharing.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(x), None) if x == 0.0 => return b,
            (None, Some(y)) if y == 0.0 => return a,
            _ => {}
        }
        if let Node::Neg(nb) = self.node(b) {
            return self.sub(a, nb);
        }
        if let Node::Neg(na) = self.node(a) {
            return self.sub(b, na);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a − b`, folded: `x − 0 = x`, `0 − x = −x`, `x − x = 0`, `x − (−y) = x + y`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (Some(x), None) if x == 0.0 => return self.neg(b),
            (None, Some(y)) if y == 0.0 => return a,
            _ => {}
        }
        if a == b {
            return self.zero();
        }
        if let Node::Neg(nb) = self.node(b) {
            return self.add(a, nb);
        }
        if let Node::Neg(na) = self.node(a) {
            // −x − b = −(x + b)
            let s = self.add(na, b);
            return self.neg(s);
        }
        self.intern(Node::Sub(a, b))
    }

    /// `−a`, folded: constants, `−(−x) = x`, `−(x − y) = y − x`.
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(c) => self.constant(-c),
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `a · b`, folded: constants combine, `x · 0 = 0`, `x · 1 = x`, `x · (−1) = −x`, signs pulled out of
    /// negations so that `(−x)·y` shares `x·y`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), _) | (_, Some(x)) if x == 0.0 => return self.zero(),
            (Some(x), None) if x == 1.0 => return b,
            (None, Some(y)) if y == 1.0 => return a,
            (Some(x), None) if x == -1.0 => return self.neg(b),
            (None, Some(y)) if y == -1.0 => return self.neg(a),
            _ => {}
        }
        if let Node::Neg(na) = self.node(a) {
            let p = self.mul(na, b);
            return self.neg(p);
        }
        if let Node::Neg(nb) = self.node(b) {
            let p = self.mul(a, nb);
            return self.neg(p);
        }
        // A negative constant factor becomes a negation of the positive product (shares `c·x` and `−c·x`).
        if let Some(c) = self.as_const(a).filter(|c| *c < 0.0) {
            let pc = self.constant(-c);
            let p = self.mul(pc, b);
            return self.neg(p);
        }
        if let Some(c) = self.as_const(b).filter(|c| *c < 0.0) {
            let pc = self.constant(-c);
            let p = self.mul(a, pc);
            return self.neg(p);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `a / b`, folded for constants and `b = 1`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) if y != 0.0 => return self.constant(x / y),
            (Some(x), _) if x == 0.0 => return self.zero(),
            (None, Some(y)) if y == 1.0 => return a,
            (None, Some(y)) if y != 0.0 => {
                let inv = self.constant(1.0 / y);
                return self.mul(a, inv);
            }
            _ => {}
        }
        self.intern(Node::Div(a, b))
    }

    /// `sin a`.
    pub fn sin(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(c) => self.constant(c.sin()),
            None => self.intern(Node::Sin(a)),
        }
    }

    /// `cos a`.
    pub fn cos(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(c) => self.constant(c.cos()),
            None => self.intern(Node::Cos(a)),
        }
    }

    /// `sqrt a`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(c) if c >= 0.0 => self.constant(c.sqrt()),
            _ => self.intern(Node::Sqrt(a)),
        }
    }

    /// `sign a` with `sign 0 = 0`.
    pub fn sign(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(c) => self.constant(symdyn_model::sign(c)),
            None => self.intern(Node::Sign(a)),
        }
    }

    /// `Σ terms` (left to right).
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let mut acc = self.zero();
        for &t in terms {
            acc = self.add(acc, t);
        }
        acc
    }

    /// `Σ a_i b_i`.
    pub fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        let mut acc = self.zero();
        for (&x, &y) in a.iter().zip(b) {
            let p = self.mul(x, y);
            acc = self.add(acc, p);
        }
        acc
    }

    /// The nodes needed to compute `outputs`, in evaluation order (operands before their users).
    pub fn schedule(&self, outputs: &[Id]) -> Vec<Id> {
        let mut needed = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut needed[id.0 as usize], true) {
                continue;
            }
            match self.node(id) {
                Node::Const(_) | Node::Input(_) => {}
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                    stack.push(a);
                    stack.push(b);
                }
                Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) => stack.push(a),
            }
        }
        // Node ids are created after their operands, so id order is an evaluation order.
        (0..self.nodes.len() as u32).map(Id).filter(|id| needed[id.0 as usize]).collect()
    }

    /// Operation count of the nodes needed for `outputs`.
    pub fn count(&self, outputs: &[Id]) -> OpCount {
        let mut c = OpCount::default();
        for id in self.schedule(outputs) {
            match self.node(id) {
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) | Node::Div(..) | Node::Sqrt(..) => c.mul += 1,
                _ => {}
            }
        }
        c.total = c.add + c.mul;
        c
    }

    /// The partial derivatives of `outputs` with respect to one input (forward mode over the schedule; folding keeps
    /// only the nonzero parts, so the derivative of an expression linear in the input is its coefficient).
    pub fn derivative(&mut self, outputs: &[Id], wrt: Input) -> Vec<Id> {
        let order = self.schedule(outputs);
        let mut d: HashMap<Id, Id> = HashMap::with_capacity(order.len());
        for id in order {
            let get = |x: Id, d: &HashMap<Id, Id>| d[&x];
            let value = match self.node(id) {
                Node::Const(_) => self.zero(),
                Node::Input(i) => {
                    if i == wrt {
                        self.one()
                    } else {
                        self.zero()
                    }
                }
                Node::Add(a, b) => {
                    let (da, db) = (get(a, &d), get(b, &d));
                    self.add(da, db)
                }
                Node::Sub(a, b) => {
                    let (da, db) = (get(a, &d), get(b, &d));
                    self.sub(da, db)
                }
                Node::Mul(a, b) => {
                    let (da, db) = (get(a, &d), get(b, &d));
                    let x = self.mul(da, b);
                    let y = self.mul(a, db);
                    self.add(x, y)
                }
                Node::Div(a, b) => {
                    let (da, db) = (get(a, &d), get(b, &d));
                    let x = self.mul(da, b);
                    let y = self.mul(a, db);
                    let num = self.sub(x, y);
                    let den = self.mul(b, b);
                    self.div(num, den)
                }
                Node::Neg(a) => {
                    let da = get(a, &d);
                    self.neg(da)
                }
                Node::Sin(a) => {
                    let da = get(a, &d);
                    let c = self.cos(a);
                    self.mul(c, da)
                }
                Node::Cos(a) => {
                    let da = get(a, &d);
                    let s = self.sin(a);
                    let p = self.mul(s, da);
                    self.neg(p)
                }
                Node::Sqrt(a) => {
                    let da = get(a, &d);
                    let two = self.constant(2.0);
                    let den = self.mul(two, id);
                    self.div(da, den)
                }
                Node::Sign(_) => self.zero(),
            };
            d.insert(id, value);
        }
        outputs.iter().map(|o| d[o]).collect()
    }

    /// How many times each node is used by the nodes needed for `outputs` (an output counts as one use).
    fn uses(&self, outputs: &[Id]) -> HashMap<Id, usize> {
        let mut uses: HashMap<Id, usize> = HashMap::new();
        for id in self.schedule(outputs) {
            match self.node(id) {
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                    *uses.entry(a).or_default() += 1;
                    *uses.entry(b).or_default() += 1;
                }
                Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) => {
                    *uses.entry(a).or_default() += 1;
                }
                Node::Const(_) | Node::Input(_) => {}
            }
        }
        for &o in outputs {
            *uses.entry(o).or_default() += 1;
        }
        uses
    }

    /// `outputs` rebuilt with common factors taken out of sums: within a sum whose inner additions and products are
    /// used nowhere else, `a·b ± a·c ± …` becomes `a·(b ± c ± …)` (the factor shared by the most products first, then
    /// again inside the new sum and on what is left). Nodes used elsewhere are kept whole, so no work is repeated; the
    /// result never needs more operations than `outputs` (each grouping of `m` products saves `m − 1`
    /// multiplications and adds nothing). The new nodes join this graph; `outputs` stay valid.
    pub fn factor(&mut self, outputs: &[Id]) -> Vec<Id> {
        let uses = self.uses(outputs);
        let mut memo: HashMap<Id, Id> = HashMap::new();
        // The rebuilt products of single-use products, with their rebuilt factors (a product that two old nodes
        // rebuild to is shared, and is not split).
        let mut split: HashMap<Id, Option<(Id, Id)>> = HashMap::new();
        for id in self.schedule(outputs) {
            let new = match self.node(id) {
                Node::Add(..) | Node::Sub(..) => {
                    let mut terms = Vec::new();
                    self.flatten_sum(id, true, &uses, &mut terms, true);
                    // A term: its sign and, for a product used only here, its two (rebuilt) factors.
                    let items: Vec<Term> = terms
                        .into_iter()
                        .map(|(positive, t)| {
                            let node = memo[&t];
                            Term { positive, node, factors: split.get(&node).copied().flatten() }
                        })
                        .collect();
                    self.factored_sum(items, &split)
                }
                Node::Const(_) | Node::Input(_) => id,
                Node::Mul(a, b) => {
                    let (x, y) = (memo[&a], memo[&b]);
                    let p = self.mul(x, y);
                    let single = uses.get(&id) == Some(&1) && matches!(self.node(p), Node::Mul(..));
                    split.entry(p).and_modify(|e| *e = None).or_insert(if single { Some((x, y)) } else { None });
                    p
                }
                Node::Div(..) | Node::Neg(_) | Node::Sin(_) | Node::Cos(_) | Node::Sqrt(_) | Node::Sign(_) => {
                    self.rebuild(id, |a| memo[&a])
                }
            };
            memo.insert(id, new);
        }
        outputs.iter().map(|o| memo[o]).collect()
    }

    /// The signed terms of the sum at `id`, descending into additions, subtractions and negations used only once
    /// (the top node is always descended into).
    fn flatten_sum(&self, id: Id, positive: bool, uses: &HashMap<Id, usize>, out: &mut Vec<(bool, Id)>, top: bool) {
        let single = top || uses.get(&id) == Some(&1);
        match self.node(id) {
            Node::Add(a, b) if single => {
                self.flatten_sum(a, positive, uses, out, false);
                self.flatten_sum(b, positive, uses, out, false);
            }
            Node::Sub(a, b) if single => {
                self.flatten_sum(a, positive, uses, out, false);
                self.flatten_sum(b, !positive, uses, out, false);
            }
            Node::Neg(a) if single && !top => self.flatten_sum(a, !positive, uses, out, false),
            _ => out.push((positive, id)),
        }
    }

    /// `Σ ± terms`, grouping the products by their most frequent factor.
    fn factored_sum(&mut self, mut items: Vec<Term>, split: &HashMap<Id, Option<(Id, Id)>>) -> Id {
        let mut parts: Vec<(bool, Id)> = Vec::new();
        loop {
            // The factor shared by the most single-use products (ties: the smallest id, so the result is
            // deterministic).
            let mut count: HashMap<Id, usize> = HashMap::new();
            for t in &items {
                if let Some((a, b)) = t.factors {
                    *count.entry(a).or_default() += 1;
                    if b != a {
                        *count.entry(b).or_default() += 1;
                    }
                }
            }
            let best = count.iter().filter(|(_, c)| **c >= 2).max_by(|x, y| x.1.cmp(y.1).then(y.0.cmp(x.0)));
            let Some((&factor, _)) = best else { break };
            let (grouped, rest): (Vec<Term>, Vec<Term>) =
                items.into_iter().partition(|t| t.factors.is_some_and(|(a, b)| a == factor || b == factor));
            items = rest;
            let inner: Vec<Term> = grouped
                .into_iter()
                .map(|t| {
                    let (a, b) = t.factors.unwrap_or((factor, t.node));
                    let other = if a == factor { b } else { a };
                    Term { positive: t.positive, node: other, factors: split.get(&other).copied().flatten() }
                })
                .collect();
            let s = self.factored_sum(inner, split);
            parts.push((true, self.mul(factor, s)));
        }
        parts.extend(items.into_iter().map(|t| (t.positive, t.node)));
        // Start from a positive term where there is one, so that no negation is needed.
        if let Some(i) = parts.iter().position(|p| p.0) {
            parts.swap(0, i);
        }
        let mut acc: Option<Id> = None;
        for (positive, t) in parts {
            acc = Some(match (acc, positive) {
                (None, true) => t,
                (None, false) => self.neg(t),
                (Some(a), true) => self.add(a, t),
                (Some(a), false) => self.sub(a, t),
            });
        }
        acc.unwrap_or_else(|| self.zero())
    }

    /// Evaluates `outputs` with the given input values, as the emitted code would ([`Tape`](super::Tape)).
    pub fn eval(&self, outputs: &[Id], input: &impl Fn(Input) -> f64) -> Vec<f64> {
        super::evaluate::Tape::new(self, outputs).eval(input)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_and_sharing() {
        let mut g = Graph::new();
        let (x, y) = (g.input(Input::Q(0)), g.input(Input::Q(1)));
        let zero = g.zero();
        let one = g.one();
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.mul(one, x), x);
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b, "commutative operands share a node");
        let nx = g.neg(x);
        let c = g.mul(nx, y);
        assert_eq!(g.node(c), Node::Neg(a), "(−x)·y is −(x·y)");
        let d = g.add(a, c);
        assert_eq!(g.as_const(d), Some(0.0), "x·y + (−x·y) folds to 0");
        let s = g.sum(&[a, x, a]);
        assert_eq!(g.count(&[s]), OpCount { add: 2, mul: 1, total: 3 });
        let v = g.eval(&[s], &|i| match i {
            Input::Q(0) => 2.0,
            _ => 3.0,
        });
        assert_eq!(v, vec![14.0]);
    }

    #[test]
    fn factoring_takes_out_common_factors_and_keeps_shared_products() {
        let mut g = Graph::new();
        let [a, b, c, d] = [0, 1, 2, 3].map(|i| g.input(Input::Q(i)));
        let (ab, ac, ad) = (g.mul(a, b), g.mul(a, c), g.mul(a, d));
        // a·b + a·c − a·d: three products become one.
        let s = g.add(ab, ac);
        let s = g.sub(s, ad);
        let value = |g: &Graph, x: Id| {
            g.eval(&[x], &|i| match i {
                Input::Q(k) => [1.5, -2.0, 0.25, 3.0][k],
                _ => 0.0,
            })[0]
        };
        let f = g.factor(&[s])[0];
        assert_eq!(g.count(&[s]), OpCount { add: 2, mul: 3, total: 5 });
        assert_eq!(g.count(&[f]), OpCount { add: 2, mul: 1, total: 3 });
        assert!((value(&g, f) - value(&g, s)).abs() < 1e-15, "{} vs {}", value(&g, f), value(&g, s));
        // A product another output also uses is kept whole: factoring would compute it twice.
        let t = g.add(ab, ac);
        let both = g.factor(&[t, ab]);
        assert_eq!(g.count(&both), g.count(&[t, ab]));
    }
}
