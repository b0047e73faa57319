//! The sampled-data loop: the plant (rigid body with the true parameters, plus drives) integrated between sampling
//! instants, a controller run at the instants under zero-order hold, and the divergence watch.
//!
//! # One sampling instant `t_k = k·T_s`
//!
//! 1. Measure: the sensor output (the true position, or its first-order lag if the drive has a sensor time
//!    constant) rounded to encoder counts; the velocity by [`VelocityMeasurement`] (default: exact).
//! 2. The reference `trajectory.reference(t_k)`.
//! 3. `controller.step(t_k, T_s, &measurement, &reference)` → torque command `τ`.
//! 4. Drives: `i* = τ/(ν c₂)`, D/A converted (quantized, saturated), clamped to the current limit, held constant;
//!    ideal actuators: `τ` itself is held.
//! 5. The plant is integrated to `t_{k+1}` with that input (zero-order hold), checking every internal step for
//!    divergence.
//!
//! The true parameters `β_true` and the drives belong to the [`Simulation`]; the controller sees only
//! measurements and references, so whatever model it holds stays apart from the plant's.
//!
//! # The plant
//!
//! State per joint: `q`, `q̇`, motor current `i`, current-loop integrator `x`, sensor output `s`:
//!
//! ```text
//! q̈ = forward_dynamics(q, q̇, ν c₂ i − F_C(q̇), β_plant)
//! L di/dt = sat_U(K_P (i* − i) + x + K_E q̇) − R i − c₁ ν q̇      (K_E: optional back-emf feed-forward)
//! ẋ = K_I (i* − i)   (held at a rail ±U while pushing outward)
//! ṡ = (q − s)/T_sensor   (s ≡ q without a sensor lag)
//! ```
//!
//! With ideal actuators only `q`, `q̇` move (the other rows stay zero) and the joint torque is the held command. `F_C` is the Coulomb friction
//! as set by [`CoulombFriction`].

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn_control::noise::standard_normal;
use symdyn_control::{Controller, Measurement, Reference, Trajectory};
use symdyn_model::RobotModel;

use crate::drive::{Drive, DriveError, Drives};
use crate::integrate::{
    IntegrationStats, Rows, StepControl, StepSizeUnderflow, Tolerance, dormand_prince_interval, rk4_interval,
};
use crate::log::{Log, Sample, Saturation};

