//! Rigid transforms with numeric entries and the elementary frames every description is built from: rotations
//! about x and z, translations, rotations about an arbitrary axis, and a frame with a given z axis. Exact (0, ±1)
//! where the angles are multiples of π/2 ([`exact_sin_cos`]), with the rounding a published number is read with
//! ([`ROUNDING`]).

/// The relative rounding below which a published number is taken as exact: an angle within `ROUNDING · max(1, |kπ/2|)`
/// of a multiple `kπ/2` of a right angle is that multiple, a vector component within `ROUNDING` of the vector's length
/// is zero.
///
/// Why this size: vendors write right angles to 12 significant digits or fewer (`1.57079632679` is off by
/// 4.9·10⁻¹² from π/2) and leave residues such as `6.12323e-17` (the cosine of π/2 in doubles); a number written to
/// fewer digits (`1.5708`, off by 3.7·10⁻⁶) is a different angle and is used as written. Taking such values as exact
/// changes the model by a small multiple of `ROUNDING` relative: against Pinocchio reading the same files as written
/// (`tests/independent/against_pinocchio.py`) the largest difference is 9·10⁻¹¹ of the largest torque, on a 7-joint
/// Baxter arm with seven such right angles.
pub const ROUNDING: f64 = 1e-11;

/// The multiple of π/2 within [`ROUNDING`] (relative) of `angle`, if any.
pub(crate) fn snap_angle(angle: f64) -> Option<f64> {
    let k = (angle / std::f64::consts::FRAC_PI_2).round();
    let exact = k * std::f64::consts::FRAC_PI_2;
    ((angle - exact).abs() <= ROUNDING * exact.abs().max(1.0)).then_some(exact)
}

/// `kπ/2` as text.
pub(crate) fn quarter_turns(exact: f64) -> String {
    let k = (exact / std::f64::consts::FRAC_PI_2).round() as i64;
    match k {
        0 => "0".into(),
        1 => "π/2".into(),
        -1 => "−π/2".into(),
        2 => "π".into(),
        -2 => "−π".into(),
        k if k % 2 == 0 => format!("{}π", k / 2),
        k => format!("{k}π/2"),
    }
}

