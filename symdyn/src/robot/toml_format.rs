//! The TOML robot description format, read by every symdyn tool.
//!
//! ```toml
//! name = "puma560"
//! convention = "standard"          # DH convention of every joint: "standard" or "modified"
//! gravity = [0.0, 0.0, -9.81]      # base frame, m/s² (default); an entry may be { symbol = "g_z", value = -9.81 }
//! drive_terms = ["armature", "viscous", "coulomb", "offset"]   # optional; see below
//! tool = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, "pi/2"] }    # optional: the tip frame in the last link frame
//!
//! [[joint]]
//! name = "q1"                      # optional; default q1, q2, …
//! type = "revolute"                # "revolute" | "prismatic"
//! a = 0.0                          # m
//! alpha = "pi/2"                   # rad: a number or an expression k*pi/n ("pi/2", "-pi/2", "3*pi/4", "2pi/3",
//!                                  #   "pi"), a number in a string ("1.5708") or degrees ("90deg")
//! d = 0.6718                       # m; for a prismatic joint the offset added to q
//! theta = 0.0                      # rad; for a revolute joint the offset added to q (default 0)
//! position_limits = [-2.79, 2.79]  # rad or m (default ±π for revolute, ±1 m for prismatic)
//! velocity_limit = 3.0             # rad/s or m/s (default 2π rad/s, 1 m/s)
//! acceleration_limit = 10.0        # optional
//!
//! [joint.link]
//! name = "link1"                   # optional
//! mass = 0.0                       # kg, ≥ 0
//! com = [0.0, 0.0, 0.0]            # centre of mass in the link frame, m
//! inertia = { about = "com", xx = 0.0, yy = 0.35, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0 }
//!     # kg m²; tensor entries (xy = −∫xy dm, as in URDF); about = "com" (centre of mass) or "origin" (link frame)
//!
//! [joint.drive]                    # optional
//! rotor_inertia = 200e-6           # θ_r, motor side; with gear_ratio gives armature = ν² θ_r
//! gear_ratio = -62.6111            # ν = motor velocity / joint velocity (the sign is the direction)
//! armature = 0.78                  # alternative to rotor_inertia × gear_ratio²
//! friction_side = "motor"          # "joint" (default) or "motor": motor-side friction is reflected by ν², |ν|
//! viscous = 1.48e-3                # Fv
//! coulomb = [0.395, -0.435]        # Fc: one magnitude, or [for positive, for negative velocity]
//! offset = 0.0                     # constant torque offset Fo, joint side (never reflected)
//! ```
//!
//! Drives. The armature is `armature`, or `rotor_inertia × gear_ratio²` (give one or the other; `rotor_inertia` and
//! `gear_ratio` need each other unless `armature` is given). Motor-side friction (`friction_side = "motor"`, needs `gear_ratio` ν) is reflected to the
//! joint: `Fv = ν² B`; a symmetric Coulomb `Tc` gives `|ν| Tc`; `[Tc₊, Tc₋]` gives `c₊ = ν Tc₊, c₋ = ν Tc₋` for ν > 0
//! and `c₊ = ν Tc₋, c₋ = ν Tc₊` for ν < 0 (a negative ratio reverses the direction). An asymmetric Coulomb friction
//! `[c₊, c₋]` (`c₊ ≥ 0 ≥ c₋`) becomes `Fc = (c₊ − c₋)/2` and adds `(c₊ + c₋)/2` to the offset.
//!
//! Checks. Every number must be finite (TOML's `nan` and `inf` are errors) and at most
//! [`MAX_MAGNITUDE`] in magnitude, the arrays `com`, `gravity`, `tool.xyz`, `tool.rpy` (3 entries) and
//! `position_limits` (2) must have exactly their length, masses ≥ 0, position limits increasing,
//! velocity limits > 0, joint names unique; an inertia tensor about the centre of mass with a negative principal moment is
//! an error. Inconsistent but common published data (principal moments violating the triangle inequality, a massless
//! link with inertia) is accepted with a [`Warning`]; see [`super::validate`].
//!
//! Lengths `a`, `d` and the gravity entries may be written `{ symbol = "a2", value = 0.4318 }`; the symbol then
//! stays in the symbolic model (and in base-parameter expressions) and is evaluated with its value. Angles accept the
//! same form (shown by name, entering the model by value). Symbol names are identifiers (`[A-Za-z_][A-Za-z0-9_]*`)
//! and not one of the names the printed model uses for something else ([`reserved_symbol`]: `S2`, `C1`, `q1`,
//! `qd1`, `M2`, `XX3`, `ZZR1`, `pi`, …). A byte-order mark at the start of the text is skipped.
//!
//! `tool` places the tip frame (of the generated `tip_pose`, `tip_jacobian`) in the last link frame like a URDF
//! origin: translation `xyz` (m, default zeros), then rotation `Rz(yaw) Ry(pitch) Rx(roll)` of `rpy = [roll, pitch,
//! yaw]` (rad, default zeros); each has exactly 3 entries, lengths and angles in the forms of `a` and `alpha`.
//! Without it the tip is the last link frame.
//!
//! `drive_terms` lists which drive terms the model carries as standard parameters. Default: armature, viscous and
//! Coulomb friction, plus the offset when any joint has a nonzero offset (its own, or the mean of an asymmetric
//! Coulomb friction). A nonzero drive value of a term not listed is ignored by the model, with a [`Warning`].
//! An empty list gives the rigid-body model.
//!
//! Unknown fields are errors (a misspelt field would otherwise be silently ignored).

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};

