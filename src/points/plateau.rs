//! Segmenting a turntable log into rate plateaus, one sample at a time.
//!
//! With a command column a plateau starts only once the measured table rate has
//! reached the commanded rate (|ω − ω_cmd| ≤ `rate_tol_dps`): the command steps, but
//! the table ramps at finite acceleration, for many seconds between ±300 deg/s. It
//! ends when the command changes or the rate leaves the tolerance. Without a command
//! column a plateau is a run of samples within `rate_tol_dps` of the run's mean.
//! Either way a gap in the time stamps longer than `max_gap_s` (the table idle while
//! the chamber soaks) ends it, so the same rate at another temperature is another
//! plateau. A gap inside one commanded step (the same command on both sides, the
//! temperature within `temp_tol_c`) is a hole in logging, not a new plateau: the
//! step still gives one point, from the longer side of the gap. The first `settle_s`
//! of each plateau (and of the side after a gap) are dropped; what remains must last
//! `min_dwell_s` to become a [`CalibrationPoint`].

use serde::{Deserialize, Serialize};

use crate::import::TurntableSample;

use super::CalibrationPoint;
use super::accumulator::{PlateauStats, Welford};

/// Plateau-detection settings, unchecked; [`check`](Self::check) validates them. The
/// one settings type of plateau detection: the CLI flags, the workbench and job
/// files read and write it.
///
/// Defaults: `settle_s` 1 s, `min_dwell_s` 2 s, `rate_tol_dps` 0.5 deg/s,
/// `temp_tol_c` 0.5 °C, `max_gap_s` 1 s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlateauOptions {
    /// Time dropped at the start of each plateau while the table settles, s (≥ 0).
    pub settle_s: f64,
    /// Shortest averaged part (after settling) that makes a point, s (≥ 0).
    pub min_dwell_s: f64,
    /// How far the measured rate may be from the commanded rate (or, without a
    /// command column, from the plateau's mean) and still be on the plateau, deg/s (> 0).
    pub rate_tol_dps: f64,
    /// Largest temperature excursion (max − min) of a plateau still flagged stable, °C (≥ 0).
    pub temp_tol_c: f64,
    /// Longest step between time stamps inside one plateau, s (> 0); a longer gap ends it.
    pub max_gap_s: f64,
}

impl Default for PlateauOptions {
    fn default() -> Self {
        Self {
            settle_s: 1.0,
            min_dwell_s: 2.0,
            rate_tol_dps: 0.5,
            temp_tol_c: 0.5,
            max_gap_s: 1.0,
        }
    }
}

/// A plateau setting that is out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("plateau option {name} = {value}: expected {expected}")]
pub struct PlateauOptionsError {
    /// The option's name (as the CLI flag spells it, without dashes).
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

impl PlateauOptions {
    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// Time dropped at the start of each plateau while the table settles, s (≥ 0).
    pub fn settle_s(mut self, settle_s: f64) -> Self {
        self.settle_s = settle_s;
        self
    }

    /// Shortest averaged part (after settling) that makes a point, s (≥ 0).
    pub fn min_dwell_s(mut self, min_dwell_s: f64) -> Self {
        self.min_dwell_s = min_dwell_s;
        self
    }

    /// How far the measured rate may be from the commanded rate (or, without a command
    /// column, from the plateau's mean) and still be on the plateau, deg/s (> 0).
    pub fn rate_tol_dps(mut self, rate_tol_dps: f64) -> Self {
        self.rate_tol_dps = rate_tol_dps;
        self
    }

    /// Largest temperature excursion (max − min) of a plateau still flagged stable, °C (≥ 0).
    pub fn temp_tol_c(mut self, temp_tol_c: f64) -> Self {
        self.temp_tol_c = temp_tol_c;
        self
    }

    /// Longest step between time stamps inside one plateau, s (> 0); a longer gap ends it.
    pub fn max_gap_s(mut self, max_gap_s: f64) -> Self {
        self.max_gap_s = max_gap_s;
        self
    }

    /// Validate the settings.
    pub fn check(self) -> Result<PlateauParams, PlateauOptionsError> {
        let need = |name, value: f64, positive: bool| {
            let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
            if ok {
                Ok(())
            } else {
                Err(PlateauOptionsError {
                    name,
                    value,
                    expected: if positive {
                        "a finite number > 0"
                    } else {
                        "a finite number ≥ 0"
                    },
                })
            }
        };
        need("settle-s", self.settle_s, false)?;
        need("min-dwell-s", self.min_dwell_s, false)?;
        need("rate-tol-dps", self.rate_tol_dps, true)?;
        need("temp-tol-c", self.temp_tol_c, false)?;
        need("max-gap-s", self.max_gap_s, true)?;
        Ok(PlateauParams(self))
    }
}

/// Checked plateau settings (see [`PlateauOptions`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateauParams(PlateauOptions);

impl Default for PlateauParams {
    /// The default options, which are valid.
    fn default() -> Self {
        Self(PlateauOptions::default())
    }
}

impl PlateauParams {
    /// Settle time dropped at the start of each plateau, s.
    pub fn settle_s(&self) -> f64 {
        self.0.settle_s
    }
    /// Minimum averaged dwell, s.
    pub fn min_dwell_s(&self) -> f64 {
        self.0.min_dwell_s
    }
    /// Rate tolerance, deg/s.
    pub fn rate_tol_dps(&self) -> f64 {
        self.0.rate_tol_dps
    }
    /// Temperature-stability tolerance, °C.
    pub fn temp_tol_c(&self) -> f64 {
        self.0.temp_tol_c
    }
    /// Largest time step inside a plateau, s.
    pub fn max_gap_s(&self) -> f64 {
        self.0.max_gap_s
    }
}

/// Where the detector is within the current step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// The table has not reached the commanded rate (or no run has started).
    Approaching,
    /// On the plateau since `since_s`; samples count once `settle_s` has passed.
    Steady { since_s: f64 },
}

