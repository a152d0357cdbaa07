//! The network's inputs (u, T) and how they are mapped to network coordinates.

use serde::{Deserialize, Serialize};

/// One network input: the gyro output voltage u and the temperature T (paper Eq. 9,
/// `Δω = f(u, T)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input {
    /// Gyro output voltage u, V.
    pub voltage_v: f64,
    /// Temperature T, °C.
    pub temperature_c: f64,
}

impl Input {
    /// An input from u (V) and T (°C).
    pub fn new(voltage_v: f64, temperature_c: f64) -> Self {
        Self {
            voltage_v,
            temperature_c,
        }
    }
}

/// How inputs are scaled before they reach the network.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputMode {
    /// No scaling, exactly as MATLAB's `newrb`: the network sees u in volts and T in
    /// °C, so `spread` is a distance in mixed V/°C units (and T dominates it).
    Raw,
    /// Each input mapped to [−1, 1] by the modelling set's range, so that one spread
    /// means the same fraction of the range in u and in T. The default.
    #[default]
    Scaled,
}

impl InputMode {
    /// The name used on the command line and in files: `raw` or `scaled`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Raw => "raw",
            Self::Scaled => "scaled",
        }
    }
}

/// The affine map from (u, T) to network coordinates: `x_k = (input_k − offset_k) /
/// half_range_k` for k = u, T.
///
/// [`InputMode::Scaled`] takes `offset` as the midpoint and `half_range` as half the
/// extent of the modelling set, so the modelling inputs span exactly [−1, 1]; an input
/// that does not vary (a single-temperature session) gets `half_range = 1` in its own
/// unit, so it is centred but not stretched. [`InputMode::Raw`] is offset 0 and
/// half-range 1, which leaves every input bitwise unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputScaling {
    /// Which rule made this map.
    pub mode: InputMode,
    /// Subtracted from [u (V), T (°C)].
    pub offset: [f64; 2],
    /// Divides [u (V), T (°C)] after the offset.
    pub half_range: [f64; 2],
    /// Smallest [u (V), T (°C)] of the modelling set (for extrapolation warnings).
    pub min: [f64; 2],
    /// Largest [u (V), T (°C)] of the modelling set.
    pub max: [f64; 2],
}

impl InputScaling {
    /// The map for `mode` fitted to the modelling inputs (which must be non-empty and
    /// finite; [`CheckedParams::fit`](super::CheckedParams::fit) checks that first).
    pub fn fit(mode: InputMode, inputs: &[Input]) -> Self {
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for p in inputs {
            for (k, v) in [p.voltage_v, p.temperature_c].into_iter().enumerate() {
                min[k] = min[k].min(v);
                max[k] = max[k].max(v);
            }
        }
        let (offset, half_range) = match mode {
            InputMode::Raw => ([0.0; 2], [1.0; 2]),
            InputMode::Scaled => {
                let mut offset = [0.0; 2];
                let mut half = [1.0; 2];
                for k in 0..2 {
                    offset[k] = 0.5 * (min[k] + max[k]);
                    let h = 0.5 * (max[k] - min[k]);
                    if h > 0.0 {
                        half[k] = h;
                    }
                }
                (offset, half)
            }
        };
        Self {
            mode,
            offset,
            half_range,
            min,
            max,
        }
    }

    /// Network coordinates of an input.
    #[inline]
    pub fn apply(&self, input: Input) -> [f64; 2] {
        [
            (input.voltage_v - self.offset[0]) / self.half_range[0],
            (input.temperature_c - self.offset[1]) / self.half_range[1],
        ]
    }

    /// Whether `input` lies outside the modelling set's range of u or of T, where the
    /// network extrapolates.
    pub fn is_extrapolation(&self, input: Input) -> bool {
        let v = [input.voltage_v, input.temperature_c];
        (0..2).any(|k| v[k] < self.min[k] || v[k] > self.max[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_mode_maps_the_modelling_range_onto_minus_one_to_one() {
        let inputs = [Input::new(-2.0, -30.0), Input::new(3.0, 50.0)];
        let s = InputScaling::fit(InputMode::Scaled, &inputs);
        assert_eq!(s.apply(inputs[0]), [-1.0, -1.0]);
        assert_eq!(s.apply(inputs[1]), [1.0, 1.0]);
        assert_eq!(s.apply(Input::new(0.5, 10.0)), [0.0, 0.0]);
    }

    #[test]
    fn raw_mode_leaves_inputs_unchanged_and_constant_inputs_are_only_centred() {
        let inputs = [Input::new(0.123, 20.0), Input::new(-0.7, 20.0)];
        let raw = InputScaling::fit(InputMode::Raw, &inputs);
        assert_eq!(raw.apply(inputs[0]), [0.123, 20.0]);
        let s = InputScaling::fit(InputMode::Scaled, &inputs);
        assert_eq!(s.half_range[1], 1.0);
        assert_eq!(s.apply(Input::new(0.0, 21.5))[1], 1.5);
    }

    #[test]
    fn flags_inputs_outside_the_modelling_range_as_extrapolation() {
        let s = InputScaling::fit(
            InputMode::Scaled,
            &[Input::new(-1.0, 0.0), Input::new(1.0, 40.0)],
        );
        assert!(!s.is_extrapolation(Input::new(0.0, 20.0)));
        assert!(s.is_extrapolation(Input::new(1.5, 20.0)));
        assert!(s.is_extrapolation(Input::new(0.0, -10.0)));
    }
}
