//! The paper's convergence test of the self-tuning adaptive controller, as a library: the plant with the true base
//! parameters (drives, current loops, D/A converters, encoders), Slotine–Li control whose estimates start at
//! `scale` × the true ones, a tuning strategy, and a report of the estimates reached. [`multistep`] and
//! [`payload`] carry out the paper's procedure for larger robots and for an unknown load; [`report`] prints the
//! reports as the paper's tables (and as one JSON-ready object).
//!
//! A short run (from `tests/convergence.rs`; `tests/convergence_targets.rs` runs the full 60 s):
//!
//! ```
//! use generated::Scara;
//! use symdyn_control::RobotModel;
//! use symdyn_sim::Drive;
//! use symdyn_sim::convergence::{self, ConvergenceConfig};
//!
//! let gear = Scara.velocity_limits().map(Drive::default_gear);
//! let mut config = ConvergenceConfig::defaults(&Scara, 0.005, gear);
//! config.duration = 2.0;
//! let report = convergence::run(Scara, &config, &mut |_| {}).expect("runs");
//! assert_eq!(report.parameters.len(), 15);
//! assert_eq!(report.parameters[4].name, "MR3");
//! assert_eq!(report.saturated_samples, 0);
//! assert_eq!(report.simulated_seconds, 2.0);
//! ```
//!
//! # What [`run`] does
//!
//! 1. **Motion** ([`motion`]): by default a seeded random Fourier series per joint (5 harmonics of 0.1 Hz, every
//!    joint, every phase; scaled so that each joint uses 80 % of its tightest limit — position range around the
//!    centre, velocity limit, and an acceleration limit of 2/s × the velocity limit, since the models carry none),
//!    faded in from the centre of the range over its first period (`q = c + w(t)(f(t) − c)`, `w = 1 − (1 − t/T)³`:
//!    the excursion grows from the first instant, so that no joint creeps at the start), and one period longer than
//!    the run so that the reference never stops at the last instant. Or ([`MotionKind::Cycle`]) a composite cycle
//!    like the paper's, phases labelled.
//! 2. **Drives** ([`size_drives`]): each joint's drive by the sizing rule ([`crate::Drive::sized_for`]) for the
//!    larger of its peak torques along the motion with the true parameters and with the initial estimates
//!    (× [`ConvergenceConfig::drive_margin`], 1 by default), so that the rule's current limit gives 1.5 × the
//!    torque that 5× estimates ask for (and the D/A range 1.25 × more); with 5× estimates the drives are sized for
//!    7.5 × the true peak torques. Their PI current loops get back-emf feed-forward (see below).
//! 3. **Plant**: [`Simulation`] with the true base parameters — drives, current loops, 12-bit D/A converters,
//!    4096-count encoders, smoothed Coulomb friction — kept apart from the controller's estimates. What the
//!    controller measures is [`ConvergenceConfig::sensing`]: by default the encoder count alone (see "Sensing"
//!    below).
//! 4. **Controller**: [`SlotineLi`] with initial estimates `scale` × the true ones, the strategy (given, or the
//!    default from the parameter graph, [`Strategy::default_for`]), and the options below.
//! 5. **Report**: the paper's table (real, estimated, `100·real/estimated`), the judged errors, the largest
//!    tracking error per joint, the saturated samples, and the log; [`report::run_table`] prints it.
//!
//! # What is refused before the run
//!
//! [`ConvergenceConfig::check`] (called first by [`run`], [`run_payload`] and, for both steps, [`run_multistep`])
//! refuses in microseconds what could not run or would not end: a sampling period longer than the run
//! ([`ConvergenceError::PeriodLongerThanRun`]) or with fewer than [`SAMPLES_PER_PERIOD`] samples per period of the
//! Fourier motion's fastest harmonic ([`ConvergenceError::PeriodTooLong`]); a scale outside [`SCALE_RANGE`]; a
//! velocity filter below that harmonic; and a run larger than [`ConvergenceConfig::budget`]
//! ([`ConvergenceError::TooLarge`], with the samples, the log's memory, the integration steps and a wall time
//! estimated from the model's functions timed on the spot). The log is bounded by refusing, not by decimating it:
//! it is the run's record (its CSV promises every sampling instant, and the report's tracking errors and saturation
//! counts are read from it), so a thinned log would change what they mean without saying so. [`Payload::validate`]
//! refuses a load that is no body, and [`run_payload`] one heavier than [`payload::MAX_PAYLOAD_RATIO`] × the
//! robot.
//!
//! # The defaults ([`ConvergenceConfig::defaults`]) and what each one is for
//!
//! Measured on the SCARA (`T_s` = 5 ms) and the 3-DOF PUMA 560 (1 ms) from 5× estimates, 60 s simulated, worst
//! judged error over all base parameters (see below) — each line adds one item to the previous one:
//!
//! | controller | SCARA | PUMA 3-DOF |
//! |---|---|---|
//! | the paper's law `dα̂/dt = Γ⁻¹ Yᵀ s`, balanced `Γ⁻¹` at 3/s, the Fourier motion | 15.9 | 27 (1 saturated sample) |
//! | + composite adaptation, least-squares gain, `κ` = 1 | 9.5 | 1.9 |
//! | `κ` = 10⁴ | 0.046 | 0.037 |
//! | + back-emf feed-forward in the drives | 0.020 | 0.015 |
//! | + hold lead ½ | 0.018 | 0.014 |
//! | + Coulomb deadband of the prediction, smoothing 0.005 rad/s of the law | 0.018 | 0.0075 |
//! | + the drives' torque in the prediction: the D/A code, the current loop's lag (the defaults) | 0.0031 | 0.00072 |
//!
//! The paper's law on the paper's kind of motion (the cycle, 300 s) ends with the SCARA's significant parameters up
//! to 19 % off (FV3, IA3, MXR2; the paper's Table 1: accuracy down to 31 %, P4) and the PUMA's Coulomb terms
//! chattering at every dwell (2342 samples with the amplifier saturated; the paper's PUMA model had no Coulomb
//! friction).
//!
//! - **Composite adaptation with a least-squares gain** ([`CompositeAdaptation::least_squares`], beyond the paper):
//!   the torque prediction error of the exactly filtered regressor (filter `T` = 10 `T_s`) through a gain matrix
//!   that falls with the information gathered, so that every parameter converges at the rate its excitation
//!   allows instead of the square of it. Weight `κ` = 10⁴ (`R = κ/K_D`): the tracking term `Yᵀ s` is biased by
//!   everything that makes `s` nonzero besides parameter errors — the hold, the drives, quantisation; a tracking
//!   error `ė` alone pushes the inertia estimates up through the `Λ ė` part of `q̈_r` — and its pull on the estimate
//!   falls as `1/κ` against the unbiased prediction term. No forgetting (the runs are short).
//! - **Back-emf feed-forward** in the drives' current loops ([`crate::Drive::with_back_emf_feedforward`]): without
//!   it the plain PI loop lags the set point by `c₁ ν q̈ / K_I` whenever the joint accelerates, and the drive
//!   delivers `ν² c₁ c₂ / K_I · q̈` less torque than commanded: an apparent extra armature that the identification
//!   takes for the robot's (without it IA2, IA3, IA4 of the SCARA end +4.6, +2.5, +3.5 %, IA3 of the PUMA +3.7 %;
//!   with it 0.5, 0.4, 0.5 % and 0.7 %).
//! - **Hold lead ½** ([`SlotineLi::with_hold_lead`]): the law at the middle of the hold interval, which removes the
//!   half-period lag of the zero-order hold (SCARA at 5 ms: tracking error over the last tenth of the run ÷1.5 to
//!   ÷3).
//! - **Coulomb friction**: the prediction leaves out a joint's row while it sticks and `5 T` after
//!   ([`CompositeAdaptation::coulomb_deadband`], 0.01 rad/s), where the model's `F_C sign(q̇)` is not the plant's
//!   friction; the law uses `tanh(q̇_r / 0.005)` instead of `sign(q̇_r)` ([`SlotineLi::with_coulomb_smoothing`]),
//!   which keeps a 5× Coulomb estimate from chattering at slow speed.
//! - **The drives' torque in the prediction** ([`SlotineLi::with_prediction_drives`],
//!   [`ConvergenceConfig::predict_dac`], [`ConvergenceConfig::predict_current_lag`]): the torque of the prediction
//!   is what the drive is asked for and delivers, not the command — the D/A code the controller sends (clamped to
//!   the current limit), through the current loop's lag `1/ω_c`, both from the drive description. Without it the
//!   small parameters end far off by their plain relative error though their judged errors are small: see "The
//!   small parameters" below.
//! - **Gains** from the nominal model, what a designer knows before identification: `K_D,j = 0.2 H̄_jj / T_s`,
//!   `Λ = min(0.1/T_s, 30/s)`, `K_P = 0`, `Γ⁻¹` balanced at 3/s ([`balanced_gamma_inverse`]; with the
//!   least-squares gain it is the initial gain and the scale of the gain bound).
//! - **The fade-in** keeps the 5× estimates from meeting the motion's full accelerations at the first instant:
//!   the SCARA's largest tracking error is 6 mrad (43 mrad on joint 4 without it).
//! - **The strategy**: the default from the parameter graph. On the Fourier motion its phase masks are all open
//!   (every instant accelerates), and its finishing stages (each link's gain × 0.25 from mid-run, last link first)
//!   hardly matter once the gain is least-squares: worst judged error 0.018 against 0.017 for tuning everything
//!   throughout (SCARA), 0.0075 against 0.0075 (PUMA).
//!
//! [`ConvergenceConfig::paper_law`] switches the beyond-the-paper items off, for comparisons.
//!
//! # Sensing
//!
//! A real drive gives the encoder count at each sampling instant and the commanded current, nothing else.
//! [`Sensing::Encoder`] (the default) gives the controller exactly that (the counts of `q + n` with optional white
//! position noise `n`, [`EncoderSensing::position_noise`]) and the controller estimates the velocity itself
//! ([`SlotineLi::with_encoder_estimation`], [`symdyn_control::estimation`]): the law on a causal straight-line fit
//! of the last 3 ms of positions, put back at the instant with the reference's acceleration (the line is late by
//! half its window), the composite prediction on a centred cubic fit over ±30 ms, formed 30 ms in the past with the
//! torque held then. [`Sensing::Ideal`] adds the exact velocity (an ideal tachometer), or with
//! [`ConvergenceConfig::velocity`] a filtered difference of the counts. Measured (worst judged error, 60 s, 5×
//! estimates, no saturated sample unless said):
//!
//! | sensing | SCARA (5 ms) | PUMA 3-DOF (1 ms) |
//! |---|---|---|
//! | ideal tachometer, prediction with the commanded torque | 1.76 % (MXR2) | 0.75 % |
//! | ideal, velocity = encoder difference through a 100 Hz low-pass (the law and the prediction) | 11.0 % (IA2) | 36.6 % (XYR2) |
//! | encoder only, prediction with the commanded torque | 0.65 % (IA3) | 0.47 % (XZR3) |
//! | ideal tachometer (prediction with the torque the drives deliver, the default) | 0.31 % (ZZR2) | 0.07 % (XYR3) |
//! | encoder only (the default) | 0.27 % (MX4) | 0.39 % (XYR2) |
//! | encoder only, white position noise of one count | 0.45 % (ZZR2) | 0.69 % (MXR3) |
//! | encoder only, three counts of noise | 2.16 % (ZZR2) | 6.23 % (XZR3), 13 saturated samples |
//! | encoder only, prediction from the measured currents, exact | 0.27 % (MX4) | 0.35 % (XYR3) |
//! | … with white current noise of 10 mA | 1.28 % (ZZR2) | 0.53 % (XYR3) |
//! | … of 50 mA | 5.42 % (ZZR2) | 1.92 % (YZ2) |
//! | … of 200 mA | 20.9 % (ZZR2) | 7.72 % (MXR3) |
//!
//! (the runs' RMS motor currents are 0.4–2.9 A on the SCARA, 0.7–3.2 A on the PUMA; the noisy rows are one noise
//! sequence each: with another generator the 50 mA rows read 3.74 % and 2.50 %) By default the prediction uses
//! the D/A code the controller sends, which it knows exactly; [`EncoderSensing::current_noise`] makes the drives
//! report their currents instead ([`Simulation::with_current_measurement`]) and the prediction use them
//! ([`SlotineLi::with_current_feedback`]) — the current measured at an instant is the set point the loop has
//! settled on over the interval before it, and its noise goes straight into the fitted torque.
//!
//! By plain relative error the encoder-only runs end within 1.1 % (SCARA, ZZ4) and 8.6 % (PUMA, XYR2, 0.05 % of
//! joint 2's torque); the ideal ones within 2.4 % and 1.6 % (see "The small parameters" below). The tracking over
//! the last tenth of the run is the ideal tachometer's (SCARA 3·10⁻⁵ … 5·10⁻⁵ rad, PUMA 1·10⁻⁵ … 3·10⁻⁵ rad; up to
//! 7·10⁻⁵ with a count of noise); without the acceleration term the causal line's lag doubles to quintuples it.
//! The 6-DOF PUMA by the multistep procedure ([`run_multistep`], 60 s each step): worst judged error 0.37 % (arm)
//! and 2.00 % (MYR5, whole robot), no saturated sample (ideal: 0.07 % and 1.23 %); the payload procedure (2 kg on
//! link 6): mass 1.99953 kg, worst tuned parameter 0.11 % (ideal: 1.99999 kg, 0.06 %).
//!
//! Why the split works: a velocity estimate late by `δ` makes the prediction's `H q̇` look like `H (q̇ − δ q̈)`, an
//! error proportional to the acceleration that the least-squares fit takes for inertia (the filtered difference's
//! 1.6 ms at 100 Hz costs the PUMA's XYR2 37 %); the centred fit has no lag, and delaying the rows and the torque
//! alike only delays the learning. The law needs its velocity now, so it keeps a causal estimate, and the
//! prediction term, which carries the estimates (weight `κ` = 10⁴), never sees that estimate's lag. The windows
//! trade noise against the loop's own motion: ±100 ms at 5 ms smooths the SCARA's tracking-error dynamics, which the
//! torque keeps, and its estimates diverge; without the acceleration term a 5 ms causal line at 1 ms costs the PUMA
//! 2.7 %, and a 2 ms one saturates the 6-DOF arm's amplifiers (its velocity noise times `K_D`).
//!
//! # The judged error
//!
//! The paper's accuracy `100·real/estimated` says nothing where the true value is 0 (SCARA's MX4, MY4) and
//! exaggerates a tiny one (its ZZ4 = 0.004 carries 0.05 % of joint 4's torque). A parameter is therefore judged
//! by the torque it carries along the run's motion: with `c_ji = rms(Y_ji)` (the regressor column on the reference
//! with the true parameters, every 10 ms) and `T_j = rms(τ_j)`,
//!
//! ```text
//! share_i = max_j |α_i| c_ji / T_j          error share_i = max_j |α̂_i − α_i| c_ji / T_j
//! judged_i = |α̂_i − α_i| / |α_i|            where share_i ≥ 1 % (SIGNIFICANT_TORQUE_SHARE)
//! judged_i = error share_i / 1 %            elsewhere
//! ```
//!
//! so `judged_i ≤ 5 %` means: within 5 % of the true value where the parameter carries at least 1 % of some
//! joint's torque, and otherwise an error that carries no more torque than a 5 % error of such a parameter would
//! (0.05 % of the joint's RMS torque). A parameter that acts on no joint has share 0 and is judged 0.
//!
//! # The small parameters: what biased them, and the drive model of the prediction
//!
//! With the prediction's torque the plain command, the judged errors were small (worst 1.8 % SCARA, 0.67 % PUMA)
//! but two parameters ended far off by their plain relative error: the SCARA's ZZ4 (0.004 kg m², 0.05 % of joint
//! 4's torque) +28.6 %, the PUMA's XYR2 (−0.0071 kg m², 0.05 % of joint 2's) +10.6 %; 180 s instead of 60 left
//! them at +25.5 % and +13.7 %. The information along the run ([`information`]) tells why. The least-squares fit's
//! error is exactly `I⁻¹ (d_prior + d_residual + d_tracking)` (the tests check that the parts add up to the error, to
//! 10⁻⁶ of the initial one); for ZZ4 the residuals' bias was +31.0 % (prior −2.4 %, tracking −0.01 %),
//! for XYR2 +10.56 % (prior +0.08 %). Switching the plant's sources off one at a time (60 s, residual part of the
//! error):
//!
//! | plant | SCARA ZZ4 | PUMA XYR2 |
//! |---|---|---|
//! | drives, 12-bit D/A, 4096-count encoders, smoothed Coulomb | +31.0 % | +10.6 % |
//! | ideal D/A (31 bits) | +0.04 % | +11.4 % |
//! | exact positions (no encoder counts) | +49.9 % | −5.7 % |
//! | exact `sign(q̇)` Coulomb friction (the SCARA has none) | +31.0 % | +10.1 % |
//! | ideal D/A, exact positions, exact Coulomb | +0.04 % | +11.6 % |
//! | ideal actuators (no drives) | −0.005 % | −0.38 % |
//! | the SCARA at `T_s` = 1 ms | −6.5 % | |
//!
//! So the SCARA's ZZ4 was biased by the D/A quantization: a 12-bit converter over 1.25 × the current limit steps by 0.06 % of the
//! drive's peak torque, itself 7.5 × the true peak torque (drives sized for 5× estimates), and its error, a deterministic function of the
//! command, correlates with the regressor; the encoder counts and the sampling period only change its pattern
//! (the standard error at the residuals' level, 4.5 %, shows how weakly the data determine ZZ4 against such
//! residuals: it is seen almost only in the rows of joints 1 and 2, beside their inertias, and its direction with
//! MX4, MY4, ZZR2 is the information matrix's second weakest). The PUMA's XYR2 was biased by the current loops'
//! lag (`1/ω_c` ≈ 0.16 ms): the converter, the encoders and the friction together moved it by less than 1 point,
//! the drives' dynamics by 12. Both are what the controller knows from the drive description, so the prediction
//! now uses them (the defaults): with the D/A code alone ZZ4's residual bias falls to +0.05 %, XYR2's stays at
//! +11.4 %; with the lag alone XYR2's falls to −2.3 %, ZZ4's stays at +35 %; with both ZZ4 +0.004 %, XYR2
//! +0.003 %. Every base parameter then ends within 2.4 % of the truth by its plain relative error (60 s,
//! ideal sensing): the SCARA worst ZZ4 −2.40 % (what remains is the prior, −2.39 %: ZZ4's information is small
//! beside `Γ`; −0.83 % after 180 s), worst judged 0.31 % (ZZR2, before 1.76 %); the PUMA worst XZR3 1.59 %
//! (its prior part 1.60 %: XZR3, XYR2, YZ2, YZR3 make the information matrix's weakest direction; 0.54 % after
//! 180 s), XYR2 +0.09 %, worst judged 0.072 % (before 0.67 %). What is left of the residuals after the fix hardly depends on
//! the plant's sources any more (ZZ4 within ±0.005 %, XYR2 within ±0.4 % for every switch above).

