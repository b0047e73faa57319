//! Hostile inputs about measured data, over `ident`, `d2c` and `identify`, as a careless user gives them: too few
//! rows, bad cells, bad time stamps, files in other dialects (BOM, CRLF, semicolons, a blank last line, columns in
//! another order: these work), magnitudes beyond the floating-point range, the same column in two roles, data of
//! another robot, searches too large for the data, and bad option values. Every failure names the place.

mod hostile;
use hostile::{Case, run_all};

/// A deterministic noise sequence in [-0.5, 0.5).
fn noise(k: usize) -> f64 {
    let x = (k as u64).wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
}

/// A joint's record: a second-order plant driven by a square wave, with a little noise, `scale` times the values.
fn arx_rows(rows: usize, scale: f64) -> Vec<(f64, f64, f64)> {
    let (mut y1, mut y2, mut u1, mut u2) = (0.0, 0.0, 0.0, 0.0);
    (0..rows)
        .map(|k| {
            let u = if (k / 40) % 2 == 0 { 1.0 } else { -1.0 } + 0.2 * noise(k);
            let y = 1.5 * y1 - 0.6 * y2 + 0.1 * u1 + 0.05 * u2 + 0.002 * noise(k + 7919);
            (y2, y1, u2, u1) = (y1, y, u1, u);
            (k as f64 * 1e-3, u * scale, y * scale)
        })
        .collect()
}

/// The record as CSV text with the header `t,u,y`.
fn arx_csv(rows: usize) -> String {
    arx_scaled(rows, 1.0)
}

fn arx_scaled(rows: usize, scale: f64) -> String {
    let mut text = String::from("t,u,y\n");
    for (t, u, y) in arx_rows(rows, scale) {
        text.push_str(&format!("{t},{u:e},{y:e}\n"));
    }
    text
}

/// An EMPS run (time, position, force) of `rows` samples at 1 kHz, with the columns `header`.
fn emps_csv(rows: usize) -> String {
    let mut text = String::from("t,q1,tau1\n");
    for k in 0..rows {
        let t = k as f64 * 1e-3;
        let w = 2.0 * std::f64::consts::PI;
        let x = 0.1 * (w * t).sin() + 0.02 * (3.0 * w * t).cos();
        let v = 0.1 * w * (w * t).cos() - 0.06 * w * (3.0 * w * t).sin();
        let a = -0.1 * w * w * (w * t).sin() - 0.18 * w * w * (3.0 * w * t).cos();
        text.push_str(&format!("{t},{x},{}\n", 95.0 * a + 200.0 * v + 20.0 * v.signum() - 3.0));
    }
    text
}

/// Line `line` (1-based, the header is 1) of `text` with cell `column` (0-based) replaced by `cell`.
fn with_cell(text: &str, line: usize, column: usize, cell: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                let mut cells: Vec<&str> = l.split(',').collect();
                cells[column] = cell;
                cells.join(",")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// `symdyn ident {dir}/d.csv --input u --output y --ts 0.001 --orders 1..3 --delays 0..1`, each option replaced
/// where `extra` gives it (as `--opt value` or `--opt=value`), then the rest of `extra`.
fn ident<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let defaults = [("--input", "u"), ("--output", "y"), ("--ts", "0.001"), ("--orders", "1..3"), ("--delays", "0..1")];
    let given = |flag: &str| extra.iter().any(|a| *a == flag || a.starts_with(&format!("{flag}=")));
    let mut args = vec!["ident", "{dir}/d.csv"];
    for (flag, value) in defaults {
        if !given(flag) {
            args.extend([flag, value]);
        }
    }
    args.extend_from_slice(extra);
    args
}

