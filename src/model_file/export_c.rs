//! Firmware export: the model as C99 source (`fogcal_model.h`, `fogcal_model.c`).
//!
//! [`Precision::F64`] (the default) uses `double`, allocates nothing and needs only
//! libm (`exp`). Its constants are written in Rust's shortest round-trip form
//! (`{:e}`), which a C compiler reads back to the same `double`, and it performs the
//! same operations in the same order as [`CalibrationModel`], so with floating-point
//! contraction off (`-ffp-contract=off`, the default of `gcc -std=c99`) and the same
//! libm its results equal fogcal's bit for bit.
//!
//! [`Precision::F32`] is for processors with single-precision hardware only
//! (Cortex-M4F): `float` everywhere, `expf`, every constant with an `f` suffix, no
//! promotion to `double` (it compiles cleanly with `-Wdouble-promotion`). Its
//! operations are those of [`F32Model`](super::F32Model), and its header states the
//! largest deviation from the double-precision model measured over the modelling
//! range ([`Health`](super::Health)). The function names are the same in both.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::model::{CalibrationModel, Target};
use crate::fsio::{Overwrite, WriteError, ensure_writable, write_atomic};
use crate::poly::{PolyModel, basis_terms};

/// File name of the generated header.
pub const HEADER_NAME: &str = "fogcal_model.h";

/// File name of the generated source.
pub const SOURCE_NAME: &str = "fogcal_model.c";

/// The generated C files' text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CSource {
    /// `fogcal_model.h`: declarations and the modelling range.
    pub header: String,
    /// `fogcal_model.c`: the constants and the functions.
    pub source: String,
}

/// Why the C files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The output directory could not be created.
    #[error("{}: cannot create the output directory: {source}", dir.display())]
    CreateDir {
        /// The directory.
        dir: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file exists and may not be replaced, or could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// The floating-point type of the generated code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// `float` (single precision, `expf`), for hardware without `double`.
    F32,
    /// `double`, bit for bit fogcal's results.
    #[default]
    F64,
}

impl Precision {
    /// `f32` or `f64`, as on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::F32 => "f32",
            Self::F64 => "f64",
        }
    }

    pub(super) fn c_type(self) -> &'static str {
        match self {
            Self::F32 => "float",
            Self::F64 => "double",
        }
    }

    pub(super) fn exp(self) -> &'static str {
        match self {
            Self::F32 => "expf",
            Self::F64 => "exp",
        }
    }

    /// `x` as a constant of this type that reads back to the same value (for `f32`,
    /// `x` rounded to the nearest `float`).
    pub(super) fn literal(self, x: f64) -> String {
        match self {
            Self::F32 => c_float(x as f32),
            Self::F64 => c_double(x),
        }
    }
}

/// `x` as a C `float` constant (`f` suffix) that reads back to the same bits.
fn c_float(x: f32) -> String {
    format!("{x:e}f")
}

/// `x` as a C `double` constant that reads back to the same bits.
fn c_double(x: f64) -> String {
    // Rust's `{:e}` is the shortest decimal that round-trips, e.g. `-3.5e0`, `1e-320`;
    // C99 reads it with correct rounding. Validated models hold finite numbers only.
    format!("{x:e}")
}

/// Text safe inside a C block comment: printable ASCII, no comment terminator.
fn comment_text(s: &str) -> String {
    let ascii: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_graphic() || c == ' ' {
                c
            } else {
                '?'
            }
        })
        .collect();
    ascii.replace("*/", "* /")
}

/// The C99 header and source for `model`.
///
/// Functions: `fogcal_omega_c_dps(u_v)` (ω_c = (u − u0)/K0), `fogcal_delta_omega_dps(u_v,
/// t_c)` (Δω̂), `fogcal_rate_dps(u_v, t_c)` (the compensated rate ω̂) and
/// `fogcal_in_range(u_v, t_c)` (1 inside the modelling range, 0 where the model
/// extrapolates); u in V, T in °C, rates in deg/s.
pub fn c_source(model: &CalibrationModel) -> CSource {
    c_source_with(model, Precision::F64)
}

/// [`c_source`] in the given precision.
pub fn c_source_with(model: &CalibrationModel, precision: Precision) -> CSource {
    CSource {
        header: header(model, precision),
        source: source(model, precision),
    }
}

