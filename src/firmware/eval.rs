//! The record evaluated in `f32`, the same operations in the same order as
//! `fogcal_eval.c` (what `fogcal apply --model calibration.bin` and `fogcal record
//! verify` use).
//!
//! ```text
//! x_u = (u − offset_u)/half_u,  x_T = (T − offset_T)/half_T
//! y   = trend(u, T) + (Σ_j w_j·exp(−(b²·(d_u² + d_T²))) + b2),  d = x − c_j
//! ω̂   = (u − u0)/K0 + y   (target error),   ω̂ = y   (target rate)
//! ```
//! The trend `Σ_{i+j≤d} c_ij·T_i(u')·T_j(T')` is evaluated by Clenshaw's recurrence
//! (`b_k = c_k + 2x·b_(k+1) − b_(k+2)`, sum `c_0 + x·b_1 − b_2`), first along u for
//! each j, then along T: (d + 1)(d + 2)/2 multiply-adds and no power table.
//!
//! The physical trend `asin(z)/kg(T) − (u − u0_nom)/K0_nom`, `z = (u − u0(T))/kd(T)`,
//! evaluates u0, kd and kg by the same recurrence in T; a reading with |z| > 1 lies off
//! the sensor curve, where the arcsine is taken at z = ±1 and the reading is out of
//! range (the policy decides value and status as outside the range box).
//!
//! `FMA = true` fuses every `a·b + c` into one rounding (`f32::mul_add`), as a
//! compiler that contracts floating-point expressions does on a Cortex-M4F (VFMA);
//! the float32 bound covers both.

use super::layout::MAX_TREND_DEGREE;
use super::policy::{OutOfRange, Status};
use super::record::{ChebyshevTrend, EvalBlock, PhysicalTrend, RecordTrend};
use crate::model_file::Target;

/// `a·b + c`, fused when `FMA`.
#[inline(always)]
fn madd<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Clenshaw's sum `Σ_k c_k·T_k(x)` of the Chebyshev series `c` (at least one term).
#[inline]
fn clenshaw<const FMA: bool>(c: &[f32], x: f32) -> f32 {
    let x2 = x + x;
    let (mut b1, mut b2) = (0.0f32, 0.0f32);
    for k in (1..c.len()).rev() {
        let b0 = madd::<FMA>(x2, b1, c[k]) - b2;
        b2 = b1;
        b1 = b0;
    }
    madd::<FMA>(x, b1, c.first().copied().unwrap_or(0.0)) - b2
}

/// `(2x − sum)/width`, 0 for a constant input (width 0).
#[inline]
fn scale(x: f32, [sum, width]: [f32; 2]) -> f32 {
    if width > 0.0 {
        (2.0 * x - sum) / width
    } else {
        0.0
    }
}

/// The trend at (u, T), and whether (u, T) lies on the sensor curve (always for a
/// polynomial).
fn trend<const FMA: bool>(t: &RecordTrend, u_v: f32, t_c: f32) -> (f32, bool) {
    match t {
        RecordTrend::Polynomial(p) => (polynomial::<FMA>(p, u_v, t_c), true),
        RecordTrend::Physical(p) => physical::<FMA>(p, u_v, t_c),
    }
}

/// The physical trend at (u, T) and whether |z| ≤ 1 (false for a NaN z).
fn physical<const FMA: bool>(t: &PhysicalTrend, u_v: f32, t_c: f32) -> (f32, bool) {
    let xt = scale(t_c, t.t_scale);
    let u0 = clenshaw::<FMA>(&t.u0_v, xt);
    let kd = clenshaw::<FMA>(&t.kd_v, xt);
    let kg = clenshaw::<FMA>(&t.kg_rad_per_dps, xt);
    let z = (u_v - u0) / kd;
    let on_curve = (-1.0..=1.0).contains(&z);
    // As the C's two comparisons: a NaN z stays NaN.
    let rate = z.clamp(-1.0, 1.0).asin() / kg;
    let [k0, u0_nom] = t.nominal;
    let rate = if k0 != 0.0 {
        rate - (u_v - u0_nom) / k0
    } else {
        rate
    };
    (rate, on_curve)
}

