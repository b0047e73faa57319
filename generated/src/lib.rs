//! The dynamic models of the built-in robots, as emitted by `symdyn gen`; this file is written by
//! `generated/regenerate` from the registry `robots::ALL`, do not edit by hand.
//!
//! One module per registry robot with a compiled model (`model = "Type"` in `robots::ALL`), each a unit type with the
//! model's constants and nonrecursive, allocation-free functions on fixed-size arrays, and its implementation of
//! [`symdyn_model::RobotModel`]. [`MODELS`] names them and [`for_each_model!`] hands every model's type to a macro,
//! so that code dispatching on a robot's name has no list of its own.
//!
//! Every file here is generated: never edit one by hand. After a change to the generator, to a robot description
//! or to the registry, regenerate all of them with the one command
//!
//! ```text
//! generated/regenerate
//! ```
//!
//! which runs the test `generated_fresh` (in `tests/`) with `SYMDYN_REGENERATE=1`; without it, that test replays
//! `symdyn gen ROBOT` in memory and fails when a file is stale. Each module carries `#[rustfmt::skip]`: the files are
//! prettyplease output, whose bytes do not depend on the installed rustfmt, and rustfmt would lay them out
//! differently (`cargo fmt --check` would fail).
//!
//! ```
//! use generated::Scara;
//! use symdyn_model::RobotModel;
//!
//! // The forward dynamics undoes the inverse dynamics (tests/generated_models.rs checks this at random states).
//! let beta = Scara.nominal_base_parameters();
//! let (q, qd, qdd) = ([0.1, 0.2, 0.05, 0.3], [0.5, -0.2, 0.1, 0.4], [1.0, 2.0, -0.5, 0.3]);
//! let tau = Scara.inverse_dynamics(&q, &qd, &qdd, &beta);
//! let back = Scara.forward_dynamics(&q, &qd, &tau, &beta);
//! assert!(back.iter().zip(&qdd).all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + b.abs())));
//! ```

/// The paper's 4-DOF SCARA, joints R R T R (standard DH).
#[rustfmt::skip]
pub mod scara;
pub use scara::Scara;

/// PUMA 560, 6 DOF, consensus parameters (standard DH).
#[rustfmt::skip]
pub mod puma560;
pub use puma560::Puma560;

/// PUMA 560 first 3 joints, wrist locked at zero and lumped into link 3.
#[rustfmt::skip]
pub mod puma560_3dof;
pub use puma560_3dof::Puma5603Dof;

/// 7-DOF arm with the Franka Emika Panda geometry (modified DH).
#[rustfmt::skip]
pub mod panda;
pub use panda::Panda;

/// PUMA 560 written as URDF (the same robot as `puma560`).
///
/// Its description names the robot after another one: the module's type `Puma560` is exported as `Puma560Urdf`.
#[rustfmt::skip]
pub mod puma560_urdf;
pub use puma560_urdf::Puma560 as Puma560Urdf;

/// EMPS benchmark axis: one horizontal prismatic joint with mass and friction.
#[rustfmt::skip]
pub mod emps;
pub use emps::Emps;

/// [`MODELS`] from the `module => Type` list of [`for_each_model!`].
macro_rules! model_names {
    ($($module:ident => $model:ident),* $(,)?) => {
        &[$(stringify!($module)),*]
    };
}

/// Calls the macro `$callback` with every compiled model as `module => Type,` in the registry's order (`scara =>
/// Scara, …`): the module is the robot's name (`generated::scara`), the type the crate's export (`generated::Scara`).
/// Code that must name each model's type, such as a dispatch by robot name over the const-generic
/// [`symdyn_model::RobotModel`], is so written once for every robot, present and future.
///
/// ```
/// macro_rules! names {
///     ($($module:ident => $model:ident),* $(,)?) => {
///         [$((stringify!($module), generated::$model::NAME)),*]
///     };
/// }
/// let names = generated::for_each_model!(names);
/// assert_eq!(names.len(), generated::MODELS.len());
/// assert!(names.contains(&("scara", "scara")));
/// ```
#[macro_export]
macro_rules! for_each_model {
    ($callback:ident) => {
        $callback! {
            scara => Scara,
            puma560 => Puma560,
            puma560_3dof => Puma5603Dof,
            panda => Panda,
            puma560_urdf => Puma560Urdf,
            emps => Emps,
        }
    };
}

/// The names of the robots with a compiled model, in the registry's order (`robots::ALL`).
pub const MODELS: &[&str] = for_each_model!(model_names);
