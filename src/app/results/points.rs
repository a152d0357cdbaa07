//! What the result figures plot, computed once per trained model (never per frame):
//! every point with its set, temperature group, nominal rate ω_c, error Δω and the
//! model's compensated rate ω̂; and the learned Δω over a (u, T) grid.

use crate::calib::{DEFAULT_GROUP_TOL_C, Nominal, group_by_temperature};
use crate::points::{CalibrationPoint, SetRole};

/// One point as the result figures see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointResult {
    /// Modelling or verification.
    pub set: SetRole,
    /// Index into [`ResultPoints::temps_c`].
    pub group: usize,
    /// Mean temperature, °C.
    pub temp_c: f64,
    /// True rate ω, deg/s.
    pub rate_dps: f64,
    /// Gyro output u, V.
    pub voltage_v: f64,
    /// Nominal rate ω_c = (u − u0)/K0, deg/s (paper Eq. 2).
    pub omega_c_dps: f64,
    /// Compensated rate ω̂ from the model, deg/s, when a model is trained.
    pub rate_est_dps: Option<f64>,
}

impl PointResult {
    /// Δω = ω − ω_c, deg/s (paper Eq. 3).
    pub fn delta_dps(&self) -> f64 {
        self.rate_dps - self.omega_c_dps
    }

    /// The model's estimate of Δω, ω̂ − ω_c, deg/s.
    pub fn delta_est_dps(&self) -> Option<f64> {
        self.rate_est_dps.map(|w| w - self.omega_c_dps)
    }

    /// Residual after compensation ω − ω̂, deg/s.
    pub fn residual_dps(&self) -> Option<f64> {
        self.rate_est_dps.map(|w| self.rate_dps - w)
    }
}

/// The points of both sets, grouped by temperature.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResultPoints {
    /// Every point of the split pool.
    pub points: Vec<PointResult>,
    /// The temperature of each group, °C, ascending.
    pub temps_c: Vec<f64>,
}

impl ResultPoints {
    /// Build from the split pool, the nominal calibration and the model's compensated
    /// rate for a point (`None` before a model is trained).
    pub fn new(
        pool: &[CalibrationPoint],
        nominal: Nominal,
        rate_est: impl Fn(&CalibrationPoint) -> Option<f64>,
    ) -> Self {
        let groups = group_by_temperature(pool, DEFAULT_GROUP_TOL_C);
        let mut group_of = vec![0; pool.len()];
        for (g, group) in groups.iter().enumerate() {
            for &i in &group.indices {
                group_of[i] = g;
            }
        }
        let points = pool
            .iter()
            .zip(group_of)
            .filter_map(|(p, group)| {
                Some(PointResult {
                    set: p.set?,
                    group,
                    temp_c: p.temperature_c,
                    rate_dps: p.rate_dps,
                    voltage_v: p.voltage_v,
                    omega_c_dps: nominal.omega_c_dps(p.voltage_v),
                    rate_est_dps: rate_est(p),
                })
            })
            .collect();
        Self {
            points,
            temps_c: groups.iter().map(|g| g.temp_c).collect(),
        }
    }

    /// Lowest and highest group temperature, °C (for the colour ramp).
    pub fn temp_range_c(&self) -> (f64, f64) {
        let lo = self.temps_c.first().copied().unwrap_or(0.0);
        let hi = self.temps_c.last().copied().unwrap_or(1.0);
        (lo, hi)
    }

    /// The points of one set and one temperature group, sorted by rate (for lines).
    pub fn curve(&self, set: Option<SetRole>, group: usize) -> Vec<PointResult> {
        let mut v: Vec<PointResult> = self
            .points
            .iter()
            .filter(|p| p.group == group && set.is_none_or(|s| p.set == s))
            .copied()
            .collect();
        v.sort_by(|a, b| a.rate_dps.total_cmp(&b.rate_dps));
        v
    }

    /// Range of u and T over the points, for the Δω map.
    pub fn input_box(&self) -> Option<([f64; 2], [f64; 2])> {
        let mut it = self.points.iter();
        let first = it.next()?;
        let mut u = [first.voltage_v; 2];
        let mut t = [first.temp_c; 2];
        for p in it {
            u = [u[0].min(p.voltage_v), u[1].max(p.voltage_v)];
            t = [t[0].min(p.temp_c), t[1].max(p.temp_c)];
        }
        Some((u, t))
    }
}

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
