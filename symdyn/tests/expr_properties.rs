//! Property tests of the symbolic engine: canonical simplification keeps the value of an expression, products and
//! sums evaluate to the products and sums of the values, derivatives match finite differences, substitution matches
//! evaluation, and equal expressions built two ways are equal data.

use proptest::prelude::*;
use symdyn::expr::{Env, Factor, Monomial, Poly, Term, Values, Var, VarKind};

/// The variables the generated polynomials use: two revolute joints (S, C), a sliding joint, a velocity, a symbol.
fn vars() -> Vec<Var> {
    vec![Var::sin(0), Var::cos(0), Var::sin(1), Var::cos(1), Var::q(2), Var::qd(0), Var::symbol(0)]
}

fn raw_terms() -> impl Strategy<Value = Vec<Term>> {
    let factor = (0..vars().len(), 1u32..4).prop_map(|(v, exp)| Factor { var: vars()[v], exp });
    let term = (-3.0f64..3.0, prop::collection::vec(factor, 0..4))
        .prop_map(|(coeff, factors)| Term { coeff, mono: factors.into_iter().collect::<Monomial>() });
    prop::collection::vec(term, 0..6)
}

fn poly() -> impl Strategy<Value = Poly> {
    raw_terms().prop_map(Poly::from_terms)
}

/// A consistent point: S and C of the same angles.
fn point() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    (-3.2f64..3.2, -3.2f64..3.2, -1.0f64..1.0, -2.0f64..2.0, 0.1f64..2.0)
}

fn env_at(p: (f64, f64, f64, f64, f64)) -> Env {
    let (q0, q1, q2, qd0, sym) = p;
    Env::new()
        .with(VarKind::Sin, &[q0.sin(), q1.sin()])
        .with(VarKind::Cos, &[q0.cos(), q1.cos()])
        .with(VarKind::Q, &[0.0, 0.0, q2])
        .with(VarKind::Qd, &[qd0])
        .with(VarKind::Qdd, &[0.0])
        .with(VarKind::Symbol, &[sym])
}

/// Evaluates raw terms directly, without any canonical form.
fn eval_raw(terms: &[Term], env: &Env) -> f64 {
    terms.iter().map(|t| t.mono.iter().fold(t.coeff, |a, f| a * env.value(f.var).powi(f.exp as i32))).sum()
}

fn scale(p: &Poly, env: &Env) -> f64 {
    // Sum of absolute term values: the size against which rounding is judged.
    p.terms()
        .iter()
        .map(|t| t.mono.iter().fold(t.coeff.abs(), |a, f| a * env.value(f.var).abs().powi(f.exp as i32)))
        .sum::<f64>()
        + 1.0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn simplification_keeps_the_value(terms in raw_terms(), p in point()) {
        let env = env_at(p);
        let canonical = Poly::from_terms(terms.clone());
        let (got, want) = (canonical.eval(&env), eval_raw(&terms, &env));
        let tol = 1e-10 * (1.0 + terms.iter().map(|t| t.coeff.abs()).sum::<f64>() * 100.0);
        prop_assert!((got - want).abs() <= tol, "canonical {got} vs raw {want}");
        // Invariant 3: no S_i² survives.
        for t in canonical.terms() {
            for f in &t.mono {
                prop_assert!(!(f.var.kind() == VarKind::Sin && f.exp > 1), "S squared left in {canonical:?}");
            }
        }
    }

    #[test]
    fn products_and_sums_evaluate_pointwise(a in poly(), b in poly(), p in point()) {
        let env = env_at(p);
        let (va, vb) = (a.eval(&env), b.eval(&env));
        let s = scale(&a, &env) * scale(&b, &env);
        prop_assert!((a.mul(&b).eval(&env) - va * vb).abs() <= 1e-10 * s);
        prop_assert!((a.add(&b).eval(&env) - (va + vb)).abs() <= 1e-10 * s);
        prop_assert!((a.sub(&b).eval(&env) - (va - vb)).abs() <= 1e-10 * s);
    }

    #[test]
    fn equal_expressions_are_equal_data(a in poly(), b in poly(), c in poly()) {
        let left = a.mul(&b).mul(&c);
        let right = a.mul(&b.mul(&c));
        prop_assert!(left.sub(&right).is_zero(), "associativity: {left:?} vs {right:?}");
        let dist = a.mul(&b.add(&c)).sub(&a.mul(&b).add(&a.mul(&c)));
        prop_assert!(dist.is_zero(), "distributivity left {dist:?}");
        prop_assert!(a.sub(&a).is_zero());
    }

    #[test]
    fn joint_derivatives_match_finite_differences(a in poly(), p in point(), joint in 0usize..3) {
        let h = 1e-6;
        let bump = |d: f64| {
            let mut q = p;
            match joint { 0 => q.0 += d, 1 => q.1 += d, _ => q.2 += d }
            a.eval(&env_at(q))
        };
        let fd = (bump(h) - bump(-h)) / (2.0 * h);
        let got = a.d_dq(joint).eval(&env_at(p));
        prop_assert!((got - fd).abs() <= 1e-5 * scale(&a, &env_at(p)), "d/dq{joint}: {got} vs fd {fd}");
    }

    #[test]
    fn velocity_derivative_and_time_derivative(a in poly(), p in point()) {
        // ∂/∂q̇₀ by finite difference in q̇₀.
        let h = 1e-6;
        let mut up = p;
        up.3 += h;
        let mut down = p;
        down.3 -= h;
        let fd = (a.eval(&env_at(up)) - a.eval(&env_at(down))) / (2.0 * h);
        prop_assert!((a.d_dqd(0).eval(&env_at(p)) - fd).abs() <= 1e-5 * scale(&a, &env_at(p)));
        // d/dt along q0(t) = q0 + q̇₀ t with q̈₀ = 0 (only joint 0 moves).
        let dt = a.time_derivative().expect("no second derivatives in the generated polynomials");
        let at = |t: f64| { let mut q = p; q.0 += p.3 * t; a.eval(&env_at(q)) };
        let fd_t = (at(h) - at(-h)) / (2.0 * h);
        let env = env_at(p).with(VarKind::Qd, &[p.3, 0.0, 0.0]);
        prop_assert!((dt.eval(&env) - fd_t).abs() <= 1e-5 * scale(&a, &env_at(p)) * (1.0 + p.3.abs()));
    }

    #[test]
    fn substitution_matches_evaluation(a in poly(), by in poly(), p in point()) {
        let env = env_at(p);
        let sym = Var::symbol(0);
        let value = by.eval(&env);
        let direct = a.eval(&env.clone().with(VarKind::Symbol, &[value]));
        let expanded = a.substitute(sym, &by);
        let substituted = expanded.eval(&env);
        // Rounding is judged against the size of the terms summed: those of `a` at the value, and those of the
        // expanded substitution, whose terms can be ten orders of magnitude above the sum they cancel to (`(C² − 1)⁷
        // q̇²¹` from `x⁷` and `by = q̇³ (C² − 1)`: terms of 1e10 summing to 4e-6, exact symbolically, 2e-6 apart in
        // floating point; the saved case in expr_properties.proptest-regressions).
        let tol = (1e-9 * scale(&a, &env) * (1.0 + value.abs()).powi(4)).max(1e-12 * scale(&expanded, &env));
        prop_assert!((direct - substituted).abs() <= tol, "{direct} vs {substituted}");
    }
}
