//! The generated derivative functions, evaluated directly on their expression graph, against central finite
//! differences of the generated inverse and forward dynamics, for every built-in robot at 100 seeded random states
//! within the limits (velocities away from 0, where the Coulomb sign is constant); and `∂q̈/∂τ · H = I`.

use symdyn::codegen::{Built, build};
use symdyn::robot::Robot;
use symdyn::robot::sampling::{random_state, seeded};

mod support;
use support::graph_eval::{call, run};

const STATES: usize = 100;
/// Central differences against the analytic derivatives, relative to the matrix's norm.
const TOL: f64 = 1e-7;
/// `∂q̈/∂τ · H` against the identity.
const TOL_INVERSE: f64 = 1e-10;
/// Below this norm a matrix is compared absolutely (a derivative that vanishes at every state).
const FLOOR: f64 = 1e-6;

fn relative(got: &[f64], want: &[f64]) -> f64 {
    let num: f64 = got.iter().zip(want).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    let den: f64 = want.iter().map(|b| b * b).sum::<f64>().sqrt().max(FLOOR);
    num / den
}

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    let e = relative(got, want);
    assert!(e <= tol, "{what}: relative error {e:e}\n got  {got:?}\n want {want:?}");
}

/// `∂f/∂x_j` by central differences, as a row-major `rows × x.len()` matrix; `at(x)` evaluates `f`.
fn central_difference(x: &[f64], rows: usize, at: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; rows * n];
    for j in 0..n {
        let h = 1e-5 * x[j].abs().max(1.0);
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[j] += h;
        minus[j] -= h;
        let (fp, fm) = (at(&plus), at(&minus));
        for i in 0..rows {
            m[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    m
}

/// A random state within the limits with every velocity at least a tenth of its limit away from 0.
fn state(robot: &Robot, rng: &mut rand_chacha::ChaCha8Rng) -> [Vec<f64>; 3] {
    let [q, mut qd, _, qdd] = random_state(robot, rng);
    for (v, joint) in qd.iter_mut().zip(&robot.joints) {
        let limit =
            if joint.limits.velocity.is_finite() && joint.limits.velocity > 0.0 { joint.limits.velocity } else { 1.0 };
        if v.abs() < 0.1 * limit {
            *v = if *v < 0.0 { -0.1 * limit } else { 0.1 * limit };
        }
    }
    [q, qd, qdd]
}

fn check(name: &str, built: &Built, robot: &Robot) {
    let n = robot.dof();
    let none = vec![0.0; n];
    let (id_tape, fd_tape) = (built.tape("inverse_dynamics").unwrap(), built.tape("forward_dynamics").unwrap());
    let id = |v: [&[f64]; 4]| run(&id_tape, built, v);
    let fd = |v: [&[f64]; 4]| run(&fd_tape, built, v);
    let mut rng = seeded(7);
    for k in 0..STATES {
        let [q, qd, qdd] = state(robot, &mut rng);
        let at = |what: &str| format!("{name}, state {k}: {what}");
        let tau = id([&q, &qd, &qdd, &none]);

        let d = call(built, "inverse_dynamics_derivatives", [&q, &qd, &qdd, &none, &none, &none]);
        let (dq, dqd) = d.split_at(n * n);
        let want = central_difference(&q, n, |x| id([x, &qd, &qdd, &none]));
        assert_close(dq, &want, TOL, &at("∂τ/∂q vs central differences of inverse_dynamics"));
        let want = central_difference(&qd, n, |x| id([&q, x, &qdd, &none]));
        assert_close(dqd, &want, TOL, &at("∂τ/∂q̇ vs central differences of inverse_dynamics"));

        let d = call(built, "forward_dynamics_derivatives", [&q, &qd, &none, &none, &none, &tau]);
        let (dq, rest) = d.split_at(n * n);
        let (dqd, dtau) = rest.split_at(n * n);
        let want = central_difference(&q, n, |x| fd([x, &qd, &none, &tau]));
        assert_close(dq, &want, TOL, &at("∂q̈/∂q vs central differences of forward_dynamics"));
        let want = central_difference(&qd, n, |x| fd([&q, x, &none, &tau]));
        assert_close(dqd, &want, TOL, &at("∂q̈/∂q̇ vs central differences of forward_dynamics"));
        let want = central_difference(&tau, n, |x| fd([&q, &qd, &none, x]));
        assert_close(dtau, &want, TOL, &at("∂q̈/∂τ vs central differences of forward_dynamics"));

        let h = call(built, "mass_matrix", [&q, &none, &none, &none, &none, &none]);
        let product: Vec<f64> =
            (0..n * n).map(|e| (0..n).map(|l| dtau[(e / n) * n + l] * h[l * n + e % n]).sum()).collect();
        let identity: Vec<f64> = (0..n * n).map(|e| if e / n == e % n { 1.0 } else { 0.0 }).collect();
        assert_close(&product, &identity, TOL_INVERSE, &at("∂q̈/∂τ · H vs I"));
    }
}

#[test]
fn derivatives_equal_central_differences_of_the_dynamics() {
    for d in robots::ALL {
        let (robot, _) = Robot::load(d.name, None, None).unwrap();
        let built = build(&robot).unwrap_or_else(|e| panic!("{}: {e}", d.name));
        check(d.name, &built, &robot);
    }
}
