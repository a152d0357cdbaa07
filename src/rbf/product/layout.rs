//! Where the packed triangle's entries go: the strip order of the inputs, the blocks
//! of rows, the runs of kept tiles of columns, and the tiled layout within a run (see the [`product`](super) module docs).

use super::ROWS;
use crate::rbf::kernel::TILE;
use crate::rbf::pages::PagedVec;

/// Gaps of at most this many skippable tiles (of [`TILE`] columns) inside a run are
/// kept, so runs stay long.
pub(super) const BRIDGE: usize = 1;

/// Strips per skip distance (see the module docs).
pub(super) const STRIPS_PER_REACH: f64 = 6.0;

/// Append the entries of `rows` at columns `cols` tiled for
/// [`dots_and_axpy`](crate::rbf::kernel::dots_and_axpy) (each full tile of columns, row
/// after row, then the rows' last columns, row after row); returns where they start.
pub(super) fn pack_tiled(out: &mut PagedVec<f64>, cols: &[usize], rows: &[&[f64]]) -> usize {
    let offset = out.len();
    let (tiles, tail) = cols.as_chunks::<TILE>();
    for tile in tiles {
        for r in rows {
            out.extend(tile.iter().map(|&c| r[c]));
        }
    }
    for r in rows {
        out.extend(tail.iter().map(|&c| r[c]));
    }
    offset
}

/// The blocks of a `q`-row triangle, `(first row, rows)`: [`ROWS`] rows each, then
/// single rows for the remainder.
pub(super) fn block_rows(q: usize) -> impl Iterator<Item = (usize, usize)> {
    let full = q / ROWS * ROWS;
    (0..full)
        .step_by(ROWS)
        .map(|start| (start, ROWS))
        .chain((full..q).map(|start| (start, 1)))
}

/// Training indices in strip order: strips of the first coordinate a sixth of the
/// distance at which an entry falls below `threshold` wide, then the second
/// coordinate, then the index (so the order is total and fixed by the inputs).
pub(super) fn strip_order(x: &[[f64; 2]], b: f64, threshold: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    let lo = x.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let hi = x.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    // exp(−b²r²) = threshold at r = sqrt(−ln threshold)/b.
    let reach = (-threshold.ln()).sqrt() / b;
    let width = reach / STRIPS_PER_REACH;
    let strips = (hi - lo) / width;
    // One strip when the inputs fit in one, or the width is not usable.
    let strip = |p: &[f64; 2]| -> u64 {
        if strips.is_finite() && strips >= 1.0 && strips < x.len() as f64 {
            ((p[0] - lo) / width) as u64
        } else {
            0
        }
    };
    order.sort_by(|&i, &j| {
        strip(&x[i])
            .cmp(&strip(&x[j]))
            .then(x[i][1].total_cmp(&x[j][1]))
            .then(i.cmp(&j))
    });
    order
}

/// Runs `(start, len)` of kept tiles, `true` in `needed`, gaps of at most [`BRIDGE`]
/// tiles bridged.
pub(super) fn kept_runs(needed: &[bool]) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (c, _) in needed.iter().enumerate().filter(|(_, n)| **n) {
        match runs.last_mut() {
            Some((s, len)) if c - (*s + *len) <= BRIDGE => *len = c + 1 - *s,
            _ => runs.push((c, 1)),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pattern(spec: &[(bool, usize)]) -> Vec<bool> {
        spec.iter()
            .flat_map(|&(s, n)| std::iter::repeat_n(s, n))
            .collect()
    }

    #[test]
    fn kept_tiles_form_runs_across_gaps_of_one_tile() {
        let needed = pattern(&[
            (false, 2),
            (true, 3),
            (false, BRIDGE),
            (true, 2),
            (false, BRIDGE + 1),
            (true, 1),
        ]);
        let second = 2 + 3 + BRIDGE + 2 + BRIDGE + 1;
        assert_eq!(kept_runs(&needed), vec![(2, 3 + BRIDGE + 2), (second, 1)]);
        assert_eq!(kept_runs(&[false; 4]), vec![]);
    }
}
