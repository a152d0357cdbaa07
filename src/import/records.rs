//! Records of a delimited text log, one per physical line, with the line numbers an
//! editor shows.
//!
//! Lines are found in a fixed read buffer (no copy, no allocation per line). A line
//! without a `"` is split at the delimiter directly, which is exactly what a CSV
//! parser does with an unquoted line; a line with quotes is split by `csv_core` (the
//! `csv` crate's parser), so quoting works as in any CSV file. Blank lines and lines
//! starting with `#` are skipped but still counted, so errors point at the true line.
//! A UTF-8 byte-order mark and CRLF line ends are removed. Memory is the read buffer
//! (one longer line at most), whatever the file's length.

use std::io::{self, Read};
use std::path::{Path, PathBuf};

use csv_core::ReadRecordResult;

use super::error::ImportError;
use crate::location::Location;

/// Longest line accepted, bytes: far more than any log row, small enough to refuse a
/// binary file without newlines before it fills memory.
pub(crate) const MAX_LINE_BYTES: usize = 1 << 20;

/// The read buffer, bytes (grows only for a line longer than this).
const BUFFER_BYTES: usize = 256 * 1024;

/// The UTF-8 byte-order mark some Windows tools put at the start of a file.
pub(crate) const BOM: &[u8] = b"\xEF\xBB\xBF";

/// A streaming reader of records, one per non-blank, non-comment line.
pub(crate) struct Records<R: Read> {
    src: R,
    file: PathBuf,
    delimiter: u8,
    core: csv_core::Reader,
    /// Read buffer; `buf[start..end]` is not yet consumed.
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    /// The current line in `buf`, without its line end.
    line: (usize, usize),
    /// Whether the fields were unquoted into `fields` (else they lie in the line).
    quoted: bool,
    /// The current line plus a newline, for `csv_core`.
    scratch: Vec<u8>,
    /// Unquoted field bytes of a quoted line.
    fields: Vec<u8>,
    /// Field end offsets written by `csv_core`.
    core_ends: Vec<usize>,
    /// Each field's byte range, in the line or in `fields`.
    spans: Vec<(usize, usize)>,
    line_no: u64,
    bytes_read: u64,
    /// Whether the current line ended with a line end (only the last line of a file
    /// may not).
    terminated: bool,
}

impl<R: Read> Records<R> {
    /// Read `src` (named `file` in errors) with fields separated by `delimiter`.
    pub(crate) fn new(src: R, file: &Path, delimiter: u8) -> Self {
        // Lines are split here, so a stray `\r` inside a line stays in its field (and
        // is reported there) instead of silently ending the record.
        let core = csv_core::ReaderBuilder::new()
            .delimiter(delimiter)
            .terminator(csv_core::Terminator::Any(b'\n'))
            .build();
        Self {
            src,
            file: file.to_path_buf(),
            delimiter,
            core,
            buf: vec![0; BUFFER_BYTES],
            start: 0,
            end: 0,
            eof: false,
            line: (0, 0),
            quoted: false,
            scratch: Vec::new(),
            fields: Vec::new(),
            core_ends: vec![0; 16],
            spans: Vec::with_capacity(16),
            line_no: 0,
            bytes_read: 0,
            terminated: true,
        }
    }

    /// Advance to the next record; `Ok(false)` at the end of the file.
    pub(crate) fn next_record(&mut self) -> Result<bool, ImportError> {
        if !self.next_unsplit()? {
            return Ok(false);
        }
        self.split()?;
        Ok(true)
    }

    /// Advance to the next record's line without splitting it into fields; `Ok(false)`
    /// at the end of the file. Until [`split`](Self::split) is called only
    /// [`raw_line`](Self::raw_line), [`line_no`](Self::line_no) and
    /// [`terminated`](Self::terminated) describe the new record.
    pub(crate) fn next_unsplit(&mut self) -> Result<bool, ImportError> {
        loop {
            if !self.next_line()? {
                return Ok(false);
            }
            let (mut a, mut b) = self.line;
            if b > a && self.buf[b - 1] == b'\r' {
                b -= 1;
            }
            if self.line_no == 1 && self.buf[a..b].starts_with(BOM) {
                a += BOM.len();
            }
            self.line = (a, b);
            let line = &self.buf[a..b];
            match line.trim_ascii_start().first() {
                None | Some(b'#') => continue,
                Some(_) => {}
            }
            return Ok(true);
        }
    }

    /// Find the next physical line in the buffer, reading more as needed.
    fn next_line(&mut self) -> Result<bool, ImportError> {
        let mut scanned = self.start;
        loop {
            if let Some(i) = memchr::memchr(b'\n', &self.buf[scanned..self.end]) {
                let nl = scanned + i;
                self.line = (self.start, nl);
                self.bytes_read += (nl + 1 - self.start) as u64;
                self.start = nl + 1;
                self.line_no += 1;
                self.terminated = true;
                return Ok(true);
            }
            if self.eof {
                if self.start == self.end {
                    return Ok(false);
                }
                self.line = (self.start, self.end);
                self.bytes_read += (self.end - self.start) as u64;
                self.start = self.end;
                self.line_no += 1;
                self.terminated = false;
                return Ok(true);
            }
            if self.end - self.start >= MAX_LINE_BYTES {
                self.line_no += 1;
                return Err(ImportError::LineTooLong {
                    at: self.here(),
                    limit: MAX_LINE_BYTES,
                });
            }
            scanned = self.end - self.start;
            self.fill().map_err(|source| ImportError::Io {
                file: Location::file(&self.file),
                source,
            })?;
        }
    }

