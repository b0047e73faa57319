//! The `symdyn` command run as a user runs it: JSON output checked against the numeric Newton–Euler reference,
//! readable `inspect` output, and every bad input ending with exit code 1 and a message naming the problem.

use std::path::PathBuf;

use symdyn::dynamics::rnea;
use symdyn::robot::Robot;

mod command;
use command::{assert_fails_with, numbers, stderr, stdout, symdyn};

/// A PUMA 560 state with every velocity nonzero, so that viscous and Coulomb friction contribute.
const Q: &str = "0.3,-0.7,1.1,-0.4,0.9,-1.3";
const QD: &str = "0.5,-0.8,0.35,-1.2,0.6,0.9";
const QDD: &str = "-1.5,0.4,2.2,-0.3,1.7,-0.9";

fn parse_list(text: &str) -> Vec<f64> {
    text.split(',').map(|x| x.parse().expect("test constant")).collect()
}

/// Runs `eval` with `--json` and parses stdout, which must be exactly one JSON object.
fn eval_json(robot: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["eval", robot, "--q", Q, "--qd", QD, "--qdd", QDD, "--json"];
    args.extend_from_slice(extra);
    let out = symdyn(&args);
    assert!(out.status.success(), "eval failed:\n{}", stderr(&out));
    let value: serde_json::Value = serde_json::from_str(&stdout(&out))
        .unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}):\n{}", stdout(&out)));
    assert!(value.is_object(), "want a JSON object, got {value}");
    value
}

/// Asserts `got ≈ want` entry by entry, relative to the largest entry of `want`.
fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let rel = (g - w).abs() / w.abs().max(scale);
        assert!(rel <= tol, "{what}[{i}]: got {g}, want {w} (rel. err {rel:e} > {tol:e})");
    }
}

fn load(name: &str) -> Robot {
    Robot::load(name, None, None).expect("built-in robot loads").0
}

#[test]
fn eval_json_has_exactly_the_documented_keys() {
    let value = eval_json("puma560", &[]);
    let mut keys: Vec<&str> = value.as_object().expect("object").keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["coriolis", "dof", "gravity", "mass_matrix", "tau"]);
    assert_eq!(value["dof"].as_u64(), Some(6));
    let h = value["mass_matrix"].as_array().expect("mass_matrix is an array");
    assert_eq!(h.len(), 6, "mass matrix rows");
    assert!(h.iter().all(|row| row.as_array().is_some_and(|r| r.len() == 6)), "mass matrix is 6 x 6: {h:?}");
    for key in ["coriolis", "gravity", "tau"] {
        assert_eq!(numbers(&value, key).len(), 6, "`{key}` has one entry per joint");
    }
}

#[test]
fn eval_json_tau_matches_rnea() {
    let value = eval_json("puma560", &[]);
    let robot = load("puma560");
    let want = rnea::inverse_dynamics(&robot, &parse_list(Q), &parse_list(QD), &parse_list(QDD)).expect("rnea");
    assert_close(&numbers(&value, "tau"), &want, 1e-9, "tau");
}

#[test]
fn eval_no_drives_tau_matches_rnea_without_drives() {
    let value = eval_json("puma560", &["--no-drives"]);
    let robot = load("puma560").without_drives();
    let want = rnea::inverse_dynamics(&robot, &parse_list(Q), &parse_list(QD), &parse_list(QDD)).expect("rnea");
    assert_close(&numbers(&value, "tau"), &want, 1e-9, "tau (no drives)");
    // The drive terms matter at this state, so the two outputs must differ.
    let with_drives = numbers(&eval_json("puma560", &[]), "tau");
    assert!(
        with_drives.iter().zip(&want).any(|(a, b)| (a - b).abs() > 1e-6),
        "--no-drives should change tau: {with_drives:?} vs {want:?}"
    );
}

#[test]
fn eval_json_parts_match_rnea() {
    let value = eval_json("puma560", &[]);
    let robot = load("puma560");
    let (q, qd) = (parse_list(Q), parse_list(QD));
    let gravity = rnea::gravity_torques(&robot, &q).expect("rnea gravity");
    assert_close(&numbers(&value, "gravity"), &gravity, 1e-9, "gravity");
    let coriolis = rnea::coriolis_torques(&robot, &q, &qd).expect("rnea coriolis");
    assert_close(&numbers(&value, "coriolis"), &coriolis, 1e-9, "coriolis");
}