pub mod information;
mod linear;
pub mod multistep;
pub mod payload;
pub mod report;

pub use multistep::{LockMap, MultistepReport, run_multistep};
pub use payload::{LoadRow, Payload, PayloadReport, run_payload};

use symdyn_control::estimation::EncoderEstimation;
use symdyn_control::motion::{FourierTrajectory, JointLimits, Limit, MotionCycle, Profile, TrajectoryError};
use symdyn_control::strategy::influences_from_model;
use symdyn_control::{
    CompositeAdaptation, ControlError, PredictionDrive, Reference, RobotModel, SlotineLi, SlotineLiGains, Strategy,
    StrategyError, Trajectory, balanced_gamma_inverse,
};

use crate::drive::{DriveError, Drives};
use crate::log::Log;
use crate::simulation::{
    Actuation, CoulombFriction, DEFAULT_DRIVE_STEP, DEFAULT_IDEAL_STEP, MeasurementNoise, RunBudget, RunSize,
    RunTooLarge, SimError, Simulation, VelocityMeasurement,
};
use information::{InformationObserver, Observed};

/// What the controller measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sensing {
    /// The encoder positions and the velocity of [`ConvergenceConfig::velocity`] (exact unless set otherwise: an
    /// ideal tachometer).
    Ideal,
    /// The encoder count at each sampling instant and nothing else: the controller estimates the velocity itself
    /// ([`SlotineLi::with_encoder_estimation`]), optionally with noise on the positions.
    Encoder(EncoderSensing),
}

