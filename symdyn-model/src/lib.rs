//! `RobotModel`: the small runtime trait that every generated model implements, so that controllers, simulators and
//! identification code are written once for any robot; and [`RobotKinematics`], its forward kinematics (link and
//! tip poses, the tip Jacobian and `J̇ q̇`), implemented by every generated model too.
//!
//! The trait lives in its own crate with no dependencies and no `std`, so that a crate running a model (a controller,
//! a simulator, firmware) depends on this trait alone and never on the symbolic engine that wrote the model: the
//! engine is needed only where the code is generated (`symdyn gen`, the `robot_model!` macro, a build script).
//! `symdyn::model` re-exports it.
//!
//! `N` is the number of joints, `B` the number of base parameters; both are const generics, so implementations work
//! on fixed-size arrays and allocate nothing.
//!
//! [`RobotDerivatives`] extends it with the partial derivatives of the inverse and forward dynamics.
//!
//! Beside the trait, the motion [`Phase`]s of a path and the [`TermKind`]s of the torque, with the one rule of
//! which phases a kind of term acts in ([`TermKind::phases`]); the `serde` feature derives their serialization.

#![no_std]

mod derivatives;
mod kinematics;
mod phase;

pub use derivatives::{DerivativeMatrix, RobotDerivatives};
pub use kinematics::{Pose, RobotKinematics};
pub use phase::{Phase, TermKind};

/// `sign(x)` with `sign(0) = 0` (unlike `f64::signum`, which gives 1 at +0): the Coulomb term of every model, the
/// symbolic one, the numeric recursions and the identification's friction columns alike. NaN gives 0.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A robot dynamic model in base-parameter form (see `symdyn::codegen`).
pub trait RobotModel<const N: usize, const B: usize> {
    /// The robot's name.
    fn name(&self) -> &'static str;
    /// Joint names.
    fn joint_names(&self) -> [&'static str; N];
    /// Base parameter names.
    fn base_parameter_names(&self) -> [&'static str; B];
    /// The base parameters of the description.
    fn nominal_base_parameters(&self) -> [f64; B];
    /// Joint position limits `[lower, upper]`.
    fn position_limits(&self) -> [[f64; 2]; N];
    /// Joint velocity limits.
    fn velocity_limits(&self) -> [f64; N];
    /// The inertia matrix `H(q)`, armature included.
    fn mass_matrix(&self, q: &[f64; N], beta: &[f64; B]) -> [[f64; N]; N];
    /// The Coriolis/centripetal matrix `C(q, q̇)` (Christoffel form).
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N], beta: &[f64; B]) -> [[f64; N]; N];
    /// The gravity torques `D(q)`.
    fn gravity_torques(&self, q: &[f64; N], beta: &[f64; B]) -> [f64; N];
    /// The inverse dynamics, drive terms included.
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], beta: &[f64; B]) -> [f64; N];
    /// The Slotine–Li base regressor `Y_b(q, q̇, q̇_r, q̈_r)`.
    fn slotine_li_regressor(&self, q: &[f64; N], qd: &[f64; N], qrd: &[f64; N], qrdd: &[f64; N]) -> [[f64; B]; N];
    /// The forward dynamics `q̈(q, q̇, τ)`.
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N], beta: &[f64; B]) -> [f64; N];
    /// Number of standard parameters.
    fn standard_parameter_count(&self) -> usize;
    /// Standard parameter names: per link `XXj XYj XZj YYj YZj ZZj MXj MYj MZj Mj` (link frame, Khalil's order),
    /// then joint by joint the drive terms present in the model (`IAj FVj FCj FOj`), in the order of
    /// [`RobotModel::base_parameters_of`]'s argument.
    fn standard_parameter_names(&self) -> &'static [&'static str];
    /// The description's standard parameters, in the order of [`RobotModel::standard_parameter_names`].
    fn nominal_standard_parameters(&self) -> &'static [f64];
    /// The base parameters of a standard parameter vector, or `None` if its length is not
    /// [`RobotModel::standard_parameter_count`].
    fn base_parameters_of(&self, pi: &[f64]) -> Option<[f64; B]>;
}