use super::validate::{self, LinkContext};
use super::{
    DescriptionError, DhConvention, Drive, DriveTerms, Geom, Joint, JointGeometry, JointKind, Limits, MAX_MAGNITUDE,
    Robot, StandardInertia, Transform, Warning, is_usable_number,
};

/// A number, a `k*pi/n` angle expression, or a named symbol with a value.
///
/// Deserialized by hand (not `untagged`) so that a wrong value gets a message saying what is accepted, and a misspelt
/// key of the symbol table is an error.
#[derive(Debug, Clone)]
pub enum GeomSpec {
    /// A plain number.
    Number(f64),
    /// An expression of `pi` such as `"pi/2"`, `"-pi/2"`, `"3*pi/4"`.
    Expr(String),
    /// A named symbol with its value.
    Symbol {
        /// The symbol's name (`a2`, `d3`, `g_z`).
        symbol: String,
        /// Its value.
        value: f64,
    },
}

/// Which frame the inertia tensor is taken about.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum InertiaAbout {
    /// About the centre of mass, link-frame axes.
    Com,
    /// About the link-frame origin, link-frame axes.
    Origin,
}

/// An inertia tensor in a description.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaSpec {
    /// About the centre of mass or the link-frame origin.
    pub about: InertiaAbout,
    /// Ixx.
    pub xx: f64,
    /// Iyy.
    pub yy: f64,
    /// Izz.
    pub zz: f64,
    /// Ixy (tensor entry).
    #[serde(default)]
    pub xy: f64,
    /// Ixz (tensor entry).
    #[serde(default)]
    pub xz: f64,
    /// Iyz (tensor entry).
    #[serde(default)]
    pub yz: f64,
}

/// The `[joint.link]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// Link name.
    pub name: Option<String>,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m), exactly 3 entries (checked when the description is built, so that the
    /// message names the joint).
    pub com: Option<Vec<f64>>,
    /// Inertia tensor.
    pub inertia: InertiaSpec,
}

/// Coulomb friction: symmetric magnitude or `[positive, negative]`.
///
/// Deserialized by hand (not `untagged`) so that a wrong value gets a message saying what is accepted.
#[derive(Debug, Clone)]
pub enum CoulombSpec {
    /// `Fc sign(q̇)`.
    Symmetric(f64),
    /// Value for positive and for negative velocity.
    Asymmetric([f64; 2]),
}

/// Where drive friction is measured.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum FrictionSide {
    /// Joint side: used as given.
    #[default]
    Joint,
    /// Motor side: reflected to the joint by the gear ratio.
    Motor,
}

/// The `[joint.drive]` table.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Rotor inertia θ_r (motor side).
    pub rotor_inertia: Option<f64>,
    /// Gear ratio ν.
    pub gear_ratio: Option<f64>,
    /// Armature inertia at the joint (instead of rotor_inertia and gear_ratio).
    pub armature: Option<f64>,
    /// Side the friction values are given on.
    #[serde(default)]
    pub friction_side: FrictionSide,
    /// Viscous friction.
    pub viscous: Option<f64>,
    /// Coulomb friction.
    pub coulomb: Option<CoulombSpec>,
    /// Constant torque offset.
    pub offset: Option<f64>,
}

/// Joint type in a description.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum JointTypeSpec {
    /// Revolute.
    Revolute,
    /// Prismatic.
    Prismatic,
}

/// One `[[joint]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Joint name.
    pub name: Option<String>,
    /// Revolute or prismatic.
    #[serde(rename = "type")]
    pub kind: JointTypeSpec,
    /// DH a.
    pub a: GeomSpec,
    /// DH α.
    pub alpha: GeomSpec,
    /// DH d.
    pub d: GeomSpec,
    /// DH θ (offset for revolute joints).
    #[serde(default)]
    pub theta: Option<GeomSpec>,
    /// Position limits, exactly 2 entries (checked when the description is built).
    pub position_limits: Option<Vec<f64>>,
    /// Velocity limit.
    pub velocity_limit: Option<f64>,
    /// Acceleration limit.
    pub acceleration_limit: Option<f64>,
    /// The link the joint moves.
    pub link: LinkSpec,
    /// The drive.
    pub drive: Option<DriveSpec>,
}

/// DH convention in a description.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ConventionSpec {
    /// Standard DH.
    Standard,
    /// Modified DH.
    Modified,
}

