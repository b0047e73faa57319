//! Joint drives: a DC motor with gear, an analog PI current loop with amplifier saturation, a D/A converter for the
//! current set point, a motor current limit, an encoder and an optional sensor lag; a sizing rule; a TOML file format.
//!
//! # How the drive is split between the model and this module
//!
//! The paper's drive equations (PAPER-NOTES §3, "Drives") are
//!
//! ```text
//! Σ_j D_ij q̈_j + Σ_jk D_ijk q̇_j q̇_k + D_i + ν_i² θ_ri q̈_i + (ν_i² f_ri + f_gear,i) q̇_i = ν_i c_2i i_ri
//! L_ri di_ri/dt + R_ri i_ri = u_i − c_1i ν_i q̇_i
//! ```
//!
//! The *mechanical* drive terms — the rotor inertia `ν² θ_r` and the friction — are already base parameters of the
//! generated model (`IAj`, `FVj`, `FCj`, `FOj`), so the plant's first equation is the model's forward dynamics with
//! the true parameters and the joint torque `ν c₂ i`. A [`Drive`] holds only what the model does not: the electrical
//! motor (`L`, `R`, `c₁`, `c₂`), the gear ratio `ν` (motor angle per joint angle, or per metre for a sliding
//! joint; negative when the motor turns the other way), the current loop, the D/A converter, the current limit and
//! the position sensor.
//!
//! # The signal path of one joint
//!
//! ```text
//! τ command ─► i* = τ/(ν c₂) ─► D/A (quantize, saturate) ─► current limit ─► PI current loop ─► amplifier (±U) ─► motor
//! ```
//!
//! The PI loop is analog: `u = sat_U(K_P e + x + K_E q̇)`, `ẋ = K_I e` with `e = i* − i` and an optional back-emf
//! feed-forward `K_E` ([`CurrentLoop::back_emf_feedforward`], 0 by default). Its integrator is an op-amp whose
//! output cannot pass the rails, so `x` stops integrating outward once `|x| ≥ U` (this is also the loop's
//! anti-windup). The current limit clamps the set point after the D/A converter, as a drive's current-limit stage
//! does.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

