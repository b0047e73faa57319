//! The compiled models of `generated/` against the library, called through the `RobotModel` trait, at 100 seeded
//! random states per compiled model (each registry robot with one, through `generated::for_each_model!`): inverse
//! dynamics = numeric RNEA; H, C and D = the symbolic model; forward_dynamics(inverse_dynamics(q̈)) = q̈;
//! Y_b · base_parameters(π) = τ with q̇_r = q̇, q̈_r = q̈, and = Y(q, q̇, q̇_r, q̈_r) · π of the symbolic model with
//! q̇_r ≠ q̇; and the registry's compiled robots are exactly the crate's modules.

use symdyn::dynamics::{SymbolicModel, rnea};
use symdyn::robot::sampling::{random_state, seeded};
use symdyn_model::RobotModel;
use symdyn_tests::{builtin, relative_error};

const STATES: usize = 100;
const TOL: f64 = 1e-10;
/// Below this norm an error is measured absolutely (a vector that is zero at every state, e.g. gravity of a
/// horizontal joint).
const FLOOR: f64 = 1e-9;

fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    v.try_into().unwrap_or_else(|_| panic!("a state of {} entries for a model of {N} joints", v.len()))
}

fn mat_vec<const N: usize, const M: usize>(a: &[[f64; M]; N], x: &[f64]) -> Vec<f64> {
    a.iter().map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum()).collect()
}

fn assert_close(got: &[f64], want: &[f64], what: impl Fn() -> String) {
    let e = relative_error(got, want, FLOOR);
    assert!(e <= TOL, "{}: relative error {e:e}\n got  {got:?}\n want {want:?}", what());
}

/// Checks `model`, the generated model of built-in robot `name` whose `STANDARD_PARAMETERS` are `standard`, through
/// the runtime trait only.
fn check<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, name: &str, standard: &[f64], seed: u64) {
    let robot = builtin(name);
    let symbolic = SymbolicModel::derive(&robot).unwrap_or_else(|e| panic!("{name}: derivation failed: {e}"));
    let pi = &symbolic.parameters;
    assert_eq!(model.name(), robot.name, "{name}: name");
    assert_eq!((N, model.joint_names().len()), (robot.dof(), robot.dof()), "{name}: number of joints");
    let joints: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(model.joint_names().to_vec(), joints, "{name}: joint names");
    assert_eq!(model.standard_parameter_count(), pi.len(), "{name}: number of standard parameters");
    assert_eq!(standard, pi.as_slice(), "{name}: STANDARD_PARAMETERS are not the description's");
    assert_eq!(model.base_parameters_of(&pi[1..]), None, "{name}: base_parameters_of a too short π");
    let beta = model.base_parameters_of(pi).expect("π of the right length");
    assert_close(&beta, &model.nominal_base_parameters(), || format!("{name}: base_parameters(π) vs BASE_PARAMETERS"));

    let mut rng = seeded(seed);
    for k in 0..STATES {
        let [q, qd, qrd, qrdd] = random_state(&robot, &mut rng);
        let (qa, qda, qrda, qrdda) = (array::<N>(&q), array::<N>(&qd), array::<N>(&qrd), array::<N>(&qrdd));
        let qdd = &qrdd;
        let qdda = qrdda;
        let at = |what: &str| format!("{name}, state {k}: {what}");

        let tau = model.inverse_dynamics(&qa, &qda, &qdda, &beta);
        let want = rnea::inverse_dynamics(&robot, &q, &qd, qdd).expect("RNEA");
        assert_close(&tau, &want, || at("inverse_dynamics vs numeric RNEA"));

        let h = model.mass_matrix(&qa, &beta).concat();
        let want = symbolic.mass_matrix(&q, pi).expect("symbolic H").concat();
        assert_close(&h, &want, || at("mass_matrix vs symbolic model"));

        let c = model.coriolis_matrix(&qa, &qda, &beta).concat();
        let want = symbolic.coriolis_matrix(&q, &qd, pi).expect("symbolic C").concat();
        assert_close(&c, &want, || at("coriolis_matrix vs symbolic model"));

        let d = model.gravity_torques(&qa, &beta);
        let want = symbolic.gravity_torques(&q, pi).expect("symbolic D");
        assert_close(&d, &want, || at("gravity_torques vs symbolic model"));

        let back = model.forward_dynamics(&qa, &qda, &tau, &beta);
        assert_close(&back, qdd, || at("forward_dynamics(inverse_dynamics(q̈)) vs q̈"));

        let y = model.slotine_li_regressor(&qa, &qda, &qda, &qdda);
        assert_close(&mat_vec(&y, &beta), &tau, || at("slotine_li_regressor(q, q̇, q̇, q̈) · β vs inverse_dynamics"));

        let y = model.slotine_li_regressor(&qa, &qda, &qrda, &qrdda);
        let full = symbolic.slotine_li_regressor(&q, &qd, &qrd, &qrdd).expect("symbolic Y");
        let want: Vec<f64> = full.iter().map(|row| row.iter().zip(pi).map(|(a, b)| a * b).sum()).collect();
        assert_close(&mat_vec(&y, &beta), &want, || at("slotine_li_regressor(q, q̇, q̇_r, q̈_r) · β vs symbolic Y · π"));
    }
}

/// The seed of a robot's random states: 41 for the registry's first robot, 42 for the next, and so on.
fn seed(name: &str) -> u64 {
    let index = robots::names().iter().position(|n| *n == name).unwrap_or_else(|| panic!("{name} is not built in"));
    41 + index as u64
}

/// One test per compiled model, named for its robot (`matches_the_library::scara`).
macro_rules! check_every_model {
    ($($module:ident => $model:ident),* $(,)?) => {
        mod matches_the_library {
            $(
                #[test]
                fn $module() {
                    let name = stringify!($module);
                    let standard = &generated::$model::STANDARD_PARAMETERS;
                    super::check(&generated::$model, name, standard, super::seed(name));
                }
            )*
        }
    };
}
generated::for_each_model!(check_every_model);

/// The registry's `model` entry of every robot, as the compiled modules are exported.
macro_rules! model_types {
    ($($module:ident => $model:ident),* $(,)?) => {
        vec![$((stringify!($module), stringify!($model))),*]
    };
}

#[test]
fn every_registry_robot_with_a_compiled_model_has_a_module_and_every_module_a_registry_robot() {
    let registry: Vec<(&str, &str)> = robots::compiled().map(|d| (d.name, d.model.unwrap_or_default())).collect();
    let modules: Vec<(&str, &str)> = generated::for_each_model!(model_types);
    assert_eq!(
        modules, registry,
        "generated's modules (left) and the registry's compiled robots (right) differ; run \
         generated/regenerate"
    );
    assert_eq!(generated::MODELS, robots::compiled_names().as_slice());
}