/// The `tool = { xyz, rpy }` table: the tip frame in the last link frame, `T = Trans(xyz) · Rz(yaw) Ry(pitch)
/// Rx(roll)` as a URDF origin; each entry defaults to zeros.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolSpec {
    /// Translation (m), exactly 3 entries (checked when the description is built).
    pub xyz: Option<Vec<GeomSpec>>,
    /// Roll, pitch, yaw (rad), exactly 3 entries (checked when the description is built).
    pub rpy: Option<Vec<GeomSpec>>,
}

/// A whole description file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Robot name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// DH convention.
    pub convention: ConventionSpec,
    /// Gravity vector in the base frame, exactly 3 entries (checked when the description is built).
    pub gravity: Option<Vec<GeomSpec>>,
    /// The drive terms in the model.
    pub drive_terms: Option<Vec<String>>,
    /// The tip frame in the last link frame (default: the last link frame).
    pub tool: Option<ToolSpec>,
    /// The joints, base outwards (none given is reported as a robot-level error, not a syntax error).
    #[serde(rename = "joint", default)]
    pub joints: Vec<JointSpec>,
}

/// Parses and validates a TOML description. `origin` is the file name used in messages.
///
/// Errors: [`DescriptionError::Syntax`] for malformed TOML and schema violations (with the 1-based line and column),
/// [`DescriptionError::InvalidField`] for a bad joint value, [`DescriptionError::InvalidRobotField`] for a bad
/// robot-level value. The warnings name the joint and link they are about.
pub fn parse(text: &str, origin: &str) -> Result<(Robot, Vec<Warning>), DescriptionError> {
    // A byte-order mark (editors on Windows write one) is not part of the TOML text.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let spec: RobotSpec = toml::from_str(text).map_err(|e| syntax_error(text, origin, &e))?;
    build(&spec, origin)
}

/// A TOML error with the 1-based line and column (in characters) of the start of its span.
fn syntax_error(text: &str, file: &str, err: &toml::de::Error) -> DescriptionError {
    let mut start = err.span().map_or(0, |s| s.start).min(text.len());
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    DescriptionError::Syntax { file: file.to_string(), line, column, message: err.message().trim_end().to_string() }
}

fn robot_field(file: &str, field: &str, message: String) -> DescriptionError {
    DescriptionError::InvalidRobotField { file: file.to_string(), field: field.to_string(), message }
}

fn build(spec: &RobotSpec, file: &str) -> Result<(Robot, Vec<Warning>), DescriptionError> {
    if spec.name.trim().is_empty() {
        return Err(robot_field(file, "name", "the robot name must not be empty".to_string()));
    }
    if spec.joints.is_empty() {
        return Err(robot_field(file, "joint", "a robot needs at least one [[joint]]".to_string()));
    }
    let convention = match spec.convention {
        ConventionSpec::Standard => DhConvention::Standard,
        ConventionSpec::Modified => DhConvention::Modified,
    };
    let gravity = match &spec.gravity {
        None => [Geom::num(0.0), Geom::num(0.0), Geom::num(-9.81)],
        Some(entries) => {
            let [x, y, z] = entries.as_slice() else {
                return Err(robot_field(
                    file,
                    "gravity",
                    format!("must have exactly 3 entries [x, y, z] (m/s², base frame), got {}", entries.len()),
                ));
            };
            let entry = |axis: &str, g: &GeomSpec| {
                geom(g, Quantity::Acceleration).map_err(|m| robot_field(file, "gravity", format!("{axis} entry: {m}")))
            };
            [entry("x", x)?, entry("y", y)?, entry("z", z)?]
        }
    };

    let mut warnings = Vec::new();
    let mut joints: Vec<Joint> = Vec::with_capacity(spec.joints.len());
    for (i, js) in spec.joints.iter().enumerate() {
        let name = js.name.clone().unwrap_or_else(|| format!("q{}", i + 1));
        let link_name = js.link.name.clone().unwrap_or_else(|| format!("link{}", i + 1));
        let ctx = LinkContext { file, joint: i + 1, joint_name: &name, link_name: &link_name };
        if name.trim().is_empty() {
            return Err(ctx.invalid("name", "a joint name must not be empty".to_string()));
        }
        if link_name.trim().is_empty() {
            return Err(ctx.invalid("link.name", "a link name must not be empty".to_string()));
        }
        if let Some(k) = joints.iter().position(|j| j.name == name) {
            return Err(ctx.invalid("name", format!("duplicate joint name `{name}` (also joint {})", k + 1)));
        }
        if let Some(k) = joints.iter().position(|j| j.link_name == link_name) {
            return Err(ctx.invalid("link.name", format!("duplicate link name `{link_name}` (also joint {})", k + 1)));
        }
        let (joint, link_warnings) = build_joint(js, convention, &ctx)?;
        warnings.extend(link_warnings);
        joints.push(joint);
    }

    let drive_terms = match &spec.drive_terms {
        None => DriveTerms { offset: joints.iter().any(|j| j.drive.offset != 0.0), ..DriveTerms::DEFAULT },
        Some(list) => {
            let mut t = DriveTerms::NONE;
            for term in list {
                match term.as_str() {
                    "armature" => t.armature = true,
                    "viscous" => t.viscous = true,
                    "coulomb" => t.coulomb = true,
                    "offset" => t.offset = true,
                    other => {
                        return Err(robot_field(
                            file,
                            "drive_terms",
                            format!("unknown drive term `{other}`: the terms are armature, viscous, coulomb, offset"),
                        ));
                    }
                }
            }
            t
        }
    };
    let tool = match &spec.tool {
        None => Transform::IDENTITY,
        Some(t) => tool(t, file)?,
    };
    let robot = Robot { name: spec.name.clone(), joints, gravity, drive_terms, tool };
    warnings.extend(validate::drive_term_warnings(&robot, file));
    warnings.extend(validate::motionless_joint_warnings(&robot, file));
    Ok((robot, warnings))
}

