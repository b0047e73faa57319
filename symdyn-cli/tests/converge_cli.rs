//! `symdyn converge` run as a user runs it, on short runs (the convergence targets themselves are checked by
//! symdyn-sim's `tests/convergence_targets.rs`): the exact `--json` object, the table, the figures and the signal log,
//! the same for `--multistep` and `--payload`, and bad input ending with exit code 1 (2 for usage errors) and a
//! message naming the problem.

use std::path::Path;
use std::process::Output;

mod command;
use command::{TempDir, assert_fails_with, stderr, stdout, symdyn};

/// Asserts that `dir` holds the four figures, each file named `{prefix}{figure}.svg`, as SVG documents.
fn assert_figures(dir: &Path, prefix: &str) {
    for figure in ["path", "error", "control", "parameters"] {
        let file = dir.join(format!("{prefix}{figure}.svg"));
        let svg = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{} is not an SVG", file.display());
    }
}

/// Parses stdout as exactly one JSON value and checks that it is the documented object for `robot` with `joints`
/// tracking errors and `seconds` simulated, no `null` anywhere; returns the rows. Every row has `name, real,
/// estimated` and `accuracy_percent` with the paper's accuracy (none where the real or the estimated value is 0);
/// with `base_rows` (a run's base parameters, not a load's) also `torque_share_percent` and `judged_error_percent`,
/// and where the real value is not 0 the signed `error_percent` and the information's `predicted_bias_percent`,
/// `predicted_error_percent` (equal to `error_percent`: the parts add up to the error) and `standard_error_percent`.
fn documented_object(
    out: &Output,
    robot: &str,
    joints: usize,
    seconds: f64,
    base_rows: bool,
) -> Vec<serde_json::Value> {
    assert!(out.status.success(), "converge failed:\n{}", stderr(out));
    let text = stdout(out);
    assert!(!text.contains("null"), "the JSON holds null:\n{text}");
    let value: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}):\n{text}"));
    let object = value.as_object().expect("an object");
    let mut keys: Vec<&str> = object.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["max_tracking_error", "parameters", "robot", "saturated_samples", "sensing", "simulated_seconds"]
    );
    assert_eq!(value["robot"], robot);
    assert!(["ideal", "encoder"].contains(&value["sensing"].as_str().unwrap_or("")), "{value}");
    let parameters = value["parameters"].as_array().expect("parameters").clone();
    for p in &parameters {
        let mut keys: Vec<&str> = p.as_object().expect("row").keys().map(String::as_str).collect();
        keys.sort_unstable();
        let (real, estimated) = (p["real"].as_f64().unwrap(), p["estimated"].as_f64().unwrap());
        let mut want = vec!["estimated", "name", "real"];
        if real != 0.0 && estimated != 0.0 {
            want.push("accuracy_percent");
            let a = p["accuracy_percent"].as_f64().expect("a number");
            assert!((a - 100.0 * real / estimated).abs() <= 1e-9 * a.abs().max(1.0), "{p}");
        }
        if base_rows {
            want.extend(["torque_share_percent", "judged_error_percent"]);
            if real != 0.0 {
                want.extend([
                    "error_percent",
                    "predicted_bias_percent",
                    "predicted_error_percent",
                    "standard_error_percent",
                ]);
                let e = p["error_percent"].as_f64().expect("a number");
                assert!((e - 100.0 * (estimated - real) / real.abs()).abs() <= 1e-9 * e.abs().max(1.0), "{p}");
                let predicted = p["predicted_error_percent"].as_f64().expect("a number");
                assert!((predicted - e).abs() <= 1e-3, "the parts do not add up to the error: {p}");
            }
        }
        want.sort_unstable();
        assert_eq!(keys, want, "{p}");
    }
    assert_eq!(value["max_tracking_error"].as_array().map(Vec::len), Some(joints), "{value}");
    let got = value["simulated_seconds"].as_f64().unwrap();
    assert!((got - seconds).abs() < 0.006, "simulated {got} s, want {seconds}");
    assert!(value["saturated_samples"].as_u64().is_some());
    parameters
}

