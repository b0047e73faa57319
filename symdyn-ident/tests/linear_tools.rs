//! Tests of `symdyn_ident::joint::linear`: polynomial roots, poles and zeros, the paper's pole correction, the
//! zero-order-hold conversions both ways, and the paper's eq. 9 → eq. 10 (Lantos 1993, section 2).

use nalgebra::Complex;
use symdyn_ident::joint::arx::{ArxModel, IdentError};
use symdyn_ident::joint::linear::{
    ContinuousModel, CorrectionKind, c2d, d2c, is_stable, poles, poly_from_roots, polyval, roots, stabilize, zeros,
};

const TS: f64 = 1e-3;

fn c(re: f64, im: f64) -> Complex<f64> {
    Complex::new(re, im)
}

/// The ARX model with the given poles (conjugate pairs given once, by the member with positive imaginary part) and
/// numerator coefficients `b`.
fn model_from_poles(p: &[Complex<f64>], b: &[f64], delay: usize) -> ArxModel {
    let a = poly_from_roots(p);
    ArxModel { a: a[1..].to_vec(), b: b.to_vec(), delay, ts: TS }
}

/// Eq. 9 of the paper: axis 2 of the SCARA, GLS, order 4, d = 0, ts = 1 ms.
fn eq9() -> ArxModel {
    ArxModel {
        a: vec![-0.828761, -0.281923, -0.481865, 0.592652],
        b: vec![-0.007195, 0.005618, 0.004719, 0.008259],
        delay: 0,
        ts: TS,
    }
}

/// Largest difference of two coefficient lists relative to the largest coefficient.
fn rel_diff(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "lengths differ: got {got:?}, want {want:?}");
    let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    got.iter().zip(want).map(|(g, w)| (g - w).abs()).fold(0.0, f64::max) / scale
}

/// `p` made monic (divided by its leading coefficient).
fn monic(p: &[f64]) -> Vec<f64> {
    p.iter().map(|v| v / p[0]).collect()
}

/// `num`, `den` divided by `den`'s leading coefficient.
fn normalized(g: &ContinuousModel) -> (Vec<f64>, Vec<f64>) {
    let lead = g.den[0];
    (g.num.iter().map(|v| v / lead).collect(), monic(&g.den))
}

fn check_close(what: &str, got: f64, want: f64, tol: f64) {
    println!("{what}: got {got:.9e}, want {want:.9e}, |diff| {:.3e} (tol {tol:.1e})", (got - want).abs());
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} ± {tol}");
}

// ---------------------------------------------------------------------------------------------------------------
// Roots

#[test]
fn roots_of_a_polynomial_with_known_roots() {
    let want = [c(3.0, 0.0), c(-2.0, 0.0), c(0.5, 0.3), c(0.5, -0.3), c(1.0, 0.0), c(-0.1, 0.0)];
    let p: Vec<f64> = poly_from_roots(&want).iter().map(|v| 2.5 * v).collect();
    let got = roots(&p);
    println!("got {got:?}");
    // Descending modulus: 3, −2, 1, |0.5 ± 0.3j| = 0.583, 0.1 — the pair with positive imaginary part first.
    let order = [c(3.0, 0.0), c(-2.0, 0.0), c(1.0, 0.0), c(0.5, 0.3), c(0.5, -0.3), c(-0.1, 0.0)];
    assert_eq!(got.len(), 6);
    for (g, w) in got.iter().zip(&order) {
        assert!((g - w).norm() < 1e-12, "got {g}, want {w}");
    }
    assert_eq!(got[0].im, 0.0, "a real root has an exactly zero imaginary part");
    assert_eq!(got[3], got[4].conj(), "a pair is exactly conjugate");
}

