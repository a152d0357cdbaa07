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
    /// 1-based line of the header.
    pub header_line: u64,
    /// The data rows.
    pub records: Records<Box<dyn Read + 'a>>,
    /// The last line, when it had no line end and was dropped.
    pub dropped_line: Option<u64>,
}

impl<'a> OpenLog<'a> {
    /// Open `source`, guess its dialect and read its header line.
    pub fn open(source: &'a LogSource) -> Result<Self, ImportError> {
        let name = source.name();
        let io_err = |source: io::Error| ImportError::Io {
            file: Location::file(&name),
            source,
        };
        let (dialect, total_bytes, reader): (_, _, Box<dyn Read + 'a>) = match source {
            LogSource::File(path) => {
                let mut file = File::open(path).map_err(io_err)?;
                let total = file.metadata().map_err(io_err)?.len();
                let mut head = Vec::with_capacity(SNIFF_BYTES);
                (&mut file)
                    .take(SNIFF_BYTES as u64)
                    .read_to_end(&mut head)
                    .map_err(io_err)?;
                file.seek(SeekFrom::Start(0)).map_err(io_err)?;
                (sniff(&head), total, Box::new(file))
            }
            LogSource::Bytes { bytes, .. } => {
                let head = &bytes[..bytes.len().min(SNIFF_BYTES)];
                (sniff(head), bytes.len() as u64, Box::new(&bytes[..]))
            }
        };
        let mut records = Records::new(reader, &name, dialect.delimiter);
        if !records.next_record()? {
            return Err(ImportError::Empty(Location::file(&name)));
        }
        let header_line = records.line_no();
        let text = std::str::from_utf8(records.raw_line()).map_err(|_| ImportError::Binary {
            at: records.here(),
            what: "the header line is not UTF-8 text",
        })?;
        if text.chars().any(|c| c.is_control() && c != '\t') {
            return Err(ImportError::Binary {
                at: records.here(),
                what: "control characters in the header line",
            });
        }
        let headers: Vec<Header> = (0..records.len())
            .map(|i| Header::parse(&String::from_utf8_lossy(records.field(i))))
            .collect();
        check_unique(&headers, &records.here())?;
        Ok(Self {
            name,
            dialect,
            total_bytes,
            headers,
            header_line,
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