fn banner(model: &CalibrationModel, what: &str, precision: Precision) -> String {
    let p = model.provenance();
    let n = model.network();
    let mut s = format!(
        "/* {what} -- generated by fogcal {}; do not edit.\n *\n",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        " * Calibration model made by fogcal {} on {}.",
        comment_text(&p.fogcal_version),
        comment_text(&p.created)
    );
    let _ = writeln!(
        s,
        " * Target: {} ({}).",
        model.target().as_str(),
        match model.target() {
            Target::Error => "the network estimates the rate error; rate = omega_c + error",
            Target::Rate => "the network estimates the rate itself",
        }
    );
    let _ = writeln!(
        s,
        " * Inputs {}; {} neurons, spread {}{}; training MSE {} (deg/s)^2.",
        model.inputs().mode.as_str(),
        n.neurons,
        n.spread,
        model
            .trend()
            .map(super::export_c_trend::describe)
            .unwrap_or_default(),
        p.train_mse
    );
    for f in &p.input_files {
        let _ = writeln!(
            s,
            " * {}: {} (SHA-256 {})",
            comment_text(&f.role),
            comment_text(&f.name),
            comment_text(&f.sha256)
        );
    }
    match precision {
        Precision::F64 => s.push_str(
            " *\n * C99, double precision, no allocation; needs only libm. Compile with\n \
             * floating-point contraction off (-ffp-contract=off; gcc -std=c99 does) to\n \
             * reproduce fogcal's results bit for bit.\n */\n",
        ),
        Precision::F32 => {
            let h = model.health_or_measure();
            let _ = write!(
                s,
                " *\n * C99, single precision only (float and expf throughout), no allocation;\n \
                 * needs only libm. Largest deviation from the 64-bit model over the\n \
                 * modelling range: {:.3e} deg/s (measured on a {n}x{n} grid).\n */\n",
                h.f32_max_deviation_dps,
                n = h.grid
            );
        }
    }
    s
}

fn header(model: &CalibrationModel, precision: Precision) -> String {
    let [u, t] = &model.inputs().variables;
    let mut s = banner(model, HEADER_NAME, precision);
    let ty = precision.c_type();
    let _ = write!(
        s,
        "\n#ifndef FOGCAL_MODEL_H\n#define FOGCAL_MODEL_H\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         /* Number of hidden neurons. */\n#define FOGCAL_MODEL_NEURONS {n}\n\n\
         /* Modelling range: outside it the model extrapolates. u in V, T in degC. */\n\
         #define FOGCAL_U_MIN_V ({umin})\n#define FOGCAL_U_MAX_V ({umax})\n\
         #define FOGCAL_T_MIN_C ({tmin})\n#define FOGCAL_T_MAX_C ({tmax})\n\n\
         /* Nominal rate omega_c = (u - u0)/K0 in deg/s for gyro output u_v in V. */\n\
         {ty} fogcal_omega_c_dps({ty} u_v);\n\n\
         /* Estimated rate error delta_omega in deg/s at gyro output u_v (V) and\n \
         * temperature t_c (degC). */\n\
         {ty} fogcal_delta_omega_dps({ty} u_v, {ty} t_c);\n\n\
         /* Compensated angular rate omega_c + delta_omega in deg/s at gyro output\n \
         * u_v (V) and temperature t_c (degC). */\n\
         {ty} fogcal_rate_dps({ty} u_v, {ty} t_c);\n\n\
         /* 1 when (u_v, t_c) is inside the modelling range, 0 when the model\n \
         * extrapolates there (or an input is NaN). */\n\
         int fogcal_in_range({ty} u_v, {ty} t_c);\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n#endif /* FOGCAL_MODEL_H */\n",
        n = model.network().neurons,
        umin = precision.literal(u.min),
        umax = precision.literal(u.max),
        tmin = precision.literal(t.min),
        tmax = precision.literal(t.max),
    );
    s
}