#[test]
fn eval_accepts_negative_numbers_with_and_without_equals_sign() {
    let (q, qd, qdd) = ("-0.1,0.2,-0.3", "-1,0,1", "-2.5,-0.5,3");
    let spaced = symdyn(&["eval", "puma560_3dof", "--q", q, "--qd", qd, "--qdd", qdd, "--json"]);
    let equals = symdyn(&[
        "eval",
        "puma560_3dof",
        &format!("--q={q}"),
        &format!("--qd={qd}"),
        &format!("--qdd={qdd}"),
        "--json",
    ]);
    assert!(spaced.status.success(), "`--q -0.1,…` failed:\n{}", stderr(&spaced));
    assert!(equals.status.success(), "`--q=-0.1,…` failed:\n{}", stderr(&equals));
    assert_eq!(stdout(&spaced), stdout(&equals));
}

#[test]
fn eval_text_output_has_every_section() {
    let out = symdyn(&["eval", "scara", "--q", "0.1,0.2,0.05,0.3", "--qd", "1,-1,0.5,2", "--qdd", "0,0,0,0"]);
    assert!(out.status.success(), "eval failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in ["mass matrix H(q)", "C(q,qd) qd", "D(q)", "tau"] {
        assert!(text.contains(word), "text output should contain `{word}`:\n{text}");
    }
}

/// The functions of every generated model, as `symdyn gen` emits them.
const GENERATED_FUNCTIONS: [&str; 13] = [
    "base_parameters",
    "coriolis_matrix",
    "forward_dynamics",
    "forward_dynamics_derivatives",
    "gravity_torques",
    "inverse_dynamics",
    "inverse_dynamics_derivatives",
    "link_poses",
    "mass_matrix",
    "slotine_li_regressor",
    "tip_jacobian",
    "tip_jacobian_dot_qd",
    "tip_pose",
];

/// A SCARA state with every velocity nonzero.
const SCARA: [&str; 3] = ["0.1,0.2,0.05,0.3", "1,-1,0.5,2", "-0.7,0.4,1.3,0.2"];

/// Runs `eval scara --json` at [`SCARA`] with `extra` options.
fn scara_json(extra: &[&str]) -> serde_json::Value {
    let [q, qd, qdd] = SCARA;
    let mut args = vec!["eval", "scara", "--q", q, "--qd", qd, "--qdd", qdd, "--json"];
    args.extend_from_slice(extra);
    let out = symdyn(&args);
    assert!(out.status.success(), "eval failed:\n{}", stderr(&out));
    serde_json::from_str(&stdout(&out)).unwrap_or_else(|e| panic!("stdout is not one JSON value ({e})"))
}

/// Every number of a JSON value of nested arrays, in order.
fn flat(value: &serde_json::Value) -> Vec<f64> {
    match value {
        serde_json::Value::Array(items) => items.iter().flat_map(flat).collect(),
        x => vec![x.as_f64().unwrap_or_else(|| panic!("not a number: {x}"))],
    }
}

#[test]
fn eval_generated_json_has_every_function_and_its_torque_is_the_numeric_one() {
    for extra in [&[][..], &["--no-drives"][..]] {
        let generated = scara_json(&[extra, &["--generated"]].concat());
        let keys: Vec<&String> = generated.as_object().expect("an object").keys().collect();
        assert_eq!(keys, ["functions", "inputs"], "top-level keys {extra:?}");
        let functions = generated["functions"].as_object().expect("`functions` is an object");
        assert_eq!(functions.keys().collect::<Vec<_>>(), GENERATED_FUNCTIONS, "the function names {extra:?}");
        let numeric = scara_json(extra);
        let what = format!("generated vs numeric {extra:?}");
        assert_close(&flat(&functions["inverse_dynamics"]), &numbers(&numeric, "tau"), 1e-10, &format!("tau, {what}"));
        assert_close(&flat(&functions["mass_matrix"]), &flat(&numeric["mass_matrix"]), 1e-10, &format!("H, {what}"));
        assert_close(&flat(&functions["gravity_torques"]), &numbers(&numeric, "gravity"), 1e-10, &format!("D, {what}"));
        // The forward dynamics runs at the inverse dynamics' torque, so it gives q̈ back; Y_b β is τ.
        let inputs = &generated["inputs"];
        assert_eq!(flat(&inputs["tau"]), flat(&functions["inverse_dynamics"]), "the forward dynamics' tau");
        assert_close(&flat(&functions["forward_dynamics"]), &parse_list(SCARA[2]), 1e-10, "forward_dynamics");
        let y = flat(&functions["slotine_li_regressor"]);
        let beta = flat(&inputs["beta"]);
        let y_beta: Vec<f64> =
            y.chunks(beta.len()).map(|row| row.iter().zip(&beta).map(|(a, b)| a * b).sum()).collect();
        assert_close(&y_beta, &numbers(&numeric, "tau"), 1e-10, &format!("Y_b β, {what}"));
        assert_eq!(beta, flat(&functions["base_parameters"]), "β is base_parameters(π)");
    }
    // The rigid model has fewer base parameters than the one with its drive terms.
    let rigid = flat(&scara_json(&["--generated", "--no-drives"])["inputs"]["beta"]).len();
    assert!(rigid < flat(&scara_json(&["--generated"])["inputs"]["beta"]).len(), "--no-drives drops drive parameters");
}