#[test]
fn roots_degree_twelve_and_special_cases() {
    // z¹² − 0.5: twelve roots of modulus 0.5^{1/12} at angles kπ/6.
    let mut p = vec![0.0; 13];
    p[0] = 1.0;
    p[12] = -0.5;
    let got = roots(&p);
    assert_eq!(got.len(), 12);
    let r = 0.5_f64.powf(1.0 / 12.0);
    for z in &got {
        assert!((z.norm() - r).abs() < 1e-13, "{z}");
        assert!(polyval(&p, *z).norm() < 1e-14, "{z}");
    }
    // Leading zeros drop the degree; trailing zeros give exact roots at 0.
    let got = roots(&[0.0, 0.0, 1.0, -3.0, 2.0, 0.0, 0.0]);
    assert_eq!(got, vec![c(2.0, 0.0), c(1.0, 0.0), c(0.0, 0.0), c(0.0, 0.0)]);
    assert!(roots(&[]).is_empty());
    assert!(roots(&[0.0, 0.0]).is_empty());
    assert!(roots(&[4.0]).is_empty());
    assert!(roots(&[1.0, f64::NAN, 1.0]).iter().all(|z| z.re.is_nan()));
    // A double root is found to about √ε and stays a valid pair.
    let got = roots(&[1.0, -2.0, 1.0]);
    assert!(got.iter().all(|z| (z - 1.0).norm() < 1e-7), "{got:?}");
}

#[test]
fn poles_zeros_and_stability_of_an_arx_model() {
    let m = model_from_poles(&[c(0.9, 0.0), c(0.5, 0.4)], &[0.1, -0.05, 0.02], 2);
    let p = poles(&m);
    let z = zeros(&m);
    println!("poles {p:?}\nzeros {z:?}");
    assert_eq!(p.len(), 3, "the delay adds no poles to the list");
    assert!((p[0] - c(0.9, 0.0)).norm() < 1e-12);
    assert!((p[1] - c(0.5, 0.4)).norm() < 1e-12);
    assert_eq!(z.len(), 2);
    for zz in &z {
        assert!(polyval(&[0.1, -0.05, 0.02], *zz).norm() < 1e-15);
    }
    assert!(is_stable(&m));
    // An integrator is recognised exactly.
    let integ = model_from_poles(&[c(1.0, 0.0), c(0.7, 0.0)], &[0.1, 0.05], 0);
    assert!(poles(&integ).contains(&c(1.0, 0.0)), "{:?}", poles(&integ));
    assert!(!is_stable(&integ));
    // A shorter b list adds zeros at the origin.
    let short = ArxModel { a: vec![-1.2, 0.5], b: vec![0.3], delay: 0, ts: TS };
    assert_eq!(zeros(&short), vec![c(0.0, 0.0)]);
}

// ---------------------------------------------------------------------------------------------------------------
// The paper's pole correction

#[test]
fn stabilize_pulls_a_drifted_integrator_inside_and_reflects_a_negative_pole() {
    let b = [0.02, 0.01, -0.004, 0.003];
    let m = model_from_poles(&[c(1.0003, 0.0), c(-1.2, 0.0), c(0.6, 0.3)], &b, 1);
    assert!(!is_stable(&m));
    let margin = 1e-3;
    let (s, corrections) = stabilize(&m, margin);
    println!("{corrections:#?}\n{s:?}");
    assert!(is_stable(&s));
    assert_eq!(corrections.len(), 2);
    let integ = corrections.iter().find(|k| k.kind == CorrectionKind::PulledInside).unwrap();
    assert!((integ.from.re - 1.0003).abs() < 1e-9);
    assert_eq!(integ.to, c(1.0 - margin, 0.0), "min(1/1.0003, 1 − margin) = 1 − margin");
    assert_eq!(integ.gain_factor, 1.0);
    let refl = corrections.iter().find(|k| k.kind == CorrectionKind::Reflected).unwrap();
    assert!((refl.to.re + 1.0 / 1.2).abs() < 1e-12 && refl.to.im == 0.0);
    let p = poles(&s);
    for want in [c(1.0 - margin, 0.0), c(-1.0 / 1.2, 0.0), c(0.6, 0.3), c(0.6, -0.3)] {
        assert!(p.iter().any(|z| (z - want).norm() < 1e-9), "{want} not in {p:?}");
    }
    // The static gain of the factors other than the integrator-like one is kept: B(1)/Q(1) with A = (z − p₀) Q.
    let other_gain = |m: &ArxModel, p0: f64| {
        let (den, num) = symdyn_ident::joint::linear::polynomials(m);
        let q1 = polyval(&den, c(1.0, 0.0)).re / (1.0 - p0);
        num.iter().sum::<f64>() / q1
    };
    let before = other_gain(&m, 1.0003);
    let after = other_gain(&s, 1.0 - margin);
    println!("gain of the other factors: before {before}, after {after}");
    assert!((after - before).abs() < 1e-9 * before.abs());
    assert_eq!(s.delay, 1);
    assert_eq!(s.a.len(), 4);
}