/// Sine and cosine of an angle, exact (0, ±1) when the angle is a multiple of π/2 to within [`ROUNDING`]
/// (relative to the multiple, at least 1).
///
/// Description angles such as α = π/2 then give exact zeros, so that the symbolic model has no spurious
/// 6e-17 terms.
pub fn exact_sin_cos(angle: f64) -> (f64, f64) {
    if let Some(exact) = snap_angle(angle) {
        match ((exact / std::f64::consts::FRAC_PI_2).round() as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        angle.sin_cos()
    }
}

/// A 3×3 rotation matrix, row-major.
pub type Rotation = [[f64; 3]; 3];

/// The identity rotation.
pub const IDENTITY_ROTATION: Rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A rigid transform with numeric entries: `p' = rotation · p + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Rotation matrix, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation.
    pub translation: [f64; 3],
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform =
        Transform { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0; 3] };

    /// `self · other` (apply `other` first).
    pub fn compose(&self, other: &Transform) -> Transform {
        let mut rotation = [[0.0; 3]; 3];
        let mut translation = self.translation;
        for i in 0..3 {
            for j in 0..3 {
                rotation[i][j] = (0..3).map(|k| self.rotation[i][k] * other.rotation[k][j]).sum();
            }
            translation[i] += (0..3).map(|k| self.rotation[i][k] * other.translation[k]).sum::<f64>();
        }
        Transform { rotation, translation }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Transform {
        let mut rotation = [[0.0; 3]; 3];
        let mut translation = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                rotation[i][j] = self.rotation[j][i];
            }
        }
        for (i, t) in translation.iter_mut().enumerate() {
            *t = -(0..3).map(|k| rotation[i][k] * self.translation[k]).sum::<f64>();
        }
        Transform { rotation, translation }
    }

    /// Applies the transform to a point.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let mut out = self.translation;
        for (i, o) in out.iter_mut().enumerate() {
            *o += (0..3).map(|k| self.rotation[i][k] * p[k]).sum::<f64>();
        }
        out
    }

    /// Applies the rotation alone to a vector (a direction, a velocity).
    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| (0..3).map(|k| self.rotation[i][k] * v[k]).sum())
    }

    /// The URDF origin transform: translation `xyz`, rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
        let (sr, cr) = exact_sin_cos(rpy[0]);
        let (sp, cp) = exact_sin_cos(rpy[1]);
        let (sy, cy) = exact_sin_cos(rpy[2]);
        let rotation = [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ];
        Transform { rotation, translation: xyz }
    }
}

impl Transform {
    /// A pure rotation.
    pub fn rotation(rotation: Rotation) -> Transform {
        Transform { rotation, translation: [0.0; 3] }
    }

    /// A pure translation.
    pub fn translation(p: [f64; 3]) -> Transform {
        Transform { translation: p, ..Transform::IDENTITY }
    }

    /// `Rz(angle)`.
    pub fn rot_z(angle: f64) -> Transform {
        Transform::rotation(rot_z(angle))
    }

    /// `Rx(angle)`.
    pub fn rot_x(angle: f64) -> Transform {
        Transform::rotation(rot_x(angle))
    }
}

/// `Rz(angle)` (exact at multiples of π/2).
pub fn rot_z(angle: f64) -> Rotation {
    let (s, c) = exact_sin_cos(angle);
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// `Rx(angle)` (exact at multiples of π/2).
pub fn rot_x(angle: f64) -> Rotation {
    let (s, c) = exact_sin_cos(angle);
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

/// Rotation about a unit axis by an angle given by its sine and cosine (Rodrigues).
pub fn axis_rotation(axis: [f64; 3], s: f64, c: f64) -> Rotation {
    let [x, y, z] = axis;
    let v = 1.0 - c;
    [
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ]
}

/// `a · b`.
pub fn matmul(a: &Rotation, b: &Rotation) -> Rotation {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `aᵀ`.
pub fn transpose(a: &Rotation) -> Rotation {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

/// An orthonormal frame whose third axis is `w` (columns u, v, w), exact for coordinate axes.
pub fn frame_with_z(w: [f64; 3]) -> Rotation {
    let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let w = [w[0] / n, w[1] / n, w[2] / n];
    if (w[2] - 1.0).abs() < 1e-15 {
        return IDENTITY_ROTATION;
    }
    // The coordinate axis least aligned with w gives a well-conditioned u = normalize(e × w).
    let k = (0..3).min_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs())).unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let u = [e[1] * w[2] - e[2] * w[1], e[2] * w[0] - e[0] * w[2], e[0] * w[1] - e[1] * w[0]];
    let un = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = [u[0] / un, u[1] / un, u[2] / un];
    let v = [w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]];
    [[u[0], v[0], w[0]], [u[1], v[1], w[1]], [u[2], v[2], w[2]]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Rotation, b: &Rotation) -> bool {
        (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() < 1e-14))
    }

    #[test]
    fn elementary_rotations_are_the_axis_rotations_about_x_and_z() {
        for angle in [0.3, -1.2, 2.9] {
            let (s, c) = f64::sin_cos(angle);
            assert!(close(&rot_z(angle), &axis_rotation([0.0, 0.0, 1.0], s, c)));
            assert!(close(&rot_x(angle), &axis_rotation([1.0, 0.0, 0.0], s, c)));
        }
    }

    #[test]
    fn a_transform_composed_with_its_inverse_is_the_identity() {
        let t = Transform::from_xyz_rpy([0.1, -0.4, 0.7], [0.3, -0.8, 1.9]);
        let i = t.compose(&t.inverse());
        assert!(close(&i.rotation, &IDENTITY_ROTATION));
        assert!(i.translation.iter().all(|x| x.abs() < 1e-14), "{:?}", i.translation);
        assert!(close(&matmul(&t.rotation, &transpose(&t.rotation)), &IDENTITY_ROTATION));
    }

    #[test]
    fn the_frame_with_a_given_z_is_orthonormal_and_has_that_z() {
        for w in [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.3, -0.5, 0.81]] {
            let f = frame_with_z(w);
            let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            assert!((0..3).all(|i| (f[i][2] - w[i] / n).abs() < 1e-14), "{f:?}");
            assert!(close(&matmul(&f, &transpose(&f)), &IDENTITY_ROTATION));
        }
    }
}
