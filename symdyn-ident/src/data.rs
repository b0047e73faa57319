//! Measured data from CSV files: named columns, a header row, an optional time column whose spacing must be uniform.
//! Both topics read their data through it: a joint's signals ([`crate::joint::arx::Series::from_table`]) and a
//! robot's motion and torques ([`crate::idim::Record::from_table`]).

use std::path::Path;

/// What is wrong with a data file, naming the file, the column and the row.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// File name.
        file: String,
        /// The system's message.
        message: String,
    },
    /// A malformed CSV record.
    #[error("{file}: line {line}: {message}")]
    Csv {
        /// File name.
        file: String,
        /// 1-based line.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A requested column is not in the header.
    #[error("{file}: no column `{column}` (the columns are {})", available.join(", "))]
    MissingColumn {
        /// File name.
        file: String,
        /// The column asked for.
        column: String,
        /// The header's columns.
        available: Vec<String>,
    },
    /// A cell is not a number (or is NaN / infinite).
    #[error("{file}: line {line}, column `{column}`: `{value}` is not a finite number")]
    NotANumber {
        /// File name.
        file: String,
        /// 1-based line.
        line: u64,
        /// Column name.
        column: String,
        /// The cell's text.
        value: String,
    },
    /// The time stamps are not equally spaced.
    #[error(
        "{file}: the time stamps are not uniform: step {step:.6e} s at line {line}, the median step is {median:.6e} s \
         (resample the data first)"
    )]
    NonUniformTime {
        /// File name.
        file: String,
        /// 1-based line of the first irregular step.
        line: u64,
        /// That step.
        step: f64,
        /// The median step.
        median: f64,
    },
    /// The file has no data rows.
    #[error("{file}: no data rows (only a header)")]
    Empty {
        /// File name.
        file: String,
    },
    /// The file has too few data rows for what is asked of it.
    #[error("{file}: {} too few for {what}: at least {needed} are needed", rows_text(*rows))]
    TooFewRows {
        /// File name.
        file: String,
        /// The data rows there are.
        rows: usize,
        /// The data rows needed.
        needed: usize,
        /// What needs them.
        what: String,
    },
    /// Two columns of the header have the same name: which one is meant cannot be told.
    #[error("{file}: the column name `{column}` appears twice in the header (columns {first} and {second})")]
    DuplicateColumn {
        /// File name.
        file: String,
        /// The name.
        column: String,
        /// 1-based position of its first occurrence.
        first: usize,
        /// 1-based position of the second.
        second: usize,
    },
    /// The header has an empty column name.
    #[error("{file}: column {position} of the header has no name")]
    UnnamedColumn {
        /// File name.
        file: String,
        /// 1-based position.
        position: usize,
    },
    /// One column is asked for in two roles that must differ.
    #[error(
        "{file}: the column `{column}` is given as both the {first} and the {second}: they must be different signals"
    )]
    SameColumn {
        /// File name.
        file: String,
        /// The column.
        column: String,
        /// Its first role.
        first: &'static str,
        /// Its second role.
        second: &'static str,
    },
    /// The data would need more memory than the machine has available.
    #[error(
        "{file}: {what} needs about {} of memory, more than the {} available: use a shorter record (or decimate it)",
        bytes_text(*needed), bytes_text(*available)
    )]
    TooLarge {
        /// File name.
        file: String,
        /// What needs the memory.
        what: String,
        /// Bytes needed (estimated).
        needed: u64,
        /// Bytes available.
        available: u64,
    },
}

/// `1 data row (sample) is` / `2 data rows (samples) are`.
fn rows_text(rows: usize) -> String {
    if rows == 1 { "1 data row (sample) is".into() } else { format!("{rows} data rows (samples) are") }
}

/// A byte count for people: `1.5 GB`, `230 MB`, `12 kB`.
pub fn bytes_text(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", (b / 1e3).ceil())
    }
}

/// The memory the system has available for a new process's allocations (`MemAvailable` of `/proc/meminfo`), or
/// `None` where that is not known.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}

/// Refuses work on `file` whose estimated memory `needed` (bytes) is more than the memory available
/// ([`available_memory`]); passes where that is not known.
pub fn check_memory(file: &str, what: &str, needed: u64) -> Result<(), DataError> {
    check_memory_against(file, what, needed, available_memory())
}

/// [`check_memory`] against `available` bytes (`None`: unknown, which passes).
pub fn check_memory_against(file: &str, what: &str, needed: u64, available: Option<u64>) -> Result<(), DataError> {
    match available {
        Some(available) if needed > available => {
            Err(DataError::TooLarge { file: file.to_string(), what: what.to_string(), needed, available })
        }
        _ => Ok(()),
    }
}

