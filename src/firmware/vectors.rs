//! Test vectors, `vectors.csv`: `u_v,t_c,rate_dps,status` with the status as its
//! integer code and non-finite values written `nan`/`inf`/`-inf`; inputs across the
//! in-range box, on its edges, beyond it (10 % of its span and a failed sensor's
//! 273 °C) and NaN/infinite.

use std::fmt::Write as _;

use super::eval::eval;
use super::policy::Status;
use super::record::EvalBlock;

/// The header line of `vectors.csv`.
pub const VECTORS_HEADER: &str = "u_v,t_c,rate_dps,status";

/// The inputs of `vectors.csv` for the in-range box `range` (`[u_lo, u_hi, t_lo, t_hi]`).
pub fn vector_inputs(range: [f32; 4]) -> Vec<(f32, f32)> {
    let [u_lo, u_hi, t_lo, t_hi] = range;
    let (du, dt) = (u_hi - u_lo, t_hi - t_lo);
    let mut out = Vec::new();
    // A 5 × 5 grid from edge to edge.
    // The last step lands on the upper edge exactly (f32 rounding of lo + span
    // could pass it).
    let step = |lo: f32, hi: f32, k: usize| {
        if k == 4 {
            hi
        } else {
            lo + (hi - lo) * k as f32 / 4.0
        }
    };
    for i in 0..5 {
        for j in 0..5 {
            out.push((step(u_lo, u_hi, i), step(t_lo, t_hi, j)));
        }
    }
    let (u_mid, t_mid) = (u_lo + 0.5 * du, t_lo + 0.5 * dt);
    for (u, t) in [
        (u_lo - 0.1 * du, t_mid),
        (u_hi + 0.1 * du, t_mid),
        (u_mid, t_lo - 0.1 * dt),
        (u_mid, t_hi + 0.1 * dt),
        (u_hi + 0.1 * du, t_hi + 0.1 * dt),
        (u_mid, 273.0),
        (u_mid, f32::NAN),
        (f32::NAN, t_mid),
        (u_mid, f32::INFINITY),
        (f32::NEG_INFINITY, t_mid),
    ] {
        out.push((u, t));
    }
    out
}

/// A real as `vectors.csv` spells it: shortest round-trip digits, `nan`, `inf`, `-inf`.
fn number(x: f32) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{x:e}")
    }
}

/// `vectors.csv` of the record block `e`: each input's rate and status by the Rust
/// float32 evaluator (no FMA).
pub fn vectors_csv(e: &EvalBlock) -> String {
    let mut s = String::from(VECTORS_HEADER);
    s.push('\n');
    for (u, t) in vector_inputs(e.range) {
        let (rate, status) = eval::<false>(e, u, t);
        let _ = writeln!(
            s,
            "{},{},{},{}",
            number(u),
            number(t),
            number(rate),
            status.code()
        );
    }
    s
}

/// Parse `vectors.csv` text back into (u, T, rate, status); `None` on a malformed line.
pub fn parse_vectors(text: &str) -> Option<Vec<(f32, f32, f32, Status)>> {
    let mut lines = text.lines();
    if lines.next()? != VECTORS_HEADER {
        return None;
    }
    let num = |s: &str| -> Option<f32> {
        match s {
            "nan" => Some(f32::NAN),
            "inf" => Some(f32::INFINITY),
            "-inf" => Some(f32::NEG_INFINITY),
            _ => s.parse().ok(),
        }
    };
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != 4 {
                return None;
            }
            let status = Status::from_code(f[3].parse().ok()?)?;
            Some((num(f[0])?, num(f[1])?, num(f[2])?, status))
        })
        .collect()
}
