//! Thermostat (climatic chamber) logs: time and chamber temperature at about 1 Hz,
//! read whole (a day's log is a few hundred kB) and interpolated in time.

use std::path::{Path, PathBuf};

use super::dialect::Dialect;
use super::error::{ImportError, Role, Span};
use super::roles::{Want, resolve};
use super::source::{LogSource, OpenLog};

/// Which columns of a thermostat log to use; `None` guesses from the header (the
/// set-point column is recognised and ignored).
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThermostatMapping {
    /// Header of the time column, s.
    pub time: Option<String>,
    /// Header of the measured chamber temperature column, °C.
    pub temp: Option<String>,
}

/// A thermostat log: chamber temperature against time, on the turntable log's clock.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermostatLog {
    /// The file, as named in messages.
    pub file: PathBuf,
    /// How the file was written.
    pub dialect: Dialect,
    /// The header of the time column used.
    pub time_column: String,
    /// The header of the temperature column used.
    pub temp_column: String,
    times_s: Vec<f64>,
    temps_c: Vec<f64>,
}

impl ThermostatLog {
    /// Chamber temperature at `t_s`, °C, linearly interpolated between the samples
    /// around it; `None` outside [`span`](Self::span). At a repeated time stamp the
    /// later sample wins.
    pub fn temp_at(&self, t_s: f64) -> Option<f64> {
        let i = self.times_s.partition_point(|&x| x < t_s);
        self.interpolate(i, t_s)
    }

    /// `T(t)` given `i`, the first index with `times[i] >= t`.
    #[inline]
    fn interpolate(&self, i: usize, t_s: f64) -> Option<f64> {
        let t1 = *self.times_s.get(i)?;
        if t1 == t_s {
            // The last of equal time stamps.
            let j = i + self.times_s[i..].partition_point(|&x| x == t_s) - 1;
            return Some(self.temps_c[j]);
        }
        if i == 0 {
            return None;
        }
        let (t0, y0, y1) = (self.times_s[i - 1], self.temps_c[i - 1], self.temps_c[i]);
        Some(y0 + (y1 - y0) * (t_s - t0) / (t1 - t0))
    }

    /// First and last time stamps, s.
    pub fn span(&self) -> Span {
        // A log always has at least one sample: reading rejects a header-only file.
        Span {
            start_s: self.times_s.first().copied().unwrap_or(f64::NAN),
            end_s: self.times_s.last().copied().unwrap_or(f64::NAN),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// Whether the log has no samples (never true for a log that was read).
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }

    /// Time stamps, s, never decreasing.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// Chamber temperatures, °C, one per time stamp.
    pub fn temps_c(&self) -> &[f64] {
        &self.temps_c
    }
}

/// Interpolation along a thermostat log for time stamps that never decrease (the
/// turntable log's), advancing a cursor instead of searching.
pub(crate) struct Cursor<'a> {
    log: &'a ThermostatLog,
    i: usize,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(log: &'a ThermostatLog) -> Self {
        Self { log, i: 0 }
    }

    /// Same as [`ThermostatLog::temp_at`] when called with non-decreasing times.
    #[inline]
    pub(crate) fn temp_at(&mut self, t_s: f64) -> Option<f64> {
        let times = &self.log.times_s;
        if self.i > 0 && times[self.i - 1] >= t_s {
            return self.log.temp_at(t_s);
        }
        while self.i < times.len() && times[self.i] < t_s {
            self.i += 1;
        }
        self.log.interpolate(self.i, t_s)
    }
}

/// Read a thermostat log from a file.
pub fn read_thermostat(
    path: &Path,
    mapping: &ThermostatMapping,
) -> Result<ThermostatLog, ImportError> {
    read_thermostat_from(&LogSource::file(path), mapping)
}

