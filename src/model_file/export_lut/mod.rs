//! Firmware export as a bilinear lookup table: the model's rate correction Δω̂(u, T)
//! on a regular grid, with C99 `float` code to interpolate it (`fogcal_model.h`,
//! `fogcal_model.c`, the same files and functions as [`export_c`](super::export_c))
//! and the table as CSV (`fogcal_lut.csv`).
//!
//! The table is row-major with x = u (columns) and y = T (rows), as CMSIS-DSP's
//! `arm_bilinear_interp_f32` expects: `fogcal_lut[row·COLS + col]` is Δω̂ at
//! `u = U_MIN + col·(U_MAX − U_MIN)/(COLS − 1)` and
//! `T = T_MIN + row·(T_MAX − T_MIN)/(ROWS − 1)`, the modelling range. The rate is
//! `ω̂ = ω_c(u) + Δω̂`, and ω_c is linear in u, so the table's error is the rate's.
//!
//! The grid ([`lut`]) is the coarsest found so that interpolation stays within
//! `max_error_dps` of the model: starting from 2 × 2 nodes, each axis is refined as
//! the interpolation error along it suggests (it falls as the square of the
//! spacing) until the error measured on a check grid [`CHECK_SUBDIVISION`] times
//! finer than the table, evaluated in `float` as the generated code does, is within
//! the bound. If that takes more than `max_nodes` nodes, nothing is produced.
//!
//! Outside the modelling range the inputs are clamped to it (the table is not
//! extrapolated); `fogcal_in_range` says, as in the other export, whether they were
//! inside.
//!
//! With [`LutTrend::Code`], the model's trend is not tabulated but
//! evaluated in `float` by the generated code (the Chebyshev recurrence of the C
//! export), and the table holds the rest, `Δω̂ − trend`. Where the trend is steep
//! and curved (a gyro whose output saturates), the rest is far smoother than Δω̂: on
//! the simulated `rough` gyro a table within 5e-3 deg/s took 57 × 42 = 2,394 nodes
//! instead of more than 16,384.

use super::export_c::ExportError;
use super::model::CalibrationModel;
use crate::trend::Trend;

mod source;

pub use source::{lut_source, write_lut};

/// File name of the table as CSV.
pub const CSV_NAME: &str = "fogcal_lut.csv";

/// Default most nodes a table may have (64 KiB of `float`).
pub const DEFAULT_MAX_NODES: usize = 16_384;

/// The check grid has this many points per table cell along each axis.
pub const CHECK_SUBDIVISION: usize = 8;

/// Where a model's trend goes (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LutTrend {
    /// Into the table: the table is Δω̂, and the code only interpolates.
    #[default]
    Table,
    /// Into the code: the trend is evaluated in `float`, the table holds the rest.
    Code,
}

impl LutTrend {
    /// The flag value, as `--lut-trend` takes it.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Table => "table",
            Self::Code => "code",
        }
    }
}

/// The largest interpolation error of a table when none is given (the job file, the
/// workbench), deg/s.
pub const DEFAULT_MAX_ERROR_DPS: f64 = 0.005;

/// Settings of a lookup-table export (`fogcal export --format lut`'s flags, the job
/// file's `[settings.firmware.lut]`, the workbench's Export step).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LutParams {
    /// Largest interpolation error allowed over the modelling range, deg/s (> 0).
    pub max_error_dps: f64,
    /// Most table nodes (rows × columns) allowed, at least 4.
    pub max_nodes: usize,
    /// Where the model's trend goes.
    pub trend: LutTrend,
}

impl Default for LutParams {
    /// A table of Δω̂ within [`DEFAULT_MAX_ERROR_DPS`] of the model.
    fn default() -> Self {
        Self::new(DEFAULT_MAX_ERROR_DPS)
    }
}

impl LutParams {
    /// Whether the settings can make a table at all: a positive bound and at least
    /// 2 × 2 nodes (checked before a job trains, so a bad job file fails at once).
    pub fn check(&self) -> Result<(), LutError> {
        let e = self.max_error_dps;
        if !(e.is_finite() && e > 0.0) {
            return Err(LutError::MaxError(e));
        }
        if self.max_nodes < 4 {
            return Err(LutError::MaxNodes(self.max_nodes));
        }
        Ok(())
    }

