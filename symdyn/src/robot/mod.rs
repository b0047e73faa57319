//! Robot descriptions: a serial chain of joints, each with its geometry, the inertia of the link it moves, its drive
//! and its limits.
//!
//! A [`Robot`] is immutable once built. It comes from a TOML description ([`Robot::from_toml_str`], format in
//! [`toml_format`]), from a URDF file ([`urdf`]), or is assembled in code. Every tool of symdyn takes a robot from here.
//!
//! Frames. Joint `i` (1-based in names, 0-based in code) moves link `i`; the link's inertial parameters are expressed
//! in the *link frame*:
//! - standard DH: frame `i` at the distal end of link `i`, `T(i-1 → i) = Rz(θ) Tz(d) Tx(a) Rx(α)`, joint `i` acts
//!   along `z(i-1)`;
//! - modified DH (Craig): frame `i` on joint axis `i`, `T(i-1 → i) = Rx(α) Tx(a) Rz(θ) Tz(d)`;
//! - general (URDF): `T(i-1 → i) = origin · motion(q)` about or along a unit axis given in frame `i`.
//!
//! For a revolute joint `θ = q + θ_offset`; for a prismatic one `d = q + d_offset`.

pub mod inertia;
pub mod lock;
pub mod params;
pub mod sampling;
pub mod toml_format;
pub mod urdf;
mod urdf_prefilter;
pub mod validate;

pub use crate::kinematics::Transform;
pub use inertia::StandardInertia;
pub use params::{ParameterKind, ParameterLayout, StandardParameter};
pub use validate::Warning;

use std::path::Path;

/// The standard parameter names of one link, in Khalil's order (about the link-frame origin, link-frame axes).
pub const INERTIAL_NAMES: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];

/// A geometric entry of a description: a number, possibly carrying a symbol name.
///
/// A named length (`a2 = 0.4318`) stays a symbol in the derived expressions and is evaluated with its value. A named
/// angle is shown by name in descriptions but enters the model by its value (its sine and cosine are constants).
#[derive(Debug, Clone, PartialEq)]
pub struct Geom {
    /// The numeric value (m or rad).
    pub value: f64,
    /// The symbol name, if the entry is symbolic.
    pub symbol: Option<String>,
}

impl Geom {
    /// A plain number.
    pub fn num(value: f64) -> Self {
        Geom { value, symbol: None }
    }
    /// A named symbol with its value.
    pub fn sym(name: &str, value: f64) -> Self {
        Geom { value, symbol: Some(name.to_string()) }
    }
    /// True when the entry is the number zero (a named symbol is never zero structurally).
    pub fn is_zero(&self) -> bool {
        self.symbol.is_none() && self.value == 0.0
    }
}

/// The kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis; q in rad.
    Revolute,
    /// Translation along the joint axis; q in m.
    Prismatic,
}

/// Which Denavit–Hartenberg convention a DH joint uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Classic (distal) DH: `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    Standard,
    /// Modified (proximal, Craig/Khalil) DH: `Rx(α) Tx(a) Rz(θ) Tz(d)`.
    Modified,
}

/// The largest magnitude a number of a description may have. Far beyond any physical robot (a mass of 10³⁰ kg, a
/// length of 10³⁰ m), and small enough that the products the model forms (a mass times lengths squared times
/// velocities squared, summed over a chain) stay finite: a number beyond it is an error naming its place, not a
/// model that evaluates to infinity.
pub const MAX_MAGNITUDE: f64 = 1e30;

/// Whether `x` is a usable number of a description: finite and within [`MAX_MAGNITUDE`].
pub fn is_usable_number(x: f64) -> bool {
    x.is_finite() && x.abs() <= MAX_MAGNITUDE
}

/// The geometry of one joint: where its frame sits relative to the previous link frame and how it moves.
#[derive(Debug, Clone, PartialEq)]
pub enum JointGeometry {
    /// A Denavit–Hartenberg row. The joint variable adds to `theta` (revolute) or `d` (prismatic).
    Dh {
        /// Standard or modified convention.
        convention: DhConvention,
        /// Link length a (m).
        a: Geom,
        /// Link twist α (rad).
        alpha: Geom,
        /// Link offset d (m); the offset of q for a prismatic joint.
        d: Geom,
        /// Joint angle θ (rad); the offset of q for a revolute joint.
        theta: Geom,
    },
    /// A general frame (URDF): `T(i-1 → i) = origin · motion(q)`, the motion about or along `axis` (unit vector in
    /// the joint's own frame).
    Frame {
        /// Fixed transform from the previous link frame to the joint frame at q = 0.
        origin: Transform,
        /// Unit joint axis in the joint frame.
        axis: [f64; 3],
    },
}

impl JointGeometry {
    /// A DH row with plain numeric entries (no symbol names): link length `a` (m), twist `alpha` (rad), offset `d`
    /// (m) and angle `theta` (rad), in the given convention.
    pub fn dh(convention: DhConvention, a: f64, alpha: f64, d: f64, theta: f64) -> JointGeometry {
        JointGeometry::Dh {
            convention,
            a: Geom::num(a),
            alpha: Geom::num(alpha),
            d: Geom::num(d),
            theta: Geom::num(theta),
        }
    }
}

