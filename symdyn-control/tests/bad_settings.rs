//! A library user who bypasses the command gets an error, never a panic, for bad settings at every public entry
//! point: NaN, infinite, zero and negative gains, zero-length and empty motions, counts beyond memory, strategies and
//! graphs of another size.

use generated::Scara;
use symdyn_control::motion::{self, MotionCycle, Profile, Segment};
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{
    CompositeAdaptation, ComputedTorque, PdGravity, Pid, PidGains, RobotModel, SlotineLi, SlotineLiGains, Strategy,
    balanced_gamma_inverse,
};

fn gains() -> SlotineLiGains<4, 15> {
    SlotineLiGains { lambda: [10.0; 4], kp: [0.0; 4], kd: [20.0; 4], gamma_inverse: [0.1; 15] }
}

#[test]
fn controllers_refuse_bad_numbers() {
    let beta = Scara.nominal_base_parameters();
    for bad in [f64::NAN, f64::INFINITY, -1.0] {
        let mut g = gains();
        g.lambda[1] = bad;
        assert!(SlotineLi::new(Scara, g, beta).is_err(), "lambda {bad}");
        let mut g = gains();
        g.gamma_inverse[3] = bad;
        assert!(SlotineLi::new(Scara, g, beta).is_err(), "gamma_inverse {bad}");
        let mut estimates = beta;
        estimates[0] = f64::NAN;
        assert!(SlotineLi::new(Scara, gains(), estimates).is_err(), "NaN estimate");
        let c = || SlotineLi::new(Scara, gains(), beta).expect("valid");
        assert!(c().with_hold_lead(bad).is_err(), "hold lead {bad}");
        assert!(c().with_coulomb_smoothing(bad).is_err(), "smoothing {bad}");
        assert!(c().with_composite(CompositeAdaptation::new(bad, 1.0)).is_err(), "filter {bad}");
        assert!(c().with_composite(CompositeAdaptation::least_squares(0.05, bad, 0.0)).is_err(), "weight {bad}");
        // A lower bound above the upper one, or one the initial estimates lie outside of.
        assert!(c().with_bounds([bad; 15], [-2.0; 15]).is_err(), "bounds {bad}");
        assert!(PdGravity::new(Scara, beta, [bad; 4], [1.0; 4]).is_err(), "PD {bad}");
        assert!(ComputedTorque::new(Scara, beta, [1.0; 4], [bad; 4]).is_err(), "CT {bad}");
        assert!(ComputedTorque::with_bandwidth(Scara, beta, bad, 1.0).is_err(), "CT bandwidth {bad}");
        assert!(Pid::new([PidGains::pid(bad, 0.0, 0.0); 2]).is_err(), "PID {bad}");
        let influences = influences_from_model(&Scara, 1);
        assert!(balanced_gamma_inverse::<4, 15>(&influences, &[20.0; 4], bad).is_err(), "rate {bad}");
        assert!(balanced_gamma_inverse::<4, 15>(&influences, &[bad; 4], 3.0).is_err(), "kd {bad}");
        let names = Scara.base_parameter_names();
        assert!(Strategy::default_for(&names, &influences, bad).is_err(), "duration {bad}");
    }
    // A graph or a strategy of another model.
    let influences = influences_from_model(&Scara, 1);
    assert!(balanced_gamma_inverse::<3, 15>(&influences, &[20.0; 3], 3.0).is_err(), "graph of another size");
    assert!(Strategy::default_for(&["ZZR1"], &influences, 10.0).is_err(), "names of another model");
    let other = Strategy::tune_all(&["A", "B"], &["q1"]);
    assert!(SlotineLi::new(Scara, gains(), beta).expect("valid").with_strategy(other).is_err(), "other strategy");
}

#[test]
fn motions_refuse_empty_zero_length_and_absurd_ones() {
    let ramp = Profile::Trapezoidal { ramp_fraction: 0.25 };
    for duration in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Segment::new([0.0; 2], [1.0; 2], duration, ramp).is_err(), "segment of {duration} s");
    }
    assert!(Segment::new([0.0; 2], [f64::NAN, 0.0], 1.0, ramp).is_err(), "NaN target");
    assert!(MotionCycle::builder([0.0; 2]).build(1).is_err(), "a cycle without segments");
    let cycle = MotionCycle::builder([0.0; 2]).move_to([0.5; 2], 1.0, ramp).move_to([0.0; 2], 1.0, ramp);
    assert!(cycle.clone().build(0).is_err(), "a cycle run no times");
    let cycle = cycle.build(1).expect("valid");
    for dt in [0.0, -1.0, f64::NAN, 1e-300] {
        assert!(motion::sample(&cycle, dt).is_err(), "sampled every {dt} s");
    }
}
