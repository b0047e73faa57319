//! ARX models and their estimation: least squares ([`ls`]), instrumental variables ([`iv`]), generalized least
//! squares ([`gls`]).
//!
//! `y(t) = hᵀ(t) p + v(t)` with `p = (a₁…a_m, b₁…b_m)` and
//! `hᵀ(t) = (−y(t−1), …, −y(t−m), x(t−d−1), …, x(t−d−m))`, for `t = m + d + 1 … N` (1-based, as in the paper).

pub mod gls;
pub mod iv;
mod iv_covariance;
mod lagged;
pub mod ls;

use nalgebra::DMatrix;

use crate::data::{DataError, Table};

/// A discrete-time SISO ARX model `A(z⁻¹) y = B(z⁻¹) z⁻ᵈ x`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ArxModel {
    /// `a₁ … a_m` (the leading 1 of `A` is implied).
    pub a: Vec<f64>,
    /// `b₁ … b_m` (`B` has no `z⁰` term).
    pub b: Vec<f64>,
    /// Delay `d` in samples.
    pub delay: usize,
    /// Sampling period (s).
    pub ts: f64,
}

impl ArxModel {
    /// The order `m`.
    pub fn order(&self) -> usize {
        self.a.len()
    }

    /// The parameter vector `p = (a₁…a_m, b₁…b_m)`.
    pub fn parameters(&self) -> Vec<f64> {
        self.a.iter().chain(&self.b).copied().collect()
    }

    /// The model from a parameter vector `p = (a₁…a_m, b₁…b_m)`.
    pub fn from_parameters(p: &[f64], delay: usize, ts: f64) -> ArxModel {
        let m = p.len() / 2;
        ArxModel { a: p[..m].to_vec(), b: p[m..2 * m].to_vec(), delay, ts }
    }

    /// The simulated output for input `x`, from zero initial conditions: `ŷ(t) = −Σ aᵢ ŷ(t−i) + Σ bᵢ x(t−d−i)`.
    ///
    /// The input part `Σ bᵢ x(t−d−i)` is formed first for all `t` (it vectorizes), then the recursion adds
    /// `−Σ aᵢ ŷ(t−i)` with `−a₁ ŷ(t−1)` last, so that each sample waits for the previous one by one multiply-add only.
    pub fn simulate(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let mut y = vec![0.0; n];
        for (i, b) in self.b.iter().enumerate() {
            let lag = self.delay + i + 1;
            if lag < n {
                y[lag..].iter_mut().zip(&x[..n - lag]).for_each(|(y, x)| *y += b * x);
            }
        }
        let Some((&a1, rest)) = self.a.split_first() else { return y };
        let m = self.a.len();
        // ŷ(t−1) is kept in a register: the store and reload would lengthen the recursion's critical path.
        let mut previous = y.first().copied().unwrap_or(0.0);
        for t in 1..n {
            let mut v = y[t];
            if t >= m {
                // y(t−m) … y(t−2) against a_m … a_2.
                for (a, past) in rest.iter().rev().zip(&y[t - m..t - 1]) {
                    v -= a * past;
                }
            } else {
                for (i, a) in rest.iter().enumerate().rev() {
                    if t > i + 1 {
                        v -= a * y[t - i - 2];
                    }
                }
            }
            previous = v - a1 * previous;
            y[t] = previous;
        }
        y
    }
}

/// Measured data of one joint: input `x` (e.g. the D/A value or voltage), output `y` (position), optionally the
/// reference `r` of the closed loop, sampled every `ts` seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Plant input.
    pub input: Vec<f64>,
    /// Plant output.
    pub output: Vec<f64>,
    /// Reference signal of the closed loop, if known.
    pub reference: Option<Vec<f64>>,
    /// Sampling period (s).
    pub ts: f64,
}

