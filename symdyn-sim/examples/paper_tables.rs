//! The paper's Tables 1 and 2 reproduced and beaten: the SCARA at 5 ms and the 3-DOF PUMA 560 at 1 ms from 5×
//! initial estimates, with drives, under the tuned defaults of `symdyn_sim::convergence`, in the tables of
//! `symdyn_sim::convergence::report` (those `symdyn converge` prints); then each of our base parameters beside the
//! paper's estimate of the same quantity where its groups give it.
//!
//! ```text
//! cargo run --release -p symdyn-sim --example paper_tables
//! ```
//!
//! The SCARA's groups P1…P17 are our base parameters' combinations of `robots/descriptions/scara.md` §6 (the same
//! robot, so the paper's real values map onto ours exactly); the PUMA's are those of `docs/base-parameters.md` §5 —
//! the paper's PUMA had other data (Tarn et al.) and no Coulomb friction, so only its accuracies compare, and
//! where a group is one of ours only without products of inertia it is marked "in S". Also printed: the paper's own
//! law (fixed `Γ`, plain PI current loops) on the same plant and motion.
//!
//! After the two tables, the paper's procedure beyond them: the 6-DOF PUMA 560 (58 base parameters) by the multistep
//! procedure (the arm with the wrist held, then the whole robot from the arm's estimates; 60 s each), and a 2 kg
//! payload on its last link identified with the robot's parameters frozen (60 s).

use std::time::Instant;

use generated::{Puma560, Puma5603Dof, Scara};
use symdyn_control::RobotModel;
use symdyn_sim::Drive;
use symdyn_sim::convergence::{self, ConvergenceConfig, ConvergenceReport, Payload, SIGNIFICANT_TORQUE_SHARE, report};

/// The PUMA 560's gear ratios (robots/descriptions/puma560.toml).
const PUMA_GEAR: [f64; 6] = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686];

/// Table 1, real and estimated, P1…P17.
const TABLE1_REAL: [f64; 17] = [
    4.230, 0.0, 0.0, -0.162, 0.947, 0.0, 0.0, 0.727, 0.0040, 130.252, -67.199, 0.419, 0.405, 14.500, 13.800, 3948.866,
    13.400,
];
const TABLE1_ESTIMATED: [f64; 17] = [
    4.494, 0.0, 0.0, -0.515, 0.866, 0.0, 0.0, 0.765, 0.0044, 131.577, -67.165, 0.746, 0.522, 14.488, 13.788, 4082.003,
    13.402,
];
/// Table 2, real and estimated, P1…P25.
const TABLE2_REAL: [f64; 25] = [
    1.151, 3.434, 0.014, -0.020, 1.333, 0.546, 0.048, -0.017, 0.458, -0.007, 2.449, 0.160, 3.333, 0.547, -0.532, 2.101,
    0.069, 0.383, -53.115, -1.119, -10.608, 0.583, 14.500, 14.300, 19.300,
];
const TABLE2_ESTIMATED: [f64; 25] = [
    1.092, 3.278, 0.016, -0.029, 1.646, 0.523, 0.027, -0.033, 0.418, -0.016, 2.393, 0.196, 3.160, 0.497, -0.693, 2.618,
    0.043, 0.387, -53.113, -1.118, -10.607, 0.569, 14.178, 14.295, 18.794,
];

/// One of our base parameters as a combination of the paper's groups: `Σ coefficient · P_index` (index from 1).
struct Correspondence {
    ours: &'static str,
    groups: &'static str,
    terms: Vec<(f64, usize)>,
}

const A1: f64 = 0.4;
const A2: f64 = 0.3;
const GZ: f64 = -9.81;

/// The SCARA (scara.md §6): our base parameters from eq. (20)'s groups.
fn scara_correspondences() -> Vec<Correspondence> {
    vec![
        Correspondence {
            ours: "ZZR1",
            groups: "P1 − P8 − a1²/g·P11",
            terms: vec![(1.0, 1), (-1.0, 8), (-A1 * A1 / GZ, 11)],
        },
        Correspondence {
            ours: "ZZR2",
            groups: "P8 − P9 − a2²/g·P11",
            terms: vec![(1.0, 8), (-1.0, 9), (-A2 * A2 / GZ, 11)],
        },
        Correspondence { ours: "MXR2", groups: "P5/a1 − a2/g·P11", terms: vec![(1.0 / A1, 5), (-A2 / GZ, 11)] },
        Correspondence { ours: "MYR2", groups: "P4/a1", terms: vec![(1.0 / A1, 4)] },
        Correspondence { ours: "MR3", groups: "P11/g", terms: vec![(1.0 / GZ, 11)] },
        Correspondence { ours: "ZZ4", groups: "P9", terms: vec![(1.0, 9)] },
        Correspondence { ours: "MX4", groups: "P3/a2", terms: vec![(1.0 / A2, 3)] },
        Correspondence { ours: "MY4", groups: "P2/a2", terms: vec![(1.0 / A2, 2)] },
        Correspondence { ours: "FV1", groups: "P14", terms: vec![(1.0, 14)] },
        Correspondence { ours: "IA2", groups: "P12", terms: vec![(1.0, 12)] },
        Correspondence { ours: "FV2", groups: "P15", terms: vec![(1.0, 15)] },
        Correspondence { ours: "IA3", groups: "P10 − P11/g", terms: vec![(1.0, 10), (-1.0 / GZ, 11)] },
        Correspondence { ours: "FV3", groups: "P16", terms: vec![(1.0, 16)] },
        Correspondence { ours: "IA4", groups: "P13", terms: vec![(1.0, 13)] },
        Correspondence { ours: "FV4", groups: "P17", terms: vec![(1.0, 17)] },
    ]
}

