//! Code generation: the base-parameter model of a robot as nonrecursive, allocation-free Rust.
//!
//! [`generate`] derives the model, its closed-form base parameters and the joint-frame chain, builds every function
//! in one hash-consed expression graph ([`graph`]) — a Newton–Euler recursion customized after Khalil & Kleinfinger
//! for the inverse dynamics and gravity, composite rigid bodies for the inertia matrix, the same recursion in its
//! Slotine–Li form for the Coriolis matrix (one column per `q̇_r = e_j`) and the base regressor (each link's wrench
//! regressor projected on the transported joint axes), the standard → base map, an unrolled LDLᵀ for the forward
//! dynamics, the forward kinematics of the description's link frames and of the tip with its Jacobian and `J̇ q̇`
//! (`kinematics.rs`) — takes common factors out of each function's sums ([`Graph::factor`]) and emits them on fixed-size
//! arrays with the base parameters `β` as a runtime argument. Sines and cosines are computed once per call, common
//! subexpressions are shared across all outputs of a function, and the operation counts are reported. The graph
//! builders and the emitter are internal; [`generate`], [`build`] and [`render_file`] are the surface.
//!
//! A [`Built`] model also evaluates its functions without compiling them ([`Built::evaluate`],
//! [`Built::evaluate_all`], `evaluate.rs`): the same graph, the same operations in the same order, so the values are
//! the emitted code's. `symdyn eval --generated` prints them, and the check against Pinocchio compares them.
//!
//! The `symdyn gen` command and the `robot_model!` macro both call [`generate`], so their outputs are the same.
//!
//! # Operation counts, and where they can still fall
//! PUMA 560 with 58 base parameters (drive terms included): inverse dynamics 531, mass matrix 331, gravity 78,
//! Coriolis matrix 1309, base regressor 767, forward dynamics 1008 (`symdyn gen puma560 --stats`; a test holds
//! them); kinematics: link poses 93, tip pose 89, tip Jacobian 92, `J̇ q̇` 215.
//! The 7-DOF Panda: 657 / 454 / 105 / 2451 / 1334 / 1368. Against the published SymPyBotics counts for the PUMA
//! (966 / 778 / 205 / 6453 / 1303) every function is below 0.6×. What brought them there: the products `ω_r,a ω_b`
//! formed once per link and shared by `U = ω̇̂_r + ω̂ ω̂_r` (the next origin's acceleration `U p`, the
//! first-moment force `U MS`) and by the Euler moment written out entry by entry; the linear reference velocity
//! eliminated from the Slotine–Li recursion; the regressor's per-link wrench regressors projected once per
//! (joint, link) pair on the transported axes instead of carried through the backward recursion column by column;
//! across parallel joints (the PUMA's 2 and 3) one rotation by `q₋ + q` of the angular velocity and acceleration
//! of the link before both (sine and cosine of the sum not counted); the halves of the Slotine–Li products
//! `P_ab = ½ (U_ab + U_ba)` and `Φ = ½ (U_cb − U_bc)` left to the inertia parameter they multiply (halved once per
//! call, not once per column and link); `U₂₂` of a link behind an axis-permuting joint taken from the previous
//! link's diagonal (the rotation about `z` keeps the planar dot product `ω_r,x ω_x + ω_r,y ω_y`); each column of the
//! Coriolis matrix built the cheapest of four ways — `C(q, q̇) e_j` or, by the symmetry of the Christoffel
//! symbols, `C(q, e_j) q̇` (the dense `ω` of every link then the reference velocity, shared by all columns), the
//! rows above the diagonal projected on the transported axes or carried down by the backward recursion (1367 →
//! 1309; Panda 2577 → 2451).
//! Ideas not yet taken: the Coriolis matrix (2.5 inverse dynamics) still runs one reference recursion per column —
//! a composite (CRBA-like) Christoffel recursion that shares the composite `B` across columns (Echeandia & Wensing
//! 2021) would cut the per-(column, link) wrenches, but in link coordinates the 6 × 6 composites cost more than the
//! 21 link visits they replace on a 6-joint arm; so does the bilinear part of each link's Slotine–Li wrench formed
//! once per link as a 3 × 3 map of `ω` applied to each column's transported axis (about 45 operations per link
//! against about 15 saved per dense (column, link) pair); `C` as half the derivative of `C(q, q̇) q̇` with respect to
//! `q̇` takes 1420 in forward mode and 1717 in reverse mode (PUMA 560, against 1367 then).
//!
//! Where the inverse dynamics' operations go (PUMA 560, 531): links 2–6 take 64, 80, 97, 90, 84, the backward
//! pass 77 (about 15 per joint once pruned), the drive terms 38. A middle link keeps 7 base parameters in its joint
//! frame (`XXR XY XZ YZ ZZR MXR MY`; `YY`, `MZ`, `M` are grouped away) and spends 51 on its motion — `ω` 7, `ω̇` 11,
//! the products `ω_a ω_b` and `U` 15, the next origin's `Rᵀ(V̇ + U p)` 18 — and 46 on its wrench: `U MS` 9, the Euler
//! moment 29, `MS × V̇` 8. The 7 parameters meet 24 (parameter, wrench component) pairs and the backward pass needs
//! every component, so 24 products by β per link are the least this recursion can do; its shape is at its floor, and
//! a count much below 531 needs another algorithm, not an edit. What is left: one rotation by `q₂ + q₃` in the
//! backward pass (about −4: the projection on joint 1's axis of the wrench of links 3–6); `sin² + cos² = 1` does not
//! pay, since links 2 and 3 need `ω_x²` and `ω_y²` one by one (for `U₀₀`, `U₁₁`) and writing them with
//! `cos 2(q₂ + q₃)` takes 9 operations where they take 6 (sine and cosine are free in this count, the products and
//! sums around them are not).
//!
//! Where a count near 0.45× SymPyBotics' lies. Counted the same way over symmetric links — every link's `XY`,
//! `XZ`, `YZ` and `MY` fixed at zero — the recursion takes 358 for the PUMA 560 with drive terms (320 without;
//! Coriolis matrix 905) and 299 (169 multiplications, 130 additions) for the geometry of the Stäubli RX-90 (modified
//! DH, `α = 0, −90°, 0, 90°, −90°, 90°`, `d₃ = r₄ = 0.45`), where with every base parameter a runtime input it takes
//! 474 (241, 233); the customized recursion of the textbooks, counted by hand on the RX-90 with all its base
//! parameters, takes about 497. So a count at or below 435 for the PUMA is reached over symmetric links (358), not
//! with `β` a runtime argument (a real arm's identified parameters are not symmetric), where this recursion stands at
//! 531. (Measured by replacing those parameters with the graph's zero in `builders::base_link_parameters`; the
//! generator has no such option, since the model would then silently ignore entries of `β`.)
//!
//! The derivative functions (built in `derivatives.rs`): `inverse_dynamics_derivatives` 2591 (4.88× the
//! inverse dynamics) and `forward_dynamics_derivatives` 4263 for the PUMA 560; 4253 (6.5×) and 6758 for the 7-DOF
//! Panda. They are the graph's reverse-mode derivatives of the Newton–Euler recursion, one pass per joint torque for
//! all of `q` and `q̇` (a node's adjoint terms grouped by adjoint, and a product with `sin q_k` or `cos q_k` handing
//! its adjoint straight to `q_k`, so that a rotation's derivative is its other output, as in forward mode), or its
//! forward-mode derivatives, one pass per `q_j` and per `q̇_j`, whichever is cheaper (reverse mode on every built-in
//! robot; forward mode takes 7–25 % more). Not yet taken: the analytic recursion of Carpentier & Mansard (2018),
//! whose `O(n²)` part is one dot product of 6-vectors per (joint, joint) pair, in a common frame (it needs the
//! world-frame inertias and a composite of the 6 × 6 velocity-dependent maps, which cost more than the local-frame
//! recursion in this graph unless shared); `∂τ/∂q̇ = 2 C + diag(Fv)` from the Coriolis matrix costs more than
//! forward mode (3046 against 2999 for the PUMA).