/// Everything that can stop a simulation, naming the joint (0-based index, shown as `q1`, `q2`, …), the signal and
/// the time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state or the controller's command left physical bounds or became non-finite.
    #[error("the simulation diverged at t = {t:?} s: the {signal} of q{} is {value:?}{}", .joint + 1, beyond(.bound))]
    Diverged {
        /// Time (s) of the first internal step (or sampling instant) out of bounds.
        t: f64,
        /// 0-based joint index.
        joint: usize,
        /// The signal: `position`, `velocity`, `current`, `current-loop integrator`, `sensor output` or
        /// `torque command`.
        signal: &'static str,
        /// Its value.
        value: f64,
        /// The divergence bounds `[lo, hi]` it left; `None` when the value is not finite.
        bound: Option<[f64; 2]>,
    },
    /// The sampling period is not a positive finite number.
    #[error("the sampling period must be a positive number of seconds, got {value}")]
    BadSamplePeriod {
        /// The period given (s).
        value: f64,
    },
    /// The duration is negative or not finite.
    #[error("the duration must be a finite number of seconds ≥ 0, got {value}")]
    BadDuration {
        /// The duration given (s).
        value: f64,
    },
    /// The RK4 step is not a positive number or does not divide the sampling period.
    #[error("the internal step {step} s must be positive and divide the sampling period {sample_period} s")]
    StepNotDivisor {
        /// The sampling period (s).
        sample_period: f64,
        /// The internal step (s).
        step: f64,
    },
    /// A setting is outside its range.
    #[error("{setting} must be a positive finite number, got {value}")]
    BadSetting {
        /// Which setting, e.g. `adaptive tolerance`.
        setting: &'static str,
        /// The value given.
        value: f64,
    },
    /// The adaptive integrator's step became too small.
    #[error(transparent)]
    StepSize(#[from] StepSizeUnderflow),
    /// A drive's data are invalid.
    #[error(transparent)]
    Drive(#[from] DriveError),
    /// The run is larger than its [`RunBudget`]: its log would not fit the memory allowed, or it has more
    /// integration steps than allowed (it would not end in a reasonable time).
    #[error(transparent)]
    TooLarge(#[from] RunTooLarge),
    /// A true base parameter is not finite.
    #[error("true base parameter {index} (`{name}`) is not finite: {value}")]
    BadParameter {
        /// 0-based index in β.
        index: usize,
        /// Its name.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// An initial position or velocity is not finite.
    #[error("the initial {signal} of q{} is not finite: {value}", .joint + 1)]
    BadInitialState {
        /// 0-based joint index.
        joint: usize,
        /// `position` or `velocity`.
        signal: &'static str,
        /// The value.
        value: f64,
    },
    /// The trajectory gave a non-finite reference.
    #[error("the reference {signal} of q{} at t = {t} s is not finite: {value}", .joint + 1)]
    BadReference {
        /// Time (s).
        t: f64,
        /// 0-based joint index.
        joint: usize,
        /// `position`, `velocity` or `acceleration`.
        signal: &'static str,
        /// The value.
        value: f64,
    },
    /// The controller reported a non-finite estimate.
    #[error("controller estimate {} at t = {t} s is not finite: {value}", .index + 1)]
    BadEstimate {
        /// Time (s).
        t: f64,
        /// 0-based index in the estimates.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The controller's number of estimates changed during the run.
    #[error("at t = {t} s the controller returned {got} estimates, {want} before")]
    EstimatesChanged {
        /// Time (s).
        t: f64,
        /// Estimates now.
        got: usize,
        /// Estimates at the first sample.
        want: usize,
    },
    /// A log file cannot be written.
    #[error("{file}: {message}")]
    Io {
        /// File name.
        file: String,
        /// The system's message.
        message: String,
    },
}

/// The bounds of a divergence message: `, outside [lo, hi]`, or nothing for a value that is not finite.
fn beyond(bound: &Option<[f64; 2]>) -> String {
    match bound {
        Some([lo, hi]) => format!(", outside the divergence bounds [{lo:?}, {hi:?}]"),
        None => String::new(),
    }
}

/// What a run needs before it starts: its samples, the integrator's steps and the memory of its log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSize {
    /// Sampling instants, `⌈duration / T_s⌉ + 1` (each one a controller step and a logged sample).
    pub samples: u64,
    /// Internal integration steps (fixed-step RK4: sampling intervals × steps per interval; the adaptive
    /// integrator: at least one per interval).
    pub integration_steps: u64,
    /// Bytes of the log: samples × (one [`Sample`] + the controller's estimates).
    pub log_bytes: u64,
}

impl RunSize {
    /// The size of a run of `duration` seconds sampled every `sample_period` seconds with `steps_per_interval`
    /// integration steps per sampling interval, logging `estimates` controller estimates per sample; counts that
    /// do not fit in 64 bits saturate at `u64::MAX`.
    pub fn of<const N: usize>(sample_period: f64, duration: f64, steps_per_interval: u64, estimates: usize) -> RunSize {
        let intervals = (duration / sample_period - 1e-9).ceil().max(0.0);
        // `as` saturates: an absurd ratio (1e300) becomes u64::MAX, never a wrapped or undefined count.
        let intervals = if intervals.is_finite() { intervals as u64 } else { u64::MAX };
        let samples = intervals.saturating_add(1);
        let per_sample = (std::mem::size_of::<Sample<N>>() + estimates * std::mem::size_of::<f64>()) as u64;
        RunSize {
            samples,
            integration_steps: intervals.saturating_mul(steps_per_interval.max(1)),
            log_bytes: samples.saturating_mul(per_sample),
        }
    }
}

impl std::fmt::Display for RunSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} samples ({} of log) and {} integration steps",
            self.samples,
            bytes(self.log_bytes),
            self.integration_steps
        )
    }
}

/// A run refused before it starts because it exceeds its [`RunBudget`] (the one error of [`Simulation::run`] and of
/// the convergence procedures for it).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "a run of {duration:?} s sampled every {sample_period:?} s needs {size}{}; the limit is {}",
    estimated_seconds.map_or_else(String::new, |s| format!(", about {} of computing", wall_time(s))),
    budget.describe_exceeded(size)
)]
pub struct RunTooLarge {
    /// The sampling period (s).
    pub sample_period: f64,
    /// The duration (s).
    pub duration: f64,
    /// What the run would need.
    pub size: RunSize,
    /// What it may need.
    pub budget: RunBudget,
    /// The estimated wall time (s), from the measured cost of the model's functions on this machine, where the
    /// caller measured it.
    pub estimated_seconds: Option<f64>,
}

/// A wall time for people: `40 ms`, `12 s`, `3.5 min`, `2.1 h`, `4.0 days`, `3.2e4 years`.
pub fn wall_time(seconds: f64) -> String {
    match seconds {
        s if !s.is_finite() => "an unknown time".to_string(),
        s if s < 1.0 => format!("{:.0} ms", s * 1e3),
        s if s < 120.0 => format!("{s:.0} s"),
        s if s < 7200.0 => format!("{:.1} min", s / 60.0),
        s if s < 172_800.0 => format!("{:.1} h", s / 3600.0),
        s if s < 3.2e7 => format!("{:.1} days", s / 86_400.0),
        s => format!("{:.1e} years", s / 3.156e7),
    }
}

/// A byte count for people: `512 B`, `3.2 MB`, `1.5 GB`, `2.0e3 TB`.
pub fn bytes(n: u64) -> String {
    let n = n as f64;
    match n {
        n if n < 1e3 => format!("{n} B"),
        n if n < 1e6 => format!("{:.1} kB", n / 1e3),
        n if n < 1e9 => format!("{:.1} MB", n / 1e6),
        n if n < 1e12 => format!("{:.1} GB", n / 1e9),
        n if n < 1e15 => format!("{:.1} TB", n / 1e12),
        n => format!("{:.1e} TB", n / 1e12),
    }
}

