//! Where a model came from: input files and their SHA-256, split, training settings,
//! statistics, fogcal version and creation time.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::bounded;
use crate::calib::SplitStrategy;
use crate::rbf::TrainingRecord;

/// One file the model was made from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    /// What the file was used for, e.g. `modelling`, `verification`, `points`.
    pub role: String,
    /// The file name as the user gave it.
    pub name: String,
    /// SHA-256 of the file's bytes, 64 lowercase hexadecimal digits.
    pub sha256: String,
}

impl InputFile {
    /// Record `path` under `role`, hashing its content (read in blocks, so a large
    /// log needs no memory).
    pub fn hash(role: &str, path: &Path) -> io::Result<Self> {
        let mut file = File::open(path)?;
        let mut hasher = Sha256::new();
        let mut buf = vec![0u8; 64 * 1024];
        loop {
            let n = file.read(&mut buf)?;
            if n == 0 {
                break;
            }
            hasher.update(&buf[..n]);
        }
        Ok(Self {
            role: role.to_owned(),
            name: path.display().to_string(),
            sha256: hex(&hasher.finalize()),
        })
    }
}

/// Lowercase hexadecimal digits of `bytes`.
fn hex(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut s = String::with_capacity(2 * bytes.len());
    for &b in bytes {
        s.push(char::from(DIGITS[usize::from(b >> 4)]));
        s.push(char::from(DIGITS[usize::from(b & 0xf)]));
    }
    s
}

/// How the model was made. Spread and neuron count are in the
/// [`Network`](super::Network) itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The files the model was trained and verified on.
    #[serde(deserialize_with = "bounded::file_vec")]
    pub input_files: Vec<InputFile>,
    /// How the points were split into modelling and verification sets, when known.
    pub split: Option<SplitStrategy>,
    /// The training MSE goal, target units squared ((deg/s)²).
    pub goal: f64,
    /// Most neurons training was allowed (MATLAB's `MN`), when limited.
    pub max_neurons: Option<usize>,
    /// Number of training (modelling) samples.
    pub samples: usize,
    /// Mean squared error of the network over the training set, (deg/s)².
    pub train_mse: f64,
    /// Error statistics before and after compensation (the fit report's figures),
    /// free-form; `null` when none were recorded.
    pub statistics: serde_json::Value,
    /// The fogcal version that made the model.
    pub fogcal_version: String,
    /// When the model was made, UTC, RFC 3339 (`2025-03-01T12:00:00Z`).
    pub created: String,
    /// Where the temperature the model learned on came from (absent in older files):
    /// `fogcal apply` reads its logs the same way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature: Option<TemperatureInput>,
    /// The gyro's serial number (`fit --serial`), carried into every firmware export
    /// and calibration record; absent when none was given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub serial: Option<String>,
}

/// Which temperature a model's input T is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TemperatureKind {
    /// The gyro's own sensor, a column of the turntable log.
    Gyro,
    /// The thermal chamber's (thermostat's) log.
    Chamber,
}

impl TemperatureKind {
    /// `gyro` or `chamber`, as on the command line and in files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Gyro => "gyro",
            Self::Chamber => "chamber",
        }
    }
}

/// The temperature source and column a model learned on.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemperatureInput {
    /// `gyro` or `chamber`.
    pub source: TemperatureKind,
    /// The column's header in that log.
    pub column: String,
}

impl Provenance {
    /// The provenance of a trained network (its goal, neuron limit, sample count and
    /// training MSE) made from `input_files`, stamped like [`new`](Self::new).
    pub fn of_fit(input_files: Vec<InputFile>, training: &TrainingRecord) -> Self {
        Self {
            max_neurons: Some(training.max_neurons),
            ..Self::new(
                input_files,
                training.goal,
                training.samples,
                training.train_mse,
            )
        }
    }

    /// Provenance stamped with this fogcal's version and the current UTC time, no
    /// split and no statistics.
    pub fn new(input_files: Vec<InputFile>, goal: f64, samples: usize, train_mse: f64) -> Self {
        Self {
            input_files,
            split: None,
            goal,
            max_neurons: None,
            samples,
            train_mse,
            statistics: serde_json::Value::Null,
            fogcal_version: env!("CARGO_PKG_VERSION").to_owned(),
            created: utc_rfc3339(SystemTime::now()),
            temperature: None,
            serial: None,
        }
    }
}

/// `t` as an RFC 3339 UTC time stamp with whole seconds, `YYYY-MM-DDThh:mm:ssZ`
/// (times before 1970 are written as 1970-01-01T00:00:00Z).
pub fn utc_rfc3339(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let days = i64::try_from(secs / 86_400).unwrap_or(i64::MAX / 2);
    let rem = secs % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Proleptic Gregorian (year, month, day) of the day `z` days after 1970-01-01
/// (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms", `civil_from_days`).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    // d is in 1..=31 and m in 1..=12 by construction, so the casts are exact.
    (y, m as u32, d as u32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn time_stamps_are_utc_calendar_dates() {
        let at = |s: u64| utc_rfc3339(UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 (a leap day of a century leap year) 13:14:15 is
        // 11 016 days and 47 655 s after the epoch.
        assert_eq!(at(11_016 * 86_400 + 47_655), "2000-02-29T13:14:15Z");
        // 2100 is not a leap year: 1 March (47 541 days) follows 28 February.
        assert_eq!(at(47_540 * 86_400), "2100-02-28T00:00:00Z");
        assert_eq!(at(47_541 * 86_400), "2100-03-01T00:00:00Z");
    }

    #[test]
    fn hashes_a_file_to_the_published_sha256_of_abc() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("abc.csv");
        std::fs::write(&p, b"abc").unwrap();
        let f = InputFile::hash("points", &p).unwrap();
        // FIPS 180-2, appendix B.1.
        assert_eq!(
            f.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(f.role, "points");
    }
}