/// What is wrong with drive data, naming the joint (0-based index, shown as `q1`, `q2`, …) and the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    /// A quantity that must be a positive finite number is not.
    #[error("drive of q{}: `{parameter}` must be a positive finite number, got {value}", .joint + 1)]
    NotPositive {
        /// 0-based joint index.
        joint: usize,
        /// The field, e.g. `motor.resistance`.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A quantity that must be a finite number ≥ 0 is not.
    #[error("drive of q{}: `{parameter}` must be a finite number ≥ 0, got {value}", .joint + 1)]
    Negative {
        /// 0-based joint index.
        joint: usize,
        /// The field, e.g. `current_loop.ki`.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// The gear ratio is zero or not finite.
    #[error("drive of q{}: `gear` must be a finite nonzero number, got {value}", .joint + 1)]
    BadGear {
        /// 0-based joint index.
        joint: usize,
        /// The value given.
        value: f64,
    },
    /// The D/A converter's resolution is outside 1…31 bits.
    #[error("drive of q{}: `dac.bits` must be 1…31, got {bits}", .joint + 1)]
    BadBits {
        /// 0-based joint index.
        joint: usize,
        /// The value given.
        bits: u32,
    },
    /// The encoder has zero counts per revolution.
    #[error("drive of q{}: `encoder.counts_per_revolution` must be at least 1", .joint + 1)]
    BadEncoder {
        /// 0-based joint index.
        joint: usize,
    },
    /// A drive file entry lacks a field and has no `sized_for` rule to take it from.
    #[error("{file}: joint {} (q{}): `{field}` is missing and there is no `sized_for` to derive it", .joint + 1, .joint + 1)]
    Missing {
        /// File name.
        file: String,
        /// 0-based joint index.
        joint: usize,
        /// The missing field.
        field: &'static str,
    },
    /// A drive file's `encoder` is a word other than `"exact"`.
    #[error("{file}: joint {} (q{}): `encoder` must be a table or \"exact\", got \"{word}\"", .joint + 1, .joint + 1)]
    BadEncoderWord {
        /// File name.
        file: String,
        /// 0-based joint index.
        joint: usize,
        /// The word given.
        word: String,
    },
    /// A drive file has the wrong number of `[[joint]]` entries for the robot.
    #[error("{file}: {got} [[joint]] entries, the robot has {want} joints")]
    JointCount {
        /// File name.
        file: String,
        /// Entries in the file.
        got: usize,
        /// Joints of the robot.
        want: usize,
    },
    /// A drive file is not valid TOML or does not follow the format (the message has line and column).
    #[error("{file}: {message}")]
    Parse {
        /// File name.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// A drive file cannot be read or written.
    #[error("{file}: {message}")]
    Io {
        /// File name.
        file: String,
        /// The system's message.
        message: String,
    },
}

/// The electrical part of a DC motor (SI units, motor side).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcMotor {
    /// Armature inductance `L` (H).
    pub inductance: f64,
    /// Armature resistance `R` (Ω).
    pub resistance: f64,
    /// Back-emf constant `c₁` (V s/rad).
    pub back_emf_constant: f64,
    /// Torque constant `c₂` (N m/A); equal to `c₁` in SI units for an ideal motor.
    pub torque_constant: f64,
}

impl DcMotor {
    /// The electrical time constant `L/R` (s).
    pub fn electrical_time_constant(&self) -> f64 {
        self.inductance / self.resistance
    }
}

/// The analog PI current controller and its amplifier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentLoop {
    /// Proportional gain `K_P` (V/A).
    pub kp: f64,
    /// Integral gain `K_I` (V/(A s)).
    pub ki: f64,
    /// Amplifier (and op-amp) output limit `U` (V): the motor voltage stays within `±U`.
    pub voltage_limit: f64,
    /// Back-emf feed-forward `K_E` (V per joint rad/s or m/s): `K_E q̇` is added to the PI output before the
    /// amplifier limit; `c₁ ν` cancels the back-emf ([`Drive::with_back_emf_feedforward`]), 0 (the default, as in the
    /// paper's drives) adds nothing. Without it the integrator has to follow the back-emf, so the current lags the
    /// set point by `c₁ ν q̈ / K_I` whenever the joint accelerates: the drive delivers `ν² c₁ c₂ / K_I · q̈` less
    /// torque than commanded, an apparent extra armature inertia that an identification from commanded torques
    /// takes for part of the robot.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub back_emf_feedforward: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl CurrentLoop {
    /// The PI loop designed for `motor` with closed-loop bandwidth `bandwidth` (rad/s): `K_I/K_P = R/L` cancels the
    /// electrical pole, so that (back-emf aside) `i/i* = ω_c/(s + ω_c)` with `ω_c = K_P/L`.
    pub fn designed_for(motor: &DcMotor, bandwidth: f64, voltage_limit: f64) -> Self {
        let kp = bandwidth * motor.inductance;
        Self { kp, ki: kp * motor.resistance / motor.inductance, voltage_limit, back_emf_feedforward: 0.0 }
    }

    /// The amplifier voltage and whether it saturates, for current error `e` and integrator state `x`, without
    /// the back-emf feed-forward (or at rest).
    #[inline]
    pub fn output(&self, error: f64, integrator: f64) -> (f64, bool) {
        self.voltage(error, integrator, 0.0)
    }

    /// The amplifier voltage and whether it saturates, for current error `e`, integrator state `x` and joint
    /// velocity `q̇`: `sat_U(K_P e + x + K_E q̇)`.
    #[inline]
    pub fn voltage(&self, error: f64, integrator: f64, joint_velocity: f64) -> (f64, bool) {
        let v = self.kp * error + integrator + self.back_emf_feedforward * joint_velocity;
        if v > self.voltage_limit {
            (self.voltage_limit, true)
        } else if v < -self.voltage_limit {
            (-self.voltage_limit, true)
        } else {
            (v, false)
        }
    }

    /// The integrator's rate `ẋ = K_I e`, zero when the integrating op-amp sits at a rail and `e` pushes outward.
    #[inline]
    pub fn integrator_rate(&self, error: f64, integrator: f64) -> f64 {
        if (integrator >= self.voltage_limit && error > 0.0) || (integrator <= -self.voltage_limit && error < 0.0) {
            0.0
        } else {
            self.ki * error
        }
    }
}

