//! Structure selection and PIDF design with known truth: simulated ARX systems of known order and delay with white
//! and coloured noise (seeded), PIDF designs on an integrator-plus-lag plant and on the paper's eq. 9/10 plant, and
//! the errors for bad arguments.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn_control::noise::standard_normal;
use symdyn_control::{Controller, Measurement, Phase, Pid, PidGains, PidLoop, PidTransferFunction, Reference};
use symdyn_ident::joint::arx::gls::GlsOptions;
use symdyn_ident::joint::arx::{ArxModel, IdentError, Series};
use symdyn_ident::joint::linear::{self, ContinuousModel};
use symdyn_ident::joint::pidf::{self, PidfSpec};
use symdyn_ident::joint::structure::{self, Method, Row, SelectOptions, StructureTable};

const TS: f64 = 1e-3;

/// `A y = B z⁻ᵈ x + v` for white Gaussian `x` (unit variance) and the noise `v` (from `e`, white with standard
/// deviation `sigma`, coloured by `1/F` when `f` is not empty: `v(t) = −Σ fᵢ v(t−i) + e(t)`).
fn simulate(a: &[f64], b: &[f64], delay: usize, f: &[f64], sigma: f64, n: usize, seed: u64) -> Series {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let x: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
    let mut v = vec![0.0; n];
    for t in 0..n {
        let mut value = sigma * standard_normal(&mut rng);
        for (i, fi) in f.iter().enumerate() {
            if t > i {
                value -= fi * v[t - i - 1];
            }
        }
        v[t] = value;
    }
    let model = ArxModel { a: a.to_vec(), b: b.to_vec(), delay, ts: TS };
    let mut y = vec![0.0; n];
    for t in 0..n {
        let mut value = v[t];
        for (i, ai) in model.a.iter().enumerate() {
            if t > i {
                value -= ai * y[t - i - 1];
            }
        }
        for (i, bi) in model.b.iter().enumerate() {
            let lag = delay + i + 1;
            if t >= lag {
                value += bi * x[t - lag];
            }
        }
        y[t] = value;
    }
    Series { input: x, output: y, reference: None, ts: TS }
}

/// Order 3: poles 0.9 and 0.6 ± 0.469j, zeros −0.25 ± 0.433j.
const A3: [f64; 3] = [-2.1, 1.66, -0.522];
const B3: [f64; 3] = [1.0, 0.5, 0.25];
/// Order 2 (used with delay 1): poles 0.75 ± 0.37j.
const A2: [f64; 2] = [-1.5, 0.7];
const B2: [f64; 2] = [1.0, 0.5];

fn row<'a>(table: &'a StructureTable, method: &str, order: usize, delay: usize) -> &'a Row {
    table
        .rows
        .iter()
        .find(|r| r.method == method && r.order == order && r.delay == delay)
        .expect("the table has every candidate")
}

fn recommended(table: &StructureTable) -> (&'static str, usize, usize) {
    let r = table.recommended_row().expect("a recommendation");
    (r.method, r.order, r.delay)
}

#[test]
fn ls_recovers_order_3_with_white_noise() {
    let series = simulate(&A3, &B3, 0, &[], 0.1, 3000, 1);
    let table = structure::select(&series, &[Method::Ls], 1..=6, 0..=2, &SelectOptions::default()).unwrap();
    println!("{}", table.to_text());
    assert_eq!(recommended(&table), ("LS", 3, 0), "{}", table.to_text());
    let truth = row(&table, "LS", 3, 0).metrics.as_ref().unwrap();
    assert!(truth.whiteness.passed && truth.cross_correlation.passed, "{}", table.to_text());
    // An order too low leaves dynamics in the residuals.
    let low = row(&table, "LS", 2, 0).metrics.as_ref().unwrap();
    assert!(low.fpe > 1.5 * truth.fpe, "{}", table.to_text());
    assert!(!low.whiteness.passed || !low.cross_correlation.passed, "{}", table.to_text());
    // The table is serializable (JSON for the command).
    fn serializable<T: serde::Serialize>(_: &T) {}
    serializable(&table);
}

