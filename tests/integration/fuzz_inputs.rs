//! Fuzzing the readers of untrusted files: the turntable and thermostat importers (also
//! behind `sep=` lines, units rows, BOMs and Latin-1 headers, with every header-rows
//! and unit setting) and
//! the model-file loader get arbitrary bytes and mutated real files. Every input must
//! end in `Ok` or an error, never a panic, and reading must stay bounded (the
//! importers' memory is a read buffer plus the chunks in flight; a line longer than
//! 1 MiB is refused).
//!
//! In CI a few hundred cases run. For a long run outside CI:
//! `PROPTEST_CASES=1000000 cargo test --release --test integration fuzz_inputs`.

use std::sync::OnceLock;

use fogcal::import::{ImportSettings, LogSource, read_thermostat_from, stream_turntable};
use fogcal::model_file::{CalibrationModel, Target};
use fogcal::progress::CancelToken;
use fogcal::rbf::InputMode;
use proptest::prelude::*;

use crate::model_support;

/// Cases per property: `PROPTEST_CASES`, else a CI-sized default.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200)
}

/// The start of the bundled sample logs (a few hundred rows each).
fn sample(name: &str) -> Vec<u8> {
    let path = std::path::Path::new(crate::common::SAMPLE).join(name);
    let bytes = std::fs::read(path).unwrap();
    let end = bytes[..bytes.len().min(12_000)]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(bytes.len(), |i| i + 1);
    bytes[..end].to_vec()
}

fn turntable_sample() -> &'static [u8] {
    static S: OnceLock<Vec<u8>> = OnceLock::new();
    S.get_or_init(|| sample("modelling_turntable.csv"))
}

fn thermostat_sample() -> &'static [u8] {
    static S: OnceLock<Vec<u8>> = OnceLock::new();
    S.get_or_init(|| sample("modelling_thermostat.csv"))
}

fn model_sample() -> &'static [u8] {
    static S: OnceLock<Vec<u8>> = OnceLock::new();
    S.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let model = model_support::trained(Target::Error, InputMode::Raw);
        let path = model_support::save(&model, dir.path(), "m.json");
        std::fs::read(path).unwrap()
    })
}

/// One edit of a file.
#[derive(Clone, Debug)]
enum Edit {
    /// Set the byte at a position (modulo the length).
    Set(usize, u8),
    /// Insert bytes at a position.
    Insert(usize, Vec<u8>),
    /// Remove a range.
    Remove(usize, usize),
    /// Cut the file at a position.
    Truncate(usize),
    /// Copy a range to another position (duplicated lines, repeated fields).
    Splice(usize, usize, usize),
}

/// Bytes that matter to the parsers more than others.
fn interesting_byte() -> impl Strategy<Value = u8> {
    prop_oneof![
        Just(b','),
        Just(b';'),
        Just(b'\t'),
        Just(b'\n'),
        Just(b'\r'),
        Just(b'"'),
        Just(b'#'),
        Just(b'.'),
        Just(b'-'),
        Just(b'e'),
        Just(0u8),
        Just(0xFFu8),
        any::<u8>(),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), interesting_byte()).prop_map(|(i, b)| Edit::Set(i, b)),
        (
            any::<usize>(),
            proptest::collection::vec(interesting_byte(), 1..8)
        )
            .prop_map(|(i, b)| Edit::Insert(i, b)),
        (any::<usize>(), 1usize..64).prop_map(|(i, n)| Edit::Remove(i, n)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 1usize..200, any::<usize>()).prop_map(|(a, n, b)| Edit::Splice(a, n, b)),
    ]
}

fn mutate(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let len = bytes.len().max(1);
        match e {
            Edit::Set(i, b) => {
                if !bytes.is_empty() {
                    bytes[i % len] = *b;
                }
            }
            Edit::Insert(i, b) => {
                let at = i % (bytes.len() + 1);
                bytes.splice(at..at, b.iter().copied());
            }
            Edit::Remove(i, n) => {
                let at = i % len;
                let end = (at + n).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            Edit::Truncate(i) => bytes.truncate(i % (bytes.len() + 1)),
            Edit::Splice(a, n, b) => {
                let from = a % len;
                let to = (from + n).min(bytes.len());
                let piece = bytes[from.min(to)..to].to_vec();
                let at = b % (bytes.len() + 1);
                bytes.splice(at..at, piece);
            }
        }
    }
    bytes
}

/// Import `bytes` as a turntable log (alone, and with `thermostat` bytes as its
/// thermostat log): any result but a panic is fine; the samples passed on are at most
/// one per line.
fn import_turntable(bytes: &[u8], thermostat: Option<&[u8]>, settings: &ImportSettings) {
    let th = thermostat.and_then(|b| {
        read_thermostat_from(&LogSource::bytes("chamber.csv", b.to_vec()), settings).ok()
    });
    let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
    let mut n = 0usize;
    let result = stream_turntable(
        &LogSource::bytes("table.csv", bytes.to_vec()),
        settings,
        th.as_ref(),
        &mut |_| {},
        &CancelToken::new(),
        &mut |s| {
            n += 1;
            assert!(s.time_s.is_finite() && s.voltage_v.is_finite() && s.temp_c.is_finite());
        },
    );
    assert!(n <= lines, "{n} samples from {lines} lines");
    if let Ok(summary) = result {
        assert_eq!(summary.rows as usize, n);
    }
}