fn ident_options() -> Vec<Case> {
    let d = arx_csv(600);
    vec![
        Case::new("ident: a reversed range of orders").file("d.csv", &d).args(&ident(&["--orders", "3..1"])).fails(&[
            "--orders 3..1",
            "empty",
            "1..3",
        ]),
        Case::new("ident: orders that are not numbers")
            .file("d.csv", &d)
            .args(&ident(&["--orders", "abc"]))
            .fails(&["--orders abc", "`abc` is not a whole number"]),
        Case::new("ident: order 0")
            .file("d.csv", &d)
            .args(&ident(&["--orders", "0..3"]))
            .fails(&["--orders", "order 0"]),
        Case::new("ident: a million candidates of orders")
            .file("d.csv", &d)
            .args(&ident(&["--orders", "1..100000"]))
            .fails(&["--orders 1..100000", "candidates", "1000 allowed"])
            .within(10),
        Case::new("ident: a million delays")
            .file("d.csv", &d)
            .args(&ident(&["--delays", "0..1000000"]))
            .fails(&["--delays 0..1000000", "candidates", "1000 allowed"])
            .within(10),
        Case::new("ident: an order beyond the search's limit")
            .file("d.csv", &d)
            .args(&ident(&["--orders", "1..300", "--delays", "0", "--method", "ls"]))
            .fails(&["--orders 1..300", "order 300", "(100)"])
            .within(10),
        Case::new("ident: orders the data cannot fit")
            .file("d.csv", arx_csv(50))
            .args(&ident(&["--orders", "1..40", "--delays", "0", "--method", "ls"]))
            .fails(&["--orders 1..40", "order 40", "50", "largest order they can fit is 16"]),
        Case::new("ident: delays the data cannot fit")
            .file("d.csv", arx_csv(50))
            .args(&ident(&["--orders", "1", "--delays", "0..60", "--method", "ls"]))
            .fails(&["--delays 0..60", "delay 60", "largest delay they can fit is 46"]),
        Case::new("ident: the default orders on ten rows")
            .file("d.csv", arx_csv(10))
            .args(&["ident", "{dir}/d.csv", "--input", "u", "--output", "y", "--ts", "0.001"])
            .fails(&["--orders 1..8", "largest order they can fit is 3"]),
        Case::new("ident: --ts 0").file("d.csv", &d).args(&ident(&["--ts", "0"])).usage(&["--ts", "positive"]),
        Case::new("ident: --ts -1").file("d.csv", &d).args(&ident(&["--ts=-1"])).usage(&["--ts", "positive"]),
        Case::new("ident: --ts nan").file("d.csv", &d).args(&ident(&["--ts", "nan"])).usage(&["--ts", "positive"]),
        Case::new("ident: --ts inf").file("d.csv", &d).args(&ident(&["--ts", "inf"])).usage(&["--ts", "positive"]),
        Case::new("ident: --ts is words")
            .file("d.csv", &d)
            .args(&ident(&["--ts", "fast"]))
            .usage(&["--ts", "`fast` is not a number of seconds"]),
        Case::new("ident: a tiny --ts: the model, and a warning that its continuous equivalent overflows")
            .file("d.csv", &d)
            .args(&["ident", "{dir}/d.csv", "--input", "u", "--output", "y", "--ts", "1e-300", "--orders", "2"])
            .warns(&["warning", "overflow", "ts = 1e-300"]),
        Case::new("ident: an unknown input column").file("d.csv", &d).args(&ident(&["--input", "volts"])).fails(&[
            "d.csv",
            "no column `volts`",
            "t, u, y",
        ]),
        Case::new("ident: an unknown reference column")
            .file("d.csv", &d)
            .args(&ident(&["--reference", "r"]))
            .fails(&["d.csv", "no column `r`"]),
        Case::new("ident: an unknown time column")
            .file("d.csv", &d)
            .args(&ident(&["--time", "time_s"]))
            .fails(&["d.csv", "no column `time_s`"]),
        Case::new("ident: the same column as input and output")
            .file("d.csv", &d)
            .args(&ident(&["--input", "y"]))
            .fails(&["d.csv", "`y`", "both the input and the output"]),
        Case::new("ident: the output as the reference").file("d.csv", &d).args(&ident(&["--reference", "y"])).fails(&[
            "d.csv",
            "`y`",
            "both the output and the reference",
        ]),
        Case::new("ident: --time that disagrees with --ts")
            .file("d.csv", &d)
            .args(&ident(&["--time", "t", "--ts", "0.002"]))
            .fails(&["d.csv", "`t`", "--ts", "differ"]),
        Case::new("ident: a validation file without the columns")
            .file("d.csv", &d)
            .file("other.csv", "t,a,b\n0,1,2\n1,2,3\n")
            .args(&ident(&["--validate", "{dir}/other.csv"]))
            .fails(&["other.csv", "no column `u`"]),
        Case::new("ident: a validation file with only a header")
            .file("d.csv", &d)
            .file("other.csv", "t,u,y\n")
            .args(&ident(&["--validate", "{dir}/other.csv"]))
            .fails(&["other.csv", "no data rows"]),
        Case::new("ident: --method that does not exist")
            .file("d.csv", &d)
            .args(&ident(&["--method", "magic"]))
            .usage(&["--method", "magic"]),
    ]
}