/// The drive of one joint, reflected to the joint side.
///
/// Its torque is `Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo`; an asymmetric Coulomb friction `(c₊, c₋)` is represented as
/// `Fc = (c₊ − c₋)/2` and its mean `(c₊ + c₋)/2` added to the offset `Fo`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Drive {
    /// Armature inertia `Ia = ν² θ_r` (kg m² or kg).
    pub armature: f64,
    /// Viscous friction coefficient `Fv`.
    pub viscous: f64,
    /// Coulomb friction magnitude `Fc`.
    pub coulomb: f64,
    /// Constant torque offset `Fo` (includes the asymmetric part of Coulomb friction).
    pub offset: f64,
    /// Rotor inertia θ_r, when the file gives it (kept for the motor models of the simulator).
    pub rotor_inertia: Option<f64>,
    /// Gear ratio ν (motor velocity / joint velocity), when the file gives it.
    pub gear_ratio: Option<f64>,
}

/// Limits of a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower and upper position (rad or m).
    pub position: (f64, f64),
    /// Maximum absolute velocity.
    pub velocity: f64,
    /// Maximum absolute acceleration, if known.
    pub acceleration: Option<f64>,
}

/// One joint with the link it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (from the file, or `q1`, `q2`, …).
    pub name: String,
    /// Name of the link the joint moves.
    pub link_name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Frame placement and motion.
    pub geometry: JointGeometry,
    /// The 10 standard inertial parameters of the link, in its link frame.
    pub inertia: StandardInertia,
    /// Drive terms reflected to the joint.
    pub drive: Drive,
    /// Position, velocity, acceleration limits.
    pub limits: Limits,
}

/// Which drive terms the model carries as standard parameters (the same set for every joint).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DriveTerms {
    /// Armature `Ia` on the diagonal of the inertia matrix.
    pub armature: bool,
    /// Viscous friction `Fv q̇`.
    pub viscous: bool,
    /// Coulomb friction `Fc sign(q̇)`.
    pub coulomb: bool,
    /// Constant offset `Fo`.
    pub offset: bool,
}

impl DriveTerms {
    /// No drive terms: the rigid-body model only.
    pub const NONE: DriveTerms = DriveTerms { armature: false, viscous: false, coulomb: false, offset: false };
    /// Armature, viscous and Coulomb friction.
    pub const DEFAULT: DriveTerms = DriveTerms { armature: true, viscous: true, coulomb: true, offset: false };
}

/// A serial robot arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Robot name.
    pub name: String,
    /// Joints from the base outwards.
    pub joints: Vec<Joint>,
    /// Gravity vector in the base frame (m/s²); entries may be named symbols (`g_z`).
    pub gravity: [Geom; 3],
    /// The drive terms present in the model's parameter vector.
    pub drive_terms: DriveTerms,
    /// The tip (tool) frame in the last link frame: `x_last = rotation · x_tip + translation`. Identity by default;
    /// a TOML description sets it with `tool = { xyz, rpy }`, a URDF import with the fixed transform from the last
    /// movable joint's child link to the tip link. The generated `tip_pose`, `tip_jacobian` and
    /// `tip_jacobian_dot_qd` and the numeric [`tip_frame`](crate::kinematics::frames::tip_frame) are of this frame.
    pub tool: Transform,
}

impl Robot {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The layout of the standard parameter vector: 10 inertial parameters per link, then the drive terms.
    pub fn parameter_layout(&self) -> ParameterLayout {
        ParameterLayout::new(self)
    }

    /// The standard parameter values of this description, in the order of [`Robot::parameter_layout`].
    pub fn standard_parameter_values(&self) -> Vec<f64> {
        self.parameter_layout().values(self)
    }

    /// A copy with every drive term removed (the rigid-body model).
    pub fn without_drives(&self) -> Robot {
        Robot { drive_terms: DriveTerms::NONE, ..self.clone() }
    }

