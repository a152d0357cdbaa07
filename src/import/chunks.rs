//! Parsing the rows of a turntable log in parallel, in chunks, and handing them back
//! in file order.
//!
//! The data part of the file is cut into chunks of about [`CHUNK_BYTES`]; a chunk
//! holds the lines that *start* inside its byte range, so every line belongs to
//! exactly one chunk and the cut needs no look at the neighbours. Worker `w` of `W`
//! parses chunks `w, w + W, …` into numbers and sends them down its own bounded
//! channel; the caller takes chunk `k` from worker `k mod W`, so chunks arrive in
//! order and at most [`QUEUED_CHUNKS`] + 1 per worker are in memory. Line numbers are counted inside
//! each chunk and made absolute by the caller, which knows how many lines came before.

use std::borrow::Cow;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

use super::error::ImportError;
use super::header::Conversion;
use super::number::{NumberError, parse_cell, quoted_decimal_comma};
use super::plain_row::{Slots, plain_row};
use super::records::{MAX_LINE_BYTES, Records};
use super::roles::Found;
use super::time::{TimeError, TimeParser};
use crate::location::Location;

/// Bytes per chunk (before moving the cut to a line end).
pub(crate) const CHUNK_BYTES: u64 = 1 << 20;

/// Parsed chunks a worker may have waiting for the caller. With more than one, a
/// worker that got ahead keeps parsing while the caller waits for the other's chunk:
/// on 2 cores (2 workers and the caller) the workers' time blocked on a full
/// channel over the 10 M-row benchmark log drops from 160-260 ms to 100-120 ms,
/// for about 5 MB more memory.
const QUEUED_CHUNKS: usize = 4;

/// Bytes read past a chunk's end to find the line end there.
const PAD_BYTES: usize = 64 * 1024;

/// Bad cells kept per chunk (more are only counted).
const BAD_KEPT: usize = super::error::MAX_LISTED + 1;

/// Where the rows come from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Input<'a> {
    /// A file on disk.
    File(&'a Path),
    /// Bytes in memory.
    Bytes(&'a [u8]),
}

/// How to turn a line into numbers.
#[derive(Clone, Debug)]
pub(crate) struct RowSpec {
    /// Field delimiter.
    pub delimiter: u8,
    /// Decimal comma instead of point.
    pub decimal_comma: bool,
    /// Fields per row (the header's).
    pub fields: usize,
    /// The time column.
    pub time: Found,
    /// How time cells are read.
    pub time_parser: TimeParser,
    /// Command, rate, voltage and temperature columns (`None`: not read).
    pub values: [Option<Found>; 4],
}

/// One parsed row: its line in the chunk (1-based), time and values in base units
/// (NaN for a column not read).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Row {
    /// Line within the chunk, 1-based.
    pub line: u32,
    /// Time, s.
    pub time_s: f64,
    /// Command, rate, voltage, temperature.
    pub values: [f64; 4],
}

/// A cell that did not read, within a chunk.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BadLocal {
    /// Line within the chunk, 1-based.
    pub line: u32,
    /// Column index.
    pub column: usize,
    /// What it should hold.
    pub expected: &'static str,
    /// Its text.
    pub found: String,
}

/// Why a chunk stopped early.
#[derive(Debug)]
pub(crate) enum ChunkError {
    /// A line of the wrong length, with its line in the chunk and field count.
    FieldCount { line: u32, found: usize },
    /// A record-level error (binary data, unterminated quote, overlong line), whose
    /// location's line is within the chunk.
    Records(ImportError),
}

/// The rows of one chunk.
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    /// Rows that read, in order.
    pub rows: Vec<Row>,
    /// The first bad rows (one cell each), in order.
    pub bad: Vec<BadLocal>,
    /// All bad rows.
    pub bad_count: u64,
    /// What stopped the chunk early, if anything (rows after it are not read).
    pub error: Option<ChunkError>,
    /// Physical lines in the chunk.
    pub lines: u64,
    /// The chunk's last line when it has no line end (only at the end of the file).
    pub unterminated: Option<u32>,
    /// Offset of the chunk's end in the file, bytes.
    pub end: u64,
}

impl Chunk {
    fn failed(error: ChunkError, end: u64) -> Self {
        Self {
            error: Some(error),
            end,
            ..Self::default()
        }
    }
}

