//! `symdyn d2c`: the zero-order-hold continuous equivalent of a discrete transfer function given by its coefficients
//! in `z⁻¹`, and the continuous-model report shared with `symdyn ident`.
//!
//! The discrete model is `G(z) = (b₀ + b₁z⁻¹ + … + b_k z⁻ᵏ) / (1 + a₁z⁻¹ + … + a_n z⁻ⁿ)`. The library's
//! [`ArxModel`] has no `z⁰` term in its numerator, so the command maps the other cases onto it exactly:
//!
//! - leading zeros `b₀ = … = b_d = 0` are a delay of `d` samples (the paper's eq. 9 is written with `b₀ = 0`, which
//!   is no delay at all); the delay becomes the dead time `d·ts`;
//! - a direct feedthrough `b₀ ≠ 0` is split off: `G(z) = b₀ + G'(z)` with the strictly proper
//!   `G'(z) = Σ (bᵢ − b₀aᵢ) z⁻ⁱ / A(z⁻¹)`. A constant gain is its own zero-order-hold equivalent, so the continuous
//!   model is `b₀ + G'(s)`, with `G'(s)` from [`d2c`] — a proper (not strictly proper) `G(s)`.
//!
//! The gain `K` reported is the one of the paper's eq. 10: the DC gain, or, for `k` integrators, the value of
//! `sᵏ G(s)` at `s = 0`. A real pole slower than the integrator threshold (`--integrator-below`, default
//! `10⁻³/ts` rad/s: a discrete pole within 0.1 % of `z = 1`) counts as an integrator for `K` — that is how eq. 10
//! writes the pole of eq. 9 at about −0.22 rad/s. The poles themselves are always reported as computed.

use std::io::Write;

use anyhow::{Context, Result, bail};
use nalgebra::Complex;
use serde::Serialize;
use symdyn_ident::arx::ArxModel;
use symdyn_ident::linear::{ContinuousModel, Factorized, d2c};

use crate::args::parse_list;

/// Arguments of `symdyn d2c`.
#[derive(Debug, Clone, clap::Args)]
pub struct D2cArgs {
    /// Numerator coefficients in z⁻¹, comma-separated: b0,b1,…,bk for b0 + b1 z⁻¹ + … (leading zeros after b0 are a
    /// delay; a non-zero b0 is a direct feedthrough).
    #[arg(long, value_name = "B0,B1,...", allow_hyphen_values = true)]
    pub num: String,
    /// Denominator coefficients in z⁻¹, comma-separated: 1,a1,…,an for 1 + a1 z⁻¹ + … (a first coefficient other
    /// than 1 is divided out).
    #[arg(long, value_name = "1,A1,...", allow_hyphen_values = true)]
    pub den: String,
    /// Sampling period in seconds.
    #[arg(long, value_name = "SECONDS", value_parser = parse_period)]
    pub ts: f64,
    /// Real poles slower than this (rad/s) count as integrators for the gain K (default: 0.001/ts).
    #[arg(long, value_name = "RAD_PER_S", value_parser = parse_rate)]
    pub integrator_below: Option<f64>,
    /// Print exactly one JSON object on stdout: {"gain": K, "poles": [[re, im], …], "zeros": [[re, im], …]}.
    #[arg(long)]
    pub json: bool,
}

/// The `continuous` object of the JSON outputs.
#[derive(Debug, Clone, Serialize)]
pub struct ContinuousJson {
    /// The gain `K` of the factorized form (see the module documentation).
    pub gain: f64,
    /// The poles `[re, im]` in rad/s.
    pub poles: Vec<[f64; 2]>,
    /// The zeros `[re, im]` in rad/s.
    pub zeros: Vec<[f64; 2]>,
}

/// A continuous equivalent with the quantities both commands report.
#[derive(Debug, Clone)]
pub struct Continuous {
    /// The model as computed.
    pub model: ContinuousModel,
    /// The factorized form with the slow real poles taken as integrators.
    pub factorized: Factorized,
    /// The slow real poles taken as integrators (rad/s).
    pub slow_poles: Vec<f64>,
    /// The threshold used (rad/s).
    pub integrator_below: f64,
}

impl Continuous {
    /// Wraps `model`, taking real poles with `|p| ≤ integrator_below` as integrators for the factorized form.
    pub fn new(model: ContinuousModel, integrator_below: f64) -> Continuous {
        let (quasi, slow_poles) = model.with_integrators(integrator_below);
        Continuous { factorized: quasi.factorized(), model, slow_poles, integrator_below }
    }

