//! `RobotKinematics`: the forward kinematics every generated model implements — the pose of every link frame, the
//! tip's pose, its geometric Jacobian and `J̇ q̇` — on fixed-size arrays, without allocation.

/// A homogeneous rigid transform `[[R, p], [0, 1]]`, row-major: `x_base = R x + p` for a point given in the frame.
pub type Pose = [[f64; 4]; 4];

/// The forward kinematics of a serial robot with `N` joints (see `symdyn::codegen`).
///
/// Frames: the base frame of the description; link frame `j` is DH frame `j` (1-based in the description) or the
/// URDF child link frame of joint `j`; the tip is the last link frame moved by the description's tool transform
/// (`tool = { xyz, rpy }` in TOML, the `--tip` link of a URDF).
pub trait RobotKinematics<const N: usize> {
    /// Every link frame in the base frame, `T(0 ← F_j)(q)`, base outwards.
    fn link_poses(&self, q: &[f64; N]) -> [Pose; N];
    /// The tip frame in the base frame, `T(0 ← tip)(q)`.
    fn tip_pose(&self, q: &[f64; N]) -> Pose;
    /// The geometric Jacobian of the tip in the base frame: rows 0–2 the linear velocity of the tip origin, rows
    /// 3–5 the angular velocity, `[v; ω] = J(q) q̇`.
    fn tip_jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6];
    /// `J̇(q, q̇) q̇`, the tip's linear and angular acceleration at `q̈ = 0`: the acceleration is `J q̈ + J̇ q̇`.
    fn tip_jacobian_dot_qd(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6];
}
