//! URDF import: a serial chain from a base link to a tip link.
//!
//! [`from_urdf_str`] reads the file with `urdf-rs` and turns the kinematic tree into a [`Robot`].
//!
//! # What is ignored
//! Only the links' `<inertial>` and the joints' `type`, `<parent>`, `<child>`, `<origin>`, `<axis>`, `<limit>`,
//! `<dynamics>` and `<mimic>` enter the model. Like the ROS parser, the import does not let anything else stop a
//! load: before `urdf-rs` sees the text, a prefilter (`urdf_prefilter.rs`) drops `<visual>`, `<collision>`,
//! `<material>` (however incomplete, an empty `<texture />` included), `<gazebo>`, `<transmission>`,
//! `<ros2_control>`, `<safety_controller>`, `<calibration>`, every element URDF does not define (at any depth, with
//! its contents, so a `<joint>` inside `<transmission>` is not a joint), comments, processing instructions,
//! namespace declarations and prefixed attributes, and the `effort`, `deceleration` and `jerk` of a `<limit>` (not
//! read, so they may be missing or unusable). What is kept is passed on unchanged, with the checks below. The text
//! must still be well-formed XML with a `<robot>` root; a violation is reported with its line.
//!
//! # The chain
//! The chain runs from the base link ([`UrdfOptions::base`], default: the root of the tree) to the tip link
//! ([`UrdfOptions::tip`], default: the only leaf below the base). Link frame `i` of the model is the URDF child frame
//! of the `i`-th movable chain joint; its geometry is [`JointGeometry::Frame`] with `T(i-1 → i) = origin · motion(q)`
//! and the axis normalized.
//! - `revolute`, `prismatic`: moving joints with the `<limit lower upper>` position range. When the range is missing
//!   (`lower = upper`, e.g. no `<limit>` at all, or infinite bounds in URDF 1.2) ±π rad / ±1 m is used as sampling
//!   range, with a warning.
//! - `continuous`: a revolute joint without limits; its position range ±π is only the range used for sampling.
//! - `fixed`: its origin is composed into the origin of the next movable joint, so every link frame stays the URDF
//!   child frame; the link it carries is merged (inertia moved by [`StandardInertia::transformed`] and added with
//!   [`StandardInertia::plus`]) into the last movable link before it. Before the first movable joint such links
//!   belong to the base and are ignored; after the last one (flange, hand, tool) they merge into the last link,
//!   and their composed origins give [`Robot::tool`], the tip link's frame in the last link frame (the frame of
//!   the generated `tip_pose`).
//! - `floating`, `planar`, `spherical` on the chain: an error.
//!
//! A chain joint with `<mimic>` is imported as an independent joint, with a warning.
//!
//! # Branches off the chain
//! Links hanging off a chain link through fixed joints (sensors, covers) are merged into that chain link, silently.
//! Links behind a movable joint off the chain (a gripper's fingers) follow [`UrdfOptions::off_chain`]:
//! - [`OffChain::Lock`] (default): the joint is locked at `lock_positions[name]`, or 0, clamped into its limits, and
//!   the links behind it are merged; a `floating`, `planar` or `spherical` joint is locked at its origin pose.
//! - [`OffChain::Drop`]: the joint and every link behind it are left out.
//!
//! Either way each such joint gets a warning. Branches that leave the chain before its first movable joint belong to
//! the base and are ignored (a movable joint among them gets a warning). Links above the base link are not part of
//! the model.
//!
//! # Inertia
//! `<inertial>` gives the pose (xyz, rpy) of the inertial frame in the link frame, the mass and the inertia tensor
//! about the centre of mass in inertial-frame axes (tensor entries, `ixy = −∫xy dm`, the convention of
//! [`StandardInertia`]); it becomes `StandardInertia::from_com(m, 0, I).transformed(R_rpy, xyz)`. A missing
//! `<inertial>` is a massless link. Every link whose inertia enters the model is checked (errors and warnings below).
//!
//! # Limits, drives, gravity
//! - Velocity limit from `<limit velocity>`; 0 or infinite (URDF 1.2 without the attribute), or no `<limit>`:
//!   2π rad/s (revolute) or 1 m/s (prismatic). URDF 1.0 requires the attribute in a `<limit>`: the parser rejects
//!   its absence. Acceleration from `<limit acceleration>` (URDF 1.2) when finite and positive.
//! - Drive: `<dynamics damping friction>` → [`Drive::viscous`], [`Drive::coulomb`]; armature and offset 0.
//!   [`Robot::drive_terms`] is always [`DriveTerms::DEFAULT`] (armature, viscous, Coulomb), as for a TOML file
//!   without `drive_terms`: the parameter vector then does not depend on which friction values a file happens to
//!   state, and identification can estimate the armature URDF cannot express. The rigid-body model is one
//!   [`Robot::without_drives`] away.
//! - Gravity (0, 0, −9.81) in the base-link frame; the robot name is `<robot name>`; joint and link names are kept.
//!
//! # Messages
//! Errors ([`DescriptionError::Urdf`], message shown after the file name):
//! - for every value the model reads, checked before anything else with its line and column (columns count
//!   characters): ``joint "elbow": <origin xyz>: entry 1 of `NaN 0 0`: `NaN` is not a finite number (line 5,
//!   column 52)``, ``link "l3": <inertial><mass value>: `1e400` overflows …``, ``… `1e300` is too large (magnitude
//!   beyond 1e30 …)`` (see [`MAX_MAGNITUDE`](super::MAX_MAGNITUDE)), ``joint "j": <axis xyz>: `0 0 1 0` has 4
//!   numbers, want 3 numbers``, ``… `2,6` is not a number``, ``joint "j": <joint type>: `ball` is not a URDF joint
//!   type (…)``, ``link "x": <inertial><mass>: the attribute `value` is missing``, ``joint "j": <limit>: the
//!   attribute `velocity` is missing`` (before URDF 1.2), ``joint "j": <joint>: has no `<child>`: a joint connects
//!   two links``; numbers are checked in `<origin xyz rpy quat_xyzw>`, `<axis xyz>`, `<mass value>`, `<inertia>`,
//!   `<limit lower upper velocity acceleration>`, `<dynamics damping friction>` and `<mimic multiplier offset>`;
//! - ``joint "j": <origin>: the pose of the joint frame … overflows``, ``link "x": <inertial>: the inertial
//!   parameters about the link frame overflow …`` for products of large numbers that are not finite;
//! - ``malformed URDF: <parser message> at line N, column C`` for text that is not well-formed XML (``expected `</link>`, but
//!   `</robot>` was found``, ``in `<plugin>`: an attribute value must be enclosed in `"` or `'` ``, …), also
//!   ``start tag `<link>` at line N is not closed before the end of the file``, ``the root element is `<sdf>`, not
//!   `<robot>`, at line N``, ``a second root element `<x>` after the end of `<robot>` at line N``, ``text outside
//!   the `<robot>` element at line N``, ``no `<robot>` element``;
//! - ``malformed URDF: <parser message>`` from `urdf-rs` (unknown joint type, missing required attribute, a number
//!   that does not parse);
//! - ``link `x` is defined twice``, ``joint `j` is defined twice``, ``joint `j`: parent link `x` is not defined``,
//!   ``link `x` is the child of two joints, `j1` and `j2` ``, ``the joints form a cycle through link `x` ``;
//! - ``the URDF has several root links (`a`, `b`): choose the base link``, ``base link `x` is not defined``;
//! - ``the tree below `base` has several leaves (`a`, `b`): choose the tip link``;
//! - ``chain from `base` does not reach tip `x`: no such link`` / ``…: the tip is not below the base``;
//! - ``the chain from `base` to `tip` has no movable joint``;
//! - ``joint `j` on the chain from `base` to `tip` has type `floating`: only revolute, continuous, prismatic and
//!   fixed joints are supported``;
//! - ``joint `j`: axis (0, 0, 0) has no direction (zero or not finite)``;
//! - ``joint `j`: lower limit 1 is not below upper limit 0``, ``joint `j`: velocity limit -1 is negative or not a number``,
//!   ``joint `j`: damping -1 is negative or not finite`` (also friction), ``joint `j`: lock position NaN is not
//!   finite``;
//! - the physical check of every link's inertial data, shared with the TOML format (`validate.rs`): ``link `x`: the
//!   mass must be a finite number ≥ 0 kg, got -1``, ``link `x`: every inertia tensor entry must be finite, got …``,
//!   ``link `x`: the inertia tensor about the centre of mass has a negative principal moment: principal moments
//!   (-0.4, 0.01, 0.5); a physical body has none``.
//!
//! Warnings ([`Warning`]):
//! - ``link `x`: mass 0 with a nonzero inertia (principal moments (0, 0, 0.35)): accepted as published``;
//! - ``link `x`: principal moments (0.066, 0.086, 0.0125) violate the triangle inequality (0.086 > 0.066 + 0.0125):
//!   accepted as published`` (the moments in axis order when the tensor is diagonal);
//! - ``link `x`: principal moment -1e-12 kg m² is negative by less than 1e-9 kg m² (principal moments …): taken as
//!   rounding, accepted as published``;
//! - ``joint `j`: no position range in the file (lower 0, upper 0): ±π rad used as sampling range``;
//! - ``joint `j` mimics joint `k`: imported as an independent joint``;
//! - ``joint `j` (off the chain, on link `hand`): locked at q = 0.01 (0 clamped into [0.01, 0.04]); link `finger`
//!   merged into link `link7` `` (the parenthesis only when clamped);
//! - ``joint `j` (off the chain, on link `hand`): dropped, with links `finger`, `pad` ``;
//! - ``joint `j` (off the chain, on link `base`): ignored with the links behind it, which belong to the base``;
//! - ``lock position for `j`: no such locked off-chain joint: ignored``.
//! - ``3 number(s) taken as exact, differing from a multiple of π/2 or from zero only by the rounding of their last
//!   digits (relative 1e-11): joint `j2` origin rpy[0] -1.57079632679 → −π/2; joint `j4` axis[0] 6.12323e-17 → 0; …``
//!   (one warning for the whole file, see [`ROUNDING`]); a value farther from the right angle
//!   (`1.5708`) is used as written.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::f64::consts::PI;