/// The tool transform of a `tool` table: `xyz` lengths and `rpy` angles, each exactly 3 entries in any form a
/// length or an angle of a joint takes (a symbol enters by its value).
fn tool(spec: &ToolSpec, file: &str) -> Result<Transform, DescriptionError> {
    let vector = |field: &str, entries: &Option<Vec<GeomSpec>>, q: Quantity, what: &str| {
        let Some(entries) = entries else { return Ok([0.0; 3]) };
        let [x, y, z] = entries.as_slice() else {
            return Err(robot_field(file, field, format!("must have exactly 3 entries {what}, got {}", entries.len())));
        };
        let entry = |axis: &str, g: &GeomSpec| {
            geom(g, q).map(|g| g.value).map_err(|m| robot_field(file, field, format!("{axis} entry: {m}")))
        };
        Ok([entry("x", x)?, entry("y", y)?, entry("z", z)?])
    };
    let xyz = vector("tool.xyz", &spec.xyz, Quantity::Length, "[x, y, z] (m, last link frame)")?;
    let rpy = vector("tool.rpy", &spec.rpy, Quantity::Angle, "[roll, pitch, yaw] (rad)")?;
    Ok(Transform::from_xyz_rpy(xyz, rpy))
}

fn build_joint(
    js: &JointSpec,
    convention: DhConvention,
    ctx: &LinkContext<'_>,
) -> Result<(Joint, Vec<Warning>), DescriptionError> {
    let kind = match js.kind {
        JointTypeSpec::Revolute => JointKind::Revolute,
        JointTypeSpec::Prismatic => JointKind::Prismatic,
    };
    let field = |name: &str, g: &GeomSpec, q: Quantity| geom(g, q).map_err(|m| ctx.invalid(name, m));
    let theta = match &js.theta {
        Some(t) => field("theta", t, Quantity::Angle)?,
        None => Geom::num(0.0),
    };
    let geometry = JointGeometry::Dh {
        convention,
        a: field("a", &js.a, Quantity::Length)?,
        alpha: field("alpha", &js.alpha, Quantity::Angle)?,
        d: field("d", &js.d, Quantity::Length)?,
        theta,
    };
    let limits = limits(js, kind, ctx)?;
    let (inertia, mut warnings) = link(&js.link, ctx)?;
    // A number that is a right angle up to the rounding of its last digits enters the model as exact: say so.
    for (name, spec) in [("alpha", Some(&js.alpha)), ("theta", js.theta.as_ref())] {
        if let Some(GeomSpec::Number(v)) = spec
            && let Some(exact) = crate::kinematics::transform::snap_angle(*v).filter(|e| e != v)
        {
            warnings.push(Warning {
                file: ctx.file.to_string(),
                message: format!(
                    "joint {} (`{}`): {name} = {v} taken as exactly {} (it differs only by the rounding of its \
                     last digits, relative {:e})",
                    ctx.joint,
                    ctx.joint_name,
                    crate::kinematics::transform::quarter_turns(exact),
                    crate::kinematics::transform::ROUNDING
                ),
            });
        }
    }
    let drive = drive(js.drive.as_ref(), ctx)?;
    let joint = Joint {
        name: ctx.joint_name.to_string(),
        link_name: ctx.link_name.to_string(),
        kind,
        geometry,
        inertia,
        drive,
        limits,
    };
    Ok((joint, warnings))
}

fn limits(js: &JointSpec, kind: JointKind, ctx: &LinkContext<'_>) -> Result<Limits, DescriptionError> {
    let (default_position, default_velocity) = match kind {
        JointKind::Revolute => ((-std::f64::consts::PI, std::f64::consts::PI), 2.0 * std::f64::consts::PI),
        JointKind::Prismatic => ((-1.0, 1.0), 1.0),
    };
    let (lower, upper) = match js.position_limits.as_deref() {
        None => default_position,
        Some(&[l, u]) => (l, u),
        Some(other) => {
            return Err(ctx.invalid(
                "position_limits",
                format!("must have exactly 2 entries [lower, upper], got {}", other.len()),
            ));
        }
    };
    if !lower.is_finite() || !upper.is_finite() {
        return Err(ctx.invalid("position_limits", format!("limits must be finite numbers, got [{lower}, {upper}]")));
    }
    if !is_usable_number(lower) || !is_usable_number(upper) {
        return Err(ctx.invalid(
            "position_limits",
            format!("limits must be at most {MAX_MAGNITUDE:e} in magnitude, got [{lower:e}, {upper:e}]"),
        ));
    }
    if lower >= upper {
        return Err(
            ctx.invalid("position_limits", format!("the lower limit {lower} must be below the upper limit {upper}"))
        );
    }
    let velocity = js.velocity_limit.unwrap_or(default_velocity);
    positive(ctx, "velocity_limit", velocity)?;
    if let Some(a) = js.acceleration_limit {
        positive(ctx, "acceleration_limit", a)?;
    }
    Ok(Limits { position: (lower, upper), velocity, acceleration: js.acceleration_limit })
}

