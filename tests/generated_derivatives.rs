//! The compiled derivative functions of `generated/`, called through the `RobotDerivatives` trait, for every compiled
//! model at 100 seeded random states (velocities away from 0, where the Coulomb sign is constant): against central
//! differences of the compiled model's own inverse and forward dynamics, `∂q̈/∂τ · H = I`, and, at the first 10
//! states, against the generator's expression graph evaluated directly.

use symdyn::codegen::build;
use symdyn::codegen::graph::Input;
use symdyn::robot::sampling::{random_state, seeded};
use symdyn_model::RobotDerivatives;
use symdyn_tests::{builtin, relative_error};

const STATES: usize = 100;
/// States at which the graph is evaluated too (its interpreter is slow in debug builds).
const GRAPH_STATES: usize = 10;
/// Central differences against the analytic derivatives.
const TOL_DIFFERENCE: f64 = 1e-7;
/// The compiled code against the graph it was emitted from, and `∂q̈/∂τ · H` against `I`.
const TOL: f64 = 1e-10;
/// Below this norm a matrix is compared absolutely.
const FLOOR: f64 = 1e-6;

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: impl Fn() -> String) {
    let e = relative_error(got, want, FLOOR);
    assert!(e <= tol, "{}: relative error {e:e}\n got  {got:?}\n want {want:?}", what());
}

/// `∂f/∂x` by central differences, `[i][j] = ∂f_i/∂x_j` flattened row-major.
fn central_difference<const N: usize>(x: &[f64; N], at: impl Fn(&[f64; N]) -> [f64; N]) -> Vec<f64> {
    let mut m = vec![0.0; N * N];
    for j in 0..N {
        let h = 1e-5 * x[j].abs().max(1.0);
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        let (fp, fm) = (at(&plus), at(&minus));
        for i in 0..N {
            m[i * N + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    m
}

fn check<M: RobotDerivatives<N, B>, const N: usize, const B: usize>(model: &M, name: &str) {
    let robot = builtin(name);
    let built = build(&robot).unwrap_or_else(|e| panic!("{name}: {e}"));
    let beta = model.nominal_base_parameters();
    let graph = |f: &str, q: &[f64; N], qd: &[f64; N], third: &[f64; N]| -> Vec<f64> {
        let function = built.function(f).unwrap_or_else(|| panic!("no function {f}"));
        built.graph.eval(&function.output.nodes(), &|i| match i {
            Input::Q(k) => q[k],
            Input::Qd(k) => qd[k],
            Input::Qdd(k) | Input::Tau(k) => third[k],
            Input::Beta(k) => beta[k],
            other => panic!("{other:?} is not an argument of {f}"),
        })
    };
    let mut rng = seeded(17);
    for k in 0..STATES {
        let [q, qd, _, qdd] = random_state(&robot, &mut rng);
        let q: [f64; N] = q.try_into().expect("N joints");
        let mut qd: [f64; N] = qd.try_into().expect("N joints");
        let qdd: [f64; N] = qdd.try_into().expect("N joints");
        let limits = model.velocity_limits();
        for (v, l) in qd.iter_mut().zip(limits) {
            let l = if l.is_finite() && l > 0.0 { l } else { 1.0 };
            if v.abs() < 0.1 * l {
                *v = if *v < 0.0 { -0.1 * l } else { 0.1 * l };
            }
        }
        let at = |what: &str| format!("{name}, state {k}: {what}");
        let tau = model.inverse_dynamics(&q, &qd, &qdd, &beta);

        let (dq, dqd) = model.inverse_dynamics_derivatives(&q, &qd, &qdd, &beta);
        let want = central_difference(&q, |x| model.inverse_dynamics(x, &qd, &qdd, &beta));
        assert_close(dq.as_flattened(), &want, TOL_DIFFERENCE, || at("∂τ/∂q vs central differences"));
        let want = central_difference(&qd, |x| model.inverse_dynamics(&q, x, &qdd, &beta));
        assert_close(dqd.as_flattened(), &want, TOL_DIFFERENCE, || at("∂τ/∂q̇ vs central differences"));

        let (fq, fqd, ftau) = model.forward_dynamics_derivatives(&q, &qd, &tau, &beta);
        let want = central_difference(&q, |x| model.forward_dynamics(x, &qd, &tau, &beta));
        assert_close(fq.as_flattened(), &want, TOL_DIFFERENCE, || at("∂q̈/∂q vs central differences"));
        let want = central_difference(&qd, |x| model.forward_dynamics(&q, x, &tau, &beta));
        assert_close(fqd.as_flattened(), &want, TOL_DIFFERENCE, || at("∂q̈/∂q̇ vs central differences"));
        let want = central_difference(&tau, |x| model.forward_dynamics(&q, &qd, x, &beta));
        assert_close(ftau.as_flattened(), &want, TOL_DIFFERENCE, || at("∂q̈/∂τ vs central differences"));
        let h = model.mass_matrix(&q, &beta);
        let product: Vec<f64> = (0..N * N).map(|e| (0..N).map(|l| ftau[e / N][l] * h[l][e % N]).sum()).collect();
        let identity: Vec<f64> = (0..N * N).map(|e| if e / N == e % N { 1.0 } else { 0.0 }).collect();
        assert_close(&product, &identity, TOL, || at("∂q̈/∂τ · H vs I"));

        if k < GRAPH_STATES {
            let want = graph("inverse_dynamics_derivatives", &q, &qd, &qdd);
            let got = [dq.as_flattened(), dqd.as_flattened()].concat();
            assert_close(&got, &want, TOL, || at("inverse_dynamics_derivatives vs the graph"));
            let want = graph("forward_dynamics_derivatives", &q, &qd, &tau);
            let got = [fq.as_flattened(), fqd.as_flattened(), ftau.as_flattened()].concat();
            assert_close(&got, &want, TOL, || at("forward_dynamics_derivatives vs the graph"));
        }
    }
}

/// One test per compiled model, named for its robot (`derivatives::scara`).
macro_rules! check_every_model {
    ($($module:ident => $model:ident),* $(,)?) => {
        mod derivatives {
            $(
                #[test]
                fn $module() {
                    super::check(&generated::$model, stringify!($module));
                }
            )*
        }
    };
}
generated::for_each_model!(check_every_model);