use super::urdf_prefilter;
use super::validate::{InertiaFault, motionless_joint_warnings, read_link_inertia};
use super::{
    DescriptionError, Drive, DriveTerms, Geom, Joint, JointGeometry, JointKind, Limits, Robot, StandardInertia,
    Transform, Warning,
};
use crate::kinematics::transform::{ROUNDING, axis_rotation, exact_sin_cos, quarter_turns, snap_angle};
use urdf_rs::JointType;

/// What to do with links that hang off the chain through movable joints (a gripper's fingers).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum OffChain {
    /// Lock each such joint at the given position (default 0, clamped into its limits) and merge the links into
    /// the chain link they hang from.
    #[default]
    Lock,
    /// Leave them out.
    Drop,
}

/// Options of the URDF import.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UrdfOptions {
    /// Base link (default: the root of the tree).
    pub base: Option<String>,
    /// Tip link (default: the only leaf; required when the tree branches).
    pub tip: Option<String>,
    /// Treatment of movable joints off the chain.
    pub off_chain: OffChain,
    /// Positions at which to lock named off-chain joints (default 0 clamped into the limits).
    pub lock_positions: BTreeMap<String, f64>,
}

/// Default velocity limit of a revolute joint when the file gives none (rad/s).
const DEFAULT_REVOLUTE_VELOCITY: f64 = 2.0 * PI;
/// Default velocity limit of a prismatic joint when the file gives none (m/s).
const DEFAULT_PRISMATIC_VELOCITY: f64 = 1.0;

