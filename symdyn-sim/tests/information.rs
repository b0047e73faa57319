//! The information observer of the composite least-squares fit: its parts of the estimate error add up to the
//! controller's actual error, its information matrix is the inverse of the controller's gain, and a torque error
//! known in advance shows as the bias it predicts.

// Checks index several arrays in lockstep.
#![allow(clippy::needless_range_loop)]

use generated::Scara;
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{RobotModel, SlotineLi, Strategy};
use symdyn_sim::convergence::information::{InformationObserver, Observed};
use symdyn_sim::convergence::{self, ConvergenceConfig};
use symdyn_sim::{Actuation, Drive, Simulation};

fn scara_config(duration: f64) -> ConvergenceConfig<4, 15> {
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    let mut config = ConvergenceConfig::defaults(&Scara, 0.005, gear);
    config.duration = duration;
    config
}

/// Runs the default controller from 5× estimates on the plant with parameters `plant`, observed against `truth`;
/// returns the controller and the observer.
fn observed_run(
    plant: [f64; 15],
    truth: [f64; 15],
    duration: f64,
) -> (SlotineLi<Scara, 4, 15>, InformationObserver<4, 15>) {
    let config = scara_config(duration);
    let initial = plant.map(|b| 5.0 * b);
    // The default strategy for this length: its finishing stages change the rates (and so rescale the gain) at
    // mid-run.
    let strategy = Strategy::default_for(&Scara.base_parameter_names(), &influences_from_model(&Scara, 1), duration)
        .expect("strategy");
    let mut controller = SlotineLi::new(Scara, config.gains, initial)
        .and_then(|c| c.with_strategy(strategy))
        .and_then(|c| c.with_hold_lead(0.5))
        .and_then(|c| c.with_coulomb_smoothing(0.005))
        .and_then(|c| c.with_composite(config.composite.expect("the defaults are composite")))
        .and_then(|c| c.with_prediction_record())
        .expect("controller");
    let mut observer = InformationObserver::new(truth, initial, config.gains.gamma_inverse);
    let trajectory = convergence::motion(&Scara, &config.motion, duration).expect("motion");
    let sim = Simulation::new(Scara, plant, Actuation::Ideal, 0.005).expect("plant");
    sim.run(&mut Observed { controller: &mut controller, observer: &mut observer }, &trajectory, duration)
        .expect("runs");
    (controller, observer)
}

#[test]
fn the_parts_add_up_to_the_error_and_the_information_is_the_inverse_gain() {
    let truth = Scara.nominal_base_parameters();
    let (controller, observer) = observed_run(truth, truth, 3.0);
    let info = observer.information(0.05, 0.005);
    let estimates = controller.parameter_estimates();
    let predicted = info.predicted_error();
    let unexplained = info.unexplained(estimates);
    for i in 0..15 {
        let initial_error = 4.0 * truth[i].abs();
        let got = estimates[i] - truth[i];
        assert!(
            unexplained[i].abs() <= 1e-7 * initial_error + 1e-12,
            "{}: error {got:e}, predicted {:e} (prior {:e}, residual {:e}, tracking {:e})",
            Scara.base_parameter_names()[i],
            predicted[i],
            info.prior[i],
            info.residual[i],
            info.tracking[i]
        );
    }
    // The run must have moved the estimates, and through the rows: the check above is not the prior alone.
    let moved = (0..15).filter(|&i| (estimates[i] - 5.0 * truth[i]).abs() > 0.5 * truth[i].abs()).count();
    assert!(moved >= 10, "only {moved} estimates moved by half their initial error");
    assert!(info.rows > 1000, "rows {}", info.rows);
    // The strategy changed the rates along the run, so the rescaling of the gain was followed too.
    assert_ne!(controller.gains().gamma_inverse, scara_config(3.0).gains.gamma_inverse, "no rate changed");
    // I = P⁻¹: the observer's sum of rows against the controller's Sherman–Morrison updates.
    let p = controller.least_squares_gain().expect("least-squares gain");
    let inverse = nalgebra::DMatrix::from_fn(15, 15, |i, k| info.matrix[i][k]).try_inverse().expect("invertible");
    for i in 0..15 {
        for k in 0..15 {
            let scale = (p[i][i] * p[k][k]).sqrt();
            assert!(
                (inverse[(i, k)] - p[i][k]).abs() <= 1e-6 * scale,
                "P[{i}][{k}] = {:e}, I⁻¹ = {:e}",
                p[i][k],
                inverse[(i, k)]
            );
        }
    }
}

#[test]
fn a_known_parameter_error_of_the_truth_shows_as_its_predicted_bias() {
    // The same closed loop observed against a truth that is off by δ in one parameter: every row's residual then
    // carries the known torque error −W_f,k δ, and the error against that truth is larger by −δ in that parameter
    // only. The data carry it (the residual part), what the prior has not yet forgotten the rest; the tracking
    // part does not depend on the truth.
    let truth = Scara.nominal_base_parameters();
    let names = Scara.base_parameter_names();
    let k = names.iter().position(|n| *n == "MXR2").expect("MXR2");
    let delta = 0.1 * truth[k];
    let mut told = truth;
    told[k] += delta;
    let (_, exact) = observed_run(truth, truth, 3.0);
    let (_, off) = observed_run(truth, told, 3.0);
    let (a, b) = (exact.information(0.05, 0.005), off.information(0.05, 0.005));
    for i in 0..15 {
        let want = if i == k { -delta } else { 0.0 };
        let moved = (b.residual[i] + b.prior[i]) - (a.residual[i] + a.prior[i]);
        assert!((moved - want).abs() <= 1e-7 * delta.abs(), "{}: moved {moved:e}, want {want:e}", names[i]);
        assert!((b.tracking[i] - a.tracking[i]).abs() <= 1e-9 * a.tracking[i].abs().max(delta.abs()));
    }
    let by_data = b.residual[k] - a.residual[k];
    assert!(
        by_data < -0.5 * delta && by_data > -1.0001 * delta,
        "the residual part moved by {by_data:e} of {:e}",
        -delta
    );
}
