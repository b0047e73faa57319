// Each test crate that declares `mod support;` uses a different subset of these items.
#![allow(dead_code)]
//! Shared by the integration tests: the 6-DOF PUMA 560 built in code from the published parameters
//! (shared/reference/puma560.md), independently of the shipped description files.

pub mod chains;
pub mod graph_eval;

use std::f64::consts::FRAC_PI_2;

use symdyn::robot::{
    DhConvention, Drive, DriveTerms, Geom, Joint, JointGeometry, JointKind, Limits, Robot, StandardInertia,
};

/// Joint-side Coulomb friction `(c₊, c₋)` from motor-side `(Tc₊, Tc₋)` and the gear ratio ν: a negative ratio turns
/// positive joint velocity into negative motor velocity.
fn reflect_coulomb(gear: f64, tc_plus: f64, tc_minus: f64) -> (f64, f64) {
    if gear > 0.0 { (gear * tc_plus, gear * tc_minus) } else { (gear * tc_minus, gear * tc_plus) }
}

/// The 6-DOF PUMA 560, standard DH, consensus parameters, with its drives (reflected to the joint side) and every
/// drive term on.
pub fn puma560() -> Robot {
    // (d, a, α, q range in degrees)
    let rows = [
        (0.6718, 0.0, FRAC_PI_2, (-160.0f64, 160.0f64)),
        (0.0, 0.4318, 0.0, (-45.0, 225.0)),
        (0.15005, 0.0203, -FRAC_PI_2, (-225.0, 45.0)),
        (0.4318, 0.0, FRAC_PI_2, (-110.0, 170.0)),
        (0.0, 0.0, -FRAC_PI_2, (-100.0, 100.0)),
        (0.0, 0.0, 0.0, (-266.0, 266.0)),
    ];
    // (m, centre of mass, principal moments about it)
    let links = [
        (0.0, [0.0, 0.0, 0.0], [0.0, 0.35, 0.0]),
        (17.4, [-0.3638, 0.006, 0.2275], [0.13, 0.524, 0.539]),
        (4.8, [-0.0203, -0.0141, 0.070], [0.066, 0.086, 0.0125]),
        (0.82, [0.0, 0.019, 0.0], [1.8e-3, 1.3e-3, 1.8e-3]),
        (0.34, [0.0, 0.0, 0.0], [0.3e-3, 0.4e-3, 0.3e-3]),
        (0.09, [0.0, 0.0, 0.032], [0.15e-3, 0.15e-3, 0.04e-3]),
    ];
    // (Jm, G, B, Tc+, Tc−), motor side
    let drives = [
        (200e-6, -62.6111, 1.48e-3, 0.395, -0.435),
        (200e-6, 107.815, 0.817e-3, 0.126, -0.071),
        (200e-6, -53.7063, 1.38e-3, 0.132, -0.105),
        (33e-6, 76.0364, 71.2e-6, 11.2e-3, -16.9e-3),
        (33e-6, 71.923, 82.6e-6, 9.26e-3, -14.5e-3),
        (33e-6, 76.686, 36.7e-6, 3.96e-3, -10.5e-3),
    ];
    let joints = (0..6)
        .map(|i| {
            let (d, a, alpha, (lo, hi)) = rows[i];
            let (m, c, moments) = links[i];
            let (jm, g, b, tcp, tcn) = drives[i];
            let (cp, cn) = reflect_coulomb(g, tcp, tcn);
            let ic = [[moments[0], 0.0, 0.0], [0.0, moments[1], 0.0], [0.0, 0.0, moments[2]]];
            Joint {
                name: format!("q{}", i + 1),
                link_name: format!("link{}", i + 1),
                kind: JointKind::Revolute,
                geometry: JointGeometry::dh(DhConvention::Standard, a, alpha, d, 0.0),
                inertia: StandardInertia::from_com(m, c, ic),
                drive: Drive {
                    armature: jm * g * g,
                    viscous: b * g * g,
                    coulomb: 0.5 * (cp - cn),
                    offset: 0.5 * (cp + cn),
                    rotor_inertia: Some(jm),
                    gear_ratio: Some(g),
                },
                limits: Limits { position: (lo.to_radians(), hi.to_radians()), velocity: 3.0, acceleration: None },
            }
        })
        .collect();
    Robot {
        name: "puma560".into(),
        joints,
        gravity: [Geom::num(0.0), Geom::num(0.0), Geom::num(-9.81)],
        drive_terms: DriveTerms { armature: true, viscous: true, coulomb: true, offset: true },
        tool: symdyn::robot::Transform::IDENTITY,
    }
}

/// The same PUMA 560 as a bare rigid-body chain: every [`Drive`] zero and no drive terms.
pub fn puma560_rigid() -> Robot {
    let mut robot = puma560();
    for joint in &mut robot.joints {
        joint.drive = Drive::default();
    }
    robot.drive_terms = DriveTerms::NONE;
    robot
}