pub(crate) mod builders;
pub(crate) mod derivatives;
pub(crate) mod emit;
pub(crate) mod evaluate;
pub mod graph;
pub(crate) mod kinematics;

use std::collections::BTreeMap;

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::dynamics::{ModelError, NumericModel};
use crate::kinematics::joint_frames::{JointFrame, joint_frame_chain};
use crate::params::grouping::{BaseColumnSource, GroupingError, GroupingOptions, group_parameters};
use crate::robot::Robot;
use builders::{JointSignals, LinkParameters};
use emit::{Arg, Function, MathLib, Output};
use graph::{Graph, Id, Input, OpCount};

pub use evaluate::{EvaluateError, Evaluation, FunctionTape, Inputs, Tape, Value};

/// Options of the generator.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CodegenOptions {
    /// The generated type's name (default: the robot's name in CamelCase).
    pub type_name: Option<String>,
    /// Emit `no_std` code: `libm` for sin/cos/sqrt. The runtime traits ([`RobotModel`](symdyn_model::RobotModel),
    /// [`RobotDerivatives`](symdyn_model::RobotDerivatives), [`RobotKinematics`](symdyn_model::RobotKinematics))
    /// are `no_std` and implemented either way, so the crate including the code depends on `symdyn-model`.
    pub no_std: bool,
}