    /// The `continuous` JSON object.
    pub fn json(&self) -> ContinuousJson {
        let pairs = |v: Vec<Complex<f64>>| v.iter().map(|z| [z.re, z.im]).collect();
        ContinuousJson {
            gain: self.factorized.gain,
            poles: pairs(self.model.poles()),
            zeros: pairs(self.model.zeros()),
        }
    }

    /// The text report: rational form, gain, poles, zeros and the factorized form, each line indented by `indent`.
    pub fn write_text(&self, indent: &str, out: &mut impl Write) -> Result<()> {
        let m = &self.model;
        let f = &self.factorized;
        writeln!(out, "{indent}G(s) = {}", rational(&m.num, &m.den, m.dead_time))?;
        let k = f.integrators;
        let gain_meaning = match k {
            0 => "the DC gain G(0)".to_string(),
            1 => "s·G(s) at s = 0, the velocity gain (1 integrator)".to_string(),
            k if k > 1 => format!("s^{k}·G(s) at s = 0 ({k} integrators)"),
            k => format!("G(s)/s^{} at s = 0 ({} differentiators)", -k, -k),
        };
        writeln!(out, "{indent}K = {}: {gain_meaning}", g5(f.gain))?;
        for p in &self.slow_poles {
            writeln!(
                out,
                "{indent}  the real pole s = {} rad/s is slower than {} rad/s and is taken as an integrator for K",
                g5(*p),
                g5(self.integrator_below)
            )?;
        }
        let poles = m.poles();
        if poles.is_empty() {
            writeln!(out, "{indent}poles (rad/s): none")?;
        } else {
            writeln!(out, "{indent}poles (rad/s):")?;
            for p in poles {
                writeln!(out, "{indent}  {}", root_text(p))?;
            }
        }
        let zeros = m.zeros();
        if zeros.is_empty() {
            writeln!(out, "{indent}zeros (rad/s): none")?;
        } else {
            writeln!(out, "{indent}zeros (rad/s):")?;
            for z in zeros {
                writeln!(out, "{indent}  {}", root_text(z))?;
            }
        }
        writeln!(out, "{indent}factorized: G(s) = {}", factorized_text(f))?;
        for (i, t) in f.time_constants.iter().enumerate() {
            writeln!(out, "{indent}  T{} = {} s (pole {} rad/s)", i + 1, g5(t.t), g5(t.root))?;
        }
        for (i, s) in f.second_order.iter().enumerate() {
            writeln!(
                out,
                "{indent}  pole pair {}: T = {} s (ω0 = {} rad/s), D = {}",
                i + 1,
                g5(s.t),
                g5(1.0 / s.t),
                g5(s.damping)
            )?;
        }
        for (i, t) in f.zero_time_constants.iter().enumerate() {
            let side = if t.root > 0.0 { ", right half-plane: non-minimum phase" } else { "" };
            writeln!(out, "{indent}  zero {}: T = {} s (s = {} rad/s{side})", i + 1, g5(t.t), g5(t.root))?;
        }
        for (i, s) in f.zero_second_order.iter().enumerate() {
            writeln!(
                out,
                "{indent}  zero pair {}: T = {} s (ω0 = {} rad/s), D = {}",
                i + 1,
                g5(s.t),
                g5(1.0 / s.t),
                g5(s.damping)
            )?;
        }
        if f.dead_time > 0.0 {
            writeln!(out, "{indent}  dead time τ = {} s", g5(f.dead_time))?;
        }
        Ok(())
    }
}

/// The default integrator threshold for period `ts`: `10⁻³/ts` rad/s (a discrete pole within 0.1 % of `z = 1`).
pub fn default_integrator_below(ts: f64) -> f64 {
    1e-3 / ts
}

/// The continuous equivalent of an ARX model (with its delay as dead time).
pub fn continuous_of(model: &ArxModel, integrator_below: Option<f64>) -> Result<Continuous> {
    let c = d2c(model).context("no continuous equivalent")?;
    Ok(Continuous::new(c, integrator_below.unwrap_or_else(|| default_integrator_below(model.ts))))
}

/// Parses the coefficients, converts and prints.
pub fn run(args: &D2cArgs, out: &mut impl Write) -> Result<()> {
    let num = parse_list("--num", &args.num)?;
    let den = parse_list("--den", &args.den)?;
    let continuous = convert(&num, &den, args.ts, args.integrator_below)?;
    if args.json {
        serde_json::to_writer(&mut *out, &continuous.json())?;
        writeln!(out)?;
    } else {
        writeln!(out, "discrete model (ts = {} s):", g5(args.ts))?;
        writeln!(out, "  G(z) = {}", discrete_text(&num, &den))?;
        writeln!(out)?;
        writeln!(out, "continuous equivalent (zero-order hold):")?;
        continuous.write_text("  ", out)?;
    }
    Ok(())
}