fn source(model: &CalibrationModel, precision: Precision) -> String {
    let [u, t] = &model.inputs().variables;
    let n = model.network();
    let nominal = model.nominal();
    let ty = precision.c_type();
    let lit = |x: f64| precision.literal(x);
    let mut s = banner(model, SOURCE_NAME, precision);
    s.push_str("\n#include <math.h>\n\n#include \"fogcal_model.h\"\n\n");
    let _ = write!(
        s,
        "/* Nominal calibration: K0 in V/(deg/s), u0 in V. */\n\
         static const {ty} fogcal_k0_v_per_dps = {k0};\n\
         static const {ty} fogcal_u0_v = {u0};\n\n\
         /* Network coordinates x = (input - offset)/half_range for [u, T]. */\n\
         static const {ty} fogcal_offset[2] = {{{ou}, {ot}}};\n\
         static const {ty} fogcal_half_range[2] = {{{hu}, {ht}}};\n\n\
         /* Shared neuron bias b = sqrt(ln 2)/spread; output bias in deg/s. */\n\
         static const {ty} fogcal_b = {b};\n\
         static const {ty} fogcal_output_bias = {bias};\n\n\
         /* Neuron centres in network coordinates and output weights in deg/s. */\n\
         static const {ty} fogcal_centres[FOGCAL_MODEL_NEURONS][2] = {{\n",
        k0 = lit(nominal.k0_v_per_dps),
        u0 = lit(nominal.u0_v),
        ou = lit(u.offset),
        ot = lit(t.offset),
        hu = lit(u.half_range),
        ht = lit(t.half_range),
        b = lit(n.b),
        bias = lit(n.output_bias),
    );
    for c in &n.centres {
        let _ = writeln!(s, "    {{{}, {}}},", lit(c[0]), lit(c[1]));
    }
    let _ = write!(
        s,
        "}};\n\nstatic const {ty} fogcal_weights[FOGCAL_MODEL_NEURONS] = {{\n"
    );
    for &w in &n.weights {
        let _ = writeln!(s, "    {},", lit(w));
    }
    let zero = lit(0.0);
    let exp = precision.exp();
    let plus = if model.trend().is_some() {
        "; then the trend plus that"
    } else {
        ""
    };
    let network_sum = match model.trend() {
        Some(p) => {
            s.push_str("};\n\n");
            super::export_c_trend::trend_code(&mut s, p, precision);
            "fogcal_trend(u_v, t_c) + (acc + fogcal_output_bias)"
        }
        None => {
            s.push_str("};\n\n");
            "acc + fogcal_output_bias"
        }
    };
    let _ = write!(
        s,
        "/* sum_j w_j exp(-(b^2 |x - c_j|^2)) + output bias, in centre order{plus}. */\n\
         static {ty} fogcal_network({ty} u_v, {ty} t_c)\n{{\n\
         \x20   const {ty} x0 = (u_v - fogcal_offset[0]) / fogcal_half_range[0];\n\
         \x20   const {ty} x1 = (t_c - fogcal_offset[1]) / fogcal_half_range[1];\n\
         \x20   const {ty} b2 = fogcal_b * fogcal_b;\n\
         \x20   {ty} acc = {zero};\n\
         \x20   int j;\n\
         \x20   for (j = 0; j < FOGCAL_MODEL_NEURONS; ++j) {{\n\
         \x20       const {ty} d0 = x0 - fogcal_centres[j][0];\n\
         \x20       const {ty} d1 = x1 - fogcal_centres[j][1];\n\
         \x20       acc += fogcal_weights[j] * {exp}(-(b2 * (d0 * d0 + d1 * d1)));\n\
         \x20   }}\n\
         \x20   return {network_sum};\n}}\n\n\
         {ty} fogcal_omega_c_dps({ty} u_v)\n{{\n\
         \x20   return (u_v - fogcal_u0_v) / fogcal_k0_v_per_dps;\n}}\n\n",
    );
    let (delta, rate) = match model.target() {
        Target::Error => (
            "fogcal_network(u_v, t_c)",
            "fogcal_omega_c_dps(u_v) + fogcal_network(u_v, t_c)",
        ),
        Target::Rate => (
            "fogcal_network(u_v, t_c) - fogcal_omega_c_dps(u_v)",
            "fogcal_network(u_v, t_c)",
        ),
    };
    let _ = write!(
        s,
        "{ty} fogcal_delta_omega_dps({ty} u_v, {ty} t_c)\n{{\n    return {delta};\n}}\n\n\
         {ty} fogcal_rate_dps({ty} u_v, {ty} t_c)\n{{\n    return {rate};\n}}\n\n\
         int fogcal_in_range({ty} u_v, {ty} t_c)\n{{\n\
         \x20   return u_v >= FOGCAL_U_MIN_V && u_v <= FOGCAL_U_MAX_V\n\
         \x20       && t_c >= FOGCAL_T_MIN_C && t_c <= FOGCAL_T_MAX_C{on_curve};\n}}\n",
        on_curve = super::export_c_trend::domain_condition(model.trend()),
    );
    s
}