impl Sensing {
    /// The name printed in reports: `ideal` or `encoder`.
    pub fn name(&self) -> &'static str {
        match self {
            Sensing::Ideal => "ideal",
            Sensing::Encoder(_) => "encoder",
        }
    }
}

/// The settings of [`Sensing::Encoder`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncoderSensing {
    /// The controller's estimators.
    pub estimation: EncoderEstimation,
    /// White Gaussian noise on the positions before the encoder rounds them.
    pub position_noise: NoiseLevel,
    /// Seed of the noise.
    pub noise_seed: u64,
    /// `None`: the prediction's torque is the D/A code the controller sends (which it knows exactly). `Some(σ)`: the
    /// drives report their motor currents with white Gaussian noise of `σ` A, and the prediction uses them
    /// instead ([`SlotineLi::with_current_feedback`]).
    pub current_noise: Option<f64>,
}

impl EncoderSensing {
    /// No noise, the estimators' defaults for the period ([`EncoderEstimation::for_period`]).
    pub fn for_period(sample_period: f64) -> EncoderSensing {
        EncoderSensing {
            estimation: EncoderEstimation::for_period(sample_period),
            position_noise: NoiseLevel::Absolute(0.0),
            noise_seed: 1,
            current_noise: None,
        }
    }
}

/// A noise's standard deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseLevel {
    /// The same for every joint (rad or m).
    Absolute(f64),
    /// This many encoder counts of each joint (`2π/(counts · |gear|)` each; none for an exact sensor).
    Counts(f64),
}

/// Which reference motion the test runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionKind {
    /// A seeded random finite Fourier series per joint within the joint limits (persistently exciting), faded in
    /// from the centre; every instant is labelled [`symdyn_control::Phase::Acceleration`].
    Fourier,
    /// A composite motion cycle like the paper's: each joint alone out and back, from the last joint to the first,
    /// then all together, on trapezoidal profiles with dwells; labelled acceleration / constant velocity /
    /// standstill.
    Cycle,
}

/// The reference motion's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSettings<const N: usize> {
    /// Fourier series or motion cycle.
    pub kind: MotionKind,
    /// The motion's centre per joint (rad or m): the middle of the position limits by default.
    pub centre: [f64; N],
    /// The share of the limits the motion uses (0…1]: the excursion from the centre to either position limit, the
    /// velocity limit and the acceleration limit.
    pub fraction: f64,
    /// Acceleration limits per joint (rad/s² or m/s²); the models carry none.
    pub acceleration: [f64; N],
    /// Fourier: base frequency (Hz).
    pub base_frequency: f64,
    /// Fourier: harmonics per joint.
    pub harmonics: usize,
    /// Cycle: dwell after each move (s).
    pub dwell: f64,
    /// Seed of the Fourier coefficients.
    pub seed: u64,
}

