//! A look at rows spread over the whole log before columns are assigned: which
//! columns never change (a constant `voltage_ref_v` or `elapsed [s]` must never be
//! taken for the gyro voltage or the time).
//!
//! The start of the file and [`WINDOWS`] windows spread evenly over it are read; a
//! column is constant when it holds the same text in every row seen (at least
//! [`MIN_ROWS`]: a handful of rows proves nothing).
//! Quoted lines are not looked at. Reading costs a few seeks, whatever the file's size.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};

use super::source::LogSource;

/// Rows that must be seen before a column counts as constant.
const MIN_ROWS: usize = 10;

/// Bytes read at the start of the file.
const HEAD_BYTES: usize = 256 * 1024;

/// Windows read further into the file.
const WINDOWS: u64 = 8;

/// Bytes per window.
const WINDOW_BYTES: usize = 16 * 1024;

/// Per column, whether every row seen holds the same text (`false` when unknown).
/// `skip_lines` lines at the start (the header and what precedes it) are not data.
pub(crate) fn constant_columns(
    source: &LogSource,
    delimiter: u8,
    skip_lines: u64,
    columns: usize,
) -> Vec<bool> {
    let mut seen = Seen::new(columns);
    let windows = match source {
        LogSource::File(path) => read_windows(path).unwrap_or_default(),
        LogSource::Bytes { bytes, .. } => {
            let len = bytes.len() as u64;
            window_offsets(len)
                .into_iter()
                .map(|(at, n)| {
                    let at = at as usize;
                    (at, bytes[at..(at + n).min(bytes.len())].to_vec())
                })
                .collect()
        }
    };
    let total = match source {
        LogSource::File(path) => std::fs::metadata(path).map_or(0, |m| m.len()),
        LogSource::Bytes { bytes, .. } => bytes.len() as u64,
    };
    for (at, bytes) in windows {
        let at_end = at as u64 + bytes.len() as u64 >= total;
        let mut lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
        if !at_end {
            lines.pop();
        }
        let skip = if at == 0 { skip_lines as usize } else { 1 };
        for line in lines.into_iter().skip(skip) {
            seen.add(line, delimiter);
        }
    }
    seen.constant()
}

/// `(offset, length)` of the windows of a file of `len` bytes.
fn window_offsets(len: u64) -> Vec<(u64, usize)> {
    let mut out = vec![(0, HEAD_BYTES)];
    if len > (HEAD_BYTES + WINDOW_BYTES) as u64 {
        for k in 1..=WINDOWS {
            let at = (len - WINDOW_BYTES as u64) * k / WINDOWS;
            out.push((at.max(HEAD_BYTES as u64), WINDOW_BYTES));
        }
    }
    out
}

fn read_windows(path: &std::path::Path) -> std::io::Result<Vec<(usize, Vec<u8>)>> {
    let mut file = File::open(path)?;
    let len = file.metadata()?.len();
    let mut out = Vec::new();
    for (at, n) in window_offsets(len) {
        file.seek(SeekFrom::Start(at))?;
        let mut buf = Vec::with_capacity(n);
        (&mut file).take(n as u64).read_to_end(&mut buf)?;
        out.push((at as usize, buf));
    }
    Ok(out)
}

/// The first text of each column and whether another was seen.
struct Seen {
    first: Vec<Option<Vec<u8>>>,
    varies: Vec<bool>,
    rows: usize,
}

impl Seen {
    fn new(columns: usize) -> Self {
        Self {
            first: vec![None; columns],
            varies: vec![false; columns],
            rows: 0,
        }
    }

    fn add(&mut self, line: &[u8], delimiter: u8) {
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        if matches!(line.trim_ascii_start().first(), None | Some(b'#')) || line.contains(&b'"') {
            return;
        }
        if line.iter().filter(|&&b| b == delimiter).count() + 1 != self.first.len() {
            return;
        }
        self.rows += 1;
        for (i, cell) in line.split(|&b| b == delimiter).enumerate() {
            let cell = cell.trim_ascii();
            match &self.first[i] {
                None => self.first[i] = Some(cell.to_vec()),
                Some(f) if f != cell => self.varies[i] = true,
                Some(_) => {}
            }
        }
    }

    fn constant(&self) -> Vec<bool> {
        self.varies
            .iter()
            .map(|&v| self.rows >= MIN_ROWS && !v)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_columns_that_never_change_anywhere_in_the_file() {
        let mut text = String::from("# logger\ntime,ref,rate\n");
        for i in 0..200_000 {
            // `rate` changes only far into the file.
            let rate = if i > 150_000 { 10 } else { 0 };
            text.push_str(&format!("{i},2.5,{rate}\n"));
        }
        let source = LogSource::bytes("log.csv", text.into_bytes());
        assert_eq!(constant_columns(&source, b',', 2, 3), [false, true, false]);
    }

    #[test]
    fn a_few_rows_prove_nothing() {
        let source = LogSource::bytes("log.csv", b"a,b\n1,2\n1,2\n1,2\n".to_vec());
        assert_eq!(constant_columns(&source, b',', 1, 2), [false, false]);
    }
}
