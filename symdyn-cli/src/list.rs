//! `symdyn list`: the built-in robot descriptions with their one-line summaries.

use std::io::Write;

use anyhow::Result;

/// Prints one line per built-in robot: name, file name, summary, in aligned columns.
pub fn run(out: &mut impl Write) -> Result<()> {
    let name_width = robots::ALL.iter().map(|d| d.name.len()).max().unwrap_or(0);
    let file_width = robots::ALL.iter().map(|d| d.file_name.len()).max().unwrap_or(0);
    for d in robots::ALL {
        writeln!(out, "{:<name_width$}  {:<file_width$}  {}", d.name, d.file_name, d.summary)?;
    }
    Ok(())
}
