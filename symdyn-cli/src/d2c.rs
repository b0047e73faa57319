//! `symdyn d2c`: the zero-order-hold continuous equivalent of a discrete transfer function given by its coefficients
//! in `z⁻¹`, and the continuous-model report shared with `symdyn ident`.
//!
//! The discrete model is `G(z) = (b₀ + b₁z⁻¹ + … + b_k z⁻ᵏ) / (1 + a₁z⁻¹ + … + a_n z⁻ⁿ)`, converted by
//! [`d2c_coefficients`] (leading zeros of the numerator are a delay, a non-zero `b₀` a direct feedthrough; its
//! documentation has the details).
//!
//! The gain `K` reported is the one of the paper's eq. 10: the DC gain, or, for `k` integrators, the value of
//! `sᵏ G(s)` at `s = 0`. A real pole slower than the integrator threshold (`--integrator-below`, default
//! `10⁻³/ts` rad/s: a discrete pole within 0.1 % of `z = 1`) counts as an integrator for `K` — that is how eq. 10
//! writes the pole of eq. 9 at about −0.22 rad/s. The poles themselves are always reported as computed.

use std::io::Write;

use anyhow::{Context, Result};
use nalgebra::Complex;
use serde::Serialize;
use symdyn_ident::joint::arx::ArxModel;
use symdyn_ident::joint::linear::{
    ContinuousModel, Factorized, FirstOrder, SecondOrder, d2c, d2c_coefficients, default_integrator_rate,
};

use crate::args::parse_list;
use crate::format::{g5, signed_sum, z_power};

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

/// The continuous equivalent of an ARX model (with its delay as dead time).
pub fn continuous_of(model: &ArxModel, integrator_below: Option<f64>) -> Result<Continuous> {
    let c = d2c(model).context("no continuous equivalent")?;
    Ok(Continuous::new(c, integrator_below.unwrap_or_else(|| default_integrator_rate(model.ts))))
}

/// Parses the coefficients, converts and prints.
pub fn run(args: &D2cArgs, out: &mut impl Write) -> Result<()> {
    let num = parse_list("--num", &args.num)?;
    let den = parse_list("--den", &args.den)?;
    let model = d2c_coefficients(&num, &den, args.ts)
        .with_context(|| format!("--num {} --den {}: no continuous equivalent", args.num, args.den))?;
    let continuous = Continuous::new(model, args.integrator_below.unwrap_or_else(|| default_integrator_rate(args.ts)));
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

/// The factorized form `K · Π zeros / (sᵏ Π poles) · e^(−τ s)` as text.
pub fn factorized_text(f: &Factorized) -> String {
    let first = |t: &FirstOrder| format!("(1 {} {} s)", if t.root > 0.0 { "−" } else { "+" }, g5(t.t));
    let second = |s: &SecondOrder| format!("(1 + 2·{}·{} s + ({} s)²)", g5(s.damping), g5(s.t), g5(s.t));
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
