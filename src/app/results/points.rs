//! What the result figures plot, computed once per trained model (never per frame):
//! every point with its set, temperature group, nominal rate ω_c, error Δω and the
//! model's compensated rate ω̂; and the learned Δω over a (u, T) grid.

pub use crate::figure::data::{Evaluated as ResultPoints, EvaluatedPoint as PointResult};

/// The learned Δω on a regular (u, T) grid, for the map.
#[derive(Clone, Debug, PartialEq)]
pub struct DeltaMap {
    /// Columns (u steps).
    pub cols: usize,
    /// Rows (T steps).
    pub rows: usize,
    /// u of the first column and step, V.
    pub u0_v: f64,
    /// Step in u, V.
    pub du_v: f64,
    /// T of the first row, °C.
    pub t0_c: f64,
    /// Step in T, °C.
    pub dt_c: f64,
    /// Δω̂ at each cell, row-major from the lowest T, deg/s.
    pub values_dps: Vec<f64>,
}

impl DeltaMap {
    /// Sample `delta_est(u, T)` over the box on a `cols × rows` grid (cell centres).
    pub fn sample(
        u_v: [f64; 2],
        t_c: [f64; 2],
        cols: usize,
        rows: usize,
        delta_est: impl Fn(f64, f64) -> f64,
    ) -> Self {
        let du_v = (u_v[1] - u_v[0]) / cols as f64;
        let dt_c = (t_c[1] - t_c[0]) / rows as f64;
        let mut values_dps = Vec::with_capacity(cols * rows);
        for r in 0..rows {
            let t = t_c[0] + (r as f64 + 0.5) * dt_c;
            for c in 0..cols {
                values_dps.push(delta_est(u_v[0] + (c as f64 + 0.5) * du_v, t));
            }
        }
        Self {
            cols,
            rows,
            u0_v: u_v[0],
            du_v,
            t0_c: t_c[0],
            dt_c,
            values_dps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_cells_sample_the_function_at_their_centres() {
        let m = DeltaMap::sample([0.0, 2.0], [10.0, 30.0], 2, 2, |u, t| u + t);
        assert_eq!(m.values_dps, vec![15.5, 16.5, 25.5, 26.5]);
    }
}