/// The PUMA (docs/base-parameters.md §5): our base parameters as the paper's groups, up to a factor (a length or
/// g, which leaves the accuracy as it is); "in S": the restriction to links without products of inertia.
fn puma_correspondences() -> Vec<Correspondence> {
    vec![
        Correspondence { ours: "ZZR1", groups: "P1 + P2 + P3", terms: vec![(1.0, 1), (1.0, 2), (1.0, 3)] },
        Correspondence { ours: "XXR2", groups: "−P16", terms: vec![(-1.0, 16)] },
        Correspondence { ours: "XYR2", groups: "−P7 (in S)", terms: vec![(-1.0, 7)] },
        Correspondence { ours: "XZR2", groups: "−P11 (in S)", terms: vec![(-1.0, 11)] },
        Correspondence { ours: "ZZR2", groups: "P13 − P14", terms: vec![(1.0, 13), (-1.0, 14)] },
        Correspondence { ours: "MXR2", groups: "P19 (g·)", terms: vec![(1.0, 19)] },
        Correspondence { ours: "MY2", groups: "P20 (g·)", terms: vec![(1.0, 20)] },
        Correspondence { ours: "XXR3", groups: "−P15", terms: vec![(-1.0, 15)] },
        Correspondence { ours: "XYR3", groups: "P4 (in S)", terms: vec![(1.0, 4)] },
        Correspondence { ours: "XZR3", groups: "P10 (in S)", terms: vec![(1.0, 10)] },
        Correspondence { ours: "ZZR3", groups: "P14", terms: vec![(1.0, 14)] },
        Correspondence { ours: "MXR3", groups: "−P18 (g·)", terms: vec![(-1.0, 18)] },
        Correspondence { ours: "MZ3", groups: "P21 (g·)", terms: vec![(1.0, 21)] },
        Correspondence { ours: "YZR3", groups: "−P12 (in S)", terms: vec![(-1.0, 12)] },
        Correspondence { ours: "IA3", groups: "P22", terms: vec![(1.0, 22)] },
        Correspondence { ours: "FV1", groups: "P23", terms: vec![(1.0, 23)] },
        Correspondence { ours: "FV2", groups: "P24", terms: vec![(1.0, 24)] },
        Correspondence { ours: "FV3", groups: "P25", terms: vec![(1.0, 25)] },
    ]
}

fn combine(terms: &[(f64, usize)], table: &[f64]) -> f64 {
    terms.iter().map(|(c, i)| c * table[i - 1]).sum()
}

fn percent(x: Option<f64>) -> String {
    x.map_or("—".to_string(), |a| format!("{a:.1} %"))
}

/// The paper's groups beside ours: for each of our base parameters that is a combination of the paper's groups, our
/// estimate's accuracy and the paper's real value, estimate and accuracy of that combination.
fn beside_the_paper<const N: usize>(
    report: &ConvergenceReport<N>,
    correspondences: &[Correspondence],
    real: &[f64],
    estimated: &[f64],
) {
    println!(
        "{:<6} {:>9}   | {:<22} {:>10} {:>10} {:>9}",
        "ours", "accuracy", "paper's groups", "real", "estimated", "accuracy"
    );
    for p in &report.parameters {
        let paper = correspondences.iter().find(|c| c.ours == p.name);
        let right = match paper {
            Some(c) => {
                let (r, e) = (combine(&c.terms, real), combine(&c.terms, estimated));
                format!("{:<22} {:>10.4} {:>10.4} {:>9}", c.groups, r, e, percent(convergence::accuracy_percent(r, e)))
            }
            None => "(not in the paper's model)".to_string(),
        };
        println!("{:<6} {:>9}   | {right}", p.name, percent(p.accuracy_percent));
    }
    let last = report.final_tracking_error.iter().map(|e| format!("{e:.1e}")).collect::<Vec<_>>();
    println!("tracking error over the last tenth of the run: {}", last.join(", "));
}