/// A streaming plateau detector: feed samples in time order with
/// [`push`](Self::push), then call [`finish`](Self::finish).
#[derive(Clone, Debug)]
pub struct PlateauDetector {
    params: PlateauParams,
    command_dps: Option<f64>,
    phase: Phase,
    /// Mean of the current run's measured rate (used without a command column).
    run: Welford,
    stats: PlateauStats,
    /// The averaged part before a gap inside the current commanded step.
    held: Option<PlateauStats>,
    last_time_s: Option<f64>,
    last_temp_c: f64,
    plateaus: u64,
    gaps_bridged: u64,
    rejected_short: u64,
}

impl PlateauDetector {
    /// A detector with the given settings.
    pub fn new(params: PlateauParams) -> Self {
        Self {
            params,
            command_dps: None,
            phase: Phase::Approaching,
            run: Welford::default(),
            stats: PlateauStats::default(),
            held: None,
            last_time_s: None,
            last_temp_c: f64::NAN,
            plateaus: 0,
            gaps_bridged: 0,
            rejected_short: 0,
        }
    }

    /// Feed the next sample; returns the plateau this sample ended, if any.
    #[inline]
    pub fn push(&mut self, s: &TurntableSample) -> Option<CalibrationPoint> {
        let tol = self.params.rate_tol_dps();
        let mut done = None;
        if self
            .last_time_s
            .is_some_and(|t0| s.time_s - t0 > self.params.max_gap_s())
        {
            let same_step = s.command_dps.is_some()
                && s.command_dps == self.command_dps
                && (s.temp_c - self.last_temp_c).abs() <= self.params.temp_tol_c();
            if same_step {
                self.hold();
            } else {
                done = self.close();
            }
            self.phase = Phase::Approaching;
        }
        self.last_time_s = Some(s.time_s);
        self.last_temp_c = s.temp_c;
        if let Some(cmd) = s.command_dps {
            if self.command_dps != Some(cmd) {
                done = done.or(self.close());
                self.command_dps = Some(cmd);
                self.phase = Phase::Approaching;
            }
            let on_rate = (s.rate_dps - cmd).abs() <= tol;
            match (self.phase, on_rate) {
                (Phase::Approaching, true) => self.phase = Phase::Steady { since_s: s.time_s },
                (Phase::Steady { .. }, false) => {
                    done = done.or(self.close());
                    self.phase = Phase::Approaching;
                }
                _ => {}
            }
        } else {
            if self.command_dps.is_some() {
                done = done.or(self.close());
                self.command_dps = None;
                self.phase = Phase::Approaching;
            }
            let on_rate = (s.rate_dps - self.run.mean()).abs() <= tol;
            if self.phase == Phase::Approaching || !on_rate {
                done = done.or(self.close());
                self.phase = Phase::Steady { since_s: s.time_s };
                self.run = Welford::default();
            }
            self.run.add(s.rate_dps);
        }
        if let Phase::Steady { since_s } = self.phase
            && s.time_s - since_s >= self.params.settle_s()
        {
            self.stats.add(s);
        }
        done
    }

    /// End of the log: returns the last plateau, if it qualifies.
    pub fn finish(&mut self) -> Option<CalibrationPoint> {
        let done = self.close();
        self.phase = Phase::Approaching;
        self.last_time_s = None;
        done
    }

    /// Plateaus emitted so far.
    pub fn plateaus(&self) -> u64 {
        self.plateaus
    }

    /// Plateaus dropped because their averaged part was shorter than `min_dwell_s`
    /// (runs that never outlasted the settle time are not counted).
    pub fn rejected_short(&self) -> u64 {
        self.rejected_short
    }

    /// Gaps inside a commanded step that were bridged (one point kept for the step).
    pub fn gaps_bridged(&self) -> u64 {
        self.gaps_bridged
    }

    /// Keep the averaged part before a gap inside the step: the longer of it and
    /// any part held before an earlier gap.
    fn hold(&mut self) {
        self.gaps_bridged += 1;
        let stats = std::mem::take(&mut self.stats);
        self.held = Some(longer(self.held.take(), stats));
    }

    /// Close the averaged part of the current plateau (the longer side, when a gap
    /// split the step).
    fn close(&mut self) -> Option<CalibrationPoint> {
        let current = std::mem::take(&mut self.stats);
        let stats = longer(self.held.take(), current);
        if stats.count() == 0 {
            return None;
        }
        if stats.count() < 2 || stats.dwell_s() < self.params.min_dwell_s() {
            self.rejected_short += 1;
            return None;
        }
        self.plateaus += 1;
        Some(stats.point(self.command_dps, self.params.temp_tol_c()))
    }
}

/// The longer-lasting of two averaged parts (the later one on a tie).
fn longer(held: Option<PlateauStats>, current: PlateauStats) -> PlateauStats {
    match held {
        Some(h) if h.count() > 0 && (current.count() == 0 || h.dwell_s() > current.dwell_s()) => h,
        _ => current,
    }
}

#[cfg(test)]
#[path = "plateau_tests.rs"]
mod tests;
