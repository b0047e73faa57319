//! The `generated/` crate is fresh: for every registry robot with a compiled model (`robots::ALL`, `model = …`),
//! `symdyn gen ROBOT` replayed in memory gives exactly the bytes of `generated/src/ROBOT.rs`, `generated/src/lib.rs`
//! is the module list the registry gives, and no other file is there.
//!
//! With `SYMDYN_REGENERATE=1` the test writes what is stale instead of failing (and removes the files of robots
//! that are gone): `generated/regenerate` runs it so. It depends on the engine and the registry only, never on the
//! `generated` crate, so that it runs when that crate is stale or does not compile:
//!
//! ```text
//! SYMDYN_REGENERATE=1 cargo test -p symdyn-tests --no-default-features --test generated_fresh
//! ```

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use symdyn::codegen::{CodegenOptions, generate, render_file};
use symdyn::robot::Robot;

/// The one command that brings every generated file up to date.
const REGENERATE: &str = "generated/regenerate";

/// The environment variable that makes the test write the generated files.
const REGENERATE_VARIABLE: &str = "SYMDYN_REGENERATE";

/// The crate's index, which is written from the registry (the other files are `symdyn gen` output).
const LIB: &str = "lib.rs";

fn generated_src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/src")
}

/// Whether to write the files instead of checking them (`SYMDYN_REGENERATE` set, and not to `0`).
fn regenerating() -> bool {
    std::env::var(REGENERATE_VARIABLE).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// A robot of the crate's index.
#[derive(Debug, Clone, PartialEq)]
struct Module {
    /// The robot's name, which is the module's.
    name: String,
    /// The registry's one-line summary.
    summary: String,
    /// The type the crate exports (the registry's `model`).
    export: String,
    /// The type `symdyn gen` names in the module (after the robot's name in its description).
    emitted: String,
}

/// The file `symdyn gen NAME` writes, with the type it declares.
fn generated_file(name: &str) -> (String, String) {
    let (robot, _warnings) =
        Robot::load(name, None, None).unwrap_or_else(|e| panic!("built-in robot `{name}` does not load: {e}"));
    let generated = generate(&robot, &CodegenOptions::default())
        .unwrap_or_else(|e| panic!("`symdyn gen {name}` fails in memory: {e}"));
    (render_file(&generated, &format!("symdyn gen {name}")), generated.type_name)
}

/// `text` with its first letter in upper case and a full stop at the end.
fn sentence(text: &str) -> String {
    let mut chars = text.chars();
    let mut s: String = chars.next().map(|c| c.to_uppercase().chain(chars).collect()).unwrap_or_default();
    if !s.ends_with('.') {
        s.push('.');
    }
    s
}

/// `generated/src/lib.rs` for `modules`, in their order: the crate docs, each module with its doc and re-export, the
/// list [`MODELS`](generated::MODELS) and the visitor macro `for_each_model!`. Laid out as rustfmt leaves it.
fn render_lib(modules: &[Module]) -> String {
    let mut s = String::from(LIB_HEADER);
    for m in modules {
        let _ = writeln!(s);
        let _ = writeln!(s, "/// {}", sentence(&m.summary));
        if m.export != m.emitted {
            let _ = writeln!(
                s,
                "///\n/// Its description names the robot after another one: the module's type `{}` is exported as `{}`.",
                m.emitted, m.export
            );
        }
        let _ = writeln!(s, "#[rustfmt::skip]\npub mod {};", m.name);
        if m.export == m.emitted {
            let _ = writeln!(s, "pub use {}::{};", m.name, m.export);
        } else {
            let _ = writeln!(s, "pub use {}::{} as {};", m.name, m.emitted, m.export);
        }
    }
    s.push_str(LIB_MACRO_HEAD);
    for m in modules {
        let _ = writeln!(s, "            {} => {},", m.name, m.export);
    }
    s.push_str(LIB_MACRO_TAIL);
    s
}

/// The start of `generated/src/lib.rs`: what the crate is, how it is made, an example.
const LIB_HEADER: &str = r#"//! The dynamic models of the built-in robots, as emitted by `symdyn gen`; this file is written by
//! `generated/regenerate` from the registry `robots::ALL`, do not edit by hand.
//!
//! One module per registry robot with a compiled model (`model = "Type"` in `robots::ALL`), each a unit type with the
//! model's constants and nonrecursive, allocation-free functions on fixed-size arrays, and its implementation of
//! [`symdyn_model::RobotModel`]. [`MODELS`] names them and [`for_each_model!`] hands every model's type to a macro,
//! so that code dispatching on a robot's name has no list of its own.
//!
//! Every file here is generated: never edit one by hand. After a change to the generator, to a robot description
//! or to the registry, regenerate all of them with the one command
//!
//! ```text
//! generated/regenerate
//! ```
//!
//! which runs the test `generated_fresh` (in `tests/`) with `SYMDYN_REGENERATE=1`; without it, that test replays
//! `symdyn gen ROBOT` in memory and fails when a file is stale. Each module carries `#[rustfmt::skip]`: the files are
//! prettyplease output, whose bytes do not depend on the installed rustfmt, and rustfmt would lay them out
//! differently (`cargo fmt --check` would fail).
//!
//! ```
//! use generated::Scara;
//! use symdyn_model::RobotModel;
//!
//! // The forward dynamics undoes the inverse dynamics (tests/generated_models.rs checks this at random states).
//! let beta = Scara.nominal_base_parameters();
//! let (q, qd, qdd) = ([0.1, 0.2, 0.05, 0.3], [0.5, -0.2, 0.1, 0.4], [1.0, 2.0, -0.5, 0.3]);
//! let tau = Scara.inverse_dynamics(&q, &qd, &qdd, &beta);
//! let back = Scara.forward_dynamics(&q, &qd, &tau, &beta);
//! assert!(back.iter().zip(&qdd).all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + b.abs())));
//! ```
"#;

/// The macros' docs and the visitor's head, before its `module => Type` lines.
const LIB_MACRO_HEAD: &str = r#"
/// [`MODELS`] from the `module => Type` list of [`for_each_model!`].
macro_rules! model_names {
    ($($module:ident => $model:ident),* $(,)?) => {
        &[$(stringify!($module)),*]
    };
}

/// Calls the macro `$callback` with every compiled model as `module => Type,` in the registry's order (`scara =>
/// Scara, …`): the module is the robot's name (`generated::scara`), the type the crate's export (`generated::Scara`).
/// Code that must name each model's type, such as a dispatch by robot name over the const-generic
/// [`symdyn_model::RobotModel`], is so written once for every robot, present and future.
///
/// ```
/// macro_rules! names {
///     ($($module:ident => $model:ident),* $(,)?) => {
///         [$((stringify!($module), generated::$model::NAME)),*]
///     };
/// }
/// let names = generated::for_each_model!(names);
/// assert_eq!(names.len(), generated::MODELS.len());
/// assert!(names.contains(&("scara", "scara")));
/// ```
#[macro_export]
macro_rules! for_each_model {
    ($callback:ident) => {
        $callback! {
"#;

/// The end of the visitor, and the list of names.
const LIB_MACRO_TAIL: &str = r#"        }
    };
}

/// The names of the robots with a compiled model, in the registry's order (`robots::ALL`).
pub const MODELS: &[&str] = for_each_model!(model_names);
"#;

/// Every file `generated/src` must hold, by file name, with its text.
fn expected_files() -> BTreeMap<String, String> {
    let mut files = BTreeMap::new();
    let mut modules = Vec::new();
    for d in robots::compiled() {
        let (text, emitted) = generated_file(d.name);
        files.insert(format!("{}.rs", d.name), text);
        let export = d.model.unwrap_or_default().to_string();
        modules.push(Module { name: d.name.into(), summary: d.summary.into(), export, emitted });
    }
    files.insert(LIB.to_string(), render_lib(&modules));
    files
}

/// The Rust files in `dir`.
fn present_files(dir: &Path) -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".rs"))
        .collect();
    files.sort();
    files
}