/// A bipolar D/A converter for the current set point, scaled in amperes: codes `−2^(bits−1) … 2^(bits−1) − 1`, one
/// step (LSB) `2·full_scale / 2^bits`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DaConverter {
    /// Resolution in bits (1…31).
    pub bits: u32,
    /// Full scale (A): the output range is about `±full_scale`.
    pub full_scale: f64,
}

impl DaConverter {
    /// One quantization step (A).
    pub fn step(&self) -> f64 {
        2.0 * self.full_scale / (1u64 << self.bits) as f64
    }

    /// The converter's output for the set point `x` (rounded to the nearest code) and whether `x` was beyond the
    /// code range (saturation).
    pub fn convert(&self, x: f64) -> (f64, bool) {
        symdyn_control::slotine_li::drive_model::dac_output(x, self.step(), self.bits)
    }
}

/// An incremental encoder on the motor shaft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Encoder {
    /// Counts per motor revolution (after quadrature decoding).
    pub counts_per_revolution: u32,
}

/// One joint's drive: motor, gear, current loop, D/A converter, current limit and position sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Gear ratio `ν`: motor radians per joint radian (per metre for a sliding joint); may be negative.
    pub gear: f64,
    /// The motor's electrical data.
    pub motor: DcMotor,
    /// The analog PI current loop.
    pub current_loop: CurrentLoop,
    /// The D/A converter of the current set point.
    pub dac: DaConverter,
    /// The motor current limit (A): the set point is clamped to `±current_limit` after the D/A converter.
    pub current_limit: f64,
    /// The encoder; `None` for an exact position sensor.
    pub encoder: Option<Encoder>,
    /// First-order lag of the position (and velocity) sensor (s); `None` for none.
    pub sensor_time_constant: Option<f64>,
}

/// The sizing rule's motor speed at the joint's peak velocity (rad/s, ≈ 2900 rpm), used by [`Drive::default_gear`].
pub const SIZING_MOTOR_SPEED: f64 = 300.0;
/// The sizing rule's current-loop bandwidth: 1 kHz, in rad/s.
pub const SIZING_CURRENT_BANDWIDTH: f64 = 2.0 * std::f64::consts::PI * 1000.0;
/// The sizing rule's electrical time constant `L/R` (s).
pub const SIZING_ELECTRICAL_TIME_CONSTANT: f64 = 1e-3;
/// The sizing rule's torque margin: the current limit gives this multiple of the stated peak torque.
pub const SIZING_TORQUE_MARGIN: f64 = 1.5;
/// The sizing rule's D/A full scale as a multiple of the current limit.
pub const SIZING_DAC_MARGIN: f64 = 1.25;
/// The sizing rule's D/A resolution (bits).
pub const SIZING_DAC_BITS: u32 = 12;
/// The sizing rule's encoder counts per motor revolution (1024 lines, quadrature).
pub const SIZING_ENCODER_COUNTS: u32 = 4096;
/// [`Drives::sized_for_motion`]'s floor: every joint can reach this fraction of its velocity limit…
pub const SIZING_FLOOR_SPEED_FRACTION: f64 = 0.25;
/// … in this time (s).
pub const SIZING_FLOOR_RAMP_TIME: f64 = 0.1;

