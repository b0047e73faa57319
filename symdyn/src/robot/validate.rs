//! Physical checks of a description: errors for impossible values, warnings for values that are inconsistent but
//! common in published data.
//!
//! Errors: a negative or non-finite mass, an inertia tensor about the centre of mass with a negative principal moment.
//! Warnings (accepted as published): a negative principal moment within rounding, principal moments that violate the
//! triangle inequality, a massless link with a nonzero inertia, a nonzero drive value for a term the model does not
//! carry. [`read_link_inertia`] is the one check of a link's inertial data; the TOML and URDF readers word its
//! findings for their places.

use nalgebra::{Matrix3, SymmetricEigen};

use super::{DescriptionError, Robot};

/// Something accepted but worth telling the user, naming the link or joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// The file the description came from.
    pub file: String,
    /// What is odd, naming the link or joint.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "warning: {}: {}", self.file, self.message)
    }
}

/// Where a link sits in a description, for messages.
#[derive(Debug, Clone, Copy)]
pub struct LinkContext<'a> {
    /// File name.
    pub file: &'a str,
    /// 1-based joint number.
    pub joint: usize,
    /// Joint name.
    pub joint_name: &'a str,
    /// Name of the link the joint moves.
    pub link_name: &'a str,
}

impl LinkContext<'_> {
    /// An [`DescriptionError::InvalidField`] for this joint.
    pub fn invalid(&self, field: &str, message: String) -> DescriptionError {
        DescriptionError::InvalidField {
            file: self.file.to_string(),
            joint: self.joint,
            joint_name: self.joint_name.to_string(),
            field: field.to_string(),
            message,
        }
    }

    fn warning(&self, message: String) -> Warning {
        Warning {
            file: self.file.to_string(),
            message: format!("joint {} (`{}`), link `{}`: {message}", self.joint, self.joint_name, self.link_name),
        }
    }
}

/// Why a link's inertial data is refused, worded without the link's name (each format names the place).
#[derive(Debug, Clone, PartialEq)]
pub enum InertiaFault {
    /// The mass is negative or not finite.
    Mass(String),
    /// The inertia tensor is not that of a physical body, or cannot be read.
    Tensor(String),
}

/// The physical check of a link's inertial data, shared by every description format: `mass` (kg) and the inertia
/// tensor `inertia_com` about the centre of mass in link-frame axes (about the link-frame origin for a massless
/// link). Returns what is odd but accepted, each a sentence for a warning worded without the link's name.
///
/// Refused: a negative or non-finite mass or tensor entry, a tensor whose principal moments cannot be computed, a
/// negative principal moment beyond `1e-9 · max(1 kg m², Σ|moments|)`. Accepted with a remark: a negative moment
/// within that bound but beyond the rounding of the tensor's own scale (`1e-9 · Σ|moments|`; published tensors of
/// massless-looking links carry noise such as `ixz = 1.35525e-20`), principal moments violating the triangle
/// inequality, a massless link with a nonzero tensor — common in published tables and harmless to the model.
pub fn read_link_inertia(mass: f64, inertia_com: [[f64; 3]; 3]) -> Result<Vec<String>, InertiaFault> {
    if !mass.is_finite() || mass < 0.0 {
        return Err(InertiaFault::Mass(format!("the mass must be a finite number ≥ 0 kg, got {mass}")));
    }
    if inertia_com.iter().flatten().any(|x| !x.is_finite()) {
        return Err(InertiaFault::Tensor(format!("every inertia tensor entry must be finite, got {inertia_com:?}")));
    }
    let trace = inertia_com[0][0] + inertia_com[1][1] + inertia_com[2][2];
    let size: f64 = inertia_com.iter().flatten().map(|x| x.abs()).sum();
    if !trace.is_finite() || !size.is_finite() {
        return Err(InertiaFault::Tensor(format!("the inertia tensor entries {inertia_com:?} are too large")));
    }
    let moments = principal_moments(&inertia_com, trace.abs().max(1.0)).ok_or_else(|| {
        InertiaFault::Tensor(format!(
            "the principal moments of the inertia tensor {inertia_com:?} cannot be computed: its entries are too large"
        ))
    })?;
    let own: f64 = moments.iter().map(|m| m.abs()).sum();
    // Rounding, against the tensor's own scale but never below 1e-9 kg m².
    let tol = 1e-9 * own.max(1.0);
    let lowest = moments.iter().copied().fold(f64::INFINITY, f64::min);
    if lowest < -tol {
        return Err(InertiaFault::Tensor(format!(
            "the inertia tensor about the centre of mass has a negative principal moment: principal moments {}; a \
             physical body has none",
            triple(&moments)
        )));
    }
    let mut remarks = Vec::new();
    if lowest < -1e-9 * own {
        remarks.push(format!(
            "principal moment {} kg m² is negative by less than 1e-9 kg m² (principal moments {}): taken as rounding, \
             accepted as published",
            num(lowest),
            triple(&moments)
        ));
    }
    for k in 0..3 {
        // The other two in axis order.
        let (o1, o2) = match k {
            0 => (moments[1], moments[2]),
            1 => (moments[0], moments[2]),
            _ => (moments[0], moments[1]),
        };
        if moments[k] > o1 + o2 + tol {
            remarks.push(format!(
                "principal moments {} violate the triangle inequality ({} > {} + {}): accepted as published",
                triple(&moments),
                num(moments[k]),
                num(o1),
                num(o2)
            ));
            // At most one moment can exceed the sum of the other two when all are ≥ 0.
            break;
        }
    }
    if mass == 0.0 && inertia_com.iter().flatten().any(|&x| x != 0.0) {
        remarks.push(format!(
            "mass 0 with a nonzero inertia (principal moments {}): accepted as published",
            triple(&moments)
        ));
    }
    Ok(remarks)
}