fn positive(ctx: &LinkContext<'_>, field: &str, v: f64) -> Result<f64, DescriptionError> {
    if is_usable_number(v) && v > 0.0 {
        Ok(v)
    } else if v.is_finite() && v > 0.0 {
        Err(too_large(ctx, field, v))
    } else {
        Err(ctx.invalid(field, format!("must be a finite number > 0, got {v}")))
    }
}

fn non_negative(ctx: &LinkContext<'_>, field: &str, v: f64) -> Result<f64, DescriptionError> {
    if is_usable_number(v) && v >= 0.0 {
        Ok(v)
    } else if v.is_finite() && v > 0.0 {
        Err(too_large(ctx, field, v))
    } else {
        Err(ctx.invalid(field, format!("must be a finite number ≥ 0, got {v}")))
    }
}

fn finite(ctx: &LinkContext<'_>, field: &str, v: f64) -> Result<f64, DescriptionError> {
    if is_usable_number(v) {
        Ok(v)
    } else if v.is_finite() {
        Err(too_large(ctx, field, v))
    } else {
        Err(ctx.invalid(field, format!("must be a finite number, got {v}")))
    }
}

fn too_large(ctx: &LinkContext<'_>, field: &str, v: f64) -> DescriptionError {
    ctx.invalid(field, format!("{v:e} is too large: the magnitude must be at most {MAX_MAGNITUDE:e}"))
}

fn link(l: &LinkSpec, ctx: &LinkContext<'_>) -> Result<(StandardInertia, Vec<Warning>), DescriptionError> {
    non_negative(ctx, "link.mass", l.mass)?;
    let com = match l.com.as_deref() {
        None => [0.0; 3],
        Some(&[x, y, z]) => [x, y, z],
        Some(other) => {
            return Err(ctx.invalid(
                "link.com",
                format!("must have exactly 3 entries [x, y, z] (m, link frame), got {}", other.len()),
            ));
        }
    };
    for (axis, c) in ["x", "y", "z"].iter().zip(com) {
        finite(ctx, &format!("link.com.{axis}"), c)?;
    }
    let i = &l.inertia;
    for (entry, v) in [("xx", i.xx), ("yy", i.yy), ("zz", i.zz), ("xy", i.xy), ("xz", i.xz), ("yz", i.yz)] {
        finite(ctx, &format!("link.inertia.{entry}"), v)?;
    }
    let tensor = [[i.xx, i.xy, i.xz], [i.xy, i.yy, i.yz], [i.xz, i.yz, i.zz]];
    let (standard, about_com) = match i.about {
        InertiaAbout::Com => (StandardInertia::from_com(l.mass, com, tensor), tensor),
        InertiaAbout::Origin => {
            let s = StandardInertia::from_origin(l.mass, com, tensor);
            (s, s.inertia_com())
        }
    };
    let warnings = validate::check_link_inertia(ctx, l.mass, about_com)?;
    if standard.0.iter().any(|p| !p.is_finite()) {
        return Err(ctx.invalid("link", format!("the standard parameters overflow: {:?}", standard.0)));
    }
    Ok((standard, warnings))
}

