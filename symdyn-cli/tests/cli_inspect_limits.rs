//! `symdyn inspect` on models too large to print: a generated chain of general geometry is refused quickly with its
//! estimated size and the `--max-terms` override, small robots still print in full, and a small `--max-terms` refuses
//! them too.

use std::time::{Duration, Instant};

mod command;
use command::{TempDir, assert_fails_with, stderr, stdout, symdyn};

/// A TOML description of an `n`-joint chain of general geometry (standard DH): nonzero `a` and `d`, twists that are
/// no multiple of π/2, every third joint prismatic, each link with an off-centre mass and a non-diagonal inertia.
/// Every joint multiplies the size of the expanded model by about 3 to 7.
fn general_chain(n: usize) -> String {
    let mut text = format!("name = \"chain{n}\"\nconvention = \"standard\"\n");
    for k in 1..=n {
        let kind = if k % 3 == 0 { "prismatic" } else { "revolute" };
        let x = k as f64;
        text += &format!(
            "\n[[joint]]\ntype = \"{kind}\"\na = {}\nalpha = {}\nd = {}\n\n[joint.link]\nmass = 1.0\n\
             com = [0.05, 0.01, 0.02]\ninertia = {{ about = \"com\", xx = 0.02, yy = 0.03, zz = 0.04, xy = 0.001 }}\n",
            0.1 + 0.01 * x,
            0.3 + 0.1 * x,
            0.05 + 0.005 * x
        );
    }
    text
}

/// Writes the chain of `n` joints to `dir`; returns its path.
fn chain_file(dir: &TempDir, n: usize) -> String {
    let path = dir.file(&format!("chain{n}.toml"));
    std::fs::write(&path, general_chain(n)).expect("write the chain description");
    path
}

/// The estimated size in a refusal: the number after `~` (`~1.0e13 terms` or `~220 terms`).
fn estimated_terms(err: &str) -> f64 {
    let after = err.split_once("model too large: ~").unwrap_or_else(|| panic!("no estimate in:\n{err}")).1;
    let number = after.split_once(" terms").unwrap_or_else(|| panic!("no `terms` after the estimate in:\n{err}")).0;
    number.parse().unwrap_or_else(|e| panic!("estimate `{number}` is not a number ({e}) in:\n{err}"))
}

#[test]
fn the_generated_chain_loads_with_general_geometry() {
    let (robot, warnings) = symdyn::robot::Robot::from_toml_str(&general_chain(6), "chain6").expect("chain loads");
    assert!(warnings.is_empty(), "no warnings expected: {warnings:?}");
    let kinds: Vec<_> = robot.joints.iter().map(|j| format!("{:?}", j.kind)).collect();
    assert_eq!(kinds, ["Revolute", "Revolute", "Prismatic", "Revolute", "Revolute", "Prismatic"]);
}

#[test]
fn a_20_joint_chain_is_refused_quickly_naming_its_size_and_the_override() {
    let dir = TempDir::new("inspect-limits");
    let path = chain_file(&dir, 20);
    let start = Instant::now();
    let out = symdyn(&["inspect", &path]);
    let took = start.elapsed();
    let err = assert_fails_with(&out, &["chain20", "model too large", "terms (limit 4000000)", "--max-terms"]);
    // The estimate is far over the limit: the model of 20 joints has more than 10^9 terms.
    let estimate = estimated_terms(&err);
    assert!(estimate > 1e9, "estimate {estimate:e} should exceed 1e9:\n{err}");
    assert!(err.contains("of 20 joints"), "the message says how many joints it extrapolated from:\n{err}");
    assert!(stdout(&out).is_empty(), "nothing printed on stdout when refused:\n{}", stdout(&out));
    // Refusing takes the derivation of a model of a fraction of the limit, a few seconds at most (generous bound
    // for a loaded test machine; the full model would never finish).
    assert!(took < Duration::from_secs(60), "refusal took {took:?}:\n{err}");
}

#[test]
fn the_limit_is_stated_in_help() {
    let out = symdyn(&["inspect", "--help"]);
    assert!(out.status.success(), "inspect --help failed:\n{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("--max-terms <N>") && text.contains("[default: 4000000]"), "inspect --help:\n{text}");
}

#[test]
fn scara_still_prints_in_full() {
    let out = symdyn(&["inspect", "scara", "--terms", "inertia,coriolis,gravity,regressor"]);
    assert!(out.status.success(), "inspect scara failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in ["D11 =", "D44 =", "D112 =", "(28 of 40 D_ijk are zero)", "D3 =", "Y1,ZZ1 =", "Y4,FV4 ="] {
        assert!(text.contains(word), "inspect scara should print `{word}`:\n{text}");
    }
    let size = text.lines().find(|l| l.starts_with("size: ")).unwrap_or_else(|| panic!("no size line:\n{text}"));
    assert!(size.contains("terms derived (limit 4000000"), "{size}");
}

#[test]
fn a_small_max_terms_refuses_scara() {
    let out = symdyn(&["inspect", "scara", "--max-terms", "100"]);
    let err = assert_fails_with(&out, &["scara", "model too large", "(limit 100)", "--max-terms"]);
    let estimate = estimated_terms(&err);
    assert!(estimate > 100.0, "the estimate {estimate} is over the limit:\n{err}");
    assert!(stdout(&out).is_empty(), "nothing printed when refused:\n{}", stdout(&out));
    // The default prints it; a limit of its own size too.
    let full = symdyn(&["inspect", "scara"]);
    assert!(full.status.success(), "{}", stderr(&full));
    let text = stdout(&full);
    let size: usize = text
        .lines()
        .find_map(|l| l.strip_prefix("size: ").and_then(|r| r.split(' ').next()).and_then(|n| n.parse().ok()))
        .unwrap_or_else(|| panic!("no size line:\n{text}"));
    let exact = symdyn(&["inspect", "scara", "--max-terms", &size.to_string()]);
    assert!(exact.status.success(), "--max-terms {size} (the model's own size) failed:\n{}", stderr(&exact));
    assert_eq!(stdout(&exact).replace(&format!("limit {size},"), "limit 4000000,"), text);
}

#[test]
fn a_chain_within_the_limit_prints_in_full() {
    let dir = TempDir::new("inspect-limits");
    let path = chain_file(&dir, 5);
    let out = symdyn(&["inspect", &path, "--terms", "inertia,gravity"]);
    assert!(out.status.success(), "inspect chain5 failed:\n{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("D15 = ") && text.contains("D5 = "), "{}", &text[..text.len().min(2000)]);
    assert!(text.contains("(0 of 15 D_ij are zero)"), "general geometry leaves no D_ij zero");
}