#[test]
fn stabilize_reflects_a_pair_keeps_stable_models_and_clamps_the_margin() {
    let m = model_from_poles(&[c(0.9, 0.6), c(0.5, 0.0)], &[0.1, 0.02, 0.01], 0);
    let g1 = |m: &ArxModel| {
        let (den, num) = symdyn_ident::joint::linear::polynomials(m);
        num.iter().sum::<f64>() / polyval(&den, c(1.0, 0.0)).re
    };
    let (s, k) = stabilize(&m, 0.01);
    assert_eq!(k.len(), 1);
    assert!(k[0].conjugate_pair);
    assert_eq!(k[0].kind, CorrectionKind::Reflected);
    let r = c(0.9, 0.6).norm();
    assert!((k[0].to - c(0.9, 0.6) / (r * r)).norm() < 1e-12, "reflection 1/z̄");
    assert!((g1(&s) - g1(&m)).abs() < 1e-12 * g1(&m).abs(), "G(1) kept");
    // Stable: unchanged, bit for bit.
    let stable = model_from_poles(&[c(0.9, 0.0)], &[0.1], 0);
    assert_eq!(stabilize(&stable, 0.01), (stable.clone(), vec![]));
    // A pole on the circle with a NaN or huge margin does not panic.
    let on = ArxModel { a: vec![1.0], b: vec![0.1], delay: 0, ts: TS };
    let (s, k) = stabilize(&on, f64::NAN);
    assert_eq!(k.len(), 1);
    assert_eq!(s.a, vec![1.0], "margin 0 leaves z = −1 on the circle");
    let (s, _) = stabilize(&on, 7.0);
    assert!((s.a[0] - 0.1).abs() < 1e-15, "margin clamped to 0.9");
}

// ---------------------------------------------------------------------------------------------------------------
// Zero-order hold: discrete → continuous → discrete

fn assert_round_trip(tag: &str, m: &ArxModel) {
    let g = d2c(m).unwrap_or_else(|e| panic!("{tag}: {e}"));
    let back = c2d(&g, m.ts).unwrap();
    let ea = rel_diff(&back.a, &m.a);
    let eb = rel_diff(&back.b, &m.b);
    println!("{tag}: continuous {g:?}\n  |Δa| {ea:.2e}, |Δb| {eb:.2e}");
    assert!(ea < 1e-9 && eb < 1e-9, "{tag}: {back:?} vs {m:?}");
    assert_eq!(back.delay, m.delay);
}

