//! Symbolic link transforms and the partial (angular) velocities of every link frame (the paper's Appendix 2:
//! `ˢt_{i−1}`, `ˢd_{i−1}`), as exact polynomials in `S_i`, `C_i`, sliding `q_i` and the geometric symbols.

use super::transform::exact_sin_cos;
use crate::expr::{Poly, Var};
use crate::robot::{DhConvention, Geom, JointGeometry, JointKind, Robot};

/// A 3-vector of polynomials.
pub type Vec3 = [Poly; 3];

/// The geometric symbols of a robot (named lengths and gravity entries) with their values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SymbolTable {
    /// Symbol names; the index is the symbol's `Var::symbol` index.
    pub names: Vec<String>,
    /// Symbol values, same order.
    pub values: Vec<f64>,
}

impl SymbolTable {
    /// The polynomial of a geometric entry: its symbol (registered on first use) or its number.
    fn poly(&mut self, g: &Geom) -> Result<Poly, KinematicsError> {
        match &g.symbol {
            None => Ok(Poly::constant(g.value)),
            Some(name) => {
                if let Some(k) = self.names.iter().position(|n| n == name) {
                    if self.values[k] != g.value {
                        return Err(KinematicsError::SymbolValueConflict {
                            name: name.clone(),
                            first: self.values[k],
                            second: g.value,
                        });
                    }
                    return Ok(Poly::var(Var::symbol(k)));
                }
                self.names.push(name.clone());
                self.values.push(g.value);
                Ok(Poly::var(Var::symbol(self.names.len() - 1)))
            }
        }
    }
}

/// The geometric symbols of `robot` in the order the symbolic derivation meets them (per joint `d` then `a`, then
/// the gravity entries), without deriving anything.
pub fn symbol_table(robot: &Robot) -> Result<SymbolTable, KinematicsError> {
    let mut symbols = SymbolTable::default();
    for joint in &robot.joints {
        if let JointGeometry::Dh { a, d, .. } = &joint.geometry {
            symbols.poly(d)?;
            symbols.poly(a)?;
        }
    }
    for g in &robot.gravity {
        symbols.poly(g)?;
    }
    Ok(symbols)
}

/// Errors of the symbolic kinematics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// One symbol name is used with two different values.
    #[error("symbol `{name}` is given two values, {first} and {second}")]
    SymbolValueConflict {
        /// The symbol.
        name: String,
        /// The value first seen.
        first: f64,
        /// The conflicting value.
        second: f64,
    },
}

/// The symbolic transform from link frame `i−1` to link frame `i` and the axis joint `i` acts along.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkTransform {
    /// Rotation `R(i−1 → i)` (columns: the axes of frame `i` in frame `i−1`).
    pub rotation: [Vec3; 3],
    /// Origin of frame `i` in frame `i−1`.
    pub translation: Vec3,
    /// Unit joint axis in frame `i−1` coordinates.
    pub axis: Vec3,
    /// A point of the joint axis in frame `i−1` coordinates.
    pub axis_point: Vec3,
}

/// Kinematics of the whole chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// The geometric symbols met.
    pub symbols: SymbolTable,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// `T(i−1 → i)` per joint.
    pub transforms: Vec<LinkTransform>,
    /// Partial angular velocities: `omega[s][i]` = ∂ω_s/∂q̇_i in frame `s` coordinates (`i ≤ s`).
    pub omega: Vec<Vec<Vec3>>,
    /// Partial velocities of the frame origins: `velocity[s][i]` = ∂v_s/∂q̇_i in frame `s` coordinates.
    pub velocity: Vec<Vec<Vec3>>,
    /// The gravity vector in frame `s` coordinates.
    pub gravity: Vec<Vec3>,
}

fn zero3() -> Vec3 {
    [Poly::zero(), Poly::zero(), Poly::zero()]
}

/// `a × b`.
pub fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

/// `a + b`.
pub fn add3(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0].add(&b[0]), a[1].add(&b[1]), a[2].add(&b[2])]
}

/// `a − b`.
pub fn sub3(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0].sub(&b[0]), a[1].sub(&b[1]), a[2].sub(&b[2])]
}

/// `Rᵀ v`: a vector given in frame `i−1` expressed in frame `i`.
fn rotate_back(r: &[Vec3; 3], v: &Vec3) -> Vec3 {
    // r[row][col]; (Rᵀ v)_c = Σ_row r[row][c] v[row]
    std::array::from_fn(|c| r[0][c].mul(&v[0]).add(&r[1][c].mul(&v[1])).add(&r[2][c].mul(&v[2])))
}

fn c(x: f64) -> Poly {
    Poly::constant(x)
}

/// Sine and cosine of `q_j + offset` in the elementary functions of joint `j`.
fn joint_sin_cos(j: usize, offset: f64) -> (Poly, Poly) {
    let (so, co) = exact_sin_cos(offset);
    let (s, cq) = (Poly::var(Var::sin(j)), Poly::var(Var::cos(j)));
    (s.scale(co).add(&cq.scale(so)), cq.scale(co).sub(&s.scale(so)))
}

