//! `symdyn ident` and `symdyn d2c` end to end: the built binary on CSV files written from a simulated ARX system of
//! known truth, the paper's eq. 9 through `d2c`, and bad data that must fail with exit code 1 and a clear message.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The true system: `y(t) = 1.5 y(t−1) − 0.7 y(t−2) + 1.0 x(t−1) + 0.5 x(t−2) + e(t)`, i.e. `a = (−1.5, 0.7)`,
/// `b = (1.0, 0.5)`, delay 0.
const TRUE_A: [f64; 2] = [-1.5, 0.7];
/// See [`TRUE_A`].
const TRUE_B: [f64; 2] = [1.0, 0.5];
/// Sampling period of the simulated data (s).
const TS: f64 = 0.01;

/// A scratch directory unique to this process and test, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("symdyn-cli-ident-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create the scratch directory");
        Scratch(dir)
    }

    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }

    /// Writes `text` to `file` in the directory and returns its path.
    fn write(&self, file: &str, text: &str) -> PathBuf {
        let path = self.path(file);
        std::fs::write(&path, text).expect("write a scratch file");
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A small deterministic generator (SplitMix64), so the data do not depend on any library under test.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `(0, 1]`.
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// `n` samples of the true system driven by a random binary input held for 3 samples, with white equation noise of
/// standard deviation `noise`; columns `t,u,y`.
fn simulated_csv(n: usize, noise: f64, seed: u64) -> String {
    let mut rng = Rng(seed);
    let mut x = vec![0.0; n];
    let mut level = 1.0;
    for (k, v) in x.iter_mut().enumerate() {
        if k % 3 == 0 {
            level = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        }
        *v = level;
    }
    let mut y = vec![0.0; n];
    for t in 0..n {
        let mut v = noise * rng.normal();
        for i in 0..2 {
            if t > i {
                v += -TRUE_A[i] * y[t - i - 1] + TRUE_B[i] * x[t - i - 1];
            }
        }
        y[t] = v;
    }
    let mut csv = String::from("t,u,y\n");
    for k in 0..n {
        csv.push_str(&format!("{},{},{}\n", k as f64 * TS, x[k], y[k]));
    }
    csv
}

/// Runs the binary with `args`.
fn symdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn")).args(args).output().expect("run the symdyn binary")
}

fn text(path: &Path) -> &str {
    path.to_str().expect("UTF-8 temp path")
}

/// Runs a command that must fail with exit code 1; returns its stderr.
fn failure(args: &[&str]) -> String {
    let out = symdyn(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "`symdyn {}` should exit 1; stderr:\n{stderr}", args.join(" "));
    assert!(out.stdout.is_empty(), "nothing on stdout on failure");
    assert!(!stderr.contains("panicked"), "no panic: {stderr}");
    stderr
}

