//! The simulated open-loop fiber-optic gyro: paper Eq. 1 with temperature-dependent
//! parameters, its factory calibration, and its thermal behaviour on the table.

use serde::{Deserialize, Serialize};

/// Reference temperature of the gyro's parameters and of the factory calibration, °C.
pub const REFERENCE_TEMP_C: f64 = 20.0;

/// Half-range of the factory calibration, deg/s: the data sheet's K0 is fitted on
/// −10, 0, +10 deg/s (paper section 2.2: "Fizoptika Corporation calibrates it on the
/// basis of ±10 deg/s").
pub const FACTORY_RANGE_DPS: f64 = 10.0;

/// A quantity that varies smoothly with the gyro's internal temperature:
/// `p(T) = p20 · (1 + tc1·(T − 20) + tc2·(T − 20)²)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelativeDrift {
    /// Value at 20 °C (in the unit of the quantity).
    pub at_20c: f64,
    /// Linear temperature coefficient, 1/°C (100 ppm/°C is `1e-4`).
    pub tc1_per_c: f64,
    /// Quadratic temperature coefficient, 1/°C².
    pub tc2_per_c2: f64,
}

impl RelativeDrift {
    /// The value at internal temperature `temp_c` (°C).
    pub fn at(&self, temp_c: f64) -> f64 {
        let dt = temp_c - REFERENCE_TEMP_C;
        self.at_20c * (1.0 + self.tc1_per_c * dt + self.tc2_per_c2 * dt * dt)
    }
}

/// The zero-rate output u0 as a function of the gyro's internal temperature:
/// `u0(T) = u0_20 + d1·(T − 20) + d2·(T − 20)²`, volts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BiasDrift {
    /// u0 at 20 °C, V.
    pub at_20c_v: f64,
    /// Linear drift, V/°C.
    pub d1_v_per_c: f64,
    /// Quadratic drift, V/°C².
    pub d2_v_per_c2: f64,
}

impl BiasDrift {
    /// u0 at internal temperature `temp_c` (°C), V.
    pub fn at(&self, temp_c: f64) -> f64 {
        let dt = temp_c - REFERENCE_TEMP_C;
        self.at_20c_v + self.d1_v_per_c * dt + self.d2_v_per_c2 * dt * dt
    }
}

/// How the gyro's internal temperature and its temperature sensor behave.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GyroThermal {
    /// Time constant of the internal temperature following the chamber air, s
    /// (first-order lag of the housing and mount).
    pub time_constant_s: f64,
    /// Steady internal temperature above the chamber air from the gyro's own power
    /// dissipation, °C.
    pub self_heating_c: f64,
    /// Standard deviation of the temperature sensor's noise, °C.
    pub sensor_noise_c: f64,
    /// Resolution of the temperature sensor, °C (readings are multiples of it).
    pub sensor_resolution_c: f64,
}

/// Soft saturation of the output amplifier: `u_out = L·tanh(u_in/L)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SoftSaturation {
    /// The level `L` the output approaches, V (> 0).
    pub limit_v: f64,
}

/// A step of the electronics' bias with temperature:
/// `Δu0(T) = step_v / (1 + exp(−(T − at_c)/width_c))`, a smoothed step of `step_v`
/// at internal temperature `at_c`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BiasStep {
    /// Height of the step, V.
    pub step_v: f64,
    /// Internal temperature of its middle, °C.
    pub at_c: f64,
    /// Width of the transition, °C (> 0).
    pub width_c: f64,
}

impl BiasStep {
    /// The bias added at internal temperature `temp_c`, V.
    pub fn at(&self, temp_c: f64) -> f64 {
        self.step_v / (1.0 + (-(temp_c - self.at_c) / self.width_c).exp())
    }
}

/// A simulated open-loop fiber-optic gyro.
///
/// Output voltage (paper Eq. 1): `u = u0(T) + kd(T)·sin(kg(T)·ω) + n`, with ω the true
/// input rate in deg/s, T the gyro's internal temperature in °C, `kg` in rad per deg/s
/// (radians inside the sine), and `n` white noise of standard deviation
/// [`noise_sigma_v`](Self::noise_sigma_v). Each rate plateau also carries a constant
/// run-to-run repeatability offset drawn with standard deviation
/// [`repeatability_sigma_v`](Self::repeatability_sigma_v).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GyroModel {
    /// A short name for reports (`default`, `alternate`).
    pub name: String,
    /// Zero-rate output u0(T), V.
    pub u0: BiasDrift,
    /// Circuit scale factor kd(T), V.
    pub kd: RelativeDrift,
    /// Optical scale factor kg(T), rad per deg/s.
    pub kg: RelativeDrift,
    /// White output noise, V (standard deviation per sample).
    pub noise_sigma_v: f64,
    /// Run-to-run repeatability of the mean output of a plateau, V (standard deviation).
    pub repeatability_sigma_v: f64,
    /// Internal temperature and temperature sensor.
    pub thermal: GyroThermal,
    /// Soft saturation of the output amplifier, applied to the noise-free output
    /// (absent: a linear amplifier).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub saturation: Option<SoftSaturation>,
    /// A step of the electronics' bias with temperature, added to u0 (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_step: Option<BiasStep>,
}

