//! Import and plateau extraction of a 1,000,000-row turntable log (the simulator's
//! modelling run repeated, 20 Hz with soak gaps), throughput in rows/s. Rows are parsed
//! in parallel chunks on every core.
//!
//! `cargo bench --no-default-features --bench import -- --warm-up-time 1 --measurement-time 3`
//!
//! With `FOGCAL_BENCH_LOG=path` the same extraction also runs on that file, reported
//! as `import_big/file_to_points` with its time per run and throughput in bytes/s, to
//! compare with `polars.read_csv` reading the same file on the same machine:
//!
//! `FOGCAL_BENCH_LOG=t10m.csv cargo bench --no-default-features --bench import -- --warm-up-time 1 --measurement-time 5`
//!
//! Reference figure: on the 10 M-row, 5-column, 465 MB log `t10m.csv` (the simulator's
//! turntable log), `df = polars.read_csv(path)` with polars 2.2.0 under Python 3,
//! timed with `time.perf_counter()` around the call, warm page cache, best of 3 runs
//! (0.69, 0.63, 0.56 s): **0.56 s**, on the 2-core development VM on 2026-12-17
//! 08:10 UTC, 1-minute load 1.2-1.4. In the same session this benchmark gave
//! 431 ms (424-439 ms, 1.0 GiB/s) and `fogcal points` on the file 0.45 s best of 5.
//! fogcal's figure covers more work: the checks of every row and the plateau
//! detection.

// Benchmark code: a failed setup step should stop the run with its message.
#![allow(clippy::expect_used)]

use std::hint::black_box;
use std::io::{BufWriter, Write};
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fogcal::import::{ImportSettings, LogSource};
use fogcal::points::{ExtractInput, PlateauParams, extract_points};
use fogcal::progress::CancelToken;
use fogcal::sim::{ExperimentPlan, GyroModel, benchmark_turntable_rows, write_turntable_log};

/// Rows in the benchmark log.
const ROWS: u64 = 1_000_000;

/// Write the benchmark log to `path`.
fn write_log(path: &Path) -> std::io::Result<()> {
    let rows = benchmark_turntable_rows(&GyroModel::default(), &ExperimentPlan::paper(), 1, ROWS)
        .map_err(std::io::Error::other)?;
    let mut w = BufWriter::new(std::fs::File::create(path)?);
    let n = write_turntable_log(&mut w, rows)?;
    assert_eq!(n, ROWS);
    w.flush()
}

fn extract(source: &LogSource) -> usize {
    let x = extract_points(
        &ExtractInput {
            turntable: source,
            thermostat: None,
            settings: &ImportSettings::default(),
        },
        PlateauParams::default(),
        &mut |_| {},
        &CancelToken::new(),
    )
    .expect("the benchmark log imports");
    assert_eq!(x.summary.import.rows, ROWS);
    x.points.len()
}

fn import(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join("turntable_1M.csv");
    write_log(&path).expect("the benchmark log is written");
    let bytes = std::fs::read(&path).expect("the benchmark log reads back");
    let mut group = c.benchmark_group("import");
    group.throughput(Throughput::Elements(ROWS));
    group.sample_size(10);
    let file = LogSource::file(&path);
    group.bench_function("file_1M_rows_to_points", |b| {
        b.iter(|| black_box(extract(&file)))
    });
    let memory = LogSource::bytes("turntable_1M.csv", bytes);
    group.bench_function("memory_1M_rows_to_points", |b| {
        b.iter(|| black_box(extract(&memory)))
    });
    group.finish();
    if let Ok(path) = std::env::var("FOGCAL_BENCH_LOG") {
        let big = LogSource::file(&path);
        let bytes = std::fs::metadata(&path).expect("the big log exists").len();
        let mut group = c.benchmark_group("import_big");
        group.throughput(Throughput::Bytes(bytes));
        group.sample_size(10);
        group.bench_function("file_to_points", |b| {
            b.iter(|| black_box(extract_any(&big)))
        });
        group.finish();
    }
}

fn extract_any(source: &LogSource) -> usize {
    extract_points(
        &ExtractInput {
            turntable: source,
            thermostat: None,
            settings: &ImportSettings::default(),
        },
        PlateauParams::default(),
        &mut |_| {},
        &CancelToken::new(),
    )
    .expect("the benchmark log imports")
    .points
    .len()
}

criterion_group!(benches, import);
criterion_main!(benches);
