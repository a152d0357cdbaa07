//! Where in an input file something went wrong: file, line and column.

use std::fmt;
use std::path::{Path, PathBuf};

/// A position in an input file, for error messages that let a technician go straight
/// to the offending cell. Lines count from 1 as an editor shows them (header included);
/// the column is named by its header when the file has one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file, as the user named it.
    pub file: PathBuf,
    /// 1-based line number, when the problem is on one line.
    pub line: Option<u64>,
    /// The column's header (or 1-based number), when the problem is in one cell.
    pub column: Option<String>,
}

impl Location {
    /// The whole file.
    pub fn file(file: &Path) -> Self {
        Self {
            file: file.to_path_buf(),
            line: None,
            column: None,
        }
    }

    /// One line of the file.
    pub fn line(file: &Path, line: u64) -> Self {
        Self {
            line: Some(line),
            ..Self::file(file)
        }
    }

    /// One cell of the file.
    pub fn cell(file: &Path, line: u64, column: impl Into<String>) -> Self {
        Self {
            column: Some(column.into()),
            ..Self::line(file, line)
        }
    }
}

impl fmt::Display for Location {
    /// `path`, `path:line`, `path:line, column 'name'`, or `path:line, column 12` for
    /// a column known by its number only.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        match &self.column {
            Some(col) if !col.is_empty() && col.bytes().all(|b| b.is_ascii_digit()) => {
                write!(f, ", column {col}")?
            }
            Some(col) => write!(f, ", column '{col}'")?,
            None => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_column_is_quoted_by_name_and_plain_by_number() {
        let p = Path::new("x.csv");
        assert_eq!(Location::file(p).to_string(), "x.csv");
        assert_eq!(Location::line(p, 3).to_string(), "x.csv:3");
        assert_eq!(
            Location::cell(p, 3, "u [V]").to_string(),
            "x.csv:3, column 'u [V]'"
        );
        assert_eq!(
            Location::cell(p, 1, "605").to_string(),
            "x.csv:1, column 605"
        );
    }
}