/// Operation counts of the generated functions.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Robot name.
    pub robot: String,
    /// Number of joints.
    pub dof: usize,
    /// Number of base parameters.
    pub base: usize,
    /// Per function name (`inverse_dynamics`, `mass_matrix`, `coriolis_matrix`, `gravity_torques`,
    /// `slotine_li_regressor`, `forward_dynamics`, `link_poses`, `tip_pose`, `tip_jacobian`, `tip_jacobian_dot_qd`,
    /// `inverse_dynamics_derivatives`, `forward_dynamics_derivatives`), its operation count.
    pub functions: BTreeMap<String, OpCount>,
    /// The largest constant left out of the code as negligible ([`NEGLIGIBLE`]); `None` when nothing was dropped.
    pub largest_dropped: Option<DroppedTerm>,
}

/// A generated model.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The items: the type, its constants and functions, and the runtime-trait implementation.
    pub tokens: TokenStream,
    /// The operation counts.
    pub stats: Stats,
    /// The generated type's name.
    pub type_name: String,
}

/// Errors of the generator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodegenError {
    /// The derivation failed.
    #[error("cannot derive the model: {0}")]
    Model(#[from] ModelError),
    /// The base parameters could not be grouped.
    #[error("cannot group the base parameters: {0}")]
    Grouping(#[from] GroupingError),
    /// The requested type name is not a Rust identifier.
    #[error("`{0}` is not a valid Rust type name")]
    TypeName(String),
    /// No type name was given and the robot's name in CamelCase is not a Rust identifier (`self` gives `Self`, a
    /// keyword).
    #[error(
        "the generated type is named after the robot, and the robot name `{robot}` gives `{type_name}`, which is not \
         a valid Rust type name (a keyword, or not an identifier): rename the robot or give another type name"
    )]
    RobotNameNotAType {
        /// The robot's name, as in its description.
        robot: String,
        /// Its CamelCase.
        type_name: String,
    },
}

/// The robot's name in CamelCase: `puma560_3dof` → `Puma5603Dof`.
pub fn camel_case(name: &str) -> String {
    let mut out = String::new();
    for part in name.split(|c: char| !c.is_ascii_alphanumeric()).filter(|p| !p.is_empty()) {
        let mut upper = true;
        for ch in part.chars() {
            if upper && ch.is_ascii_alphabetic() {
                out.push(ch.to_ascii_uppercase());
                upper = false;
            } else {
                out.push(ch);
            }
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "Robot");
    }
    out
}

fn valid_type_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && syn::parse_str::<syn::Ident>(s).is_ok()
}

fn inputs(g: &mut Graph, make: impl Fn(usize) -> Input, n: usize) -> Vec<Id> {
    (0..n).map(|i| g.input(make(i))).collect()
}

/// The functions of a model built in one expression graph, before emission (also what tests evaluate directly).
#[derive(Debug, Clone)]
pub struct Built {
    /// The graph holding every function.
    pub graph: Graph,
    /// The functions, in emission order.
    pub functions: Vec<Function>,
    /// The model they were built from (evaluated by recursions; nothing is expanded).
    pub model: NumericModel,
    /// Its closed-form base parameters (the `beta` of the functions).
    pub grouping: crate::params::grouping::Grouping,
    /// The largest constant left out as negligible ([`NEGLIGIBLE`]), if any.
    pub largest_dropped: Option<DroppedTerm>,
}

impl Built {
    /// The function called `name`.
    pub fn function(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }
}