/// Parses a URDF text; `origin` is the file name used in messages. See the module docs for the rules.
pub fn from_urdf_str(
    text: &str,
    origin: &str,
    options: &UrdfOptions,
) -> Result<(Robot, Vec<Warning>), DescriptionError> {
    let dynamics_only = urdf_prefilter::prefilter(text).map_err(|e| urdf_error(origin, e.to_string()))?;
    let mut urdf = urdf_rs::read_from_string(&dynamics_only).map_err(|e| {
        // serde's messages carry a `custom: ` that says nothing to a reader.
        let message = e.to_string();
        urdf_error(origin, format!("malformed URDF: {}", message.strip_prefix("custom: ").unwrap_or(&message)))
    })?;
    let snapped = snap_published_numbers(&mut urdf);
    let tree = Tree::new(&urdf, origin)?;
    let base = tree.base(options.base.as_deref())?;
    let tip = tree.tip(base, options.tip.as_deref())?;
    let chain = tree.chain(base, tip)?;
    let mut import = Import {
        tree: &tree,
        options,
        file: origin,
        joints: Vec::new(),
        warnings: Vec::new(),
        locked: BTreeSet::new(),
    };
    let tool = import.run(base, tip, &chain)?;
    import.warn_unused_lock_positions();
    if !snapped.is_empty() {
        const SHOWN: usize = 6;
        let mut list = snapped.iter().take(SHOWN).cloned().collect::<Vec<_>>().join("; ");
        if snapped.len() > SHOWN {
            list.push_str(&format!("; and {} more", snapped.len() - SHOWN));
        }
        import.warnings.push(Warning {
            file: origin.to_string(),
            message: format!(
                "{} number(s) taken as exact, differing from a multiple of π/2 or from zero only by the \
                 rounding of their last digits (relative {ROUNDING:e}): {list}",
                snapped.len()
            ),
        });
    }
    let robot = Robot {
        name: urdf.name.clone(),
        joints: import.joints,
        gravity: [Geom::num(0.0), Geom::num(0.0), Geom::num(-9.81)],
        drive_terms: DriveTerms::DEFAULT,
        tool,
    };
    import.warnings.extend(motionless_joint_warnings(&robot, origin));
    Ok((robot, import.warnings))
}