    /// A table of Δω̂ within `max_error_dps` of the model and at most
    /// [`DEFAULT_MAX_NODES`].
    pub fn new(max_error_dps: f64) -> Self {
        Self {
            max_error_dps,
            max_nodes: DEFAULT_MAX_NODES,
            trend: LutTrend::Table,
        }
    }
}

/// Why no table was made.
#[derive(Debug, thiserror::Error)]
pub enum LutError {
    /// The error bound is not a positive number.
    #[error("--max-error-dps {0}: expected a positive number of deg/s")]
    MaxError(f64),
    /// Too few nodes allowed for a bilinear table.
    #[error("--max-nodes {0}: expected at least 4 (2 × 2)")]
    MaxNodes(usize),
    /// The bound cannot be met within the node limit.
    #[error(
        "a bilinear table within {max_error_dps:e} deg/s needs more than {max_nodes} nodes \
         (the last grid tried, {cols} × {rows} = {tried} nodes, is off by {achieved_dps:.3e} \
         deg/s); nothing was written. Allow more with --max-nodes, or a larger --max-error-dps{}",
        with_code.map(|(c, r, e)| format!(
            ", or --lut-trend code: with the polynomial trend evaluated in the code, the \
             table of the rest takes {c} × {r} = {} nodes ({e:.3e} deg/s)",
            c * r
        )).unwrap_or_default()
    )]
    TooManyNodes {
        /// The bound asked for, deg/s.
        max_error_dps: f64,
        /// The node limit.
        max_nodes: usize,
        /// Columns (u) of the last grid within the limit.
        cols: usize,
        /// Rows (T) of that grid.
        rows: usize,
        /// Its node count.
        tried: usize,
        /// Its measured error, deg/s.
        achieved_dps: f64,
        /// The table with [`LutTrend::Code`] (columns, rows, error), when the table
        /// of Δω̂ was asked for and the model's trend in code makes it fit.
        with_code: Option<(usize, usize, f64)>,
    },
    /// [`LutTrend::Code`] for a model without a trend.
    #[error(
        "--lut-trend code: the model has no trend (it was fitted with --trend \
         none); use --lut-trend table"
    )]
    NoTrend,
    /// Writing failed.
    #[error(transparent)]
    Export(#[from] ExportError),
}

/// A bilinear lookup table of Δω̂ over the modelling range.
#[derive(Clone, Debug, PartialEq)]
pub struct Lut {
    /// Columns: nodes along u.
    pub cols: usize,
    /// Rows: nodes along T.
    pub rows: usize,
    /// `[min, max]` of u, V.
    pub u_range_v: [f64; 2],
    /// `[min, max]` of T, °C.
    pub t_range_c: [f64; 2],
    /// Δω̂ at the nodes, deg/s, row-major (`values[row·cols + col]`).
    pub values: Vec<f32>,
    /// Largest |interpolated − model| on the check grid, deg/s.
    pub achieved_error_dps: f64,
    /// The bound it was made for, deg/s.
    pub max_error_dps: f64,
    /// The trend the code adds to the table ([`LutTrend::Code`]), else `None`.
    pub trend: Option<Trend>,
}

impl Lut {
    /// u at column `col`, V.
    pub fn u_at(&self, col: usize) -> f64 {
        node(self.u_range_v, self.cols, col)
    }

    /// T at row `row`, °C.
    pub fn t_at(&self, row: usize) -> f64 {
        node(self.t_range_c, self.rows, row)
    }

    /// Δω̂ at (u in V, T in °C), deg/s, computed in `float` with the operations of
    /// the generated C code (inputs clamped to the range): the table interpolated,
    /// plus the trend at the clamped inputs when the code evaluates it.
    pub fn delta_omega(&self, u_v: f32, t_c: f32) -> f32 {
        let table = self.interpolate(u_v, t_c);
        match &self.trend {
            Some(p) => {
                let u = clamp(u_v, self.u_range_v);
                let t = clamp(t_c, self.t_range_c);
                p.predict_f32(u, t) + table
            }
            None => table,
        }
    }