fn ident_files() -> Vec<Case> {
    let d = arx_csv(600);
    let copy_of_output: String = d
        .lines()
        .enumerate()
        .map(
            |(i, l)| {
                if i == 0 { "t,u,y,y2".to_string() } else { format!("{l},{}", l.rsplit(',').next().unwrap_or("0")) }
            },
        )
        .collect::<Vec<_>>()
        .join("\n");
    let constant_input: String = d
        .lines()
        .enumerate()
        .map(|(i, l)| if i == 0 { l.to_string() } else { with_cell(l, 1, 1, "1").trim_end().to_string() })
        .collect::<Vec<_>>()
        .join("\n");
    let constant_output: String = d
        .lines()
        .enumerate()
        .map(|(i, l)| if i == 0 { l.to_string() } else { with_cell(l, 1, 2, "0.5").trim_end().to_string() })
        .collect::<Vec<_>>()
        .join("\n");
    let reordered: String = d
        .lines()
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            format!("{},{},{}", c[2], c[0], c[1])
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut duplicate_time = d.clone();
    duplicate_time = with_cell(&duplicate_time, 11, 0, "0.008");
    vec![
        Case::new("ident: a single data row").file("d.csv", "t,u,y\n0,1,2\n").args(&ident(&[])).fails(&[
            "d.csv",
            "1 data row (sample) is too few",
            "order 1",
            "at least 4",
        ]),
        Case::new("ident: only a header").file("d.csv", "t,u,y\n").args(&ident(&[])).fails(&["d.csv", "no data rows"]),
        Case::new("ident: an empty file").file("d.csv", "").args(&ident(&[])).fails(&["d.csv", "header is empty"]),
        Case::new("ident: a NaN cell").file("d.csv", with_cell(&d, 5, 2, "NaN")).args(&ident(&[])).fails(&[
            "d.csv",
            "line 5",
            "`y`",
            "`NaN` is not a finite number",
        ]),
        Case::new("ident: an infinite cell")
            .file("d.csv", with_cell(&d, 9, 1, "inf"))
            .args(&ident(&[]))
            .fails(&["d.csv", "line 9", "`u`", "`inf`"]),
        Case::new("ident: an empty cell").file("d.csv", with_cell(&d, 7, 1, "")).args(&ident(&[])).fails(&[
            "d.csv",
            "line 7",
            "`u`",
            "is not a finite number",
        ]),
        Case::new("ident: a word in a cell")
            .file("d.csv", with_cell(&d, 20, 2, "n/a"))
            .args(&ident(&[]))
            .fails(&["d.csv", "line 20", "`y`", "`n/a`"]),
        Case::new("ident: a cell near the largest float")
            .file("d.csv", with_cell(&d, 3, 2, "1e308"))
            .args(&ident(&[]))
            .fails(&["d.csv", "output `y`", "row 2", "rescale"]),
        Case::new("ident: data scaled near 1e301").file("d.csv", arx_scaled(600, 1e301)).args(&ident(&[])).fails(&[
            "d.csv",
            "input `u`",
            "overflow",
            "rescale",
        ]),
        Case::new("ident: data scaled near 1e-301").file("d.csv", arx_scaled(600, 1e-301)).args(&ident(&[])).fails(&[
            "d.csv",
            "underflow",
            "rescale",
        ]),
        Case::new("ident: the input is a copy of the output")
            .file("d.csv", copy_of_output)
            .args(&ident(&["--input", "y2"]))
            .fails(&["d.csv", "input `y2`", "same signal"]),
        Case::new("ident: a constant input")
            .file("d.csv", constant_input)
            .args(&ident(&[]))
            .fails(&["d.csv", "the input is constant (column `u`)"]),
        Case::new("ident: a constant output")
            .file("d.csv", constant_output)
            .args(&ident(&[]))
            .fails(&["d.csv", "output column `y` is constant"]),
        Case::new("ident: a row with a cell too many")
            .file("d.csv", with_cell(&d, 4, 2, "1,2"))
            .args(&ident(&[]))
            .fails(&["d.csv", "line 4", "4 cells", "3 columns"]),
        Case::new("ident: a column name twice")
            .file("d.csv", d.replacen("t,u,y", "t,u,u", 1))
            .args(&ident(&[]))
            .fails(&["d.csv", "`u` appears twice", "columns 2 and 3"]),
        Case::new("ident: a repeated time stamp")
            .file("d.csv", duplicate_time)
            .args(&ident(&["--time", "t"]))
            .fails(&["d.csv", "line 11", "`t`", "does not increase"]),
        Case::new("ident: bytes that are not text")
            .file("d.csv", [b"t,u,y\n0,1,2\n".as_slice(), &[0xff, 0xfe, b',', b'1', b',', b'2', b'\n']].concat())
            .args(&ident(&[]))
            .fails(&["d.csv", "line 3", "not UTF-8"]),
        Case::new("ident: a byte-order mark and CRLF line ends work")
            .file("d.csv", format!("\u{feff}{}", d.replace('\n', "\r\n")))
            .args(&ident(&["--time", "t"]))
            .succeeds(&["chosen model", "600 samples"]),
        Case::new("ident: semicolons as separators work")
            .file("d.csv", d.replace(',', ";"))
            .args(&ident(&[]))
            .succeeds(&["chosen model", "600 samples"]),
        Case::new("ident: a trailing empty line works")
            .file("d.csv", format!("{d}\n\n"))
            .args(&ident(&[]))
            .succeeds(&["chosen model", "600 samples"]),
        Case::new("ident: columns in another order work")
            .file("d.csv", reordered)
            .args(&ident(&["--time", "t"]))
            .succeeds(&["chosen model", "input `u`, output `y`"]),
    ]
}