fn urdf_error(file: &str, message: String) -> DescriptionError {
    DescriptionError::Urdf { file: file.to_string(), message }
}

fn type_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

/// Makes exact what a file states up to rounding (see [`ROUNDING`]): origin angles (`rpy`) within it of a multiple
/// of π/2 become that multiple, components of an `xyz` or an axis within it of the vector's length become zero.
/// Returns one line per changed number, naming its place.
fn snap_published_numbers(urdf: &mut urdf_rs::Robot) -> Vec<String> {
    let mut changed = Vec::new();
    let pose = |p: &mut urdf_rs::Pose, place: &str, changed: &mut Vec<String>| {
        for (k, angle) in p.rpy.0.iter_mut().enumerate() {
            if let Some(exact) = snap_angle(*angle).filter(|e| e != angle) {
                // As written where it is near a quarter turn; a tiny angle with its exponent.
                let shown = if angle.abs() < 1e-4 { format!("{angle:e}") } else { format!("{angle}") };
                changed.push(format!("{place} rpy[{k}] {shown} → {}", quarter_turns(exact)));
                *angle = exact;
            }
        }
        snap_vector(&mut p.xyz.0, &format!("{place} xyz"), changed);
    };
    for joint in &mut urdf.joints {
        pose(&mut joint.origin, &format!("joint `{}` origin", joint.name), &mut changed);
        snap_vector(&mut joint.axis.xyz.0, &format!("joint `{}` axis", joint.name), &mut changed);
    }
    for link in &mut urdf.links {
        pose(&mut link.inertial.origin, &format!("link `{}` inertial origin", link.name), &mut changed);
    }
    changed
}

/// Zeroes the components of `v` within [`ROUNDING`] of its length.
fn snap_vector(v: &mut [f64; 3], place: &str, changed: &mut Vec<String>) {
    let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !norm.is_finite() {
        return;
    }
    for (k, x) in v.iter_mut().enumerate() {
        if *x != 0.0 && x.abs() <= ROUNDING * norm {
            changed.push(format!("{place}[{k}] {x:e} → 0"));
            *x = 0.0;
        }
    }
}

