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
//! With [`LutTrend::Code`], the model's polynomial trend is not tabulated but
//! evaluated in `float` by the generated code (the Chebyshev recurrence of the C
//! export), and the table holds the rest, `Δω̂ − trend`. Where the trend is steep
//! and curved (a gyro whose output saturates), the rest is far smoother than Δω̂: on
//! the simulated `rough` gyro a table within 5e-3 deg/s took 57 × 42 = 2,394 nodes
//! instead of more than 16,384.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::export_c::{ExportError, HEADER_NAME, Precision, SOURCE_NAME};
use super::model::CalibrationModel;
use crate::fsio::{Overwrite, ensure_writable, write_atomic};
use crate::poly::PolyModel;

/// File name of the table as CSV.
pub const CSV_NAME: &str = "fogcal_lut.csv";

/// Default most nodes a table may have (64 KiB of `float`).
pub const DEFAULT_MAX_NODES: usize = 16_384;

/// The check grid has this many points per table cell along each axis.
pub const CHECK_SUBDIVISION: usize = 8;

/// Where a model's polynomial trend goes (see the module docs).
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
    /// Where the model's polynomial trend goes.
    pub trend: LutTrend,
}

impl Default for LutParams {
    /// A table of Δω̂ within [`DEFAULT_MAX_ERROR_DPS`] of the model.
    fn default() -> Self {
        Self::new(DEFAULT_MAX_ERROR_DPS)
    }
}

impl LutParams {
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
        "--lut-trend code: the model has no polynomial trend (it was fitted with --trend \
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
    pub trend: Option<PolyModel>,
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
    trend: Option<&PolyModel>,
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
    let e = params.max_error_dps;
    if !(e.is_finite() && e > 0.0) {
        return Err(LutError::MaxError(e));
    }
    if params.max_nodes < 4 {
        return Err(LutError::MaxNodes(params.max_nodes));
    }
    let trend = match params.trend {
        LutTrend::Table => None,
        LutTrend::Code => Some(model.trend().ok_or(LutError::NoTrend)?),
    };
    match search(model, trend, params) {
        Err(LutError::TooManyNodes {
            max_error_dps,
            max_nodes,
            cols,
            rows,
            tried,
            achieved_dps,
            with_code: None,
        }) if trend.is_none() && model.trend().is_some() => {
            let with_code = search(model, model.trend(), params)
                .ok()
                .map(|l| (l.cols, l.rows, l.achieved_error_dps));
            Err(LutError::TooManyNodes {
                max_error_dps,
                max_nodes,
                cols,
                rows,
                tried,
                achieved_dps,
                with_code,
            })
        }
        other => other,
    }
}