#[test]
fn c2d_of_d2c_is_the_identity() {
    assert_round_trip("eq. 9", &eq9());
    assert_round_trip("second order", &model_from_poles(&[c(0.95, 0.1)], &[0.01, 0.008], 0));
    assert_round_trip("with delay", &model_from_poles(&[c(0.8, 0.0), c(0.3, 0.0)], &[0.2, -0.1], 3));
    assert_round_trip(
        "exact integrator",
        &model_from_poles(&[c(1.0, 0.0), c(0.8, 0.0), c(0.6, 0.5)], &[0.01, 0.005, -0.002, 0.001], 1),
    );
    assert_round_trip("double integrator", &model_from_poles(&[c(1.0, 0.0), c(1.0, 0.0)], &[0.5e-6, 0.5e-6], 0));
    assert_round_trip("unstable pole", &model_from_poles(&[c(1.05, 0.0), c(0.7, 0.0)], &[0.1, 0.05], 0));
    assert_round_trip("fast pair", &model_from_poles(&[c(-0.45, 0.7), c(0.999, 0.0)], &[0.02, 0.01, 0.03], 0));
    assert_round_trip("near the negative axis", &model_from_poles(&[c(-0.9, 0.05), c(0.95, 0.0)], &[0.1, 0.2, 0.3], 0));
    let spread = [c(0.9995, 0.0), c(0.98, 0.1), c(0.5, 0.6), c(-0.3, 0.8), c(0.1, 0.0), c(0.01, 0.0)];
    assert_round_trip(
        "order 9",
        &model_from_poles(&spread, &[0.01, -0.02, 0.03, 0.01, 0.005, -0.004, 0.002, 0.001, 5e-4], 0),
    );
}

#[test]
fn an_exact_integrator_gives_an_exact_zero_pole() {
    let m = model_from_poles(&[c(1.0, 0.0), c(0.8, 0.0)], &[0.01, 0.008], 0);
    let g = d2c(&m).unwrap();
    assert_eq!(*g.den.last().unwrap(), 0.0);
    assert_eq!(g.integrators(), 1);
    assert!(g.poles().contains(&c(0.0, 0.0)));
    // K = lim (z − 1) G(z) / ts = B(1) / (ts Q(1)).
    let k = (0.01 + 0.008) / (TS * (1.0 - 0.8));
    check_close("K of an exact integrator", g.gain(), k, 1e-9 * k);
}

// ---------------------------------------------------------------------------------------------------------------
// Zero-order hold: continuous → discrete → continuous

fn assert_continuous_round_trip(tag: &str, g: &ContinuousModel, ts: f64) {
    let m = c2d(g, ts).unwrap();
    let back = d2c(&m).unwrap();
    let (num, den) = normalized(&back);
    let (wnum, wden) = normalized(g);
    let en = rel_diff(&num, &wnum);
    let ed = rel_diff(&den, &wden);
    println!("{tag}: discrete {m:?}\n  back {back:?}\n  |Δnum| {en:.2e}, |Δden| {ed:.2e}");
    assert!(en < 1e-9 && ed < 1e-9, "{tag}");
    assert!((back.dead_time - g.dead_time).abs() < 1e-12);
}

#[test]
fn d2c_of_c2d_is_the_identity() {
    // K/(s(1 + Ts)), K = 24, T = 5 ms.
    let (k, t) = (24.0, 5e-3);
    let integ = ContinuousModel { num: vec![k], den: vec![t, 1.0, 0.0], dead_time: 0.0 };
    assert_continuous_round_trip("K/(s(1+Ts))", &integ, TS);
    let back = d2c(&c2d(&integ, TS).unwrap()).unwrap();
    assert_eq!(back.integrators(), 1);
    check_close("K", back.gain(), k, 1e-9 * k);
    let f = back.factorized();
    check_close("T", f.time_constants[0].t, t, 1e-12);
    // A lightly damped pair with a zero and 3 ms dead time: (1 + 0.002 s)/(1 + 2·0.05 s/2000 + s²/2000²).
    let w0: f64 = 2000.0;
    let pair = ContinuousModel {
        num: vec![0.002 * 3.0, 3.0],
        den: vec![1.0 / (w0 * w0), 2.0 * 0.05 / w0, 1.0],
        dead_time: 3e-3,
    };
    assert_continuous_round_trip("lightly damped pair", &pair, TS);
    let f = d2c(&c2d(&pair, TS).unwrap()).unwrap().factorized();
    check_close("D", f.second_order[0].damping, 0.05, 1e-10);
    check_close("T of the pair", f.second_order[0].t, 1.0 / w0, 1e-14);
    // Double integrator with a lag, relative degree 3: the numerator's rounding residue is dropped.
    let dbl = ContinuousModel { num: vec![2.0], den: vec![0.01, 1.0, 0.0, 0.0], dead_time: 0.0 };
    assert_continuous_round_trip("K/(s²(1+Ts))", &dbl, 1e-2);
}

