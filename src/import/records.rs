//! Records of a delimited text log, one per physical line, with the line numbers an
//! editor shows.
//!
//! Each line is split by `csv_core` (the `csv` crate's parser), so quoting works as in
//! any CSV file. Blank lines and lines starting with `#` are skipped but still counted,
//! so errors point at the true line. A UTF-8 byte-order mark and CRLF line ends are
//! removed. Memory is one line plus its fields, whatever the file's length.

use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

use csv_core::ReadRecordResult;

use super::error::ImportError;
use crate::location::Location;

/// Longest line accepted, bytes: far more than any log row, small enough to refuse a
/// binary file without newlines before it fills memory.
pub(crate) const MAX_LINE_BYTES: usize = 1 << 20;

/// The UTF-8 byte-order mark some Windows tools put at the start of a file.
pub(crate) const BOM: &[u8] = b"\xEF\xBB\xBF";

/// A streaming reader of records, one per non-blank, non-comment line.
pub(crate) struct Records<R: BufRead> {
    src: R,
    file: PathBuf,
    core: csv_core::Reader,
    line: Vec<u8>,
    fields: Vec<u8>,
    ends: Vec<usize>,
    n_fields: usize,
    line_no: u64,
    bytes_read: u64,
}

impl<R: BufRead> Records<R> {
    /// Read `src` (named `file` in errors) with fields separated by `delimiter`.
    pub(crate) fn new(src: R, file: &Path, delimiter: u8) -> Self {
        // Lines are split by `read_until`, so a stray `\r` inside a line stays in its
        // field (and is reported there) instead of silently ending the record.
        let core = csv_core::ReaderBuilder::new()
            .delimiter(delimiter)
            .terminator(csv_core::Terminator::Any(b'\n'))
            .build();
        Self {
            src,
            file: file.to_path_buf(),
            core,
            line: Vec::with_capacity(256),
            fields: Vec::with_capacity(256),
            ends: vec![0; 16],
            n_fields: 0,
            line_no: 0,
            bytes_read: 0,
        }
    }

    /// Advance to the next record; `Ok(false)` at the end of the file.
    pub(crate) fn next_record(&mut self) -> Result<bool, ImportError> {
        loop {
            self.line.clear();
            let n = (&mut self.src)
                .take(MAX_LINE_BYTES as u64)
                .read_until(b'\n', &mut self.line)
                .map_err(|source| ImportError::Io {
                    file: Location::file(&self.file),
                    source,
                })?;
            if n == 0 {
                return Ok(false);
            }
            self.line_no += 1;
            self.bytes_read += n as u64;
            if self.line.last() == Some(&b'\n') {
                self.line.pop();
                if self.line.last() == Some(&b'\r') {
                    self.line.pop();
                }
            } else if n == MAX_LINE_BYTES {
                return Err(ImportError::LineTooLong {
                    at: self.here(),
                    limit: MAX_LINE_BYTES,
                });
            }
            if self.line_no == 1 && self.line.starts_with(BOM) {
                self.line.drain(..BOM.len());
            }
            if self.line.contains(&0) {
                return Err(ImportError::Binary {
                    at: self.here(),
                    what: "NUL bytes",
                });
            }
            match self.line.trim_ascii_start().first() {
                None | Some(b'#') => continue,
                Some(_) => {}
            }
            self.split()?;
            return Ok(true);
        }
    }

    /// Split the current line into fields.
    fn split(&mut self) -> Result<(), ImportError> {
        self.line.push(b'\n');
        // The output of a CSV parser is never longer than its input.
        if self.fields.len() < self.line.len() {
            self.fields.resize(self.line.len(), 0);
        }
        self.core.reset();
        let (mut nin, mut nout, mut nend) = (0, 0, 0);
        loop {
            let (res, i, o, e) = self.core.read_record(
                &self.line[nin..],
                &mut self.fields[nout..],
                &mut self.ends[nend..],
            );
            nin += i;
            nout += o;
            nend += e;
            match res {
                ReadRecordResult::Record => break,
                ReadRecordResult::OutputEndsFull => {
                    let len = self.ends.len();
                    self.ends.resize(2 * len, 0);
                }
                ReadRecordResult::OutputFull => {
                    let len = self.fields.len();
                    self.fields.resize(2 * len, 0);
                }
                // The whole line, newline included, was consumed without ending the
                // record: the newline is inside a quoted field.
                ReadRecordResult::InputEmpty | ReadRecordResult::End => {
                    self.line.pop();
                    return Err(ImportError::UnterminatedQuote { at: self.here() });
                }
            }
        }
        self.line.pop();
        self.n_fields = nend;
        Ok(())
    }

    /// Number of fields in the current record.
    pub(crate) fn len(&self) -> usize {
        self.n_fields
    }

    /// Field `i` of the current record (without quotes; not trimmed).
    #[inline]
    pub(crate) fn field(&self, i: usize) -> &[u8] {
        let start = if i == 0 { 0 } else { self.ends[i - 1] };
        &self.fields[start..self.ends[i]]
    }

    /// The current record's raw line, without its line end.
    pub(crate) fn raw_line(&self) -> &[u8] {
        &self.line
    }

    /// 1-based line number of the current record.
    pub(crate) fn line_no(&self) -> u64 {
        self.line_no
    }

    /// Bytes consumed so far (for progress).
    pub(crate) fn bytes_read(&self) -> u64 {
        self.bytes_read
    }

    /// The current line, for an error.
    pub(crate) fn here(&self) -> Location {
        Location::line(&self.file, self.line_no)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn records(text: &[u8], delimiter: u8) -> Result<Vec<(u64, Vec<String>)>, ImportError> {
        let mut r = Records::new(text, Path::new("log.csv"), delimiter);
        let mut out = Vec::new();
        while r.next_record()? {
            let fields = (0..r.len())
                .map(|i| String::from_utf8_lossy(r.field(i)).into_owned())
                .collect();
            out.push((r.line_no(), fields));
        }
        Ok(out)
    }

    #[test]
    fn keeps_true_line_numbers_across_comments_blank_lines_and_crlf() {
        let text = b"\xEF\xBB\xBF# made by a rate table\r\na;b\r\n\r\n# soak\r\n1;2\r\n  # note\n3;\"4;5\"";
        let got = records(text, b';').unwrap();
        assert_eq!(
            got,
            vec![
                (2, vec!["a".into(), "b".into()]),
                (5, vec!["1".into(), "2".into()]),
                (7, vec!["3".into(), "4;5".into()]),
            ]
        );
    }

    #[test]
    fn reports_an_unterminated_quote_on_the_line_it_opens() {
        let err = records(b"a,b\n1,\"2\n3,4\n", b',').unwrap_err();
        assert_eq!(
            err.to_string(),
            "log.csv:2: unterminated quote; expected a closing '\"' on the same line"
        );
    }

    #[test]
    fn refuses_nul_bytes_as_binary_data() {
        let err = records(b"a,b\n1,2\n\x00\x01\x02\n", b',').unwrap_err();
        assert!(matches!(err, ImportError::Binary { .. }), "{err}");
        assert!(
            err.to_string()
                .starts_with("log.csv:3: not a text CSV file"),
            "{err}"
        );
    }

    #[test]
    fn refuses_a_line_longer_than_the_limit() {
        let text = vec![b'x'; MAX_LINE_BYTES + 10];
        let err = records(&text, b',').unwrap_err();
        assert!(matches!(err, ImportError::LineTooLong { .. }), "{err}");
    }
}
