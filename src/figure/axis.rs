//! Axis ranges and ticks: "nice" steps of 1, 2 or 5 times a power of ten on a linear
//! axis, and 1, 2, 5 per decade on a log10 axis; tick labels with as many decimals as
//! the step needs and a true minus sign.

/// One tick: its position in axis units (log10 of the value on a log axis) and label.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    /// Position, axis units.
    pub at: f64,
    /// The label.
    pub label: String,
}

/// A linear or log10 axis over a range (in axis units).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Lower end, axis units.
    pub lo: f64,
    /// Upper end, axis units.
    pub hi: f64,
    /// The ticks inside the range.
    pub ticks: Vec<Tick>,
}

/// The nice step for about `target` intervals over `span`: 1, 2 or 5 × 10^k.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * p
}

/// A number as a tick label with `decimals` decimals and U+2212 for minus.
pub fn format_tick(v: f64, decimals: usize) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

impl Axis {
    /// A linear axis over `[lo, hi]` (data units) with 3 % of room at each end, and
    /// ticks at the multiples of a nice step for about `target` intervals.
    pub fn linear(lo: f64, hi: f64, target: usize) -> Self {
        let (lo, hi) = widen(lo, hi);
        let pad = 0.03 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let step = nice_step(hi - lo, target);
        let decimals = (-step.log10().floor()).max(0.0) as usize;
        let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
        let ticks = (first..=last)
            .map(|k| {
                let at = k as f64 * step;
                Tick {
                    at,
                    label: format_tick(at, decimals),
                }
            })
            .collect();
        Self { lo, hi, ticks }
    }

    /// A log10 axis covering `[lo, hi]` (positive data units), from decade to decade
    /// when the range is wide, with ticks at 1, 2 and 5 per decade (1 only when there
    /// are many decades).
    pub fn log(lo: f64, hi: f64) -> Self {
        let (lo, hi) = if lo > 0.0 && hi >= lo {
            (lo.log10(), hi.log10())
        } else {
            (0.0, 1.0)
        };
        let (lo, hi) = widen(lo, hi);
        let (lo, hi) = (lo - 0.03 * (hi - lo), hi + 0.03 * (hi - lo));
        let decades = hi.floor() - lo.floor();
        let mantissas: &[f64] = if decades > 4.0 {
            &[1.0]
        } else {
            &[1.0, 2.0, 5.0]
        };
        let mut ticks = Vec::new();
        let mut d = lo.floor();
        while d <= hi {
            for &m in mantissas {
                let at = d + m.log10();
                if at >= lo - 1e-9 && at <= hi + 1e-9 {
                    let v = m * 10f64.powf(d);
                    let decimals = (-d).max(0.0) as usize;
                    let label = if !(1e-4..1e5).contains(&v) {
                        format!("{v:.0e}")
                    } else {
                        format_tick(v, decimals)
                    };
                    ticks.push(Tick { at, label });
                }
            }
            d += 1.0;
        }
        Self { lo, hi, ticks }
    }

    /// Where `v` (axis units) falls, 0 at `lo` and 1 at `hi`.
    pub fn fraction(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }
}

/// A range with room: a single value or an empty range becomes one of width 1 around it.
fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) || hi < lo {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 * lo.abs().max(1.0) {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_axis_has_room_at_its_ends_and_ticks_on_nice_steps() {
        let a = Axis::linear(-287.0, 301.0, 6);
        assert!(a.lo < -287.0 && a.lo > -310.0 && a.hi > 301.0 && a.hi < 330.0);
        let labels: Vec<&str> = a.ticks.iter().map(|t| t.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "\u{2212}300",
                "\u{2212}200",
                "\u{2212}100",
                "0",
                "100",
                "200",
                "300"
            ]
        );
        assert_eq!(nice_step(1.2, 6), 0.2);
        assert_eq!(format_tick(0.25, 2), "0.25");
    }

    #[test]
    fn a_log_axis_labels_one_two_and_five_per_decade() {
        let a = Axis::log(0.012, 0.9);
        let labels: Vec<&str> = a.ticks.iter().map(|t| t.label.as_str()).collect();
        assert_eq!(labels, ["0.02", "0.05", "0.1", "0.2", "0.5", "1"]);
    }
}
