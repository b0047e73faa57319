//! Dynamic parameters of a robot from measured motion and torques: the inverse dynamic identification model
//! (IDIM) with ordinary and weighted least squares on the base regressor, excitation trajectories, validation,
//! physical consistency and payload identification.
//!
//! # Input data
//!
//! A CSV file with a header row, every cell a number ([`Record::read_csv`], [`Columns`]). The default columns for
//! an `n`-joint robot are
//!
//! | column | meaning |
//! |---|---|
//! | `t` | time (s), strictly increasing; the steps may be irregular |
//! | `q1` … `qn` | joint positions (rad, or m for a prismatic joint) |
//! | `qd1` … `qdn` | joint velocities (optional: used when all are present) |
//! | `tau1` … `taun` | joint torques (N m, or N for a prismatic joint) |
//!
//! Other names are given through [`Columns`] (the EMPS file's `t_s`, `q_meas_m`, `u_V`), and a torque measured as a
//! voltage through a per-joint gain: the EMPS motor force is `35.15065188 N/V · u_V`. Other columns are ignored.
//! A cell that is not a finite number is an error naming the line and the column; a time that does not increase is
//! an error naming the row; a position that jumps between two samples far beyond what the steps around it predict
//! (a restart, an encoder fault, runs joined in one file) is an error naming the signal and the times
//! ([`Record::check`]).
//!
//! # Method
//!
//! 1. **Uniform grid** ([`Record::uniform`]): steps within 1 % of the median are taken as uniform; otherwise every
//!    signal is resampled onto the median step by piecewise-cubic Hermite interpolation (the measured velocities
//!    are the slopes of the positions when given). A step longer than half a period at the cutoff (step 2) is a
//!    gap — a logger that paused, runs joined in one file — that interpolation would fill with motion and torques
//!    never measured: an error naming it ([`IdimError::Gap`]; the Panda log's steps of up to 8.8 ms lie far below
//!    the 156 ms its 3.2 Hz cutoff allows). Runs are identified together by [`identify_runs`]: each is gridded,
//!    filtered and decimated on its own, with one cutoff, and their stacked regressors solved as one system.
//! 2. **Cutoff** ([`cutoff`], [`CutoffRule`]): unless given, the low-pass cutoff follows the motion. Per joint,
//!    the Hann-windowed periodogram of the detrended measured velocity (or of the central differences of the
//!    positions) gives the joint's bandwidth: the frequency below which 99.9 % of the power lies, counting only
//!    bins below `fs/4` around which the power (8 bins averaged) stands more than 100 times above the noise floor,
//!    each less the floor. The noise is taken as white in the measured velocity, or in the positions and so
//!    `∝ sin²(2πf/fs)` in their differences, its level from the bins between `fs/4` and `fs/2`, where the motion
//!    has none. The cutoff is 7 times the largest bandwidth over the joints (Gautier's rule of thumb: 5 to 10
//!    times, so that the filter does not distort the dynamics), clamped to `[20 fs/n, fs/4]` (`n` the samples of
//!    the shortest record preprocessed: the default edges then leave at least half of it; `fs/4` is half the
//!    Nyquist frequency). It is chosen once, from the estimation data, and applied to the validation data too. A
//!    cutoff far above the motion lets acceleration noise into the regressor and biases the inertias towards zero;
//!    far below, it distorts the motion. The EMPS axis moves up to 7.2 Hz (cutoff 50 Hz at 1 kHz), the Panda's
//!    exciting trajectory up to 0.46 Hz (cutoff 3.2 Hz, or 4.6 Hz for the shorter held-out part).
//! 3. **Preprocessing** ([`Preprocess`]): a zero-phase Butterworth low-pass (order 4, forward and backward) on the
//!    positions and measured velocities; velocities and accelerations by central differences of the filtered
//!    signals; the regressor is evaluated at every sample, and its columns and the torques pass through the same
//!    zero-phase filter (parallel filtering: the regressor is nonlinear in the motion, and `sign q̇` jumps where the
//!    filtered torque cannot); the edges are dropped (`⌈5 fs/fc⌉` samples each side) and the rest decimated by
//!    `⌊0.5 fs/fc⌋`, so that the filtered noise is nearly white from kept sample to kept sample.
//! 4. **Stacked regressor** ([`Observation`]): the model's base regressor `Y_b(q, q̇, q̇, q̈)` (the Slotine–Li
//!    regressor with `q̇_r = q̇`, `q̈_r = q̈`: the inverse-dynamics regressor, `Y_b β = τ`) plus a viscous (`q̇_j`),
//!    Coulomb (`sign q̇_j`) and offset (`1`) column per joint for each of `FVj`, `FCj`, `FOj` that is not already
//!    a base parameter of the model ([`Layout`]), rows stacked sample by sample.
//! 5. **Least squares** ([`estimate()`]): Householder QR of the column-scaled system, joint by joint (never the
//!    normal equations); ordinary least squares, then weighted least squares (Gautier) with the rows of joint `j`
//!    divided by `σ̂_j`, the standard deviation of joint `j`'s residual (`σ̂_j² = ‖ρ_j‖² / (r_j (1 − P/r))`, `r_j`
//!    its rows, `P` parameters, `r` all rows), from the OLS residuals first, then re-estimated from the weighted
//!    fit's until they settle. Standard deviations are the diagonal of `σ̂² (W_wᵀ W_w)⁻¹`,
//!    `σ̂² = ‖ρ_w‖² / (r − P)`; relative standard deviations `100 σ/|θ|`. The condition number reported is that of
//!    the stacked regressor with every column scaled to unit norm (rows unweighted). A singular value below
//!    `10⁻⁹` × the largest is a rank deficiency: an error naming the parameters of each null direction.
//! 6. **Essential parameters** (Pham and Gautier, [`EssentialOptions`]): the parameter with the largest relative
//!    standard deviation is dropped and the rest estimated again, while that deviation is at least 10 % and the
//!    weighted relative error grows by at most 1 percentage point over the full model's.
//! 7. **Validation** ([`validate`]): the torques predicted through the model's inverse dynamics (plus the added
//!    friction) on other data — a validation record, or by default the last 20 % of the run, held out of the
//!    estimation — preprocessed with the estimation's cutoff and taken at every sample between the edges (a
//!    decimated figure would depend on which samples the decimation keeps: ±0.7 points on the EMPS validation
//!    run), with the RMS error per joint and `100 ‖τ − τ̂‖/‖τ‖`.
//! 8. **Physical consistency** ([`consistency`], on by default: [`IdentifyOptions::consistency`]): whether a
//!    completion of the estimate to standard parameters has every link's pseudo-inertia positive definite, and
//!    otherwise the nearest consistent estimate, with its torque error on the same validation samples
//!    ([`ConsistencyReport`]).
//!
//! Real runs: `symdyn identify emps --data data_emps.csv --time-column t_s --q-columns q_meas_m --torque-column
//! 1=u_V --gain 1=35.15065188` for the EMPS axis, and `symdyn identify panda --data panda.csv` for the Panda log of
//! Gaz et al. converted by the example `identify_panda_csv`.
//!
//! [`payload`] identifies a load on the last link of a known robot; [`excitation`] designs Fourier-series
//! excitation trajectories (the series is `symdyn_control::motion::FourierTrajectory`, shared with the simulator).
//!
//! ```
//! use generated::Emps;
//! use symdyn_ident::idim::{Columns, IdentifyOptions, Record, identify};
//!
//! // A simulated EMPS run: force = M q̈ + Fv q̇ + Fc sign(q̇) + Fo, identified back (tests/idim.rs does more).
//! let (m, fv, fc, fo) = (95.0, 200.0, 20.0, -3.0);
//! let mut csv = String::from("t,q1,tau1\n");
//! for k in 0..4000 {
//!     let t = k as f64 * 1e-3;
//!     let w = 2.0 * std::f64::consts::PI;
//!     let (q, qd, qdd) = (0.1 * (w * t).sin() + 0.02 * (3.0 * w * t).cos(), 0.1 * w * (w * t).cos()
//!         - 0.06 * w * (3.0 * w * t).sin(), -0.1 * w * w * (w * t).sin() - 0.18 * w * w * (3.0 * w * t).cos());
//!     let force = m * qdd + fv * qd + fc * qd.signum() + fo;
//!     csv.push_str(&format!("{t},{q},{force}\n"));
//! }
//! let record = Record::parse_csv(&csv, "emps.csv", &Columns::standard(1)).unwrap();
//! let id = identify(&Emps, &record, None, &IdentifyOptions::default()).unwrap();
//! let mass = id.estimate.values[id.estimate.index("M1").unwrap()];
//! assert!((mass - m).abs() < 0.01 * m, "M1 = {mass}");
//! ```
//!
//! [`Columns`]: crate::idim::Columns
//! [`CutoffRule`]: crate::idim::CutoffRule
//! [`cutoff`]: crate::idim::cutoff
//! [`EssentialOptions`]: crate::idim::EssentialOptions
//! [`Layout`]: crate::idim::Layout
//! [`Observation`]: crate::idim::Observation
//! [`Preprocess`]: crate::idim::Preprocess
//! [`Record::read_csv`]: crate::idim::Record::read_csv
//! [`Record::uniform`]: crate::idim::Record::uniform
//! [`consistency`]: crate::idim::consistency
//! [`ConsistencyReport`]: crate::idim::ConsistencyReport
//! [`IdentifyOptions::consistency`]: crate::idim::IdentifyOptions::consistency
//! [`estimate()`]: crate::idim::estimate()
//! [`excitation`]: crate::idim::excitation
//! [`payload`]: crate::idim::payload
//! [`validate`]: crate::idim::validate()

