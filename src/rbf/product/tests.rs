use super::*;
use crate::rbf::kernel::{bias_from_spread, kernel_matrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn points(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
        .collect()
}

/// The full product, every entry, summed plainly.
fn full_product(a: &[f64], v: &[f64]) -> Vec<f64> {
    let q = v.len();
    (0..q)
        .map(|i| (0..q).map(|c| a[i * q + c] * v[c]).sum())
        .collect()
}

#[test]
fn the_packed_product_is_the_full_product_within_the_skip_bound() {
    // Narrow spreads skip most of A, wide ones nothing; sizes cover tail rows.
    for (n, spread) in [
        (0, 0.1),
        (1, 0.1),
        (7, 0.5),
        (9, 0.05),
        (300, 0.1),
        (301, 3.0),
    ] {
        let x = points(n, n as u64);
        let b = bias_from_spread(spread);
        let a = kernel_matrix(&x, b);
        let mut packed = Packed::new(&a, &x, b);
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let mut v: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let norm = v
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt()
            .max(f64::MIN_POSITIVE);
        v.iter_mut().for_each(|x| *x /= norm);
        let mut z = vec![f64::NAN; n];
        packed.product(&v, &mut z);
        let full = full_product(&a, &v);
        for i in 0..n {
            let row_norm = (0..n).map(|c| a[i * n + c].powi(2)).sum::<f64>().sqrt();
            // Rounding of the two sums plus the skipped part (at most ε/2).
            let tolerance = 4.0 * n as f64 * f64::EPSILON * row_norm + SKIPPED_ERROR;
            assert!(
                (z[i] - full[i]).abs() <= tolerance,
                "n {n}, spread {spread}, row {i}: {} against {}",
                z[i],
                full[i]
            );
        }
    }
}

#[test]
fn the_dispatched_product_is_bitwise_its_baseline_body() {
    // On a CPU with AVX2 or AVX-512 the product runs wider instructions; it must
    // still round exactly as the baseline x86-64 code does. Narrow and wide
    // spreads give short and long runs; 203 rows end in single-row blocks.
    for (n, spread) in [(203, 0.1), (203, 2.0), (64, 0.3)] {
        let x = points(n, 11);
        let b = bias_from_spread(spread);
        let packed = Packed::new(&kernel_matrix(&x, b), &x, b);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let v: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let (mut z, mut z_body) = (vec![0.0; n], vec![0.0; n]);
        let p = &packed;
        blocks_product(&p.blocks, &p.runs, &p.values, &v, &mut z);
        blocks_product_body(&p.blocks, &p.runs, &p.values, &v, &mut z_body);
        let bits = |z: &[f64]| z.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&z), bits(&z_body), "n {n}, spread {spread}");
    }
}

#[test]
fn narrow_spreads_store_a_fraction_of_the_triangle_and_wide_ones_all_of_it() {
    let x = points(2_000, 5);
    let narrow = bias_from_spread(0.1);
    let packed = Packed::new(&kernel_matrix(&x, narrow), &x, narrow);
    // Entries above τ lie within about 0.77 of a point in a 2×2 square: about a
    // third of the pairs, and the runs add their margins.
    assert!(packed.density() < 0.6, "density {}", packed.density());
    let wide = bias_from_spread(3.0);
    let packed = Packed::new(&kernel_matrix(&x, wide), &x, wide);
    assert_eq!(packed.density(), 1.0);
}

#[test]
fn stored_entries_are_the_kernel_matrix_bit_for_bit() {
    let x = points(600, 8);
    let b = bias_from_spread(0.1);
    let a = kernel_matrix(&x, b);
    let packed = Packed::new(&a, &x, b);
    let q = x.len();
    let mut checked = 0;
    for block in &packed.blocks {
        let n = block.rows;
        for run in &packed.runs[block.first..block.last] {
            let full = run.len / TILE * TILE;
            let rem = run.len - full;
            for k in 0..n {
                for c in 0..run.len {
                    // Where `pack_tiled` put row k's column c.
                    let at = if c < full {
                        run.offset + ((c / TILE) * n + k) * TILE + c % TILE
                    } else {
                        run.offset + n * full + k * rem + (c - full)
                    };
                    let (i, j) = (packed.order[block.start + k], packed.order[run.col + c]);
                    let exact = a[i * q + j];
                    assert_eq!(packed.values[at].to_bits(), exact.to_bits(), "({i}, {j})");
                    checked += 1;
                }
            }
        }
    }
    // Every entry left of the diagonal blocks was found where the layout says.
    let diagonal: usize = packed.blocks.iter().map(|b| b.rows * b.rows).sum();
    assert_eq!(checked, packed.values.len() - diagonal);
}

#[test]
fn every_entry_left_out_is_below_the_threshold() {
    let x = points(500, 3);
    let b = bias_from_spread(0.08);
    let a = kernel_matrix(&x, b);
    let packed = Packed::new(&a, &x, b);
    // Recover the stored entries' positions and check all others.
    let q = x.len();
    let mut stored = vec![false; q * q];
    for block in &packed.blocks {
        for run in &packed.runs[block.first..block.last] {
            for l in 0..block.rows {
                for c in run.col..run.col + run.len {
                    let (i, j) = (packed.order[block.start + l], packed.order[c]);
                    stored[i * q + j] = true;
                    stored[j * q + i] = true;
                }
            }
        }
        for l in 0..block.rows {
            for c in 0..block.rows {
                let (i, j) = (packed.order[block.start + l], packed.order[block.start + c]);
                stored[i * q + j] = true;
            }
        }
    }
    let mut skipped = 0;
    for i in 0..q {
        for j in 0..q {
            if !stored[i * q + j] {
                skipped += 1;
                assert!(a[i * q + j] < threshold(q), "({i}, {j}) = {}", a[i * q + j]);
            }
        }
    }
    assert!(skipped > q * q / 4, "only {skipped} entries skipped");
}

#[test]
fn the_runs_of_a_full_block_are_whole_tiles() {
    // 203 rows: 25 blocks of eight, then three single rows, whose last tile is cut
    // short at the row itself.
    for spread in [0.1, 0.05, 2.0] {
        let x = points(203, 4);
        let b = bias_from_spread(spread);
        let packed = Packed::new(&kernel_matrix(&x, b), &x, b);
        for block in &packed.blocks {
            for run in &packed.runs[block.first..block.last] {
                let end = run.col + run.len;
                assert_eq!(run.col % TILE, 0, "spread {spread}, block {}", block.start);
                assert!(end <= block.start);
                if block.rows == ROWS {
                    assert_eq!(run.len % TILE, 0, "spread {spread}, block {}", block.start);
                } else {
                    assert!(end % TILE == 0 || end == block.start);
                }
            }
        }
    }
}