#[test]
fn c2d_matches_the_analytic_step_response() {
    // K/(s(1 + Ts)): y(t) = K (t − T (1 − e^{−t/T})) for a unit step.
    let (k, t) = (24.0, 5e-3);
    let g = ContinuousModel { num: vec![k], den: vec![t, 1.0, 0.0], dead_time: 2e-3 };
    let m = c2d(&g, TS).unwrap();
    assert_eq!(m.delay, 2);
    let y = m.simulate(&[1.0; 40]);
    for (i, yi) in y.iter().enumerate() {
        let tt = (i as f64 * TS - 2e-3).max(0.0);
        let want = k * (tt - t * (1.0 - (-tt / t).exp()));
        assert!((yi - want).abs() < 1e-12 * k, "sample {i}: {yi} vs {want}");
    }
    // A fractional dead time of 1.5 samples on 1/(1 + Ts): one more b coefficient, a padded with a zero.
    let lag = ContinuousModel { num: vec![2.0], den: vec![t, 1.0], dead_time: 1.5 * TS };
    let m = c2d(&lag, TS).unwrap();
    println!("fractional dead time: {m:?}");
    assert_eq!((m.delay, m.a.len(), m.b.len()), (1, 2, 2));
    let y = m.simulate(&[1.0; 30]);
    for (i, yi) in y.iter().enumerate() {
        let tt = (i as f64 * TS - 1.5 * TS).max(0.0);
        let want = 2.0 * (1.0 - (-tt / t).exp());
        assert!((yi - want).abs() < 1e-12, "sample {i}: {yi} vs {want}");
    }
}

#[test]
fn conversions_reject_what_has_no_equivalent() {
    let neg = model_from_poles(&[c(-0.5, 0.0), c(0.9, 0.0)], &[0.1, 0.1], 0);
    let e = d2c(&neg).unwrap_err();
    println!("{e}");
    assert!(matches!(&e, IdentError::InvalidOption(s) if s.contains("negative real pole")), "{e}");
    let at_zero = ArxModel { a: vec![-0.5, 0.0], b: vec![0.1, 0.2], delay: 0, ts: TS };
    let e = d2c(&at_zero).unwrap_err();
    assert!(e.to_string().contains("z = 0"), "{e}");
    // A common trailing zero of a and b is a delay, not a pole at 0.
    let delayed = ArxModel { a: vec![-0.5, 0.0], b: vec![0.1, 0.0], delay: 0, ts: TS };
    assert_eq!(d2c(&delayed).unwrap().den.len(), 2);
    let nan = ArxModel { a: vec![f64::NAN], b: vec![0.1], delay: 0, ts: TS };
    assert!(d2c(&nan).unwrap_err().to_string().contains("non-finite"));
    assert!(matches!(d2c(&ArxModel { ts: 0.0, ..eq9() }), Err(IdentError::BadPeriod { .. })));
    let biproper = ContinuousModel { num: vec![1.0, 1.0], den: vec![1.0, 2.0], dead_time: 0.0 };
    assert!(c2d(&biproper, TS).unwrap_err().to_string().contains("strictly proper"));
    let negative_delay = ContinuousModel { num: vec![1.0], den: vec![1.0, 2.0], dead_time: -1.0 };
    assert!(c2d(&negative_delay, TS).is_err());
    assert!(c2d(&ContinuousModel { num: vec![1.0], den: vec![0.0], dead_time: 0.0 }, TS).is_err());
    assert!(matches!(c2d(&biproper, f64::NAN), Err(IdentError::BadPeriod { .. })));
}

// ---------------------------------------------------------------------------------------------------------------
// The paper: eq. 9 → eq. 10

