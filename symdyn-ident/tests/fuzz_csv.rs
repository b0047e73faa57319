//! Property-based fuzzing of the CSV readers: random mutations of valid files (a row deleted or duplicated, a
//! cell replaced by NaN, inf, 1e308, an empty cell or text, a column dropped, the file truncated, a byte-order
//! mark, CRLF line ends, semicolons) never panic, and every file that is accepted gives finite results of the fit:
//! the ARX structure search on a joint's record (`data` and `joint`) and the IDIM on a robot's (`idim`).
//!
//! The debug run tries a few hundred cases per reader; the release run (`cargo test --release`) many more.

use generated::Emps;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use symdyn_ident::data::Table;
use symdyn_ident::idim::{Columns, IdentifyOptions, Record, identify};
use symdyn_ident::joint::arx::Series;
use symdyn_ident::joint::structure::{Method, SelectOptions, select};

/// Cases per property: small in a debug build, many in a release build.
const CASES: u32 = if cfg!(debug_assertions) { 2500 } else { 50000 };

/// A joint's record `t,u,y` of a second-order plant with a little noise.
fn arx_csv(rows: usize) -> String {
    let (mut y1, mut y2, mut u1) = (0.0, 0.0, 0.0);
    let mut text = String::from("t,u,y\n");
    for k in 0..rows {
        let u = if (k / 15) % 2 == 0 { 1.0 } else { -1.0 } + 0.1 * ((k * 7919 % 101) as f64 / 101.0 - 0.5);
        let y = 1.5 * y1 - 0.6 * y2 + 0.1 * u1 + 0.001 * ((k * 104729 % 97) as f64 / 97.0 - 0.5);
        (y2, y1, u1) = (y1, y, u);
        text.push_str(&format!("{},{u},{y}\n", k as f64 * 1e-3));
    }
    text
}

/// An EMPS run `t,q1,tau1`.
fn emps_csv(rows: usize) -> String {
    let mut text = String::from("t,q1,tau1\n");
    for k in 0..rows {
        let t = k as f64 * 1e-3;
        let w = 2.0 * std::f64::consts::PI * 4.0;
        let (x, v, a) = (0.1 * (w * t).sin(), 0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
        text.push_str(&format!("{t},{x},{}\n", 5.0 * a + 200.0 * v + 20.0 * v.signum() - 3.0));
    }
    text
}

/// One mutation of a CSV text.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteRow(usize),
    DuplicateRow(usize),
    Cell(usize, usize, &'static str),
    DropColumn(usize),
    Truncate(usize),
    Bom,
    Crlf,
    Semicolons,
    SwapRows(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let cells = prop::sample::select(vec![
        "NaN", "inf", "-inf", "1e308", "-1e308", "", "abc", "1e-310", "0", "1,2", "\"", " 1 ",
    ]);
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteRow),
        any::<usize>().prop_map(Mutation::DuplicateRow),
        (any::<usize>(), any::<usize>(), cells).prop_map(|(r, c, v)| Mutation::Cell(r, c, v)),
        any::<usize>().prop_map(Mutation::DropColumn),
        any::<usize>().prop_map(Mutation::Truncate),
        Just(Mutation::Bom),
        Just(Mutation::Crlf),
        Just(Mutation::Semicolons),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapRows(a, b)),
    ]
}