fn pose(p: &urdf_rs::Pose) -> Transform {
    Transform::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

fn list(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// The kinematic tree: links by name, the joint above each link, the joints below it.
struct Tree<'a> {
    urdf: &'a urdf_rs::Robot,
    file: &'a str,
    link_index: HashMap<&'a str, usize>,
    /// Per link: the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    /// Per link: the joints whose parent it is, in file order.
    child_joints: Vec<Vec<usize>>,
}

impl<'a> Tree<'a> {
    fn new(urdf: &'a urdf_rs::Robot, file: &'a str) -> Result<Self, DescriptionError> {
        let err = |m: String| urdf_error(file, m);
        if urdf.links.is_empty() {
            return Err(err("the robot has no links".to_string()));
        }
        let mut link_index = HashMap::new();
        for (k, link) in urdf.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), k).is_some() {
                return Err(err(format!("link `{}` is defined twice", link.name)));
            }
        }
        let mut joint_names = BTreeSet::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
        for (j, joint) in urdf.joints.iter().enumerate() {
            if !joint_names.insert(joint.name.as_str()) {
                return Err(err(format!("joint `{}` is defined twice", joint.name)));
            }
            let find = |role: &str, name: &str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| err(format!("joint `{}`: {role} link `{name}` is not defined", joint.name)))
            };
            let parent = find("parent", &joint.parent.link)?;
            let child = find("child", &joint.child.link)?;
            if let Some(other) = parent_joint[child] {
                return Err(err(format!(
                    "link `{}` is the child of two joints, `{}` and `{}`",
                    joint.child.link, urdf.joints[other].name, joint.name
                )));
            }
            parent_joint[child] = Some(j);
            child_joints[parent].push(j);
        }
        let tree = Tree { urdf, file, link_index, parent_joint, child_joints };
        // With one parent per link, a link that never reaches a root within n steps lies on a cycle.
        for k in 0..urdf.links.len() {
            let mut at = k;
            for _ in 0..=urdf.links.len() {
                match tree.parent_link(at) {
                    Some(p) => at = p,
                    None => break,
                }
            }
            if tree.parent_link(at).is_some() {
                return Err(err(format!("the joints form a cycle through link `{}`", urdf.links[at].name)));
            }
        }
        Ok(tree)
    }

    fn name(&self, link: usize) -> &'a str {
        &self.urdf.links[link].name
    }

    fn child(&self, joint: usize) -> usize {
        self.link_index[self.urdf.joints[joint].child.link.as_str()]
    }

    fn parent_link(&self, link: usize) -> Option<usize> {
        self.parent_joint[link].map(|j| self.link_index[self.urdf.joints[j].parent.link.as_str()])
    }

    fn base(&self, base: Option<&str>) -> Result<usize, DescriptionError> {
        if let Some(name) = base {
            return self
                .link_index
                .get(name)
                .copied()
                .ok_or_else(|| urdf_error(self.file, format!("base link `{name}` is not defined")));
        }
        let roots: Vec<usize> = (0..self.urdf.links.len()).filter(|&k| self.parent_joint[k].is_none()).collect();
        match roots.as_slice() {
            [root] => Ok(*root),
            _ => {
                let names: Vec<&str> = roots.iter().map(|&k| self.name(k)).collect();
                Err(urdf_error(
                    self.file,
                    format!("the URDF has several root links ({}): choose the base link", list(&names)),
                ))
            }
        }
    }

    fn tip(&self, base: usize, tip: Option<&str>) -> Result<usize, DescriptionError> {
        if let Some(name) = tip {
            return self.link_index.get(name).copied().ok_or_else(|| {
                urdf_error(
                    self.file,
                    format!("chain from `{}` does not reach tip `{name}`: no such link", self.name(base)),
                )
            });
        }
        let mut leaves = Vec::new();
        let mut stack = vec![base];
        while let Some(k) = stack.pop() {
            if self.child_joints[k].is_empty() {
                leaves.push(k);
            }
            stack.extend(self.child_joints[k].iter().rev().map(|&j| self.child(j)));
        }
        match leaves.as_slice() {
            [leaf] => Ok(*leaf),
            _ => {
                let names: Vec<&str> = leaves.iter().map(|&k| self.name(k)).collect();
                Err(urdf_error(
                    self.file,
                    format!(
                        "the tree below `{}` has several leaves ({}): choose the tip link",
                        self.name(base),
                        list(&names)
                    ),
                ))
            }
        }
    }

    /// The joints from `base` to `tip`, base first.
    fn chain(&self, base: usize, tip: usize) -> Result<Vec<usize>, DescriptionError> {
        let mut joints = Vec::new();
        let mut at = tip;
        while at != base {
            match (self.parent_joint[at], self.parent_link(at)) {
                (Some(j), Some(p)) => {
                    joints.push(j);
                    at = p;
                }
                _ => {
                    return Err(urdf_error(
                        self.file,
                        format!(
                            "chain from `{}` does not reach tip `{}`: the tip is not below the base",
                            self.name(base),
                            self.name(tip)
                        ),
                    ));
                }
            }
        }
        joints.reverse();
        Ok(joints)
    }

    /// The names of `link` and every link below it.
    fn subtree_names(&self, link: usize) -> Vec<&'a str> {
        let mut names = Vec::new();
        let mut stack = vec![link];
        while let Some(k) = stack.pop() {
            names.push(self.name(k));
            stack.extend(self.child_joints[k].iter().rev().map(|&j| self.child(j)));
        }
        names
    }
}

