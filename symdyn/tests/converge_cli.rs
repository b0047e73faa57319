//! `symdyn converge` run as a user runs it, on short runs (the convergence targets themselves are checked by the
//! release tests of symdyn-sim): the exact `--json` object, the table, the figures and the signal log, and bad input
//! ending with exit code 1 and a message naming the problem.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the built binary with `args`.
fn symdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn")).args(args).output().expect("the symdyn binary runs")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts a failure with exit code 1 whose stderr contains every one of `words`.
fn assert_fails_with(out: &Output, words: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(1), "exit code; stderr:\n{err}");
    for word in words {
        assert!(err.contains(word), "stderr should contain `{word}`, got:\n{err}");
    }
    assert!(!err.contains("panicked"), "no panic expected, got:\n{err}");
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("symdyn-converge-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn json_is_exactly_the_documented_object() {
    let out = symdyn(&["converge", "scara", "--duration", "0.5", "--json"]);
    assert!(out.status.success(), "converge failed:\n{}", stderr(&out));
    let text = stdout(&out);
    let value: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}):\n{text}"));
    let object = value.as_object().expect("an object");
    let mut keys: Vec<&str> = object.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["max_tracking_error", "parameters", "robot", "saturated_samples", "simulated_seconds"]);
    assert_eq!(value["robot"], "scara");
    let parameters = value["parameters"].as_array().expect("parameters");
    // The SCARA's 15 base parameters, in the model's order.
    assert_eq!(parameters.len(), 15, "{value}");
    assert_eq!(parameters[0]["name"], "ZZR1");
    for p in parameters {
        let mut keys: Vec<&str> = p.as_object().expect("row").keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(keys, ["accuracy_percent", "estimated", "name", "real"]);
        let (real, estimated) = (p["real"].as_f64().unwrap(), p["estimated"].as_f64().unwrap());
        match p["accuracy_percent"].as_f64() {
            Some(a) => assert!((a - 100.0 * real / estimated).abs() <= 1e-9 * a.abs().max(1.0), "{p}"),
            None => assert!(real == 0.0 || estimated == 0.0, "accuracy null only where a value is 0: {p}"),
        }
    }
    assert_eq!(value["max_tracking_error"].as_array().map(Vec::len), Some(4));
    let seconds = value["simulated_seconds"].as_f64().unwrap();
    assert!((seconds - 0.5).abs() < 0.006, "simulated {seconds} s, want 0.5");
    assert!(value["saturated_samples"].as_u64().is_some());
}

#[test]
fn the_table_figures_and_log_are_written() {
    let dir = scratch("figures");
    let (plots, log) = (dir.join("plots"), dir.join("run.csv"));
    let out = symdyn(&[
        "converge",
        "puma560_3dof",
        "--duration",
        "0.2",
        "--plot",
        plots.to_str().unwrap(),
        "--plot-format",
        "svg",
        "--log",
        log.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "converge failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in ["robot: puma560_3dof", "real", "estimated", "accuracy", "max tracking error", "saturated samples"] {
        assert!(text.contains(word), "the report should contain `{word}`:\n{text}");
    }
    for figure in ["path", "error", "control", "parameters"] {
        let file = plots.join(format!("{figure}.svg"));
        let svg = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{} is not an SVG", file.display());
    }
    let csv = std::fs::read_to_string(&log).expect("the log");
    let header = csv.lines().next().expect("a header");
    assert!(header.starts_with("t,") && header.contains("q1") && header.contains("tau1"), "{header}");
    // One row per sampling instant of 1 ms over 0.2 s, both ends included.
    assert_eq!(csv.lines().count() - 1, 201, "rows");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_names_the_problem() {
    assert_fails_with(&symdyn(&["converge", "kuka", "--duration", "0.1"]), &["kuka"]);
    let dir = scratch("bad");
    let strategy = dir.join("strategy.toml");
    std::fs::write(&strategy, "[groups]\nwrist = [\"ZZ4\", \"NOPE\"]\n").unwrap();
    assert_fails_with(
        &symdyn(&["converge", "scara", "--duration", "0.1", "--strategy", strategy.to_str().unwrap()]),
        &["--strategy", "NOPE"],
    );
    assert_fails_with(
        &symdyn(&["converge", "scara", "--strategy", dir.join("missing.toml").to_str().unwrap()]),
        &["cannot read --strategy"],
    );
    let usage = symdyn(&["converge", "scara", "--scale", "-1"]);
    assert_eq!(usage.status.code(), Some(2), "a usage error: {}", stderr(&usage));
    let _ = std::fs::remove_dir_all(&dir);
}
