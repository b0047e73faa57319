// Each test crate that declares `mod command;` uses a different subset of these items.
#![allow(dead_code)]
//! Shared by the command-line tests: running the built `symdyn` binary as a user does, reading its output, checking
//! a failure, and a scratch directory removed when dropped.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the built binary with `args`.
pub fn symdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn")).args(args).output().expect("the symdyn binary runs")
}

/// Its standard output.
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Its standard error.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts a failure with exit code 1 whose stderr contains every one of `words` and no panic; returns stderr.
pub fn assert_fails_with(out: &Output, words: &[&str]) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(1), "exit code; stderr:\n{err}");
    for word in words {
        assert!(err.contains(word), "stderr should contain `{word}`, got:\n{err}");
    }
    assert!(!err.contains("panicked"), "no panic expected, got:\n{err}");
    err
}

/// A directory of its own under the system temp dir, removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// A fresh directory whose name carries `tag`, the process id and the time.
    pub fn new(tag: &str) -> TempDir {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!("symdyn-{tag}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        TempDir(dir)
    }

    /// The path of `name` inside, as text (for command arguments).
    pub fn file(&self, name: &str) -> String {
        self.0.join(name).to_str().expect("temp path is UTF-8").to_string()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The numbers of a JSON array.
pub fn numbers(value: &serde_json::Value, key: &str) -> Vec<f64> {
    value[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array: {value}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("`{key}` has a non-number {x}")))
        .collect()
}