/// The polynomial trend's constants and `fogcal_trend(u_v, t_c)`: the operations, in
/// the order, of [`PolyModel::predict`] (double) and [`PolyModel::predict_f32`] (float).
pub(super) fn trend(s: &mut String, p: &PolyModel, precision: Precision) {
    let ty = precision.c_type();
    let lit = |x: f64| precision.literal(x);
    let d = p.degree();
    let terms = basis_terms(d);
    let (u, t) = (p.u_range_v(), p.t_range_c());
    let _ = write!(
        s,
        "/* Polynomial trend of total degree {d}: sum of c_k T_i(u') T_j(t') over the terms\n \
         * k = (i, j), i + j <= {d}, T_n the Chebyshev polynomials and u' = (2u - (max +\n \
         * min))/(max - min) by the modelling range (likewise t'; 0 for a constant input). */\n\
         #define FOGCAL_TREND_DEGREE {d}\n\
         #define FOGCAL_TREND_TERMS {n}\n\
         static const {ty} fogcal_trend_sum[2] = {{{su}, {st}}};\n\
         static const {ty} fogcal_trend_width[2] = {{{wu}, {wt}}};\n\
         static const unsigned char fogcal_trend_i[FOGCAL_TREND_TERMS] = {{{ii}}};\n\
         static const unsigned char fogcal_trend_j[FOGCAL_TREND_TERMS] = {{{jj}}};\n\
         static const {ty} fogcal_trend_coef[FOGCAL_TREND_TERMS] = {{\n",
        n = terms.len(),
        su = lit(u[1] + u[0]),
        st = lit(t[1] + t[0]),
        wu = lit(u[1] - u[0]),
        wt = lit(t[1] - t[0]),
        ii = terms
            .iter()
            .map(|(i, _)| i.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        jj = terms
            .iter()
            .map(|(_, j)| j.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    );
    for &c in p.coefficients() {
        let _ = writeln!(s, "    {},", lit(c));
    }
    let (zero, one, two) = (lit(0.0), lit(1.0), lit(2.0));
    let _ = write!(
        s,
        "}};\n\n\
         static void fogcal_chebyshev({ty} x, {ty} *t)\n{{\n\
         \x20   int k;\n\
         \x20   t[0] = {one};\n\
         \x20   if (FOGCAL_TREND_DEGREE >= 1) {{\n\
         \x20       t[1] = x;\n\
         \x20   }}\n\
         \x20   for (k = 2; k <= FOGCAL_TREND_DEGREE; ++k) {{\n\
         \x20       t[k] = {two} * x * t[k - 1] - t[k - 2];\n\
         \x20   }}\n}}\n\n\
         static {ty} fogcal_trend({ty} u_v, {ty} t_c)\n{{\n\
         \x20   {ty} cu[FOGCAL_TREND_DEGREE + 1];\n\
         \x20   {ty} ct[FOGCAL_TREND_DEGREE + 1];\n\
         \x20   {ty} acc = {zero};\n\
         \x20   int k;\n\
         \x20   fogcal_chebyshev(fogcal_trend_width[0] > {zero}\n\
         \x20       ? ({two} * u_v - fogcal_trend_sum[0]) / fogcal_trend_width[0] : {zero}, cu);\n\
         \x20   fogcal_chebyshev(fogcal_trend_width[1] > {zero}\n\
         \x20       ? ({two} * t_c - fogcal_trend_sum[1]) / fogcal_trend_width[1] : {zero}, ct);\n\
         \x20   for (k = 0; k < FOGCAL_TREND_TERMS; ++k) {{\n\
         \x20       acc += cu[fogcal_trend_i[k]] * ct[fogcal_trend_j[k]] * fogcal_trend_coef[k];\n\
         \x20   }}\n\
         \x20   return acc;\n}}\n\n"
    );
}

/// Write `fogcal_model.h` and `fogcal_model.c` into `dir` (created if missing).
///
/// With [`Overwrite::Refuse`] neither file is written if either exists. Returns the
/// paths written, header first.
pub fn write_c(
    model: &CalibrationModel,
    dir: &Path,
    overwrite: Overwrite,
) -> Result<[PathBuf; 2], ExportError> {
    write_c_with(model, dir, Precision::F64, overwrite)
}

/// [`write_c`] in the given precision.
pub fn write_c_with(
    model: &CalibrationModel,
    dir: &Path,
    precision: Precision,
    overwrite: Overwrite,
) -> Result<[PathBuf; 2], ExportError> {
    std::fs::create_dir_all(dir).map_err(|source| ExportError::CreateDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let paths = [dir.join(HEADER_NAME), dir.join(SOURCE_NAME)];
    for p in &paths {
        ensure_writable(p, overwrite)?;
    }
    let code = c_source_with(model, precision);
    write_atomic(&paths[0], code.header.as_bytes(), overwrite)?;
    write_atomic(&paths[1], code.source.as_bytes(), overwrite)?;
    Ok(paths)
}