impl Series {
    /// The series of an input, an output and optionally a reference column of `table`, sampled every `ts` seconds.
    pub fn from_table(
        table: &Table,
        input: &str,
        output: &str,
        reference: Option<&str>,
        ts: f64,
    ) -> Result<Series, DataError> {
        let same = |column: &str, first, second| DataError::SameColumn {
            file: table.file.clone(),
            column: column.to_string(),
            first,
            second,
        };
        if input == output {
            return Err(same(input, "input", "output"));
        }
        if reference == Some(output) {
            return Err(same(output, "output", "reference"));
        }
        Ok(Series {
            input: table.column(input)?.to_vec(),
            output: table.column(output)?.to_vec(),
            reference: match reference {
                Some(r) => Some(table.column(r)?.to_vec()),
                None => None,
            },
            ts,
        })
    }

    /// Checks the data: equal lengths, finite values, a positive period; names the first problem.
    pub fn validate(&self) -> Result<(), IdentError> {
        if !(self.ts.is_finite() && self.ts > 0.0) {
            return Err(IdentError::BadPeriod { ts: self.ts });
        }
        let n = self.output.len();
        if self.input.len() != n {
            return Err(IdentError::LengthMismatch { signal: "input", got: self.input.len(), want: n });
        }
        if let Some(r) = &self.reference
            && r.len() != n
        {
            return Err(IdentError::LengthMismatch { signal: "reference", got: r.len(), want: n });
        }
        let signals: [(&'static str, Option<&Vec<f64>>); 3] =
            [("input", Some(&self.input)), ("output", Some(&self.output)), ("reference", self.reference.as_ref())];
        for (name, s) in signals {
            if let Some(s) = s
                && let Some(i) = s.iter().position(|v| !v.is_finite())
            {
                return Err(IdentError::NotFinite { signal: name, sample: i, value: s[i] });
            }
            if let Some(s) = s {
                let (i, largest) = s
                    .iter()
                    .enumerate()
                    .fold((0, 0.0f64), |acc, (i, v)| if v.abs() > acc.1 { (i, v.abs()) } else { acc });
                if largest > MAX_MAGNITUDE || (largest > 0.0 && largest < MIN_MAGNITUDE) {
                    return Err(IdentError::Magnitude { signal: name, row: i + 1, value: s[i] });
                }
            }
        }
        if !self.output.is_empty() && self.input == self.output {
            return Err(IdentError::SameSignal { first: "input", second: "output" });
        }
        Ok(())
    }
}

/// The result of an estimation.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// The model.
    pub model: ArxModel,
    /// Covariance of the parameter vector `(a, b)`: noise variance times `(HᵀH)⁻¹` for LS, the same for the filtered
    /// regression for GLS, and for IV the sandwich `(ZᵀH)⁻¹ S (HᵀZ)⁻¹` with `S` estimated for a coloured equation
    /// error (see [`iv`]).
    pub covariance: DMatrix<f64>,
    /// Loss per sample: the mean squared equation error.
    pub loss: f64,
    /// The equation errors (residuals) `y(t) − hᵀ(t) p̂` for `t = m + d + 1 … N` (for GLS: of the filtered model).
    pub residuals: Vec<f64>,
    /// Iterations used (1 for LS).
    pub iterations: usize,
    /// True when the iteration met its stopping rule (always for LS).
    pub converged: bool,
    /// GLS: the noise filter `F = 1 + f₁z⁻¹ + …` (coefficients `f₁…`), empty otherwise.
    pub noise_filter: Vec<f64>,
}

/// Everything that can go wrong in identification, naming the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentError {
    /// The sampling period is not a positive number.
    #[error("the sampling period must be a positive number of seconds, got {ts}")]
    BadPeriod {
        /// The period given.
        ts: f64,
    },
    /// Two signals have different lengths.
    #[error("the {signal} has {got} samples, the output {want}")]
    LengthMismatch {
        /// Which signal.
        signal: &'static str,
        /// Its length.
        got: usize,
        /// The output's length.
        want: usize,
    },
    /// A sample is NaN or infinite.
    #[error("the {signal} is not finite at sample {sample} ({value})")]
    NotFinite {
        /// Which signal.
        signal: &'static str,
        /// 0-based sample index.
        sample: usize,
        /// The value.
        value: f64,
    },
    /// Not enough samples for the order and delay.
    #[error("{samples} samples are too few for order {order} and delay {delay}: at least {needed} are needed")]
    TooFewSamples {
        /// Samples available.
        samples: usize,
        /// Model order.
        order: usize,
        /// Delay.
        delay: usize,
        /// Samples needed.
        needed: usize,
    },
    /// The regression matrix is rank deficient (e.g. a constant input): the named parameters cannot be identified.
    #[error("the data do not determine the model: {reason}")]
    NotExciting {
        /// What is missing, e.g. "the input is constant".
        reason: String,
    },
    /// An estimation method needs the reference signal.
    #[error("the {method} method needs the reference signal of the closed loop")]
    NeedsReference {
        /// The method.
        method: &'static str,
    },
    /// An invalid option.
    #[error("{0}")]
    InvalidOption(String),
    /// A computed quantity is not a finite floating-point number (an overflow).
    #[error("{quantity} overflow: {hint}")]
    Overflow {
        /// What overflowed.
        quantity: String,
        /// Why, and what to do.
        hint: String,
    },
    /// A signal's values are too large or too small in magnitude for the sums of squares of the estimation.
    #[error(
        "the {signal} reaches {value:e} in magnitude at data row {row}: {}; rescale the column (e.g. to SI units)",
        if value.abs() > MAX_MAGNITUDE { "beyond ±1e100 the sums of squares overflow" }
        else { "its largest value is below 1e-100, where the sums of squares underflow" }
    )]
    Magnitude {
        /// Which signal.
        signal: &'static str,
        /// 1-based data row of the value.
        row: usize,
        /// The value (the largest in magnitude).
        value: f64,
    },
    /// The same signal is given as two different ones.
    #[error(
        "the {first} and the {second} are the same signal: an ARX model needs an input that differs from the output"
    )]
    SameSignal {
        /// The first role.
        first: &'static str,
        /// The second.
        second: &'static str,
    },
    /// An order or a delay of the structure search that the data cannot fit.
    #[error(
        "{what} {value} needs at least {needed} samples (3·order + delay + 1), the data have {samples}: the largest \
         {what} they can fit is {}", limit.map_or_else(|| "none".to_string(), |l| l.to_string())
    )]
    RangeTooLarge {
        /// `"order"` or `"delay"`.
        what: &'static str,
        /// The value asked for.
        value: usize,
        /// Samples needed for it.
        needed: usize,
        /// Samples available.
        samples: usize,
        /// The largest value that fits (with the smallest of the other), if any.
        limit: Option<usize>,
    },
    /// An order above the highest the structure search tries.
    #[error(
        "order {order} is above the highest the search tries ({max}): a joint's models have orders of a few units, \
         and a candidate's work grows as the square of its order"
    )]
    OrderBeyondLimit {
        /// The order asked for.
        order: usize,
        /// The limit ([`crate::joint::structure::SelectOptions::max_order`]).
        max: usize,
    },
    /// The structure search would try more candidates than allowed.
    #[error(
        "{candidates} candidates (methods × orders × delays) are more than the {max} allowed: give fewer orders or \
         delays"
    )]
    TooManyCandidates {
        /// Candidates asked for.
        candidates: usize,
        /// The limit ([`crate::joint::structure::SelectOptions::max_candidates`]).
        max: usize,
    },
}

/// The largest magnitude a signal may have: beyond it the sums of squares of the estimation overflow.
pub const MAX_MAGNITUDE: f64 = 1e100;
/// The smallest largest-magnitude a non-zero signal may have: below it the sums of squares underflow.
pub const MIN_MAGNITUDE: f64 = 1e-100;