/// The continuous equivalent of `num(z⁻¹)/den(z⁻¹)` (coefficients from `z⁰` on; see the module documentation).
pub fn convert(num: &[f64], den: &[f64], ts: f64, integrator_below: Option<f64>) -> Result<Continuous> {
    let lead = den[0];
    if lead == 0.0 {
        bail!("--den must start with the z⁰ coefficient, which cannot be 0 (write 1,a1,a2,…)");
    }
    let a: Vec<f64> = den[1..].iter().map(|v| v / lead).collect();
    let mut b: Vec<f64> = num.iter().map(|v| v / lead).collect();
    if b.iter().all(|&v| v == 0.0) {
        bail!("--num is all zeros: the model has no continuous equivalent worth the name (G = 0)");
    }
    // Trailing zeros of the numerator carry nothing.
    while b.last() == Some(&0.0) {
        b.pop();
    }
    let threshold = integrator_below.unwrap_or_else(|| default_integrator_below(ts));
    let b0 = b[0];
    if b0 == 0.0 {
        // b₁ … : the first non-zero b is at z^{−(d+1)}.
        let first = b.iter().position(|&v| v != 0.0).unwrap_or(1);
        let delay = first - 1;
        if a.is_empty() && b.len() == first + 1 {
            // b z^{−(d+1)}: the zero-order hold of a gain with a dead time of d + 1 samples.
            let c = ContinuousModel { num: vec![b[first]], den: vec![1.0], dead_time: (delay + 1) as f64 * ts };
            return Ok(Continuous::new(c, threshold));
        }
        let model = ArxModel { a, b: b[first..].to_vec(), delay, ts };
        return continuous_of(&model, Some(threshold));
    }
    // Direct feedthrough: G = b0 + G' with G' = Σ (bᵢ − b0 aᵢ) z⁻ⁱ / A.
    let n = a.len().max(b.len() - 1);
    let coefficient = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let b_rest: Vec<f64> = (1..=n).map(|i| coefficient(&b, i) - b0 * coefficient(&a, i - 1)).collect();
    if a.is_empty() && b_rest.iter().all(|&v| v == 0.0) {
        // A pure gain.
        return Ok(Continuous::new(ContinuousModel { num: vec![b0], den: vec![1.0], dead_time: 0.0 }, threshold));
    }
    let strictly_proper = if b_rest.iter().all(|&v| v == 0.0) {
        ContinuousModel { num: vec![0.0], den: vec![1.0], dead_time: 0.0 }
    } else {
        let model = ArxModel { a, b: b_rest, delay: 0, ts };
        d2c(&model).context("no continuous equivalent of the strictly proper part G(z) − b0")?
    };
    // b0 + num/den = (b0·den + num)/den, num padded to den's length (highest first).
    let den_s = strictly_proper.den.clone();
    let mut num_s = vec![0.0; den_s.len()];
    for (i, v) in strictly_proper.num.iter().rev().take(den_s.len()).enumerate() {
        num_s[den_s.len() - 1 - i] += v;
    }
    for (k, d) in den_s.iter().enumerate() {
        num_s[k] += b0 * d;
    }
    Ok(Continuous::new(ContinuousModel { num: num_s, den: den_s, dead_time: 0.0 }, threshold))
}

/// Five significant digits, in plain notation for moderate magnitudes and scientific otherwise; no `-0`.
pub fn g5(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor();
    if (-3.0..6.0).contains(&e) {
        let decimals = (4.0 - e).max(0.0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        format!("{x:.4e}")
    }
}

/// A root as `re ± im j` text, with `ω0` and `D` for a complex one (only the member with `im ≥ 0` is called with a
/// pair in mind; the other prints with its own sign).
fn root_text(z: Complex<f64>) -> String {
    if z.im == 0.0 {
        g5(z.re)
    } else {
        let sign = if z.im < 0.0 { '−' } else { '+' };
        let w0 = z.norm();
        format!("{} {sign} {}j  (ω0 = {}, D = {})", g5(z.re), g5(z.im.abs()), g5(w0), g5(-z.re / w0))
    }
}

/// A polynomial in `var` (coefficients highest first) as text, e.g. `2 s^2 − 0.5 s + 1`.
fn poly_text(c: &[f64], var: &str) -> String {
    let degree = c.len().saturating_sub(1);
    signed_sum(c.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, &v)| {
        let term = match degree - i {
            0 => g5(v.abs()),
            1 if v.abs() == 1.0 => var.to_string(),
            1 => format!("{} {var}", g5(v.abs())),
            p if v.abs() == 1.0 => format!("{var}^{p}"),
            p => format!("{} {var}^{p}", g5(v.abs())),
        };
        (v < 0.0, term)
    }))
}