/// The state of one import: the joints built so far and the warnings.
struct Import<'t, 'a> {
    tree: &'t Tree<'a>,
    options: &'t UrdfOptions,
    file: &'t str,
    joints: Vec<Joint>,
    warnings: Vec<Warning>,
    /// Off-chain joints locked so far (to report lock positions that name none).
    locked: BTreeSet<String>,
}

impl Import<'_, '_> {
    fn err(&self, message: String) -> DescriptionError {
        urdf_error(self.file, message)
    }

    fn warn(&mut self, message: String) {
        self.warnings.push(Warning { file: self.file.to_string(), message });
    }

    /// Builds the chain's joints; returns the tip link's frame in the last movable link frame (the fixed joints after
    /// the last movable one composed).
    fn run(&mut self, base: usize, tip: usize, chain: &[usize]) -> Result<Transform, DescriptionError> {
        let urdf = self.tree.urdf;
        // `pending`: the current URDF link frame in the last movable link frame (the base frame before the first).
        let mut pending = Transform::IDENTITY;
        let mut target: Option<usize> = None;
        self.branches(base, &pending, target, chain)?;
        for &j in chain {
            let joint = &urdf.joints[j];
            let child = self.tree.child(j);
            match joint.joint_type {
                JointType::Fixed => {
                    pending = pending.compose(&pose(&joint.origin));
                    self.merge_link(child, &pending, target)?;
                }
                JointType::Revolute | JointType::Continuous | JointType::Prismatic => {
                    let built = self.movable_joint(j, pending.compose(&pose(&joint.origin)))?;
                    self.joints.push(built);
                    target = Some(self.joints.len() - 1);
                    pending = Transform::IDENTITY;
                }
                ref other => {
                    return Err(self.err(format!(
                        "joint `{}` on the chain from `{}` to `{}` has type `{}`: only revolute, continuous, \
                         prismatic and fixed joints are supported",
                        joint.name,
                        self.tree.name(base),
                        self.tree.name(tip),
                        type_name(other)
                    )));
                }
            }
            self.branches(child, &pending, target, chain)?;
        }
        if self.joints.is_empty() {
            return Err(self.err(format!(
                "the chain from `{}` to `{}` has no movable joint",
                self.tree.name(base),
                self.tree.name(tip)
            )));
        }
        Ok(pending)
    }

    /// Handles the joints below chain link `link` that are not on the chain; `at` is the pose of `link` in the
    /// frame of `target` (the base when `None`).
    fn branches(
        &mut self,
        link: usize,
        at: &Transform,
        target: Option<usize>,
        chain: &[usize],
    ) -> Result<(), DescriptionError> {
        let tree = self.tree;
        for &j in tree.child_joints[link].iter().filter(|j| !chain.contains(j)) {
            self.branch(j, at, target)?;
        }
        Ok(())
    }

    /// Merges (or drops) the off-chain subtree behind joint `j`, whose parent link has the pose `at` in `target`.
    fn branch(&mut self, j: usize, at: &Transform, target: Option<usize>) -> Result<(), DescriptionError> {
        let tree = self.tree;
        let joint = &tree.urdf.joints[j];
        let child = tree.child(j);
        let parent_name = &joint.parent.link;
        let child_pose = match joint.joint_type {
            JointType::Fixed => at.compose(&pose(&joint.origin)),
            ref kind => {
                let Some(t) = target else {
                    self.warn(format!(
                        "joint `{}` (off the chain, on link `{parent_name}`): ignored with the links behind it, \
                         which belong to the base",
                        joint.name
                    ));
                    return Ok(());
                };
                if self.options.off_chain == OffChain::Drop {
                    let names = tree.subtree_names(child);
                    self.warn(format!(
                        "joint `{}` (off the chain, on link `{parent_name}`): dropped, with links {}",
                        joint.name,
                        list(&names)
                    ));
                    return Ok(());
                }
                let (motion, what) = self.lock(joint, kind)?;
                self.locked.insert(joint.name.clone());
                let into = self.joints[t].link_name.clone();
                self.warn(format!(
                    "joint `{}` (off the chain, on link `{parent_name}`): {what}; link `{}` merged into link `{into}`",
                    joint.name,
                    tree.name(child)
                ));
                at.compose(&pose(&joint.origin)).compose(&motion)
            }
        };
        self.merge_link(child, &child_pose, target)?;
        for &below in &tree.child_joints[child] {
            self.branch(below, &child_pose, target)?;
        }
        Ok(())
    }