/// Where `got` first differs from `want`: the 1-based line number and both lines (`<end of file>` past the end).
fn first_difference(got: &str, want: &str) -> (usize, String, String) {
    let show = |line: Option<&str>| match line {
        None => "<end of file>".to_string(),
        Some(l) if l.chars().count() > 160 => format!("{}…", l.chars().take(160).collect::<String>()),
        Some(l) => l.to_string(),
    };
    let (mut g, mut w) = (got.lines(), want.lines());
    let mut line = 1;
    loop {
        match (g.next(), w.next()) {
            (None, None) => return (line, "<same lines; line endings differ>".into(), String::new()),
            (a, b) if a != b => return (line, show(a), show(b)),
            _ => line += 1,
        }
    }
}

#[test]
fn every_generated_file_is_what_the_registry_and_symdyn_gen_give_now() {
    let dir = generated_src();
    let want = expected_files();
    let present = present_files(&dir);
    let orphaned: Vec<&String> = present.iter().filter(|f| !want.contains_key(*f)).collect();
    if regenerating() {
        for (file, text) in &want {
            let path = dir.join(file);
            if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                std::fs::write(&path, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
                eprintln!("wrote generated/src/{file}");
            }
        }
        for file in orphaned {
            let path = dir.join(file);
            std::fs::remove_file(&path).unwrap_or_else(|e| panic!("cannot remove {}: {e}", path.display()));
            eprintln!("removed generated/src/{file} (no registry robot with a compiled model)");
        }
        return;
    }
    let mut stale = Vec::new();
    for (file, text) in &want {
        match std::fs::read_to_string(dir.join(file)) {
            Err(e) => stale.push(format!("generated/src/{file}: cannot read it ({e})")),
            Ok(got) if got != *text => {
                let (line, g, w) = first_difference(&got, text);
                let source = if file == LIB { "the registry" } else { "symdyn gen" };
                stale.push(format!(
                    "generated/src/{file} is stale: first difference at line {line}\n  file:  {g}\n  {source}:  {w}"
                ));
            }
            Ok(_) => {}
        }
    }
    for file in orphaned {
        stale.push(format!("generated/src/{file}: no registry robot with a compiled model has this file"));
    }
    assert!(stale.is_empty(), "{}\nrun `{REGENERATE}` to regenerate every file", stale.join("\n"));
}

