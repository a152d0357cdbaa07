//! The points as the calibration figures see them: set, temperature group, ω, u, the
//! nominal rate ω_c and the model's compensated rate ω̂.

use crate::calib::{DEFAULT_GROUP_TOL_C, Nominal, group_by_temperature};
use crate::points::{CalibrationPoint, SetRole};

/// One point with what the figures plot of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvaluatedPoint {
    /// Modelling or verification.
    pub set: SetRole,
    /// Index into [`Evaluated::temps_c`].
    pub group: usize,
    /// Mean temperature, °C.
    pub temp_c: f64,
    /// True rate ω, deg/s.
    pub rate_dps: f64,
    /// Gyro output u, V.
    pub voltage_v: f64,
    /// Nominal rate ω_c = (u − u0)/K0, deg/s (paper Eq. 2).
    pub omega_c_dps: f64,
    /// Compensated rate ω̂, deg/s, when a model is given.
    pub rate_est_dps: Option<f64>,
}

impl EvaluatedPoint {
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

/// The points of both sets, grouped by chamber temperature.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evaluated {
    /// Every point.
    pub points: Vec<EvaluatedPoint>,
    /// The temperature of each group, °C, ascending.
    pub temps_c: Vec<f64>,
}

impl Evaluated {
    /// The modelling and verification points, grouped together by temperature
    /// (within [`DEFAULT_GROUP_TOL_C`]), with `rate_est` the model's ω̂ at a point.
    pub fn new(
        modelling: &[CalibrationPoint],
        verification: &[CalibrationPoint],
        nominal: Nominal,
        rate_est: impl Fn(&CalibrationPoint) -> Option<f64>,
    ) -> Self {
        let pool: Vec<CalibrationPoint> = modelling
            .iter()
            .map(|p| (SetRole::Modelling, p))
            .chain(verification.iter().map(|p| (SetRole::Verification, p)))
            .map(|(set, p)| CalibrationPoint {
                set: Some(set),
                ..p.clone()
            })
            .collect();
        Self::from_pool(&pool, nominal, rate_est)
    }

    /// The points of a split pool that have a set, in pool order, grouped by
    /// temperature (within [`DEFAULT_GROUP_TOL_C`]), with `rate_est` the model's ω̂.
    pub fn from_pool(
        pool: &[CalibrationPoint],
        nominal: Nominal,
        rate_est: impl Fn(&CalibrationPoint) -> Option<f64>,
    ) -> Self {
        let in_sets: Vec<CalibrationPoint> =
            pool.iter().filter(|p| p.set.is_some()).cloned().collect();
        let groups = group_by_temperature(&in_sets, DEFAULT_GROUP_TOL_C);
        let mut group_of = vec![0; in_sets.len()];
        for (g, group) in groups.iter().enumerate() {
            for &i in &group.indices {
                group_of[i] = g;
            }
        }
        let points = in_sets
            .iter()
            .zip(group_of)
            .filter_map(|(p, group)| {
                Some(EvaluatedPoint {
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

    /// Lowest and highest group temperature, °C (the colour ramp's ends).
    pub fn temp_range_c(&self) -> (f64, f64) {
        let lo = self.temps_c.first().copied().unwrap_or(0.0);
        let hi = self.temps_c.last().copied().unwrap_or(1.0);
        (lo, hi)
    }

    /// The points of one group (of `set`, or both sets), sorted by rate.
    pub fn curve(&self, set: Option<SetRole>, group: usize) -> Vec<EvaluatedPoint> {
        let mut v: Vec<EvaluatedPoint> = self
            .points
            .iter()
            .filter(|p| p.group == group && set.is_none_or(|s| p.set == s))
            .copied()
            .collect();
        v.sort_by(|a, b| a.rate_dps.total_cmp(&b.rate_dps));
        v
    }

    /// Range of u (V) and of T (°C) over the points.
    pub fn input_box(&self) -> Option<([f64; 2], [f64; 2])> {
        let first = self.points.first()?;
        let mut u = [first.voltage_v; 2];
        let mut t = [first.temp_c; 2];
        for p in &self.points {
            u = [u[0].min(p.voltage_v), u[1].max(p.voltage_v)];
            t = [t[0].min(p.temp_c), t[1].max(p.temp_c)];
        }
        Some((u, t))
    }
}