/// The settings of a convergence run; [`ConvergenceConfig::defaults`] gives the tuned ones.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceConfig<const N: usize, const B: usize> {
    /// The controller's sampling period `T_s` (s).
    pub sample_period: f64,
    /// Initial estimates = `scale` × the true base parameters (the paper: 5), unless `initial_estimates` is given.
    pub scale: f64,
    /// Simulated seconds.
    pub duration: f64,
    /// The tuning strategy; `None`: the default derived from the parameter graph ([`Strategy::default_for`]).
    pub strategy: Option<Strategy>,
    /// Gear ratios of the drives (from the description, or [`crate::Drive::default_gear`]).
    pub gear: [f64; N],
    /// `Λ`, `K_P`, `K_D`, `Γ⁻¹` (see [`ConvergenceConfig::defaults`] for the rule; [`ConvergenceConfig::balance_rates`]
    /// recomputes `Γ⁻¹` after a change of `K_D`).
    pub gains: SlotineLiGains<N, B>,
    /// The composite adaptation (beyond the paper); `None`: the paper's law, `dα̂/dt = Γ⁻¹ Yᵀ s`.
    pub composite: Option<CompositeAdaptation>,
    /// The controller's hold lead as a fraction of the period ([`SlotineLi::with_hold_lead`], beyond the paper); 0:
    /// the paper's law at the instant.
    pub hold_lead: f64,
    /// The controller's Coulomb smoothing velocity ([`SlotineLi::with_coulomb_smoothing`]); `None`: `sign(q̇_r)`.
    pub coulomb_smoothing: Option<f64>,
    /// The reference motion.
    pub motion: MotionSettings<N>,
    /// Each drive is sized for `drive_margin` × the larger of its peak torques along the motion with the true
    /// parameters and with the initial estimates; the sizing rule's own margin (×1.5) applies on top.
    pub drive_margin: f64,
    /// Give the sized drives back-emf feed-forward in their current loops
    /// ([`crate::Drive::with_back_emf_feedforward`]); `false`: the paper's plain PI loops.
    pub back_emf_feedforward: bool,
    /// Drive the joints with the commanded torques directly (no motors, converters or encoders) instead.
    pub ideal_actuators: bool,
    /// The drives' D/A resolution (bits, 1…31); `None`: the sized drives' (12). 31 bits is an ideal converter, for
    /// telling what quantization costs.
    pub dac_bits: Option<u32>,
    /// Encoders on the drives (`false`: exact positions, for telling what the counts cost).
    pub encoders: bool,
    /// The plant's Coulomb friction (the simulator's default: smoothed at 1 mrad/s).
    pub coulomb_friction: CoulombFriction,
    /// The composite prediction uses the torque of the D/A code the controller sends (clamped to the current
    /// limit) instead of the command ([`SlotineLi::with_prediction_drives`]); with drives only.
    pub predict_dac: bool,
    /// The composite prediction passes that torque through the current loop's lag `1/ω_c` of the drive
    /// description; with drives only.
    pub predict_current_lag: bool,
    /// What the controller measures: the positions and a velocity sensor, or the encoder count alone.
    pub sensing: Sensing,
    /// With [`Sensing::Ideal`], how the controller's velocity is measured.
    pub velocity: VelocityMeasurement,
    /// The plant's true base parameters; `None`: the model's nominal ones.
    pub true_parameters: Option<[f64; B]>,
    /// The controller's initial estimates; `None`: `scale` × the true parameters.
    pub initial_estimates: Option<[f64; B]>,
    /// Seed of the parameter graph's random states (the default strategy).
    pub seed: u64,
    /// The largest run [`run`] starts (checked before any work, see [`ConvergenceConfig::check`]).
    pub budget: RunBudget,
}

/// A configuration that cannot run, naming the setting.
///
/// The variants that wrap another crate's error show it after their own words and do not report it again as their
/// [`std::error::Error::source`], so that a chain of contexts says each thing once.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConvergenceError {
    /// A setting is out of range.
    #[error("convergence setting {setting} is {value:?}; it must be {requirement}")]
    BadSetting {
        /// The setting, e.g. `scale` or `motion.fraction`.
        setting: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// The sampling period is longer than the run: not one interval would be controlled.
    #[error("the sampling period {sample_period:?} s is longer than the run ({duration:?} s)")]
    PeriodLongerThanRun {
        /// The sampling period (s).
        sample_period: f64,
        /// The duration (s).
        duration: f64,
    },
    /// The sampling period is too long for the reference motion: fewer than [`SAMPLES_PER_PERIOD`] samples per
    /// period of its fastest harmonic.
    #[error(
        "the sampling period {sample_period:?} s is too long for the reference motion, whose fastest harmonic is \
         {frequency:?} Hz: at most {max:?} s gives {SAMPLES_PER_PERIOD} samples per period"
    )]
    PeriodTooLong {
        /// The sampling period (s).
        sample_period: f64,
        /// The motion's highest frequency (Hz).
        frequency: f64,
        /// The longest period allowed (s).
        max: f64,
    },
    /// The run is larger than [`ConvergenceConfig::budget`]: its log would not fit the memory allowed, or its
    /// integration steps would not end in a reasonable time (with the wall time estimated from the measured cost
    /// of the model's functions).
    #[error(transparent)]
    TooLarge(RunTooLarge),
    /// The payload is not a body that the run can carry.
    #[error("the payload's {what} must be {requirement}, got {value:?}")]
    BadPayload {
        /// `mass`, `centre of mass`, `inertia`, …
        what: &'static str,
        /// The value given (the worst entry).
        value: f64,
        /// What it must be.
        requirement: String,
    },
    /// The reference motion cannot be built within the joint limits.
    #[error("the reference motion: {0}")]
    Trajectory(TrajectoryError),
    /// The drives cannot be sized.
    #[error("sizing the drives: {0}")]
    Drive(DriveError),
    /// The controller's settings do not fit the model.
    #[error("the controller: {0}")]
    Control(ControlError),
    /// The default strategy cannot be derived.
    #[error("the default strategy: {0}")]
    Strategy(StrategyError),
    /// The simulation failed (diverged, or a bad setting).
    #[error("{0}")]
    Sim(SimError),
}

/// Each wrapped error converts into its variant; none is kept as a `source` (its text is in the message).
macro_rules! wrap {
    ($($from:ty => $variant:ident),* $(,)?) => {
        $(impl From<$from> for ConvergenceError {
            fn from(e: $from) -> Self {
                ConvergenceError::$variant(e)
            }
        })*
    };
}
wrap!(TrajectoryError => Trajectory, DriveError => Drive, ControlError => Control, StrategyError => Strategy,
    SimError => Sim);

/// The fewest samples per period of the reference motion's fastest harmonic (a Fourier motion).
pub const SAMPLES_PER_PERIOD: f64 = 10.0;

/// The scales of the initial estimates a run accepts (the paper's is 5).
pub const SCALE_RANGE: [f64; 2] = [1e-3, 1e3];

/// One row of the paper-style table.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterRow {
    /// The base parameter's name.
    pub name: &'static str,
    /// The true value (the plant's).
    pub real: f64,
    /// The estimate at the end of the run.
    pub estimated: f64,
    /// `100 · real / estimated` as in the paper's tables; `None` where either is 0.
    pub accuracy_percent: Option<f64>,
    /// `|estimated − real| / |real|`; `None` where the true value is 0.
    pub relative_error: Option<f64>,
    /// The largest share of a joint's RMS torque the parameter carries along the motion,
    /// `max_j |real| · rms(Y_ji) / rms(τ_j)`.
    pub torque_share: f64,
    /// The same share for the estimate's error, `max_j |estimated − real| · rms(Y_ji) / rms(τ_j)`.
    pub error_torque_share: f64,
    /// The judged error (see the module docs): `|estimated − real| / |real|` for a parameter that carries at least
    /// [`SIGNIFICANT_TORQUE_SHARE`] of some joint's torque, else `error_torque_share / SIGNIFICANT_TORQUE_SHARE`.
    pub judged_error: f64,
    /// The magnitude the judged error is relative to, `judged_error = |estimated − real| / judged_scale`: `|real|`
    /// where the parameter is significant, else the value that would carry [`SIGNIFICANT_TORQUE_SHARE`]; infinite
    /// for a parameter that acts on no joint.
    pub judged_scale: f64,
    /// The parts of the estimate error from the fit's information along the run (see [`information`]); `None`
    /// without a least-squares composite adaptation.
    pub bias: Option<BiasParts>,
}