fn worst_significant<const N: usize>(report: &ConvergenceReport<N>) -> (&'static str, f64) {
    report
        .parameters
        .iter()
        .filter(|p| p.torque_share >= SIGNIFICANT_TORQUE_SHARE)
        .filter_map(|p| p.relative_error.map(|e| (p.name, e)))
        .fold(("", 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

fn worst_relative(correspondences: &[Correspondence], real: &[f64], estimated: &[f64]) -> (&'static str, f64) {
    correspondences
        .iter()
        .filter_map(|c| {
            let (r, e) = (combine(&c.terms, real), combine(&c.terms, estimated));
            (r != 0.0).then(|| (c.groups, ((e - r) / r).abs()))
        })
        .fold(("", 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

fn run_both<M: RobotModel<N, B> + Clone, const N: usize, const B: usize>(
    title: &str,
    model: M,
    config: ConvergenceConfig<N, B>,
    correspondences: &[Correspondence],
    real: &[f64],
    estimated: &[f64],
) -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "== {title}: Ts = {} s, initial estimates {} × true, {} s simulated",
        config.sample_period, config.scale, config.duration
    );
    let started = Instant::now();
    let ours = convergence::run(model.clone(), &config, &mut |_| {})?;
    let wall = started.elapsed().as_secs_f64();
    let start = format!("initial estimates {} × true", config.scale);
    print!("{}", report::run_table(&ours, &model.joint_names(), &config, &start));
    println!();
    beside_the_paper(&ours, correspondences, real, estimated);
    let (name, e) = worst_significant(&ours);
    println!(
        "ours: worst relative error of a parameter carrying ≥ 1 % of a joint's torque {name} {:.2} %; wall time \
         {wall:.1} s ({:.0}× real time)",
        100.0 * e,
        config.duration / wall
    );
    let (group, p) = worst_relative(correspondences, real, estimated);
    println!("the paper's table: worst relative error of a mapped group {group} {:.0} %", 100.0 * p);
    let paper_law = convergence::run(model, &config.clone().paper_law(), &mut |_| {})?;
    let (name, e) = worst_significant(&paper_law);
    println!(
        "the paper's law on the same plant and motion: worst significant {name} {:.1} %, worst judged {:.0} %, \
         {} saturated samples\n",
        100.0 * e,
        100.0 * paper_law.worst().map_or(0.0, |w| w.1),
        paper_law.saturated_samples
    );
    Ok(())
}

/// The 6-DOF PUMA by the paper's multistep procedure: step 1 the arm (the 3-DOF model, whose link 3 carries the
/// locked wrist) on the 6-DOF plant with the wrist held at 0, step 2 the whole robot from step 1's estimates.
fn multistep() -> Result<(), Box<dyn std::error::Error>> {
    let arm = ConvergenceConfig::defaults(&Puma5603Dof, 0.001, [PUMA_GEAR[0], PUMA_GEAR[1], PUMA_GEAR[2]]);
    let full = ConvergenceConfig::defaults(&Puma560, 0.001, PUMA_GEAR);
    println!(
        "== PUMA 560 6-DOF, the multistep procedure: Ts = {} s, initial estimates {} × true, {} s + {} s simulated",
        full.sample_period, full.scale, arm.duration, full.duration
    );
    let started = Instant::now();
    let r = convergence::run_multistep(Puma5603Dof, &arm, Puma560, &full, &[0.0; 3], &mut |_| {})?;
    let wall = started.elapsed().as_secs_f64();
    let joints = (Puma5603Dof.joint_names(), Puma560.joint_names());
    print!("{}", report::multistep_table(&r, &joints.0, &joints.1, &arm, &full, &[0.0; 3]));
    let simulated = arm.duration + full.duration;
    println!("wall time {wall:.1} s ({:.0}× real time)\n", simulated / wall);
    Ok(())
}

/// A known load on the PUMA's last link, the robot's parameters frozen, only the load's tuned and recovered.
fn payload() -> Result<(), Box<dyn std::error::Error>> {
    let config = ConvergenceConfig::defaults(&Puma560, 0.001, PUMA_GEAR);
    let load = Payload { mass: 2.0, com: [0.02, -0.01, 0.08], inertia: [0.004, 0.005, 0.003, 0.0, 0.0, 0.0] };
    println!(
        "== PUMA 560 payload on link 6, the robot frozen: {} kg at {:?} m, Ts = {} s, initial estimates the robot's + \
         {} × the load's contribution, {} s simulated",
        load.mass, load.com, config.sample_period, config.scale, config.duration
    );
    let started = Instant::now();
    let r = convergence::run_payload(Puma560, &config, &load, &mut |_| {})?;
    let wall = started.elapsed().as_secs_f64();
    print!("{}", report::payload_table(&r, &Puma560.joint_names(), &config, &load, None));
    println!("wall time {wall:.1} s ({:.0}× real time)", config.duration / wall);
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gear = Scara.velocity_limits().map(Drive::default_gear);
    run_both(
        "Table 1, SCARA",
        Scara,
        ConvergenceConfig::defaults(&Scara, 0.005, gear),
        &scara_correspondences(),
        &TABLE1_REAL,
        &TABLE1_ESTIMATED,
    )?;
    run_both(
        "Table 2, PUMA 560 3-DOF",
        Puma5603Dof,
        ConvergenceConfig::defaults(&Puma5603Dof, 0.001, [PUMA_GEAR[0], PUMA_GEAR[1], PUMA_GEAR[2]]),
        &puma_correspondences(),
        &TABLE2_REAL,
        &TABLE2_ESTIMATED,
    )?;
    multistep()?;
    payload()?;
    Ok(())
}