    /// Move the unconsumed bytes to the front and read more after them.
    fn fill(&mut self) -> io::Result<()> {
        self.buf.copy_within(self.start..self.end, 0);
        self.end -= self.start;
        self.start = 0;
        if self.end == self.buf.len() {
            let len = self.buf.len();
            self.buf.resize(2 * len, 0);
        }
        loop {
            match self.src.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(());
                }
                Ok(n) => {
                    self.end += n;
                    return Ok(());
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// Split the current line into fields (done by [`next_record`](Self::next_record);
    /// after [`next_unsplit`](Self::next_unsplit), before reading fields).
    pub(crate) fn split(&mut self) -> Result<(), ImportError> {
        let (a, b) = self.line;
        let line = &self.buf[a..b];
        self.spans.clear();
        // One pass finds the delimiters and anything that needs a closer look.
        let mut from = 0;
        let mut special = None;
        for (at, &c) in line.iter().enumerate() {
            if c == self.delimiter {
                self.spans.push((from, at));
                from = at + 1;
            } else if c == b'"' || c == 0 {
                special = Some(c);
                break;
            }
        }
        match special {
            None => {
                self.spans.push((from, line.len()));
                self.quoted = false;
                return Ok(());
            }
            Some(0) => {
                return Err(ImportError::Binary {
                    at: self.here(),
                    what: "NUL bytes",
                });
            }
            Some(_) if memchr::memchr(0, line).is_some() => {
                return Err(ImportError::Binary {
                    at: self.here(),
                    what: "NUL bytes",
                });
            }
            Some(_) => self.spans.clear(),
        }
        self.quoted = true;
        self.scratch.clear();
        self.scratch.extend_from_slice(line);
        self.scratch.push(b'\n');
        // The output of a CSV parser is never longer than its input.
        if self.fields.len() < self.scratch.len() {
            self.fields.resize(self.scratch.len(), 0);
        }
        self.core.reset();
        let (mut nin, mut nout, mut nend) = (0, 0, 0);
        loop {
            let (res, i, o, e) = self.core.read_record(
                &self.scratch[nin..],
                &mut self.fields[nout..],
                &mut self.core_ends[nend..],
            );
            nin += i;
            nout += o;
            nend += e;
            match res {
                ReadRecordResult::Record => break,
                ReadRecordResult::OutputEndsFull => {
                    let len = self.core_ends.len();
                    self.core_ends.resize(2 * len, 0);
                }
                ReadRecordResult::OutputFull => {
                    let len = self.fields.len();
                    self.fields.resize(2 * len, 0);
                }
                // The whole line, newline included, was consumed without ending the
                // record: the newline is inside a quoted field.
                ReadRecordResult::InputEmpty | ReadRecordResult::End => {
                    return Err(ImportError::UnterminatedQuote { at: self.here() });
                }
            }
        }
        let mut from = 0;
        for &end in &self.core_ends[..nend] {
            self.spans.push((from, end));
            from = end;
        }
        Ok(())
    }

    /// Number of fields in the current record.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        self.spans.len()
    }

    /// Field `i` of the current record (without quotes; not trimmed).
    #[inline]
    pub(crate) fn field(&self, i: usize) -> &[u8] {
        let (from, to) = self.spans[i];
        if self.quoted {
            &self.fields[from..to]
        } else {
            &self.buf[self.line.0 + from..self.line.0 + to]
        }
    }

    /// The current record's raw line, without its line end.
    pub(crate) fn raw_line(&self) -> &[u8] {
        &self.buf[self.line.0..self.line.1]
    }

    /// 1-based line number of the current record.
    pub(crate) fn line_no(&self) -> u64 {
        self.line_no
    }

    /// Whether the current record's line ended with a line end; `false` only for a
    /// last line cut short (a logger killed mid-write).
    pub(crate) fn terminated(&self) -> bool {
        self.terminated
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

    /// A reader that hands out at most `chunk` bytes per call, as a pipe might.
    struct Trickle<'a> {
        data: &'a [u8],
        chunk: usize,
    }

    impl Read for Trickle<'_> {
        fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
            let n = self.chunk.min(out.len()).min(self.data.len());
            out[..n].copy_from_slice(&self.data[..n]);
            self.data = &self.data[n..];
            Ok(n)
        }
    }

    #[test]
    fn lines_that_straddle_reads_and_buffer_refills_come_out_whole() {
        let mut text = String::from("t,quoted\n");
        for i in 0..40_000 {
            text.push_str(&format!("{i},\"x;{i}\"\r\n"));
        }
        for chunk in [1, 7, 4096, 1 << 20] {
            let src = Trickle {
                data: text.as_bytes(),
                chunk,
            };
            let mut r = Records::new(src, Path::new("log.csv"), b',');
            assert!(r.next_record().unwrap());
            let mut i = 0;
            while r.next_record().unwrap() {
                assert_eq!(r.line_no(), i + 2);
                assert_eq!(r.field(0), i.to_string().as_bytes());
                assert_eq!(r.field(1), format!("x;{i}").as_bytes());
                i += 1;
            }
            assert_eq!(i, 40_000, "chunk {chunk}");
            assert_eq!(r.bytes_read(), text.len() as u64);
        }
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
