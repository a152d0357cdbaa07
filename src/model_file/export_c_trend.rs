//! The C code of a model's trend: the polynomial's ([`export_c::trend`](super::export_c::trend))
//! or the physical one's, `asin((u − u0(t'))/kd(t'))/kg(t')` with `asin` (double) or
//! `asinf` (float), the operations in the order of [`PhysicalModel::predict`] and
//! [`PhysicalModel::predict_f32`].
//!
//! Off the sensor curve (`|u − u0| > kd`) the arcsine has no value: `fogcal_trend`
//! takes it at ±1 (the curve's end, never NaN) and `fogcal_in_range` returns 0 there,
//! so firmware reports the reading as out of range.

use std::fmt::Write as _;

use super::export_c::Precision;
use crate::trend::{PhysicalModel, Trend};

/// The trend's constants and `static ty fogcal_trend(ty u_v, ty t_c)`.
pub(crate) fn trend_code(s: &mut String, t: &Trend, precision: Precision) {
    match t {
        Trend::Polynomial(p) => super::export_c::trend(s, p, precision),
        Trend::Physical(p) => physical(s, p, precision),
    }
}

/// The extra condition of `fogcal_in_range` for the trend (empty for a polynomial).
pub(super) fn domain_condition(t: Option<&Trend>) -> &'static str {
    match t {
        Some(Trend::Physical(_)) => "\n        && fogcal_trend_on_curve(u_v, t_c)",
        _ => "",
    }
}

/// A one-line description for the file's comment.
pub(super) fn describe(t: &Trend) -> String {
    match t {
        Trend::Polynomial(p) => format!(", on a polynomial trend of degree {}", p.degree()),
        Trend::Physical(p) => format!(
            ", on the physical trend (inverse of Eq. 1, u0, kd, kg of degree {} in T)",
            p.degree()
        ),
    }
}

fn physical(s: &mut String, p: &PhysicalModel, precision: Precision) {
    let ty = precision.c_type();
    let lit = |x: f64| precision.literal(x);
    let list = |c: &[f64]| c.iter().map(|&x| lit(x)).collect::<Vec<_>>().join(", ");
    let (asin, fabs) = match precision {
        Precision::F32 => ("asinf", "fabsf"),
        Precision::F64 => ("asin", "fabs"),
    };
    let d = p.degree();
    let [lo, hi] = p.t_range_c();
    let (zero, one, two) = (lit(0.0), lit(1.0), lit(2.0));
    let nominal = match p.nominal() {
        Some(n) => format!(" - (u_v - {}) / {}", lit(n.u0_v), lit(n.k0_v_per_dps)),
        None => String::new(),
    };
    let _ = write!(
        s,
        "#include <math.h>\n\n\
         /* Physical trend (paper Eq. 1 inverted): asin((u - u0)/kd)/kg with u0 (V), kd (V)\n \
         * and kg (rad per deg/s) sums of c_k T_k(t'), k <= {d}, T_k the Chebyshev\n \
         * polynomials and t' = (2t - (max + min))/(max - min) by the modelling range (0 for\n \
         * a constant one){minus}. Off the curve, |u - u0| > kd, the arcsine is taken\n \
         * at +-1 and fogcal_in_range returns 0. */\n\
         #define FOGCAL_TREND_DEGREE {d}\n\
         static const {ty} fogcal_trend_t_sum = {sum};\n\
         static const {ty} fogcal_trend_t_width = {width};\n\
         static const {ty} fogcal_trend_u0[FOGCAL_TREND_DEGREE + 1] = {{{u0}}};\n\
         static const {ty} fogcal_trend_kd[FOGCAL_TREND_DEGREE + 1] = {{{kd}}};\n\
         static const {ty} fogcal_trend_kg[FOGCAL_TREND_DEGREE + 1] = {{{kg}}};\n\n\
         /* u0, kd, kg at t_c. */\n\
         static void fogcal_trend_parameters({ty} t_c, {ty} *p)\n{{\n\
         \x20   const {ty} x = fogcal_trend_t_width > {zero}\n\
         \x20       ? ({two} * t_c - fogcal_trend_t_sum) / fogcal_trend_t_width : {zero};\n\
         \x20   {ty} b[FOGCAL_TREND_DEGREE + 1];\n\
         \x20   int k;\n\
         \x20   b[0] = {one};\n\
         \x20   if (FOGCAL_TREND_DEGREE >= 1) {{\n\
         \x20       b[1] = x;\n\
         \x20   }}\n\
         \x20   for (k = 2; k <= FOGCAL_TREND_DEGREE; ++k) {{\n\
         \x20       b[k] = {two} * x * b[k - 1] - b[k - 2];\n\
         \x20   }}\n\
         \x20   p[0] = {zero};\n\
         \x20   p[1] = {zero};\n\
         \x20   p[2] = {zero};\n\
         \x20   for (k = 0; k <= FOGCAL_TREND_DEGREE; ++k) {{\n\
         \x20       p[0] += b[k] * fogcal_trend_u0[k];\n\
         \x20       p[1] += b[k] * fogcal_trend_kd[k];\n\
         \x20       p[2] += b[k] * fogcal_trend_kg[k];\n\
         \x20   }}\n}}\n\n\
         static {ty} fogcal_trend({ty} u_v, {ty} t_c)\n{{\n\
         \x20   {ty} p[3];\n\
         \x20   {ty} z;\n\
         \x20   fogcal_trend_parameters(t_c, p);\n\
         \x20   z = (u_v - p[0]) / p[1];\n\
         \x20   if (z > {one}) {{\n\
         \x20       z = {one};\n\
         \x20   }} else if (z < -{one}) {{\n\
         \x20       z = -{one};\n\
         \x20   }}\n\
         \x20   return {asin}(z) / p[2]{nominal};\n}}\n\n\
         /* 1 when the reading lies on the sensor curve at t_c, |u - u0| <= kd. */\n\
         static int fogcal_trend_on_curve({ty} u_v, {ty} t_c)\n{{\n\
         \x20   {ty} p[3];\n\
         \x20   fogcal_trend_parameters(t_c, p);\n\
         \x20   return {fabs}(u_v - p[0]) <= {fabs}(p[1]);\n}}\n\n",
        minus = if p.nominal().is_some() {
            ", less the nominal rate (u - u0_nom)/K0 (the error target)"
        } else {
            ""
        },
        sum = lit(hi + lo),
        width = lit(hi - lo),
        u0 = list(p.u0_v()),
        kd = list(p.kd_v()),
        kg = list(p.kg_rad_per_dps()),
    );
}
