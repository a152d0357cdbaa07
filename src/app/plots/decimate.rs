//! Drawing a long log fast: a min/max envelope per screen column, so a 100,000-sample
//! trace costs a few thousand vertices however far the user zooms out, and every
//! spike is still visible.

/// Reduce the samples `(xs[i], ys[i])` whose x lies in `[x_lo, x_hi]` to at most
/// `2 · buckets` points: for each of `buckets` equal x-intervals, the minimum and the
/// maximum y in the order they occur. `xs` must be sorted ascending (a log's time).
/// Where there are fewer samples than `2 · buckets`, they are returned as they are.
/// A gap in x (an empty bucket between two full ones) splits the result into
/// segments, so the line does not bridge a pause of the table.
pub fn envelope(
    xs: &[f64],
    ys: &[f64],
    x_lo: f64,
    x_hi: f64,
    buckets: usize,
) -> Vec<Vec<[f64; 2]>> {
    let n = xs.len().min(ys.len());
    let start = xs[..n].partition_point(|&x| x < x_lo).saturating_sub(1);
    let end = (xs[..n].partition_point(|&x| x <= x_hi) + 1).min(n);
    if start >= end {
        return Vec::new();
    }
    let (xs, ys) = (&xs[start..end], &ys[start..end]);
    let buckets = buckets.max(1);
    if xs.len() <= 2 * buckets {
        return with_breaks(xs, ys, (x_hi - x_lo) / buckets as f64);
    }
    let width = (xs[xs.len() - 1] - xs[0]).max(f64::MIN_POSITIVE) / buckets as f64;
    let mut out = vec![Vec::with_capacity(2 * buckets + 16)];
    let mut i = 0;
    let mut last_bucket: Option<usize> = None;
    while i < xs.len() {
        let b = (((xs[i] - xs[0]) / width) as usize).min(buckets - 1);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < xs.len() && (((xs[j] - xs[0]) / width) as usize).min(buckets - 1) == b {
            if ys[j] < ys[lo] {
                lo = j;
            }
            if ys[j] > ys[hi] {
                hi = j;
            }
            j += 1;
        }
        if last_bucket.is_some_and(|l| b > l + 1) {
            out.push(Vec::new());
        }
        let (a, c) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        if let Some(segment) = out.last_mut() {
            segment.push([xs[a], ys[a]]);
            if c != a {
                segment.push([xs[c], ys[c]]);
            }
        }
        last_bucket = Some(b);
        i = j;
    }
    out
}

/// The samples as points, in a new segment wherever consecutive x differ by more than
/// `gap` (and more than ten times the median step).
fn with_breaks(xs: &[f64], ys: &[f64], gap: f64) -> Vec<Vec<[f64; 2]>> {
    let mut steps: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let typical = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
    let gap = gap.max(10.0 * typical);
    let mut out = vec![Vec::with_capacity(xs.len())];
    for i in 0..xs.len() {
        if i > 0 && xs[i] - xs[i - 1] > gap {
            out.push(Vec::new());
        }
        if let Some(segment) = out.last_mut() {
            segment.push([xs[i], ys[i]]);
        }
    }
    out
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
        let out: Vec<[f64; 2]> = envelope(&xs, &ys, 0.0, xs[n - 1], 1000).concat();
        assert!(out.len() <= 2000, "{}", out.len());
        let peak = out.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        assert_eq!(peak, 5.0);
    }

    #[test]
    fn returns_short_logs_unchanged() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [3.0, 1.0, 2.0];
        assert_eq!(
            envelope(&xs, &ys, 0.0, 2.0, 100),
            vec![vec![[0.0, 3.0], [1.0, 1.0], [2.0, 2.0]]]
        );
    }

    #[test]
    fn breaks_the_line_over_a_pause_in_the_log() {
        let xs = [0.0, 1.0, 2.0, 500.0, 501.0];
        let ys = [0.0; 5];
        let out = envelope(&xs, &ys, 0.0, 501.0, 1000);
        assert_eq!(out.iter().map(Vec::len).collect::<Vec<_>>(), vec![3, 2]);
    }

    #[test]
    fn only_the_visible_range_is_drawn_plus_one_sample_each_side() {
        let xs: Vec<f64> = (0..100).map(f64::from).collect();
        let ys = xs.clone();
        let out = envelope(&xs, &ys, 10.0, 20.0, 100).concat();
        assert_eq!(out.first().map(|p| p[0]), Some(9.0));
        assert_eq!(out.last().map(|p| p[0]), Some(21.0));
    }
}