/// `text` with `m` applied.
fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        // An earlier mutation cut the file to nothing: one empty line to mutate.
        lines.push(String::new());
    }
    let n = lines.len();
    match m {
        Mutation::DeleteRow(r) => {
            lines.remove(r % n);
        }
        Mutation::DuplicateRow(r) => {
            let l = lines[r % n].clone();
            lines.insert(r % n, l);
        }
        Mutation::Cell(r, c, v) => {
            let line = &mut lines[r % n];
            let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
            let k = c % cells.len();
            cells[k] = v.to_string();
            *line = cells.join(",");
        }
        Mutation::DropColumn(c) => {
            for line in &mut lines {
                let mut cells: Vec<&str> = line.split(',').collect();
                let k = c % cells.len().max(1);
                if k < cells.len() {
                    cells.remove(k);
                }
                *line = cells.join(",");
            }
        }
        Mutation::Truncate(at) => {
            let joined = lines.join("\n");
            let mut cut = at % (joined.len() + 1);
            while !joined.is_char_boundary(cut) {
                cut -= 1;
            }
            return joined[..cut].to_string();
        }
        Mutation::Bom => return format!("\u{feff}{}", lines.join("\n")),
        Mutation::Crlf => return lines.join("\r\n") + "\r\n",
        Mutation::Semicolons => return lines.join("\n").replace(',', ";") + "\n",
        Mutation::SwapRows(a, b) => lines.swap(a % n, b % n),
    }
    lines.join("\n") + "\n"
}

/// The debug run tries the same cases every time (a failure there is reproducible); the release run a new random
/// set each time, so that each run explores cases no earlier run tried.
fn config() -> ProptestConfig {
    let rng_seed = if cfg!(debug_assertions) { RngSeed::Fixed(0x5eed_0c5f) } else { RngSeed::Random };
    ProptestConfig { cases: CASES, failure_persistence: None, rng_seed, ..ProptestConfig::default() }
}

/// The text of a file after up to three mutations.
fn mutated(base: String) -> impl Strategy<Value = String> {
    prop::collection::vec(mutation(), 1..=3).prop_map(move |ms| ms.iter().fold(base.clone(), |t, m| apply(&t, m)))
}

proptest! {
    #![proptest_config(config())]

    /// Every accepted joint record gives a finite structure search; every refused one an error naming the file.
    #[test]
    fn joint_records_never_panic_and_accepted_ones_fit_finitely(text in mutated(arx_csv(60))) {
        match Table::parse(&text, "fuzz.csv") {
            Err(e) => prop_assert!(e.to_string().contains("fuzz.csv"), "{e}"),
            Ok(table) => {
                let Ok(series) = Series::from_table(&table, "u", "y", None, 1e-3) else { return Ok(()) };
                if let Ok(t) = select(&series, &[Method::Ls], 1..=2, 0..=1, &SelectOptions::default())
                    && let Some(model) = t.recommended_model()
                {
                    prop_assert!(model.parameters().iter().all(|p| p.is_finite()), "{model:?}");
                    let row = t.recommended_row().expect("a row");
                    let m = row.metrics.as_ref().expect("metrics");
                    prop_assert!(m.loss.is_finite() && m.fpe.is_finite(), "{m:?}");
                }
            }
        }
    }

    /// Every accepted robot record gives finite parameters, deviations and errors, or a named error.
    #[test]
    fn robot_records_never_panic_and_accepted_ones_fit_finitely(text in mutated(emps_csv(400))) {
        match Record::parse_csv(&text, "fuzz.csv", &Columns::standard(1)) {
            Err(e) => prop_assert!(e.to_string().contains("fuzz.csv"), "{e}"),
            Ok(record) => {
                let options = IdentifyOptions { consistency: None, ..IdentifyOptions::default() };
                if let Ok(id) = identify(&Emps, &record, None, &options) {
                    let e = &id.estimate;
                    prop_assert!(e.values.iter().chain(&e.std).all(|v| v.is_finite()), "{e:?}");
                    prop_assert!(id.fit.relative_error_percent.is_finite());
                    prop_assert!(e.condition_number.is_finite());
                }
            }
        }
    }
}

#[test]
fn mutations_of_an_empty_file_do_not_panic() {
    for m in [Mutation::DeleteRow(3), Mutation::DuplicateRow(1), Mutation::Cell(2, 5, "x"), Mutation::SwapRows(1, 2)] {
        apply("", &m);
    }
}
