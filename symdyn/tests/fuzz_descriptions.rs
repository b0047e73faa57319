//! Property-based fuzzing of the description readers: random mutations of the built-in descriptions (`robots::ALL`)
//! — a line deleted, duplicated or swapped with the next, a number replaced with NaN, infinity, 1e308, -0, a huge or
//! an empty value, characters flipped, deleted or inserted, a closing tag dropped, two attributes swapped, the text
//! cut short — given to the TOML and URDF readers. Whatever the mutation: no panic, and every description that is
//! accepted gives a finite inverse-dynamics torque τ and mass matrix H at a few states within its limits.
//!
//! A few thousand cases on a fixed seed run in the normal test run; `many_mutations_release` runs many more, from a
//! random seed, in a release build.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use symdyn::dynamics::NumericModel;
use symdyn::robot::Robot;
use symdyn::robot::urdf::{UrdfOptions, from_urdf_str};

/// Numbers a careless or hostile file holds.
const NUMBERS: &[&str] = &[
    "NaN", "nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e400", "-0", "-0.0", "", "1e-320", "1e31", "-1e30",
    "1e30", "0", "1e15", "-5", "1,5", "0x10", "1e", ".", "+-1", "3.0.1",
];

/// Characters that break a structure when put in the wrong place.
const CHARACTERS: &[char] =
    &['<', '>', '"', '\'', '=', '[', ']', '{', '}', '#', '\n', ' ', '/', ',', '.', '-', 'e', '0', '9', '&', '\u{feff}'];

/// One mutation of a text; the numbers choose the place (taken modulo what the text has).
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize),
    ReplaceNumber(usize, usize),
    FlipCharacter(usize, usize),
    DeleteCharacter(usize),
    InsertCharacter(usize, usize),
    DropClosingTag(usize),
    SwapAttributes(usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = any::<usize>();
    prop_oneof![
        at.prop_map(Mutation::DeleteLine),
        at.prop_map(Mutation::DuplicateLine),
        at.prop_map(Mutation::SwapLines),
        (at, 0..NUMBERS.len()).prop_map(|(a, n)| Mutation::ReplaceNumber(a, n)),
        (at, 0..CHARACTERS.len()).prop_map(|(a, c)| Mutation::FlipCharacter(a, c)),
        at.prop_map(Mutation::DeleteCharacter),
        (at, 0..CHARACTERS.len()).prop_map(|(a, c)| Mutation::InsertCharacter(a, c)),
        at.prop_map(Mutation::DropClosingTag),
        at.prop_map(Mutation::SwapAttributes),
        at.prop_map(Mutation::Truncate),
    ]
}

/// The byte ranges of the numbers in `text` (a digit run with its sign, point and exponent).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut k = 0;
    while k < bytes.len() {
        let starts =
            bytes[k].is_ascii_digit() && (k == 0 || !bytes[k - 1].is_ascii_alphanumeric() && bytes[k - 1] != b'_');
        if !starts {
            k += 1;
            continue;
        }
        let start = if k > 0 && bytes[k - 1] == b'-' { k - 1 } else { k };
        let mut end = k;
        while end < bytes.len() && (bytes[end].is_ascii_digit() || b".eE+-".contains(&bytes[end])) {
            end += 1;
        }
        spans.push((start, end));
        k = end;
    }
    spans
}

/// The nearest character boundary at or before `at`.
fn boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let line = |k: usize| k % lines.len().max(1);
    let char_at = |k: usize| boundary(text, k % text.len().max(1));
    match *m {
        Mutation::DeleteLine(k) => {
            let k = line(k);
            lines.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, l)| *l).collect()
        }
        Mutation::DuplicateLine(k) => {
            let k = line(k);
            lines.iter().enumerate().flat_map(|(i, l)| if i == k { vec![*l, *l] } else { vec![*l] }).collect()
        }
        Mutation::SwapLines(k) => {
            let mut lines = lines.clone();
            let k = line(k);
            if k + 1 < lines.len() {
                lines.swap(k, k + 1);
            }
            lines.concat()
        }
        Mutation::ReplaceNumber(k, n) => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (start, end) = spans[k % spans.len()];
            format!("{}{}{}", &text[..start], NUMBERS[n], &text[end..])
        }
        Mutation::FlipCharacter(k, c) => {
            let at = char_at(k);
            let next = text[at..].chars().next().map_or(0, char::len_utf8);
            format!("{}{}{}", &text[..at], CHARACTERS[c], &text[at + next..])
        }
        Mutation::DeleteCharacter(k) => {
            let at = char_at(k);
            let next = text[at..].chars().next().map_or(0, char::len_utf8);
            format!("{}{}", &text[..at], &text[at + next..])
        }
        Mutation::InsertCharacter(k, c) => {
            let at = char_at(k);
            format!("{}{}{}", &text[..at], CHARACTERS[c], &text[at..])
        }
        Mutation::DropClosingTag(k) => {
            let closing: Vec<usize> = text.match_indices("</").map(|(i, _)| i).collect();
            if closing.is_empty() {
                // A TOML text: drop a closing bracket instead.
                let brackets: Vec<usize> = text.match_indices(']').map(|(i, _)| i).collect();
                if brackets.is_empty() {
                    return text.to_string();
                }
                let at = brackets[k % brackets.len()];
                return format!("{}{}", &text[..at], &text[at + 1..]);
            }
            let at = closing[k % closing.len()];
            let end = text[at..].find('>').map_or(text.len(), |e| at + e + 1);
            format!("{}{}", &text[..at], &text[end..])
        }
        Mutation::SwapAttributes(k) => {
            // Two neighbouring `key="value"` pairs (or `key = value` lines in TOML: swap the values).
            let pairs: Vec<(usize, usize)> = text
                .match_indices('=')
                .filter_map(|(i, _)| {
                    let rest = &text[i + 1..];
                    let value_end = rest.find(['\n', ' ', '/', '>']).map_or(rest.len(), |e| e);
                    (value_end > 0).then_some((i + 1, i + 1 + value_end))
                })
                .collect();
            if pairs.len() < 2 {
                return text.to_string();
            }
            let j = k % (pairs.len() - 1);
            let (a, b) = (pairs[j], pairs[j + 1]);
            if a.1 > b.0 {
                // `x = "a=b"`: the second `=` is inside the first value; nothing to swap.
                return text.to_string();
            }
            format!("{}{}{}{}{}", &text[..a.0], &text[b.0..b.1], &text[a.1..b.0], &text[a.0..a.1], &text[b.1..])
        }
        Mutation::Truncate(k) => text[..char_at(k)].to_string(),
    }
}