fn link_transform(robot: &Robot, j: usize, symbols: &mut SymbolTable) -> Result<LinkTransform, KinematicsError> {
    let joint = &robot.joints[j];
    match &joint.geometry {
        JointGeometry::Dh { convention, a, alpha, d, theta } => {
            let (st, ct) = match joint.kind {
                JointKind::Revolute => joint_sin_cos(j, theta.value),
                JointKind::Prismatic => {
                    let (s, cc) = exact_sin_cos(theta.value);
                    (c(s), c(cc))
                }
            };
            let dd = match joint.kind {
                JointKind::Revolute => symbols.poly(d)?,
                JointKind::Prismatic => Poly::var(Var::q(j)).add(&symbols.poly(d)?),
            };
            let aa = symbols.poly(a)?;
            let (sa, ca) = exact_sin_cos(alpha.value);
            Ok(match convention {
                DhConvention::Standard => LinkTransform {
                    rotation: [
                        [ct.clone(), st.scale(-ca), st.scale(sa)],
                        [st.clone(), ct.scale(ca), ct.scale(-sa)],
                        [c(0.0), c(sa), c(ca)],
                    ],
                    translation: [aa.mul(&ct), aa.mul(&st), dd],
                    axis: [c(0.0), c(0.0), c(1.0)],
                    axis_point: zero3(),
                },
                DhConvention::Modified => LinkTransform {
                    rotation: [
                        [ct.clone(), st.scale(-1.0), c(0.0)],
                        [st.scale(ca), ct.scale(ca), c(-sa)],
                        [st.scale(sa), ct.scale(sa), c(ca)],
                    ],
                    translation: [aa.clone(), dd.scale(-sa), dd.scale(ca)],
                    axis: [c(0.0), c(-sa), c(ca)],
                    axis_point: [aa, c(0.0), c(0.0)],
                },
            })
        }
        JointGeometry::Frame { origin, axis } => {
            let ro: [Vec3; 3] = std::array::from_fn(|r| std::array::from_fn(|k| c(origin.rotation[r][k])));
            let po: Vec3 = std::array::from_fn(|r| c(origin.translation[r]));
            let axis_parent: Vec3 = std::array::from_fn(|r| c((0..3).map(|k| origin.rotation[r][k] * axis[k]).sum()));
            let (rotation, translation) = match joint.kind {
                JointKind::Revolute => {
                    let (s, cq) = (Poly::var(Var::sin(j)), Poly::var(Var::cos(j)));
                    let v = Poly::one().sub(&cq);
                    let [x, y, z] = *axis;
                    // Rodrigues: c I + s [k×] + (1 − c) k kᵀ
                    let m: [[Poly; 3]; 3] = [
                        [cq.add(&v.scale(x * x)), v.scale(x * y).sub(&s.scale(z)), v.scale(x * z).add(&s.scale(y))],
                        [v.scale(y * x).add(&s.scale(z)), cq.add(&v.scale(y * y)), v.scale(y * z).sub(&s.scale(x))],
                        [v.scale(z * x).sub(&s.scale(y)), v.scale(z * y).add(&s.scale(x)), cq.add(&v.scale(z * z))],
                    ];
                    let rot = std::array::from_fn(|r| {
                        std::array::from_fn(|k| {
                            ro[r][0].mul(&m[0][k]).add(&ro[r][1].mul(&m[1][k])).add(&ro[r][2].mul(&m[2][k]))
                        })
                    });
                    (rot, po.clone())
                }
                JointKind::Prismatic => {
                    let qj = Poly::var(Var::q(j));
                    let t = std::array::from_fn(|r| po[r].add(&axis_parent[r].mul(&qj)));
                    (ro, t)
                }
            };
            Ok(LinkTransform { rotation, translation, axis: axis_parent, axis_point: po })
        }
    }
}

/// Derives the transforms, partial angular velocities, partial velocities and the gravity vector of every link
/// frame, by the forward recursion
/// `ω_s = Rᵀ(ω_{s−1} + z_s q̇_s)`, `v_s = Rᵀ(v_{s−1} + ω_{s−1} × p_s + z_s × (p_s − a_s) q̇_s)` (revolute) or
/// `+ z_s q̇_s` (prismatic), taken column by column in `q̇`.
pub fn derive(robot: &Robot) -> Result<Kinematics, KinematicsError> {
    let n = robot.dof();
    let mut symbols = SymbolTable::default();
    let mut transforms = Vec::with_capacity(n);
    for j in 0..n {
        transforms.push(link_transform(robot, j, &mut symbols)?);
    }
    let mut g_prev: Vec3 =
        [symbols.poly(&robot.gravity[0])?, symbols.poly(&robot.gravity[1])?, symbols.poly(&robot.gravity[2])?];
    let mut omega: Vec<Vec<Vec3>> = Vec::with_capacity(n);
    let mut velocity: Vec<Vec<Vec3>> = Vec::with_capacity(n);
    let mut gravity = Vec::with_capacity(n);
    for s in 0..n {
        let t = &transforms[s];
        let mut w_s = Vec::with_capacity(s + 1);
        let mut v_s = Vec::with_capacity(s + 1);
        for i in 0..s {
            let w_prev = &omega[s - 1][i];
            let v_prev = &velocity[s - 1][i];
            w_s.push(rotate_back(&t.rotation, w_prev));
            v_s.push(rotate_back(&t.rotation, &add3(v_prev, &cross(w_prev, &t.translation))));
        }
        match robot.joints[s].kind {
            JointKind::Revolute => {
                w_s.push(rotate_back(&t.rotation, &t.axis));
                let lever = sub3(&t.translation, &t.axis_point);
                v_s.push(rotate_back(&t.rotation, &cross(&t.axis, &lever)));
            }
            JointKind::Prismatic => {
                w_s.push(zero3());
                v_s.push(rotate_back(&t.rotation, &t.axis));
            }
        }
        g_prev = rotate_back(&t.rotation, &g_prev);
        gravity.push(g_prev.clone());
        omega.push(w_s);
        velocity.push(v_s);
    }
    Ok(Kinematics {
        symbols,
        kinds: robot.joints.iter().map(|j| j.kind).collect(),
        transforms,
        omega,
        velocity,
        gravity,
    })
}

/// `a · b`.
pub fn dot(a: &Vec3, b: &Vec3) -> Poly {
    a[0].mul(&b[0]).add(&a[1].mul(&b[1])).add(&a[2].mul(&b[2]))
}
