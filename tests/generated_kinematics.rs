//! The compiled models of `generated/`, called through the `RobotKinematics` trait, against the library at 100 seeded
//! random states per compiled model: link poses and tip pose = the numeric frames of the description
//! (`link_frames`, `tip_frame`), the tip Jacobian = the numeric Jacobian (`tip_jacobian`), `J̇ q̇` = the generated
//! function evaluated on the expression graph, and = central differences in time of `J(q + t q̇) q̇`.

use symdyn::codegen::build;
use symdyn::codegen::graph::Input;
use symdyn::kinematics::{Transform, link_frames, tip_frame, tip_jacobian};
use symdyn::robot::sampling::{random_state, seeded};
use symdyn_model::RobotKinematics;
use symdyn_tests::builtin;

const STATES: usize = 100;

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: impl Fn() -> String) {
    assert_eq!(got.len(), want.len(), "{}: length", what());
    let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let e = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
    assert!(e <= tol, "{}: relative error {e:e}\n got  {got:?}\n want {want:?}", what());
}

fn flat(pose: &[[f64; 4]; 4]) -> Vec<f64> {
    pose.concat()
}

fn homogeneous(t: &Transform) -> Vec<f64> {
    let r = &t.rotation;
    let p = &t.translation;
    vec![
        r[0][0], r[0][1], r[0][2], p[0], r[1][0], r[1][1], r[1][2], p[1], r[2][0], r[2][1], r[2][2], p[2], 0.0, 0.0,
        0.0, 1.0,
    ]
}

fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    v.try_into().unwrap_or_else(|_| panic!("a state of {} entries for a model of {N} joints", v.len()))
}

/// `J(q) q̇`.
fn j_times<const N: usize>(model: &impl RobotKinematics<N>, q: &[f64; N], qd: &[f64; N]) -> Vec<f64> {
    model.tip_jacobian(q).iter().map(|row| row.iter().zip(qd).map(|(a, b)| a * b).sum()).collect()
}

/// Checks `model`, the generated model of built-in robot `name`, through the kinematics trait only.
fn check<const N: usize>(model: &impl RobotKinematics<N>, name: &str, seed: u64) {
    let robot = builtin(name);
    let built = build(&robot).unwrap_or_else(|e| panic!("{name}: {e}"));
    let jdot = built.function("tip_jacobian_dot_qd").expect("a generated J̇ q̇").output.nodes();
    let mut rng = seeded(seed);
    for k in 0..STATES {
        let [q, qd, ..] = random_state(&robot, &mut rng);
        let (qa, qda) = (array::<N>(&q), array::<N>(&qd));
        let at = |what: &str| format!("{name}, state {k}: {what}");

        let poses = model.link_poses(&qa);
        for (j, frame) in link_frames(&robot, &q).iter().enumerate() {
            assert_close(&flat(&poses[j]), &homogeneous(frame), 1e-10, || at(&format!("link_poses[{j}]")));
        }
        assert_close(&flat(&model.tip_pose(&qa)), &homogeneous(&tip_frame(&robot, &q)), 1e-10, || at("tip_pose"));

        let jac = model.tip_jacobian(&qa).concat();
        let numeric = tip_jacobian(&robot, &q);
        let want: Vec<f64> = (0..6).flat_map(|r| numeric.iter().map(move |col| col[r])).collect();
        assert_close(&jac, &want, 1e-10, || at("tip_jacobian vs the numeric Jacobian"));

        let got = model.tip_jacobian_dot_qd(&qa, &qda);
        let graph = built.graph.eval(&jdot, &|i| match i {
            Input::Q(j) => q[j],
            Input::Qd(j) => qd[j],
            _ => 0.0,
        });
        assert_close(&got, &graph, 1e-12, || at("tip_jacobian_dot_qd vs the expression graph"));
        let h = 1e-6;
        let shifted = |s: f64| array::<N>(&q.iter().zip(&qd).map(|(a, b)| a + s * b).collect::<Vec<f64>>());
        let fd: Vec<f64> = j_times(model, &shifted(h), &qda)
            .iter()
            .zip(j_times(model, &shifted(-h), &qda))
            .map(|(p, m)| (p - m) / (2.0 * h))
            .collect();
        assert_close(&got, &fd, 1e-7, || at("tip_jacobian_dot_qd vs finite differences"));
    }
}

/// The seed of a robot's random states: 61 for the registry's first robot, 62 for the next, and so on.
fn seed(name: &str) -> u64 {
    let index = robots::names().iter().position(|n| *n == name).unwrap_or_else(|| panic!("{name} is not built in"));
    61 + index as u64
}

/// One test per compiled model, named for its robot (`kinematics_match_the_library::scara`).
macro_rules! check_every_model {
    ($($module:ident => $model:ident),* $(,)?) => {
        mod kinematics_match_the_library {
            $(
                #[test]
                fn $module() {
                    let name = stringify!($module);
                    super::check(&generated::$model, name, super::seed(name));
                }
            )*
        }
    };
}
generated::for_each_model!(check_every_model);