    /// The motion of a locked off-chain joint and a description of the lock for the warning.
    fn lock(&self, joint: &urdf_rs::Joint, kind: &JointType) -> Result<(Transform, String), DescriptionError> {
        let (lower, upper) = match kind {
            JointType::Revolute | JointType::Prismatic => (joint.limit.lower, joint.limit.upper),
            JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            other => {
                return Ok((Transform::IDENTITY, format!("type `{}`, locked at its origin pose", type_name(other))));
            }
        };
        let axis = self.unit_axis(joint)?;
        let requested = self.options.lock_positions.get(&joint.name).copied().unwrap_or(0.0);
        if !requested.is_finite() {
            return Err(self.err(format!("joint `{}`: lock position {requested} is not finite", joint.name)));
        }
        // max/min rather than clamp: no panic on an inverted or NaN range.
        let q = requested.max(lower).min(upper);
        let what = if q == requested {
            format!("locked at q = {q}")
        } else {
            format!("locked at q = {q} ({requested} clamped into [{lower}, {upper}])")
        };
        let motion = if *kind == JointType::Prismatic {
            Transform { translation: [axis[0] * q, axis[1] * q, axis[2] * q], ..Transform::IDENTITY }
        } else {
            let (s, c) = exact_sin_cos(q);
            Transform { rotation: axis_rotation(axis, s, c), translation: [0.0; 3] }
        };
        Ok((motion, what))
    }

    /// Adds the body of `link`, whose frame has the pose `at` in the frame of `target`, to that link.
    fn merge_link(&mut self, link: usize, at: &Transform, target: Option<usize>) -> Result<(), DescriptionError> {
        // Links before the first movable joint belong to the base: not part of the model.
        let Some(t) = target else { return Ok(()) };
        let body = self.link_inertia(link)?.transformed(&at.rotation, at.translation);
        let merged = self.joints[t].inertia.plus(&body);
        if merged.0.iter().any(|p| !p.is_finite()) {
            return Err(self.err(format!(
                "link \"{}\": merged into link \"{}\", its inertial parameters overflow: the numbers of its \
                 <inertial> or of the <origin> of the joints leading to it are too large",
                self.tree.name(link),
                self.joints[t].link_name
            )));
        }
        self.joints[t].inertia = merged;
        Ok(())
    }

    /// A movable chain joint with the link it carries.
    fn movable_joint(&mut self, j: usize, origin: Transform) -> Result<Joint, DescriptionError> {
        let joint = &self.tree.urdf.joints[j];
        let child = self.tree.child(j);
        let kind = if joint.joint_type == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        let axis = self.unit_axis(joint)?;
        let limits = self.limits(joint, kind)?;
        let drive = self.drive(joint)?;
        if let Some(mimic) = &joint.mimic {
            self.warn(format!(
                "joint `{}` mimics joint `{}`: imported as an independent joint",
                joint.name, mimic.joint
            ));
        }
        let inertia = self.link_inertia(child)?;
        if origin.rotation.iter().flatten().chain(&origin.translation).any(|x| !x.is_finite()) {
            return Err(self.err(format!(
                "joint \"{}\": <origin>: the pose of the joint frame (with the fixed joints before it) overflows: \
                 its numbers are too large",
                joint.name
            )));
        }
        Ok(Joint {
            name: joint.name.clone(),
            link_name: self.tree.name(child).to_string(),
            kind,
            geometry: JointGeometry::Frame { origin, axis },
            inertia,
            drive,
            limits,
        })
    }

