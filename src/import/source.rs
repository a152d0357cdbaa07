//! Where a log comes from (a file, or bytes in memory such as the bundled sample
//! session) and opening it: dialect guess, header line, data rows.

use std::borrow::Cow;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use crate::location::Location;

use super::dialect::{Dialect, sniff};
use super::error::ImportError;
use super::header::Header;
use super::header_rows::{apply_units, header_like_row, sep_line, units_row};
use super::records::Records;
use super::roles::check_unique;

/// Bytes looked at to guess the dialect.
const SNIFF_BYTES: usize = 64 * 1024;

/// A log to import: a file on disk or bytes in memory.
#[derive(Clone, Debug)]
pub enum LogSource {
    /// A file, read as a stream.
    File(PathBuf),
    /// Bytes in memory (for example a log embedded with `include_bytes!`), with the
    /// name that errors and summaries show for it.
    Bytes {
        /// The name shown in messages, e.g. `sample_data/modelling_turntable.csv`.
        name: String,
        /// The file's content.
        bytes: Cow<'static, [u8]>,
    },
}

impl LogSource {
    /// A file on disk.
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Self::File(path.into())
    }

    /// Bytes in memory, shown as `name` in messages.
    pub fn bytes(name: impl Into<String>, bytes: impl Into<Cow<'static, [u8]>>) -> Self {
        Self::Bytes {
            name: name.into(),
            bytes: bytes.into(),
        }
    }

    /// The name shown in messages: the path, or the in-memory name.
    pub fn name(&self) -> PathBuf {
        match self {
            Self::File(p) => p.clone(),
            Self::Bytes { name, .. } => PathBuf::from(name),
        }
    }
}

impl From<&Path> for LogSource {
    fn from(path: &Path) -> Self {
        Self::file(path)
    }
}

impl From<PathBuf> for LogSource {
    fn from(path: PathBuf) -> Self {
        Self::File(path)
    }
}

/// An opened log positioned after its header line.
pub(crate) struct OpenLog<'a> {
    /// The name shown in messages.
    pub name: PathBuf,
    /// The guessed dialect.
    pub dialect: Dialect,
    /// Size of the input, bytes (for progress).
    pub total_bytes: u64,
    /// The header cells.
    pub headers: Vec<Header>,
    /// 1-based line of the header (the column names).
    pub header_line: u64,
    /// 1-based line of the last line before the data: the header, or a units row or
    /// further header rows under it.
    pub data_line: u64,
    /// The data rows.
    pub records: Records<Box<dyn Read + 'a>>,
    /// The last line, when it had no line end and was dropped.
    pub dropped_line: Option<u64>,
}

impl<'a> OpenLog<'a> {
    /// Open `source`, guess its dialect and read the lines before the data: an
    /// Excel `sep=` line, the names, and `header_rows − 1` further rows (a units row
    /// among them applied), or without `header_rows` a units row right under the
    /// names when there is one.
    pub fn open(source: &'a LogSource, header_rows: Option<usize>) -> Result<Self, ImportError> {
        let name = source.name();
        if header_rows == Some(0) {
            return Err(ImportError::InvalidSetting {
                field: "header_rows",
                value: "0".to_owned(),
                expected: "at least 1 (the line of the column names)",
            });
        }
        let io_err = |source: io::Error| ImportError::Io {
            file: Location::file(&name),
            source,
        };
        let (head, total_bytes, reader): (Cow<'_, [u8]>, _, Box<dyn Read + 'a>) = match source {
            LogSource::File(path) => {
                let mut file = File::open(path).map_err(io_err)?;
                let total = file.metadata().map_err(io_err)?.len();
                let mut head = Vec::with_capacity(SNIFF_BYTES);
                (&mut file)
                    .take(SNIFF_BYTES as u64)
                    .read_to_end(&mut head)
                    .map_err(io_err)?;
                file.seek(SeekFrom::Start(0)).map_err(io_err)?;
                (Cow::Owned(head), total, Box::new(file))
            }
            LogSource::Bytes { bytes, .. } => {
                let head = &bytes[..bytes.len().min(SNIFF_BYTES)];
                (
                    Cow::Borrowed(head),
                    bytes.len() as u64,
                    Box::new(&bytes[..]),
                )
            }
        };
        if let Some(encoding) = utf16(&head) {
            return Err(ImportError::Utf16 {
                file: Location::file(&name),
                encoding,
            });
        }
        let dialect = sniff(&head);
        // Without `header_rows`, whether the row under the names is a units row is
        // decided from the first bytes, so a data row is never consumed by the look.
        let mut peek = Records::new(&head[..], &name, dialect.delimiter);
        let auto_units = header_rows.is_none()
            && header_cells(&mut peek)?.is_some_and(|names| {
                peek.next_record().unwrap_or(false)
                    && units_row(&cells(&peek), names.len(), false).is_some()
            });
        let mut records = Records::new(reader, &name, dialect.delimiter);
        let Some(names) = header_cells(&mut records)? else {
            return Err(ImportError::Empty(Location::file(&name)));
        };
        let header_line = records.line_no();
        let mut headers: Vec<Header> = names.iter().map(|c| Header::parse(c)).collect();
        check_unique(&headers, &records.here())?;
        let extra = header_rows.map_or(usize::from(auto_units), |n| n - 1);
        for _ in 0..extra {
            if !records.next_record()? {
                return Err(ImportError::HeaderOnly(records.here()));
            }
            if let Some(units) = units_row(&cells(&records), headers.len(), header_rows.is_some()) {
                apply_units(&mut headers, &units, &records.here())?;
            }
        }
        let data_line = records.line_no();
        // The first data row, looked at in the first bytes: a second row of names or
        // units there must stop the import, never be skipped as a bad row.
        let mut peek = Records::new(&head[..], &name, dialect.delimiter);
        let mut first_row = None;
        while peek.line_no() < data_line && peek.next_record().unwrap_or(false) {}
        if peek.line_no() == data_line && peek.next_record().unwrap_or(false) {
            first_row = Some((cells(&peek), peek.line_no()));
        }
        if let Some((row, line)) = first_row
            && row.len() == headers.len()
            && header_like_row(&row)
        {
            let column = row.iter().position(|c| !c.trim().is_empty()).unwrap_or(0);
            return Err(ImportError::HeaderLikeRow {
                at: Location::cell(&name, line, headers[column].raw.clone()),
                found: row.join(&char::from(dialect.delimiter).to_string()[..]),
                header_line,
            });
        }
        Ok(Self {
            name,
            dialect,
            total_bytes,
            headers,
            header_line,
            data_line,
            records,
            dropped_line: None,
        })
    }