/// Read a thermostat log from a file or from bytes in memory.
pub fn read_thermostat_from(
    source: &LogSource,
    mapping: &ThermostatMapping,
) -> Result<ThermostatLog, ImportError> {
    let mut log = OpenLog::open(source)?;
    let wants = [
        Want {
            role: Role::ThermoTime,
            explicit: mapping.time.as_deref(),
            required: true,
        },
        Want {
            role: Role::ThermoTemp,
            explicit: mapping.temp.as_deref(),
            required: true,
        },
    ];
    let found = resolve(&log.headers, &wants, &log.header_at())?;
    let [Some(time), Some(temp)] = found[..] else {
        // `resolve` returns a column for every required role or an error.
        return Err(ImportError::MissingColumn {
            at: log.header_at(),
            role: Role::ThermoTemp,
            available: String::new(),
        });
    };
    let (mut times_s, mut temps_c) = (Vec::new(), Vec::new());
    let mut previous: Option<(f64, u64)> = None;
    while log.next_row()? {
        let t = log.number(time)?;
        if let Some((t0, line0)) = previous
            && t < t0
        {
            return Err(ImportError::TimeBackwards {
                at: log.cell_at(time.index),
                found_s: t,
                previous_s: t0,
                previous_line: line0,
            });
        }
        previous = Some((t, log.records.line_no()));
        times_s.push(t);
        temps_c.push(log.number(temp)?);
    }
    if times_s.is_empty() {
        return Err(log.header_only());
    }
    Ok(ThermostatLog {
        file: log.name.clone(),
        dialect: log.dialect,
        time_column: log.headers[time.index].raw.clone(),
        temp_column: log.headers[temp.index].raw.clone(),
        times_s,
        temps_c,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(text: &'static str) -> Result<ThermostatLog, ImportError> {
        read_thermostat_from(
            &LogSource::bytes("chamber.csv", text.as_bytes()),
            &ThermostatMapping::default(),
        )
    }

    #[test]
    fn ignores_the_set_point_and_interpolates_the_chamber_temperature() {
        let t =
            log("time [s],setpoint [°C],T_chamber [°C]\n0,20,18\n10,20,19\n20,20,19.5\n").unwrap();
        assert_eq!(t.temp_column, "T_chamber [°C]");
        assert_eq!(t.temp_at(0.0), Some(18.0));
        assert!((t.temp_at(2.5).unwrap() - 18.25).abs() < 1e-12);
        assert!((t.temp_at(15.0).unwrap() - 19.25).abs() < 1e-12);
        assert_eq!(t.temp_at(20.0), Some(19.5));
        assert_eq!(t.temp_at(20.5), None);
        assert_eq!(t.temp_at(-0.1), None);
        assert_eq!(
            t.span(),
            Span {
                start_s: 0.0,
                end_s: 20.0
            }
        );
    }

    #[test]
    fn the_cursor_agrees_with_the_search_at_every_time() {
        let t = log("t;T\n0;1\n1;2\n1;5\n3;4\n").unwrap();
        let mut c = Cursor::new(&t);
        for k in -2..=40 {
            let ts = f64::from(k) * 0.1;
            assert_eq!(c.temp_at(ts), t.temp_at(ts), "t = {ts}");
        }
        assert_eq!(t.temp_at(1.0), Some(5.0));
    }

    #[test]
    fn recognises_other_lab_names_for_the_chamber_temperature() {
        // (header, column of the chamber temperature); time is the first column.
        let cases = [
            ("Zeit (s);Kammer Temp (°C)", 1),
            ("Time;chamber temp", 1),
            ("t;T", 1),
            ("time;temperature;set temp", 1),
            ("Zeit;Sollwert;Kammer", 2),
            ("time;SP;PV", 2),
        ];
        for (head, col) in cases {
            let n = head.split(';').count();
            let row = |t: u32, temp: u32| {
                let mut cells = vec!["7".to_owned(); n];
                cells[0] = t.to_string();
                cells[col] = temp.to_string();
                cells.join(";")
            };
            let text = format!("{head}\n{}\n{}\n", row(0, 20), row(1, 21));
            let source = LogSource::bytes("c.csv", text.into_bytes());
            let t = read_thermostat_from(&source, &ThermostatMapping::default()).unwrap();
            assert_eq!(t.temp_at(0.5), Some(20.5), "{head}");
        }
    }

    #[test]
    fn rejects_time_going_backwards_in_a_thermostat_log() {
        let err = log("time,T\n0,20\n5,20\n4,20\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "chamber.csv:4, column 'time': time goes backwards: 4 s after 5 s on line 3; \
             expected time stamps that never decrease"
        );
    }
}