/// A parameter's estimate error split by the information along the run ([`information::Information`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasParts {
    /// What is left of the initial error.
    pub prior: f64,
    /// The bias the prediction rows' residuals at the true parameters leave (the predicted bias).
    pub residual: f64,
    /// The tracking term's pull.
    pub tracking: f64,
    /// The standard error at the residuals' level.
    pub standard_error: f64,
}

impl BiasParts {
    /// The predicted estimate error, `prior + residual + tracking`.
    pub fn predicted_error(&self) -> f64 {
        self.prior + self.residual + self.tracking
    }
}

/// A parameter carrying at least this share of some joint's RMS torque is judged by its relative error; below it,
/// by its error's torque share relative to this floor.
pub const SIGNIFICANT_TORQUE_SHARE: f64 = 0.01;

/// The outcome of a convergence run.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceReport<const N: usize> {
    /// The robot's name.
    pub robot: &'static str,
    /// One row per base parameter, in the model's order.
    pub parameters: Vec<ParameterRow>,
    /// The largest `|q_d − q|` per joint over the run.
    pub max_tracking_error: [f64; N],
    /// The largest `|q_d − q|` per joint over the last tenth of the run.
    pub final_tracking_error: [f64; N],
    /// Samples in which a drive limit was active.
    pub saturated_samples: usize,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// What the controller measured ([`Sensing::name`]).
    pub sensing: &'static str,
    /// The drives' peak torques (N m or N).
    pub drive_peak_torque: [f64; N],
    /// The largest commanded `|τ_j|` over the run relative to the drive's peak torque.
    pub peak_torque_use: [f64; N],
    /// Every signal at every sampling instant.
    pub log: Log<N>,
    /// The weakest eigen-directions of the fit's information matrix in judged units (each parameter relative to
    /// its [`ParameterRow::judged_scale`], 1 where that is infinite), weakest first; empty without a least-squares
    /// composite adaptation.
    pub weakest_directions: Vec<WeakDirection>,
    /// The weighted RMS residual of the prediction rows at the true parameters (N m or N; 0 without a least-squares
    /// composite adaptation).
    pub residual_rms: f64,
}

/// An eigen-direction of the information matrix (see [`ConvergenceReport::weakest_directions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WeakDirection {
    /// The information on a unit judged change along the direction (its inverse square root is the direction's
    /// standard error in judged units when the residuals have unit weighted variance).
    pub eigenvalue: f64,
    /// The direction's components, parameter by parameter (unit vector in judged units).
    pub components: Vec<(&'static str, f64)>,
}