#[test]
fn eval_generated_takes_tau_and_lists_every_function_as_text() {
    let [q, qd, qdd] = SCARA;
    let tau = "1,-2,0.5,0.1";
    let given = scara_json(&["--generated", "--tau", tau]);
    assert_eq!(flat(&given["inputs"]["tau"]), parse_list(tau));
    // H q̈ + C q̇ + D + drives = τ at the returned q̈: the inverse dynamics there gives τ back.
    let qdd_out = flat(&given["functions"]["forward_dynamics"]);
    let qdd_text = qdd_out.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
    let back = symdyn(&["eval", "scara", "--q", q, "--qd", qd, "--qdd", &qdd_text, "--json"]);
    assert!(back.status.success(), "eval failed:\n{}", stderr(&back));
    let back: serde_json::Value = serde_json::from_str(&stdout(&back)).expect("JSON");
    assert_close(&numbers(&back, "tau"), &parse_list(tau), 1e-10, "inverse dynamics at the forward dynamics' q̈");

    let out = symdyn(&["eval", "scara", "--q", q, "--qd", qd, "--qdd", qdd, "--generated"]);
    assert!(out.status.success(), "eval failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for word in GENERATED_FUNCTIONS.iter().chain(&["beta", "tau"]) {
        assert!(text.contains(word), "text output should contain `{word}`:\n{text}");
    }
    let out = symdyn(&["eval", "scara", "--q", q, "--qd", qd, "--qdd", qdd, "--tau", tau]);
    assert_eq!(out.status.code(), Some(2), "--tau without --generated is a usage error:\n{}", stderr(&out));
    let out = symdyn(&["eval", "scara", "--q", q, "--qd", qd, "--qdd", qdd, "--generated", "--tau", "1,2"]);
    assert_fails_with(&out, &["--tau", "2 values"]);
}

#[test]
fn inspect_scara_prints_inertia_terms() {
    let out = symdyn(&["inspect", "scara"]);
    assert!(out.status.success(), "inspect failed:\n{}", stderr(&out));
    let text = stdout(&out);
    let d11 = text.lines().find(|l| l.starts_with("D11 =")).unwrap_or_else(|| panic!("no `D11 =` line in:\n{text}"));
    assert!(d11.contains("S2") || d11.contains("C2"), "D11 of the SCARA depends on q2: {d11}");
    assert!(text.contains("D112 ="), "Christoffel terms printed:\n{text}");
    assert!(text.contains("of 40 D_ijk are zero"), "zero count of the D_ijk:\n{text}");
    assert!(!text.contains("Y1,"), "the regressor is not printed by default:\n{text}");
}

