//! The library's evaluator of the generated functions (`Built::evaluate_all`, what `symdyn eval --generated`
//! prints) against the compiled models of `generated/`: every function, bit for bit, at 10 seeded random states per
//! compiled model, with the base parameters the compiled `base_parameters` gives for the nominal standard ones.

use symdyn::codegen::{Evaluation, build};
use symdyn::robot::sampling::{random_state, seeded};
use symdyn_model::{RobotDerivatives, RobotKinematics, RobotModel};
use symdyn_tests::builtin;

const STATES: usize = 10;

fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    v.try_into().unwrap_or_else(|_| panic!("{} entries for a model of {N} joints", v.len()))
}

/// Asserts that `got` has exactly the bits of the evaluator's `name`.
fn assert_same(evaluation: &Evaluation, name: &str, got: &[f64], at: &str) {
    let want = evaluation.functions.get(name).unwrap_or_else(|| panic!("no function {name}")).flat();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(got), bits(&want), "{at}: {name}\n compiled  {got:?}\n evaluator {want:?}");
}

fn check<M, const N: usize, const B: usize>(model: &M, name: &str, standard: &[f64])
where
    M: RobotModel<N, B> + RobotKinematics<N> + RobotDerivatives<N, B>,
{
    let robot = builtin(name);
    let built = build(&robot).unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut rng = seeded(83);
    for k in 0..STATES {
        let at = format!("{name}, state {k}");
        let [q, qd, _, qdd] = random_state(&robot, &mut rng);
        let e = built.evaluate_all(&q, &qd, &qdd, None).unwrap_or_else(|err| panic!("{at}: {err}"));
        let beta = model.base_parameters_of(standard).expect("the standard parameters fit");
        assert_same(&e, "base_parameters", &beta, &at);
        let (q, qd, qdd) = (array::<N>(&q), array::<N>(&qd), array::<N>(&qdd));
        let tau = model.inverse_dynamics(&q, &qd, &qdd, &beta);
        assert_same(&e, "inverse_dynamics", &tau, &at);
        assert_same(&e, "mass_matrix", model.mass_matrix(&q, &beta).as_flattened(), &at);
        assert_same(&e, "coriolis_matrix", model.coriolis_matrix(&q, &qd, &beta).as_flattened(), &at);
        assert_same(&e, "gravity_torques", &model.gravity_torques(&q, &beta), &at);
        let y = model.slotine_li_regressor(&q, &qd, &qd, &qdd);
        assert_same(&e, "slotine_li_regressor", y.as_flattened(), &at);
        assert_same(&e, "forward_dynamics", &model.forward_dynamics(&q, &qd, &tau, &beta), &at);
        let poses: Vec<f64> = model.link_poses(&q).iter().flat_map(|m| m.as_flattened().to_vec()).collect();
        assert_same(&e, "link_poses", &poses, &at);
        assert_same(&e, "tip_pose", model.tip_pose(&q).as_flattened(), &at);
        assert_same(&e, "tip_jacobian", model.tip_jacobian(&q).as_flattened(), &at);
        assert_same(&e, "tip_jacobian_dot_qd", &model.tip_jacobian_dot_qd(&q, &qd), &at);
        let (dq, dqd) = model.inverse_dynamics_derivatives(&q, &qd, &qdd, &beta);
        assert_same(&e, "inverse_dynamics_derivatives", &[dq.as_flattened(), dqd.as_flattened()].concat(), &at);
        let (fq, fqd, hinv) = model.forward_dynamics_derivatives(&q, &qd, &tau, &beta);
        let got = [fq.as_flattened(), fqd.as_flattened(), hinv.as_flattened()].concat();
        assert_same(&e, "forward_dynamics_derivatives", &got, &at);
        assert_eq!(e.functions.len(), 13, "{at}: every function compared");
    }
}

/// One test per compiled model, named for its robot (`bit_for_bit::scara`).
macro_rules! check_every_model {
    ($($module:ident => $model:ident),* $(,)?) => {
        mod bit_for_bit {
            $(
                #[test]
                fn $module() {
                    super::check(&generated::$model, stringify!($module), &generated::$model::STANDARD_PARAMETERS);
                }
            )*
        }
    };
}
generated::for_each_model!(check_every_model);