/// Lantos 1993, section 2, eq. 9 → eq. 10. The paper prints
///
/// ```text
/// G(s) = (24.3666 − 0.049844 s + 1.24168·10⁻⁶ s² − 1.23455·10⁻⁸ s³) / (s (1 + T1 s)(1 + 2 D T2 s + T2² s²))
/// T1 = 0.00528626 s, D = 0.0756408, T2 = 0.000452803 s
/// ```
///
/// with "a zero at s = 469" and the nearly cancelled "pole (−167 ± j2202) and zero (−184 ± j2043) pair". (The OCR
/// reads T2 as "0.000052803" and the s² exponent as "10 4": T2 = 1/|−167 ± j2202| = 0.000452…, and the s²
/// coefficient's mantissa 1.24168 only fits 10⁻⁶.)
///
/// Eq. 9 has no integrator: its pole nearest 1 is z = 0.99978 (A(1) = 1.03·10⁻⁴), i.e. s = −0.2204 rad/s, stable.
/// Eq. 10 writes that slow pole as `s`; `with_integrators` does that (the factor s + 0.2204 becomes s).
///
/// Tolerances: the pole and zero locations are printed to whole rad/s — one unit of that digit, ±1, since the paper
/// evidently truncates (our zero pair's imaginary part 2043.58 is printed "j2043"). T2 is printed to 6 digits
/// (±5·10⁻¹⁰ s) but the exact conversion of the 6-digit eq. 9 lands 1.7·10⁻⁹ s (4·10⁻⁶) away — more than rounding
/// eq. 9's coefficients to 6 decimals explains (~3·10⁻⁷), though small — so ±3·10⁻⁹ s. D (6 digits) agrees to
/// 1.9·10⁻⁴ relative (rounding explains ~3·10⁻⁶), so ±2·10⁻⁵. K, T1 and the s and s³ coefficients differ from ours
/// by a common 0.14–0.15 % (the paper's K/T1 agrees with ours to 10⁻⁴) — far beyond the printed precision, and
/// beyond what the rounding of eq. 9 can do (at most 2·10⁻⁴ on K, 3·10⁻⁵ on T1): the paper's way of turning the slow
/// pole into an integrator differs from "s + p₀ → s". They are asserted to 0.2 %; the s² coefficient agrees to
/// 10⁻⁵. (Moving z = 0.99978 to exactly 1 and the real pole 0.82788 down by the same 2.2·10⁻⁴, which keeps a₁,
/// gives K = 24.3667, T1 to 8·10⁻⁵ and the s and s³ coefficients to 5·10⁻⁵ — but moves the s² coefficient
/// 1.4·10⁻³ away and leaves D as it is, so it is not exactly the paper's rule either.)
#[test]
fn paper_eq9_to_eq10() {
    let m = eq9();
    let zp = poles(&m);
    println!("eq. 9 poles (z): {zp:?}");
    check_close("eq. 9 pole nearest z = 1", zp[0].re, 0.99978, 5e-6);
    assert!(zp[0].norm() < 1.0 && is_stable(&m), "eq. 9 is stable: the near-1 pole is inside the circle");
    assert!(stabilize(&m, 1e-3).1.is_empty(), "the paper's correction has nothing to do on eq. 9");

    let g = d2c(&m).unwrap();
    println!("continuous: {g:?}\npoles {:?}\nzeros {:?}", g.poles(), g.zeros());
    let slow = g.poles().iter().find(|p| p.norm() < 1.0).copied().unwrap();
    check_close("slow pole (rad/s)", slow.re, -0.2204, 1e-4);
    let (gi, replaced) = g.with_integrators(1.0);
    assert_eq!(replaced.len(), 1);
    let f = gi.factorized();
    println!("{f:#?}");
    assert_eq!(f.integrators, 1);
    assert_eq!(f.time_constants.len(), 1);
    assert_eq!(f.second_order.len(), 1);
    assert_eq!(f.zero_time_constants.len(), 1);
    assert_eq!(f.zero_second_order.len(), 1);
    assert_eq!(f.dead_time, 0.0);

    // Pole pair −167 ± j2202, zero pair −184 ± j2043, zero +469 (printed to whole rad/s: ±1).
    let pp = f.second_order[0].root;
    check_close("pole pair Re", pp.re, -167.0, 1.0);
    check_close("pole pair Im", pp.im, 2202.0, 1.0);
    let zp = f.zero_second_order[0].root;
    check_close("zero pair Re", zp.re, -184.0, 1.0);
    check_close("zero pair Im", zp.im, 2043.0, 1.0);
    check_close("non-minimum-phase zero", f.zero_time_constants[0].root, 469.0, 1.0);

    check_close("T2 (s)", f.second_order[0].t, 0.000452803, 3e-9);
    check_close("D", f.second_order[0].damping, 0.0756408, 2e-5);
    let k = f.gain;
    check_close("K", k, 24.3666, 0.002 * 24.3666);
    check_close("T1 (s)", f.time_constants[0].t, 0.00528626, 0.002 * 0.00528626);
    check_close("K/T1", k / f.time_constants[0].t, 24.3666 / 0.00528626, 2e-4 * 24.3666 / 0.00528626);

    // The numerator K(1 + b1 s + b2 s² + b3 s³) multiplied out, lowest power first.
    let scale = gi.den[gi.den.len() - 2];
    let num: Vec<f64> = gi.num.iter().rev().map(|v| v / scale).collect();
    check_close("numerator s⁰", num[0], 24.3666, 0.002 * 24.3666);
    check_close("numerator s¹", num[1], -0.049844, 0.002 * 0.049844);
    check_close("numerator s²", num[2], 1.24168e-6, 2e-5 * 1.24168e-6);
    check_close("numerator s³", num[3], -1.23455e-8, 0.002 * 1.23455e-8);

    // Without the integrator approximation K is the DC gain B(1)/A(1) of eq. 9 itself.
    let dc = m.b.iter().sum::<f64>() / (1.0 + m.a.iter().sum::<f64>());
    check_close("DC gain of eq. 9", g.gain(), dc, 1e-9 * dc);
}

