//! Longer convergence runs: on the SCARA's phase-labelled work cycle from 5× initial estimates, the
//! default strategy derived from the parameter graph ends closer to the true parameters than the plain law; on the
//! exciting Fourier motion the plain law brings all but link 2's inertial group within 5 %.

mod common;

use common::{relative_errors, run, scara_cycle, scara_fourier, scara_gains};
use generated::Scara;
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{Controller, RobotModel, SlotineLi, SlotineLiGains, Strategy, balanced_gamma_inverse};

fn gains(rate: f64) -> SlotineLiGains<4, 15> {
    let mut g = scara_gains([1.0; 15]);
    g.kp = [0.0; 4];
    g.kd = g.kd.map(|k| 4.0 * k);
    g.gamma_inverse = balanced_gamma_inverse(&influences_from_model(&Scara, 1), &g.kd, rate).expect("graph");
    g
}

fn mean_relative_error(estimates: &[f64]) -> f64 {
    relative_errors(estimates, &Scara.nominal_base_parameters(), 0.05).iter().sum::<f64>() / 15.0
}

#[test]
fn default_strategy_beats_the_plain_law_on_the_work_cycle() {
    let truth = Scara.nominal_base_parameters();
    let initial: [f64; 15] = std::array::from_fn(|i| 5.0 * truth[i]);
    let duration = 300.0;
    let strategy = Strategy::default_for(&Scara.base_parameter_names(), &influences_from_model(&Scara, 1), duration)
        .expect("default strategy");
    let mut plain = SlotineLi::new(Scara, gains(3.0), initial).expect("valid");
    let mut tuned = SlotineLi::new(Scara, gains(3.0), initial).and_then(|c| c.with_strategy(strategy)).expect("valid");
    run(&Scara, &truth, &mut plain, &scara_cycle(), 0.001, 2, duration, 10.0);
    run(&Scara, &truth, &mut tuned, &scara_cycle(), 0.001, 2, duration, 10.0);
    let (p, t) = (
        mean_relative_error(plain.estimates().expect("adaptive")),
        mean_relative_error(tuned.estimates().expect("adaptive")),
    );
    eprintln!("mean relative error after {duration} s: plain {p:.3}, default strategy {t:.3}");
    assert!(t <= 0.75 * p, "default strategy {t} not clearly below the plain law's {p}");
}

#[test]
fn plain_law_converges_on_the_exciting_motion() {
    let truth = Scara.nominal_base_parameters();
    let initial: [f64; 15] = std::array::from_fn(|i| 5.0 * truth[i]);
    let mut c = SlotineLi::new(Scara, gains(10.0), initial).expect("valid");
    let r = run(&Scara, &truth, &mut c, &scara_fourier(), 0.001, 2, 120.0, 10.0);
    let rel = relative_errors(c.estimates().expect("adaptive"), &truth, 0.05);
    let names = Scara.base_parameter_names();
    eprintln!(
        "relative errors after 120 s: {:?}",
        names.iter().zip(&rel).map(|(n, e)| format!("{n} {e:.4}")).collect::<Vec<_>>()
    );
    // Link 2's inertial group (ZZR2, MXR2, MYR2 with the armature IA2) is the slow direction of this motion: it
    // is still converging at 120 s; every other parameter is within 5 %.
    let slow = ["ZZR2", "MXR2", "MYR2", "IA2"];
    for (i, e) in rel.iter().enumerate() {
        let bound = if slow.contains(&names[i]) { 0.5 } else { 0.05 };
        assert!(*e <= bound, "{}: relative error {e:.4} after 120 s, want <= {bound}", names[i]);
    }
    assert!(r.tail_error.iter().all(|e| *e <= 1e-3), "tracking error over the last 10 s {:?}", r.tail_error);
}