impl<const N: usize> ConvergenceReport<N> {
    /// The largest judged error over the parameters, with the parameter's name.
    pub fn worst(&self) -> Option<(&'static str, f64)> {
        self.parameters.iter().map(|p| (p.name, p.judged_error)).max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

impl<const N: usize, const B: usize> ConvergenceConfig<N, B> {
    /// Tuned defaults for a model and sampling period (what `symdyn converge ROBOT` uses); see the module docs.
    pub fn defaults<M: RobotModel<N, B>>(model: &M, sample_period: f64, gear: [f64; N]) -> Self {
        let position = model.position_limits();
        let velocity = model.velocity_limits();
        let centre = std::array::from_fn(|j| {
            let [lo, hi] = position[j];
            if lo.is_finite() && hi.is_finite() { 0.5 * (lo + hi) } else { 0.0 }
        });
        let motion = MotionSettings {
            kind: MotionKind::Fourier,
            centre,
            fraction: 0.8,
            acceleration: velocity.map(|v| 2.0 * v),
            base_frequency: 0.1,
            harmonics: 5,
            dwell: 0.3,
            seed: 1,
        };
        let gains = default_gains(model, sample_period, &motion);
        // The filter spans ten periods; the prediction error weighs 10⁴ times the tracking error (see the module
        // docs for the measurements behind these numbers).
        let filter = 10.0 * sample_period;
        let composite =
            CompositeAdaptation { coulomb_deadband: 0.01, ..CompositeAdaptation::least_squares(filter, 1e4, 0.0) };
        ConvergenceConfig {
            sample_period,
            scale: 5.0,
            duration: 60.0,
            strategy: None,
            gear,
            gains,
            composite: Some(composite),
            hold_lead: 0.5,
            coulomb_smoothing: Some(0.005),
            motion,
            drive_margin: 1.0,
            back_emf_feedforward: true,
            ideal_actuators: false,
            dac_bits: None,
            encoders: true,
            coulomb_friction: CoulombFriction::default(),
            predict_dac: true,
            predict_current_lag: true,
            sensing: Sensing::Encoder(EncoderSensing::for_period(sample_period)),
            velocity: VelocityMeasurement::Exact,
            true_parameters: None,
            initial_estimates: None,
            seed: 1,
            budget: RunBudget::default(),
        }
    }

    /// The paper's controller on the same plant and motion: no composite term, no hold lead, `sign(q̇_r)`, the
    /// drives' plain PI current loops, and the measured velocity instead of the controller's own estimates (for
    /// comparisons).
    pub fn paper_law(mut self) -> Self {
        self.composite = None;
        self.hold_lead = 0.0;
        self.coulomb_smoothing = None;
        self.back_emf_feedforward = false;
        self.sensing = Sensing::Ideal;
        self
    }

    /// Recomputes `Γ⁻¹` by [`balanced_gamma_inverse`] for the `K_D` in the gains, at rate `rate` (1/s).
    pub fn balance_rates<M: RobotModel<N, B>>(&mut self, model: &M, rate: f64) -> Result<(), ConvergenceError> {
        self.gains.gamma_inverse =
            balanced_gamma_inverse(&influences_from_model(model, self.seed), &self.gains.kd, rate)?;
        Ok(())
    }

    /// The size of the run: its samples, integration steps and log (the simulator's default integrator for the
    /// actuation).
    pub fn run_size(&self) -> RunSize {
        let bound = if self.ideal_actuators { DEFAULT_IDEAL_STEP } else { DEFAULT_DRIVE_STEP };
        let steps = (self.sample_period / bound).ceil();
        let steps = if steps.is_finite() && steps >= 1.0 { steps as u64 } else { 1 };
        RunSize::of::<N>(self.sample_period, self.duration, steps, B)
    }

    /// Checks every setting before a run, without running anything: the ranges of the numbers, the sampling
    /// period against the run and the motion, and the run's size against [`ConvergenceConfig::budget`] (the error
    /// estimates the wall time from the measured cost of `model`'s functions).
    ///
    /// # Errors
    /// The first setting that cannot run.
    pub fn check<M: RobotModel<N, B>>(&self, model: &M) -> Result<RunSize, ConvergenceError> {
        self.validate()?;
        let size = self.run_size();
        if !self.budget.admits(&size) {
            return Err(ConvergenceError::TooLarge(RunTooLarge {
                sample_period: self.sample_period,
                duration: self.duration,
                size,
                budget: self.budget,
                estimated_seconds: Some(estimate_wall_seconds(model, &size)),
            }));
        }
        Ok(size)
    }

    fn validate(&self) -> Result<(), ConvergenceError> {
        let bad = |setting, value, requirement| Err(ConvergenceError::BadSetting { setting, value, requirement });
        let positive = "positive and finite";
        if !(self.sample_period.is_finite() && self.sample_period > 0.0) {
            return bad("sample_period", self.sample_period, positive);
        }
        if !(self.scale.is_finite() && self.scale >= SCALE_RANGE[0] && self.scale <= SCALE_RANGE[1]) {
            return bad("scale", self.scale, "in [0.001, 1000]");
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad("duration", self.duration, positive);
        }
        if self.sample_period > self.duration {
            return Err(ConvergenceError::PeriodLongerThanRun {
                sample_period: self.sample_period,
                duration: self.duration,
            });
        }
        if !(self.drive_margin.is_finite() && self.drive_margin >= 1.0) {
            return bad("drive_margin", self.drive_margin, "at least 1 and finite");
        }
        if !(self.motion.fraction > 0.0 && self.motion.fraction <= 1.0) {
            return bad("motion.fraction", self.motion.fraction, "in (0, 1]");
        }
        if !(self.motion.base_frequency.is_finite() && self.motion.base_frequency > 0.0) {
            return bad("motion.base_frequency", self.motion.base_frequency, positive);
        }
        if self.motion.harmonics == 0 {
            return bad("motion.harmonics", 0.0, "at least 1");
        }
        if self.motion.harmonics > 1000 {
            return bad("motion.harmonics", self.motion.harmonics as f64, "at most 1000");
        }
        if !(self.motion.dwell.is_finite() && self.motion.dwell >= 0.0) {
            return bad("motion.dwell", self.motion.dwell, "non-negative and finite");
        }
        // The acceleration limits are the motion's to check (its error names the joint).
        if let Some(c) = self.motion.centre.iter().find(|c| !c.is_finite()) {
            return bad("motion.centre", *c, "finite");
        }
        let highest = self.motion.base_frequency * self.motion.harmonics as f64;
        if self.motion.kind == MotionKind::Fourier {
            let max = 1.0 / (SAMPLES_PER_PERIOD * highest);
            if self.sample_period > max * (1.0 + 1e-9) {
                return Err(ConvergenceError::PeriodTooLong {
                    sample_period: self.sample_period,
                    frequency: highest,
                    max,
                });
            }
        }
        match self.velocity {
            VelocityMeasurement::Exact => {}
            VelocityMeasurement::Tachometer { resolution } => {
                if !(resolution.is_finite() && resolution > 0.0) {
                    return bad("velocity.resolution", resolution, positive);
                }
            }
            VelocityMeasurement::FilteredDifference { cutoff } => {
                if cutoff.is_nan() || cutoff <= 0.0 {
                    return bad("velocity.cutoff", cutoff, "positive (infinite: the plain difference)");
                }
                if self.motion.kind == MotionKind::Fourier && cutoff < highest {
                    return bad(
                        "velocity.cutoff",
                        cutoff,
                        "at least the reference motion's fastest harmonic (below it the filter removes the motion)",
                    );
                }
            }
        }
        if let Sensing::Encoder(e) = &self.sensing {
            let (NoiseLevel::Absolute(level) | NoiseLevel::Counts(level)) = e.position_noise;
            if !(level.is_finite() && level >= 0.0) {
                return bad("sensing.position_noise", level, "non-negative and finite");
            }
            if let Some(sigma) = e.current_noise
                && !(sigma.is_finite() && sigma >= 0.0)
            {
                return bad("sensing.current_noise", sigma, "non-negative and finite");
            }
            // The estimator checks its own settings; here, that its window fits the reference motion: the centred
            // fit spans 2h + 1 samples, short against the fastest harmonic's period.
            let span = (2 * e.estimation.smoothing_half_width) as f64 * self.sample_period;
            if self.motion.kind == MotionKind::Fourier && span * highest > 0.25 {
                return bad(
                    "sensing.estimation.smoothing_half_width",
                    e.estimation.smoothing_half_width as f64,
                    "short against the reference motion: 2h·T_s at most a quarter of its fastest harmonic's period",
                );
            }
        }
        if !(self.hold_lead.is_finite() && (0.0..=1.0).contains(&self.hold_lead)) {
            return bad("hold_lead", self.hold_lead, "in [0, 1]");
        }
        if let Some(v) = self.coulomb_smoothing
            && !(v.is_finite() && v > 0.0)
        {
            return bad("coulomb_smoothing", v, positive);
        }
        if let Some(bits) = self.dac_bits
            && !(1..=31).contains(&bits)
        {
            return bad("dac_bits", bits as f64, "1…31");
        }
        if let CoulombFriction::Smooth { velocity } = self.coulomb_friction
            && !(velocity.is_finite() && velocity > 0.0)
        {
            return bad("coulomb_friction.velocity", velocity, positive);
        }
        for (setting, values) in
            [("true_parameters", &self.true_parameters), ("initial_estimates", &self.initial_estimates)]
        {
            if let Some(v) = values.iter().flatten().find(|v| !v.is_finite()) {
                return bad(setting, *v, "finite");
            }
        }
        Ok(())
    }
}

/// An estimate of a run's wall time on this machine: the integration steps at four forward-dynamics evaluations
/// each (RK4) and the samples at three regressor evaluations and a least-squares update each (the controller), with
/// the model's functions timed here.
pub fn estimate_wall_seconds<M: RobotModel<N, B>, const N: usize, const B: usize>(model: &M, size: &RunSize) -> f64 {
    let beta = model.nominal_base_parameters();
    let q = [0.1; N];
    let calls = 16;
    let started = std::time::Instant::now();
    let mut sink = 0.0;
    for k in 0..calls {
        let qd = [0.01 * k as f64; N];
        sink += model.forward_dynamics(&q, &qd, &[1.0; N], &beta)[0];
    }
    let forward = started.elapsed().as_secs_f64() / calls as f64;
    let started = std::time::Instant::now();
    for k in 0..calls {
        let qd = [0.01 * k as f64; N];
        sink += model.slotine_li_regressor(&q, &qd, &qd, &qd)[0][0];
    }
    let regressor = started.elapsed().as_secs_f64() / calls as f64;
    std::hint::black_box(sink);
    let update = (B * B) as f64 * 2e-9;
    size.integration_steps as f64 * 4.0 * forward + size.samples as f64 * (3.0 * regressor + update)
}

/// The default gains from the nominal model (what a designer knows before identification) along the motion's
/// range: `K_D,j = 0.2 · H̄_jj / T_s` with `H̄_jj` the mean diagonal of the mass matrix over the range (so that
/// `K_D T_s / H_jj ≈ 0.2`: well inside the sampled loop's stability), `Λ = min(0.1 / T_s, 30/s)`, `K_P = 0` (no
/// integral: it would take up what the adaptation should explain), and `Γ⁻¹` balanced at 3/s
/// ([`balanced_gamma_inverse`]).
fn default_gains<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    sample_period: f64,
    motion: &MotionSettings<N>,
) -> SlotineLiGains<N, B> {
    let beta = model.nominal_base_parameters();
    let limits = model.position_limits();
    let mut mean = [0.0; N];
    let samples = 16;
    for k in 0..samples {
        // Poses along the diagonal of the motion's range, from one end to the other.
        let x = (k as f64 + 0.5) / samples as f64 * 2.0 - 1.0;
        let q: [f64; N] = std::array::from_fn(|j| {
            let [lo, hi] = limits[j];
            let (lo, hi) = if lo.is_finite() && hi.is_finite() { (lo, hi) } else { (-1.0, 1.0) };
            let c = motion.centre[j];
            c + motion.fraction * x * if x > 0.0 { hi - c } else { c - lo }
        });
        let h = model.mass_matrix(&q, &beta);
        for j in 0..N {
            mean[j] += h[j][j] / samples as f64;
        }
    }
    let period = sample_period.max(1e-9);
    let kd = mean.map(|h| 0.2 * h.max(1e-9) / period);
    let lambda = [(0.1 / period).min(30.0); N];
    let gamma_inverse = balanced_gamma_inverse(&influences_from_model(model, 1), &kd, 3.0).unwrap_or([1.0; B]);
    SlotineLiGains { lambda, kp: [0.0; N], kd, gamma_inverse }
}

/// The reference motion of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum ConvergenceMotion<const N: usize> {
    /// A Fourier series faded in from its centre over its first period.
    Fourier {
        /// The series.
        series: FourierTrajectory<N>,
        /// The centre it fades in from.
        centre: [f64; N],
        /// The fade-in time (s).
        fade: f64,
    },
    /// A motion cycle.
    Cycle(MotionCycle<N>),
}

