//! `symdyn identify` run as a user runs it, on data the test simulates and writes to a temporary directory: the
//! JSON object's exact shape and values against the known answer, the text report, the plot files, the payload
//! mode, and bad input ending with exit code 1 and a message naming the problem.

use std::path::Path;

use generated::Puma5603Dof;
use symdyn_ident::idim::{ExcitationOptions, FrictionTerms, Layout, design_excitation, simulate};
use symdyn_model::RobotModel;

mod command;
use command::{TempDir, assert_fails_with, stderr, stdout, symdyn};

/// The EMPS force model and motion of the test files.
const EMPS_TRUTH: [f64; 4] = [95.0, 200.0, 20.0, -3.0];
const GAIN: f64 = 35.15065188;

/// Writes an EMPS-like file (columns `t_s`, `q_meas_m`, `u_V` = force / gain) of `samples` at 1 kHz, with `bad`
/// replacing the voltage of data row 5 if given.
fn write_emps(path: &str, samples: usize, bad: Option<&str>) {
    let w = 2.0 * std::f64::consts::PI * 0.5;
    let [m, fv, fc, fo] = EMPS_TRUTH;
    let mut csv = String::from("t_s,q_meas_m,u_V\n");
    for k in 0..samples {
        let t = k as f64 * 1e-3;
        let q = 0.12 + 0.08 * (w * t).sin() + 0.02 * (3.0 * w * t).cos();
        let qd = 0.08 * w * (w * t).cos() - 0.06 * w * (3.0 * w * t).sin();
        let qdd = -0.08 * w * w * (w * t).sin() - 0.18 * w * w * (3.0 * w * t).cos();
        let u = (m * qdd + fv * qd + fc * qd.signum() + fo) / GAIN;
        match (k, bad) {
            (4, Some(cell)) => csv.push_str(&format!("{t},{q},{cell}\n")),
            _ => csv.push_str(&format!("{t},{q},{u}\n")),
        }
    }
    std::fs::write(path, csv).expect("write the EMPS file");
}

const EMPS_COLUMNS: [&str; 8] =
    ["--time-column", "t_s", "--q-columns", "q_meas_m", "--torque-column", "1=u_V", "--gain", "1=35.15065188"];

/// Runs `identify` with `args` and parses stdout, which must be exactly one JSON object.
fn identify_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["identify"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = symdyn(&all);
    assert!(out.status.success(), "identify failed:\n{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(text.trim().lines().count(), 1, "one line of JSON, got:\n{text}");
    let value: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}):\n{text}"));
    assert!(value.is_object(), "want a JSON object, got {value}");
    value
}

/// The parameter `name` of a JSON answer: (value, std, relative std %).
fn parameter(json: &serde_json::Value, name: &str) -> (f64, f64, f64) {
    let p = json["parameters"]
        .as_array()
        .expect("parameters is an array")
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("no parameter {name} in {json}"));
    let number = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("{name}.{k} is not a number: {p}"));
    (number("value"), number("std"), number("relative_std_percent"))
}

#[test]
fn emps_json_has_exactly_the_documented_keys_and_the_axis_parameters() {
    let dir = TempDir::new("emps-json");
    let data = dir.file("emps.csv");
    write_emps(&data, 5000, None);
    let mut args = vec!["emps", "--data", &data];
    args.extend_from_slice(&EMPS_COLUMNS);
    let json = identify_json(&args);
    let mut keys: Vec<&str> = json.as_object().expect("object").keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "condition_number",
            "parameters",
            "relative_error_percent",
            "rms_error",
            "robot",
            "validation_relative_error_percent"
        ]
    );
    assert_eq!(json["robot"], "emps");
    for p in json["parameters"].as_array().expect("array") {
        let mut k: Vec<&str> = p.as_object().expect("object").keys().map(String::as_str).collect();
        k.sort_unstable();
        assert_eq!(k, ["name", "relative_std_percent", "std", "value"], "{p}");
    }
    for (name, want) in ["M1", "FV1", "FC1", "FO1"].iter().zip(EMPS_TRUTH) {
        let (value, std, rel) = parameter(&json, name);
        assert!((value - want).abs() <= 0.01 * want.abs(), "{name}: got {value}, want {want}");
        assert!((rel - 100.0 * std / value.abs()).abs() <= 1e-9 * rel.abs().max(1.0), "{name}: relative std {rel}");
    }
    assert_eq!(json["rms_error"].as_array().map(Vec::len), Some(1));
    let held_out = json["validation_relative_error_percent"].as_f64().expect("the last 20 % held out");
    assert!(held_out < 0.5, "held-out error {held_out} %");
    assert!(json["condition_number"].as_f64().is_some_and(|c| c >= 1.0), "{}", json["condition_number"]);
    args.extend_from_slice(&["--holdout", "0"]);
    let whole = identify_json(&args);
    assert!(whole["validation_relative_error_percent"].is_null(), "no validation: {whole}");
}