/// A robot of the index as the registry would give it.
fn module(name: &str, export: &str, emitted: &str) -> Module {
    Module { name: name.into(), summary: format!("the robot {name}"), export: export.into(), emitted: emitted.into() }
}

#[test]
fn a_robot_added_to_the_registry_gets_its_module_export_and_visitor_entry() {
    let before = vec![module("scara", "Scara", "Scara"), module("puma560_urdf", "Puma560Urdf", "Puma560")];
    let mut after = before.clone();
    after.push(module("two_link", "TwoLink", "TwoLink"));
    let (old, new) = (render_lib(&before), render_lib(&after));
    let added = [
        "/// The robot two_link.\n#[rustfmt::skip]\npub mod two_link;\npub use two_link::TwoLink;\n",
        "            two_link => TwoLink,\n",
    ];
    for text in added {
        assert!(new.contains(text) && !old.contains(text), "`{text}` in the new index only:\n{new}");
    }
    // Nothing else changes: removing the added lines gives the old index back.
    assert_eq!(added.iter().fold(new.clone(), |s, a| s.replacen(a, "", 1)).replace("\n\n\n", "\n\n"), old);
    // A type named after another robot is exported under the registry's name, and said so.
    assert!(old.contains("pub use puma560_urdf::Puma560 as Puma560Urdf;\n"), "{old}");
    assert!(old.contains("the module's type `Puma560` is exported as `Puma560Urdf`"), "{old}");
    assert!(old.contains("            puma560_urdf => Puma560Urdf,\n"), "{old}");
}

#[test]
fn the_registry_names_a_module_for_every_file_and_a_file_for_every_compiled_robot() {
    let dir = generated_src();
    let mut want: Vec<String> = robots::compiled().map(|d| format!("{}.rs", d.name)).collect();
    want.push(LIB.to_string());
    want.sort();
    if regenerating() {
        // The other test is writing the files.
        return;
    }
    assert_eq!(
        present_files(&dir),
        want,
        "generated/src does not match the registry's robots with a compiled model; run `{REGENERATE}`"
    );
    let lib = std::fs::read_to_string(dir.join(LIB)).expect("generated/src/lib.rs");
    for d in robots::compiled() {
        assert!(lib.lines().any(|l| l == format!("pub mod {};", d.name)), "lib.rs lacks `pub mod {};`", d.name);
        let entry = format!("{} => {},", d.name, d.model.unwrap_or_default());
        assert!(lib.lines().any(|l| l.trim() == entry), "for_each_model! lacks `{entry}`");
    }
}