/// The factory ("data sheet") calibration: the least-squares line through the
/// noise-free output at −10, 0, +10 deg/s at 20 °C (paper Eq. 2, `K0 = kd·kg` to first
/// order).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FactoryCalibration {
    /// Nominal scale factor K0, V per deg/s.
    pub k0_v_per_dps: f64,
    /// Zero-rate output u0, V.
    pub u0_v: f64,
    /// Internal temperature the calibration was made at, °C.
    pub temp_c: f64,
    /// The calibration rates, deg/s.
    pub rates_dps: Vec<f64>,
}

impl FactoryCalibration {
    /// Nominal rate `ω_c = (u − u0)/K0` (paper Eq. 2), deg/s.
    pub fn nominal_rate_dps(&self, voltage_v: f64) -> f64 {
        (voltage_v - self.u0_v) / self.k0_v_per_dps
    }

    /// Angular-rate error `Δω = ω − ω_c` (paper Eq. 3), deg/s.
    pub fn rate_error_dps(&self, rate_dps: f64, voltage_v: f64) -> f64 {
        rate_dps - self.nominal_rate_dps(voltage_v)
    }
}

impl Default for GyroModel {
    /// A VG095M-like gyro: kg = 2.104e-3 rad per deg/s (so the factory calibration
    /// leaves Δω ≈ ±19.5 deg/s at ±300 deg/s, as in the paper's section 4.4),
    /// kd = 4 V (K0 ≈ 8.4 mV per deg/s), u0 drift 0.12 mV/°C, scale-factor temperature
    /// coefficients of order 100 ppm/°C, 1 mV output noise.
    fn default() -> Self {
        Self {
            name: "default".to_owned(),
            u0: BiasDrift {
                at_20c_v: 0.0125,
                d1_v_per_c: 0.12e-3,
                d2_v_per_c2: 1.5e-6,
            },
            kd: RelativeDrift {
                at_20c: 4.0,
                tc1_per_c: 150e-6,
                tc2_per_c2: 1.2e-6,
            },
            kg: RelativeDrift {
                at_20c: 2.104e-3,
                tc1_per_c: -110e-6,
                tc2_per_c2: 0.6e-6,
            },
            noise_sigma_v: 1.0e-3,
            repeatability_sigma_v: 20e-6,
            thermal: GyroThermal {
                time_constant_s: 240.0,
                self_heating_c: 1.5,
                sensor_noise_c: 0.02,
                sensor_resolution_c: 0.0625,
            },
            saturation: None,
            bias_step: None,
        }
    }
}

impl GyroModel {
    /// The default gyro with rough electronics, whose rate error is far from a
    /// low-order polynomial: the output amplifier saturates softly at 3 V
    /// (`u = 3·tanh(u_lin/3)`, about 0.4 V short at 300 deg/s), and the bias steps
    /// by 2 mV (0.24 deg/s) over about a degree at 15 °C internal temperature,
    /// between the 10 and 20 °C set points.
    pub fn rough() -> Self {
        Self {
            name: "rough".to_owned(),
            saturation: Some(SoftSaturation { limit_v: 3.0 }),
            bias_step: Some(BiasStep {
                step_v: 2.0e-3,
                at_c: 15.0,
                width_c: 0.3,
            }),
            ..Self::default()
        }
    }