/// The largest run a [`Simulation`] starts: the memory of its log and its integration steps. The log keeps every
/// signal at every sampling instant (its CSV, the report's tracking errors and saturation counts are read from it),
/// so a run too large for it is refused before it starts rather than decimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunBudget {
    /// The log's memory (bytes); default [`RunBudget::DEFAULT_LOG_BYTES`].
    pub max_log_bytes: u64,
    /// Integration steps; default [`RunBudget::DEFAULT_INTEGRATION_STEPS`].
    pub max_integration_steps: u64,
}

impl RunBudget {
    /// The default memory of a log: 2 GB (two million samples of the 6-DOF PUMA with its 58 estimates, 2000 s at
    /// 1 ms).
    pub const DEFAULT_LOG_BYTES: u64 = 2_000_000_000;
    /// The default number of integration steps: 5·10⁸ (about 10 to 30 minutes of a release build; 50 000 s of the
    /// default drives at 100 µs per step).
    pub const DEFAULT_INTEGRATION_STEPS: u64 = 500_000_000;

    /// Checks `size` against the budget.
    pub fn admits(&self, size: &RunSize) -> bool {
        size.log_bytes <= self.max_log_bytes && size.integration_steps <= self.max_integration_steps
    }

    /// The limits `size` exceeds, for messages.
    pub fn describe_exceeded(&self, size: &RunSize) -> String {
        let mut parts = Vec::new();
        if size.log_bytes > self.max_log_bytes {
            parts.push(format!("{} of log", bytes(self.max_log_bytes)));
        }
        if size.integration_steps > self.max_integration_steps || parts.is_empty() {
            parts.push(format!("{} integration steps", self.max_integration_steps));
        }
        parts.join(" and ")
    }
}

impl Default for RunBudget {
    fn default() -> Self {
        RunBudget { max_log_bytes: Self::DEFAULT_LOG_BYTES, max_integration_steps: Self::DEFAULT_INTEGRATION_STEPS }
    }
}

/// How the joints are driven.
#[derive(Debug, Clone, PartialEq)]
pub enum Actuation<const N: usize> {
    /// The commanded torque acts on the joints directly (no motor, no converter, exact sensors).
    Ideal,
    /// DC-motor drives with current loops, D/A converters and encoders.
    Drives(Drives<N>),
}

/// The integrator between sampling instants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical Runge–Kutta with a fixed step (s) that divides the sampling period.
    Rk4 {
        /// The internal step (s).
        step: f64,
    },
    /// Dormand–Prince 5(4), error-controlled, landing on every sampling instant.
    Adaptive {
        /// Relative tolerance; absolute tolerance per signal: this times 1 rad (m), 1 rad/s (m/s), the current
        /// limit, the voltage limit.
        tolerance: f64,
    },
}

/// The default RK4 step bound with drives (s), 50 steps per 5 ms period. The sized current loops' 1 kHz bandwidth
/// (`ω_c ≈ 6300/s`) and the smoothed Coulomb friction put the fastest eigenvalues near `−7000/s`; `h·|λ| ≈ 0.7` is
/// well inside RK4's stability interval (2.78), and on the SCARA and PUMA test cycles the positions agree with the
/// adaptive integrator at tolerance 10⁻¹⁰ to 10⁻¹² rad (SCARA) and 3·10⁻⁸ rad (PUMA, Coulomb band).
/// Faster current loops or stiffer friction bands need a smaller step ([`Integrator::Rk4`]).
pub const DEFAULT_DRIVE_STEP: f64 = 100e-6;
/// The default RK4 step bound with ideal actuators (s).
pub const DEFAULT_IDEAL_STEP: f64 = 0.25e-3;

/// How the controller's velocity is measured.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum VelocityMeasurement {
    /// The sensor's exact velocity (the default): `q̇`, or `ṡ` of the lagged sensor output.
    #[default]
    Exact,
    /// A tachometer: the exact velocity rounded to `resolution` (rad/s or m/s).
    Tachometer {
        /// Quantization step.
        resolution: f64,
    },
    /// The difference of successive measured (encoder) positions over `T_s`, through a first-order discrete
    /// low-pass `v_k = a v_{k−1} + (1 − a)(q_k − q_{k−1})/T_s`, `a = exp(−2π f_c T_s)`; starts from the exact
    /// velocity at t = 0.
    FilteredDifference {
        /// Cut-off frequency `f_c` (Hz); `f64::INFINITY` for the plain difference.
        cutoff: f64,
    },
}