#[test]
fn ls_recovers_order_2_delay_1() {
    let series = simulate(&A2, &B2, 1, &[], 0.1, 3000, 2);
    let table = structure::select(&series, &[Method::Ls], 1..=5, 0..=3, &SelectOptions::default()).unwrap();
    println!("{}", table.to_text());
    assert_eq!(recommended(&table), ("LS", 2, 1), "{}", table.to_text());
    // Delay 0 at order 2 cannot represent the dead sample; delay 2 drops b₁.
    let truth = row(&table, "LS", 2, 1).metrics.as_ref().unwrap().fpe;
    assert!(row(&table, "LS", 2, 0).metrics.as_ref().unwrap().fpe > 1.5 * truth);
    assert!(row(&table, "LS", 2, 2).metrics.as_ref().unwrap().fpe > 1.5 * truth);
}

#[test]
fn fit_of_the_true_structure_at_low_noise() {
    for (a, b, d, seed) in [(&A3[..], &B3[..], 0, 3), (&A2[..], &B2[..], 1, 4)] {
        let series = simulate(a, b, d, &[], 0.02, 2000, seed);
        let table =
            structure::select(&series, &[Method::Ls], a.len()..=a.len(), d..=d, &SelectOptions::default()).unwrap();
        let fit = table.rows[0].metrics.as_ref().unwrap().fit_percent;
        assert!(fit >= 95.0, "fit {fit} % for order {} delay {d}\n{}", a.len(), table.to_text());
    }
}

#[test]
fn coloured_noise_gls_residuals_white_ls_not() {
    // v = e/F with F = 1 − 0.9 z⁻¹: strongly coloured equation error.
    let series = simulate(&A3, &B3, 0, &[-0.9], 0.1, 4000, 5);
    let methods = [Method::Ls, Method::Gls(GlsOptions::default())];
    let table = structure::select(&series, &methods, 1..=5, 0..=1, &SelectOptions::default()).unwrap();
    println!("{}", table.to_text());
    let ls = row(&table, "LS", 3, 0).metrics.as_ref().unwrap();
    let gls = row(&table, "GLS", 3, 0).metrics.as_ref().unwrap();
    assert!(!ls.whiteness.passed, "LS residuals should be coloured\n{}", table.to_text());
    assert!(ls.whiteness.max_abs > 5.0 * ls.whiteness.band, "{}", table.to_text());
    assert!(gls.whiteness.passed, "GLS residuals should be white\n{}", table.to_text());
    // The rule prefers the method with white residuals, and GLS finds the true structure.
    assert_eq!(recommended(&table), ("GLS", 3, 0), "{}", table.to_text());
}

#[test]
fn bad_arguments_are_named() {
    let series = simulate(&A2, &B2, 1, &[], 0.1, 500, 6);
    let options = SelectOptions::default();
    let message = |r: Result<StructureTable, IdentError>| match r {
        Err(IdentError::InvalidOption(m)) => m,
        other => panic!("expected InvalidOption, got {other:?}"),
    };
    let (lo, hi) = (4, 2);
    let m = message(structure::select(&series, &[Method::Ls], lo..=hi, 0..=1, &options));
    assert!(m.contains("orders") && m.contains("empty"), "{m}");
    let m = message(structure::select(&series, &[Method::Ls], 0..=3, 0..=1, &options));
    assert!(m.contains("order 0"), "{m}");
    let m = message(structure::select(&series, &[Method::Ls], 1..=3, hi..=lo - 3, &options));
    assert!(m.contains("delays") && m.contains("empty"), "{m}");
    let m = message(structure::select(&series, &[], 1..=3, 0..=1, &options));
    assert!(m.contains("method"), "{m}");
    let bad = SelectOptions { lags: 0, ..SelectOptions::default() };
    let m = message(structure::select(&series, &[Method::Ls], 1..=3, 0..=1, &bad));
    assert!(m.contains("lag"), "{m}");
    // Bad data are reported, not estimated.
    let mut nan = series.clone();
    nan.output[7] = f64::NAN;
    assert!(matches!(
        structure::select(&nan, &[Method::Ls], 1..=3, 0..=1, &options),
        Err(IdentError::NotFinite { signal: "output", sample: 7, .. })
    ));
    // An order the data cannot support is refused before any estimation, with the largest order that fits.
    let short = simulate(&A2, &B2, 1, &[], 0.1, 20, 7);
    let e = structure::select(&short, &[Method::Ls], 1..=8, 1..=1, &options).expect_err("order 8 on 20 samples");
    assert!(
        matches!(e, IdentError::RangeTooLarge { what: "order", value: 8, needed: 26, samples: 20, limit: Some(6) }),
        "{e:?}"
    );
    let e = structure::select(&short, &[Method::Ls], 1..=2, 0..=30, &options).expect_err("delay 30 on 20 samples");
    assert!(matches!(e, IdentError::RangeTooLarge { what: "delay", limit: Some(16), .. }), "{e:?}");
    // Too many candidates, or an order beyond the search's limit, are refused before the data are looked at.
    let e = structure::select(&short, &Method::all(), 1..=100, 0..=100, &options).expect_err("30300 candidates");
    assert!(matches!(e, IdentError::TooManyCandidates { candidates: 30300, max: 1000 }), "{e:?}");
    let e = structure::select(&short, &[Method::Ls], 1..=101, 0..=0, &options).expect_err("order 101");
    assert!(matches!(e, IdentError::OrderBeyondLimit { order: 101, max: 100 }), "{e:?}");
    // The candidates that fit but fail stay in the table as failed rows.
    let table = structure::select(&short, &[Method::Ls], 1..=6, 1..=1, &options).unwrap();
    assert!(table.recommended.is_some(), "{}", table.to_text());
}