impl Drive {
    /// A plausible drive for a joint that needs `peak_torque` (N m or N, joint side) at up to `peak_velocity`
    /// (rad/s or m/s) through gear `gear` — for robots whose description gives at most the gear and rotor inertia.
    ///
    /// The rule, with motor speed `ω = |ν|·v_peak` and motor torque `T = τ_peak/|ν|`:
    /// - supply voltage `U` by peak power `P = T·ω`: 24 V up to 100 W, 48 V up to 1 kW, 300 V above;
    /// - `c₁ = c₂ = 0.6·U/ω` (SI): the back-emf at peak speed takes 60 % of `U`;
    /// - current limit `I = 1.5·T/c₂` ([`SIZING_TORQUE_MARGIN`]);
    /// - `R = 0.3·U/I`, so `R·I + c₁·ω = 0.9·U` leaves 10 % of the voltage for the current loop's dynamics;
    /// - `L = R · 1 ms` ([`SIZING_ELECTRICAL_TIME_CONSTANT`]);
    /// - PI current loop by [`CurrentLoop::designed_for`] with 1 kHz bandwidth, amplifier limit `U`;
    /// - D/A: 12 bits, full scale `1.25·I`; encoder: 4096 counts per motor revolution; no sensor lag.
    pub fn sized_for(peak_torque: f64, peak_velocity: f64, gear: f64) -> Result<Drive, DriveError> {
        Self::sized_for_joint(0, peak_torque, peak_velocity, gear)
    }

    /// [`Drive::sized_for`] for joint `joint` (the index only names the joint in errors).
    pub fn sized_for_joint(joint: usize, peak_torque: f64, peak_velocity: f64, gear: f64) -> Result<Drive, DriveError> {
        positive(joint, "sized_for.peak_torque", peak_torque)?;
        positive(joint, "sized_for.peak_velocity", peak_velocity)?;
        if !gear.is_finite() || gear == 0.0 {
            return Err(DriveError::BadGear { joint, value: gear });
        }
        let omega = gear.abs() * peak_velocity;
        let motor_torque = peak_torque / gear.abs();
        let power = motor_torque * omega;
        let voltage = if power <= 100.0 {
            24.0
        } else if power <= 1000.0 {
            48.0
        } else {
            300.0
        };
        let k = 0.6 * voltage / omega;
        let current_limit = SIZING_TORQUE_MARGIN * motor_torque / k;
        let resistance = 0.3 * voltage / current_limit;
        let motor = DcMotor {
            inductance: resistance * SIZING_ELECTRICAL_TIME_CONSTANT,
            resistance,
            back_emf_constant: k,
            torque_constant: k,
        };
        let drive = Drive {
            gear,
            motor,
            current_loop: CurrentLoop::designed_for(&motor, SIZING_CURRENT_BANDWIDTH, voltage),
            dac: DaConverter { bits: SIZING_DAC_BITS, full_scale: SIZING_DAC_MARGIN * current_limit },
            current_limit,
            encoder: Some(Encoder { counts_per_revolution: SIZING_ENCODER_COUNTS }),
            sensor_time_constant: None,
        };
        drive.validate(joint)?;
        Ok(drive)
    }

    /// The sizing rule's gear for a joint whose peak velocity is `peak_velocity`: the motor then turns at
    /// [`SIZING_MOTOR_SPEED`] (e.g. 100 for 3 rad/s; 600 rad/m, a 10 mm ball screw, for 0.5 m/s).
    pub fn default_gear(peak_velocity: f64) -> f64 {
        SIZING_MOTOR_SPEED / peak_velocity
    }

    /// Checks every field, naming joint `joint` in the error.
    pub fn validate(&self, joint: usize) -> Result<(), DriveError> {
        if !self.gear.is_finite() || self.gear == 0.0 {
            return Err(DriveError::BadGear { joint, value: self.gear });
        }
        positive(joint, "motor.inductance", self.motor.inductance)?;
        positive(joint, "motor.resistance", self.motor.resistance)?;
        positive(joint, "motor.back_emf_constant", self.motor.back_emf_constant)?;
        positive(joint, "motor.torque_constant", self.motor.torque_constant)?;
        positive(joint, "current_loop.kp", self.current_loop.kp)?;
        nonnegative(joint, "current_loop.ki", self.current_loop.ki)?;
        positive(joint, "current_loop.voltage_limit", self.current_loop.voltage_limit)?;
        if !(1..=31).contains(&self.dac.bits) {
            return Err(DriveError::BadBits { joint, bits: self.dac.bits });
        }
        positive(joint, "dac.full_scale", self.dac.full_scale)?;
        positive(joint, "current_limit", self.current_limit)?;
        if let Some(e) = self.encoder
            && e.counts_per_revolution == 0
        {
            return Err(DriveError::BadEncoder { joint });
        }
        if let Some(t) = self.sensor_time_constant {
            positive(joint, "sensor_time_constant", t)?;
        }
        Ok(())
    }