    /// The header line, for errors about columns.
    pub fn header_at(&self) -> Location {
        Location::line(&self.name, self.header_line)
    }

    /// The "header only" error for this file.
    pub fn header_only(&self) -> ImportError {
        ImportError::HeaderOnly(self.header_at())
    }

    /// Advance to the next data row, checking it has as many fields as the header;
    /// `Ok(false)` at the end of the file. A last line without a line end (cut short)
    /// is not a row: it ends the file and is recorded in `dropped_line`.
    #[inline]
    pub fn next_row(&mut self) -> Result<bool, ImportError> {
        if !self.records.next_record()? {
            return Ok(false);
        }
        if !self.records.terminated() {
            self.dropped_line = Some(self.records.line_no());
            return Ok(false);
        }
        if self.records.len() != self.headers.len() {
            return Err(ImportError::FieldCount {
                at: self.records.here(),
                expected: self.headers.len(),
                found: self.records.len(),
                header_line: self.header_line,
            });
        }
        Ok(true)
    }
}

/// The cells of the current record.
fn cells<R: Read>(records: &Records<R>) -> Vec<String> {
    (0..records.len())
        .map(|i| String::from_utf8_lossy(records.field(i)).into_owned())
        .collect()
}

/// The header's cells, after an Excel `sep=` line if there is one; `None` for a file
/// with no record. A header that is not UTF-8 is read as Latin-1 (ISO 8859-1, what
/// Windows-1252 tools write for `°`, `µ`, `ä`: one byte per character); either way
/// it must be free of control characters.
fn header_cells<R: Read>(records: &mut Records<R>) -> Result<Option<Vec<String>>, ImportError> {
    if !records.next_record()? {
        return Ok(None);
    }
    if sep_line(records.raw_line()).is_some() && !records.next_record()? {
        return Ok(None);
    }
    let latin1 = |b: &[u8]| b.iter().map(|&c| char::from(c)).collect::<String>();
    let utf8 = std::str::from_utf8(records.raw_line()).is_ok();
    let text = if utf8 {
        String::from_utf8_lossy(records.raw_line()).into_owned()
    } else {
        latin1(records.raw_line())
    };
    if text.chars().any(|c| c.is_control() && c != '\t') {
        return Err(ImportError::Binary {
            at: records.here(),
            what: "control characters in the header line",
        });
    }
    if utf8 {
        return Ok(Some(cells(records)));
    }
    Ok(Some(
        (0..records.len())
            .map(|i| latin1(records.field(i)))
            .collect(),
    ))
}

/// `UTF-16LE` or `UTF-16BE` when `head` starts with that byte-order mark, or looks
/// like UTF-16 text without one (every other byte NUL in the first line).
fn utf16(head: &[u8]) -> Option<&'static str> {
    match head {
        [0xFF, 0xFE, ..] => return Some("UTF-16LE"),
        [0xFE, 0xFF, ..] => return Some("UTF-16BE"),
        _ => {}
    }
    let first: &[u8] = &head[..head.len().min(64)];
    let nul_at = |parity: usize| {
        first.len() >= 8
            && first
                .iter()
                .enumerate()
                .all(|(i, &b)| (b == 0) == (i % 2 == parity))
    };
    if nul_at(1) {
        Some("UTF-16LE")
    } else if nul_at(0) {
        Some("UTF-16BE")
    } else {
        None
    }
}