/// Parse `input` from byte `data_start` on with `spec`, calling `consume` with each
/// chunk in file order, on the calling thread. `consume` returning an error (or
/// `cancel` being set) stops the workers. `name` names the file in errors.
pub(crate) fn for_each_chunk<E>(
    input: Input<'_>,
    name: &Path,
    data_start: u64,
    total: u64,
    spec: &RowSpec,
    cancel: &AtomicBool,
    consume: &mut dyn FnMut(Chunk) -> Result<(), E>,
) -> Result<(), E> {
    let n_chunks = total.saturating_sub(data_start).div_ceil(CHUNK_BYTES);
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8) as u64;
    let workers = workers.min(n_chunks.max(1));
    if workers <= 1 {
        let mut file = None;
        for k in 0..n_chunks {
            consume(parse_chunk(
                input, name, &mut file, data_start, total, k, spec,
            ))?;
        }
        return Ok(());
    }
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let mut receivers = Vec::new();
        for w in 0..workers {
            let (tx, rx) = mpsc::sync_channel::<Chunk>(QUEUED_CHUNKS);
            receivers.push(rx);
            let stop = &stop;
            s.spawn(move || {
                let mut file = None;
                let mut k = w;
                while k < n_chunks {
                    if stop.load(Ordering::Relaxed) || cancel.load(Ordering::Relaxed) {
                        return;
                    }
                    let chunk = parse_chunk(input, name, &mut file, data_start, total, k, spec);
                    if tx.send(chunk).is_err() {
                        return;
                    }
                    k += workers;
                }
            });
        }
        let result = (|| {
            for k in 0..n_chunks {
                // A worker only hangs up after sending all its chunks or when told to
                // stop, so a closed channel here means the chunk was not produced.
                let Ok(chunk) = receivers[(k % workers) as usize].recv() else {
                    break;
                };
                consume(chunk)?;
            }
            Ok(())
        })();
        stop.store(true, Ordering::Relaxed);
        drop(receivers);
        result
    })
}

/// Read and parse chunk `k`.
fn parse_chunk(
    input: Input<'_>,
    name: &Path,
    file: &mut Option<File>,
    data_start: u64,
    total: u64,
    k: u64,
    spec: &RowSpec,
) -> Chunk {
    let (bytes, end) = match chunk_bytes(input, file, data_start, total, k) {
        Ok(x) => x,
        Err(source) => {
            return Chunk::failed(
                ChunkError::Records(ImportError::Io {
                    file: Location::file(name),
                    source,
                }),
                total,
            );
        }
    };
    let mut chunk = Chunk {
        end,
        ..Chunk::default()
    };
    parse_rows(&bytes, name, spec, &mut chunk);
    chunk
}

/// The bytes of chunk `k` and the offset of its end.
fn chunk_bytes<'a>(
    input: Input<'a>,
    file: &mut Option<File>,
    data_start: u64,
    total: u64,
    k: u64,
) -> io::Result<(Cow<'a, [u8]>, u64)> {
    let a = data_start + k * CHUNK_BYTES;
    let b = (a + CHUNK_BYTES).min(total);
    match input {
        Input::Bytes(all) => {
            let line_start = |at: u64| -> u64 {
                if at <= data_start {
                    return data_start;
                }
                if at >= total {
                    return total;
                }
                let from = (at - 1) as usize;
                memchr::memchr(b'\n', &all[from..]).map_or(total, |i| (from + i + 1) as u64)
            };
            let (start, end) = (line_start(a), line_start(b));
            let slice = if start < end {
                &all[start as usize..end as usize]
            } else {
                &[][..]
            };
            Ok((Cow::Borrowed(slice), end.max(start)))
        }
        Input::File(path) => {
            let f = match file {
                Some(f) => f,
                None => file.insert(File::open(path)?),
            };
            // Read from one byte before the chunk (to see whether a line starts at
            // `a`) to a little past its end (to find the line end there).
            let from = if a > data_start { a - 1 } else { a };
            let mut buf = Vec::with_capacity((b - from) as usize + PAD_BYTES);
            f.seek(SeekFrom::Start(from))?;
            f.by_ref()
                .take(b - from + PAD_BYTES as u64)
                .read_to_end(&mut buf)?;
            let start = if a > data_start {
                match memchr::memchr(b'\n', &buf) {
                    Some(i) => i + 1,
                    None => buf.len(),
                }
            } else {
                0
            };
            let nominal_end = (b - from) as usize;
            if start >= nominal_end.min(buf.len()) {
                // No line starts inside this chunk's range.
                return Ok((Cow::Owned(Vec::new()), from + start as u64));
            }
            let end = if b >= total {
                buf.len()
            } else {
                let mut search = nominal_end.saturating_sub(1).max(start);
                loop {
                    if let Some(i) = memchr::memchr(b'\n', &buf[search.min(buf.len())..]) {
                        break search + i + 1;
                    }
                    let at_eof = from + buf.len() as u64 >= total;
                    if at_eof || buf.len() > nominal_end + MAX_LINE_BYTES + PAD_BYTES {
                        break buf.len();
                    }
                    search = buf.len();
                    f.by_ref().take(PAD_BYTES as u64).read_to_end(&mut buf)?;
                    if buf.len() == search {
                        break buf.len();
                    }
                }
            };
            let end = end.max(start);
            let end_offset = from + end as u64;
            buf.truncate(end);
            buf.drain(..start);
            Ok((Cow::Owned(buf), end_offset))
        }
    }
}

