//! Chamber air and gyro internal temperature over a run, in closed form.
//!
//! The chamber air follows its target (set point plus the controller's static error)
//! with a first-order lag of time constant τc; the gyro's internal temperature follows
//! the chamber air plus its self-heating with its own lag τg. For a target stepped at
//! `t0`, with `D = c(t0) − S` and `x = t − t0`:
//!
//! - chamber: `c(t) = S + D·e^(−x/τc)`
//! - gyro:    `g(t) = S + h + P·e^(−x/τc) + (g(t0) − S − h − P)·e^(−x/τg)`,
//!   `P = D·τc/(τc − τg)` (and `g = S + h + (g(t0) − S − h + D·x/τ)·e^(−x/τ)` when
//!   τc = τg = τ).
//!
//! The closed form lets any sample of either log be computed on its own, so both logs
//! stream without integrating anything.

/// One constant-target interval of the chamber, from a set-point step to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ThermalSegment {
    /// Time the target was applied, s (run clock).
    pub t0_s: f64,
    /// Chamber air target S (set point + control offset), °C.
    pub target_c: f64,
    /// Chamber air at `t0_s`, °C.
    pub chamber0_c: f64,
    /// Gyro internal temperature at `t0_s`, °C.
    pub gyro0_c: f64,
}

/// The thermal history of one run: consecutive segments, each starting where the
/// previous one left off.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ThermalTrack {
    segments: Vec<ThermalSegment>,
    chamber_tau_s: f64,
    gyro_tau_s: f64,
    self_heating_c: f64,
}

/// Temperatures at one instant, °C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Temperatures {
    /// Chamber air.
    pub chamber_c: f64,
    /// Gyro internal.
    pub gyro_c: f64,
}

impl ThermalTrack {
    /// Start at `t0_s` with the chamber at `ambient_c` and the gyro warmed by its
    /// self-heating above it (powered long before), chamber already aimed at
    /// `first_target_c`.
    pub fn new(
        t0_s: f64,
        ambient_c: f64,
        first_target_c: f64,
        chamber_tau_s: f64,
        gyro_tau_s: f64,
        self_heating_c: f64,
    ) -> Self {
        Self {
            segments: vec![ThermalSegment {
                t0_s,
                target_c: first_target_c,
                chamber0_c: ambient_c,
                gyro0_c: ambient_c + self_heating_c,
            }],
            chamber_tau_s,
            gyro_tau_s,
            self_heating_c,
        }
    }

    /// Step the chamber target to `target_c` at `t_s` (after the last step).
    pub fn step(&mut self, t_s: f64, target_c: f64) {
        let now = self.at(t_s);
        self.segments.push(ThermalSegment {
            t0_s: t_s,
            target_c,
            chamber0_c: now.chamber_c,
            gyro0_c: now.gyro_c,
        });
    }

    /// Chamber and gyro temperatures at `t_s` (before the first step: the first
    /// segment's starting values).
    pub fn at(&self, t_s: f64) -> Temperatures {
        let i = self.segments.partition_point(|s| s.t0_s <= t_s);
        // `new` creates one segment, so `segments` is never empty.
        let seg = &self.segments[i.saturating_sub(1)];
        let x = (t_s - seg.t0_s).max(0.0);
        let (tc, tg, h) = (self.chamber_tau_s, self.gyro_tau_s, self.self_heating_c);
        let d = seg.chamber0_c - seg.target_c;
        let chamber_c = seg.target_c + d * (-x / tc).exp();
        let e0 = seg.gyro0_c - seg.target_c - h;
        let gyro_offset = if ((tc - tg) / tc).abs() < 1e-9 {
            (e0 + d * x / tc) * (-x / tc).exp()
        } else {
            let p = d * tc / (tc - tg);
            p * (-x / tc).exp() + (e0 - p) * (-x / tg).exp()
        };
        Temperatures {
            chamber_c,
            gyro_c: seg.target_c + h + gyro_offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Integrate the two lags with small explicit Euler steps, independently of the
    /// closed form.
    fn euler(track: &ThermalTrack, until_s: f64, dt: f64) -> Temperatures {
        let s = track.segments[0];
        let (mut c, mut g) = (s.chamber0_c, s.gyro0_c);
        let mut t = s.t0_s;
        while t < until_s - 1e-12 {
            let target = track.segments[track.segments.partition_point(|x| x.t0_s <= t) - 1];
            let dc = (target.target_c - c) / track.chamber_tau_s;
            let dg = (c + track.self_heating_c - g) / track.gyro_tau_s;
            c += dc * dt;
            g += dg * dt;
            t += dt;
        }
        Temperatures {
            chamber_c: c,
            gyro_c: g,
        }
    }

    #[test]
    fn closed_form_matches_a_numerical_integration_across_steps() {
        let mut track = ThermalTrack::new(0.0, 22.0, -30.0, 300.0, 240.0, 1.5);
        track.step(1000.0, -20.0);
        track.step(1500.0, 40.0);
        for t in [10.0, 500.0, 1000.0, 1200.0, 1700.0, 3000.0] {
            let exact = track.at(t);
            let num = euler(&track, t, 0.01);
            assert_abs_diff_eq!(exact.chamber_c, num.chamber_c, epsilon = 2e-3);
            assert_abs_diff_eq!(exact.gyro_c, num.gyro_c, epsilon = 2e-3);
        }
    }

    #[test]
    fn equal_time_constants_use_the_limit_and_stay_continuous() {
        let track = ThermalTrack::new(0.0, 22.0, -30.0, 300.0, 300.0, 1.5);
        let near = ThermalTrack::new(0.0, 22.0, -30.0, 300.0, 300.001, 1.5);
        for t in [1.0, 200.0, 900.0] {
            assert_abs_diff_eq!(track.at(t).gyro_c, near.at(t).gyro_c, epsilon = 1e-3);
        }
    }

    #[test]
    fn the_gyro_settles_above_the_chamber_by_its_self_heating() {
        let track = ThermalTrack::new(0.0, 22.0, -30.0, 300.0, 240.0, 1.5);
        let late = track.at(20_000.0);
        assert_abs_diff_eq!(late.chamber_c, -30.0, epsilon = 1e-9);
        assert_abs_diff_eq!(late.gyro_c, -28.5, epsilon = 1e-9);
    }
}
