//! A production-line batch: `fogcal run` of 100 jobs the size of the bundled session
//! (135 modelling and 162 verification points, `--spread auto --goal auto`), on every
//! core, from the first job to the last summary row. Target: at most 40 s on 2 cores.
//!
//! `cargo bench --no-default-features --bench batch`
//! (`FOGCAL_BATCH_JOBS=N` runs N jobs instead of 100.)

// Benchmark code: a failed setup step should stop the run with its message.
#![allow(clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use fogcal::fsio::Overwrite;
use fogcal::report::Setting;
use fogcal::session::batch::run_jobs;
use fogcal::session::{JobFile, RunInputs, RunKind, Settings};

fn jobs() -> usize {
    std::env::var("FOGCAL_BATCH_JOBS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100)
}

/// Write `n` job files on the sample session into `dir`, each with its own output
/// folder.
fn write_jobs(dir: &Path, n: usize) -> Vec<PathBuf> {
    let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("sample_data");
    let run = |r: RunKind| RunInputs {
        turntable: Some(sample.join(format!("{}_turntable.csv", r.as_str()))),
        thermostat: Some(sample.join(format!("{}_thermostat.csv", r.as_str()))),
        ..RunInputs::default()
    };
    let mut settings = Settings::default();
    settings.model.spread = Setting::Auto;
    settings.model.goal = Setting::Auto;
    (0..n)
        .map(|i| {
            let mut job = JobFile::new(
                run(RunKind::Modelling),
                run(RunKind::Verification),
                settings.clone(),
            );
            job.gyro.serial = format!("SN {i:04}");
            job.outputs.dir = dir.join(format!("out{i:04}"));
            let path = dir.join(format!("job{i:04}.toml"));
            job.save(&path, Overwrite::Refuse)
                .expect("write a job file");
            path
        })
        .collect()
}

fn batch(c: &mut Criterion) {
    let n = jobs();
    let threads = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let mut group = c.benchmark_group("batch");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(1));
    group.warm_up_time(Duration::from_millis(1));
    group.bench_function(format!("run_{n}_auto_jobs_on_{threads}_threads"), |b| {
        b.iter_batched(
            || {
                let dir = tempfile::tempdir().expect("a temporary folder");
                let paths = write_jobs(dir.path(), n);
                (dir, paths)
            },
            |(dir, paths)| {
                let rows = run_jobs(&paths, threads, Overwrite::Refuse, &|_| {});
                assert!(rows.iter().all(|r| r.result.is_ok()), "every job succeeds");
                dir
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

criterion_group!(benches, batch);
criterion_main!(benches);
