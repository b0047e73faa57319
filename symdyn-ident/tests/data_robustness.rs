//! Bad measured data named, never a panic: too few rows, separators, headers, magnitudes, extra joints, the same
//! column twice, overflowing continuous equivalents, and what the structure search refuses before it starts.

use generated::Emps;
use symdyn_ident::data::{DataError, Table, check_memory_against, estimate_shape};
use symdyn_ident::idim::{Columns, IdentifyOptions, IdimError, Record, identify};
use symdyn_ident::joint::arx::{ArxModel, IdentError, Series};
use symdyn_ident::joint::linear::{d2c, d2c_coefficients};

/// An EMPS run of `rows` samples in the default columns.
fn emps_csv(rows: usize) -> String {
    let mut text = String::from("t,q1,tau1\n");
    for k in 0..rows {
        let t = k as f64 * 1e-3;
        let w = 2.0 * std::f64::consts::PI;
        let (x, v, a) = (0.1 * (w * t).sin(), 0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
        text.push_str(&format!("{t},{x},{}\n", 5.0 * a + 200.0 * v + 20.0 * v.signum() - 3.0));
    }
    text
}

#[test]
fn a_single_row_is_named_not_a_panic() {
    for rows in [1, 2, 5] {
        let record = Record::parse_csv(&emps_csv(rows), "one.csv", &Columns::standard(1)).expect("rows are valid");
        let e = identify(&Emps, &record, None, &IdentifyOptions::default()).expect_err("too short").to_string();
        assert!(e.contains("one.csv") && e.contains(&format!("{rows} sample")) && e.contains("at least"), "{e}");
        let split = record.split(0.8).expect_err("too short to split").to_string();
        assert!(split.contains("held-out"), "{split}");
    }
    let one = Record::parse_csv(&emps_csv(1), "one.csv", &Columns::standard(1)).expect("valid");
    let e = one.uniform().expect_err("no grid").to_string();
    assert!(e.contains("1 sample (data row) is too few"), "{e}");
    let t = Table::parse("t,u\n0,1\n", "one.csv").expect("one row");
    let e = t.uniform_step("t").expect_err("no step").to_string();
    assert!(e.contains("1 data row (sample) is too few for a time step: at least 2"), "{e}");
    assert!(Table::parse("t,u\n", "h.csv").expect_err("header only").to_string().contains("no data rows"));
}

#[test]
fn separators_headers_and_line_ends() {
    let semicolons = Table::parse("t;u;y\n0;1;2\n1;3;4\n", "s.csv").expect("semicolons");
    assert_eq!(semicolons.column("y").expect("y"), &[2.0, 4.0]);
    let tabs = Table::parse("t\tu\ty\n0\t1\t2\n1\t3\t4\n", "s.tsv").expect("tabs");
    assert_eq!(tabs.column("u").expect("u"), &[1.0, 3.0]);
    let crlf = Table::parse("\u{feff}t,u\r\n0,1\r\n1,2\r\n\r\n", "c.csv").expect("BOM, CRLF, a blank last line");
    assert_eq!(crlf.column("t").expect("t without the BOM"), &[0.0, 1.0]);
    let e = Table::parse("t,u,u\n0,1,2\n", "d.csv").expect_err("duplicate");
    assert!(matches!(e, DataError::DuplicateColumn { first: 2, second: 3, .. }), "{e}");
    let e = Table::parse("t,,u\n0,1,2\n", "d.csv").expect_err("unnamed");
    assert!(e.to_string().contains("column 2 of the header has no name"), "{e}");
    let e = Table::parse("t,u\n0,1\n1,2,3\n", "r.csv").expect_err("ragged").to_string();
    assert!(e.contains("line 3") && e.contains("3 cells") && e.contains("2 columns"), "{e}");
    let e = Table::parse("t,u\n0,1\n2,1\n1,1\n", "t.csv").expect("parses").uniform_step("t").expect_err("back");
    assert!(e.to_string().contains("line 4") && e.to_string().contains("does not increase"), "{e}");
}

#[test]
fn magnitudes_extra_joints_and_the_same_column() {
    let big = emps_csv(100).replacen("\n0,0,", "\n0,1e301,", 1);
    let e = Record::parse_csv(&big, "b.csv", &Columns::standard(1)).expect_err("1e301").to_string();
    assert!(e.contains("row 1") && e.contains("`q1`") && e.contains("too large"), "{e}");
    let mut panda = String::from("t,q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,tau5,tau6,tau7\n");
    panda.push_str("0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n");
    let e = Record::parse_csv(&panda, "panda.csv", &Columns::standard(6)).expect_err("7 joints for 6");
    assert!(matches!(&e, IdimError::ExtraJoints { joints: 6, columns, .. } if columns == &["q7", "tau7"]), "{e}");
    let table = Table::parse("t,u,y\n0,1,2\n1,2,3\n", "s.csv").expect("valid");
    let e = Series::from_table(&table, "y", "y", None, 1e-3).expect_err("same column").to_string();
    assert!(e.contains("`y`") && e.contains("both the input and the output"), "{e}");
    let copy = Series { input: vec![1.0, 2.0, 3.0], output: vec![1.0, 2.0, 3.0], reference: None, ts: 1e-3 };
    assert!(matches!(copy.validate(), Err(IdentError::SameSignal { .. })));
    for value in [1e301, 1e-301] {
        let scaled =
            Series { input: vec![value, -value, value], output: vec![0.0, value, 0.0], reference: None, ts: 1.0 };
        let e = scaled.validate().expect_err("beyond the range");
        assert!(matches!(e, IdentError::Magnitude { signal: "input", row: 1, .. }), "{e}");
    }
}

#[test]
fn an_overflowing_continuous_equivalent_is_an_error() {
    let e = d2c_coefficients(&[0.0, 1.0, 0.5], &[1.0, -0.5, 0.1], 1e-300).expect_err("1/ts² overflows");
    assert!(matches!(e, IdentError::Overflow { .. }) && e.to_string().contains("ts = 1e-300"), "{e}");
    let model = ArxModel { a: vec![-1.2, 0.5], b: vec![0.1, 0.05], delay: 0, ts: 1e-200 };
    assert!(matches!(d2c(&model), Err(IdentError::Overflow { .. })));
    let first = d2c_coefficients(&[0.0, 1.0], &[1.0, -0.5], 1e-300).expect("1/ts still fits");
    assert!(first.poles().iter().all(|p| p.re.is_finite()));
}

#[test]
fn the_shape_of_a_file_is_estimated_before_it_is_read_and_too_much_memory_is_refused() {
    let dir = std::env::temp_dir().join(format!("symdyn-ident-shape-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("long.csv");
    let mut text = String::from("t,u,y\n");
    for k in 0..20000 {
        text.push_str(&format!("{:.4},{:.6},{:.6}\n", k as f64 * 1e-3, 0.5, 0.25));
    }
    std::fs::write(&path, &text).expect("write");
    let (rows, columns) = estimate_shape(&path).expect("estimated");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(columns, 3);
    assert!((19000..=21000).contains(&rows), "{rows} rows estimated for 20000");
    let e = check_memory_against("long.csv", "the search on 20000 rows", 6_000_000_000, Some(2_000_000_000))
        .expect_err("6 GB of 2")
        .to_string();
    assert!(e.contains("long.csv") && e.contains("6.0 GB") && e.contains("2.0 GB available"), "{e}");
    assert!(check_memory_against("long.csv", "the search", 6_000_000_000, None).is_ok());
}
