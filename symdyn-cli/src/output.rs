//! Where the command's output goes, and how it gets there safely.
//!
//! - Messages (warnings, notes, progress words) go to standard error through [`note!`](crate::note); a standard
//!   error that cannot be written (`2>/dev/full`, a closed terminal) loses the message, never the run.
//! - Files are written atomically ([`write_atomic`], [`write_atomic_with`]): into a temporary file in the same
//!   directory, flushed to disk, then renamed over the target. A failed write (a full disk, a killed process) leaves
//!   the old file, or none, never a truncated one. An output that is a symbolic link replaces the file it points to
//!   (the link stays); one that is a device or a pipe (`-o /dev/stdout`) is written in place.
//! - Output paths are checked before any work ([`Outputs::check`]): an output that is one of the command's inputs is
//!   refused (it would destroy the input), and so is one in a missing directory or one that is a directory.

use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Writes one line to standard error, ignoring a failure to write it.
pub fn stderr_line(args: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args);
    let _ = err.write_all(b"\n");
}

/// `eprintln!` that never panics: a message on standard error, lost if standard error cannot be written.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::output::stderr_line(format_args!($($arg)*))
    };
}

/// The temporary file beside `target` that becomes `target` on success: same directory (so the rename is atomic),
/// hidden, unique to this process, with `target`'s extension (the plot backends choose the format by it).
fn temporary_beside(target: &Path) -> PathBuf {
    let name = target.file_name().map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let extension = target.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    let temporary = format!(".{name}.{}.tmp{extension}", std::process::id());
    target.with_file_name(temporary)
}

/// What an output path names.
enum Destination {
    /// Something that is not a regular file: written in place.
    Special,
    /// A regular file, existing or new, at this path (a symbolic link resolved, so that the link stays a link and
    /// the file it points to is replaced).
    File(PathBuf),
}

impl Destination {
    fn of(target: &Path) -> Destination {
        match fs::metadata(target) {
            Ok(meta) if !meta.is_file() && !meta.is_dir() => Destination::Special,
            Ok(_) => Destination::File(fs::canonicalize(target).unwrap_or_else(|_| target.to_path_buf())),
            Err(_) => Destination::File(target.to_path_buf()),
        }
    }
}