/// The shape of a CSV file estimated from its size and its first lines, before it is read: `(rows, columns)`.
///
/// The rows are the file's size over the mean length of the first (up to 64 kB of) lines, so an estimate; the
/// columns are those of the header.
pub fn estimate_shape(path: &Path) -> Result<(u64, usize), DataError> {
    use std::io::Read;
    let file = path.display().to_string();
    let io = |e: std::io::Error| DataError::Io { file: file.clone(), message: e.to_string() };
    let size = std::fs::metadata(path).map_err(io)?.len();
    let mut head = Vec::new();
    std::fs::File::open(path).map_err(io)?.take(1 << 16).read_to_end(&mut head).map_err(io)?;
    let text = String::from_utf8_lossy(&head);
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    let columns = header.split([',', ';']).count();
    let body: Vec<&str> = lines.collect();
    // The last line of the sample may be cut: counted only when it is the whole file.
    let whole = (head.len() as u64) == size;
    let sampled = if whole { body.len() } else { body.len().saturating_sub(1) };
    let rows = if whole {
        sampled as u64
    } else if sampled == 0 {
        size / 2
    } else {
        let bytes: usize = body[..sampled].iter().map(|l| l.len() + 1).sum();
        size * sampled as u64 / bytes.max(1) as u64
    };
    Ok((rows, columns))
}

/// The columns of a CSV file by name: `columns[k]` holds the values of `names[k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file it came from.
    pub file: String,
    /// Column names, in file order.
    pub names: Vec<String>,
    /// Column values.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Reads a CSV file with a header row; every cell must be a finite number.
    pub fn read(path: &Path) -> Result<Table, DataError> {
        Table::read_with_progress(path, &mut |_, _| {})
    }

    /// [`Table::read`], calling `progress(bytes read, file size)` every few thousand rows (for a progress bar on a
    /// long file). The file is read as a stream: the memory held is that of the numbers.
    pub fn read_with_progress(path: &Path, progress: &mut dyn FnMut(u64, u64)) -> Result<Table, DataError> {
        let file = path.display().to_string();
        let io = |e: std::io::Error| DataError::Io { file: file.clone(), message: e.to_string() };
        let size = std::fs::metadata(path).map_err(io)?.len();
        let mut head = [0u8; 4096];
        let n = {
            use std::io::Read;
            let mut f = std::fs::File::open(path).map_err(io)?;
            let mut n = 0;
            while n < head.len() {
                match f.read(&mut head[n..]).map_err(io)? {
                    0 => break,
                    k => n += k,
                }
            }
            n
        };
        let delimiter = delimiter_of(&String::from_utf8_lossy(&head[..n]));
        let reader = std::io::BufReader::with_capacity(1 << 16, std::fs::File::open(path).map_err(io)?);
        Table::parse_reader(reader, &file, delimiter, size, progress)
    }

    /// Parses CSV text with a header row; `file` names it in messages.
    ///
    /// The separator is a comma, or a semicolon or a tab when the header has one and no comma; a byte-order mark,
    /// CRLF line ends, blank lines and spaces around cells are accepted.
    pub fn parse(text: &str, file: &str) -> Result<Table, DataError> {
        Table::parse_reader(text.as_bytes(), file, delimiter_of(text), text.len() as u64, &mut |_, _| {})
    }

    /// Parses CSV from `source` separated by `delimiter`.
    fn parse_reader(
        source: impl std::io::Read,
        file: &str,
        delimiter: u8,
        size: u64,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Table, DataError> {
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).delimiter(delimiter).from_reader(source);
        let csv_error = |e: csv::Error| DataError::Csv {
            file: file.to_string(),
            line: e.position().map_or(0, |p| p.line()),
            message: match e.kind() {
                csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
                    format!("{len} cells, but the header has {expected_len} columns")
                }
                csv::ErrorKind::Utf8 { .. } => "the text is not UTF-8".to_string(),
                _ => e.to_string(),
            },
        };
        let names: Vec<String> = reader.headers().map_err(csv_error)?.iter().map(str::to_string).collect();
        for (k, name) in names.iter().enumerate() {
            if name.is_empty() && names.len() > 1 {
                return Err(DataError::UnnamedColumn { file: file.to_string(), position: k + 1 });
            }
            if let Some(j) = names[k + 1..].iter().position(|n| n == name) {
                return Err(DataError::DuplicateColumn {
                    file: file.to_string(),
                    column: name.clone(),
                    first: k + 1,
                    second: k + j + 2,
                });
            }
        }
        if names.iter().all(String::is_empty) {
            return Err(DataError::Csv { file: file.to_string(), line: 1, message: "the header is empty".into() });
        }
        let mut columns = vec![Vec::new(); names.len()];
        let mut record = csv::StringRecord::new();
        let mut rows = 0u64;
        while reader.read_record(&mut record).map_err(csv_error)? {
            let line = record.position().map_or(0, |p| p.line());
            rows += 1;
            if rows.is_multiple_of(8192) {
                progress(record.position().map_or(0, |p| p.byte()), size);
            }
            for (k, cell) in record.iter().enumerate() {
                let value =
                    cell.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| DataError::NotANumber {
                        file: file.to_string(),
                        line,
                        column: names[k].clone(),
                        value: cell.to_string(),
                    })?;
                columns[k].push(value);
            }
        }
        progress(size, size);
        if columns.first().is_none_or(Vec::is_empty) {
            return Err(DataError::Empty { file: file.to_string() });
        }
        Ok(Table { file: file.to_string(), names, columns })
    }

    /// The number of data rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Refuses a table of fewer than `needed` rows, saying what needs them.
    pub fn require_rows(&self, needed: usize, what: &str) -> Result<(), DataError> {
        if self.rows() < needed {
            return Err(DataError::TooFewRows {
                file: self.file.clone(),
                rows: self.rows(),
                needed,
                what: what.to_string(),
            });
        }
        Ok(())
    }

    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Result<&[f64], DataError> {
        match self.names.iter().position(|n| n == name) {
            Some(k) => Ok(&self.columns[k]),
            None => Err(DataError::MissingColumn {
                file: self.file.clone(),
                column: name.to_string(),
                available: self.names.clone(),
            }),
        }
    }

    /// Checks that the time column `name` is equally spaced (every step within 1 % of the median step) and returns
    /// the median step.
    pub fn uniform_step(&self, name: &str) -> Result<f64, DataError> {
        let t = self.column(name)?;
        self.require_rows(2, "a time step")?;
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(DataError::Csv {
                file: self.file.clone(),
                line: k as u64 + 3,
                message: format!(
                    "column `{name}`: the time {} s does not increase (the row before has {} s)",
                    t[k + 1],
                    t[k]
                ),
            });
        }
        let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let mut sorted = steps.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        if let Some(k) = steps.iter().position(|s| !(median > 0.0 && (s - median).abs() <= 0.01 * median)) {
            return Err(DataError::NonUniformTime {
                file: self.file.clone(),
                line: k as u64 + 3,
                step: steps[k],
                median,
            });
        }
        Ok(median)
    }
}