    /// Joint torque per ampere of motor current, `ν c₂`.
    pub fn torque_per_ampere(&self) -> f64 {
        self.gear * self.motor.torque_constant
    }

    /// The current set point for joint torque `torque`: `τ/(ν c₂)`.
    pub fn current_command(&self, torque: f64) -> f64 {
        torque / self.torque_per_ampere()
    }

    /// The set point reaching the current loop for the command `current` (A): D/A converted, then clamped to the
    /// current limit; with the D/A saturation flag and the current-limit flag.
    pub fn set_point(&self, current: f64) -> (f64, bool, bool) {
        let (converted, dac_saturated) = self.dac.convert(current);
        let applied = converted.clamp(-self.current_limit, self.current_limit);
        (applied, dac_saturated, applied != converted)
    }

    /// The encoder's joint-side resolution (rad or m per count), `2π/(counts·|ν|)`; `None` for an exact sensor.
    pub fn position_resolution(&self) -> Option<f64> {
        self.encoder.map(|e| 2.0 * std::f64::consts::PI / (e.counts_per_revolution as f64 * self.gear.abs()))
    }

    /// The measured joint position for sensor output `q`: rounded to the nearest encoder count.
    pub fn quantize_position(&self, q: f64) -> f64 {
        match self.position_resolution() {
            Some(r) => (q / r).round() * r,
            None => q,
        }
    }

    /// The closed current loop's bandwidth `K_P/L` (rad/s), exact for the pole-cancelling design of
    /// [`CurrentLoop::designed_for`] with the back-emf neglected.
    pub fn current_loop_bandwidth(&self) -> f64 {
        self.current_loop.kp / self.motor.inductance
    }

    /// The drive with full back-emf feed-forward in its current loop, `K_E = c₁ ν` (see
    /// [`CurrentLoop::back_emf_feedforward`]).
    pub fn with_back_emf_feedforward(mut self) -> Drive {
        self.current_loop.back_emf_feedforward = self.motor.back_emf_constant * self.gear;
        self
    }

    /// The largest joint torque the drive delivers: the current limit times `|ν c₂|`.
    pub fn peak_torque(&self) -> f64 {
        self.current_limit * self.torque_per_ampere().abs()
    }
}

fn positive(joint: usize, parameter: &'static str, value: f64) -> Result<(), DriveError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(DriveError::NotPositive { joint, parameter, value }) }
}

fn nonnegative(joint: usize, parameter: &'static str, value: f64) -> Result<(), DriveError> {
    if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(DriveError::Negative { joint, parameter, value }) }
}

