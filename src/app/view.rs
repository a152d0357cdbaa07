//! Choices that only change what is shown, not any result: which run the raw-log plot
//! shows, which temperature the per-temperature figures show, a question waiting for
//! an answer, and what the views were last fitted to (so that they refresh when the
//! data under them changes).

use super::plots::decimate::EnvelopeCache;
use super::plots::figure::Scale;
use super::session::{ImportedRun, RunKind};

/// View-only selections of the workbench.
pub struct ViewState {
    /// Decimated raw-log traces of the last frames.
    pub envelopes: EnvelopeCache,
    /// The run shown in the Points step's raw-log plot.
    pub points_run: RunKind,
    /// The sweep (chamber temperature) shown, or the whole log.
    pub sweep: Option<usize>,
    /// The figure page of the Results step.
    pub figure: ResultsFigure,
    /// The temperature group of Figs. 6–7.
    pub group: usize,
    /// The rate axis of the error figures (Figs. 8–10, 12).
    pub rate_scale: Scale,
    /// A question asked before replacing the user's data, while it waits for an answer.
    pub ask: Option<Ask>,
    /// The imported data each run's raw-log plots were last fitted to.
    pub raw_log_data: [Option<DataStamp>; 2],
    /// The generation of the sets the last spread/goal search ran on.
    pub tuned_generation: Option<u64>,
}

/// A question that must be answered before data is replaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ask {
    /// Replace the logs in use by the bundled sample session.
    LoadSample,
}

/// Which import a view shows: a new import (another file, or the same file with
/// another mapping) has another stamp.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DataStamp {
    sha256: String,
    rows: usize,
    samples_at: usize,
}

impl DataStamp {
    /// The stamp of an imported run.
    pub fn of(run: &ImportedRun) -> Self {
        Self {
            sha256: run.turntable_sha256.clone(),
            rows: run.samples.len(),
            // Every import allocates its own samples: the address tells two imports of
            // the same file apart.
            samples_at: run.samples.as_ptr() as usize,
        }
    }
}

impl Default for ViewState {
    fn default() -> Self {
        Self {
            envelopes: EnvelopeCache::default(),
            points_run: RunKind::Modelling,
            sweep: Some(5),
            figure: ResultsFigure::Error,
            group: 5,
            rate_scale: Scale::SymLog,
            ask: None,
            raw_log_data: [None, None],
            tuned_generation: None,
        }
    }
}

/// The figure pages of the Results step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResultsFigure {
    /// Figs. 6–7: u against ω and against Δω at one temperature.
    Output,
    /// Figs. 8–9: Δω against ω per temperature, both sets.
    Error,
    /// Figs. 10–11: fitting error; estimated against actual Δω.
    Fit,
    /// Fig. 12: residual after compensation (with Fig. 9 for comparison).
    Residual,
    /// The learned Δω over (u, T).
    Map,
    /// Scale factor, bias, nonlinearity, asymmetry per temperature.
    ScaleFactor,
}

impl ResultsFigure {
    /// Every page, in the paper's order.
    pub const ALL: [Self; 6] = [
        Self::Output,
        Self::Error,
        Self::Fit,
        Self::Residual,
        Self::Map,
        Self::ScaleFactor,
    ];

    /// Label in the chooser.
    pub fn label(self) -> &'static str {
        match self {
            Self::Output => "Figs. 6–7: output at one temperature",
            Self::Error => "Figs. 8–9: rate error per temperature",
            Self::Fit => "Figs. 10–11: fitting error, estimate",
            Self::Residual => "Fig. 12: residual after compensation",
            Self::Map => "Map of the learned Δω over (u, T)",
            Self::ScaleFactor => "Scale-factor figures",
        }
    }

    /// Tooltip in the chooser.
    pub fn hint(self) -> &'static str {
        match self {
            Self::Output => {
                "Gyro output u against the rate ω and against the rate error Δω at a chosen temperature"
            }
            Self::Error => {
                "Δω = ω − ω_c of the nominal calibration against ω, one curve per temperature, for the modelling and the verification set"
            }
            Self::Fit => {
                "Residual ω − ω_est of the model on the modelling set, and estimated against actual Δω at the verification points"
            }
            Self::Residual => {
                "Residual ω − ω_est on the verification set after compensation, beside the error before it"
            }
            Self::Map => {
                "The model's Δω_est over the (u, T) plane the data covers, with the calibration points"
            }
            Self::ScaleFactor => {
                "Least-squares scale factor, bias, nonlinearity and asymmetry of the modelling run per temperature, and their temperature coefficients (IEEE Std 952 terms)"
            }
        }
    }
}
