// Each hostile test crate uses a different subset of these items.
#![allow(dead_code)]
//! The hostile suite's harness: bad inputs given to the built `symdyn` binary as a careless user gives them, each
//! checked for the exit code, a message that names the problem and the place, no panic, bounded time, finite
//! output on success, and every input file unchanged afterwards.
//!
//! A case is written as
//!
//! ```text
//! Case::new("identify: a single data row")
//!     .file("one.csv", "t,q1,tau1\n0,0.1,2\n")
//!     .args(&["identify", "emps", "--data", "{dir}/one.csv"])
//!     .fails(&["one.csv", "1 data row"])
//! ```
//!
//! `{dir}` in an argument stands for the case's own scratch directory, which holds its files. [`run_all`] runs the
//! cases on a few threads and reports every failing case at once.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A small valid description (two revolute joints), the valid input the cases mutate or give as a file.
pub const TWO_LINK: &str = r#"
name = "two_link"
convention = "standard"
gravity = [0.0, 0.0, -9.81]

[[joint]]
type = "revolute"
a = 0.5
alpha = 0.0
d = 0.0
theta = 0.0

[joint.link]
mass = 2.0
com = [-0.25, 0.0, 0.0]
inertia = { about = "com", xx = 0.01, yy = 0.05, zz = 0.05 }

[[joint]]
type = "revolute"
a = 0.4
alpha = 0.0
d = 0.0
theta = 0.0
position_limits = [-2.5, 2.5]

[joint.link]
mass = 1.0
com = [-0.2, 0.0, 0.0]
inertia = { about = "com", xx = 0.005, yy = 0.02, zz = 0.02 }
"#;

/// What a case must give.
#[derive(Debug, Clone)]
pub enum Expect {
    /// Exit code `code` (1: an error, 2: a usage error) with every word in standard error.
    Fails { code: i32, words: Vec<String> },
    /// Exit code 0 with every word in standard output (and standard error when `in_stderr`).
    Succeeds { words: Vec<String>, stderr_words: Vec<String> },
}

/// One bad input.
#[derive(Debug, Clone)]
pub struct Case {
    /// What the case is, for the report.
    pub name: String,
    /// The arguments; `{dir}` is the scratch directory.
    pub args: Vec<String>,
    /// Files written into the scratch directory before the run (name, content).
    pub files: Vec<(String, Vec<u8>)>,
    /// What the run must give.
    pub expect: Expect,
    /// The longest the run may take (the binary is a test build).
    pub limit: Duration,
    /// Standard error redirected to `/dev/full` (a standard error that cannot be written).
    pub stderr_full: bool,
    /// Standard output redirected to `/dev/full`.
    pub stdout_full: bool,
    /// Words that must not appear in standard output on success (besides `NaN`, `inf` and `null`, always checked).
    pub forbidden: Vec<String>,
    /// Files of the scratch directory that the case writes on purpose (outputs the user named), exempt from the
    /// unchanged-input check.
    pub replaced: Vec<String>,
}

/// The default time limit of a case.
pub const LIMIT: Duration = Duration::from_secs(60);

impl Case {
    /// A case with no arguments yet, expected to fail with exit code 1.
    pub fn new(name: &str) -> Case {
        Case {
            name: name.to_string(),
            args: Vec::new(),
            files: Vec::new(),
            expect: Expect::Fails { code: 1, words: Vec::new() },
            limit: LIMIT,
            stderr_full: false,
            stdout_full: false,
            forbidden: Vec::new(),
            replaced: Vec::new(),
        }
    }

    /// The command line (after `symdyn`).
    pub fn args(mut self, args: &[&str]) -> Case {
        self.args = args.iter().map(|a| a.to_string()).collect();
        self
    }

    /// A file in the scratch directory.
    pub fn file(mut self, name: &str, content: impl AsRef<[u8]>) -> Case {
        self.files.push((name.to_string(), content.as_ref().to_vec()));
        self
    }

    /// Must fail with exit code 1 and every one of `words` in standard error.
    pub fn fails(mut self, words: &[&str]) -> Case {
        self.expect = Expect::Fails { code: 1, words: words.iter().map(|w| w.to_string()).collect() };
        self
    }

    /// Must fail with exit code 2 (a usage error, from the argument parser) and every one of `words`.
    pub fn usage(mut self, words: &[&str]) -> Case {
        self.expect = Expect::Fails { code: 2, words: words.iter().map(|w| w.to_string()).collect() };
        self
    }

    /// Must succeed with every one of `words` in standard output.
    pub fn succeeds(mut self, words: &[&str]) -> Case {
        self.expect =
            Expect::Succeeds { words: words.iter().map(|w| w.to_string()).collect(), stderr_words: Vec::new() };
        self
    }

    /// Must succeed with every one of `words` in standard error (a warning).
    pub fn warns(mut self, words: &[&str]) -> Case {
        self.expect =
            Expect::Succeeds { words: Vec::new(), stderr_words: words.iter().map(|w| w.to_string()).collect() };
        self
    }

    /// A time limit other than [`LIMIT`].
    pub fn within(mut self, seconds: u64) -> Case {
        self.limit = Duration::from_secs(seconds);
        self
    }

    /// Standard error cannot be written.
    pub fn stderr_to_full(mut self) -> Case {
        self.stderr_full = true;
        self
    }

    /// Standard output cannot be written.
    pub fn stdout_to_full(mut self) -> Case {
        self.stdout_full = true;
        self
    }

    /// A file of the scratch directory that the case may replace (an existing output).
    pub fn replaces(mut self, name: &str) -> Case {
        self.replaced.push(name.to_string());
        self
    }