/// The drives of all `N` joints, with the TOML drive file format.
///
/// # The drive file
///
/// One `[[joint]]` table per joint, in joint order, SI units. Either every table is given, or `sized_for` derives
/// the drive by [`Drive::sized_for`] and any table given overrides the derived one:
///
/// ```toml
/// [[joint]]
/// gear = 100.0                     # ν: motor rad per joint rad (per m for a sliding joint)
/// motor = { inductance = 0.77e-3, resistance = 0.77, back_emf_constant = 0.048, torque_constant = 0.048 }
/// current_loop = { kp = 4.84, ki = 4838.0, voltage_limit = 24.0 }
/// dac = { bits = 12, full_scale = 11.7 }
/// current_limit = 9.4
/// encoder = { counts_per_revolution = 4096 }   # or "exact" for no quantization
/// sensor_time_constant = 2e-4                  # optional first-order sensor lag (s)
///
/// [[joint]]
/// gear = 600.0
/// sized_for = { peak_torque = 2500.0, peak_velocity = 0.5 }
/// dac = { bits = 16, full_scale = 12.0 }       # overrides the rule's converter
/// ```
///
/// Without `sized_for`, a missing `encoder` means an exact sensor; with it, the rule's encoder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drives<const N: usize> {
    /// One drive per joint.
    pub joints: [Drive; N],
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DriveFile {
    joint: Vec<DriveEntry>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SizingEntry {
    peak_torque: f64,
    peak_velocity: f64,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum EncoderEntry {
    Word(String),
    Table(Encoder),
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DriveEntry {
    gear: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sized_for: Option<SizingEntry>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    motor: Option<DcMotor>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    current_loop: Option<CurrentLoop>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dac: Option<DaConverter>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    current_limit: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    encoder: Option<EncoderEntry>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sensor_time_constant: Option<f64>,
}

impl<const N: usize> Drives<N> {
    /// Every joint sized by [`Drive::sized_for`] from its peak torque, peak velocity and gear.
    pub fn sized_for(peak_torque: [f64; N], peak_velocity: [f64; N], gear: [f64; N]) -> Result<Self, DriveError> {
        let mut joints = Vec::with_capacity(N);
        for j in 0..N {
            joints.push(Drive::sized_for_joint(j, peak_torque[j], peak_velocity[j], gear[j])?);
        }
        Ok(Self { joints: joints.try_into().expect("N drives") })
    }

    /// Drives sized for a motion: joint `j`'s peak torque is the largest `|τ_j|` of the inverse dynamics (true
    /// parameters `beta`) along `trajectory` sampled every `dt` seconds, its peak velocity the larger of the model's
    /// velocity limit and the trajectory's peak `|q̇_j|`; `gear` per joint (e.g. [`Drive::default_gear`]). Then
    /// [`Drive::sized_for`]'s margin applies on top.
    ///
    /// So that a joint the motion hardly moves still gets a usable drive, its peak torque is at least what moving
    /// it alone from the start pose needs: reaching a quarter of its velocity limit in 0.1 s
    /// ([`SIZING_FLOOR_SPEED_FRACTION`], [`SIZING_FLOOR_RAMP_TIME`]), plus the holding torque there.
    pub fn sized_for_motion<M, T, const B: usize>(
        model: &M,
        beta: &[f64; B],
        trajectory: &T,
        dt: f64,
        gear: [f64; N],
    ) -> Result<Self, DriveError>
    where
        M: symdyn_model::RobotModel<N, B>,
        T: symdyn_control::Trajectory<N>,
    {
        let mut peak_torque = [0.0_f64; N];
        let mut peak_velocity = model.velocity_limits();
        let q0 = trajectory.reference(0.0).q;
        let hold = model.inverse_dynamics(&q0, &[0.0; N], &[0.0; N], beta);
        for j in 0..N {
            let v = SIZING_FLOOR_SPEED_FRACTION * peak_velocity[j];
            if !v.is_finite() {
                continue;
            }
            let mut qd = [0.0; N];
            let mut qdd = [0.0; N];
            qd[j] = v;
            qdd[j] = v / SIZING_FLOOR_RAMP_TIME;
            let tau = model.inverse_dynamics(&q0, &qd, &qdd, beta);
            let floor = (tau[j] - hold[j]).abs() + hold[j].abs();
            if floor.is_finite() {
                peak_torque[j] = floor;
            }
        }
        let duration = trajectory.duration();
        let steps = if dt.is_finite() && dt > 0.0 && duration.is_finite() && duration > 0.0 {
            (duration / dt).ceil().min(1e7) as usize
        } else {
            0
        };
        for k in 0..=steps {
            let r = trajectory.reference((k as f64 * dt).min(duration.max(0.0)));
            let tau = model.inverse_dynamics(&r.q, &r.qd, &r.qdd, beta);
            for j in 0..N {
                if tau[j].is_finite() {
                    peak_torque[j] = peak_torque[j].max(tau[j].abs());
                }
                if r.qd[j].is_finite() && (peak_velocity[j].is_nan() || peak_velocity[j] < r.qd[j].abs()) {
                    peak_velocity[j] = r.qd[j].abs();
                }
            }
        }
        Self::sized_for(peak_torque, peak_velocity, gear)
    }

    /// Checks every drive.
    pub fn validate(&self) -> Result<(), DriveError> {
        self.joints.iter().enumerate().try_for_each(|(j, d)| d.validate(j))
    }

    /// Reads a drive file's text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, DriveError> {
        let parsed: DriveFile =
            toml::from_str(text).map_err(|e| DriveError::Parse { file: file.to_string(), message: e.to_string() })?;
        if parsed.joint.len() != N {
            return Err(DriveError::JointCount { file: file.to_string(), got: parsed.joint.len(), want: N });
        }
        let mut joints = Vec::with_capacity(N);
        for (j, entry) in parsed.joint.into_iter().enumerate() {
            let missing = |field| DriveError::Missing { file: file.to_string(), joint: j, field };
            let base = match &entry.sized_for {
                Some(s) => Some(Drive::sized_for_joint(j, s.peak_torque, s.peak_velocity, entry.gear)?),
                None => None,
            };
            let encoder = match entry.encoder {
                Some(EncoderEntry::Table(e)) => Some(e),
                Some(EncoderEntry::Word(w)) if w == "exact" => None,
                Some(EncoderEntry::Word(word)) => {
                    return Err(DriveError::BadEncoderWord { file: file.to_string(), joint: j, word });
                }
                None => base.and_then(|b| b.encoder),
            };
            let drive = Drive {
                gear: entry.gear,
                motor: entry.motor.or(base.map(|b| b.motor)).ok_or_else(|| missing("motor"))?,
                current_loop: entry
                    .current_loop
                    .or(base.map(|b| b.current_loop))
                    .ok_or_else(|| missing("current_loop"))?,
                dac: entry.dac.or(base.map(|b| b.dac)).ok_or_else(|| missing("dac"))?,
                current_limit: entry
                    .current_limit
                    .or(base.map(|b| b.current_limit))
                    .ok_or_else(|| missing("current_limit"))?,
                encoder,
                sensor_time_constant: entry.sensor_time_constant,
            };
            drive.validate(j)?;
            joints.push(drive);
        }
        Ok(Self { joints: joints.try_into().expect("length checked") })
    }

    /// Reads a drive file.
    pub fn load(path: &Path) -> Result<Self, DriveError> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| DriveError::Io { file: file.clone(), message: e.to_string() })?;
        Self::from_toml_str(&text, &file)
    }

    /// The drives as a drive file, every table written out (no `sized_for`).
    pub fn to_toml_string(&self) -> String {
        let file = DriveFile {
            joint: self
                .joints
                .iter()
                .map(|d| DriveEntry {
                    gear: d.gear,
                    sized_for: None,
                    motor: Some(d.motor),
                    current_loop: Some(d.current_loop),
                    dac: Some(d.dac),
                    current_limit: Some(d.current_limit),
                    encoder: Some(match d.encoder {
                        Some(e) => EncoderEntry::Table(e),
                        None => EncoderEntry::Word("exact".to_string()),
                    }),
                    sensor_time_constant: d.sensor_time_constant,
                })
                .collect(),
        };
        let mut out = String::from("# Joint drives, one [[joint]] per joint in joint order (SI units).\n");
        let body = toml::to_string(&file).expect("drive data serialize");
        let _ = write!(out, "{body}");
        out
    }

    /// Writes the drives as a drive file.
    pub fn save(&self, path: &Path) -> Result<(), DriveError> {
        std::fs::write(path, self.to_toml_string())
            .map_err(|e| DriveError::Io { file: path.display().to_string(), message: e.to_string() })
    }
}