impl<const N: usize> Trajectory<N> for ConvergenceMotion<N> {
    fn duration(&self) -> f64 {
        match self {
            ConvergenceMotion::Fourier { series, .. } => series.duration(),
            ConvergenceMotion::Cycle(c) => c.duration(),
        }
    }
    fn reference(&self, t: f64) -> Reference<N> {
        match self {
            ConvergenceMotion::Fourier { series, centre, fade } => {
                let r = series.reference(t);
                if t >= *fade || t.is_nan() {
                    return r;
                }
                // q = c + w (f − c) with w(u) = 1 − (1 − u)³, u = t/T: q(0) = c, the excursion grows from the
                // first instant (a joint that crept away from rest would make the Coulomb terms chatter), and
                // w, ẇ, ẅ join the series smoothly (ẇ = ẅ = 0 at u = 1).
                let u = (t / fade).max(0.0);
                let v = 1.0 - u;
                let w = 1.0 - v * v * v;
                let wd = 3.0 * v * v / fade;
                let wdd = -6.0 * v / (fade * fade);
                Reference {
                    q: std::array::from_fn(|j| centre[j] + w * (r.q[j] - centre[j])),
                    qd: std::array::from_fn(|j| w * r.qd[j] + wd * (r.q[j] - centre[j])),
                    qdd: std::array::from_fn(|j| w * r.qdd[j] + 2.0 * wd * r.qd[j] + wdd * (r.q[j] - centre[j])),
                    phase: r.phase,
                }
            }
            ConvergenceMotion::Cycle(c) => c.reference(t),
        }
    }
}

/// Checks a motion sampled every 10 ms over `duration` seconds against `limits`.
fn check_limits<const N: usize, T: Trajectory<N>>(
    trajectory: &T,
    limits: &JointLimits<N>,
    duration: f64,
) -> Result<(), TrajectoryError> {
    let steps = (duration / 0.01).ceil() as usize;
    for k in 0..=steps {
        let r = trajectory.reference(k as f64 * 0.01);
        for j in 0..N {
            let [lo, hi] = limits.position[j];
            let out =
                |limit, value, bound| TrajectoryError::OutOfLimits { joint: j, limit, value, bound, segment: None };
            if r.q[j] < lo {
                return Err(out(Limit::Position, r.q[j], lo));
            }
            if r.q[j] > hi {
                return Err(out(Limit::Position, r.q[j], hi));
            }
            if r.qd[j].abs() > limits.velocity[j] {
                return Err(out(Limit::Velocity, r.qd[j].abs(), limits.velocity[j]));
            }
            if r.qdd[j].abs() > limits.acceleration[j] {
                return Err(out(Limit::Acceleration, r.qdd[j].abs(), limits.acceleration[j]));
            }
        }
    }
    Ok(())
}

/// Builds the run's reference motion for `duration` seconds.
pub fn motion<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    settings: &MotionSettings<N>,
    duration: f64,
) -> Result<ConvergenceMotion<N>, ConvergenceError> {
    let limits = JointLimits::of_model(model, settings.acceleration);
    limits.validate()?;
    match settings.kind {
        MotionKind::Fourier => {
            // One period more than the run: the reference must not stop (and jump to rest) at the last instant.
            let periods = (duration * settings.base_frequency).floor() + 1.0;
            let series = FourierTrajectory::random(
                settings.base_frequency,
                settings.harmonics,
                settings.centre,
                periods,
                &limits,
                settings.fraction,
                settings.seed,
            )?;
            let motion =
                ConvergenceMotion::Fourier { series, centre: settings.centre, fade: 1.0 / settings.base_frequency };
            check_limits(&motion, &limits, duration)?;
            Ok(motion)
        }
        MotionKind::Cycle => {
            let f = settings.fraction;
            let centre = settings.centre;
            let amplitude: [f64; N] = std::array::from_fn(|j| {
                let [lo, hi] = limits.position[j];
                f * (hi - centre[j]).min(centre[j] - lo)
            });
            let ramp = 0.25;
            let profile = Profile::Trapezoidal { ramp_fraction: ramp };
            // The time of a move of `distance` on joint j within the velocity and acceleration limits (× fraction).
            let time = |j: usize, distance: f64| {
                let d = distance.abs();
                let by_velocity = d / ((1.0 - ramp) * f * limits.velocity[j]);
                let by_acceleration = (d / (ramp * (1.0 - ramp) * f * limits.acceleration[j])).sqrt();
                by_velocity.max(by_acceleration).max(0.05)
            };
            let mut builder = MotionCycle::builder(centre).limits(limits);
            for j in (0..N).rev() {
                for target in [centre[j] + amplitude[j], centre[j] - amplitude[j], centre[j]] {
                    let from = builder.pose()[j];
                    builder = builder.move_joints(&[(j, target)], time(j, target - from), profile);
                    builder = builder.dwell(settings.dwell.max(1e-3));
                }
            }
            for sign in [1.0, -1.0, 0.0] {
                let target: [f64; N] = std::array::from_fn(|j| centre[j] + sign * amplitude[j]);
                let from = *builder.pose();
                let t = (0..N).map(|j| time(j, target[j] - from[j])).fold(0.05, f64::max);
                builder = builder.move_to(target, t, profile).dwell(settings.dwell.max(1e-3));
            }
            let one = builder.clone().build(1)?;
            let repeats = (duration / one.cycle_duration()).floor() as usize + 1;
            Ok(ConvergenceMotion::Cycle(builder.build(repeats)?))
        }
    }
}

/// RMS of every regressor column per joint and of every joint torque along `trajectory` (true parameters), sampled
/// every 10 ms over at most `duration` seconds.
fn excitation<M: RobotModel<N, B>, T: Trajectory<N>, const N: usize, const B: usize>(
    model: &M,
    truth: &[f64; B],
    trajectory: &T,
    duration: f64,
) -> ([[f64; B]; N], [f64; N]) {
    let dt = 0.01;
    let steps = ((duration.min(trajectory.duration()) / dt).ceil() as usize).max(1);
    let mut columns = [[0.0; B]; N];
    let mut torque = [0.0; N];
    for k in 0..steps {
        let r = trajectory.reference(k as f64 * dt);
        let y = model.slotine_li_regressor(&r.q, &r.qd, &r.qd, &r.qdd);
        for j in 0..N {
            let tau: f64 = (0..B).map(|i| y[j][i] * truth[i]).sum();
            torque[j] += tau * tau;
            for i in 0..B {
                columns[j][i] += y[j][i] * y[j][i];
            }
        }
    }
    let n = steps as f64;
    (columns.map(|row| row.map(|c| (c / n).sqrt())), torque.map(|t| (t / n).sqrt()))
}

/// The table rows for estimates `estimated` against `truth`.
pub fn parameter_rows<M: RobotModel<N, B>, T: Trajectory<N>, const N: usize, const B: usize>(
    model: &M,
    truth: &[f64; B],
    estimated: &[f64],
    trajectory: &T,
    duration: f64,
) -> Vec<ParameterRow> {
    let (columns, torque) = excitation(model, truth, trajectory, duration);
    let names = model.base_parameter_names();
    (0..B)
        .map(|i| {
            let (real, est) = (truth[i], estimated.get(i).copied().unwrap_or(f64::NAN));
            let sensitivity =
                (0..N).map(|j| if torque[j] > 0.0 { columns[j][i] / torque[j] } else { 0.0 }).fold(0.0, f64::max);
            let torque_share = real.abs() * sensitivity;
            let error_torque_share = (est - real).abs() * sensitivity;
            // Relative to |real| where significant, else to the value that would carry the significant share.
            let (judged_error, judged_scale) = if torque_share >= SIGNIFICANT_TORQUE_SHARE {
                ((est - real).abs() / real.abs(), real.abs())
            } else {
                let scale = if sensitivity > 0.0 { SIGNIFICANT_TORQUE_SHARE / sensitivity } else { f64::INFINITY };
                (error_torque_share / SIGNIFICANT_TORQUE_SHARE, scale)
            };
            ParameterRow {
                name: names[i],
                real,
                estimated: est,
                accuracy_percent: accuracy_percent(real, est),
                relative_error: if real == 0.0 { None } else { Some((est - real).abs() / real.abs()) },
                torque_share,
                error_torque_share,
                judged_error,
                judged_scale,
                bias: None,
            }
        })
        .collect()
}