#[test]
fn inspect_regressor_prints_columns_by_name() {
    let out = symdyn(&["inspect", "scara", "--terms", "regressor", "--no-drives"]);
    assert!(out.status.success(), "inspect failed:\n{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("Y1,ZZ1 = "), "regressor column ZZ1 of row 1:\n{text}");
    assert!(!text.contains("IA1"), "--no-drives leaves out the armature:\n{text}");
    assert!(!text.contains("D11 ="), "only the requested terms:\n{text}");
}

#[test]
fn list_shows_every_builtin_robot() {
    let out = symdyn(&["list"]);
    assert!(out.status.success(), "list failed:\n{}", stderr(&out));
    let text = stdout(&out);
    for d in robots::ALL {
        assert!(text.lines().any(|l| l.starts_with(d.name) && l.contains(d.summary)), "`{}` missing:\n{text}", d.name);
    }
}

#[test]
fn unknown_robot_lists_builtin_names() {
    let out = symdyn(&["inspect", "no_such_robot"]);
    let mut words = vec!["no_such_robot"];
    words.extend(robots::names());
    assert_fails_with(&out, &words);
}

#[test]
fn non_number_in_q_names_the_option() {
    let out = symdyn(&["eval", "puma560", "--q", "1,x,3,0,0,0", "--qd", "0,0,0,0,0,0", "--qdd", "0,0,0,0,0,0"]);
    assert_fails_with(&out, &["--q", "`x` is not a number", "entry 2"]);
}

#[test]
fn wrong_number_of_values_is_an_error() {
    let out = symdyn(&["eval", "puma560", "--q", "0.1,0.2", "--qd", "0,0,0,0,0,0", "--qdd", "0,0,0,0,0,0"]);
    assert_fails_with(&out, &["--q has 2 values", "6 joints"]);
    let out = symdyn(&["eval", "puma560", "--q", "0,0,0,0,0,0", "--qd", "0,0,0,0,0,0", "--qdd", "0,0,0,0,0,0,0"]);
    assert_fails_with(&out, &["--qdd has 7 values"]);
}

/// A directory of its own under the system temp dir, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!("symdyn-cli-{tag}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn negative_mass_names_the_joint_and_field() {
    let dir = TempDir::new("negative-mass");
    let file = dir.0.join("two_links.toml");
    let text = r#"name = "two_links"
convention = "standard"

[[joint]]
type = "revolute"
a = 0.3
alpha = 0.0
d = 0.0

[joint.link]
mass = 1.0
com = [-0.15, 0.0, 0.0]
inertia = { about = "com", xx = 0.001, yy = 0.01, zz = 0.01 }

[[joint]]
name = "elbow"
type = "revolute"
a = 0.25
alpha = 0.0
d = 0.0

[joint.link]
mass = -2.0
com = [-0.1, 0.0, 0.0]
inertia = { about = "com", xx = 0.001, yy = 0.01, zz = 0.01 }
"#;
    std::fs::write(&file, text).expect("write temp description");
    let path = file.to_str().expect("temp path is UTF-8");
    let out = symdyn(&["eval", path, "--q", "0,0", "--qd", "0,0", "--qdd", "0,0"]);
    assert_fails_with(&out, &["joint 2", "elbow", "mass"]);
    // The same file with a valid mass loads, so the error above is about the mass.
    std::fs::write(&file, text.replace("mass = -2.0", "mass = 2.0")).expect("rewrite temp description");
    let out = symdyn(&["eval", path, "--q", "0,0", "--qd", "0,0", "--qdd", "0,0", "--json"]);
    assert!(out.status.success(), "valid file failed:\n{}", stderr(&out));
}

#[test]
fn params_json_has_the_documented_keys_and_the_known_counts() {
    let out = symdyn(&["params", "puma560", "--json"]);
    assert!(out.status.success(), "params failed: {}", stderr(&out));
    let text = stdout(&out);
    let v: serde_json::Value =
        serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("not one JSON object ({e}): {text}"));
    let obj = v.as_object().expect("an object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["base", "inertial_base", "parameters", "standard"]);
    // 60 inertial + 4 drive terms × 6 joints; 36 inertial base parameters (the known PUMA 560 result).
    assert_eq!((v["standard"].as_u64(), v["inertial_base"].as_u64()), (Some(84), Some(36)));
    let params = v["parameters"].as_array().expect("parameters array");
    assert_eq!(params.len() as u64, v["base"].as_u64().unwrap());
    for p in params {
        let mut k: Vec<&str> = p.as_object().unwrap().keys().map(String::as_str).collect();
        k.sort_unstable();
        assert_eq!(k, ["expression", "name", "value"], "entry {p}");
        assert!(p["value"].is_f64(), "value of {p}");
    }
    // The viscous friction of joint 1 is its own base parameter: B·G² from the reference table.
    let fv1 = params.iter().find(|p| p["name"] == "FV1").expect("FV1 listed");
    let want = 1.48e-3 * 62.6111f64.powi(2);
    assert!((fv1["value"].as_f64().unwrap() - want).abs() < 1e-9 * want, "FV1 = {fv1}, want {want}");
}

