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
    #[error("{file}: no data rows")]
    Empty {
        /// File name.
        file: String,
    },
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
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| DataError::Io { file: file.clone(), message: e.to_string() })?;
        Table::parse(&text, &file)
    }

    /// Parses CSV text with a header row; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<Table, DataError> {
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let csv_error = |e: csv::Error| DataError::Csv {
            file: file.to_string(),
            line: e.position().map_or(0, |p| p.line()),
            message: e.to_string(),
        };
        let names: Vec<String> = reader.headers().map_err(csv_error)?.iter().map(str::to_string).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for record in reader.records() {
            let record = record.map_err(csv_error)?;
            let line = record.position().map_or(0, |p| p.line());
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
        if columns.first().is_none_or(Vec::is_empty) {
            return Err(DataError::Empty { file: file.to_string() });
        }
        Ok(Table { file: file.to_string(), names, columns })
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
        let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        if steps.is_empty() {
            return Err(DataError::Empty { file: self.file.clone() });
        }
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