    /// The table interpolated at (u in V, T in °C), computed in `float` with the
    /// operations of the generated C code (inputs clamped to the range): Δω̂, or
    /// Δω̂ − trend when the code evaluates the trend.
    pub fn interpolate(&self, u_v: f32, t_c: f32) -> f32 {
        let x = index_coordinate(u_v, self.u_range_v, self.cols);
        let y = index_coordinate(t_c, self.t_range_c, self.rows);
        let (xi, xd) = split(x, self.cols);
        let (yi, yd) = split(y, self.rows);
        let at = |r: usize, c: usize| self.values[r * self.cols + c];
        let f00 = at(yi, xi);
        let f01 = at(yi, xi + 1);
        let f10 = at(yi + 1, xi);
        let f11 = at(yi + 1, xi + 1);
        // arm_bilinear_interp_f32's formula.
        let b1 = f00;
        let b2 = f01 - f00;
        let b3 = f10 - f00;
        let b4 = f00 - f01 - f10 + f11;
        b1 + b2 * xd + b3 * yd + b4 * xd * yd
    }
}

fn node([lo, hi]: [f64; 2], n: usize, i: usize) -> f64 {
    if n <= 1 || hi <= lo {
        lo
    } else {
        lo + (hi - lo) * i as f64 / (n - 1) as f64
    }
}

/// `1/spacing` of an axis in index units per input unit, as a `float` (0 for a
/// range of zero width).
fn inverse_step([lo, hi]: [f64; 2], n: usize) -> f32 {
    if hi > lo {
        ((n - 1) as f64 / (hi - lo)) as f32
    } else {
        0.0
    }
}

/// The input in index units, clamped to `[0, n − 1]` (NaN to 0).
fn index_coordinate(v: f32, range: [f64; 2], n: usize) -> f32 {
    let x = (v - range[0] as f32) * inverse_step(range, n);
    let top = (n - 1) as f32;
    if x.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        0.0
    } else if x > top {
        top
    } else {
        x
    }
}

