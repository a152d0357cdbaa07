//! Drawing a long log fast: a min/max envelope per screen column, so a 100,000-sample
//! trace costs a few thousand vertices however far the user zooms out, and every
//! spike is still visible.

/// Reduce the samples `(xs[i], y(i))` whose x lies in `[x_lo, x_hi]` (plus one on each
/// side) to at most `2 · buckets` points: for each of `buckets` equal x-intervals, the
/// minimum and the maximum y in the order they occur. `xs` must be sorted ascending (a
/// log's time); `y` gives the value of sample `i` (no copy of the column is made).
/// Where there are fewer samples than `2 · buckets`, they are returned as they are.
/// A gap in x (an empty bucket between two full ones) splits the result into
/// segments, so the line does not bridge a pause of the table.
pub fn envelope(
    xs: &[f64],
    y: impl Fn(usize) -> f64,
    x_lo: f64,
    x_hi: f64,
    buckets: usize,
) -> Vec<Vec<[f64; 2]>> {
    let n = xs.len();
    let start = xs.partition_point(|&x| x < x_lo).saturating_sub(1);
    let end = (xs.partition_point(|&x| x <= x_hi) + 1).min(n);
    if start >= end {
        return Vec::new();
    }
    let buckets = buckets.max(1);
    if end - start <= 2 * buckets {
        return with_breaks(xs, &y, start..end, (x_hi - x_lo) / buckets as f64);
    }
    let x0 = xs[start];
    let width = (xs[end - 1] - x0).max(f64::MIN_POSITIVE) / buckets as f64;
    let bucket = |x: f64| (((x - x0) / width) as usize).min(buckets - 1);
    let mut out = vec![Vec::with_capacity(2 * buckets + 16)];
    let mut i = start;
    let mut last_bucket: Option<usize> = None;
    while i < end {
        let b = bucket(xs[i]);
        let (mut lo, mut hi) = ((i, y(i)), (i, y(i)));
        let mut j = i + 1;
        while j < end && bucket(xs[j]) == b {
            let v = y(j);
            if v < lo.1 {
                lo = (j, v);
            }
            if v > hi.1 {
                hi = (j, v);
            }
            j += 1;
        }
        if last_bucket.is_some_and(|l| b > l + 1) {
            out.push(Vec::new());
        }
        let (a, c) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        if let Some(segment) = out.last_mut() {
            segment.push([xs[a.0], a.1]);
            if c.0 != a.0 {
                segment.push([xs[c.0], c.1]);
            }
        }
        last_bucket = Some(b);
        i = j;
    }
    out
}

/// The samples `range` as points, in a new segment wherever consecutive x differ by
/// more than `gap` (and more than ten times the median step).
fn with_breaks(
    xs: &[f64],
    y: &impl Fn(usize) -> f64,
    range: std::ops::Range<usize>,
    gap: f64,
) -> Vec<Vec<[f64; 2]>> {
    let xs_r = &xs[range.clone()];
    let mut steps: Vec<f64> = xs_r.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let typical = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
    let gap = gap.max(10.0 * typical);
    let mut out = vec![Vec::with_capacity(range.len())];
    for i in range.clone() {
        if i > range.start && xs[i] - xs[i - 1] > gap {
            out.push(Vec::new());
        }
        if let Some(segment) = out.last_mut() {
            segment.push([xs[i], y(i)]);
        }
    }
    out
}

/// What an envelope was computed for: the log (its time column's address and
/// length), the trace, the x range and the width in buckets.
pub type EnvelopeKey = (usize, usize, &'static str, u64, u64, usize);

/// Envelopes of the last frames, so that a still view costs no pass over the log.
#[derive(Default)]
pub struct EnvelopeCache {
    entries: Vec<(EnvelopeKey, Vec<Vec<[f64; 2]>>)>,
}

impl EnvelopeCache {
    /// Entries kept (three traces of the shown view, a few views back).
    const KEEP: usize = 12;

    /// The envelope for `key`, computed with `make` when it is not cached.
    pub fn get(
        &mut self,
        key: EnvelopeKey,
        make: impl FnOnce() -> Vec<Vec<[f64; 2]>>,
    ) -> &[Vec<[f64; 2]>] {
        let i = match self.entries.iter().position(|(k, _)| *k == key) {
            Some(i) => i,
            None => {
                if self.entries.len() == Self::KEEP {
                    self.entries.remove(0);
                }
                self.entries.push((key, make()));
                self.entries.len() - 1
            }
        };
        &self.entries[i].1
    }

    /// Forget everything (the data changed).
    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_a_single_spike_among_a_million_flat_samples() {
        let n = 1_000_000;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let mut ys = vec![0.0; n];
        ys[654_321] = 5.0;
        let out: Vec<[f64; 2]> = envelope(&xs, |i| ys[i], 0.0, xs[n - 1], 1000).concat();
        assert!(out.len() <= 2000, "{}", out.len());
        let peak = out.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        assert_eq!(peak, 5.0);
    }

    #[test]
    fn returns_short_logs_unchanged() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [3.0, 1.0, 2.0];
        assert_eq!(
            envelope(&xs, |i| ys[i], 0.0, 2.0, 100),
            vec![vec![[0.0, 3.0], [1.0, 1.0], [2.0, 2.0]]]
        );
    }

    #[test]
    fn breaks_the_line_over_a_pause_in_the_log() {
        let xs = [0.0, 1.0, 2.0, 500.0, 501.0];
        let ys = [0.0; 5];
        let out = envelope(&xs, |i| ys[i], 0.0, 501.0, 1000);
        assert_eq!(out.iter().map(Vec::len).collect::<Vec<_>>(), vec![3, 2]);
    }

    #[test]
    fn only_the_visible_range_is_drawn_plus_one_sample_each_side() {
        let xs: Vec<f64> = (0..100).map(f64::from).collect();
        let ys = xs.clone();
        let out = envelope(&xs, |i| ys[i], 10.0, 20.0, 100).concat();
        assert_eq!(out.first().map(|p| p[0]), Some(9.0));
        assert_eq!(out.last().map(|p| p[0]), Some(21.0));
    }
}