/// The names of the rows.
fn names(rows: &[serde_json::Value]) -> Vec<&str> {
    rows.iter().map(|p| p["name"].as_str().expect("a name")).collect()
}

#[test]
fn json_is_exactly_the_documented_object() {
    let rows = documented_object(&symdyn(&["converge", "scara", "--duration", "0.5", "--json"]), "scara", 4, 0.5, true);
    // The SCARA's 15 base parameters, in the model's order.
    assert_eq!(rows.len(), 15, "{rows:?}");
    assert_eq!(rows[0]["name"], "ZZR1");
}

#[test]
fn what_the_controller_senses_is_a_choice_and_it_changes_the_run() {
    let run = |extra: &[&str]| {
        let mut args = vec!["converge", "scara", "--duration", "0.3", "--json"];
        args.extend_from_slice(extra);
        let out = symdyn(&args);
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        (documented_object(&out, "scara", 4, 0.3, true), json["sensing"].as_str().unwrap_or("").to_string())
    };
    let (default, default_sensing) = run(&[]);
    let (encoder, encoder_sensing) = run(&["--sensing", "encoder"]);
    let (ideal, ideal_sensing) = run(&["--sensing", "ideal"]);
    let (filtered, filtered_sensing) = run(&["--sensing", "ideal", "--velocity-cutoff", "100"]);
    let (noisy, noisy_sensing) = run(&["--position-noise", "1count"]);
    let (currents, currents_sensing) = run(&["--current-noise", "0.05"]);
    assert_eq!(
        [&default_sensing, &encoder_sensing, &ideal_sensing, &filtered_sensing, &noisy_sensing, &currents_sensing],
        ["encoder", "encoder", "ideal", "ideal", "encoder", "encoder"]
    );
    // Encoder sensing is the default; each other choice changes what the controller sees, so the estimates.
    assert_eq!(default, encoder);
    for (name, other) in [("ideal", &ideal), ("filtered", &filtered), ("noisy", &noisy)] {
        assert!(encoder.iter().zip(other).any(|(a, b)| a["estimated"] != b["estimated"]), "{name}: {other:?}");
    }
    // The measured currents enter the prediction only, which starts after 0.25 s here: the same until then.
    assert_eq!(encoder, currents);
    let longer = |extra: &[&str]| {
        let mut args = vec!["converge", "scara", "--duration", "0.6", "--json"];
        args.extend_from_slice(extra);
        documented_object(&symdyn(&args), "scara", 4, 0.6, true)
    };
    let (commanded, measured) = (longer(&[]), longer(&["--current-noise", "0.05"]));
    assert!(commanded.iter().zip(&measured).any(|(a, b)| a["estimated"] != b["estimated"]), "{measured:?}");
    assert!(ideal.iter().zip(&filtered).any(|(a, b)| a["estimated"] != b["estimated"]));
    // Options that do not go together, and values that are none, are refused naming the option.
    for (args, option, code) in [
        (&["--sensing", "ideal", "--position-noise", "1count"][..], "--position-noise", 1),
        (&["--velocity-cutoff", "100"][..], "--velocity-cutoff", 1),
        (&["--velocity-cutoff", "0"][..], "--velocity-cutoff", 2),
        (&["--position-noise", "-1"][..], "--position-noise", 2),
        (&["--position-noise", "2 bits"][..], "--position-noise", 2),
        (&["--sensing", "tachometer"][..], "--sensing", 2),
        (&["--sensing", "ideal", "--current-noise", "0.01"][..], "--current-noise", 1),
        (&["--current-noise", "-0.1"][..], "--current-noise", 2),
    ] {
        let mut all = vec!["converge", "scara", "--duration", "0.3"];
        all.extend_from_slice(args);
        let out = symdyn(&all);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(option), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn the_table_figures_and_log_are_written() {
    let tmp = TempDir::new("converge-figures");
    let dir = tmp.0.clone();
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
    assert_figures(&plots, "");
    let csv = std::fs::read_to_string(&log).expect("the log");
    let header = csv.lines().next().expect("a header");
    assert!(header.starts_with("t,") && header.contains("q1") && header.contains("tau1"), "{header}");
    // One row per sampling instant of 1 ms over 0.2 s, both ends included.
    assert_eq!(csv.lines().count() - 1, 201, "rows");
}

#[test]
fn multistep_json_is_the_documented_object_of_the_6dof_run() {
    let out = symdyn(&["converge", "puma560", "--multistep", "--duration", "0.1", "--json"]);
    // --duration is per step: the 6-DOF run lasts 0.1 s.
    let rows = documented_object(&out, "puma560", 6, 0.1, true);
    // The 6-DOF PUMA's 58 base parameters, in the model's order: link parameters, then the drives' terms.
    assert_eq!(rows.len(), 58, "{:?}", names(&rows));
    let got = names(&rows);
    assert_eq!((got[0], got[36], got[57]), ("ZZR1", "FV1", "FO6"), "{got:?}");
}

#[test]
fn multistep_prints_both_steps_and_draws_and_logs_both() {
    let tmp = TempDir::new("converge-multistep");
    let dir = tmp.0.clone();
    let (plots, log) = (dir.join("plots"), dir.join("run.csv"));
    let out = symdyn(&[
        "converge",
        "puma560",
        "--multistep",
        "--duration",
        "0.05",
        "--plot",
        plots.to_str().unwrap(),
        "--plot-format",
        "svg",
        "--log",
        log.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "converge failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in
        ["step 1: puma560_3dof", "lock map", "step 2", "robot: puma560 ", "FO6", "saturated samples", "wall time"]
    {
        assert!(text.contains(word), "the report should contain `{word}`:\n{text}");
    }
    // The 3-DOF model is the 6-DOF one with the wrist locked: the map fits to rounding.
    let residual: f64 = text
        .split("largest residual ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no residual in:\n{text}"));
    assert!(residual < 1e-12, "lock map residual {residual}, want < 1e-12");
    for step in ["step1_", "step2_"] {
        assert_figures(&plots, step);
    }
    // Step 2's log under the given name with six joints, step 1's beside it with three; 51 instants of 1 ms each.
    for (file, joints) in [(log.clone(), 6), (dir.join("step1_run.csv"), 3)] {
        let csv = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let header = csv.lines().next().expect("a header");
        let has = |j: usize| header.split(',').any(|c| c == format!("q{j}"));
        assert!(has(joints) && !has(joints + 1), "{}: want joints q1..q{joints}: {header}", file.display());
        assert_eq!(csv.lines().count() - 1, 51, "{}: rows", file.display());
    }
}

#[test]
fn payload_json_has_the_loads_rows() {
    let out = symdyn(&[
        "converge",
        "puma560",
        "--payload",
        "2,0.02,-0.01,0.08",
        "--payload-inertia",
        "0.004,0.0001,0,0.005,0,0.003",
        "--duration",
        "0.1",
        "--json",
    ]);
    let rows = documented_object(&out, "puma560", 6, 0.1, false);
    assert_eq!(names(&rows), ["XX6", "XY6", "XZ6", "YY6", "YZ6", "ZZ6", "MX6", "MY6", "MZ6", "M6"]);
    // The real values: the load's parameters about the link frame's origin (parallel axes), computed here by hand.
    let (m, [x, y, z]) = (2.0, [0.02, -0.01, 0.08]);
    let want = [
        0.004 + m * (y * y + z * z),
        0.0001 - m * x * y,
        -m * x * z,
        0.005 + m * (x * x + z * z),
        -m * y * z,
        0.003 + m * (x * x + y * y),
        m * x,
        m * y,
        m * z,
        m,
    ];
    for (row, want) in rows.iter().zip(want) {
        let got = row["real"].as_f64().unwrap();
        assert!((got - want).abs() <= 1e-12, "{}: real {got}, want {want}", row["name"]);
    }
}

#[test]
fn payload_prints_the_load_table_and_draws_the_tuned_parameters() {
    let tmp = TempDir::new("converge-payload");
    let dir = tmp.0.clone();
    let (plots, log) = (dir.join("plots"), dir.join("run.csv"));
    let out = symdyn(&[
        "converge",
        "scara",
        "--payload",
        "1.5",
        "--duration",
        "0.1",
        "--plot",
        plots.to_str().unwrap(),
        "--plot-format",
        "svg",
        "--log",
        log.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "converge failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in ["payload identification on link 4", "solid sphere", "identifiable", "frozen parameters", "saturated"] {
        assert!(text.contains(word), "the report should contain `{word}`:\n{text}");
    }
    // The default inertia, 2/5 m r² with r = 5 cm, is the load's XX4 (its centre of mass at the origin).
    let xx4 = text.lines().find(|l| l.starts_with("XX4 ")).unwrap_or_else(|| panic!("no XX4 row:\n{text}"));
    let real: f64 = xx4.split_whitespace().nth(1).and_then(|v| v.parse().ok()).expect("a real value");
    assert!((real - 0.4 * 1.5 * 0.05 * 0.05).abs() < 1e-6, "XX4 real {real}, want 0.0015");
    // The SCARA's last link: only the planar combinations are seen; XX4 moves no base parameter.
    assert!(xx4.trim_end().ends_with("no"), "XX4 is not identifiable on the SCARA: {xx4}");
    let svg = std::fs::read_to_string(plots.join("parameters.svg")).expect("the parameter figure");
    // The load changes MR3 (M3 + M4), ZZ4, MX4 and MY4 (true values 0: drawn as themselves).
    assert!(svg.contains("MR3 / real") && svg.contains("ZZ4 / real"), "the load changes MR3 and ZZ4");
    assert!(!svg.contains("FV1 / real"), "a frozen parameter (FV1) is not drawn");
    let csv = std::fs::read_to_string(&log).expect("the log");
    // One row per sampling instant of 5 ms over 0.1 s, both ends included.
    assert_eq!(csv.lines().count() - 1, 21, "rows");
}

#[test]
fn bad_multistep_and_payload_input_names_the_problem() {
    assert_fails_with(
        &symdyn(&["converge", "scara", "--multistep"]),
        &["--multistep runs puma560 only", "puma560_3dof", "`scara`"],
    );
    let payload = |value: &str| symdyn(&["converge", "scara", "--payload", value, "--duration", "0.1"]);
    assert_fails_with(&payload("-1"), &["--payload", "mass must be positive", "-1"]);
    assert_fails_with(&payload("1,2"), &["--payload has 2 values", "MASS,CX,CY,CZ"]);
    assert_fails_with(&payload("1,0,nan,0"), &["--payload", "not a finite number (entry 3)"]);
    assert_fails_with(&payload("1,x"), &["--payload", "`x` is not a number (entry 2)"]);
    let inertia = |value: &str| symdyn(&["converge", "scara", "--payload", "1", "--payload-inertia", value]);
    assert_fails_with(&inertia("0.1,0,0"), &["--payload-inertia has 3 values", "IXX,IXY,IXZ,IYY,IYZ,IZZ"]);
    assert_fails_with(&inertia("0.3,0,0,0.1,0,0.1"), &["--payload-inertia", "not the inertia of a body"]);
    assert_fails_with(&inertia("0.1,0,0,-0.1,0,0.1"), &["--payload-inertia", "not the inertia of a body"]);
    // Usage errors: clap's exit code 2, naming the flags.
    for args in [
        &["converge", "puma560", "--multistep", "--payload", "1"][..],
        &["converge", "scara", "--payload", "1", "--strategy", "s.toml"],
        &["converge", "scara", "--payload-inertia", "0.1,0,0,0.1,0,0.1"],
    ] {
        let out = symdyn(args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: a usage error: {err}");
        assert!(err.contains("--payload"), "{args:?}: {err}");
    }
}

#[test]
fn bad_input_names_the_problem() {
    assert_fails_with(&symdyn(&["converge", "kuka", "--duration", "0.1"]), &["kuka"]);
    let tmp = TempDir::new("converge-bad");
    let dir = tmp.0.clone();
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
}
