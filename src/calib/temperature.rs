//! Grouping calibration points by temperature.
//!
//! The experiment soaks the chamber at set points 10 °C apart (paper section 4.2), but a
//! point's mean temperature is measured, so the points of one set point scatter by a
//! few tenths of a degree (the gyro's own sensor also reads a self-heating offset).
//! Everything reported "per temperature" (nominal calibration at 20 °C, Δω statistics,
//! scale-factor figures, hold-out splits) works on the groups found here.

use serde::{Deserialize, Serialize};

use crate::points::CalibrationPoint;

/// Default grouping tolerance, °C: points whose sorted temperatures are no more than
/// this far apart belong to the same group. Well below the paper's 10 °C step and well
/// above the spread of a soaked chamber.
pub const DEFAULT_GROUP_TOL_C: f64 = 2.0;

/// The points measured at one chamber temperature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TemperatureGroup {
    /// Mean of the points' temperatures, °C (the group's label).
    pub temp_c: f64,
    /// Lowest point temperature in the group, °C.
    pub min_temp_c: f64,
    /// Highest point temperature in the group, °C.
    pub max_temp_c: f64,
    /// Indices into the slice that was grouped, ascending.
    pub indices: Vec<usize>,
}

impl TemperatureGroup {
    /// The group's points, in index order.
    pub fn points<'a>(
        &'a self,
        points: &'a [CalibrationPoint],
    ) -> impl Iterator<Item = &'a CalibrationPoint> + 'a {
        self.indices.iter().filter_map(move |&i| points.get(i))
    }
}

/// Cluster `points` by temperature: sort the temperatures, and start a new group
/// wherever two neighbours differ by more than `tol_c` (single-linkage clustering with
/// a gap threshold). Groups come out in ascending temperature.
///
/// Temperatures are expected to be finite (the points file guarantees it); a
/// non-finite temperature ends up in a group of its own, after the finite ones.
/// Empty input gives no groups.
pub fn group_by_temperature(points: &[CalibrationPoint], tol_c: f64) -> Vec<TemperatureGroup> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].temperature_c.total_cmp(&points[b].temperature_c));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut prev_t = f64::NAN;
    for i in order {
        let t = points[i].temperature_c;
        // The guard is false when either temperature is NaN, which opens a new group.
        match groups.last_mut() {
            Some(g) if (t - prev_t).abs() <= tol_c => g.push(i),
            _ => groups.push(vec![i]),
        }
        prev_t = t;
    }
    groups
        .into_iter()
        .map(|mut indices| {
            indices.sort_unstable();
            let temps = || indices.iter().map(|&i| points[i].temperature_c);
            TemperatureGroup {
                temp_c: temps().sum::<f64>() / indices.len() as f64,
                min_temp_c: temps().fold(f64::INFINITY, f64::min),
                max_temp_c: temps().fold(f64::NEG_INFINITY, f64::max),
                indices,
            }
        })
        .collect()
}

/// The group whose mean temperature is nearest `temp_c` (the lower one on a tie), or
/// `None` when there are no groups.
pub fn nearest_group(groups: &[TemperatureGroup], temp_c: f64) -> Option<&TemperatureGroup> {
    groups.iter().min_by(|a, b| {
        (a.temp_c - temp_c)
            .abs()
            .total_cmp(&(b.temp_c - temp_c).abs())
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A point at temperature `t`, rate `w`, voltage `u`, with no command rate.
    pub(crate) fn pt(t: f64, w: f64, u: f64) -> CalibrationPoint {
        CalibrationPoint {
            temperature_c: t,
            rate_dps: w,
            voltage_v: u,
            voltage_std_v: 1e-3,
            samples: 100,
            t_start_s: 0.0,
            t_end_s: 5.0,
            command_dps: None,
            temp_span_c: 0.05,
            temp_stable: true,
            set: None,
        }
    }

    #[test]
    fn groups_scattered_soak_temperatures_by_set_point() {
        let temps = [19.8, -30.2, 20.3, 40.0, -29.9, 20.1, 39.6];
        let points: Vec<_> = temps.iter().map(|&t| pt(t, 0.0, 0.0)).collect();
        let groups = group_by_temperature(&points, DEFAULT_GROUP_TOL_C);
        let idx: Vec<_> = groups.iter().map(|g| g.indices.clone()).collect();
        assert_eq!(idx, vec![vec![1, 4], vec![0, 2, 5], vec![3, 6]]);
        approx::assert_abs_diff_eq!(
            groups[1].temp_c,
            (19.8 + 20.3 + 20.1) / 3.0,
            epsilon = 1e-12
        );
        assert_eq!(groups[1].min_temp_c, 19.8);
        assert_eq!(groups[1].max_temp_c, 20.3);
    }

    #[test]
    fn finds_the_group_nearest_twenty_degrees() {
        let points: Vec<_> = [10.0, 30.0, 18.5]
            .iter()
            .map(|&t| pt(t, 0.0, 0.0))
            .collect();
        let groups = group_by_temperature(&points, 0.5);
        assert_eq!(groups.len(), 3);
        let g = nearest_group(&groups, 20.0).unwrap();
        assert_eq!(g.indices, vec![2]);
        assert!(nearest_group(&[], 20.0).is_none());
    }

    #[test]
    fn puts_a_nan_temperature_in_a_group_of_its_own() {
        let points: Vec<_> = [20.0, f64::NAN, 20.1]
            .iter()
            .map(|&t| pt(t, 0.0, 0.0))
            .collect();
        let groups = group_by_temperature(&points, 2.0);
        assert_eq!(groups.len(), 2);
        assert_eq!(groups[0].indices, vec![0, 2]);
        assert_eq!(groups[1].indices, vec![1]);
    }
}