/// Builds every generated function of `robot` in one graph.
pub fn build(robot: &Robot) -> Result<Built, CodegenError> {
    let model = NumericModel::new(robot)?;
    let grouping = group_parameters(&model, robot, &GroupingOptions::default())?;
    let mut chain = joint_frame_chain(&model, robot);
    let (n, b, p) = (model.dof(), grouping.parameters.len(), model.layout.len());
    let mut gravity = [robot.gravity[0].value, robot.gravity[1].value, robot.gravity[2].value];
    let largest_dropped = drop_negligible(&mut chain, &mut gravity);

    let mut g = Graph::new();
    let motions = builders::motions(&mut g, &chain);
    let params: LinkParameters = builders::base_link_parameters(&mut g, &grouping, &model.layout, n);
    let zeros = vec![g.zero(); n];
    let q_d = inputs(&mut g, Input::Qd, n);
    let q_dd = inputs(&mut g, Input::Qdd, n);

    // Inverse dynamics.
    let rigid = builders::newton_euler(
        &mut g,
        &motions,
        &params,
        &JointSignals { qd: q_d.clone(), qdd: q_dd.clone() },
        Some(gravity),
    );
    let drives = builders::drive_terms(&mut g, &params, &q_d, &q_dd, &q_d);
    let tau: Vec<Id> = rigid.iter().zip(&drives).map(|(&a, &d)| g.add(a, d)).collect();

    // Gravity.
    let grav = builders::newton_euler(
        &mut g,
        &motions,
        &params,
        &JointSignals { qd: zeros.clone(), qdd: zeros.clone() },
        Some(gravity),
    );

    // Inertia matrix.
    let h = builders::composite_inertia(&mut g, &motions, &params);

    // Coriolis matrix: the Slotine–Li recursion with q̇_r = e_j for column j.
    let coriolis = builders::coriolis_matrix(&mut g, &motions, &params, &q_d);

    // Base regressor: the Slotine–Li torque (drive terms of q̇_r, q̈_r included) is linear in the base parameters, and
    // a link parameter enters only its own link's wrench. Its column is that wrench's derivative with respect to the
    // parameter, projected on the transported axis of each joint at or above the link; a drive parameter's column
    // is the derivative of the drive terms.
    let q_rd = inputs(&mut g, Input::Qrd, n);
    let q_rdd = inputs(&mut g, Input::Qrdd, n);
    let wrenches = builders::link_wrenches(&mut g, &motions, &params, &q_d, &q_rd, &q_rdd, Some(gravity));
    let sl_drives = builders::drive_terms(&mut g, &params, &q_rd, &q_rdd, &q_rd);
    let axes = builders::transported_axes(&mut g, &motions);
    let mut regressor = vec![vec![g.zero(); b]; n];
    for (k, parameter) in grouping.parameters.iter().enumerate() {
        match parameter.source {
            BaseColumnSource::JointFrame { link, .. } => {
                let w = wrenches[link];
                let flat = [w.0[0], w.0[1], w.0[2], w.1[0], w.1[1], w.1[2]];
                let d = g.derivative(&flat, Input::Beta(k));
                let y = ([d[0], d[1], d[2]], [d[3], d[4], d[5]]);
                for i in 0..=link {
                    regressor[i][k] = builders::project(&mut g, &axes[i][link - i], &y);
                }
            }
            BaseColumnSource::Drive { .. } => {
                let d = g.derivative(&sl_drives, Input::Beta(k));
                for i in 0..n {
                    regressor[i][k] = d[i];
                }
            }
        }
    }

    // Standard → base.
    let k = grouping.k_matrix(&model);
    let pi = inputs(&mut g, Input::Pi, p);
    let beta_of_pi: Vec<Id> = (0..b)
        .map(|r| {
            let terms: Vec<Id> = (0..p)
                .map(|c| {
                    let kc = g.constant(k[(r, c)]);
                    g.mul(kc, pi[c])
                })
                .collect();
            g.sum(&terms)
        })
        .collect();

    // Forward dynamics: H q̈ = τ − (C q̇ + D + drives without armature).
    let tau_in = inputs(&mut g, Input::Tau, n);
    let bias_rigid = builders::newton_euler(
        &mut g,
        &motions,
        &params,
        &JointSignals { qd: q_d.clone(), qdd: zeros.clone() },
        Some(gravity),
    );
    let bias_drives = builders::drive_terms(&mut g, &params, &q_d, &zeros, &q_d);
    let rhs: Vec<Id> = (0..n)
        .map(|i| {
            let bias = g.add(bias_rigid[i], bias_drives[i]);
            g.sub(tau_in[i], bias)
        })
        .collect();
    let qdd_out = builders::ldlt_solve(&mut g, &h, &rhs);

    // Kinematics of the description's link frames and of the tip.
    let kin = kinematics::chain_kinematics(&mut g, &chain, &robot.tool, &q_d);
    // Derivatives of the inverse dynamics (at the input q̈) and of the forward dynamics (at q̈ = FD(q, q̇, τ)).
    let (dtau_dq, dtau_dqd) = derivatives::inverse_dynamics_derivatives(&mut g, &motions, &params, &q_d, gravity);
    let fd_dtau_dq = derivatives::at_accelerations(&mut g, &dtau_dq, &qdd_out);
    let fd_dtau_dqd = derivatives::at_accelerations(&mut g, &dtau_dqd, &qdd_out);
    let hinv = derivatives::inverse_inertia(&mut g, &h);
    let (dqdd_dq, dqdd_dqd) = derivatives::forward_dynamics_derivatives(&mut g, &hinv, &fd_dtau_dq, &fd_dtau_dqd);

    let arg = |name: &'static str, len: usize| Arg { name, len };
    let functions: Vec<Function> =
        vec![
        Function {
            name: "mass_matrix",
            doc: " The inertia matrix `H(q)` (armature on the diagonal) for base parameters `beta`.".into(),
            args: vec![arg("q", n), arg("beta", b)],
            output: Output::Matrix(h.clone()),
        },
        Function {
            name: "coriolis_matrix",
            doc: " The Coriolis/centripetal matrix `C(q, qd)` in Christoffel form (`Ḣ − 2C` skew-symmetric).".into(),
            args: vec![arg("q", n), arg("qd", n), arg("beta", b)],
            output: Output::Matrix(coriolis),
        },
        Function {
            name: "gravity_torques",
            doc: " The gravity torques `D(q)`.".into(),
            args: vec![arg("q", n), arg("beta", b)],
            output: Output::Vector(grav),
        },
        Function {
            name: "inverse_dynamics",
            doc: " `τ = H q̈ + C q̇ + D + Ia q̈ + Fv q̇ + Fc sign(q̇) + Fo` for base parameters `beta`.".into(),
            args: vec![arg("q", n), arg("qd", n), arg("qdd", n), arg("beta", b)],
            output: Output::Vector(tau),
        },
        Function {
            name: "slotine_li_regressor",
            doc:
                " The base regressor `Y_b(q, q̇, q̇_r, q̈_r)`: `Y_b β = H q̈_r + C(q, q̇) q̇_r + D + drive terms(q̇_r, q̈_r)`."
                    .into(),
            args: vec![arg("q", n), arg("qd", n), arg("qrd", n), arg("qrdd", n)],
            output: Output::Matrix(regressor),
        },
        Function {
            name: "base_parameters",
            doc: " The base parameters `β = K π` of standard parameters `pi`.".into(),
            args: vec![arg("pi", p)],
            output: Output::Vector(beta_of_pi),
        },
        Function {
            name: "forward_dynamics",
            doc: " The joint accelerations `q̈` for torques `tau`: `H q̈ = τ − h` solved by an unrolled LDLᵀ.".into(),
            args: vec![arg("q", n), arg("qd", n), arg("tau", n), arg("beta", b)],
            output: Output::Vector(qdd_out),
        },
        Function {
            name: "link_poses",
            doc: " Every link frame in the base frame, `T(0 ← F_j)(q)` as homogeneous 4 × 4 matrices (DH frame `j`, \
                  URDF child link frame of joint `j`)."
                .into(),
            args: vec![arg("q", n)],
            output: Output::Matrices(kin.link_poses),
        },
        Function {
            name: "tip_pose",
            doc: " The tip frame in the base frame, `T(0 ← tip)(q)` as a homogeneous 4 × 4 matrix: the last link frame \
                  composed with the description's tool transform."
                .into(),
            args: vec![arg("q", n)],
            output: Output::Matrix(kin.tip_pose),
        },
        Function {
            name: "tip_jacobian",
            doc: " The geometric Jacobian `J(q)` of the tip in the base frame: rows 0–2 the linear velocity of the tip \
                  origin, rows 3–5 the angular velocity, per unit joint velocity."
                .into(),
            args: vec![arg("q", n)],
            output: Output::Matrix(kin.tip_jacobian),
        },
        Function {
            name: "tip_jacobian_dot_qd",
            doc: " `J̇(q, q̇) q̇`: the tip's linear and angular acceleration at `q̈ = 0` (base frame), so that the tip \
                  acceleration is `J q̈ + J̇ q̇`."
                .into(),
            args: vec![arg("q", n), arg("qd", n)],
            output: Output::Vector(kin.tip_jacobian_dot_qd),
        },
        Function {
            name: "inverse_dynamics_derivatives",
            doc: INVERSE_DYNAMICS_DERIVATIVES_DOC.into(),
            args: vec![arg("q", n), arg("qd", n), arg("qdd", n), arg("beta", b)],
            output: Output::Tuple(vec![dtau_dq, dtau_dqd]),
        },
        Function {
            name: "forward_dynamics_derivatives",
            doc: FORWARD_DYNAMICS_DERIVATIVES_DOC.into(),
            args: vec![arg("q", n), arg("qd", n), arg("tau", n), arg("beta", b)],
            output: Output::Tuple(vec![dqdd_dq, dqdd_dqd, hinv]),
        },
    ];
    let functions = functions.into_iter().map(|f| factored(&mut g, f)).collect();
    Ok(Built { graph: g, functions, model, grouping, largest_dropped })
}