/// The zero-order-hold equivalent of `K/(s(1 + T s))`, worked out by hand:
/// `K [(T_s − T(1−e)) z⁻¹ + (T(1−e) − T_s e) z⁻²] / ((1 − z⁻¹)(1 − e z⁻¹))`, `e = exp(−T_s/T)`.
fn zoh_integrator_lag(k: f64, t: f64, ts: f64) -> ArxModel {
    let e = (-ts / t).exp();
    ArxModel { a: vec![-(1.0 + e), e], b: vec![k * (ts - t * (1.0 - e)), k * (t * (1.0 - e) - ts * e)], delay: 0, ts }
}

/// The closed-loop characteristic polynomial in `z⁻¹` (to verify the poles the check reports).
fn characteristic(plant: &ArxModel, c: &PidTransferFunction) -> Vec<f64> {
    let a: Vec<f64> = std::iter::once(1.0).chain(plant.a.iter().copied()).collect();
    let b: Vec<f64> = std::iter::repeat_n(0.0, plant.delay + 1).chain(plant.b.iter().copied()).collect();
    let mut out = vec![0.0; a.len().max(b.len()) + 2];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in c.den.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    for (i, x) in b.iter().enumerate() {
        for (j, y) in c.num.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn eval_at_pole(c: &[f64], re: f64, im: f64) -> f64 {
    // Σ c_k z^{n−k} at z.
    let z = nalgebra::Complex::new(re, im);
    c.iter().fold(nalgebra::Complex::new(0.0, 0.0), |acc, v| acc * z + v).norm()
}

/// The discrete-time figures every design must meet: stable poles that really are the roots of the characteristic
/// polynomial, the phase-margin target in the implemented loop, a settling step, and a ramp error that vanishes.
fn check_design(plant: &ArxModel, c: &pidf::Pidf, pm_tolerance: f64) -> pidf::CheckReport {
    let report = pidf::check(plant, c).unwrap();
    println!("{report:#?}");
    assert!(report.stable && report.max_pole_magnitude < 1.0, "{:?}", report.poles);
    let poly = characteristic(plant, &c.transfer_function());
    let scale = poly.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert_eq!(report.poles.len(), poly.len() - 1);
    for (re, im) in &report.poles {
        assert!(eval_at_pole(&poly, *re, *im) < 1e-8 * scale, "({re}, {im}) is not a root");
        assert!((re * re + im * im).sqrt() < 1.0);
    }
    let pm = report.margins.phase_margin_deg.unwrap();
    assert!((pm - c.target_phase_margin_deg).abs() < pm_tolerance, "discrete phase margin {pm}");
    assert!(report.step.overshoot_percent < 40.0, "{:?}", report.step);
    assert!(report.step.settling_time.is_some(), "{:?}", report.step);
    // The ramp error tends to 1/(K_I G(1)): zero for a plant with an exact integrator (two integrators in the
    // loop), a small constant when the plant's integrator is a slow pole.
    let g1 = plant.b.iter().sum::<f64>() / (1.0 + plant.a.iter().sum::<f64>());
    let expected = if g1.is_finite() { 1.0 / (c.gains.ki * g1) } else { 0.0 };
    for ramp in std::iter::once(&report.ramp).chain(report.ramp_with_feedforward.as_ref()) {
        let error = ramp.final_error - expected;
        assert!(error.abs() < 1e-4 * report.ramp.max_error + 0.02 * expected.abs(), "{ramp:?}, expected {expected}");
    }
    report
}

#[test]
fn pidf_on_integrator_plus_lag() {
    let (k, t) = (24.37, 5.29e-3);
    let plant = ContinuousModel { num: vec![k], den: vec![t, 1.0, 0.0], dead_time: 0.0 };
    let discrete = zoh_integrator_lag(k, t, TS);
    let c = pidf::design(&plant, &PidfSpec::new(TS)).unwrap();
    println!("{c:#?}");
    assert!((c.gains.velocity_feedforward - 1.0 / k).abs() < 1e-12);
    assert!(c.derivative_zero.is_some() && c.gains.derivative_time_constant >= TS);
    // The design's own discrete margins (plant from linear::c2d) are those of the hand-made ZOH plant.
    let design_pm = c.discrete_margins.as_ref().unwrap().phase_margin_deg.unwrap();
    assert!((design_pm - 60.0).abs() < 0.5, "{design_pm}");
    let report = check_design(&discrete, &c, 0.5);
    assert!((report.margins.phase_margin_deg.unwrap() - design_pm).abs() < 1e-3);
    assert_eq!(report.margins.gain_crossovers.len(), 1, "{:?}", report.margins);
    assert!(report.margins.gain_margin_db.unwrap() >= 6.0);
    // The feedforward of the desired velocity shrinks the tracking lag; the error still vanishes.
    let ff = report.ramp_with_feedforward.as_ref().unwrap();
    assert!(ff.final_error.abs() < 1e-4 * report.ramp.max_error, "{ff:?}");
    assert!(ff.max_error < 0.8 * report.ramp.max_error, "{ff:?} vs {:?}", report.ramp);

    // Without the discrete correction the continuous design meets the target exactly, and its step-equivalent
    // implementation comes within a few degrees.
    let spec = PidfSpec { discrete_correction: false, ..PidfSpec::new(TS) };
    let raw = pidf::design(&plant, &spec).unwrap();
    let pm = raw.continuous_margins.phase_margin_deg.unwrap();
    assert!((pm - 60.0).abs() < 0.5, "continuous phase margin {pm}");
    assert_eq!(raw.continuous_margins.gain_crossovers.len(), 1);
    let raw_report = check_design(&discrete, &raw, 10.0);
    println!("uncorrected: continuous PM {pm:.2}°, implemented {:.2}°", raw_report.margins.phase_margin_deg.unwrap());
}

#[test]
fn pidf_discrete_form_is_step_equivalent() {
    let plant = ContinuousModel { num: vec![10.0], den: vec![0.02, 1.0, 0.0], dead_time: 0.0 };
    let c = pidf::design(&plant, &PidfSpec::new(TS)).unwrap();
    let PidGains { kp, ki, kd, derivative_time_constant: tf, .. } = c.gains;
    assert!(tf > 0.0);
    // The controller's response to a unit step of the error, sampled, is the continuous step response
    // K_P + K_I t + (K_D/T_f) e^{−t/T_f} at t = k T_s.
    let mut state = PidLoop::new(c.gains).unwrap();
    for step in 0..50 {
        let u = state.step(TS, 1.0, 0.0);
        let time = step as f64 * TS;
        let exact = kp + ki * time + kd / tf * (-time / tf).exp();
        assert!((u - exact).abs() < 1e-9 * exact.abs().max(1.0), "sample {step}: {u} vs {exact}");
    }
    // The parallel form equals the series form.
    for w in [1.0, 30.0, 300.0, 3000.0] {
        let s = nalgebra::Complex::new(0.0, w);
        let parallel = kp + ki / s + kd * s / (1.0 + tf * s);
        assert!((parallel - c.response(w)).norm() < 1e-9 * parallel.norm());
    }
}

/// The step-equivalent `C(z)` worked out from the series form `k (1 + s/ω_i)(1 + s/ω_d) / (s (1 + s/ω_f))`:
/// `(q₀ + q₁ z⁻¹ + q₂ z⁻²) / (1 − (1 + p) z⁻¹ + p z⁻²)` as `([q₀, q₁, q₂], p)`.
fn step_equivalent_by_hand(c: &pidf::Pidf, ts: f64) -> ([f64; 3], f64) {
    let (k, wi, wf) = (c.gain, c.integral_zero, c.filter_pole);
    let inv_wd = c.derivative_zero.map_or(0.0, |wd| 1.0 / wd);
    let tf = 1.0 / wf;
    // Partial fractions: K_I = k, K_P = k (1/ω_i + 1/ω_d − T_f), K_D = k/(ω_i ω_d) − K_P T_f.
    let kp = k * (1.0 / wi + inv_wd - tf);
    let kd = k * inv_wd / wi - kp * tf;
    // Step response K_P + k t + (K_D/T_f) e^{−t/T_f} sampled and differenced: C(z) = (1 − z⁻¹) Z{h}.
    let p = (-ts / tf).exp();
    let g = kd / tf;
    ([kp + g, k * ts - (1.0 + p) * kp - 2.0 * g, p * kp - p * k * ts + g], p)
}

/// The plant `plant` in closed loop from rest, the controller's output at sample `k` from `control(k, r(k) − y(k))`.
fn closed_loop(
    plant: &ArxModel,
    samples: usize,
    mut control: impl FnMut(usize, f64) -> f64,
    r: impl Fn(usize) -> f64,
) -> Vec<f64> {
    let (mut y, mut u) = (vec![0.0; samples], vec![0.0; samples]);
    for k in 0..samples {
        let mut v = 0.0;
        for (i, ai) in plant.a.iter().enumerate() {
            if k > i {
                v -= ai * y[k - i - 1];
            }
        }
        for (i, bi) in plant.b.iter().enumerate() {
            if k > plant.delay + i {
                v += bi * u[k - plant.delay - i - 1];
            }
        }
        y[k] = v;
        u[k] = control(k, r(k) - y[k]);
    }
    y
}

#[test]
fn the_designed_pidf_runs_as_the_control_crates_loop() {
    let eq9 = ArxModel {
        a: vec![-0.828761, -0.281923, -0.481865, 0.592652],
        b: vec![-0.007195, 0.005618, 0.004719, 0.008259],
        delay: 0,
        ts: TS,
    };
    let c = pidf::design(&linear::d2c(&eq9).unwrap(), &PidfSpec::new(TS)).unwrap();
    let (q, p) = step_equivalent_by_hand(&c, TS);
    let tf = c.transfer_function();
    for i in 0..3 {
        assert!((tf.num[i] - q[i]).abs() <= 1e-9 * q[0].abs(), "q{i}: {} vs {}", tf.num[i], q[i]);
    }
    assert!((tf.den[1] + 1.0 + p).abs() < 1e-12 && (tf.den[2] - p).abs() < 1e-12, "{:?} vs p = {p}", tf.den);
    let f = c.gains.velocity_feedforward;
    assert!(f > 0.0);

    // The difference equation u(k) = (1 + p) u(k−1) − p u(k−2) + q₀ e(k) + q₁ e(k−1) + q₂ e(k−2) + F v_d.
    let by_hand = |velocity: f64| {
        let (mut e_past, mut u_past) = ([0.0; 2], [0.0; 2]);
        move |_k: usize, e: f64| {
            let u = (1.0 + p) * u_past[0] - p * u_past[1] + q[0] * e + q[1] * e_past[0] + q[2] * e_past[1];
            (e_past, u_past) = ([e, e_past[0]], [u, u_past[0]]);
            u + f * velocity
        }
    };
    // The control crate's controller, as a user runs it.
    let pid = |velocity: f64| {
        let mut pid = Pid::new([c.gains]).unwrap();
        move |k: usize, e: f64| {
            let measured = Measurement { q: [0.0], qd: [0.0], current: None };
            let desired = Reference { q: [e], qd: [velocity], qdd: [0.0], phase: Phase::Acceleration };
            pid.step(k as f64 * TS, TS, &measured, &desired)[0]
        }
    };
    let report = pidf::check(&eq9, &c).unwrap();
    let n = report.samples;
    for (velocity, reference) in [(0.0, &(|_| 1.0) as &dyn Fn(usize) -> f64), (1.0, &|k| k as f64 * TS)] {
        let got = closed_loop(&eq9, n, pid(velocity), reference);
        let want = closed_loop(&eq9, n, by_hand(velocity), reference);
        let scale = want.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        for k in 0..n {
            assert!(
                (got[k] - want[k]).abs() <= 1e-9 * scale,
                "v_d = {velocity}, sample {k}: {} vs {}",
                got[k],
                want[k]
            );
        }
        if velocity == 0.0 {
            // The check reports the step response of this very loop.
            let peak = want.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
            let overshoot = ((peak - 1.0) * 100.0).max(0.0);
            assert!((report.step.overshoot_percent - overshoot).abs() < 1e-6, "{:?} vs {overshoot}", report.step);
        } else {
            let end = (n - 1) as f64 * TS - want[n - 1];
            let ramp = report.ramp_with_feedforward.as_ref().unwrap();
            assert!((ramp.final_error - end).abs() < 1e-9 * scale, "{ramp:?} vs {end}");
        }
    }
}

#[test]
fn pidf_for_the_papers_plant() {
    // Eq. 9, identified on the SCARA axis 2 (1 ms, order 4, d = 0), and its continuous equivalent (eq. 10).
    let eq9 = ArxModel {
        a: vec![-0.828761, -0.281923, -0.481865, 0.592652],
        b: vec![-0.007195, 0.005618, 0.004719, 0.008259],
        delay: 0,
        ts: TS,
    };
    let plant = linear::d2c(&eq9).unwrap();
    let c = pidf::design(&plant, &PidfSpec::new(TS)).unwrap();
    println!("{c:#?}");
    // F from the slow pole treated as the integrator: 1/K with K ≈ 24.37.
    let f = c.gains.velocity_feedforward;
    assert!((1.0 / f - 24.37).abs() < 0.5, "F = {f}");
    // The identified discrete model itself is the plant of the check.
    let report = check_design(&eq9, &c, 0.5);
    assert!(report.margins.gain_margin_db.unwrap() >= 5.9, "{:?}", report.margins);
    // The slow pole leaves a small constant ramp error (checked against 1/(K_I G(1)) in check_design).
    assert!(report.ramp.final_error.abs() < 0.05 * report.ramp.max_error, "{:?}", report.ramp);
    let ff = report.ramp_with_feedforward.as_ref().unwrap();
    assert!(ff.max_error < report.ramp.max_error, "{ff:?} vs {:?}", report.ramp);
}

#[test]
fn pidf_bad_specifications() {
    let plant = ContinuousModel { num: vec![10.0], den: vec![0.02, 1.0, 0.0], dead_time: 0.0 };
    let invalid = |spec: PidfSpec| match pidf::design(&plant, &spec) {
        Err(IdentError::InvalidOption(m)) => m,
        other => panic!("expected InvalidOption, got {other:?}"),
    };
    let m = invalid(PidfSpec { phase_margin_deg: 95.0, ..PidfSpec::new(TS) });
    assert!(m.contains("phase-margin"), "{m}");
    let m = invalid(PidfSpec { ts: 0.0, ..PidfSpec::new(TS) });
    assert!(m.contains("sampling period"), "{m}");
    let m = invalid(PidfSpec { crossover: Some(2000.0), ..PidfSpec::new(TS) });
    assert!(m.contains("lead") && m.contains("lower the crossover"), "{m}");
    let m = invalid(PidfSpec { crossover: Some(4000.0), ..PidfSpec::new(TS) });
    assert!(m.contains("Nyquist"), "{m}");
    let negative = ContinuousModel { num: vec![-10.0], den: vec![0.02, 1.0, 0.0], dead_time: 0.0 };
    assert!(matches!(pidf::design(&negative, &PidfSpec::new(TS)), Err(IdentError::InvalidOption(_))));
    let c = pidf::design(&plant, &PidfSpec::new(TS)).unwrap();
    let other_rate = ArxModel { ts: 2e-3, ..zoh_integrator_lag(10.0, 0.02, 2e-3) };
    assert!(matches!(pidf::check(&other_rate, &c), Err(IdentError::InvalidOption(_))));
}