fn d2c_cases() -> Vec<Case> {
    let d2c = |num: &str, den: &str, ts: &str| -> Vec<String> {
        ["d2c", "--num", num, "--den", den, "--ts", ts].iter().map(|s| s.to_string()).collect()
    };
    let case = |name: &str, args: Vec<String>| {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        Case::new(name).args(&refs)
    };
    vec![
        case("d2c: a numerator coefficient that is a word", d2c("0,one", "1,-0.5", "0.001")).fails(&[
            "--num",
            "`one` is not a number",
            "entry 2",
        ]),
        case("d2c: a denominator coefficient that is a word", d2c("0,1", "1,x", "0.001"))
            .fails(&["--den", "`x`", "entry 2"]),
        case("d2c: a NaN coefficient", d2c("0,nan", "1,-0.5", "0.001")).fails(&["--num", "`nan`", "entry 2"]),
        case("d2c: a denominator starting with 0", d2c("0,1", "0,1", "0.001")).fails(&["--den 0,1", "cannot be 0"]),
        case("d2c: a tiny period overflows the coefficients", d2c("0,1,0.5", "1,-0.5,0.1", "1e-300")).fails(&[
            "--num 0,1,0.5 --den 1,-0.5,0.1",
            "overflow",
            "ts = 1e-300",
        ]),
        case("d2c: a coefficient near the largest float", d2c("0,1e308", "1,-0.5", "0.001")).fails(&[
            "--num 0,1e308",
            "overflow",
            "1e308",
        ]),
        case("d2c: --ts 0", d2c("0,1", "1,-0.5", "0")).usage(&["--ts", "positive"]),
        case("d2c: --ts nan", d2c("0,1", "1,-0.5", "nan")).usage(&["--ts", "positive"]),
        case("d2c: a negative real pole has no equivalent", d2c("0,1", "1,1.5", "0.001"))
            .fails(&["--den 1,1.5", "negative real pole"]),
        case("d2c: a pole at z = 0 has no equivalent", d2c("0,1,1", "1,-0.5,0", "0.001")).fails(&["--den", "z = 0"]),
        case("d2c: a zero numerator", d2c("0,0", "1,-0.5", "0.001")).fails(&["--num 0,0", "all zeros"]),
        case("d2c: an unstable model converts, its pole in the right half-plane", d2c("0,1", "1,-1.5", "0.001"))
            .succeeds(&["405.47"]),
    ]
}

/// `symdyn identify emps --data {dir}/d.csv`, then `extra`.
fn identify<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["identify", "emps", "--data", "{dir}/d.csv"];
    args.extend_from_slice(extra);
    args
}

/// The columns `t,q1,tau1` of `text` as `tau1,t,q1`.
fn reorder(text: &str) -> String {
    text.lines()
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            format!("{},{},{}\n", c[2], c[0], c[1])
        })
        .collect()
}