    /// A different gyro of the same kind, for showing that a method transfers:
    /// a shorter coil (kg = 1.8e-3 rad per deg/s), a stronger circuit gain (kd = 5 V),
    /// temperature coefficients about twice the default's, and twice the noise.
    pub fn alternate() -> Self {
        Self {
            name: "alternate".to_owned(),
            u0: BiasDrift {
                at_20c_v: -0.0210,
                d1_v_per_c: -0.25e-3,
                d2_v_per_c2: 3.0e-6,
            },
            kd: RelativeDrift {
                at_20c: 5.0,
                tc1_per_c: 320e-6,
                tc2_per_c2: -2.5e-6,
            },
            kg: RelativeDrift {
                at_20c: 1.8e-3,
                tc1_per_c: -240e-6,
                tc2_per_c2: 1.5e-6,
            },
            noise_sigma_v: 2.0e-3,
            repeatability_sigma_v: 40e-6,
            thermal: GyroThermal {
                time_constant_s: 300.0,
                self_heating_c: 2.0,
                sensor_noise_c: 0.03,
                sensor_resolution_c: 0.0625,
            },
            saturation: None,
            bias_step: None,
        }
    }

    /// Noise-free output voltage (paper Eq. 1) at true rate `rate_dps` (deg/s) and
    /// internal temperature `temp_c` (°C), V.
    pub fn voltage_v(&self, rate_dps: f64, temp_c: f64) -> f64 {
        let step = self.bias_step.map_or(0.0, |s| s.at(temp_c));
        let u =
            self.u0.at(temp_c) + step + self.kd.at(temp_c) * (self.kg.at(temp_c) * rate_dps).sin();
        match self.saturation {
            Some(s) => s.limit_v * (u / s.limit_v).tanh(),
            None => u,
        }
    }