/// `f` with common factors taken out of its sums ([`Graph::factor`], over the function's own nodes, so that what
/// another function shares does not count as shared).
fn factored(g: &mut Graph, mut f: Function) -> Function {
    let factored = g.factor(&f.output.nodes());
    f.output = f.output.with_nodes(&factored);
    f
}

/// The doc comment of the generated `inverse_dynamics_derivatives`.
const INVERSE_DYNAMICS_DERIVATIVES_DOC: &str = " The partial derivatives `(∂τ/∂q, ∂τ/∂q̇)` of the inverse dynamics \
     (drive terms included), entry `[i][j] = ∂τ_i/∂x_j`; `∂τ/∂q̈` is the mass matrix.\n\n The Coulomb term \
     `Fc sign(q̇)` is differentiated as the exact sign: it adds nothing to `∂τ/∂q̇` (where `q̇_j = 0` the torque \
     jumps and has no derivative; the value returned there is the same, without the jump).";

/// The doc comment of the generated `forward_dynamics_derivatives`.
const FORWARD_DYNAMICS_DERIVATIVES_DOC: &str = " The partial derivatives `(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ)` of the forward \
     dynamics `q̈ = FD(q, q̇, τ)`, entry `[i][j] = ∂q̈_i/∂x_j`: `∂q̈/∂x = −H⁻¹ ∂τ/∂x` at that `q̈` and \
     `∂q̈/∂τ = H⁻¹`.\n\n The Coulomb term `Fc sign(q̇)` is differentiated as the exact sign: it adds nothing to \
     `∂q̈/∂q̇` (where `q̇_j = 0` the acceleration jumps and has no derivative; the value returned there is the \
     same, without the jump).";