pub mod consistency;
pub mod cutoff;
pub mod estimate;
pub mod excitation;
pub mod filter;
pub(crate) mod lsq;
pub mod payload;
pub mod pipeline;
pub mod preprocess;
pub mod record;
pub mod regressor;
pub mod spectrum;
pub mod validation;

pub use consistency::{Consistency, ConsistencyOptions, check_consistency};
pub use cutoff::{CutoffChoice, CutoffReason, CutoffRule, NoiseShape, VelocitySignal, choose_cutoff, signal_bandwidth};
pub use estimate::{EssentialOptions, Estimate, EstimateOptions, Weighting, estimate};
pub use excitation::{Excitation, ExcitationOptions, FourierTrajectory, design_excitation};
pub use payload::{Payload, PayloadIdentification, PayloadOptions, identify_payload};
pub use pipeline::{
    ConsistencyReport, Identification, IdentifyOptions, identify, identify_runs, prepare, prepare_both, prepare_runs,
    simulate,
};
pub use preprocess::{Prepared, Preprocess, Preprocessing, Samples};
pub use record::{Columns, LongestStep, Record, Uniform, Velocities};
pub use regressor::{FrictionKind, FrictionTerms, Layout, Observation};
pub use validation::{Validation, validate};

use crate::data::DataError;