/// Checks the inertial data of one link of a TOML description ([`read_link_inertia`]): errors name the field
/// (`link.mass`, `link.inertia`), warnings the joint and link.
pub fn check_link_inertia(
    ctx: &LinkContext<'_>,
    mass: f64,
    inertia_com: [[f64; 3]; 3],
) -> Result<Vec<Warning>, DescriptionError> {
    match read_link_inertia(mass, inertia_com) {
        Ok(remarks) => Ok(remarks.into_iter().map(|r| ctx.warning(r)).collect()),
        Err(InertiaFault::Mass(m)) => Err(ctx.invalid("link.mass", m)),
        Err(InertiaFault::Tensor(m)) => Err(ctx.invalid("link.inertia", m)),
    }
}

/// Warnings for drive values the model ignores: a joint with a nonzero armature, viscous, Coulomb or offset value
/// while that term is not in `robot.drive_terms`.
pub fn drive_term_warnings(robot: &Robot, file: &str) -> Vec<Warning> {
    let t = robot.drive_terms;
    let mut warnings = Vec::new();
    for (i, joint) in robot.joints.iter().enumerate() {
        let d = &joint.drive;
        let terms = [
            ("armature", t.armature, d.armature),
            ("viscous", t.viscous, d.viscous),
            ("coulomb", t.coulomb, d.coulomb),
            ("offset", t.offset, d.offset),
        ];
        for (name, present, value) in terms {
            if !present && value != 0.0 {
                warnings.push(Warning {
                    file: file.to_string(),
                    message: format!(
                        "drive term `{name}` is not in drive_terms: joint {} (`{}`)'s value {} is ignored by the model",
                        i + 1,
                        joint.name,
                        num(value)
                    ),
                });
            }
        }
    }
    warnings
}

/// A warning for the joints that move no inertia: joint `j` whose link and every link after it have no mass and no
/// inertia (all ten standard parameters zero) and which has no armature in the model. Its row and column of the
/// mass matrix are zero at every configuration, so `H` is singular and the forward dynamics (and whatever solves
/// with `H`) is undefined; the inverse dynamics, `H`, `C`, the gravity torques and the regressor are not affected.
/// Published URDFs carry such joints in placeholder fingers (`mass 0`, a zero tensor).
pub fn motionless_joint_warnings(robot: &Robot, file: &str) -> Vec<Warning> {
    let moves_inertia = |j: usize| {
        let armature = robot.drive_terms.armature && robot.joints[j].drive.armature != 0.0;
        armature || robot.joints[j..].iter().any(|k| k.inertia.0.iter().any(|&p| p != 0.0))
    };
    let still: Vec<usize> = (0..robot.joints.len()).filter(|&j| !moves_inertia(j)).collect();
    let Some(&first) = still.first() else { return Vec::new() };
    let names: Vec<String> = still.iter().map(|&j| format!("{} (`{}`)", j + 1, robot.joints[j].name)).collect();
    let links: Vec<String> = robot.joints[first..].iter().map(|k| format!("`{}`", k.link_name)).collect();
    vec![Warning {
        file: file.to_string(),
        message: format!(
            "joint{} {} move{} no inertia: the links from `{}` on ({}) have no mass and no inertia{}, so the mass \
             matrix is singular (zero row and column) and the forward dynamics is undefined (the inverse dynamics, H, \
             C, D and the regressor are not affected); end the chain before them (a URDF's --tip) or give the links \
             their inertial data",
            if still.len() == 1 { "" } else { "s" },
            names.join(", "),
            if still.len() == 1 { "s" } else { "" },
            robot.joints[first].link_name,
            links.join(", "),
            if robot.drive_terms.armature { " and the joints no armature" } else { "" },
        ),
    }]
}