/// How the plant applies Coulomb friction `F_C sign(q̇)` (the `FCj` base parameters).
///
/// `sign(q̇)` makes the right-hand side discontinuous at `q̇ = 0`. RK4 then chatters around standstill (the sign
/// flips from step to step; the velocity stays within about `h·F_C/H_jj` of zero) but stays fast. The
/// error-controlled step collapses there instead: a joint that stops or reverses under [`CoulombFriction::Exact`]
/// puts the integrator into a sliding mode at `q̇ = 0` that it resolves with steps of nanoseconds (a 3.8 s PUMA run
/// takes minutes instead of milliseconds). The default therefore replaces `sign` by `F_C tanh(q̇/v_s)` with a
/// small `v_s`: continuous, no chatter, and the same friction as soon as `|q̇| ≫ v_s`. The price is a stiff band
/// around standstill (slope `F_C/v_s`, an eigenvalue near `−F_C/(v_s H_jj)` that a fixed step must resolve:
/// `h·F_C/(v_s H_jj) < 2.7`) where a joint under a torque below `F_C` creeps at about `v_s·τ/F_C` instead of
/// sticking. The offset terms `FOj` are constant and untouched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoulombFriction {
    /// The model's own `sign(q̇)`.
    Exact,
    /// `F_C tanh(q̇/velocity)`.
    Smooth {
        /// `v_s` (rad/s or m/s).
        velocity: f64,
    },
}

impl Default for CoulombFriction {
    fn default() -> Self {
        CoulombFriction::Smooth { velocity: 1e-3 }
    }
}

/// Bounds beyond which the state counts as diverged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivergenceLimits {
    /// `|q̇_j|` may reach this multiple of the joint's velocity limit (10^6 rad/s where the model has none).
    pub velocity_factor: f64,
    /// `|i_j|` may reach this multiple of the current limit.
    pub current_factor: f64,
    /// Positions may leave `[lo, hi]` by this multiple of `hi − lo` (no bound where the limits are not finite).
    pub position_margin: f64,
}

impl Default for DivergenceLimits {
    fn default() -> Self {
        Self { velocity_factor: 10.0, current_factor: 10.0, position_margin: 1.0 }
    }
}

/// A configured plant with its true parameters and sampling period; [`Simulation::run`] closes the loop with a
/// controller and a trajectory.
#[derive(Debug, Clone)]
pub struct Simulation<M, const N: usize, const B: usize> {
    model: M,
    beta_true: [f64; B],
    actuation: Actuation<N>,
    sample_period: f64,
    integrator: Option<Integrator>,
    velocity: VelocityMeasurement,
    position_noise: Option<MeasurementNoise<N>>,
    current_measurement: Option<MeasurementNoise<N>>,
    coulomb: CoulombFriction,
    divergence: DivergenceLimits,
    initial: Option<([f64; N], [f64; N])>,
    budget: RunBudget,
}

const ROWS: usize = 5;
type State<const N: usize> = Rows<ROWS, N>;

/// The input held over one interval.
struct Held<const N: usize> {
    torque: [f64; N],
    set_point: [f64; N],
}

/// The right-hand side, with everything precomputed that does not change during a run.
struct Plant<'a, M, const N: usize, const B: usize> {
    model: &'a M,
    beta: [f64; B],
    coulomb: [f64; N],
    smooth_velocity: Option<f64>,
    drives: Option<&'a [Drive; N]>,
    electrical: [Electrical; N],
    inverse_lag: [Option<f64>; N],
}

/// Per-joint drive constants of the right-hand side.
#[derive(Clone, Copy, Default)]
struct Electrical {
    inverse_inductance: f64,
    emf_per_velocity: f64,
    torque_per_ampere: f64,
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Plant<'_, M, N, B> {
    #[inline]
    fn derivative(&self, y: &State<N>, held: &Held<N>) -> State<N> {
        let (q, qd) = (&y[0], &y[1]);
        let mut tau = held.torque;
        let mut di = [0.0; N];
        let mut dx = [0.0; N];
        if let Some(drives) = self.drives {
            for (j, d) in drives.iter().enumerate() {
                let (i, x) = (y[2][j], y[3][j]);
                let e = held.set_point[j] - i;
                let (u, _) = d.current_loop.voltage(e, x, qd[j]);
                dx[j] = d.current_loop.integrator_rate(e, x);
                let e = &self.electrical[j];
                di[j] = (u - d.motor.resistance * i - e.emf_per_velocity * qd[j]) * e.inverse_inductance;
                tau[j] = e.torque_per_ampere * i;
            }
        }
        if let Some(v) = self.smooth_velocity {
            for j in 0..N {
                if self.coulomb[j] != 0.0 {
                    tau[j] -= self.coulomb[j] * (qd[j] / v).tanh();
                }
            }
        }
        let qdd = self.model.forward_dynamics(q, qd, &tau, &self.beta);
        let mut ds = *qd;
        for j in 0..N {
            if let Some(inv) = self.inverse_lag[j] {
                ds[j] = (q[j] - y[4][j]) * inv;
            }
        }
        [*qd, qdd, di, dx, ds]
    }
}