fn drive(spec: Option<&DriveSpec>, ctx: &LinkContext<'_>) -> Result<Drive, DescriptionError> {
    let Some(s) = spec else {
        return Ok(Drive::default());
    };
    if let Some(g) = s.gear_ratio.filter(|g| g.is_finite() && !is_usable_number(*g)) {
        return Err(too_large(ctx, "drive.gear_ratio", g));
    }
    if let Some(g) = s.gear_ratio.filter(|g| !g.is_finite() || *g == 0.0) {
        return Err(ctx.invalid(
            "drive.gear_ratio",
            format!("must be a finite nonzero number (motor velocity / joint velocity), got {g}"),
        ));
    }
    let rotor_inertia = s.rotor_inertia.map(|v| non_negative(ctx, "drive.rotor_inertia", v)).transpose()?;
    let armature = match (s.armature, rotor_inertia, s.gear_ratio) {
        (Some(_), Some(_), _) => {
            return Err(ctx.invalid(
                "drive.armature",
                "give either `armature` or `rotor_inertia` with `gear_ratio`, not both".to_string(),
            ));
        }
        (Some(a), None, _) => non_negative(ctx, "drive.armature", a)?,
        (None, Some(r), Some(g)) => r * g * g,
        (None, Some(_), None) => {
            return Err(ctx.invalid(
                "drive.rotor_inertia",
                "`rotor_inertia` needs `gear_ratio` (armature = gear_ratio² × rotor_inertia)".to_string(),
            ));
        }
        (None, None, Some(_)) => {
            return Err(ctx.invalid(
                "drive.gear_ratio",
                "`gear_ratio` needs `rotor_inertia` (armature = gear_ratio² × rotor_inertia); or give `armature`"
                    .to_string(),
            ));
        }
        (None, None, None) => 0.0,
    };
    // The gear ratio that reflects motor-side friction to the joint; None for joint-side values.
    let reflect = match s.friction_side {
        FrictionSide::Joint => None,
        FrictionSide::Motor => Some(s.gear_ratio.ok_or_else(|| {
            ctx.invalid(
                "drive.friction_side",
                "motor-side friction needs `gear_ratio` to be reflected to the joint".to_string(),
            )
        })?),
    };
    let viscous = s.viscous.map_or(Ok(0.0), |v| non_negative(ctx, "drive.viscous", v))?;
    let viscous = reflect.map_or(viscous, |g| g * g * viscous);
    let mut offset = s.offset.map_or(Ok(0.0), |v| finite(ctx, "drive.offset", v))?;
    let coulomb = match s.coulomb {
        None => 0.0,
        Some(CoulombSpec::Symmetric(c)) => {
            let c = non_negative(ctx, "drive.coulomb", c)?;
            reflect.map_or(c, |g| g.abs() * c)
        }
        Some(CoulombSpec::Asymmetric([cp, cn])) => {
            if !(is_usable_number(cp) && is_usable_number(cn) && cp >= 0.0 && cn <= 0.0) {
                return Err(ctx.invalid(
                    "drive.coulomb",
                    format!(
                        "[for positive, for negative velocity] needs finite values with the first ≥ 0 ≥ the second \
                         (friction opposes the motion), got [{cp}, {cn}]"
                    ),
                ));
            }
            let (plus, minus) = match reflect {
                None => (cp, cn),
                Some(g) if g > 0.0 => (g * cp, g * cn),
                // A negative ratio turns positive joint velocity into negative motor velocity.
                Some(g) => (g * cn, g * cp),
            };
            offset += 0.5 * (plus + minus);
            0.5 * (plus - minus)
        }
    };
    Ok(Drive { armature, viscous, coulomb, offset, rotor_inertia, gear_ratio: s.gear_ratio })
}

/// What a geometric entry measures; decides the accepted forms and the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Angle,
    Length,
    Acceleration,
}

impl Quantity {
    fn noun(self) -> &'static str {
        match self {
            Quantity::Angle => "an angle",
            Quantity::Length => "a length",
            Quantity::Acceleration => "an acceleration",
        }
    }

    fn forms(self) -> &'static str {
        match self {
            Quantity::Angle => {
                "write a number in rad (1.5708), a multiple of pi (\"pi\", \"-pi/2\", \"3*pi/4\", \"2pi/3\"), a number \
                 in a string (\"1.5708\"), degrees (\"90deg\") or { symbol = \"name\", value = 1.5708 }"
            }
            Quantity::Length | Quantity::Acceleration => {
                "write a number (0.4318), a number in a string (\"0.4318\"), a multiple of pi (\"pi/2\") or \
                 { symbol = \"name\", value = 0.4318 }"
            }
        }
    }
}

/// A geometric entry; the error is a message without the location (the caller names the field).
fn geom(spec: &GeomSpec, q: Quantity) -> Result<Geom, String> {
    match spec {
        GeomSpec::Number(v) if is_usable_number(*v) => Ok(Geom::num(*v)),
        GeomSpec::Number(v) if v.is_finite() => {
            Err(format!("{v:e} is too large: the magnitude must be at most {MAX_MAGNITUDE:e}"))
        }
        GeomSpec::Number(v) => Err(format!("must be a finite number, got {v}")),
        GeomSpec::Expr(text) => match parse_expr(text, q) {
            Some(v) if is_usable_number(v) => Ok(Geom::num(v)),
            // Each number of the expression is usable, their quotient is not (`pi/1e-320`).
            Some(v) => Err(format!(
                "`{text}` is {v:e}: the value must be a finite number at most {MAX_MAGNITUDE:e} in magnitude"
            )),
            None => Err(format!("cannot read `{text}` as {}: {}", q.noun(), q.forms())),
        },
        GeomSpec::Symbol { symbol, value } => {
            if !is_identifier(symbol) {
                Err(format!(
                    "symbol name `{symbol}` is not an identifier (letters, digits and _, not starting with a digit)"
                ))
            } else if let Some(reason) = reserved_symbol(symbol) {
                Err(format!("symbol name `{symbol}` is reserved: {reason}; choose another name (e.g. `len_{symbol}`)"))
            } else if !value.is_finite() {
                Err(format!("the value of symbol `{symbol}` must be a finite number, got {value}"))
            } else if !is_usable_number(*value) {
                Err(format!(
                    "the value of symbol `{symbol}`, {value:e}, is too large: the magnitude must be at most \
                     {MAX_MAGNITUDE:e}"
                ))
            } else {
                Ok(Geom::sym(symbol, *value))
            }
        }
    }
}