/// `v` clamped to `range` in `float`, NaN to its bottom (as the generated code does).
fn clamp(v: f32, [lo, hi]: [f64; 2]) -> f32 {
    let (lo, hi) = (lo as f32, hi as f32);
    if v.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

/// Cell index (at most `n − 2`) and the fraction within it.
fn split(x: f32, n: usize) -> (usize, f32) {
    // x is in [0, n − 1], so the truncation is exact and in range.
    let i = (x as usize).min(n - 2);
    (i, x - i as f32)
}

/// Δω̂ of `model`, less `trend` if given, at the nodes of a `cols × rows` grid.
fn tabulate(
    model: &CalibrationModel,
    trend: Option<&Trend>,
    [u, t]: [[f64; 2]; 2],
    cols: usize,
    rows: usize,
) -> Lut {
    let mut values = Vec::with_capacity(cols * rows);
    for r in 0..rows {
        for c in 0..cols {
            let (uc, tr) = (node(u, cols, c), node(t, rows, r));
            let rest = model.delta_omega_est_dps(uc, tr) - trend.map_or(0.0, |p| p.predict(uc, tr));
            values.push(rest as f32);
        }
    }
    Lut {
        cols,
        rows,
        u_range_v: u,
        t_range_c: t,
        values,
        achieved_error_dps: f64::NAN,
        max_error_dps: f64::NAN,
        trend: trend.cloned(),
    }
}

/// Largest |interpolated − model| over a grid `sub` times finer than the table's,
/// at float-representable inputs; also the largest along u only (T at the rows) and
/// along T only (u at the columns).
fn measure(model: &CalibrationModel, lut: &Lut, sub: usize) -> (f64, f64, f64) {
    let fine = |range: [f64; 2], n: usize| -> Vec<f64> {
        let m = (n - 1) * sub + 1;
        (0..m)
            .map(|i| f64::from(node(range, m, i) as f32))
            .collect()
    };
    let us = fine(lut.u_range_v, lut.cols);
    let ts = fine(lut.t_range_c, lut.rows);
    let (mut all, mut along_u, mut along_t) = (0.0f64, 0.0f64, 0.0f64);
    for (j, &t) in ts.iter().enumerate() {
        for (i, &u) in us.iter().enumerate() {
            let exact = model.delta_omega_est_dps(u, t);
            let e = (f64::from(lut.delta_omega(u as f32, t as f32)) - exact).abs();
            let e = if e.is_nan() { f64::MAX } else { e };
            all = all.max(e);
            if j % sub == 0 {
                along_u = along_u.max(e);
            }
            if i % sub == 0 {
                along_t = along_t.max(e);
            }
        }
    }
    (all, along_u, along_t)
}

/// The coarsest table found within `params.max_error_dps` (see the module docs).
///
/// When a table of Δω̂ does not fit within the node limit and the model has a
/// trend, the error says what the table would take with [`LutTrend::Code`].
pub fn lut(model: &CalibrationModel, params: LutParams) -> Result<Lut, LutError> {
    params.check()?;
    let trend = match params.trend {
        LutTrend::Table => None,
        LutTrend::Code => Some(model.trend().ok_or(LutError::NoTrend)?),
    };
    let mut result = search(model, trend, params);
    if let (Err(LutError::TooManyNodes { with_code, .. }), None, Some(own)) =
        (&mut result, trend, model.trend())
    {
        *with_code = search(model, Some(own), params)
            .ok()
            .map(|l| (l.cols, l.rows, l.achieved_error_dps));
    }
    result
}

/// The grid search of [`lut`], the table holding Δω̂ less `trend`.
fn search(
    model: &CalibrationModel,
    trend: Option<&Trend>,
    params: LutParams,
) -> Result<Lut, LutError> {
    let e = params.max_error_dps;
    let [uv, tv] = &model.inputs().variables;
    let (u, t) = ([uv.min, uv.max], [tv.min, tv.max]);
    // A zero-width axis needs no refinement.
    let (u_fixed, t_fixed) = (u[1] <= u[0], t[1] <= t[0]);
    let (mut cols, mut rows) = (2usize, 2usize);
    let mut last_fit: Option<(usize, usize, f64)>;
    // A grid's table with its measured error set, and the errors along u and along T.
    let tabulated = |cols: usize, rows: usize| {
        let mut table = tabulate(model, trend, [u, t], cols, rows);
        let (all, along_u, along_t) = measure(model, &table, CHECK_SUBDIVISION);
        table.achieved_error_dps = all;
        table.max_error_dps = e;
        (table, along_u, along_t)
    };
    loop {
        let (table, along_u, along_t) = tabulated(cols, rows);
        let all = table.achieved_error_dps;
        if all <= e {
            return Ok(table);
        }
        last_fit = Some((cols, rows, all));
        // The error along an axis falls as the square of its spacing; aim at half the
        // bound for each, and grow at least one axis.
        let grow = |n: usize, err: f64, fixed: bool| -> usize {
            if fixed || err <= 0.5 * e {
                return n;
            }
            let factor = (err / (0.5 * e)).sqrt().min(4.0);
            (((n - 1) as f64 * factor).ceil() as usize + 1).max(n + 1)
        };
        let (mut c2, mut r2) = (grow(cols, along_u, u_fixed), grow(rows, along_t, t_fixed));
        if c2 == cols && r2 == rows {
            // The cross term dominates: refine the axis with the larger error.
            if (along_u >= along_t && !u_fixed) || t_fixed {
                c2 = cols + 1 + cols / 4;
            } else {
                r2 = rows + 1 + rows / 4;
            }
        }
        if c2.saturating_mul(r2) > params.max_nodes {
            // One last try at the largest grid of this shape within the limit.
            let scale = (params.max_nodes as f64 / (c2 * r2) as f64).sqrt();
            let c3 = ((c2 as f64 * scale).floor() as usize).max(2);
            let r3 = ((r2 as f64 * scale).floor() as usize).max(2);
            if c3 * r3 <= params.max_nodes && (c3 > cols || r3 > rows) {
                cols = c3.max(cols);
                rows = r3.max(rows);
                if cols * rows <= params.max_nodes {
                    let (table, _, _) = tabulated(cols, rows);
                    if table.achieved_error_dps <= e {
                        return Ok(table);
                    }
                    last_fit = Some((cols, rows, table.achieved_error_dps));
                }
            }
            let (cols, rows, achieved_dps) = last_fit.unwrap_or((cols, rows, all));
            return Err(LutError::TooManyNodes {
                max_error_dps: e,
                max_nodes: params.max_nodes,
                cols,
                rows,
                tried: cols * rows,
                achieved_dps,
                with_code: None,
            });
        }
        cols = c2;
        rows = r2;
    }
}