/// Runs a command that must succeed; returns its stdout.
fn success(args: &[&str]) -> String {
    let out = symdyn(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "`symdyn {}` failed:\n{stderr}", args.join(" "));
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// The keys of a JSON object, sorted.
fn keys(v: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("a JSON object").keys().cloned().collect();
    k.sort();
    k
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(|x| x.as_f64().expect("a number")).collect()
}

#[test]
fn ident_json_finds_the_true_second_order_model() {
    let dir = Scratch::new("json");
    let data = dir.write("data.csv", &simulated_csv(2000, 0.05, 7));
    let check = dir.write("check.csv", &simulated_csv(1000, 0.05, 8));
    let stdout = success(&[
        "ident",
        text(&data),
        "--input",
        "u",
        "--output",
        "y",
        "--ts",
        "0.01",
        "--time",
        "t",
        "--orders",
        "1..4",
        "--delays",
        "0..1",
        "--validate",
        text(&check),
        "--json",
    ]);
    assert_eq!(stdout.lines().count(), 1, "exactly one line of JSON: {stdout}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    assert_eq!(
        keys(&v),
        ["a", "b", "continuous", "delay", "fit_percent", "method", "order", "validation_fit_percent"],
        "{stdout}"
    );
    assert_eq!(keys(&v["continuous"]), ["gain", "poles", "zeros"], "{stdout}");
    assert!(["ls", "iv", "gls"].contains(&v["method"].as_str().expect("method is a string")), "{stdout}");
    assert_eq!(v["order"].as_u64(), Some(2), "the true order: {stdout}");
    assert_eq!(v["delay"].as_u64(), Some(0), "the true delay: {stdout}");
    let (a, b) = (numbers(&v["a"]), numbers(&v["b"]));
    for (got, want) in a.iter().zip(TRUE_A).chain(b.iter().zip(TRUE_B)) {
        assert!((got - want).abs() < 0.03, "a = {a:?}, b = {b:?}; want {TRUE_A:?}, {TRUE_B:?}");
    }
    let fit = v["fit_percent"].as_f64().expect("fit is a number");
    assert!(fit > 90.0, "fit {fit} %");
    let validation = v["validation_fit_percent"].as_f64().expect("validation fit is a number");
    assert!(validation > 90.0, "validation fit {validation} %");
    // The continuous equivalent: the poles of ln(z)/ts for the true poles 0.75 ± 0.37j, |z| = 0.837.
    let poles = v["continuous"]["poles"].as_array().expect("poles");
    assert_eq!(poles.len(), 2, "{stdout}");
    for p in poles {
        let p = numbers(p);
        assert!((p[0] - 0.7f64.ln() / 2.0 / TS).abs() < 2.0, "pole {p:?}");
    }
    let gain = v["continuous"]["gain"].as_f64().expect("gain");
    let true_gain = (TRUE_B[0] + TRUE_B[1]) / (1.0 + TRUE_A[0] + TRUE_A[1]);
    assert!((gain - true_gain).abs() < 0.05 * true_gain, "gain {gain}, want {true_gain}");
}

#[test]
fn ident_without_json_prints_the_table_and_the_model() {
    let dir = Scratch::new("text");
    let data = dir.write("data.csv", &simulated_csv(1000, 0.05, 11));
    let stdout = success(&[
        "ident",
        text(&data),
        "--input",
        "u",
        "--output",
        "y",
        "--ts",
        "0.01",
        "--orders",
        "1..3",
        "--delays",
        "0",
        "--method",
        "ls",
    ]);
    for needle in ["structure selection", "recommended:", "chosen model: LS, order m = 2", "poles (z)", "K = "] {
        assert!(stdout.contains(needle), "missing `{needle}` in:\n{stdout}");
    }
}

#[test]
fn ident_plots_png_and_svg() {
    let dir = Scratch::new("plot");
    let data = dir.write("data.csv", &simulated_csv(600, 0.05, 3));
    let check = dir.write("check.csv", &simulated_csv(400, 0.05, 4));
    for (file, validate) in [("out.png", false), ("out.svg", true)] {
        let plot = dir.path(file);
        let mut args = vec![
            "ident",
            text(&data),
            "--input",
            "u",
            "--output",
            "y",
            "--ts",
            "0.01",
            "--time",
            "t",
            "--orders",
            "2",
            "--delays",
            "0",
            "--json",
            "--plot",
            text(&plot),
        ];
        if validate {
            args.extend(["--validate", text(&check)]);
        }
        success(&args);
        let bytes = std::fs::read(&plot).expect("the plot file exists");
        assert!(bytes.len() > 1000, "{file} has {} bytes", bytes.len());
        if file.ends_with(".png") {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG magic bytes");
        } else {
            let start = String::from_utf8_lossy(&bytes[..bytes.len().min(200)]).trim_start().to_string();
            assert!(start.starts_with("<svg") || start.starts_with("<?xml"), "SVG start: {start}");
            let svg = String::from_utf8_lossy(&bytes);
            assert!(svg.contains("measured") && svg.contains("validation"), "legend and panel titles in the SVG");
        }
    }
    let bad = failure(&[
        "ident",
        text(&data),
        "--input",
        "u",
        "--output",
        "y",
        "--ts",
        "0.01",
        "--plot",
        text(&dir.path("out.jpg")),
    ]);
    assert!(bad.contains(".png or .svg"), "{bad}");
}

#[test]
fn d2c_reproduces_the_papers_eq_10_from_eq_9() {
    let stdout = success(&[
        "d2c",
        "--num",
        "0,-0.007195,0.005618,0.004719,0.008259",
        "--den",
        "1,-0.828761,-0.281923,-0.481865,0.592652",
        "--ts",
        "0.001",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    assert_eq!(keys(&v), ["gain", "poles", "zeros"], "{stdout}");
    let gain = v["gain"].as_f64().expect("gain");
    assert!((gain - 24.37).abs() <= 0.005 * 24.37, "K = {gain}, the paper's eq. 10 has 24.37");
    let poles: Vec<Vec<f64>> = v["poles"].as_array().expect("poles").iter().map(numbers).collect();
    for im in [2202.0, -2202.0] {
        assert!(
            poles.iter().any(|p| (p[0] + 167.0).abs() < 2.0 && (p[1] - im).abs() < 5.0),
            "no pole near -167 {im:+}j in {poles:?}"
        );
    }
    let zeros: Vec<Vec<f64>> = v["zeros"].as_array().expect("zeros").iter().map(numbers).collect();
    assert!(zeros.iter().any(|z| (z[0] - 469.0).abs() < 5.0 && z[1] == 0.0), "zero near +469 in {zeros:?}");
    let text = success(&[
        "d2c",
        "--num",
        "0,-0.007195,0.005618,0.004719,0.008259",
        "--den",
        "1,-0.828761,-0.281923,-0.481865,0.592652",
        "--ts",
        "0.001",
    ]);
    assert!(text.contains("factorized: G(s) = 24.4") && text.contains("non-minimum phase"), "{text}");
}

#[test]
fn d2c_maps_a_direct_feedthrough_and_rejects_what_has_no_equivalent() {
    // (0.5 + 0.2 z⁻¹)/(2 − z⁻¹) = (0.25 + 0.1 z⁻¹)/(1 − 0.5 z⁻¹) = 0.25 + 0.225 z⁻¹/(1 − 0.5 z⁻¹): with
    // w = −ln(0.5)/ts the continuous model is 0.25 + 0.45 w/(s + w) — DC gain 0.7, pole −w, zero −0.7 w/0.25.
    let ts = 0.01;
    let stdout = success(&["d2c", "--num", "0.5,0.2", "--den", "2,-1", "--ts", "0.01", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    let gain = v["gain"].as_f64().expect("gain");
    assert!((gain - 0.7).abs() < 1e-9, "DC gain {gain}: the den 2,-1 is normalized to 1,-0.5 and num with it");
    let pole = -(0.5f64.ln()).abs() / ts;
    let p = numbers(&v["poles"][0]);
    assert!((p[0] - pole).abs() < 1e-6 && p[1] == 0.0, "pole {p:?}, want {pole}");
    let zero = 0.7 * pole / 0.25;
    let z = numbers(&v["zeros"][0]);
    assert!((z[0] - zero).abs() < 1e-6, "zero {z:?}, want {zero}");

    let e = failure(&["d2c", "--num", "0,1", "--den", "1,0.5", "--ts", "0.01"]);
    assert!(e.contains("negative real pole"), "{e}");
    let e = failure(&["d2c", "--num", "0,1", "--den", "0,1", "--ts", "0.01"]);
    assert!(e.contains("--den") && e.contains("cannot be 0"), "{e}");
    let e = failure(&["d2c", "--num", "0,x", "--den", "1,-0.5", "--ts", "0.01"]);
    assert!(e.contains("--num: `x` is not a number (entry 2)"), "{e}");
}

#[test]
fn bad_data_fails_with_a_clear_message() {
    let dir = Scratch::new("bad");
    let good = simulated_csv(300, 0.05, 5);
    let data = dir.write("data.csv", &good);
    let ident = |file: &Path, extra: &[&str]| -> String {
        let mut args = vec!["ident", text(file), "--input", "u", "--output", "y", "--ts", "0.01", "--orders", "1..2"];
        args.extend(extra);
        failure(&args)
    };

    // A missing column: named, and the columns listed.
    let e = failure(&["ident", text(&data), "--input", "volts", "--output", "y", "--ts", "0.01"]);
    assert!(e.contains("no column `volts`") && e.contains("t, u, y") && e.contains("data.csv"), "{e}");

    // A NaN cell: the line and the column.
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    lines[10] = "0.09,NaN,0.5".into();
    let nan = dir.write("nan.csv", &(lines.join("\n") + "\n"));
    let e = ident(&nan, &[]);
    assert!(e.contains("nan.csv") && e.contains("line 11") && e.contains("column `u`") && e.contains("NaN"), "{e}");

    // Non-uniform time stamps.
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    let cells: Vec<String> = lines[20].split(',').map(str::to_string).collect();
    lines[20] = format!("{},{},{}", 0.1945, cells[1], cells[2]);
    let uneven = dir.write("uneven.csv", &(lines.join("\n") + "\n"));
    let e = ident(&uneven, &["--time", "t"]);
    assert!(e.contains("not uniform") && e.contains("uneven.csv"), "{e}");

    // A time column that disagrees with --ts.
    let e = failure(&["ident", text(&data), "--input", "u", "--output", "y", "--ts", "0.001", "--time", "t"]);
    assert!(e.contains("--ts") && e.contains("differ"), "{e}");

    // Too few samples.
    let short = dir.write("short.csv", "t,u,y\n0,1,0\n0.01,-1,1\n0.02,1,0.5\n");
    let e = ident(&short, &[]);
    assert!(e.contains("too few") && e.contains("samples"), "{e}");

    // A constant input.
    let constant: String = good
        .lines()
        .enumerate()
        .map(|(k, line)| {
            if k == 0 {
                return format!("{line}\n");
            }
            let c: Vec<&str> = line.split(',').collect();
            format!("{},2.5,{}\n", c[0], c[2])
        })
        .collect();
    let constant = dir.write("constant.csv", &constant);
    let e = ident(&constant, &[]);
    assert!(e.contains("input is constant"), "{e}");

    // A missing file and a bad range.
    let e = ident(&dir.path("absent.csv"), &[]);
    assert!(e.contains("absent.csv") && e.contains("cannot read"), "{e}");
    let e = failure(&["ident", text(&data), "--input", "u", "--output", "y", "--ts", "0.01", "--orders", "4..2"]);
    assert!(e.contains("--orders") && e.contains("empty"), "{e}");
}