impl<M: RobotModel<N, B>, const N: usize, const B: usize> Simulation<M, N, B> {
    /// A simulation of `model` with the true base parameters `beta_true`, driven by `actuation`, with the controller
    /// sampled every `sample_period` seconds. Defaults: RK4 with the largest step ≤ [`DEFAULT_DRIVE_STEP`]
    /// (drives; at most a fifth of any sensor time constant) or [`DEFAULT_IDEAL_STEP`] (ideal) dividing the period,
    /// exact velocity, smoothed Coulomb friction,
    /// [`DivergenceLimits::default`], initial state the reference at t = 0 with zero currents.
    pub fn new(model: M, beta_true: [f64; B], actuation: Actuation<N>, sample_period: f64) -> Result<Self, SimError> {
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(SimError::BadSamplePeriod { value: sample_period });
        }
        let names = model.base_parameter_names();
        if let Some(index) = beta_true.iter().position(|b| !b.is_finite()) {
            return Err(SimError::BadParameter { index, name: names[index], value: beta_true[index] });
        }
        if let Actuation::Drives(d) = &actuation {
            d.validate()?;
        }
        Ok(Self {
            model,
            beta_true,
            actuation,
            sample_period,
            integrator: None,
            velocity: VelocityMeasurement::default(),
            position_noise: None,
            current_measurement: None,
            coulomb: CoulombFriction::default(),
            divergence: DivergenceLimits::default(),
            initial: None,
            budget: RunBudget::default(),
        })
    }

    /// Sets the integrator.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = Some(integrator);
        self
    }

    /// Sets the velocity measurement.
    pub fn with_velocity_measurement(mut self, velocity: VelocityMeasurement) -> Self {
        self.velocity = velocity;
        self
    }

    /// Adds white Gaussian noise to each measured position before the encoder rounds it (`None`: none).
    pub fn with_position_noise(mut self, noise: Option<MeasurementNoise<N>>) -> Self {
        self.position_noise = noise;
        self
    }

    /// Reports the drives' motor currents to the controller ([`Measurement::current`]) with white Gaussian noise
    /// (`None`: no current measurement; with ideal actuators there is none either way).
    pub fn with_current_measurement(mut self, noise: Option<MeasurementNoise<N>>) -> Self {
        self.current_measurement = noise;
        self
    }

    /// Sets the Coulomb friction model.
    pub fn with_coulomb_friction(mut self, coulomb: CoulombFriction) -> Self {
        self.coulomb = coulomb;
        self
    }

    /// Sets the divergence bounds.
    pub fn with_divergence_limits(mut self, limits: DivergenceLimits) -> Self {
        self.divergence = limits;
        self
    }

    /// Sets the largest run [`Simulation::run`] starts (default [`RunBudget::default`]).
    pub fn with_budget(mut self, budget: RunBudget) -> Self {
        self.budget = budget;
        self
    }

    /// The size of a run of `duration` seconds with this simulation's integrator, logging `estimates` controller
    /// estimates per sample.
    pub fn run_size(&self, duration: f64, estimates: usize) -> RunSize {
        let steps = match self.integrator() {
            Integrator::Rk4 { step } => {
                let n = (self.sample_period / step).round();
                if n.is_finite() && n >= 1.0 { n as u64 } else { 1 }
            }
            Integrator::Adaptive { .. } => 1,
        };
        RunSize::of::<N>(self.sample_period, duration, steps, estimates)
    }

    /// Starts from positions `q` and velocities `qd` (currents and integrators zero) instead of the reference at 0.
    pub fn with_initial_state(mut self, q: [f64; N], qd: [f64; N]) -> Self {
        self.initial = Some((q, qd));
        self
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The plant's true base parameters.
    pub fn true_parameters(&self) -> &[f64; B] {
        &self.beta_true
    }

    /// The actuation.
    pub fn actuation(&self) -> &Actuation<N> {
        &self.actuation
    }

    /// The sampling period `T_s` (s).
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }

    /// The integrator a run uses (the default one unless set).
    pub fn integrator(&self) -> Integrator {
        self.integrator.unwrap_or_else(|| {
            let mut bound = match &self.actuation {
                Actuation::Ideal => DEFAULT_IDEAL_STEP,
                Actuation::Drives(_) => DEFAULT_DRIVE_STEP,
            };
            if let Actuation::Drives(d) = &self.actuation {
                for t in d.joints.iter().filter_map(|d| d.sensor_time_constant) {
                    bound = bound.min(0.2 * t);
                }
            }
            let substeps = (self.sample_period / bound).ceil().max(1.0);
            Integrator::Rk4 { step: self.sample_period / substeps }
        })
    }

    fn drives(&self) -> Option<&[Drive; N]> {
        match &self.actuation {
            Actuation::Ideal => None,
            Actuation::Drives(d) => Some(&d.joints),
        }
    }

    fn check_settings(&self, duration: f64) -> Result<(), SimError> {
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(SimError::BadDuration { value: duration });
        }
        let setting = |setting, value: f64| {
            if value.is_finite() && value > 0.0 { Ok(()) } else { Err(SimError::BadSetting { setting, value }) }
        };
        match self.velocity {
            VelocityMeasurement::Exact => {}
            VelocityMeasurement::Tachometer { resolution } => setting("tachometer resolution", resolution)?,
            VelocityMeasurement::FilteredDifference { cutoff } => {
                // Infinite is allowed: the plain difference.
                if cutoff.is_nan() || cutoff <= 0.0 {
                    return Err(SimError::BadSetting { setting: "velocity filter cut-off", value: cutoff });
                }
            }
        }
        for (setting, noise) in [("position noise", self.position_noise), ("current noise", self.current_measurement)] {
            // Zero is allowed: no noise.
            if let Some(d) = noise.iter().flat_map(|n| n.deviation.iter()).find(|d| !(d.is_finite() && **d >= 0.0)) {
                return Err(SimError::BadSetting { setting, value: *d });
            }
        }
        if let CoulombFriction::Smooth { velocity } = self.coulomb {
            setting("Coulomb smoothing velocity", velocity)?;
        }
        setting("divergence velocity factor", self.divergence.velocity_factor)?;
        setting("divergence current factor", self.divergence.current_factor)?;
        setting("divergence position margin", self.divergence.position_margin)?;
        if let Some((q, qd)) = &self.initial {
            for j in 0..N {
                if !q[j].is_finite() {
                    return Err(SimError::BadInitialState { joint: j, signal: "position", value: q[j] });
                }
                if !qd[j].is_finite() {
                    return Err(SimError::BadInitialState { joint: j, signal: "velocity", value: qd[j] });
                }
            }
        }
        Ok(())
    }

    /// Runs the closed loop for `duration` seconds (rounded up to whole sampling periods).
    pub fn run<C, T>(&self, controller: &mut C, trajectory: &T, duration: f64) -> Result<Log<N>, SimError>
    where
        C: Controller<N> + ?Sized,
        T: Trajectory<N> + ?Sized,
    {
        self.run_with_progress(controller, trajectory, duration, &mut |_| {})
    }

    /// [`Simulation::run`] calling `progress(fraction)` with the fraction done (0…1) about every 0.5 % of the run
    /// and at its end, for a progress bar.
    pub fn run_with_progress<C, T>(
        &self,
        controller: &mut C,
        trajectory: &T,
        duration: f64,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Log<N>, SimError>
    where
        C: Controller<N> + ?Sized,
        T: Trajectory<N> + ?Sized,
    {
        self.check_settings(duration)?;
        let ts = self.sample_period;
        let integrator = self.integrator();
        let substeps = match integrator {
            Integrator::Rk4 { step } => {
                let n = ts / step;
                if !(step.is_finite() && step > 0.0) || (n - n.round()).abs() > 1e-9 * n.max(1.0) || n.round() < 1.0 {
                    return Err(SimError::StepNotDivisor { sample_period: ts, step });
                }
                n.round() as usize
            }
            Integrator::Adaptive { tolerance } => {
                if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
                    return Err(SimError::BadSetting { setting: "adaptive tolerance", value: tolerance });
                }
                0
            }
        };
        let size = self.run_size(duration, controller.estimates().map_or(0, <[f64]>::len));
        if !self.budget.admits(&size) {
            return Err(RunTooLarge {
                sample_period: ts,
                duration,
                size,
                budget: self.budget,
                estimated_seconds: None,
            }
            .into());
        }
        // Within the budget the count fits a usize.
        let intervals = usize::try_from(size.samples - 1).unwrap_or(usize::MAX - 1);
        let drives = self.drives();

        // The plant's copy of β: with smoothed Coulomb friction the FCj entries move into the explicit term.
        let names = self.model.base_parameter_names();
        let mut beta = self.beta_true;
        let mut coulomb = [0.0; N];
        let smooth_velocity = match self.coulomb {
            CoulombFriction::Exact => None,
            CoulombFriction::Smooth { velocity } => {
                for (j, c) in coulomb.iter_mut().enumerate() {
                    let name = format!("FC{}", j + 1);
                    if let Some(p) = names.iter().position(|n| *n == name) {
                        *c = beta[p];
                        beta[p] = 0.0;
                    }
                }
                Some(velocity)
            }
        };
        let plant = Plant {
            model: &self.model,
            beta,
            coulomb,
            smooth_velocity,
            drives,
            electrical: std::array::from_fn(|j| {
                drives.map_or(Electrical::default(), |d| Electrical {
                    inverse_inductance: 1.0 / d[j].motor.inductance,
                    emf_per_velocity: d[j].motor.back_emf_constant * d[j].gear,
                    torque_per_ampere: d[j].torque_per_ampere(),
                })
            }),
            inverse_lag: std::array::from_fn(|j| drives.and_then(|d| d[j].sensor_time_constant).map(|t| 1.0 / t)),
        };

        // Divergence bounds.
        let velocity_limits = self.model.velocity_limits();
        let position_limits = self.model.position_limits();
        let velocity_bound: [f64; N] = std::array::from_fn(|j| {
            let v = velocity_limits[j];
            if v.is_finite() && v > 0.0 { self.divergence.velocity_factor * v } else { 1e6 }
        });
        let position_bound: [Option<(f64, f64)>; N] = std::array::from_fn(|j| {
            let [lo, hi] = position_limits[j];
            if lo.is_finite() && hi.is_finite() && hi >= lo {
                let m = self.divergence.position_margin * (hi - lo).max(1e-3);
                Some((lo - m, hi + m))
            } else {
                None
            }
        });
        let current_bound: [f64; N] = std::array::from_fn(|j| {
            drives.map_or(f64::INFINITY, |d| self.divergence.current_factor * d[j].current_limit)
        });

        // Initial state.
        let reference0 = trajectory.reference(0.0);
        let (q0, qd0) = self.initial.unwrap_or((reference0.q, reference0.qd));
        if self.initial.is_none() {
            for j in 0..N {
                if !q0[j].is_finite() {
                    return Err(SimError::BadInitialState { joint: j, signal: "position", value: q0[j] });
                }
                if !qd0[j].is_finite() {
                    return Err(SimError::BadInitialState { joint: j, signal: "velocity", value: qd0[j] });
                }
            }
        }
        let mut y: State<N> = [q0, qd0, [0.0; N], [0.0; N], q0];
        check_state(0.0, &y, &velocity_bound, &current_bound, &position_bound)?;

        let tolerance = match integrator {
            Integrator::Adaptive { tolerance } => Some(Tolerance {
                relative: tolerance,
                absolute: [
                    [tolerance; N],
                    [tolerance; N],
                    std::array::from_fn(|j| tolerance * drives.map_or(1.0, |d| d[j].current_limit)),
                    std::array::from_fn(|j| tolerance * drives.map_or(1.0, |d| d[j].current_loop.voltage_limit)),
                    [tolerance; N],
                ],
            }),
            Integrator::Rk4 { .. } => None,
        };
        let internal_step = match integrator {
            Integrator::Rk4 { .. } => Some(ts / substeps as f64),
            Integrator::Adaptive { .. } => None,
        };
        let mut log = Log::new(ts, intervals + 1, internal_step);
        let mut stats = IntegrationStats::default();
        let mut control = StepControl::default();
        let mut filter = VelocityFilter {
            previous: [0.0; N],
            velocity: [0.0; N],
            noise: self.position_noise.map(|n| (n, ChaCha8Rng::seed_from_u64(n.seed))),
            current_noise: self.current_measurement.map(|n| (n, ChaCha8Rng::seed_from_u64(n.seed))),
        };
        let report_every = (intervals / 200).max(1);
        progress(0.0);

        for k in 0..=intervals {
            let t = k as f64 * ts;
            let measured = self.measure(&y, k, &plant, &mut filter);
            let reference: Reference<N> = trajectory.reference(t);
            for (signal, values) in
                [("position", &reference.q), ("velocity", &reference.qd), ("acceleration", &reference.qdd)]
            {
                if let Some(j) = values.iter().position(|v| !v.is_finite()) {
                    return Err(SimError::BadReference { t, joint: j, signal, value: values[j] });
                }
            }
            let torque = controller.step(t, ts, &measured, &reference);
            if let Some(j) = torque.iter().position(|v| !v.is_finite()) {
                return Err(SimError::Diverged {
                    t,
                    joint: j,
                    signal: "torque command",
                    value: torque[j],
                    bound: None,
                });
            }
            let mut saturation = [Saturation::default(); N];
            let mut set_point = [0.0; N];
            let mut voltage = [0.0; N];
            if let Some(d) = drives {
                for j in 0..N {
                    let (sp, dac, limited) = d[j].set_point(d[j].current_command(torque[j]));
                    set_point[j] = sp;
                    let (u, amp) = d[j].current_loop.voltage(sp - y[2][j], y[3][j], y[1][j]);
                    voltage[j] = u;
                    saturation[j] =
                        Saturation { dac, amplifier: amp, current: limited || y[2][j].abs() > d[j].current_limit };
                }
            }
            let sample = Sample {
                t,
                phase: reference.phase,
                q_ref: reference.q,
                qd_ref: reference.qd,
                qdd_ref: reference.qdd,
                q: y[0],
                qd: y[1],
                q_measured: measured.q,
                qd_measured: measured.qd,
                torque,
                current_set_point: set_point,
                current: y[2],
                voltage,
                saturation,
            };
            if let Some(e) = controller.estimates()
                && let Some(index) = e.iter().position(|v| !v.is_finite())
            {
                return Err(SimError::BadEstimate { t, index, value: e[index] });
            }
            let pushed = if k < intervals {
                let held = Held { torque, set_point };
                let mut rhs = |_t: f64, s: &State<N>| plant.derivative(s, &held);
                let mut flags = saturation;
                let mut on_step = |t: f64, s: &State<N>| -> Result<(), SimError> {
                    check_state(t, s, &velocity_bound, &current_bound, &position_bound)?;
                    if let Some(d) = drives {
                        for j in 0..N {
                            let (_, amp) = d[j].current_loop.voltage(set_point[j] - s[2][j], s[3][j], s[1][j]);
                            flags[j].amplifier |= amp;
                            flags[j].current |= s[2][j].abs() > d[j].current_limit;
                        }
                    }
                    Ok(())
                };
                let (t0, t1) = (t, (k + 1) as f64 * ts);
                y = match &tolerance {
                    None => rk4_interval(&mut rhs, t0, t1, &y, substeps, &mut stats, &mut on_step)?,
                    Some(tol) => {
                        dormand_prince_interval(&mut rhs, t0, t1, &y, tol, ts, &mut control, &mut stats, &mut on_step)?
                    }
                };
                let mut sample = sample;
                sample.saturation = flags;
                log.push(sample, controller.estimates())
            } else {
                log.push(sample, controller.estimates())
            };
            pushed.map_err(|want| SimError::EstimatesChanged {
                t,
                got: controller.estimates().map_or(0, <[f64]>::len),
                want,
            })?;
            if k % report_every == 0 && intervals > 0 {
                progress(k as f64 / intervals as f64);
            }
        }
        log.stats = stats;
        progress(1.0);
        Ok(log)
    }

    fn measure(
        &self,
        y: &State<N>,
        k: usize,
        plant: &Plant<'_, M, N, B>,
        filter: &mut VelocityFilter<N>,
    ) -> Measurement<N> {
        let drives = self.drives();
        let mut q = [0.0; N];
        let mut rate = [0.0; N];
        for j in 0..N {
            let (s, sd) = match plant.inverse_lag[j] {
                Some(inv) => (y[4][j], (y[0][j] - y[4][j]) * inv),
                None => (y[0][j], y[1][j]),
            };
            let s = s + filter.noise.as_mut().map_or(0.0, |source| draw(source, j));
            q[j] = drives.map_or(s, |d| d[j].quantize_position(s));
            rate[j] = sd;
        }
        let qd = match self.velocity {
            VelocityMeasurement::Exact => rate,
            VelocityMeasurement::Tachometer { resolution } => rate.map(|v| (v / resolution).round() * resolution),
            VelocityMeasurement::FilteredDifference { cutoff } => {
                if k == 0 {
                    filter.velocity = rate;
                } else {
                    let a = (-2.0 * std::f64::consts::PI * cutoff * self.sample_period).exp();
                    for (j, v) in filter.velocity.iter_mut().enumerate() {
                        let raw = (q[j] - filter.previous[j]) / self.sample_period;
                        *v = a * *v + (1.0 - a) * raw;
                    }
                }
                filter.previous = q;
                filter.velocity
            }
        };
        let current = match (drives, filter.current_noise.as_mut()) {
            (Some(_), Some(source)) => Some(std::array::from_fn(|j| y[2][j] + draw(source, j))),
            _ => None,
        };
        Measurement { q, qd, current }
    }
}

