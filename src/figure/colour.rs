//! The figures' colours: the cold → hot ramp of per-temperature curves, the two sets,
//! the diverging scale of the Δω map, and the greys of axes and grid. They match the
//! workbench's on-screen plots.

use super::{Marker, Rgb};
use crate::points::SetRole;

/// Axis lines, tick labels and titles.
pub const INK: Rgb = Rgb(30, 30, 30);
/// Grid lines.
pub const GRID: Rgb = Rgb(225, 225, 225);
/// Reference lines (y = 0, the ideal line, a goal).
pub const REFERENCE: Rgb = Rgb(120, 120, 120);
/// Modelling points.
pub const MODELLING: Rgb = Rgb(40, 100, 200);
/// Verification points.
pub const VERIFICATION: Rgb = Rgb(220, 110, 20);
/// A chosen setting marked among the others.
pub const CHOSEN: Rgb = Rgb(200, 0, 60);
/// Points drawn on the light Δω map: dark enough to read on every colour of it.
pub const ON_MAP: [Rgb; 2] = [Rgb(25, 25, 25), Rgb(110, 40, 130)];

/// Colour of a set.
pub fn set_colour(set: SetRole) -> Rgb {
    match set {
        SetRole::Modelling => MODELLING,
        SetRole::Verification => VERIFICATION,
    }
}

/// Marker of a set, so that the sets differ in shape as well as colour.
pub fn set_marker(set: SetRole) -> Marker {
    match set {
        SetRole::Modelling => Marker::Circle,
        SetRole::Verification => Marker::Triangle,
    }
}

/// The cold → hot ramp (blue, cyan, green, orange, red) at `temp_c` between `lo_c`
/// and `hi_c`.
pub fn temperature(temp_c: f64, lo_c: f64, hi_c: f64) -> Rgb {
    const STOPS: [(f64, [u8; 3]); 5] = [
        (0.00, [40, 80, 220]),
        (0.25, [0, 160, 200]),
        (0.50, [40, 170, 60]),
        (0.75, [230, 150, 0]),
        (1.00, [220, 40, 40]),
    ];
    let t = if hi_c > lo_c {
        ((temp_c - lo_c) / (hi_c - lo_c)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    for w in STOPS.windows(2) {
        let (t0, c0) = w[0];
        let (t1, c1) = w[1];
        if t <= t1 {
            let f = (t - t0) / (t1 - t0);
            let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
            return Rgb(mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]));
        }
    }
    let [r, g, b] = STOPS[STOPS.len() - 1].1;
    Rgb(r, g, b)
}

/// Diverging colour for `v` in `[-scale, scale]`: blue (negative), white, red (positive).
pub fn diverging(v: f64, scale: f64) -> Rgb {
    let t = if scale > 0.0 {
        (v / scale).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (r, g, b) = if t < 0.0 {
        let a = -t;
        (1.0 - 0.85 * a, 1.0 - 0.6 * a, 1.0)
    } else {
        (1.0, 1.0 - 0.75 * t, 1.0 - 0.85 * t)
    };
    let c = |x: f64| (x * 255.0).round() as u8;
    Rgb(c(r), c(g), c(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_runs_from_blue_to_red_and_the_map_is_white_at_zero() {
        assert_eq!(temperature(-40.0, -40.0, 60.0), Rgb(40, 80, 220));
        assert_eq!(temperature(60.0, -40.0, 60.0), Rgb(220, 40, 40));
        assert_eq!(diverging(0.0, 5.0), Rgb(255, 255, 255));
        assert_eq!(diverging(9.0, 5.0), diverging(5.0, 5.0));
    }
}