/// Terms joined with their signs (`a − b + c`, a leading `−` for a negative first term); `0` when there are none.
pub fn signed_sum(terms: impl Iterator<Item = (bool, String)>) -> String {
    let mut s = String::new();
    for (negative, term) in terms {
        if s.is_empty() {
            if negative {
                s.push('−');
            }
        } else {
            s.push_str(if negative { " − " } else { " + " });
        }
        s.push_str(&term);
    }
    if s.is_empty() { "0".into() } else { s }
}

/// `(num) / (den) · e^(−τ s)`.
fn rational(num: &[f64], den: &[f64], dead_time: f64) -> String {
    let mut s = if den.len() == 1 && den[0] == 1.0 {
        poly_text(num, "s")
    } else {
        format!("({}) / ({})", poly_text(num, "s"), poly_text(den, "s"))
    };
    if dead_time > 0.0 {
        s.push_str(&format!(" · e^(−{} s)", g5(dead_time)));
    }
    s
}

/// The discrete model as text in `z⁻¹`.
fn discrete_text(num: &[f64], den: &[f64]) -> String {
    let series = |c: &[f64]| {
        signed_sum(c.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, &v)| {
            let term = match i {
                0 => g5(v.abs()),
                i if v.abs() == 1.0 => z_power(i),
                i => format!("{} {}", g5(v.abs()), z_power(i)),
            };
            (v < 0.0, term)
        }))
    };
    format!("({}) / ({})", series(num), series(den))
}

/// `z⁻ⁱ` with superscript digits.
pub fn z_power(i: usize) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let exponent: String = i.to_string().chars().map(|c| DIGITS[c.to_digit(10).unwrap_or(0) as usize]).collect();
    format!("z⁻{exponent}")
}

/// The factorized form `K · Π zeros / (sᵏ Π poles) · e^(−τ s)` as text.
pub fn factorized_text(f: &Factorized) -> String {
    let first =
        |t: &symdyn_ident::linear::FirstOrder| format!("(1 {} {} s)", if t.root > 0.0 { "−" } else { "+" }, g5(t.t));
    let second =
        |s: &symdyn_ident::linear::SecondOrder| format!("(1 + 2·{}·{} s + ({} s)²)", g5(s.damping), g5(s.t), g5(s.t));
    let zeros: Vec<String> =
        f.zero_time_constants.iter().map(first).chain(f.zero_second_order.iter().map(second)).collect();
    let mut poles: Vec<String> = Vec::new();
    match f.integrators {
        0 => {}
        1 => poles.push("s".into()),
        k if k > 0 => poles.push(format!("s^{k}")),
        _ => {}
    }
    poles.extend(f.time_constants.iter().map(first).chain(f.second_order.iter().map(second)));
    let mut s = g5(f.gain);
    if f.integrators < 0 {
        let k = -f.integrators;
        s.push_str(&if k == 1 { " · s".to_string() } else { format!(" · s^{k}") });
    }
    if !zeros.is_empty() {
        s.push_str(" · ");
        s.push_str(&zeros.join(" "));
    }
    match poles.len() {
        0 => {}
        1 => {
            s.push_str(" / ");
            s.push_str(&poles[0]);
        }
        _ => {
            s.push_str(" / (");
            s.push_str(&poles.join(" "));
            s.push(')');
        }
    }
    if f.dead_time > 0.0 {
        s.push_str(&format!(" · e^(−{} s)", g5(f.dead_time)));
    }
    s
}

/// Clap parser of a sampling period: a positive, finite number of seconds.
pub fn parse_period(text: &str) -> Result<f64, String> {
    let v: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if v.is_finite() && v > 0.0 { Ok(v) } else { Err(format!("the sampling period must be positive, got {text}")) }
}

/// Clap parser of a rate in rad/s: a non-negative, finite number.
pub fn parse_rate(text: &str) -> Result<f64, String> {
    let v: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number of rad/s"))?;
    if v.is_finite() && v >= 0.0 { Ok(v) } else { Err(format!("the rate must be a non-negative number, got {text}")) }
}