/// The polynomial trend at (u, T).
fn polynomial<const FMA: bool>(t: &ChebyshevTrend, u_v: f32, t_c: f32) -> f32 {
    let xu = scale(u_v, t.u_scale);
    let xt = scale(t_c, t.t_scale);
    let d = t.degree.min(MAX_TREND_DEGREE);
    let mut along_t = [0.0f32; MAX_TREND_DEGREE + 1];
    let mut start = 0;
    for (j, a) in along_t.iter_mut().enumerate().take(d + 1) {
        let n = d - j + 1;
        *a = clenshaw::<FMA>(&t.coefficients[start..start + n], xu);
        start += n;
    }
    clenshaw::<FMA>(&along_t[..=d], xt)
}

/// The compensated rate at (u, T) with no range check, deg/s.
pub fn rate_unchecked<const FMA: bool>(e: &EvalBlock, u_v: f32, t_c: f32) -> f32 {
    rate_on_curve::<FMA>(e, u_v, t_c).0
}

/// The compensated rate at (u, T) with no range check, deg/s, and whether (u, T) lies
/// on the trend's sensor curve.
fn rate_on_curve<const FMA: bool>(e: &EvalBlock, u_v: f32, t_c: f32) -> (f32, bool) {
    let x0 = (u_v - e.offset[0]) / e.half_range[0];
    let x1 = (t_c - e.offset[1]) / e.half_range[1];
    let mut acc = 0.0f32;
    for n in &e.neurons {
        let d0 = x0 - n.centre[0];
        let d1 = x1 - n.centre[1];
        let r2 = madd::<FMA>(d0, d0, d1 * d1);
        acc = madd::<FMA>(n.weight, (-(e.b2 * r2)).exp(), acc);
    }
    let network = acc + e.output_bias;
    let (y, on_curve) = match &e.trend {
        Some(t) => {
            let (trend, on_curve) = trend::<FMA>(t, u_v, t_c);
            (trend + network, on_curve)
        }
        None => (network, true),
    };
    let rate = match e.target {
        Target::Error => (u_v - e.u0) / e.k0 + y,
        Target::Rate => y,
    };
    (rate, on_curve)
}

/// The compensated rate and status at (u in V, T in °C) under the record's policy:
/// `fogcal_eval` in Rust.
pub fn eval<const FMA: bool>(e: &EvalBlock, u_v: f32, t_c: f32) -> (f32, Status) {
    if !u_v.is_finite() || !t_c.is_finite() {
        return (f32::NAN, Status::InvalidInput);
    }
    let [u_lo, u_hi, t_lo, t_hi] = e.range;
    let inside = u_lo <= u_v && u_v <= u_hi && t_lo <= t_c && t_c <= t_hi;
    if inside {
        let (rate, on_curve) = rate_on_curve::<FMA>(e, u_v, t_c);
        return match (on_curve, e.policy) {
            (true, _) => (rate, Status::Ok),
            (false, OutOfRange::Clamp) => (rate, Status::Clamped),
            (false, OutOfRange::Extrapolate) => (rate, Status::OutOfRange),
            (false, OutOfRange::Nan) => (f32::NAN, Status::OutOfRange),
        };
    }
    match e.policy {
        OutOfRange::Clamp => {
            let u = u_v.max(u_lo).min(u_hi);
            let t = t_c.max(t_lo).min(t_hi);
            (rate_unchecked::<FMA>(e, u, t), Status::Clamped)
        }
        OutOfRange::Extrapolate => (rate_unchecked::<FMA>(e, u_v, t_c), Status::OutOfRange),
        OutOfRange::Nan => (f32::NAN, Status::OutOfRange),
    }
}