#[test]
fn graph_prints_text_dot_and_json() {
    let text = symdyn(&["graph", "scara"]);
    assert!(text.status.success(), "{}", stderr(&text));
    assert!(stdout(&text).contains("identification order"), "{}", stdout(&text));
    let dot = symdyn(&["graph", "scara", "--format", "dot"]);
    let dot_text = stdout(&dot);
    assert!(dot_text.trim_start().starts_with("digraph") && dot_text.trim_end().ends_with('}'), "{dot_text}");
    assert!(dot_text.contains("\"p:MR3\""), "the grouped mass of links 3 and 4 is a node: {dot_text}");
    let json = symdyn(&["graph", "scara", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(stdout(&json).trim()).expect("one JSON object");
    assert_eq!(v["robot"], "scara");
    assert_eq!(v["order"]["stages"][0]["joint"], 4, "identification starts with the last joint");
}

#[test]
fn gen_stats_json_has_exactly_the_documented_shape() {
    let out = symdyn(&["gen", "scara", "--stats", "--json"]);
    assert!(out.status.success(), "gen failed: {}", stderr(&out));
    let text = stdout(&out);
    let v: serde_json::Value =
        serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("not one JSON object ({e}): {text}"));
    let mut keys: Vec<&str> = v.as_object().expect("an object").keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["base", "dof", "functions", "largest_dropped", "robot"]);
    assert_eq!((v["robot"].as_str(), v["dof"].as_u64(), v["base"].as_u64()), (Some("scara"), Some(4), Some(15)));
    // The SCARA's description is exact: nothing is dropped as negligible.
    assert!(v["largest_dropped"].is_null(), "{}", v["largest_dropped"]);
    let mut names: Vec<&str> = v["functions"].as_object().expect("functions").keys().map(String::as_str).collect();
    names.sort_unstable();
    assert_eq!(
        names,
        [
            "coriolis_matrix",
            "forward_dynamics",
            "forward_dynamics_derivatives",
            "gravity_torques",
            "inverse_dynamics",
            "inverse_dynamics_derivatives",
            "link_poses",
            "mass_matrix",
            "slotine_li_regressor",
            "tip_jacobian",
            "tip_jacobian_dot_qd",
            "tip_pose"
        ]
    );
    // The text form lists the same functions.
    let table = stdout(&symdyn(&["gen", "scara", "--stats"]));
    for name in ["link_poses", "tip_pose", "tip_jacobian", "tip_jacobian_dot_qd"] {
        assert!(table.lines().any(|l| l.split_whitespace().next() == Some(name)), "{name} missing from\n{table}");
    }
    for (name, c) in v["functions"].as_object().unwrap() {
        let (add, mul, total) = (c["add"].as_u64().unwrap(), c["mul"].as_u64().unwrap(), c["total"].as_u64().unwrap());
        assert_eq!(add + mul, total, "{name}: {c}");
    }
}

/// A residue far below the chain's length scale is dropped from the code and reported, with its place.
#[test]
fn gen_stats_reports_the_largest_dropped_constant() {
    let dir = std::env::temp_dir().join(format!("symdyn-gen-dropped-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("residue.toml");
    let text = robots::get("puma560_3dof").expect("built-in").text.replacen("d = 0.0", "d = 4e-16", 1);
    std::fs::write(&file, text).unwrap();
    let path = file.to_str().unwrap();
    let out = symdyn(&["gen", path, "--stats", "--json"]);
    assert!(out.status.success(), "gen failed: {}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(stdout(&out).trim()).expect("one JSON object");
    let dropped = &v["largest_dropped"];
    let relative = dropped["relative"].as_f64().unwrap_or_else(|| panic!("no relative size: {v}"));
    assert!(relative > 0.0 && relative <= 1e-12, "{dropped}");
    assert!(dropped["place"].as_str().unwrap().contains("translation of joint"), "{dropped}");
    let text = stdout(&symdyn(&["gen", path, "--stats"]));
    assert!(text.contains("negligible constants dropped (below 1e-12 of their scale); the largest:"), "{text}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn gen_writes_a_file_with_the_header() {
    let dir = std::env::temp_dir().join(format!("symdyn-gen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scara.rs");
    let out = symdyn(&["gen", "scara", "-o", file.to_str().unwrap()]);
    assert!(out.status.success(), "gen failed: {}", stderr(&out));
    let code = std::fs::read_to_string(&file).unwrap();
    assert!(code.starts_with("//! Generated by `symdyn gen scara`, do not edit by hand.\n"), "{}", &code[..80]);
    assert!(
        code.contains("pub fn inverse_dynamics(") && code.contains("impl symdyn_model::RobotModel<4, 15> for Scara")
    );
    std::fs::remove_dir_all(&dir).ok();
}