/// `100 · real / estimated`, `None` where either is 0 (or the estimate is not finite).
pub fn accuracy_percent(real: f64, estimated: f64) -> Option<f64> {
    if real == 0.0 || estimated == 0.0 || !estimated.is_finite() { None } else { Some(100.0 * real / estimated) }
}

/// Drives for a run: per joint the larger of the drives sized (by [`Drives::sized_for_motion`]) for the true
/// parameters and for the initial estimates, each × `margin`.
pub fn size_drives<M: RobotModel<N, B>, T: Trajectory<N>, const N: usize, const B: usize>(
    model: &M,
    truth: &[f64; B],
    initial: &[f64; B],
    trajectory: &T,
    gear: [f64; N],
    margin: f64,
) -> Result<Drives<N>, DriveError> {
    let for_truth = Drives::sized_for_motion(model, &truth.map(|b| margin * b), trajectory, 0.01, gear)?;
    let for_initial = Drives::sized_for_motion(model, &initial.map(|b| margin * b), trajectory, 0.01, gear)?;
    Ok(Drives {
        joints: std::array::from_fn(|j| {
            let (a, b) = (for_truth.joints[j], for_initial.joints[j]);
            if b.peak_torque() > a.peak_torque() { b } else { a }
        }),
    })
}

/// Runs the convergence test (see the module docs); `progress` gets the fraction done (0…1).
pub fn run<M: RobotModel<N, B> + Clone, const N: usize, const B: usize>(
    model: M,
    config: &ConvergenceConfig<N, B>,
    progress: &mut dyn FnMut(f64),
) -> Result<ConvergenceReport<N>, ConvergenceError> {
    config.check(&model)?;
    let truth = config.true_parameters.unwrap_or_else(|| model.nominal_base_parameters());
    let initial = config.initial_estimates.unwrap_or_else(|| truth.map(|b| config.scale * b));
    let trajectory = motion(&model, &config.motion, config.duration)?;
    let mut drives = size_drives(&model, &truth, &initial, &trajectory, config.gear, config.drive_margin)?;
    if config.back_emf_feedforward {
        drives.joints = drives.joints.map(|d| d.with_back_emf_feedforward());
    }
    for d in &mut drives.joints {
        if let Some(bits) = config.dac_bits {
            d.dac.bits = bits;
        }
        if !config.encoders {
            d.encoder = None;
        }
    }
    let strategy = match &config.strategy {
        Some(s) => s.clone(),
        None => Strategy::default_for(
            &model.base_parameter_names(),
            &influences_from_model(&model, config.seed),
            config.duration,
        )?,
    };
    let mut controller = SlotineLi::new(model.clone(), config.gains, initial)?
        .with_strategy(strategy)?
        .with_hold_lead(config.hold_lead)?;
    if let Some(v) = config.coulomb_smoothing {
        controller = controller.with_coulomb_smoothing(v)?;
    }
    // The prediction's drive model: with a composite adaptation, on drives, with at least one of its parts.
    let drive_model =
        config.composite.is_some() && !config.ideal_actuators && (config.predict_dac || config.predict_current_lag);
    if let Some(c) = config.composite {
        controller = controller.with_composite(c)?.with_prediction_record()?;
        if drive_model {
            controller = controller.with_prediction_drives(drives.joints.map(|d| PredictionDrive {
                torque_per_ampere: d.torque_per_ampere(),
                dac_step: if config.predict_dac { d.dac.step() } else { 0.0 },
                dac_bits: d.dac.bits,
                current_limit: if config.predict_dac { d.current_limit } else { f64::INFINITY },
                time_constant: if config.predict_current_lag { 1.0 / d.current_loop_bandwidth() } else { 0.0 },
            }))?;
        }
    }
    let (velocity, noise, currents) = match config.sensing {
        Sensing::Ideal => (config.velocity, None, None),
        Sensing::Encoder(e) => {
            controller = controller.with_encoder_estimation(e.estimation, config.sample_period)?;
            // Measured currents feed the prediction's drive model, where there is one.
            let currents = match e.current_noise {
                Some(sigma) if drive_model => {
                    controller = controller.with_current_feedback()?;
                    Some(MeasurementNoise { deviation: [sigma; N], seed: e.noise_seed.wrapping_add(1) })
                }
                _ => None,
            };
            // The measurement's velocity is the plain difference of the counts, which the controller ignores.
            let deviation = match e.position_noise {
                NoiseLevel::Absolute(level) => [level; N],
                NoiseLevel::Counts(counts) => std::array::from_fn(|j| {
                    if config.ideal_actuators {
                        0.0
                    } else {
                        counts * drives.joints[j].position_resolution().unwrap_or(0.0)
                    }
                }),
            };
            let noise =
                deviation.iter().any(|d| *d > 0.0).then_some(MeasurementNoise { deviation, seed: e.noise_seed });
            (VelocityMeasurement::FilteredDifference { cutoff: f64::INFINITY }, noise, currents)
        }
    };
    let actuation = if config.ideal_actuators { Actuation::Ideal } else { Actuation::Drives(drives) };
    let sim = Simulation::new(model.clone(), truth, actuation, config.sample_period)?
        .with_velocity_measurement(velocity)
        .with_position_noise(noise)
        .with_current_measurement(currents)
        .with_coulomb_friction(config.coulomb_friction)
        .with_budget(config.budget);
    let mut observer = InformationObserver::new(truth, initial, controller.gains().gamma_inverse);
    let mut observed = Observed { controller: &mut controller, observer: &mut observer };
    let log = sim.run_with_progress(&mut observed, &trajectory, config.duration, progress)?;
    let estimated = log.final_estimates().map(<[f64]>::to_vec).unwrap_or_default();
    let mut parameters = parameter_rows(&model, &truth, &estimated, &trajectory, config.duration);
    let least_squares = config.composite.filter(|c| matches!(c.gain, symdyn_control::CompositeGain::LeastSquares(_)));
    let (mut weakest_directions, mut residual_rms) = (Vec::new(), 0.0);
    if let Some(c) = least_squares {
        let info = observer.information(c.filter_time_constant, config.sample_period);
        for (i, row) in parameters.iter_mut().enumerate() {
            row.bias = Some(BiasParts {
                prior: info.prior[i],
                residual: info.residual[i],
                tracking: info.tracking[i],
                standard_error: info.standard_error[i],
            });
        }
        let scale: [f64; B] = std::array::from_fn(|i| {
            let s = parameters[i].judged_scale;
            if s.is_finite() && s > 0.0 { s } else { 1.0 }
        });
        let names = model.base_parameter_names();
        weakest_directions = info
            .weakest_directions(&scale, 3)
            .into_iter()
            .map(|d| WeakDirection {
                eigenvalue: d.eigenvalue,
                components: names.iter().copied().zip(d.vector).collect(),
            })
            .collect();
        residual_rms = info.residual_rms;
    }
    let drive_peak_torque = drives.joints.map(|d| d.peak_torque());
    let mut peak_torque_use = [0.0_f64; N];
    let mut final_tracking_error = [0.0_f64; N];
    let tail = 0.9 * log.simulated_seconds();
    for s in &log.samples {
        for j in 0..N {
            peak_torque_use[j] = peak_torque_use[j].max(s.torque[j].abs() / drive_peak_torque[j]);
            if s.t >= tail {
                final_tracking_error[j] = final_tracking_error[j].max((s.q_ref[j] - s.q[j]).abs());
            }
        }
    }
    Ok(ConvergenceReport {
        robot: model.name(),
        parameters,
        max_tracking_error: log.max_tracking_error(),
        final_tracking_error,
        saturated_samples: log.saturated_samples(),
        simulated_seconds: log.simulated_seconds(),
        sensing: config.sensing.name(),
        drive_peak_torque,
        peak_torque_use,
        log,
        weakest_directions,
        residual_rms,
    })
}
