//! fogcal: calibration of open-loop fiber-optic gyros (OFOG).
//!
//! The gyro's open-loop output is nonlinear, `u = u0 + kd·sin(kg·ω)` (Zhang et al.,
//! Sensors 2015, Eq. 1), and `u0`, `kd`, `kg` drift with temperature. The factory's
//! linear calibration `ω_c = (u − u0)/K0` (Eq. 2) leaves an angular-rate error
//! `Δω = ω − ω_c` (Eq. 3) of up to about ±20 deg/s at ±300 deg/s. fogcal learns
//! `Δω = f(u, T)` with a radial-basis-function network trained like MATLAB's `newrb`
//! and compensates `ω̂ = ω_c + Δω̂`.
//!
//! The library is the calibration core and never depends on a GUI:
//! - [`import`]: turntable and thermostat logs as they come off lab equipment;
//! - [`points`]: rate plateaus → calibration points, and the points CSV format;
//! - [`calib`]: nominal calibration (K0, u0), Δω, error statistics, scale-factor
//!   figures and modelling/verification splits;
//! - [`poly`]: the bivariate polynomial least-squares baseline p(u, T);
//! - [`trend`]: the trend under the network: the polynomial or the inverse of Eq. 1;
//! - [`rbf`]: the `newrb` training rule, the fitted model, tuning and baselines;
//! - [`report`]: fit, evaluate and compare (the paper's table), for CLI and workbench;
//! - [`session`]: the session core — one calibration job's inputs, settings and
//!   stages, the job file and batch runs, shared by the CLI and the workbench;
//! - [`figure`]: the calibration figures as SVG (and, with the GUI, PNG), shared by
//!   the printable report and the workbench's plot export;
//! - [`sim`]: a physically grounded simulator of the paper's experiment;
//! - [`model_file`]: the JSON model file (save, validated load, predictions);
//! - [`uncertainty`]: the GUM uncertainty budget of the compensated rate;
//! - [`fsio`]: atomic, non-clobbering file writes shared by every command.
//!
//! Units live in names: `rate_dps` (deg/s), `voltage_v` (V), `temp_c` (°C), `time_s` (s).

pub mod apply;
pub mod calib;
pub mod figure;
pub mod firmware;
pub mod fsio;
pub mod import;
pub mod location;
pub mod model_file;
pub mod points;
pub mod poly;
pub mod progress;
pub mod rbf;
pub mod report;
pub mod session;
pub mod sim;
pub mod trend;
pub mod uncertainty;

#[cfg(feature = "gui")]
pub mod app;
