//! A `no_std` crate carrying the SCARA's generated model: no allocation, no standard library, `libm` for the
//! trigonometric functions — what an embedded joint controller links.
//!
//! ```
//! use no_std_model::Scara;
//! let beta = Scara::BASE_PARAMETERS;
//! let (q, qd, qdd) = ([0.3, -0.5, 0.1, 1.2], [0.4, 0.2, -0.1, 0.7], [1.0, -2.0, 0.5, 0.3]);
//! let tau = Scara::inverse_dynamics(&q, &qd, &qdd, &beta);
//! let back = Scara::forward_dynamics(&q, &qd, &tau, &beta);
//! assert!(back.iter().zip(&qdd).all(|(a, b)| (a - b).abs() < 1e-9));
//!
//! // The forward kinematics, through the no_std trait: the tip velocity J q̇ has the tip's angular velocity about
//! // the vertical, the sum of the three revolute joints' velocities.
//! use symdyn_model::RobotKinematics;
//! let j = Scara.tip_jacobian(&q);
//! let wz: f64 = (0..4).map(|k| j[5][k] * qd[k]).sum();
//! assert!((wz - (qd[0] + qd[1] + qd[3])).abs() < 1e-12);
//!
//! // The derivatives of the dynamics, through the no_std trait: ∂q̈/∂τ is the inverse of the mass matrix.
//! use symdyn_model::RobotDerivatives;
//! let (_, _, hinv) = Scara.forward_dynamics_derivatives(&q, &qd, &tau, &beta);
//! let h = Scara::mass_matrix(&q, &beta);
//! for i in 0..4 {
//!     for k in 0..4 {
//!         let e: f64 = (0..4).map(|l| hinv[i][l] * h[l][k]).sum();
//!         assert!((e - if i == k { 1.0 } else { 0.0 }).abs() < 1e-9);
//!     }
//! }
//! ```

#![no_std]

include!(concat!(env!("OUT_DIR"), "/scara.rs"));