/// The separator of CSV text: a comma when the header line has one; else a semicolon (the CSV of a locale with
/// decimal commas) or a tab (a spreadsheet's "tab-separated values") when the header has it; else a comma.
fn delimiter_of(text: &str) -> u8 {
    let header = text.lines().next().unwrap_or("");
    if header.contains(',') {
        b','
    } else if header.contains(';') {
        b';'
    } else if header.contains('\t') {
        b'\t'
    } else {
        b','
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_columns_and_names_problems() {
        let t = Table::parse("t,u,y\n0,1,2\n0.001,1.5,2.5\n0.002,2,3\n", "a.csv").expect("parses");
        assert_eq!(t.column("y").expect("exists"), &[2.0, 2.5, 3.0]);
        assert!((t.uniform_step("t").expect("uniform") - 0.001).abs() < 1e-12);
        let missing = t.column("x").expect_err("no x").to_string();
        assert!(missing.contains("no column `x`") && missing.contains("t, u, y"), "{missing}");
        let nan = Table::parse("t,u\n0,1\n1,nan\n", "b.csv").expect_err("NaN").to_string();
        assert!(nan.contains("line 3") && nan.contains("`u`") && nan.contains("nan"), "{nan}");
        let bad = Table::parse("t,u\n0,1\n1,x\n", "b.csv").expect_err("not a number").to_string();
        assert!(bad.contains("`x` is not a finite number"), "{bad}");
        let ragged = Table::parse("t,u\n0,1\n1\n", "c.csv").expect_err("ragged").to_string();
        assert!(ragged.contains("c.csv: line 3"), "{ragged}");
        let irregular = Table::parse("t,u\n0,1\n0.001,1\n0.0025,1\n0.0035,1\n", "d.csv").expect("parses");
        let e = irregular.uniform_step("t").expect_err("irregular").to_string();
        assert!(e.contains("not uniform") && e.contains("line 4"), "{e}");
        assert!(matches!(Table::parse("t,u\n", "e.csv"), Err(DataError::Empty { .. })));
    }
}