/// The grid search of [`lut`], the table holding Δω̂ less `trend`.
fn search(
    model: &CalibrationModel,
    trend: Option<&PolyModel>,
    params: LutParams,
) -> Result<Lut, LutError> {
    let e = params.max_error_dps;
    let [uv, tv] = &model.inputs().variables;
    let (u, t) = ([uv.min, uv.max], [tv.min, tv.max]);
    // A zero-width axis needs no refinement.
    let (u_fixed, t_fixed) = (u[1] <= u[0], t[1] <= t[0]);
    let (mut cols, mut rows) = (2usize, 2usize);
    let mut last_fit: Option<(usize, usize, f64)>;
    loop {
        let mut table = tabulate(model, trend, [u, t], cols, rows);
        let (all, along_u, along_t) = measure(model, &table, CHECK_SUBDIVISION);
        if all <= e {
            table.achieved_error_dps = all;
            table.max_error_dps = e;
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
                    let mut table = tabulate(model, trend, [u, t], cols, rows);
                    let (all, _, _) = measure(model, &table, CHECK_SUBDIVISION);
                    if all <= e {
                        table.achieved_error_dps = all;
                        table.max_error_dps = e;
                        return Ok(table);
                    }
                    last_fit = Some((cols, rows, all));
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

/// `x` as a C `float` constant.
fn c_float(x: f64) -> String {
    format!("{:e}f", x as f32)
}

/// The header, source and CSV text of `lut` for `model`.
pub fn lut_source(model: &CalibrationModel, lut: &Lut) -> (String, String, String) {
    let p = model.provenance();
    let mut banner = String::new();
    let _ = writeln!(
        banner,
        " * Bilinear lookup table of the rate correction of a calibration model made by\n \
         * fogcal {} on {} ({} target, {} neurons). C99, float only, no allocation,\n \
         * no libm.\n *\n \
         * Table: {} columns (x = u) by {} rows (y = T), row-major, as CMSIS-DSP's\n \
         * arm_bilinear_interp_f32 expects (numRows = FOGCAL_LUT_ROWS, numCols =\n \
         * FOGCAL_LUT_COLS, X = (u - U_MIN)/DU, Y = (T - T_MIN)/DT; clamp X and Y below\n \
         * COLS - 1 and ROWS - 1 first: CMSIS returns 0 on the last column and row).\n \
         * Largest interpolation error measured against the model over the modelling\n \
         * range: {:.3e} deg/s (bound {:e} deg/s; check grid {} points per cell and axis).{}",
        p.fogcal_version.replace("*/", "* /"),
        p.created.replace("*/", "* /"),
        model.target().as_str(),
        model.network().neurons,
        lut.cols,
        lut.rows,
        lut.achieved_error_dps,
        lut.max_error_dps,
        CHECK_SUBDIVISION,
        match &lut.trend {
            Some(p) => format!(
                "\n *\n * The model's polynomial trend (total degree {}) is evaluated in float by\n \
                 * fogcal_trend at the clamped inputs; the table holds delta_omega minus the\n \
                 * trend, and fogcal_delta_omega_dps adds the two.",
                p.degree()
            ),
            None => String::new(),
        },
    );
    let stamp = format!(
        "generated by fogcal {}; do not edit.",
        env!("CARGO_PKG_VERSION")
    );
    let du = if lut.cols > 1 {
        (lut.u_range_v[1] - lut.u_range_v[0]) / (lut.cols - 1) as f64
    } else {
        0.0
    };
    let dt = if lut.rows > 1 {
        (lut.t_range_c[1] - lut.t_range_c[0]) / (lut.rows - 1) as f64
    } else {
        0.0
    };
    let mut header = format!("/* {HEADER_NAME} -- {stamp}\n *\n{banner} */\n");
    let _ = write!(
        header,
        "\n#ifndef FOGCAL_MODEL_H\n#define FOGCAL_MODEL_H\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         /* Table size: columns along u, rows along T. */\n\
         #define FOGCAL_LUT_COLS {cols}\n#define FOGCAL_LUT_ROWS {rows}\n\n\
         /* Modelling range (the table's span): outside it the inputs are clamped.\n \
         * u in V, T in degC; node spacing DU (V) and DT (degC). */\n\
         #define FOGCAL_U_MIN_V ({umin})\n#define FOGCAL_U_MAX_V ({umax})\n\
         #define FOGCAL_T_MIN_C ({tmin})\n#define FOGCAL_T_MAX_C ({tmax})\n\
         #define FOGCAL_LUT_DU_V ({du})\n#define FOGCAL_LUT_DT_C ({dt})\n\n\
         /* Largest interpolation error over the modelling range, deg/s. */\n\
         #define FOGCAL_LUT_MAX_ERROR_DPS ({err})\n\n\
         /* {content} at the nodes, deg/s:\n \
         * fogcal_lut[row * FOGCAL_LUT_COLS + col] at u = U_MIN + col*DU, T = T_MIN + row*DT. */\n\
         extern const float fogcal_lut[FOGCAL_LUT_ROWS * FOGCAL_LUT_COLS];\n\n\
         /* Nominal rate omega_c = (u - u0)/K0 in deg/s for gyro output u_v in V. */\n\
         float fogcal_omega_c_dps(float u_v);\n\n\
         /* Rate error delta_omega in deg/s at gyro output u_v (V) and temperature\n \
         * t_c (degC), interpolated bilinearly; inputs clamped to the range. */\n\
         float fogcal_delta_omega_dps(float u_v, float t_c);\n\n\
         /* Compensated angular rate omega_c + delta_omega in deg/s. */\n\
         float fogcal_rate_dps(float u_v, float t_c);\n\n\
         /* 1 when (u_v, t_c) is inside the modelling range, 0 when it is outside\n \
         * (the table was clamped there) or an input is NaN. */\n\
         int fogcal_in_range(float u_v, float t_c);\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n#endif /* FOGCAL_MODEL_H */\n",
        cols = lut.cols,
        rows = lut.rows,
        umin = c_float(lut.u_range_v[0]),
        umax = c_float(lut.u_range_v[1]),
        tmin = c_float(lut.t_range_c[0]),
        tmax = c_float(lut.t_range_c[1]),
        du = c_float(du),
        dt = c_float(dt),
        err = c_float(lut.achieved_error_dps),
        content = if lut.trend.is_some() {
            "Rate correction delta_omega less the polynomial trend"
        } else {
            "Rate correction delta_omega"
        },
    );
    let nominal = model.nominal();
    let mut source = format!("/* {SOURCE_NAME} -- {stamp}\n *\n{banner} */\n");
    let _ = write!(
        source,
        "\n#include \"fogcal_model.h\"\n\n\
         /* Nominal calibration: K0 in V/(deg/s), u0 in V. */\n\
         static const float fogcal_k0_v_per_dps = {k0};\n\
         static const float fogcal_u0_v = {u0};\n\n\
         /* Index units per input unit: (COLS - 1)/(U_MAX - U_MIN), (ROWS - 1)/(T_MAX - T_MIN). */\n\
         static const float fogcal_inv_du = {idu};\n\
         static const float fogcal_inv_dt = {idt};\n\n\
         const float fogcal_lut[FOGCAL_LUT_ROWS * FOGCAL_LUT_COLS] = {{\n",
        k0 = c_float(nominal.k0_v_per_dps),
        u0 = c_float(nominal.u0_v),
        idu = c_float(f64::from(inverse_step(lut.u_range_v, lut.cols))),
        idt = c_float(f64::from(inverse_step(lut.t_range_c, lut.rows))),
    );
    for r in 0..lut.rows {
        let row: Vec<String> = lut.values[r * lut.cols..(r + 1) * lut.cols]
            .iter()
            .map(|v| format!("{v:e}f"))
            .collect();
        let _ = writeln!(
            source,
            "    /* T = {:.6} degC */ {},",
            lut.t_at(r),
            row.join(", ")
        );
    }
    let trend_code = match &lut.trend {
        Some(p) => {
            let mut code = String::from(
                "/* The input clamped to [lo, hi]; NaN gives lo. */\n\
                 static float fogcal_clamp(float v, float lo, float hi)\n{\n\
                 \x20   if (!(v > lo)) {\n        return lo;\n    }\n\
                 \x20   return v > hi ? hi : v;\n}\n\n",
            );
            super::export_c::trend(&mut code, p, Precision::F32);
            code
        }
        None => String::new(),
    };
    let _ = write!(
        source,
        "}};\n\n\
         /* The input in index units, clamped to [0, top]; NaN gives 0. */\n\
         static float fogcal_index(float v, float lo, float inv_step, float top)\n{{\n\
         \x20   const float x = (v - lo) * inv_step;\n\
         \x20   if (!(x > 0.0f)) {{\n        return 0.0f;\n    }}\n\
         \x20   return x > top ? top : x;\n}}\n\n\
         {trend_code}\
         float fogcal_delta_omega_dps(float u_v, float t_c)\n{{\n\
         \x20   const float x = fogcal_index(u_v, FOGCAL_U_MIN_V, fogcal_inv_du, {xtop});\n\
         \x20   const float y = fogcal_index(t_c, FOGCAL_T_MIN_C, fogcal_inv_dt, {ytop});\n\
         \x20   int xi = (int)x;\n\
         \x20   int yi = (int)y;\n\
         \x20   float xd, yd, f00, f01, f10, f11;\n\
         \x20   if (xi > FOGCAL_LUT_COLS - 2) {{\n        xi = FOGCAL_LUT_COLS - 2;\n    }}\n\
         \x20   if (yi > FOGCAL_LUT_ROWS - 2) {{\n        yi = FOGCAL_LUT_ROWS - 2;\n    }}\n\
         \x20   xd = x - (float)xi;\n\
         \x20   yd = y - (float)yi;\n\
         \x20   f00 = fogcal_lut[yi * FOGCAL_LUT_COLS + xi];\n\
         \x20   f01 = fogcal_lut[yi * FOGCAL_LUT_COLS + xi + 1];\n\
         \x20   f10 = fogcal_lut[(yi + 1) * FOGCAL_LUT_COLS + xi];\n\
         \x20   f11 = fogcal_lut[(yi + 1) * FOGCAL_LUT_COLS + xi + 1];\n\
         \x20   /* arm_bilinear_interp_f32's formula{plus}. */\n\
         \x20   return {trend_call}f00 + (f01 - f00) * xd + (f10 - f00) * yd\n\
         \x20       + (f00 - f01 - f10 + f11) * xd * yd{close};\n}}\n\n\
         float fogcal_omega_c_dps(float u_v)\n{{\n\
         \x20   return (u_v - fogcal_u0_v) / fogcal_k0_v_per_dps;\n}}\n\n\
         float fogcal_rate_dps(float u_v, float t_c)\n{{\n\
         \x20   return fogcal_omega_c_dps(u_v) + fogcal_delta_omega_dps(u_v, t_c);\n}}\n\n\
         int fogcal_in_range(float u_v, float t_c)\n{{\n\
         \x20   return u_v >= FOGCAL_U_MIN_V && u_v <= FOGCAL_U_MAX_V\n\
         \x20       && t_c >= FOGCAL_T_MIN_C && t_c <= FOGCAL_T_MAX_C;\n}}\n",
        xtop = c_float((lut.cols - 1) as f64),
        ytop = c_float((lut.rows - 1) as f64),
        trend_code = trend_code,
        plus = if lut.trend.is_some() {
            ", plus the trend"
        } else {
            ""
        },
        trend_call = if lut.trend.is_some() {
            "fogcal_trend(fogcal_clamp(u_v, FOGCAL_U_MIN_V, FOGCAL_U_MAX_V),\n\
             \x20                   fogcal_clamp(t_c, FOGCAL_T_MIN_C, FOGCAL_T_MAX_C))\n\
             \x20       + ("
        } else {
            ""
        },
        close = if lut.trend.is_some() { ")" } else { "" },
    );
    // With the trend in the code the table column is what the table holds, and the
    // trend's float value at the node is beside it.
    let mut csv = String::from(match lut.trend {
        Some(_) => "row,col,voltage_v,temperature_c,trend_dps,table_dps\n",
        None => "row,col,voltage_v,temperature_c,delta_omega_dps\n",
    });
    for r in 0..lut.rows {
        for c in 0..lut.cols {
            let (u, t) = (lut.u_at(c), lut.t_at(r));
            let _ = write!(csv, "{r},{c},{u},{t},");
            if let Some(p) = &lut.trend {
                let _ = write!(
                    csv,
                    "{},",
                    p.predict_f32(
                        clamp(u as f32, lut.u_range_v),
                        clamp(t as f32, lut.t_range_c)
                    )
                );
            }
            let _ = writeln!(csv, "{}", lut.values[r * lut.cols + c]);
        }
    }
    (header, source, csv)
}

/// Write `fogcal_model.h`, `fogcal_model.c` and `fogcal_lut.csv` for `lut` into `dir`
/// (created if missing). With [`Overwrite::Refuse`] nothing is written if any exists.
pub fn write_lut(
    model: &CalibrationModel,
    lut: &Lut,
    dir: &Path,
    overwrite: Overwrite,
) -> Result<[PathBuf; 3], ExportError> {
    std::fs::create_dir_all(dir).map_err(|source| ExportError::CreateDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let paths = [
        dir.join(HEADER_NAME),
        dir.join(SOURCE_NAME),
        dir.join(CSV_NAME),
    ];
    for p in &paths {
        ensure_writable(p, overwrite)?;
    }
    let (header, source, csv) = lut_source(model, lut);
    write_atomic(&paths[0], header.as_bytes(), overwrite)?;
    write_atomic(&paths[1], source.as_bytes(), overwrite)?;
    write_atomic(&paths[2], csv.as_bytes(), overwrite)?;
    Ok(paths)
}