/// The measurement's state along a run: the velocity filter and the position noise's generator.
struct VelocityFilter<const N: usize> {
    previous: [f64; N],
    velocity: [f64; N],
    noise: Option<(MeasurementNoise<N>, ChaCha8Rng)>,
    current_noise: Option<(MeasurementNoise<N>, ChaCha8Rng)>,
}

/// White Gaussian noise on a measurement, independent per joint and sample: on the positions before the encoder
/// rounds them (what the controller of [`Simulation::with_position_noise`] reads is the count of `q + n`,
/// `n ~ N(0, deviation²)`), or on the motor currents ([`Simulation::with_current_measurement`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementNoise<const N: usize> {
    /// Standard deviation per joint (rad or m; A for a current), non-negative.
    pub deviation: [f64; N],
    /// Seed of the noise sequence.
    pub seed: u64,
}

/// One draw of a measurement's noise for joint `j`; 0, drawing nothing, where its deviation is 0.
fn draw<const N: usize>((noise, rng): &mut (MeasurementNoise<N>, ChaCha8Rng), j: usize) -> f64 {
    if noise.deviation[j] > 0.0 { noise.deviation[j] * standard_normal(rng) } else { 0.0 }
}

const SIGNALS: [&str; ROWS] = ["position", "velocity", "current", "current-loop integrator", "sensor output"];

fn check_state<const N: usize>(
    t: f64,
    y: &State<N>,
    velocity_bound: &[f64; N],
    current_bound: &[f64; N],
    position_bound: &[Option<(f64, f64)>; N],
) -> Result<(), SimError> {
    for (r, row) in y.iter().enumerate() {
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Diverged { t, joint: j, signal: SIGNALS[r], value: row[j], bound: None });
        }
    }
    for j in 0..N {
        let diverged =
            |signal, value, bound: f64| SimError::Diverged { t, joint: j, signal, value, bound: Some([-bound, bound]) };
        if y[1][j].abs() > velocity_bound[j] {
            return Err(diverged("velocity", y[1][j], velocity_bound[j]));
        }
        if y[2][j].abs() > current_bound[j] {
            return Err(diverged("current", y[2][j], current_bound[j]));
        }
        if let Some((lo, hi)) = position_bound[j]
            && !(lo..=hi).contains(&y[0][j])
        {
            return Err(SimError::Diverged { t, joint: j, signal: "position", value: y[0][j], bound: Some([lo, hi]) });
        }
    }
    Ok(())
}