    /// Parses a TOML description; `origin` names the file in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<(Robot, Vec<Warning>), DescriptionError> {
        toml_format::parse(text, origin)
    }

    /// Loads a robot by name from the built-in descriptions (`puma560`, …) or from a `.toml` / `.urdf` path.
    /// URDF files take `base` and `tip` link names (defaults: the root and the only leaf); links off the chain get
    /// the default treatment of [`urdf::UrdfOptions`]. The same as [`Robot::load_with`] with only `base` and `tip`
    /// set.
    pub fn load(spec: &str, base: Option<&str>, tip: Option<&str>) -> Result<(Robot, Vec<Warning>), DescriptionError> {
        let options =
            urdf::UrdfOptions { base: base.map(str::to_string), tip: tip.map(str::to_string), ..Default::default() };
        Robot::load_with(spec, &options)
    }

    /// Loads a robot by name from the built-in descriptions or from a `.toml` / `.urdf` path, a URDF file with the
    /// given import options (chain ends, treatment of the joints off the chain, lock positions; see [`urdf`]).
    ///
    /// The options apply to URDF descriptions only: a TOML description has no tree to choose from and ignores them
    /// (see [`Robot::is_urdf_spec`] to check first).
    pub fn load_with(spec: &str, options: &urdf::UrdfOptions) -> Result<(Robot, Vec<Warning>), DescriptionError> {
        let (text, origin, is_urdf) = if let Some(builtin) = robots::get(spec) {
            (builtin.text.to_string(), builtin.file_name.to_string(), builtin.file_name.ends_with(".urdf"))
        } else {
            let path = Path::new(spec);
            if !path.exists() {
                return Err(DescriptionError::NotFound {
                    spec: spec.to_string(),
                    builtin: robots::names().iter().map(|s| s.to_string()).collect(),
                    suggestion: suggest(spec),
                });
            }
            let text = std::fs::read_to_string(path)
                .map_err(|e| DescriptionError::Io { file: spec.to_string(), message: e.to_string() })?;
            (text, spec.to_string(), Robot::is_urdf_spec(spec))
        };
        if is_urdf { urdf::from_urdf_str(&text, &origin, options) } else { toml_format::parse(&text, &origin) }
    }

    /// True when `spec`, as given to [`Robot::load_with`], names a URDF description: a built-in one, a path whose
    /// extension is `.urdf` (any case), or a path with another extension than `.toml` (`.xml`, `.xacro`, none)
    /// whose text starts with `<` (after white space and a byte-order mark; only the first kilobyte is read).
    pub fn is_urdf_spec(spec: &str) -> bool {
        match robots::get(spec) {
            Some(builtin) => builtin.file_name.ends_with(".urdf"),
            None => {
                let extension = Path::new(spec).extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
                match extension.as_deref() {
                    Some("urdf") => true,
                    Some("toml") => false,
                    _ => starts_like_xml(Path::new(spec)),
                }
            }
        }
    }
}

/// The built-in robot or the existing description file that `spec`, which is neither, probably means: the same name
/// in another case, a built-in's file name (`scara.toml`), the path of a `.toml` or `.urdf` file without its
/// extension, or a built-in name at most two edits away (`pumma560`).
fn suggest(spec: &str) -> Option<String> {
    let lower = spec.to_ascii_lowercase();
    let names = robots::names();
    if let Some(name) = names.iter().find(|n| n.eq_ignore_ascii_case(spec)) {
        return Some(name.to_string());
    }
    if let Some(builtin) = robots::ALL.iter().find(|r| r.file_name.eq_ignore_ascii_case(&lower)) {
        return Some(builtin.name.to_string());
    }
    for extension in ["toml", "urdf"] {
        let with = format!("{spec}.{extension}");
        if Path::new(&with).is_file() {
            return Some(with);
        }
    }
    let distance = |a: &str, b: &str| -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut previous = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let substitution = previous + usize::from(ca != *cb);
                previous = row[j + 1];
                row[j + 1] = substitution.min(row[j] + 1).min(previous + 1);
            }
        }
        row[b.len()]
    };
    names
        .iter()
        .map(|n| (distance(&lower, n), n))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n.to_string())
}

/// Whether the file at `path` starts like an XML document: its first character that is not white space or a
/// byte-order mark is `<`. False when it cannot be read.
fn starts_like_xml(path: &Path) -> bool {
    use std::io::Read;
    let mut head = Vec::with_capacity(1024);
    let read = std::fs::File::open(path).and_then(|f| f.take(1024).read_to_end(&mut head));
    if read.is_err() {
        return false;
    }
    let head = head.strip_prefix("\u{feff}".as_bytes()).unwrap_or(&head);
    head.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'<')
}

/// Everything that can be wrong with a robot description. Each variant names the file and, where it applies, the
/// joint (or link) and the field at fault.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum DescriptionError {
    /// The robot is neither a built-in name nor an existing file.
    #[error(
        "no robot `{spec}`: not a built-in description ({}) and no such file{}",
        builtin.join(", "),
        suggestion.as_ref().map_or_else(String::new, |s| format!("; did you mean `{s}`?"))
    )]
    NotFound {
        /// What the user asked for.
        spec: String,
        /// The built-in names.
        builtin: Vec<String>,
        /// The built-in name or the existing file the user probably meant (another case, the built-in's file name,
        /// a typo of one or two letters).
        suggestion: Option<String>,
    },
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// File name.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The TOML text is malformed or does not follow the schema (unknown field, wrong type, …).
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A field has a value that is not allowed.
    #[error("{file}: joint {joint} (`{joint_name}`), field `{field}`: {message}")]
    InvalidField {
        /// File name.
        file: String,
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        joint_name: String,
        /// Field path, e.g. `link.mass`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A robot-level field has a value that is not allowed.
    #[error("{file}: field `{field}`: {message}")]
    InvalidRobotField {
        /// File name.
        file: String,
        /// Field name.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A URDF problem: malformed XML, an unsupported joint type, a chain that does not reach the tip, …
    #[error("{file}: {message}")]
    Urdf {
        /// File name.
        file: String,
        /// What is wrong, naming the joint or link.
        message: String,
    },
}