    /// A word that must not appear in standard output on success.
    pub fn forbid(mut self, word: &str) -> Case {
        self.forbidden.push(word.to_string());
        self
    }
}

/// A scratch directory removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(index: usize) -> Scratch {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!("symdyn-hostile-{}-{index}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create scratch dir");
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_file() {
                files.push((path.clone(), std::fs::read(&path).unwrap_or_default()));
            }
        }
    }
    files.sort();
    files
}

/// Runs one case; `Err` says what went wrong.
fn run_one(index: usize, case: &Case) -> Result<(), String> {
    let scratch = Scratch::new(index);
    let dir = scratch.0.join("in");
    std::fs::create_dir_all(&dir).expect("create input dir");
    for (name, content) in &case.files {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).expect("create input subdir");
        }
        std::fs::write(&path, content).expect("write input");
    }
    let before = snapshot(&dir);
    let dir_text = dir.to_str().expect("UTF-8 temp path");
    let args: Vec<String> = case.args.iter().map(|a| a.replace("{dir}", dir_text)).collect();
    let out_path = scratch.0.join("stdout");
    let err_path = scratch.0.join("stderr");
    let open = |p: &Path| std::fs::File::create(p).expect("capture file");
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    let stdout = if case.stdout_full { full() } else { open(&out_path) };
    let stderr = if case.stderr_full { full() } else { open(&err_path) };
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(&args)
        .current_dir(&scratch.0)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .expect("the symdyn binary runs");
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > case.limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("did not end within {:?}", case.limit));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = std::fs::read_to_string(&out_path).unwrap_or_default();
    let err = std::fs::read_to_string(&err_path).unwrap_or_default();
    let shown =
        || format!("exit {:?}\n--- stderr:\n{}\n--- stdout (first 600 bytes):\n{:.600}", status.code(), err, out);
    if err.contains("panicked") || status.code().is_none_or(|c| c > 2) {
        return Err(format!("panicked or aborted: {}", shown()));
    }
    match &case.expect {
        Expect::Fails { code, words } => {
            if status.code() != Some(*code) {
                return Err(format!("want exit {code}: {}", shown()));
            }
            if let Some(w) = words.iter().find(|w| !err.contains(w.replace("{dir}", dir_text).as_str())) {
                return Err(format!("stderr lacks `{w}`: {}", shown()));
            }
            // An error message is one statement, not the same text twice.
            if let Some(line) = err.lines().find(|l| repeats_itself(l)) {
                return Err(format!("a message repeats itself: `{line}`"));
            }
        }
        Expect::Succeeds { words, stderr_words } => {
            if status.code() != Some(0) {
                return Err(format!("want success: {}", shown()));
            }
            if let Some(w) = words.iter().find(|w| !out.contains(w.as_str())) {
                return Err(format!("stdout lacks `{w}`: {}", shown()));
            }
            if let Some(w) = stderr_words.iter().find(|w| !err.contains(w.as_str())) {
                return Err(format!("stderr lacks `{w}`: {}", shown()));
            }
            let always = ["NaN", "null", "inf"];
            let forbidden = always.iter().map(|s| s.to_string()).chain(case.forbidden.iter().cloned());
            for word in forbidden {
                if out.split(|c: char| !c.is_alphanumeric()).any(|token| token == word) {
                    return Err(format!("a successful run printed `{word}`: {}", shown()));
                }
            }
        }
    }
    let after = snapshot(&dir);
    if let Some((left, _)) = after.iter().find(|(p, _)| p.to_string_lossy().contains(".tmp")) {
        return Err(format!("left a temporary file {}", left.display()));
    }
    for (path, bytes) in &before {
        if case.replaced.iter().any(|name| path.file_name().is_some_and(|f| f == name.as_str())) {
            if after.iter().any(|(p, now)| p == path && now == bytes) {
                return Err(format!("did not replace the output {}", path.display()));
            }
            continue;
        }
        match after.iter().find(|(p, _)| p == path) {
            Some((_, now)) if now == bytes => {}
            Some(_) => return Err(format!("changed the input {}", path.display())),
            None => return Err(format!("removed the input {}", path.display())),
        }
    }
    Ok(())
}

/// Whether a line says the same thing twice around a colon: `X: X` or `X: …: X`.
fn repeats_itself(line: &str) -> bool {
    let parts: Vec<&str> = line.split(": ").map(str::trim).filter(|p| p.len() >= 12).collect();
    parts.iter().enumerate().any(|(i, p)| parts[i + 1..].contains(p))
}

/// Runs every case (on a few threads) and panics with the list of the cases that failed.
pub fn run_all(cases: Vec<Case>) {
    use std::os::unix::fs::FileTypeExt;
    // A case that writes to a device must not replace the device node (a rename over it would, run as root).
    let devices =
        || ["/dev/null", "/dev/full"].map(|d| std::fs::metadata(d).is_ok_and(|m| m.file_type().is_char_device()));
    let before = devices();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(2, 4);
    let cases: Vec<(usize, Case)> = cases.into_iter().enumerate().collect();
    let total = cases.len();
    let queue = std::sync::Mutex::new(cases);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let next = queue.lock().expect("queue").pop();
                    let Some((index, case)) = next else { break };
                    if let Err(why) = run_one(index, &case) {
                        failures.lock().expect("failures").push(format!(
                            "[{index}] {}: symdyn {}\n    {why}",
                            case.name,
                            case.args.join(" ")
                        ));
                    }
                }
            });
        }
    });
    let mut failures = failures.into_inner().expect("failures");
    failures.sort();
    assert_eq!(devices(), before, "a case replaced /dev/null or /dev/full by a file");
    assert!(failures.is_empty(), "{} of {total} hostile cases failed:\n\n{}", failures.len(), failures.join("\n\n"));
}