/// `1 sample (data row) is` / `N samples (data rows) are`.
fn samples_text(samples: usize) -> String {
    if samples == 1 { "1 sample (data row) is".into() } else { format!("{samples} samples (data rows) are") }
}

/// `x` to 4 significant digits, as short as it reads (`2.112`, `0.00099`).
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let scale = 10f64.powi(3 - x.abs().log10().floor() as i32);
    format!("{}", (x * scale).round() / scale)
}

/// A time stamp to the microsecond, as short as it reads (`5.999`, not `5.9990000000000006`).
fn microseconds(t: f64) -> String {
    format!("{}", (t * 1e6).round() / 1e6)
}

/// What went wrong in an identification, naming the data source, the row, the column, the joint or the parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdimError {
    /// The CSV file cannot be read, a cell is not a finite number (line and column named), or a column is missing.
    #[error(transparent)]
    Data(#[from] DataError),
    /// The number of columns (or signals, or gains) given differs from the robot's number of joints.
    #[error("{input}: {got} {what} given, but the robot has {joints} joints")]
    ColumnCount {
        /// The data source.
        input: String,
        /// What was counted.
        what: &'static str,
        /// How many there are.
        got: usize,
        /// The robot's joints.
        joints: usize,
    },
    /// Only some of the velocity columns are in the file.
    #[error(
        "{input}: the velocity columns are incomplete: found {} but not {} (give all or none, or ignore velocities)",
        present.join(", "), missing.join(", ")
    )]
    PartialVelocities {
        /// The data source.
        input: String,
        /// The velocity columns found.
        present: Vec<String>,
        /// The velocity columns missing.
        missing: Vec<String>,
    },
    /// A signal has a different number of samples than the time stamps.
    #[error("{input}: signal `{signal}` has {got} samples, the time has {want}")]
    Length {
        /// The data source.
        input: String,
        /// The signal.
        signal: String,
        /// Its samples.
        got: usize,
        /// The time stamps.
        want: usize,
    },
    /// A value is NaN or infinite.
    #[error("{input}: row {row}, signal `{signal}`: {value} is not a finite number")]
    NotFinite {
        /// The data source.
        input: String,
        /// 1-based data row (the header not counted).
        row: usize,
        /// The signal (`t`, `qj`, `qdj`, `tauj`).
        signal: String,
        /// The value.
        value: f64,
    },
    /// The time stamps do not increase strictly.
    #[error("{input}: row {row}: the time {time} s does not increase (the row before has {previous} s)")]
    NonMonotonicTime {
        /// The data source.
        input: String,
        /// 1-based data row (the header not counted).
        row: usize,
        /// Its time.
        time: f64,
        /// The previous row's time.
        previous: f64,
    },
    /// A value is too large in magnitude for the least squares (beyond [`record::MAX_MAGNITUDE`]).
    #[error(
        "{input}: row {row}, signal `{signal}`: {value:e} is too large (beyond ±1e100 the sums of squares overflow); \
         rescale the column (e.g. to SI units)"
    )]
    Magnitude {
        /// The data source.
        input: String,
        /// 1-based data row (the header not counted).
        row: usize,
        /// The signal (`t`, `qj`, `qdj`, `tauj`).
        signal: String,
        /// The value.
        value: f64,
    },
    /// The file has the signals of more joints than the robot.
    #[error(
        "{input}: the columns {} belong to joints the robot does not have: it has {joints} joint{} (data of another \
         robot?)",
        columns.join(", "), if *joints == 1 { "" } else { "s" }
    )]
    ExtraJoints {
        /// The data source.
        input: String,
        /// The extra columns.
        columns: Vec<String>,
        /// The robot's joints.
        joints: usize,
    },
    /// A position jumps between two samples, far beyond what the steps around it predict.
    #[error(
        "{input}: `{signal}` jumps by {} from t = {} s to {} s, where the steps on either side predict {} ({count} \
         such jump{} in the file): a restart, an encoder fault or runs joined in one file; split the log there and \
         identify the parts as runs (`identify_runs`, --data given once per run)",
        significant(*step), microseconds(*from), microseconds(*to), significant(*predicted),
        if *count == 1 { "" } else { "s" }
    )]
    Jump {
        /// The data source.
        input: String,
        /// The position signal (`qj`).
        signal: String,
        /// The time stamp before the jump (s).
        from: f64,
        /// The time stamp after it (s).
        to: f64,
        /// The step (rad or m).
        step: f64,
        /// The step the neighbouring steps predict.
        predicted: f64,
        /// How many steps of this signal are jumps.
        count: usize,
    },
    /// The time stamps have a gap too long to interpolate across.
    #[error(
        "{input}: the time stamps jump by {} s, from {} s to {} s (the sampling step is {} s); a gap longer \
         than {limit:.3} s (half a period at the {cutoff:.3} Hz cutoff) cannot be filled by interpolation without \
         inventing motion and torques: split the file at the gap into runs, identified together (`identify_runs`, \
         --data given once per run), or lower the cutoff (--cutoff)",
        significant(*seconds), microseconds(*from), microseconds(from + seconds), significant(*step)
    )]
    Gap {
        /// The data source.
        input: String,
        /// The time stamp before the gap (s).
        from: f64,
        /// The gap (s).
        seconds: f64,
        /// The sampling step of the grid (s).
        step: f64,
        /// The longest step accepted (s).
        limit: f64,
        /// The low-pass cutoff (Hz).
        cutoff: f64,
    },
    /// Not enough samples.
    #[error("{input}: {} too few for {reason}: at least {needed} are needed", samples_text(*samples))]
    TooShort {
        /// The data source.
        input: String,
        /// Samples (or rows) available.
        samples: usize,
        /// Samples (or rows) needed.
        needed: usize,
        /// What needs them.
        reason: &'static str,
    },
    /// An option has an invalid value.
    #[error("{option}: {message}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The motion does not excite every parameter: the stacked regressor is rank-deficient.
    #[error(
        "the regressor has rank {rank} of {columns}: the data do not determine these parameters: {} (undetermined \
         combinations: {}); excite the motion more, or remove the parameters from the model",
        parameters.join(", "), directions.join("; ")
    )]
    RankDeficient {
        /// The rank.
        rank: usize,
        /// Columns (parameters).
        columns: usize,
        /// The parameters in the undetermined directions.
        parameters: Vec<String>,
        /// Each undetermined direction of the column-scaled parameters, as a combination.
        directions: Vec<String>,
    },
    /// The model's standard parameters are not laid out per link as documented.
    #[error(
        "{robot}: standard parameter {index} is `{name}`, expected `{expected}` (links of XX XY XZ YY YZ ZZ MX MY MZ \
         M, then drive terms)"
    )]
    StandardLayout {
        /// The robot.
        robot: String,
        /// Index of the parameter.
        index: usize,
        /// Its name.
        name: String,
        /// The name expected there.
        expected: String,
    },
    /// The excitation design cannot satisfy the limits of a joint.
    #[error("joint {joint}: {message}")]
    Excitation {
        /// 1-based joint.
        joint: usize,
        /// What is wrong.
        message: String,
    },
    /// No parameter of the payload can be identified from the data.
    #[error("{message}")]
    Payload {
        /// What is wrong.
        message: String,
    },
}