/// Parse the lines of `bytes` into `chunk`.
///
/// A line is first tried on [`plain_row`]; only when that gives up is it split into
/// fields and read cell by cell, which also finds what is wrong with it.
fn parse_rows(bytes: &[u8], name: &Path, spec: &RowSpec, chunk: &mut Chunk) {
    let mut records = Records::new(bytes, name, spec.delimiter);
    chunk.rows.reserve(bytes.len() / 32);
    let slots = Slots::of(spec);
    loop {
        match records.next_unsplit() {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                chunk.error = Some(ChunkError::Records(e));
                break;
            }
        }
        let line = records.line_no() as u32;
        if let Some(slots) = &slots
            && records.terminated()
            && let Some((time_s, values)) = plain_row(records.raw_line(), spec, slots)
        {
            chunk.rows.push(Row {
                line,
                time_s,
                values,
            });
            continue;
        }
        if let Err(e) = records.split() {
            chunk.error = Some(ChunkError::Records(e));
            break;
        }
        if !records.terminated() {
            chunk.unterminated = Some(line);
            break;
        }
        if records.len() != spec.fields {
            chunk.error = Some(ChunkError::FieldCount {
                line,
                found: records.len(),
            });
            break;
        }
        match parse_row(&records, spec) {
            Ok((time_s, values)) => chunk.rows.push(Row {
                line,
                time_s,
                values,
            }),
            Err((column, expected)) => {
                chunk.bad_count += 1;
                if chunk.bad.len() < BAD_KEPT {
                    chunk.bad.push(BadLocal {
                        line,
                        column,
                        expected,
                        found: String::from_utf8_lossy(records.field(column)).into_owned(),
                    });
                }
            }
        }
    }
    chunk.lines = records.line_no();
}

/// The time and values of the current record, or the first bad cell (column and
/// what it should hold).
#[inline]
pub(super) fn parse_row(
    r: &Records<&[u8]>,
    spec: &RowSpec,
) -> Result<(f64, [f64; 4]), (usize, &'static str)> {
    let t = spec.time;
    let cell = r.field(t.index);
    let time_s = match spec
        .time_parser
        .parse(cell, spec.decimal_comma, t.conversion)
    {
        Err(TimeError::Number(NumberError::Invalid))
            if quoted_decimal_comma(cell, spec.delimiter, spec.decimal_comma) =>
        {
            spec.time_parser.parse(cell, true, t.conversion)
        }
        other => other,
    }
    .map_err(|e| {
        let expected = match e {
            TimeError::Number(NumberError::NotFinite) => "a finite number",
            TimeError::Number(NumberError::Invalid) | TimeError::DateTime => {
                spec.time_parser.expected(spec.decimal_comma)
            }
        };
        (t.index, expected)
    })?;
    let mut values = [f64::NAN; 4];
    for (v, col) in values.iter_mut().zip(&spec.values) {
        if let Some(c) = col {
            *v = number(r.field(c.index), spec, c.conversion).map_err(|e| (c.index, e))?;
        }
    }
    Ok((time_s, values))
}

/// A cell as a number in base units, or what it should have held.
#[inline]
fn number(cell: &[u8], spec: &RowSpec, conversion: Conversion) -> Result<f64, &'static str> {
    let decimal_comma = spec.decimal_comma;
    match parse_cell(cell, spec.delimiter, decimal_comma) {
        Ok(x) => Ok(conversion.apply(x)),
        Err(NumberError::NotFinite) => Err("a finite number"),
        Err(NumberError::Invalid) if decimal_comma => Err("a number with a decimal comma"),
        Err(NumberError::Invalid) => Err("a number"),
    }
}

/// `e` with its line moved from chunk-relative to absolute (`base` lines before the
/// chunk).
pub(crate) fn shift_line(e: ImportError, base: u64) -> ImportError {
    let shift = |mut at: Location| {
        at.line = at.line.map(|l| l + base);
        at
    };
    match e {
        ImportError::Binary { at, what } => ImportError::Binary {
            at: shift(at),
            what,
        },
        ImportError::LineTooLong { at, limit } => ImportError::LineTooLong {
            at: shift(at),
            limit,
        },
        ImportError::UnterminatedQuote { at } => ImportError::UnterminatedQuote { at: shift(at) },
        other => other,
    }
}

/// Convenience for callers that name a file by path.
pub(crate) fn input_of(source: &super::LogSource) -> (Input<'_>, PathBuf) {
    match source {
        super::LogSource::File(p) => (Input::File(p), p.clone()),
        super::LogSource::Bytes { name, bytes } => (Input::Bytes(bytes), PathBuf::from(name)),
    }
}