/// Below this magnitude relative to its scale, a constant of the joint-frame chain is dropped from the generated code:
/// a rotation entry relative to 1 (the length of the rows it belongs to), a translation component relative to the
/// chain's length scale (the longest joint-frame translation), a gravity component relative to the gravity vector's
/// length. Every product the recursions form with such an entry is then below `NEGLIGIBLE` of the expression it
/// enters, so dropping all of them changes the model by a few `NEGLIGIBLE` relative at most.
pub const NEGLIGIBLE: f64 = 1e-12;

/// The largest constant dropped from generated code (see [`NEGLIGIBLE`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DroppedTerm {
    /// Where: `rotation of joint 3, entry (1, 2)`, `translation of joint 2, component 1`, `gravity, component 0`.
    pub place: String,
    /// Its magnitude relative to its scale.
    pub relative: f64,
}

/// Sets the negligible constants of `chain` and `gravity` to zero (see [`NEGLIGIBLE`]); returns the largest.
fn drop_negligible(chain: &mut [JointFrame], gravity: &mut [f64; 3]) -> Option<DroppedTerm> {
    let mut largest: Option<DroppedTerm> = None;
    let mut consider = |x: &mut f64, scale: f64, place: &dyn Fn() -> String| {
        if *x != 0.0 && scale > 0.0 && x.abs() <= NEGLIGIBLE * scale {
            let relative = x.abs() / scale;
            if largest.as_ref().is_none_or(|d| relative > d.relative) {
                largest = Some(DroppedTerm { place: place(), relative });
            }
            *x = 0.0;
        }
    };
    let length = chain.iter().map(|f| f.translation.iter().map(|t| t * t).sum::<f64>().sqrt()).fold(0.0, f64::max);
    for (j, f) in chain.iter_mut().enumerate() {
        for r in 0..3 {
            for c in 0..3 {
                consider(&mut f.rotation[r][c], 1.0, &|| format!("rotation of joint {}, entry ({r}, {c})", j + 1));
            }
            consider(&mut f.translation[r], length, &|| format!("translation of joint {}, component {r}", j + 1));
        }
    }
    let g = gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
    for (k, x) in gravity.iter_mut().enumerate() {
        consider(x, g, &|| format!("gravity, component {k}"));
    }
    largest
}