/// Reads `text` as the built-in `index` would be read; on success checks τ and H at a few states.
fn check(index: usize, text: &str) -> Result<(), TestCaseError> {
    let builtin = &robots::ALL[index];
    let loaded = if builtin.file_name.ends_with(".urdf") {
        from_urdf_str(text, builtin.file_name, &UrdfOptions::default())
    } else {
        Robot::from_toml_str(text, builtin.file_name)
    };
    let Ok((robot, _)) = loaded else { return Ok(()) };
    // A description can be accepted and still not give a model (two values for one symbol): an error, no panic.
    let Ok(model) = NumericModel::new(&robot) else { return Ok(()) };
    let n = robot.dof();
    for (k, fraction) in [0.0, 0.37, 1.0].into_iter().enumerate() {
        let q: Vec<f64> = robot
            .joints
            .iter()
            .map(|j| j.limits.position.0 + fraction * (j.limits.position.1 - j.limits.position.0))
            .collect();
        let qd: Vec<f64> = (0..n).map(|i| (fraction - 0.5) * (1.0 + i as f64 * 0.1)).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.3 - 0.2 * (i + k) as f64).collect();
        let tau = model.inverse_dynamics(&q, &qd, &qdd, &model.parameters);
        let h = model.mass_matrix(&q, &model.parameters);
        match (tau, h) {
            (Ok(tau), Ok(h)) => {
                prop_assert!(
                    tau.iter().chain(h.iter().flatten()).all(|x| x.is_finite()),
                    "{}: an accepted description gives τ {tau:?}, H {h:?} at q {q:?}, qd {qd:?}",
                    builtin.name
                );
            }
            (tau, h) => prop_assert!(false, "{}: accepted, but no model at q {q:?}: {tau:?} {h:?}", builtin.name),
        }
    }
    Ok(())
}

/// The seed of the normal test run: the same cases on every run, so that a failure there is reproducible.
const FIXED: RngSeed = RngSeed::Fixed(0x5eed_0d15);

fn run(cases: u32, mutations: usize, rng_seed: RngSeed) {
    let mut runner = TestRunner::new(Config { cases, failure_persistence: None, rng_seed, ..Config::default() });
    let strategy = (0..robots::ALL.len(), proptest::collection::vec(mutation(), 1..=mutations));
    runner
        .run(&strategy, |(index, list)| {
            let mut text = robots::ALL[index].text.to_string();
            for m in &list {
                text = apply(&text, m);
            }
            check(index, &text)
        })
        .unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn the_built_in_descriptions_load_unmutated() {
    for (index, builtin) in robots::ALL.iter().enumerate() {
        check(index, builtin.text).unwrap_or_else(|e| panic!("{}: {e}", builtin.name));
    }
}

#[test]
fn single_mutations_never_panic_and_accepted_ones_give_finite_models() {
    run(if cfg!(debug_assertions) { 3000 } else { 20_000 }, 1, FIXED);
}

#[test]
fn several_mutations_never_panic_and_accepted_ones_give_finite_models() {
    run(if cfg!(debug_assertions) { 2000 } else { 20_000 }, 4, FIXED);
}

/// Many more cases, in a release build only (`cargo test --release -p symdyn --test fuzz_descriptions`), from a new
/// random seed on every run, so that each run explores cases no earlier run tried; a failure prints the minimal
/// mutated text, which then belongs in a unit test of the reader.
#[cfg(not(debug_assertions))]
#[test]
fn many_mutations_release() {
    run(200_000, 6, RngSeed::Random);
}

#[test]
fn mutations_do_what_they_say() {
    let text = "a = 1\nb = [2.5, -3e-2]\n";
    assert_eq!(apply(text, &Mutation::DeleteLine(0)), "b = [2.5, -3e-2]\n");
    assert_eq!(apply(text, &Mutation::DuplicateLine(0)), "a = 1\na = 1\nb = [2.5, -3e-2]\n");
    assert_eq!(apply(text, &Mutation::ReplaceNumber(2, 0)), "a = 1\nb = [2.5, NaN]\n");
    assert_eq!(apply(text, &Mutation::DropClosingTag(0)), "a = 1\nb = [2.5, -3e-2\n");
    assert_eq!(apply("<a><b/></a>", &Mutation::DropClosingTag(0)), "<a><b/>");
    assert_eq!(apply("<x p=\"1\" q=\"2\"/>", &Mutation::SwapAttributes(0)), "<x p=\"2\" q=\"1\"/>");
    assert_eq!(apply("k = a==b\n", &Mutation::SwapAttributes(0)), "k = a==b\n", "overlapping values");
    assert_eq!(number_spans("x1 = -2.5e3, y_2"), vec![(5, 11)]);
}