    /// The rate whose noise-free output at internal temperature `temp_c` is
    /// `voltage_v`: the exact inverse of [`voltage_v`](Self::voltage_v), by bisection
    /// within ±π/(2·kg) (where the output rises monotonically with the rate); `None`
    /// when the voltage is outside the output's range there.
    pub fn inverse_rate_dps(&self, voltage_v: f64, temp_c: f64) -> Option<f64> {
        let kg = self.kg.at(temp_c);
        let kd = self.kd.at(temp_c);
        if !(kg.is_finite() && kg > 0.0 && kd > 0.0 && voltage_v.is_finite()) {
            return None;
        }
        let reach = std::f64::consts::FRAC_PI_2 / kg;
        let (mut lo, mut hi) = (-reach, reach);
        let f = |w: f64| self.voltage_v(w, temp_c) - voltage_v;
        if f(lo) > 0.0 || f(hi) < 0.0 {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if f(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The factory calibration: least squares of the noise-free output against rate at
    /// −10, 0, +10 deg/s and 20 °C internal temperature.
    pub fn factory_calibration(&self) -> FactoryCalibration {
        let rates_dps = vec![-FACTORY_RANGE_DPS, 0.0, FACTORY_RANGE_DPS];
        let n = rates_dps.len() as f64;
        let volts: Vec<f64> = rates_dps
            .iter()
            .map(|&w| self.voltage_v(w, REFERENCE_TEMP_C))
            .collect();
        let mean_w = rates_dps.iter().sum::<f64>() / n;
        let mean_u = volts.iter().sum::<f64>() / n;
        let (sxy, sxx) = rates_dps
            .iter()
            .zip(&volts)
            .fold((0.0, 0.0), |(sxy, sxx), (&w, &u)| {
                (
                    sxy + (w - mean_w) * (u - mean_u),
                    sxx + (w - mean_w) * (w - mean_w),
                )
            });
        let k0_v_per_dps = sxy / sxx;
        FactoryCalibration {
            k0_v_per_dps,
            u0_v: mean_u - k0_v_per_dps * mean_w,
            temp_c: REFERENCE_TEMP_C,
            rates_dps,
        }
    }

    /// The problems with this model's parameters, if any (each named by field).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let positive = [
            ("kd.at_20c", self.kd.at_20c),
            ("kg.at_20c", self.kg.at_20c),
            ("thermal.time_constant_s", self.thermal.time_constant_s),
            (
                "thermal.sensor_resolution_c",
                self.thermal.sensor_resolution_c,
            ),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                out.push(format!("{name} = {v}: expected a finite positive number"));
            }
        }
        let non_negative = [
            ("noise_sigma_v", self.noise_sigma_v),
            ("repeatability_sigma_v", self.repeatability_sigma_v),
            ("thermal.sensor_noise_c", self.thermal.sensor_noise_c),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                out.push(format!("{name} = {v}: expected a finite number ≥ 0"));
            }
        }
        let finite = [
            ("u0.at_20c_v", self.u0.at_20c_v),
            ("u0.d1_v_per_c", self.u0.d1_v_per_c),
            ("u0.d2_v_per_c2", self.u0.d2_v_per_c2),
            ("kd.tc1_per_c", self.kd.tc1_per_c),
            ("kd.tc2_per_c2", self.kd.tc2_per_c2),
            ("kg.tc1_per_c", self.kg.tc1_per_c),
            ("kg.tc2_per_c2", self.kg.tc2_per_c2),
            ("thermal.self_heating_c", self.thermal.self_heating_c),
        ];
        for (name, v) in finite {
            if !v.is_finite() {
                out.push(format!("{name} = {v}: expected a finite number"));
            }
        }
        if let Some(s) = self.saturation
            && !(s.limit_v.is_finite() && s.limit_v > 0.0)
        {
            out.push(format!(
                "saturation.limit_v = {}: expected a finite positive number",
                s.limit_v
            ));
        }
        if let Some(b) = self.bias_step {
            if !(b.width_c.is_finite() && b.width_c > 0.0) {
                out.push(format!(
                    "bias_step.width_c = {}: expected a finite positive number",
                    b.width_c
                ));
            }
            for (name, v) in [("bias_step.step_v", b.step_v), ("bias_step.at_c", b.at_c)] {
                if !v.is_finite() {
                    out.push(format!("{name} = {v}: expected a finite number"));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn factory_calibration_is_the_small_angle_slope_at_20c() {
        let g = GyroModel::default();
        let cal = g.factory_calibration();
        // Symmetric rates: slope = kd·sin(10·kg)/10, intercept = u0(20 °C).
        let expected = 4.0 * (10.0 * 2.104e-3_f64).sin() / 10.0;
        assert_abs_diff_eq!(cal.k0_v_per_dps, expected, epsilon = 1e-12);
        assert_abs_diff_eq!(cal.u0_v, 0.0125, epsilon = 1e-12);
        assert_abs_diff_eq!(cal.k0_v_per_dps, 8.416e-3, epsilon = 1e-5);
    }

    #[test]
    fn parameters_equal_their_20c_values_at_20c_and_drift_away_from_it() {
        let g = GyroModel::default();
        assert_abs_diff_eq!(g.kd.at(20.0), 4.0, epsilon = 1e-15);
        // 150 ppm/°C · 10 °C + 1.2 ppm/°C² · 100 °C² = 1620 ppm.
        assert_abs_diff_eq!(g.kd.at(30.0), 4.0 * (1.0 + 1620e-6), epsilon = 1e-12);
        // 0.12 mV/°C · (−50 °C) + 1.5 µV/°C² · 2500 °C².
        assert_abs_diff_eq!(g.u0.at(-30.0), 0.0125 - 6.0e-3 + 3.75e-3, epsilon = 1e-12);
    }

    #[test]
    fn the_rough_gyro_saturates_softly_and_steps_its_bias_at_15c() {
        let r = GyroModel::rough();
        let d = GyroModel::default();
        // At zero rate the bias step is the only difference: half of it at 15 °C.
        assert_abs_diff_eq!(
            r.voltage_v(0.0, 15.0),
            3.0 * ((d.voltage_v(0.0, 15.0) + 1e-3) / 3.0).tanh(),
            epsilon = 1e-15
        );
        assert_abs_diff_eq!(
            r.voltage_v(0.0, 25.0) - d.voltage_v(0.0, 25.0),
            2e-3,
            epsilon = 5e-5
        );
        // At 300 deg/s the amplifier is 3·tanh(u/3) of the linear output.
        let lin = d.voltage_v(300.0, 20.0) + 2e-3 / (1.0 + (-5.0f64 / 0.3).exp());
        assert_abs_diff_eq!(
            r.voltage_v(300.0, 20.0),
            3.0 * (lin / 3.0).tanh(),
            epsilon = 1e-12
        );
        assert!(lin - r.voltage_v(300.0, 20.0) > 0.3);
    }

    #[test]
    fn the_inverse_rate_undoes_the_output_curve() {
        for g in [GyroModel::default(), GyroModel::rough()] {
            for (w, t) in [(-300.0, -20.0), (0.0, 15.0), (1.0, 40.0), (280.0, 10.0)] {
                let u = g.voltage_v(w, t);
                assert_abs_diff_eq!(g.inverse_rate_dps(u, t).unwrap(), w, epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn presets_have_no_parameter_problems_and_a_nan_is_named() {
        assert!(GyroModel::default().problems().is_empty());
        assert!(GyroModel::alternate().problems().is_empty());
        assert!(GyroModel::rough().problems().is_empty());
        let mut g = GyroModel::default();
        g.kg.at_20c = f64::NAN;
        let p = g.problems();
        assert_eq!(p.len(), 1);
        assert!(p[0].starts_with("kg.at_20c"), "{p:?}");
    }
}