fn identify_cases() -> Vec<Case> {
    let d = emps_csv(2000);
    let mut panda = String::from("t,q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,tau5,tau6,tau7\n");
    for k in 0..50 {
        let t = k as f64 * 1e-3;
        panda.push_str(&format!("{t},{}\n", vec![format!("{}", (t * 3.0).sin()); 14].join(",")));
    }
    let mut decreasing = d.clone();
    decreasing = with_cell(&decreasing, 30, 0, "0.01");
    vec![
        Case::new("identify: a single data row").file("d.csv", "t,q1,tau1\n0,0.1,2\n").args(&identify(&[])).fails(&[
            "d.csv",
            "1 sample (data row) is too few",
            "at least",
        ]),
        Case::new("identify: a single data row without hold-out")
            .file("d.csv", "t,q1,tau1\n0,0.1,2\n")
            .args(&identify(&["--holdout", "0"]))
            .fails(&["d.csv", "1 sample (data row) is too few", "at least 3"]),
        Case::new("identify: five rows").file("d.csv", emps_csv(5)).args(&identify(&[])).fails(&[
            "d.csv",
            "5 samples (data rows) are too few",
            "at least 6",
        ]),
        Case::new("identify: thirty rows").file("d.csv", emps_csv(30)).args(&identify(&[])).fails(&[
            "d.csv",
            "samples (data rows) are too few",
            "filter",
        ]),
        Case::new("identify: only a header")
            .file("d.csv", "t,q1,tau1\n")
            .args(&identify(&[]))
            .fails(&["d.csv", "no data rows"]),
        Case::new("identify: the 7-joint Panda's data given to the 6-joint PUMA")
            .file("d.csv", panda)
            .args(&["identify", "puma560", "--data", "{dir}/d.csv"])
            .fails(&["d.csv", "q7, tau7", "6 joints"]),
        Case::new("identify: a missing torque column")
            .file("d.csv", d.replace("tau1", "force"))
            .args(&identify(&[]))
            .fails(&["d.csv", "no column `tau1`", "t, q1, force"]),
        Case::new("identify: a NaN position")
            .file("d.csv", with_cell(&d, 12, 1, "nan"))
            .args(&identify(&[]))
            .fails(&["d.csv", "line 12", "`q1`"]),
        Case::new("identify: a torque near 1e301")
            .file("d.csv", with_cell(&d, 40, 2, "3e301"))
            .args(&identify(&[]))
            .fails(&["d.csv", "row 39", "`tau1`", "too large"]),
        Case::new("identify: a time that goes back").file("d.csv", decreasing).args(&identify(&[])).fails(&[
            "d.csv",
            "row 29",
            "does not increase",
        ]),
        Case::new("identify: --holdout 1.5")
            .file("d.csv", &d)
            .args(&identify(&["--holdout", "1.5"]))
            .fails(&["--holdout 1.5"]),
        Case::new("identify: --holdout -0.1")
            .file("d.csv", &d)
            .args(&identify(&["--holdout=-0.1"]))
            .fails(&["--holdout -0.1", "at least 0"]),
        Case::new("identify: --holdout nan")
            .file("d.csv", &d)
            .args(&identify(&["--holdout", "nan"]))
            .fails(&["--holdout NaN"]),
        Case::new("identify: a gain that is a word")
            .file("d.csv", &d)
            .args(&identify(&["--gain", "1=abc"]))
            .fails(&["--gain 1=abc", "`abc` is not a number"]),
        Case::new("identify: a gain for a joint the robot does not have")
            .file("d.csv", &d)
            .args(&identify(&["--gain", "2=3"]))
            .fails(&["--gain 2=3", "joint 2 does not exist", "1 joints"]),
        Case::new("identify: --cutoff 0")
            .file("d.csv", &d)
            .args(&identify(&["--cutoff", "0"]))
            .fails(&["--cutoff 0", "positive"]),
        Case::new("identify: --friction that does not exist")
            .file("d.csv", &d)
            .args(&identify(&["--friction", "sticky"]))
            .fails(&["--friction sticky", "`sticky`"]),
        Case::new("identify: semicolons and CRLF work")
            .file("d.csv", d.replace(',', ";").replace('\n', "\r\n"))
            .args(&identify(&[]))
            .succeeds(&["2000 samples", "M1"]),
        Case::new("identify: columns in another order and a blank last line work")
            .file("d.csv", reorder(&d) + "\n")
            .args(&identify(&[]))
            .succeeds(&["2000 samples"]),
    ]
}

#[test]
fn hostile_data() {
    let mut cases = ident_options();
    cases.extend(ident_files());
    cases.extend(d2c_cases());
    cases.extend(identify_cases());
    assert!(cases.len() >= 50, "{} cases", cases.len());
    run_all(cases);
}