/// Generates the model of `robot`.
pub fn generate(robot: &Robot, options: &CodegenOptions) -> Result<Generated, CodegenError> {
    let type_name = options.type_name.clone().unwrap_or_else(|| camel_case(&robot.name));
    if !valid_type_name(&type_name) {
        return Err(match options.type_name {
            Some(_) => CodegenError::TypeName(type_name),
            None => CodegenError::RobotNameNotAType { robot: robot.name.clone(), type_name },
        });
    }
    let Built { graph: g, functions, model, grouping, largest_dropped } = build(robot)?;
    let (n, b, p) = (model.dof(), grouping.parameters.len(), model.layout.len());
    let math = if options.no_std { MathLib::Libm } else { MathLib::Std };
    let mut counts = BTreeMap::new();
    let mut bodies = Vec::new();
    for f in &functions {
        // The statistics cover the model's functions; the standard → base map is a plain matrix product.
        if f.name != "base_parameters" {
            counts.insert(f.name.to_string(), g.count(&f.output.nodes()));
        }
        bodies.push(emit::function(&g, f, math));
    }
    let stats = Stats { robot: robot.name.clone(), dof: n, base: b, functions: counts, largest_dropped };

    let ty = format_ident!("{}", type_name);
    let (nl, bl, pl) = (Literal::usize_unsuffixed(n), Literal::usize_unsuffixed(b), Literal::usize_unsuffixed(p));
    let joint_names = robot.joints.iter().map(|j| j.name.clone());
    let base_names = grouping.parameters.iter().map(|p| p.name.clone());
    let std_names = model.layout.parameters.iter().map(|p| p.name.clone());
    let std_values = model.parameters.iter().map(|v| emit::float(*v));
    let base_values = grouping.parameters.iter().map(|p| emit::float(p.value));
    let lower = robot.joints.iter().map(|j| emit::float(j.limits.position.0));
    let upper = robot.joints.iter().map(|j| emit::float(j.limits.position.1));
    let vel = robot.joints.iter().map(|j| emit::float(j.limits.velocity));
    let robot_name = &robot.name;
    let doc =
        format!(" The dynamic model of `{}`: {} joints, {} base parameters (of {} standard).", robot.name, n, b, p);
    // The runtime traits have no std-only part: implemented in no_std code too.
    let trait_impl = quote! {
        impl symdyn_model::RobotModel<#nl, #bl> for #ty {
            fn name(&self) -> &'static str { #ty::NAME }
            fn joint_names(&self) -> [&'static str; #nl] { #ty::JOINT_NAMES }
            fn base_parameter_names(&self) -> [&'static str; #bl] { #ty::BASE_PARAMETER_NAMES }
            fn nominal_base_parameters(&self) -> [f64; #bl] { #ty::BASE_PARAMETERS }
            fn position_limits(&self) -> [[f64; 2]; #nl] { #ty::POSITION_LIMITS }
            fn velocity_limits(&self) -> [f64; #nl] { #ty::VELOCITY_LIMITS }
            fn mass_matrix(&self, q: &[f64; #nl], beta: &[f64; #bl]) -> [[f64; #nl]; #nl] { #ty::mass_matrix(q, beta) }
            fn coriolis_matrix(&self, q: &[f64; #nl], qd: &[f64; #nl], beta: &[f64; #bl]) -> [[f64; #nl]; #nl] {
                #ty::coriolis_matrix(q, qd, beta)
            }
            fn gravity_torques(&self, q: &[f64; #nl], beta: &[f64; #bl]) -> [f64; #nl] { #ty::gravity_torques(q, beta) }
            fn inverse_dynamics(&self, q: &[f64; #nl], qd: &[f64; #nl], qdd: &[f64; #nl], beta: &[f64; #bl]) -> [f64; #nl] {
                #ty::inverse_dynamics(q, qd, qdd, beta)
            }
            fn slotine_li_regressor(&self, q: &[f64; #nl], qd: &[f64; #nl], qrd: &[f64; #nl], qrdd: &[f64; #nl]) -> [[f64; #bl]; #nl] {
                #ty::slotine_li_regressor(q, qd, qrd, qrdd)
            }
            fn forward_dynamics(&self, q: &[f64; #nl], qd: &[f64; #nl], tau: &[f64; #nl], beta: &[f64; #bl]) -> [f64; #nl] {
                #ty::forward_dynamics(q, qd, tau, beta)
            }
            fn standard_parameter_count(&self) -> usize { #ty::STANDARD }
            fn standard_parameter_names(&self) -> &'static [&'static str] { &#ty::STANDARD_PARAMETER_NAMES }
            fn nominal_standard_parameters(&self) -> &'static [f64] { &#ty::STANDARD_PARAMETERS }
            fn base_parameters_of(&self, pi: &[f64]) -> Option<[f64; #bl]> {
                let pi: &[f64; #pl] = pi.try_into().ok()?;
                Some(#ty::base_parameters(pi))
            }
        }

        impl symdyn_model::RobotDerivatives<#nl, #bl> for #ty {
            fn inverse_dynamics_derivatives(
                &self, q: &[f64; #nl], qd: &[f64; #nl], qdd: &[f64; #nl], beta: &[f64; #bl],
            ) -> (symdyn_model::DerivativeMatrix<#nl>, symdyn_model::DerivativeMatrix<#nl>) {
                #ty::inverse_dynamics_derivatives(q, qd, qdd, beta)
            }
            fn forward_dynamics_derivatives(
                &self, q: &[f64; #nl], qd: &[f64; #nl], tau: &[f64; #nl], beta: &[f64; #bl],
            ) -> (symdyn_model::DerivativeMatrix<#nl>, symdyn_model::DerivativeMatrix<#nl>, symdyn_model::DerivativeMatrix<#nl>) {
                #ty::forward_dynamics_derivatives(q, qd, tau, beta)
            }
        }
    };
    let kinematics_impl = quote! {
        impl symdyn_model::RobotKinematics<#nl> for #ty {
            fn link_poses(&self, q: &[f64; #nl]) -> [[[f64; 4]; 4]; #nl] { #ty::link_poses(q) }
            fn tip_pose(&self, q: &[f64; #nl]) -> [[f64; 4]; 4] { #ty::tip_pose(q) }
            fn tip_jacobian(&self, q: &[f64; #nl]) -> [[f64; #nl]; 6] { #ty::tip_jacobian(q) }
            fn tip_jacobian_dot_qd(&self, q: &[f64; #nl], qd: &[f64; #nl]) -> [f64; 6] {
                #ty::tip_jacobian_dot_qd(q, qd)
            }
        }
    };
    let tokens = quote! {
        #[doc = #doc]
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        pub struct #ty;

        #[allow(clippy::all, clippy::pedantic, unused_parens)]
        impl #ty {
            /// The robot's name.
            pub const NAME: &'static str = #robot_name;
            /// Number of joints.
            pub const DOF: usize = #nl;
            /// Number of base parameters.
            pub const BASE: usize = #bl;
            /// Number of standard parameters.
            pub const STANDARD: usize = #pl;
            /// Joint names.
            pub const JOINT_NAMES: [&'static str; #nl] = [#(#joint_names),*];
            /// Base parameter names.
            pub const BASE_PARAMETER_NAMES: [&'static str; #bl] = [#(#base_names),*];
            /// Standard parameter names.
            pub const STANDARD_PARAMETER_NAMES: [&'static str; #pl] = [#(#std_names),*];
            /// The description's standard parameters.
            pub const STANDARD_PARAMETERS: [f64; #pl] = [#(#std_values),*];
            /// The description's base parameters.
            pub const BASE_PARAMETERS: [f64; #bl] = [#(#base_values),*];
            /// Joint position limits `[lower, upper]`.
            pub const POSITION_LIMITS: [[f64; 2]; #nl] = [#([#lower, #upper]),*];
            /// Joint velocity limits.
            pub const VELOCITY_LIMITS: [f64; #nl] = [#(#vel),*];
            #(#bodies)*

            /// `sign(x)` with `sign(0) = 0` (the Coulomb friction's velocity dependence).
            #[inline]
            #[allow(dead_code)]
            fn sign(x: f64) -> f64 {
                if x > 0.0 { 1.0 } else if x < 0.0 { -1.0 } else { 0.0 }
            }
        }

        #trait_impl

        #kinematics_impl
    };
    Ok(Generated { tokens, stats, type_name })
}

/// The generated items as a formatted Rust file with the header `//! Generated by `COMMAND`, do not edit by hand.`
/// (formatted in-process with prettyplease, so the bytes do not depend on the installed rustfmt).
pub fn render_file(generated: &Generated, command: &str) -> String {
    let file: syn::File = match syn::parse2(generated.tokens.clone()) {
        Ok(f) => f,
        // The tokens come from this module; a parse failure is a bug, shown in the file rather than a panic.
        Err(e) => return format!("compile_error!(\"symdyn: generated code does not parse: {e}\");\n"),
    };
    format!("//! Generated by `{command}`, do not edit by hand.\n\n{}", prettyplease::unparse(&file))
}