/// Why a symbol name would make the printed model ambiguous, if it would: the names the model printer gives the
/// variables (`S2` = sin q2, `C1`, `q3`, `qd1`, `qdd1`, `qrd1`, `qrdd1`, `sgn1`, and `p1`, `s1` for unnamed
/// parameters and symbols), the standard parameters (`XX1` … `M1`, `IA1`, `FV1`, `FC1`, `FO1`), the base parameters
/// (`ZZR1`, `MXR2`, …) and `pi`.
pub fn reserved_symbol(name: &str) -> Option<String> {
    if name.eq_ignore_ascii_case("pi") {
        return Some("`pi` is the number π in the description's expressions".to_string());
    }
    let digits = name.chars().rev().take_while(|c| c.is_ascii_digit()).count();
    if digits == 0 || digits == name.len() {
        return None;
    }
    let (head, index) = name.split_at(name.len() - digits);
    let printer = match head {
        "S" => Some(format!("the model printer writes sin q{index} as `S{index}`")),
        "C" => Some(format!("the model printer writes cos q{index} as `C{index}`")),
        "q" | "qd" | "qdd" | "qrd" | "qrdd" => Some(format!(
            "the model printer names the joint position, velocity and acceleration variables `{head}{index}`"
        )),
        "sgn" => Some(format!("the model printer writes sign(qd{index}) as `sgn{index}`")),
        "p" | "s" => Some(format!("the model printer names unnamed parameters and symbols `{head}{index}`")),
        _ => None,
    };
    if printer.is_some() {
        return printer;
    }
    let parameter = |h: &str| super::INERTIAL_NAMES.contains(&h) || ["IA", "FV", "FC", "FO"].contains(&h);
    if parameter(head) {
        return Some(format!("`{name}` is the name of a standard parameter of joint/link {index}"));
    }
    if let Some(h) = head.strip_suffix('R')
        && parameter(h)
    {
        return Some(format!("`{name}` is the name of a base parameter of link {index}"));
    }
    None
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Reads `[±]number`, `[±]number deg` (angles only) or `[±][k[*]]pi[/n]`; spaces are ignored.
///
/// `pi/2` evaluates to exactly `FRAC_PI_2` (and `90deg` to the same), so [`exact_sin_cos`](crate::kinematics::transform::exact_sin_cos) sees exact
/// multiples of π/2.
fn parse_expr(text: &str, q: Quantity) -> Option<f64> {
    let t: String = text.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_ascii_lowercase();
    let t = t.replace('π', "pi").replace('°', "deg");
    let (sign, body) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let value = if let Some(degrees) = body.strip_suffix("deg") {
        if q != Quantity::Angle {
            return None;
        }
        // Divide first: 90/180 is exact, so 90deg is exactly π/2.
        unsigned_number(degrees)? / 180.0 * std::f64::consts::PI
    } else if let Some((before, after)) = body.split_once("pi") {
        let k = if before.is_empty() { 1.0 } else { unsigned_number(before.strip_suffix('*').unwrap_or(before))? };
        let n = if after.is_empty() { 1.0 } else { unsigned_number(after.strip_prefix('/')?)? };
        if n == 0.0 {
            return None;
        }
        k * std::f64::consts::PI / n
    } else {
        unsigned_number(body)?
    };
    Some(sign * value)
}

/// A decimal number without sign; `f64::from_str` alone would also take `inf`, `nan` and a second sign.
fn unsigned_number(s: &str) -> Option<f64> {
    let first = s.chars().next()?;
    if !(first.is_ascii_digit() || first == '.') || !s.chars().all(|c| c.is_ascii_digit() || ".e+-".contains(c)) {
        return None;
    }
    s.parse::<f64>().ok().filter(|v| is_usable_number(*v))
}

impl<'de> Deserialize<'de> for GeomSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct GeomVisitor;
        impl<'de> Visitor<'de> for GeomVisitor {
            type Value = GeomSpec;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number, an expression such as \"pi/2\", or { symbol = \"a2\", value = 0.4318 }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<GeomSpec, E> {
                Ok(GeomSpec::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<GeomSpec, E> {
                Ok(GeomSpec::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<GeomSpec, E> {
                Ok(GeomSpec::Number(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<GeomSpec, E> {
                Ok(GeomSpec::Expr(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GeomSpec, A::Error> {
                let (mut symbol, mut value) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "symbol" if symbol.is_none() => symbol = Some(map.next_value::<String>()?),
                        "value" if value.is_none() => value = Some(map.next_value::<f64>()?),
                        "symbol" | "value" => return Err(de::Error::custom(format!("duplicate field `{key}`"))),
                        other => return Err(de::Error::unknown_field(other, &["symbol", "value"])),
                    }
                }
                let symbol = symbol.ok_or_else(|| de::Error::missing_field("symbol"))?;
                let value = value.ok_or_else(|| de::Error::missing_field("value"))?;
                Ok(GeomSpec::Symbol { symbol, value })
            }
        }
        deserializer.deserialize_any(GeomVisitor)
    }
}

impl<'de> Deserialize<'de> for CoulombSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct CoulombVisitor;
        impl<'de> Visitor<'de> for CoulombVisitor {
            type Value = CoulombSpec;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a friction magnitude, or [for positive, for negative velocity]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<CoulombSpec, E> {
                Ok(CoulombSpec::Symmetric(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<CoulombSpec, E> {
                Ok(CoulombSpec::Symmetric(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<CoulombSpec, E> {
                Ok(CoulombSpec::Symmetric(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<CoulombSpec, A::Error> {
                let plus = seq.next_element::<f64>()?.ok_or_else(|| de::Error::invalid_length(0, &self))?;
                let minus = seq.next_element::<f64>()?.ok_or_else(|| de::Error::invalid_length(1, &self))?;
                if seq.next_element::<de::IgnoredAny>()?.is_some() {
                    return Err(de::Error::invalid_length(3, &self));
                }
                Ok(CoulombSpec::Asymmetric([plus, minus]))
            }
        }
        deserializer.deserialize_any(CoulombVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn pi_expressions_are_exact_where_they_can_be() {
        let cases = [
            ("pi", PI),
            ("-pi", -PI),
            ("pi/2", FRAC_PI_2),
            ("-pi/2", -FRAC_PI_2),
            ("+pi / 2", FRAC_PI_2),
            ("90deg", FRAC_PI_2),
            ("90 °", FRAC_PI_2),
            ("π/2", FRAC_PI_2),
            ("3*pi/4", 3.0 * PI / 4.0),
            ("2pi/3", 2.0 * PI / 3.0),
            ("0.5*pi", FRAC_PI_2),
            ("1.5e-1", 0.15),
            ("-0.25", -0.25),
        ];
        for (text, want) in cases {
            assert_eq!(parse_expr(text, Quantity::Angle), Some(want), "`{text}`");
        }
    }

    #[test]
    fn malformed_expressions_are_rejected() {
        for text in ["", "-", "pi/", "pi/0", "pi*2", "2**pi", "pi/2pi", "nan", "inf", "-inf", "1e999", "two", "--1"] {
            assert_eq!(parse_expr(text, Quantity::Angle), None, "`{text}`");
        }
        assert_eq!(parse_expr("90deg", Quantity::Length), None, "degrees are angles only");
        assert_eq!(parse_expr("pi/2", Quantity::Length), Some(FRAC_PI_2));
    }

    #[test]
    fn an_expression_whose_value_overflows_is_refused() {
        // Found by the description fuzzing: `alpha = "pi/1e-320"` (a subnormal divisor) loaded as α = ∞ and gave NaN
        // torques. Each number is usable; the quotient is not.
        for text in ["pi/1e-320", "-pi/1e-310", "1e30pi", "3*pi/1e-300"] {
            let e = geom(&GeomSpec::Expr(text.into()), Quantity::Angle).expect_err(text);
            assert!(e.contains(text) && e.contains("at most 1e30"), "`{text}`: {e}");
        }
        assert!(geom(&GeomSpec::Expr("pi/1e-20".into()), Quantity::Angle).is_ok(), "large but usable");
        let text = robots::ALL.iter().find(|r| r.name == "panda").expect("panda").text;
        let mutated = text.replacen("\"-pi/2\"", "\"-pi/1e-320\"", 1);
        assert_ne!(mutated, text);
        match parse(&mutated, "panda.toml") {
            Err(e) => assert!(e.to_string().contains("alpha"), "{e}"),
            Ok(_) => panic!("`alpha = \"-pi/1e-320\"` was accepted"),
        }
    }

    #[test]
    fn syntax_error_columns_count_characters() {
        // A bare key cannot hold `é`: the error is at it, after the earlier lines' multibyte characters.
        let text = "name = \"é\"\nconvention = \"standard\"\nnamé = 1\n";
        match parse(text, "f.toml") {
            Err(DescriptionError::Syntax { line, column, .. }) => assert_eq!((line, column), (3, 4)),
            other => panic!("want a syntax error at 3:4, got {other:?}"),
        }
        // `é` is two bytes; the column counts it as one character.
        let text = "name = \"é\" x\n";
        match parse(text, "f.toml") {
            Err(DescriptionError::Syntax { line, column, .. }) => assert_eq!((line, column), (1, 12)),
            other => panic!("want a syntax error at 1:12, got {other:?}"),
        }
    }

    #[test]
    fn symbol_names_must_be_identifiers() {
        assert!(geom(&GeomSpec::Symbol { symbol: "a 2".into(), value: 1.0 }, Quantity::Length).is_err());
        assert!(geom(&GeomSpec::Symbol { symbol: "2a".into(), value: 1.0 }, Quantity::Length).is_err());
        assert_eq!(
            geom(&GeomSpec::Symbol { symbol: "d_3".into(), value: 0.15 }, Quantity::Length),
            Ok(Geom::sym("d_3", 0.15))
        );
    }
}