/// Writes a simulated 3-DOF PUMA run (with a load of `payload` added to link 3) in the default columns.
fn write_puma(path: &str, payload: Option<[f64; 10]>) {
    let model = Puma5603Dof;
    let options = ExcitationOptions { iterations: 30, seed: 8, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&model, &options).expect("designed").trajectory;
    let mut pi = model.nominal_standard_parameters().to_vec();
    if let Some(load) = payload {
        for (k, v) in load.iter().enumerate() {
            pi[20 + k] += v;
        }
    }
    let beta = model.base_parameters_of(&pi).expect("42 standard parameters");
    let layout = Layout::new(&model, &FrictionTerms::none());
    let record = simulate(&model, &layout, &beta, &trajectory, 200.0).expect("simulated");
    let mut csv = String::from("t,q1,q2,q3,qd1,qd2,qd3,tau1,tau2,tau3\n");
    let qd = record.qd.as_ref().expect("simulated velocities");
    for (k, t) in record.time.iter().enumerate() {
        let cells: Vec<String> = std::iter::once(*t)
            .chain((0..3).map(|j| record.q[j][k]))
            .chain((0..3).map(|j| qd[j][k]))
            .chain((0..3).map(|j| record.tau[j][k]))
            .map(|v| v.to_string())
            .collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    std::fs::write(path, csv).expect("write the PUMA file");
}

#[test]
fn puma_text_report_and_plots() {
    let dir = TempDir::new("puma-text");
    let data = dir.file("puma.csv");
    write_puma(&data, None);
    let png = dir.file("torques.png");
    let out = symdyn(&["identify", "puma560_3dof", "--data", &data, "--plot", &png]);
    assert!(out.status.success(), "identify failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in [
        "robot puma560_3dof: 3 joints, 25 base parameters",
        "condition number (column-scaled stacked regressor)",
        "rel. std %",
        "ZZR1",
        "FO3",
        "essential parameters",
        "RMS torque error per joint (validation)",
        "relative error (validation",
        "physical consistency",
        "measured velocities",
    ] {
        assert!(text.contains(word), "the report should contain `{word}`:\n{text}");
    }
    let bytes = std::fs::read(&png).expect("the PNG was written");
    assert_eq!(&bytes[1..4], b"PNG", "a PNG file");
    let svg = dir.file("torques.svg");
    let out = symdyn(&["identify", "puma560_3dof", "--data", &data, "--plot", &svg, "--json"]);
    assert!(out.status.success(), "identify failed:\n{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).expect("the SVG was written");
    assert!(text.contains("<svg") && text.contains("predicted"), "an SVG with the legend");
}

#[test]
fn payload_json_gives_the_load_within_two_percent() {
    let dir = TempDir::new("payload");
    let data = dir.file("loaded.csv");
    let (m, c) = (2.0, [0.05, -0.02, 0.04]);
    let load = [
        0.01 + m * (c[1] * c[1] + c[2] * c[2]),
        -m * c[0] * c[1],
        -m * c[0] * c[2],
        0.012 + m * (c[0] * c[0] + c[2] * c[2]),
        -m * c[1] * c[2],
        0.008 + m * (c[0] * c[0] + c[1] * c[1]),
        m * c[0],
        m * c[1],
        m * c[2],
        m,
    ];
    write_puma(&data, Some(load));
    let json = identify_json(&["puma560_3dof", "--data", &data, "--payload"]);
    for (k, name) in ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"].iter().enumerate() {
        let (value, _, _) = parameter(&json, name);
        assert!((value - load[k]).abs() <= 0.02 * load[k].abs() + 1e-5, "{name}: got {value}, want {}", load[k]);
    }
    let out = symdyn(&["identify", "puma560_3dof", "--data", &data, "--payload"]);
    let text = stdout(&out);
    assert!(text.contains("centre of mass") && text.contains("inertia about the centre of mass"), "{text}");
}

#[test]
fn bad_input_is_named() {
    let dir = TempDir::new("bad");
    let good = dir.file("good.csv");
    write_emps(&good, 3000, None);
    let out = symdyn(&["identify", "kuka", "--data", &good]);
    assert_fails_with(&out, &["kuka", "emps", "panda", "puma560", "scara"]);
    let nan = dir.file("nan.csv");
    write_emps(&nan, 3000, Some("nan"));
    let mut args = vec!["identify", "emps", "--data", &nan];
    args.extend_from_slice(&EMPS_COLUMNS);
    assert_fails_with(&symdyn(&args), &["nan.csv", "line 6", "`u_V`"]);
    let mut args = vec!["identify", "emps", "--data", &good, "--gain", "2=3"];
    args.extend_from_slice(&EMPS_COLUMNS[..6]);
    assert_fails_with(&symdyn(&args), &["--gain 2=3", "joint 2 does not exist"]);
    let mut args = vec!["identify", "emps", "--data", &good, "--plot", "torques.jpg"];
    args.extend_from_slice(&EMPS_COLUMNS);
    assert_fails_with(&symdyn(&args), &[".png or .svg"]);
    let short = dir.file("short.csv");
    write_emps(&short, 100, None);
    let mut args = vec!["identify", "emps", "--data", &short];
    args.extend_from_slice(&EMPS_COLUMNS);
    assert_fails_with(&symdyn(&args), &["too few"]);
    // A standing axis: nothing but the offset is excited.
    let still = dir.file("still.csv");
    let mut csv = String::from("t,q1,tau1\n");
    for k in 0..3000 {
        csv.push_str(&format!("{},0.1,-3\n", k as f64 * 1e-3));
    }
    std::fs::write(&still, csv).expect("write");
    assert_fails_with(&symdyn(&["identify", "emps", "--data", &still]), &["rank", "M1", "FV1", "FC1"]);
    let missing = Path::new(&good).with_file_name("missing.csv");
    assert_fails_with(&symdyn(&["identify", "emps", "--data", missing.to_str().expect("UTF-8")]), &["missing.csv"]);
}

#[test]
fn the_report_says_which_cutoff_was_chosen_and_why() {
    // 20 s of the EMPS motion (harmonics at 0.5 and 1.5 Hz): the default cutoff is 7 × its bandwidth, about 1.5 Hz
    // plus the window's spread (1.7/T, T = 16 s estimated), far below the sampling rate / 20.
    let dir = TempDir::new("cutoff");
    let data = dir.file("emps.csv");
    write_emps(&data, 20_000, None);
    let mut args = vec!["identify", "emps", "--data", &data];
    args.extend_from_slice(&EMPS_COLUMNS);
    let out = symdyn(&args);
    assert!(out.status.success(), "identify failed:\n{}", stderr(&out));
    let text = stdout(&out);
    let line =
        text.lines().find(|l| l.starts_with("low-pass cutoff ")).unwrap_or_else(|| panic!("no cutoff line:\n{text}"));
    let cutoff: f64 =
        line["low-pass cutoff ".len()..].split(' ').next().and_then(|c| c.parse().ok()).expect("a number");
    assert!((10.5..=12.0).contains(&cutoff), "cutoff {cutoff} Hz, want 7 × about 1.6 Hz: {line}");
    for word in ["= 7 × the motion's bandwidth", "99.9 %", "velocity by central differences", "q1"] {
        assert!(line.contains(word), "the cutoff line should contain `{word}`: {line}");
    }
    // With --json the note goes to stderr, and stdout stays one JSON object.
    args.push("--json");
    let out = symdyn(&args);
    assert!(out.status.success(), "identify failed:\n{}", stderr(&out));
    assert!(stderr(&out).contains("note: low-pass cutoff"), "stderr:\n{}", stderr(&out));
    assert_eq!(stdout(&out).trim().lines().count(), 1, "one line of JSON:\n{}", stdout(&out));
    // A given cutoff wins, and says so.
    args.pop();
    args.extend_from_slice(&["--cutoff", "30"]);
    let text = stdout(&symdyn(&args));
    assert!(text.contains("low-pass cutoff 30 Hz as given"), "{text}");
    assert!(text.contains("Butterworth order 4 at 30 Hz"), "{text}");
}

/// `--data` repeated: the runs of a log that paused, each filtered on its own and estimated together; the file
/// with the pause in it is refused, naming the gap; a payload takes one run.
#[test]
fn several_runs_and_a_log_with_a_gap() {
    let dir = TempDir::new("runs");
    let whole = dir.file("whole.csv");
    write_emps(&whole, 12000, None);
    let text = std::fs::read_to_string(&whole).expect("read");
    let lines: Vec<&str> = text.lines().collect();
    // Rows 1..=5000 and 6001..=12000: the logger paused for a second.
    let (first, second, paused) = (dir.file("first.csv"), dir.file("second.csv"), dir.file("paused.csv"));
    std::fs::write(&first, lines[..=5000].join("\n") + "\n").expect("write");
    std::fs::write(&second, format!("{}\n{}\n", lines[0], lines[6001..].join("\n"))).expect("write");
    std::fs::write(&paused, format!("{}\n{}\n", lines[..=5000].join("\n"), lines[6001..].join("\n"))).expect("write");
    let mut args = vec!["emps", "--data", &first, "--data", &second];
    args.extend_from_slice(&EMPS_COLUMNS);
    let json = identify_json(&args);
    for (name, want) in ["M1", "FV1", "FC1", "FO1"].iter().zip(EMPS_TRUTH) {
        let (got, _, _) = parameter(&json, name);
        assert!((got - want).abs() <= 0.01 * want.abs(), "{name}: got {got}, want {want}");
    }
    let mut all = vec!["identify"];
    all.extend_from_slice(&args);
    let out = symdyn(&all);
    let report = stdout(&out);
    assert!(report.contains("data: 2 runs, each filtered on its own"), "{report}");
    assert!(report.contains("first.csv, 5000 samples") && report.contains("second.csv, 6000 samples"), "{report}");
    let mut args = vec!["identify", "emps", "--data", &paused];
    args.extend_from_slice(&EMPS_COLUMNS);
    assert_fails_with(&symdyn(&args), &["paused.csv", "the time stamps jump by 1.001 s, from 4.999 s to 6 s"]);
    let mut args = vec!["identify", "emps", "--data", &first, "--data", &second, "--payload"];
    args.extend_from_slice(&EMPS_COLUMNS);
    assert_fails_with(&symdyn(&args), &["--payload identifies a load from one run", "2 --data files"]);
}
