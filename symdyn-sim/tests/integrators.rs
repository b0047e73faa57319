//! RK4 against the error-controlled step on the same closed-loop runs with drives, and RK4's convergence order on
//! the full plant.

mod common;

use common::{puma_cycle, puma_pd, scara_cycle, scara_pd};
use generated::{Puma5603Dof, Scara};
use symdyn_control::{Controller, RobotModel, Trajectory};

use symdyn_sim::{Actuation, Drive, Drives, Integrator, Log, Simulation};

/// Largest difference of the true positions, currents of two logs.
fn difference<const N: usize>(a: &Log<N>, b: &Log<N>) -> (f64, f64) {
    assert_eq!(a.samples.len(), b.samples.len(), "same number of samples");
    let mut dq: f64 = 0.0;
    let mut di: f64 = 0.0;
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for j in 0..N {
            dq = dq.max((x.q[j] - y.q[j]).abs());
            di = di.max((x.current[j] - y.current[j]).abs());
        }
    }
    (dq, di)
}

/// Drives without quantization, so that the controller's command is a smooth function of the state and the runs
/// differ by integration error alone.
fn unquantized<const N: usize>(mut drives: Drives<N>) -> Drives<N> {
    for d in &mut drives.joints {
        d.encoder = None;
        d.dac.bits = 31;
    }
    drives
}

fn runs<M, C, T, const N: usize, const B: usize>(
    model: M,
    drives: Drives<N>,
    ts: f64,
    integrators: &[Integrator],
    controller: impl Fn() -> C,
    trajectory: &T,
    duration: f64,
) -> Vec<Log<N>>
where
    M: RobotModel<N, B> + Clone,
    C: Controller<N>,
    T: Trajectory<N>,
{
    integrators
        .iter()
        .map(|i| {
            let beta = model.nominal_base_parameters();
            let sim = Simulation::new(model.clone(), beta, Actuation::Drives(drives), ts)
                .expect("valid plant")
                .with_integrator(*i);
            sim.run(&mut controller(), trajectory, duration).expect("the closed loop is stable")
        })
        .collect()
}

#[test]
fn scara_rk4_agrees_with_the_adaptive_step() {
    let beta = Scara.nominal_base_parameters();
    let cycle = scara_cycle(1);
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    let drives = unquantized(Drives::sized_for_motion(&Scara, &beta, &cycle, 0.01, gear).expect("sizable"));
    let default = Simulation::new(Scara, beta, Actuation::Drives(drives), 5e-3).expect("valid").integrator();
    let integrators = [default, Integrator::Adaptive { tolerance: 1e-10 }];
    let logs = runs(Scara, drives, 5e-3, &integrators, || scara_pd(beta), &cycle, 2.0);
    let (dq, di) = difference(&logs[0], &logs[1]);
    assert!(dq < 1e-11, "positions: RK4 {default:?} vs adaptive differ by {dq:e} rad, want < 1e-11");
    assert!(di < 1e-6, "currents differ by {di:e} A, want < 1e-6");
    assert!(logs[1].stats.rejected_steps > 0 || logs[1].stats.steps > 400, "the adaptive step worked");
}

#[test]
fn puma_3dof_rk4_agrees_with_the_adaptive_step() {
    let beta = Puma5603Dof.nominal_base_parameters();
    let cycle = puma_cycle(1);
    let gear = [-62.6111, 107.815, -53.7063];
    let drives = unquantized(Drives::sized_for_motion(&Puma5603Dof, &beta, &cycle, 0.01, gear).expect("sizable"));
    let integrators = [Integrator::Rk4 { step: 100e-6 }, Integrator::Adaptive { tolerance: 1e-10 }];
    let logs = runs(Puma5603Dof, drives, 1e-3, &integrators, || puma_pd(beta), &cycle, 1.5);
    let (dq, di) = difference(&logs[0], &logs[1]);
    assert!(dq < 1e-8, "positions: RK4 vs adaptive differ by {dq:e} rad, want < 1e-8");
    assert!(di < 1e-3, "currents differ by {di:e} A, want < 1e-3");
}

/// Halving the RK4 step shrinks the difference to a fine reference by about 2⁴. Ideal actuators: the drives' current
/// loops would need steps far below the sampling period to be in RK4's asymptotic range, where the differences sink
/// into rounding.
#[test]
fn rk4_converges_at_fourth_order_on_the_plant() {
    let beta = Scara.nominal_base_parameters();
    let cycle = scara_cycle(1);
    let integrators =
        [Integrator::Rk4 { step: 2.5e-3 }, Integrator::Rk4 { step: 1.25e-3 }, Integrator::Rk4 { step: 0.125e-3 }];
    let logs: Vec<_> = integrators
        .iter()
        .map(|i| {
            let sim = Simulation::new(Scara, beta, Actuation::Ideal, 5e-3).expect("valid plant").with_integrator(*i);
            sim.run(&mut scara_pd(beta), &cycle, 2.0).expect("stable")
        })
        .collect();
    let (e1, _) = difference(&logs[0], &logs[2]);
    let (e2, _) = difference(&logs[1], &logs[2]);
    let ratio = e1 / e2;
    assert!(e2 > 1e-11, "the differences are above rounding: {e2:e}");
    assert!((12.0..=20.0).contains(&ratio), "error ratio got {ratio} ({e1:e} / {e2:e}), want ≈ 16");
}
