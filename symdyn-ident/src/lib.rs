//! Identification for robot arms, in two topics that share only the reading of CSV files ([`data`]):
//!
//! - [`joint`] — **a joint's linear model** (Lantos 1993, section 2): ARX models of one joint estimated by least
//!   squares, instrumental variables and generalized least squares on closed-loop data, the choice of order and
//!   delay, poles, zeros and the zero-order-hold continuous equivalent, and the design of a PIDF position controller
//!   for the identified plant, checked in closed loop with the controller `symdyn-control` runs.
//! - [`idim`] — **the robot's dynamic parameters**: the inverse dynamic identification model (IDIM), weighted least
//!   squares on the base regressor of a compiled model, excitation trajectories, validation, physical consistency
//!   and payload identification.
//!
//! A joint's model, from the paper's identified eq. 9 to a PIDF and its closed-loop check (from
//! `tests/structure_pidf.rs`):
//!
//! ```
//! use symdyn_ident::joint::arx::ArxModel;
//! use symdyn_ident::joint::linear;
//! use symdyn_ident::joint::pidf::{self, PidfSpec};
//!
//! // Eq. 9, identified on the SCARA axis 2 (1 ms, order 4, d = 0).
//! let eq9 = ArxModel {
//!     a: vec![-0.828761, -0.281923, -0.481865, 0.592652],
//!     b: vec![-0.007195, 0.005618, 0.004719, 0.008259],
//!     delay: 0,
//!     ts: 1e-3,
//! };
//! let plant = linear::d2c(&eq9).unwrap();
//! let c = pidf::design(&plant, &PidfSpec::new(1e-3)).unwrap();
//! // F = 1/K with the velocity gain K ≈ 24.37 of eq. 10 (the slow pole taken as the integrator).
//! assert!((1.0 / c.gains.velocity_feedforward - 24.37).abs() < 0.5);
//! // The identified discrete model is the plant of the check, which runs symdyn-control's PID loop.
//! let report = pidf::check(&eq9, &c).unwrap();
//! assert!(report.stable && report.margins.gain_margin_db.unwrap() >= 5.9, "{report:?}");
//! ```
//!
//! A robot's parameters, identified back from a simulated run of the EMPS axis with a negative mass, which the
//! consistency check of the identification names (from `tests/idim_consistency.rs`):
//!
//! ```
//! use generated::Emps;
//! use symdyn_ident::idim::consistency::Violation;
//! use symdyn_ident::idim::{FrictionTerms, IdentifyOptions, Layout, Record, identify};
//!
//! // force = M q̈ + Fv q̇ + Fc sign(q̇) + Fo with M = −5 kg, along a sine.
//! let layout = Layout::new(&Emps, &FrictionTerms::default());
//! let truth = [-5.0, 200.0, 20.0, -3.0];
//! let (mut time, mut q, mut tau) = (Vec::new(), Vec::new(), Vec::new());
//! for k in 0..4000 {
//!     let t = k as f64 / 1000.0;
//!     let w = 2.0 * std::f64::consts::PI;
//!     let (x, v, a) = (0.1 * (w * t).sin(), 0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
//!     time.push(t);
//!     q.push([x]);
//!     tau.push(layout.torque(&Emps, &[x], &[v], &[a], &truth));
//! }
//! let record = Record::from_samples("negative mass", &time, &q, None, &tau).unwrap();
//! let id = identify(&Emps, &record, None, &IdentifyOptions::default()).unwrap();
//! let mass = id.estimate.values[id.estimate.index("M1").unwrap()];
//! assert!((mass + 5.0).abs() < 0.05, "M1 = {mass}");
//! let consistency = id.consistency.as_ref().expect("checked by default");
//! assert!(!consistency.check.consistent);
//! assert!(matches!(consistency.check.violations[0], Violation::Mass { link: 1, .. }));
//! ```

pub mod data;
pub mod idim;
pub mod joint;
