//! One step of the Slotine–Li controller (regressor, torque, masked update, strategy check) on the 6-DOF PUMA 560 and
//! the SCARA, with the default strategy derived from the parameter graph; the regressor alone for scale; and the step
//! with the composite term, gradient and least-squares (its filtered regressor takes seven more regressor
//! evaluations; the least-squares gain a rank-one update of the `B × B` gain per joint).

// `criterion_group!` declares the group as an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use generated::{Puma560, Scara};
use std::hint::black_box;
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{
    CompositeAdaptation, Controller, Measurement, Phase, Reference, RobotModel, SlotineLi, SlotineLiGains, Strategy,
};

fn bench_robot<M: RobotModel<N, B> + Clone, const N: usize, const B: usize>(c: &mut Criterion, name: &str, model: M) {
    let beta = model.nominal_base_parameters();
    let initial = beta.map(|b| 5.0 * b);
    let gains = SlotineLiGains { lambda: [10.0; N], kp: [50.0; N], kd: [20.0; N], gamma_inverse: [1e-3; B] };
    let strategy = Strategy::default_for(&model.base_parameter_names(), &influences_from_model(&model, 1), 1e9)
        .expect("default strategy");
    let reference = Reference {
        q: std::array::from_fn(|i| 0.3 + 0.1 * i as f64),
        qd: std::array::from_fn(|i| 0.5 - 0.2 * i as f64),
        qdd: std::array::from_fn(|i| -0.4 + 0.15 * i as f64),
        phase: Phase::Acceleration,
    };
    let measured = Measurement { q: reference.q.map(|x| x + 1e-3), qd: reference.qd.map(|x| x - 2e-3), current: None };
    let dt = 1e-3;
    let mut controller =
        SlotineLi::new(model.clone(), gains, initial).and_then(|c| c.with_strategy(strategy)).expect("valid");
    let mut t = 0.0;
    c.bench_function(&format!("slotine_li_step_{name}"), |b| {
        b.iter(|| {
            t += dt;
            controller.step(black_box(t), dt, black_box(&measured), black_box(&reference))
        })
    });
    // The regressor alone, for scale: the step is the regressor plus about 2 N B multiply-adds.
    let qrd = reference.qd;
    c.bench_function(&format!("slotine_li_regressor_alone_{name}"), |b| {
        b.iter(|| model.slotine_li_regressor(black_box(&measured.q), black_box(&measured.qd), &qrd, &reference.qdd))
    });
    let mut composite = SlotineLi::new(model.clone(), gains, initial)
        .and_then(|c| c.with_composite(CompositeAdaptation { start_after: 0.0, ..CompositeAdaptation::new(0.01, 1.0) }))
        .expect("valid");
    let mut t = 0.0;
    c.bench_function(&format!("slotine_li_step_composite_{name}"), |b| {
        b.iter(|| {
            t += dt;
            composite.step(black_box(t), dt, black_box(&measured), black_box(&reference))
        })
    });
    let settings = CompositeAdaptation { start_after: 0.0, ..CompositeAdaptation::least_squares(0.01, 1e4, 0.01) };
    let mut least_squares =
        SlotineLi::new(model.clone(), gains, initial).and_then(|c| c.with_composite(settings)).expect("valid");
    let mut t = 0.0;
    c.bench_function(&format!("slotine_li_step_least_squares_{name}"), |b| {
        b.iter(|| {
            t += dt;
            least_squares.step(black_box(t), dt, black_box(&measured), black_box(&reference))
        })
    });
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "puma560", Puma560);
    bench_robot(c, "scara", Scara);
}

criterion_group!(slotine_li, benches);
criterion_main!(slotine_li);