#[test]
fn factorized_form_of_a_known_model() {
    // 5 (1 − s/400) / (s (1 + 0.01 s)(1 + 2·0.2·s/1000 + s²/1000²)), 1 ms dead time.
    let w = 1000.0_f64;
    let den = [0.0, 0.01, 1.0, 0.0];
    let pair = [1.0 / (w * w), 0.4 / w, 1.0];
    let mul = |p: &[f64], q: &[f64]| {
        let mut r = vec![0.0; p.len() + q.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in q.iter().enumerate() {
                r[i + j] += a * b;
            }
        }
        r
    };
    let g = ContinuousModel { num: vec![-5.0 / 400.0, 5.0], den: mul(&den[1..], &pair), dead_time: 1e-3 };
    let f = g.factorized();
    println!("{f:#?}");
    assert_eq!(f.integrators, 1);
    check_close("K", f.gain, 5.0, 1e-12);
    check_close("T", f.time_constants[0].t, 0.01, 1e-14);
    assert!(f.time_constants[0].root < 0.0);
    check_close("D", f.second_order[0].damping, 0.2, 1e-12);
    check_close("T pair", f.second_order[0].t, 1e-3, 1e-15);
    check_close("zero", f.zero_time_constants[0].root, 400.0, 1e-9);
    check_close("zero T", f.zero_time_constants[0].t, 1.0 / 400.0, 1e-15);
    assert_eq!(f.dead_time, 1e-3);
    // G(jω) includes the dead time.
    let r = g.frequency_response(100.0);
    let no_delay = ContinuousModel { dead_time: 0.0, ..g.clone() }.frequency_response(100.0);
    assert!((r.norm() - no_delay.norm()).abs() < 1e-12);
    assert!(((no_delay / r).arg() - 0.1).abs() < 1e-12);
}