    fn unit_axis(&self, joint: &urdf_rs::Joint) -> Result<[f64; 3], DescriptionError> {
        let [x, y, z] = joint.axis.xyz.0;
        let norm = (x * x + y * y + z * z).sqrt();
        if !(norm.is_finite() && norm > 1e-12) {
            return Err(
                self.err(format!("joint `{}`: axis ({x}, {y}, {z}) has no direction (zero or not finite)", joint.name))
            );
        }
        // An already unit axis is kept bit for bit, so (0, 0, 1) stays exact.
        if norm == 1.0 { Ok([x, y, z]) } else { Ok([x / norm, y / norm, z / norm]) }
    }

    fn limits(&mut self, joint: &urdf_rs::Joint, kind: JointKind) -> Result<Limits, DescriptionError> {
        let (range, sampling, default_velocity) = match kind {
            JointKind::Revolute => ((-PI, PI), "±π rad", DEFAULT_REVOLUTE_VELOCITY),
            JointKind::Prismatic => ((-1.0, 1.0), "±1 m", DEFAULT_PRISMATIC_VELOCITY),
        };
        let limit = &joint.limit;
        let position = if joint.joint_type == JointType::Continuous {
            range
        } else if limit.lower.is_nan() || limit.upper.is_nan() || limit.lower > limit.upper {
            return Err(self.err(format!(
                "joint `{}`: lower limit {} is not below upper limit {}",
                joint.name, limit.lower, limit.upper
            )));
        } else if limit.lower == limit.upper || !limit.lower.is_finite() || !limit.upper.is_finite() {
            self.warn(format!(
                "joint `{}`: no position range in the file (lower {}, upper {}): {sampling} used as sampling range",
                joint.name, limit.lower, limit.upper
            ));
            range
        } else {
            (limit.lower, limit.upper)
        };
        let velocity = match limit.velocity {
            v if v < 0.0 || v.is_nan() => {
                return Err(self.err(format!("joint `{}`: velocity limit {v} is negative or not a number", joint.name)));
            }
            v if v == 0.0 || v.is_infinite() => default_velocity,
            v => v,
        };
        let acceleration = (limit.acceleration.is_finite() && limit.acceleration > 0.0).then_some(limit.acceleration);
        Ok(Limits { position, velocity, acceleration })
    }

    fn drive(&self, joint: &urdf_rs::Joint) -> Result<Drive, DescriptionError> {
        let Some(dynamics) = &joint.dynamics else { return Ok(Drive::default()) };
        for (name, value) in [("damping", dynamics.damping), ("friction", dynamics.friction)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(self.err(format!("joint `{}`: {name} {value} is negative or not finite", joint.name)));
            }
        }
        Ok(Drive { viscous: dynamics.damping, coulomb: dynamics.friction, ..Drive::default() })
    }

    /// The checked inertia of a link in its own frame.
    fn link_inertia(&mut self, link: usize) -> Result<StandardInertia, DescriptionError> {
        let l = &self.tree.urdf.links[link];
        let name = &l.name;
        let inertial = &l.inertial;
        let mass = inertial.mass.value;
        let i = &inertial.inertia;
        let tensor = [[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]];
        match read_link_inertia(mass, tensor) {
            Ok(remarks) => {
                for remark in remarks {
                    self.warn(format!("link `{name}`: {remark}"));
                }
            }
            Err(InertiaFault::Mass(m) | InertiaFault::Tensor(m)) => {
                return Err(self.err(format!("link `{name}`: {m}")));
            }
        }
        let frame = pose(&inertial.origin);
        let standard =
            StandardInertia::from_com(mass, [0.0; 3], tensor).transformed(&frame.rotation, frame.translation);
        if standard.0.iter().any(|p| !p.is_finite()) {
            return Err(self.err(format!(
                "link \"{name}\": <inertial>: the inertial parameters about the link frame overflow: the mass, \
                 inertia or <origin xyz> are too large"
            )));
        }
        Ok(standard)
    }

    fn warn_unused_lock_positions(&mut self) {
        let unused: Vec<String> =
            self.options.lock_positions.keys().filter(|n| !self.locked.contains(*n)).cloned().collect();
        for name in unused {
            self.warn(format!("lock position for `{name}`: no such locked off-chain joint: ignored"));
        }
    }
}