/// Removes the temporary file when dropped, unless it was renamed into place.
struct Temporary {
    path: PathBuf,
    kept: bool,
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if !self.kept {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// Writes `target` atomically through `write`, which gets the path of a temporary file in the same directory to
/// create and fill (for writers that take a path, such as the plot backends); on success the temporary file is
/// renamed over `target`, on failure it is removed and `target` is untouched.
///
/// # Errors
/// The error of `write`, or of the rename, naming `target`.
pub fn write_atomic_with(target: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let target = &match Destination::of(target) {
        // A device, a pipe or a socket (`-o /dev/stdout`): written in place; renaming a file over it would
        // replace the device node itself.
        Destination::Special => return write(target).with_context(|| format!("cannot write {}", target.display())),
        Destination::File(real) => real,
    };
    let mut temporary = Temporary { path: temporary_beside(target), kept: false };
    write(&temporary.path).with_context(|| format!("cannot write {}", target.display()))?;
    // The data is on disk before the name points at it.
    if let Ok(file) = File::open(&temporary.path) {
        file.sync_all().with_context(|| format!("cannot write {}", target.display()))?;
    }
    fs::rename(&temporary.path, target).with_context(|| format!("cannot write {}", target.display()))?;
    temporary.kept = true;
    Ok(())
}

/// Writes `target` atomically through `write`, which fills a buffered writer; see [`write_atomic_with`].
///
/// # Errors
/// The error of `write`, of a write to the disk (a full disk) or of the rename, naming `target`.
pub fn write_atomic(target: &Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let special = matches!(Destination::of(target), Destination::Special);
    write_atomic_with(target, |path| {
        let file = if special {
            OpenOptions::new().write(true).open(path)?
        } else {
            OpenOptions::new().write(true).create_new(true).open(path)?
        };
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        let file = writer.into_inner().map_err(io::IntoInnerError::into_error)?;
        if !special {
            // A device or a pipe has nothing to sync (and some refuse it).
            file.sync_all()?;
        }
        Ok(())
    })
}

/// The files a command reads and writes, checked together before any work.
#[derive(Debug, Default)]
pub struct Outputs {
    inputs: Vec<PathBuf>,
    outputs: Vec<(&'static str, PathBuf)>,
}

impl Outputs {
    /// Nothing read, nothing written yet.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// A file the command reads (a description, a data file, a strategy); names that are not files (built-in
    /// robots) are ignored.
    pub fn input(mut self, path: impl AsRef<Path>) -> Outputs {
        self.inputs.push(path.as_ref().to_path_buf());
        self
    }

    /// A file the command writes, with the option that names it (`-o`, `--plot`).
    pub fn output(mut self, option: &'static str, path: Option<&Path>) -> Outputs {
        if let Some(path) = path {
            self.outputs.push((option, path.to_path_buf()));
        }
        self
    }

    /// Checks every output: not an input, not another output, not a directory, in a directory that exists.
    ///
    /// # Errors
    /// The first output that fails, named with its option.
    pub fn check(&self) -> Result<()> {
        let inputs: Vec<(PathBuf, &Path)> =
            self.inputs.iter().filter_map(|p| Some((identity(p)?, p.as_path()))).collect();
        let mut seen: Vec<(PathBuf, &'static str)> = Vec::new();
        for (option, path) in &self.outputs {
            let shown = path.display();
            if path.is_dir() {
                bail!("{option} {shown}: is a directory; give a file name");
            }
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            if !parent.is_dir() {
                bail!("{option} {shown}: the directory {} does not exist", parent.display());
            }
            let Some(id) = identity(path) else { continue };
            if let Some((_, input)) = inputs.iter().find(|(i, _)| *i == id) {
                bail!("{option} {shown}: is the input {}; writing it would destroy the input", input.display());
            }
            if let Some((_, other)) = seen.iter().find(|(o, _)| *o == id) {
                bail!("{option} {shown}: is also the file of {other}; give each output its own file");
            }
            seen.push((id, option));
        }
        Ok(())
    }
}

/// What a path refers to, for comparing paths that are spelled differently (`./a.csv`, `a.csv`, a symbolic link):
/// the canonical path when the file exists, else the canonical directory joined with the name; `None` when neither
/// exists (then it cannot be an existing input).
fn identity(path: &Path) -> Option<PathBuf> {
    if let Ok(canonical) = path.canonicalize() {
        return Some(canonical);
    }
    let name = path.file_name()?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Some(parent.canonicalize().ok()?.join(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("symdyn-output-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("scratch directory");
        dir
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = scratch("failed");
        let target = dir.join("model.rs");
        fs::write(&target, "old").expect("write");
        let err = write_atomic(&target, |w: &mut dyn Write| {
            w.write_all(b"half of the new")?;
            bail!("the generator failed")
        })
        .unwrap_err();
        assert!(format!("{err:#}").contains("model.rs"), "{err:#}");
        assert_eq!(fs::read_to_string(&target).expect("read"), "old");
        let left: Vec<_> = fs::read_dir(&dir).expect("list").collect();
        assert_eq!(left.len(), 1, "only the target is left: {left:?}");
        write_atomic(&target, |w: &mut dyn Write| Ok(w.write_all(b"new")?)).expect("write");
        assert_eq!(fs::read_to_string(&target).expect("read"), "new");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_output_that_is_an_input_or_in_a_missing_directory_is_refused() {
        let dir = scratch("check");
        let input = dir.join("run.csv");
        fs::write(&input, "t,q1\n").expect("write");
        // The same file spelled another way.
        let spelled = dir.join(".").join("run.csv");
        let err = Outputs::new().input(&input).output("--plot", Some(&spelled)).check().unwrap_err().to_string();
        assert!(err.contains("--plot") && err.contains("destroy the input"), "{err}");
        let missing = dir.join("no such dir").join("fit.png");
        let err = Outputs::new().input(&input).output("--plot", Some(&missing)).check().unwrap_err().to_string();
        assert!(err.contains("does not exist") && err.contains("no such dir"), "{err}");
        let err = Outputs::new().output("--log", Some(&dir)).check().unwrap_err().to_string();
        assert!(err.contains("is a directory"), "{err}");
        let twice = dir.join("out.csv");
        let err = Outputs::new()
            .output("--log", Some(&twice))
            .output("--plot", Some(&twice))
            .check()
            .unwrap_err()
            .to_string();
        assert!(err.contains("also the file of --log"), "{err}");
        Outputs::new().input(&input).output("--plot", Some(&dir.join("fit.png"))).check().expect("a new file is fine");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_symbolic_link_stays_a_link_and_its_file_is_replaced() {
        let dir = scratch("link");
        let real = dir.join("real.rs");
        fs::write(&real, "old").expect("write");
        let link = dir.join("link.rs");
        std::os::unix::fs::symlink(&real, &link).expect("symlink");
        write_atomic(&link, |w: &mut dyn Write| Ok(w.write_all(b"new")?)).expect("write");
        assert!(fs::symlink_metadata(&link).expect("link").file_type().is_symlink(), "the link was replaced");
        assert_eq!(fs::read_to_string(&real).expect("read"), "new");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_pipe_is_written_in_place_not_replaced() {
        // A named pipe stands for the devices (`/dev/stdout`, `/dev/full`): renaming a temporary file over it
        // would replace the node itself.
        let dir = scratch("fifo");
        let fifo = dir.join("out.pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            return; // no mkfifo on this machine
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read_to_string(&fifo).expect("read the pipe"))
        };
        write_atomic(&fifo, |w: &mut dyn Write| Ok(w.write_all(b"through the pipe")?)).expect("write");
        assert_eq!(reader.join().expect("reader"), "through the pipe");
        assert!(!fs::metadata(&fifo).expect("pipe").is_file(), "the pipe was replaced by a file");
        let _ = fs::remove_dir_all(&dir);
    }
}