/// Principal moments: the diagonal in axis order when the tensor is diagonal (so messages match the published table),
/// otherwise the eigenvalues in ascending order. `None` when the solver does not converge (entries so large that
/// they overflow): an iteration cap, because an unbounded solve on such input need not end.
fn principal_moments(i: &[[f64; 3]; 3], scale: f64) -> Option<[f64; 3]> {
    let off = [i[0][1], i[0][2], i[1][2], i[1][0], i[2][0], i[2][1]];
    if off.iter().all(|x| x.abs() <= 1e-12 * scale) {
        return Some([i[0][0], i[1][1], i[2][2]]);
    }
    // Symmetrise: the tensor comes from a file and the eigen-solver reads only one triangle.
    let m = Matrix3::from_fn(|r, c| 0.5 * (i[r][c] + i[c][r]));
    let v = SymmetricEigen::try_new(m, f64::EPSILON, 1000)?.eigenvalues;
    let mut e = [v[0], v[1], v[2]];
    if e.iter().any(|x| !x.is_finite()) {
        return None;
    }
    e.sort_by(|a, b| a.total_cmp(b));
    Some(e)
}

/// A number for a message: 6 significant digits, shortest form (`0.35`, `0`), with an exponent below 1e-4 or from
/// 1e7 in magnitude (`1.2e-7`).
fn num(x: f64) -> String {
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    // −0 reads as a sign error in a message.
    let rounded = if rounded == 0.0 { 0.0 } else { rounded };
    if rounded != 0.0 && !(1e-4..1e7).contains(&rounded.abs()) { format!("{rounded:e}") } else { format!("{rounded}") }
}

fn triple(v: &[f64; 3]) -> String {
    format!("({}, {}, {})", num(v[0]), num(v[1]), num(v[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const CTX: LinkContext<'static> = LinkContext { file: "t.toml", joint: 2, joint_name: "q2", link_name: "arm" };

    fn diag(a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
        [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]
    }

    #[test]
    fn consistent_link_has_no_warning() {
        let w = check_link_inertia(&CTX, 2.0, diag(0.1, 0.2, 0.25));
        assert_eq!(w, Ok(vec![]));
    }

    #[test]
    fn triangle_violation_is_a_warning_in_axis_order() {
        let w = check_link_inertia(&CTX, 1.0, diag(0.0, 0.35, 0.0)).expect("accepted");
        assert_eq!(w.len(), 1, "got {w:?}");
        assert_eq!(
            w[0].message,
            "joint 2 (`q2`), link `arm`: principal moments (0, 0.35, 0) violate the triangle inequality \
             (0.35 > 0 + 0): accepted as published"
        );
    }

    #[test]
    fn massless_link_with_inertia_is_a_warning() {
        let w = check_link_inertia(&CTX, 0.0, diag(0.1, 0.1, 0.1)).expect("accepted");
        assert_eq!(w.len(), 1, "got {w:?}");
        assert!(w[0].message.contains("mass 0 with a nonzero inertia"), "got {}", w[0].message);
    }

    #[test]
    fn negative_eigenvalue_of_a_full_tensor_is_an_error() {
        // Eigenvalues of [[1, 2], [2, 1]] are 3 and −1.
        let i = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let err = check_link_inertia(&CTX, 1.0, i).expect_err("negative principal moment");
        let text = err.to_string();
        assert!(text.contains("link.inertia") && text.contains("(-1, 1, 3)"), "got {text}");
    }

    #[test]
    fn huge_entries_do_not_hang() {
        for x in [1e308, 1e307, 1e200] {
            // Eigenvalues x·(1 − √2), x, x·(1 + √2): an error whether or not the solver copes.
            let i = [[x, x, 0.0], [x, x, x], [0.0, x, x]];
            assert!(check_link_inertia(&CTX, 1.0, i).is_err(), "{x}");
        }
    }

    #[test]
    fn noise_on_a_zero_tensor_reads_as_the_zero_tensor() {
        // As published in the iCub URDF of example-robot-data (link `l_ankle_2`): eigenvalues ±1.36e-20 and 0.
        let i = [[0.0, 0.0, 1.35525e-20], [0.0, 0.0, 0.0], [1.35525e-20, 0.0, 0.0]];
        assert_eq!(check_link_inertia(&CTX, 0.2675, i), Ok(vec![]));
    }

    #[test]
    fn a_negative_moment_within_1e_9_is_a_warning_beyond_it_an_error() {
        let w = check_link_inertia(&CTX, 1.0, diag(-1e-10, 0.02, 0.02)).expect("accepted");
        assert_eq!(w.len(), 1, "got {w:?}");
        assert!(
            w[0].message.contains("principal moment -1e-10 kg m² is negative by less than 1e-9"),
            "{}",
            w[0].message
        );
        let err = check_link_inertia(&CTX, 1.0, diag(-2e-9, 0.02, 0.02)).expect_err("beyond 1e-9 kg m²");
        assert!(err.to_string().contains("negative principal moment"), "{err}");
    }

    #[test]
    fn rounding_noise_is_not_negative() {
        assert_eq!(check_link_inertia(&CTX, 1.0, diag(-1e-12, 0.2, 0.2)), Ok(vec![]));
    }
}