fn settings_variants() -> impl Strategy<Value = ImportSettings> {
    (
        any::<bool>(),
        0u8..3,
        0u8..3,
        (0usize..4, 0u8..4, any::<bool>()),
    )
        .prop_map(|(skip, temp, time, (rows, unit, lenient))| ImportSettings {
            skip_bad_rows: skip,
            header_rows: (rows > 0).then_some(rows),
            temp_unit: ["C", "K", "F"]
                .get(usize::from(unit))
                .map(|u| u.parse().unwrap()),
            thermo_time_unit: ["s", "ms", "us"]
                .get(usize::from(unit))
                .map(|u| u.parse().unwrap()),
            max_bad_rows_pct: if lenient { 100.0 } else { 1.0 },
            temp_source: ["auto", "gyro", "chamber"][temp as usize].parse().unwrap(),
            time_format: ["auto", "seconds", "iso8601"][time as usize]
                .parse()
                .unwrap(),
            ..ImportSettings::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_bytes_never_panic_any_reader(
        bytes in proptest::collection::vec(any::<u8>(), 0..2048),
        settings in settings_variants(),
    ) {
        import_turntable(&bytes, None, &settings);
        let _ = read_thermostat_from(&LogSource::bytes("chamber.csv", bytes.clone()), &settings);
        let _ = CalibrationModel::from_json(&bytes, std::path::Path::new("m.json"));
    }

    #[test]
    fn mutated_turntable_and_thermostat_logs_never_panic(
        edits in proptest::collection::vec(edit(), 1..6),
        th_edits in proptest::collection::vec(edit(), 0..3),
        settings in settings_variants(),
    ) {
        let t = mutate(turntable_sample().to_vec(), &edits);
        let th = mutate(thermostat_sample().to_vec(), &th_edits);
        import_turntable(&t, Some(&th), &settings);
        let _ = read_thermostat_from(&LogSource::bytes("chamber.csv", th), &settings);
    }

    #[test]
    fn quoted_cells_with_commas_and_points_never_panic(
        every in 1usize..5,
        cell in "[-+0-9.,eEdD ]{0,12}",
        edits in proptest::collection::vec(edit(), 0..3),
        settings in settings_variants(),
    ) {
        // Every `every`-th row's cells quoted, the third one replaced by `cell`.
        let text = String::from_utf8_lossy(turntable_sample()).into_owned();
        let mut t = String::new();
        for (k, line) in text.lines().enumerate() {
            if k > 0 && k % every == 0 {
                let mut cells: Vec<String> =
                    line.split(',').map(|c| format!("\"{}\"", c.replace('.', ","))).collect();
                if let Some(c) = cells.get_mut(2) {
                    *c = format!("\"{cell}\"");
                }
                t.push_str(&cells.join(","));
            } else {
                t.push_str(line);
            }
            t.push('\n');
        }
        let t = mutate(t.into_bytes(), &edits);
        import_turntable(&t, Some(thermostat_sample()), &settings);
        let _ = read_thermostat_from(&LogSource::bytes("chamber.csv", t), &settings);
    }

    #[test]
    fn logs_with_front_matter_units_rows_and_other_encodings_never_panic(
        front in 0usize..6,
        units in proptest::collection::vec(0usize..8, 0..7),
        latin1 in any::<bool>(),
        edits in proptest::collection::vec(edit(), 0..3),
        settings in settings_variants(),
    ) {
        let fronts: [&[u8]; 6] = [b"", b"sep=,\n", b"sep=;\r\n", b"\xEF\xBB\xBF", b"\xFF\xFE", b"\"sep=\t\"\n"];
        let words = ["s", "rad/s", "degF", "µs", "", "-", "V", "x"];
        let sample = turntable_sample();
        let header_end = sample.iter().position(|&b| b == b'\n').map_or(sample.len(), |i| i + 1);
        let mut t = fronts[front].to_vec();
        let header = &sample[..header_end];
        if latin1 {
            // The header's UTF-8 `°` (C2 B0) as Latin-1's single byte B0.
            t.extend(header.iter().copied().filter(|&b| b != 0xC2));
        } else {
            t.extend_from_slice(header);
        }
        if !units.is_empty() {
            let row: Vec<&str> = units.iter().map(|&k| words[k]).collect();
            t.extend_from_slice(row.join(",").as_bytes());
            t.push(b'\n');
        }
        t.extend_from_slice(&sample[header_end..]);
        let t = mutate(t, &edits);
        import_turntable(&t, None, &settings);
        let _ = read_thermostat_from(&LogSource::bytes("chamber.csv", t), &settings);
    }

    #[test]
    fn mutated_model_files_never_panic_the_loader(
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let bytes = mutate(model_sample().to_vec(), &edits);
        let _ = CalibrationModel::from_json(&bytes, std::path::Path::new("m.json"));
    }
}
