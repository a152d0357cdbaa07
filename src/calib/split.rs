//! Modelling/verification splits: which points train a model and which test it.
//!
//! The paper acquires its verification data separately, at rates the modelling data
//! does not contain (section 4.2). fogcal also offers every k-th point, held-out
//! temperatures and a seeded random fraction. Every split is deterministic, is written
//! into the points file's `set` column, and its [`SplitStrategy`] is recorded (in the
//! points file's header comment and later in the model file) so that it can be redone.

use std::fmt;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::points::{CalibrationPoint, SetRole};

/// How to assign points to the modelling and verification sets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SplitStrategy {
    /// Keep the sets the points already carry: the modelling run's file gives
    /// modelling points, the separately acquired verification run's file gives
    /// verification points (the paper's scheme; see [`join_runs`]).
    SeparateRuns,
    /// Point `i` (in file order, from 0) is a verification point when
    /// `i % k == offset`; the others model. Needs `k ≥ 2` and `offset < k`.
    EveryKth {
        /// Period: one point in `k` verifies.
        k: usize,
        /// Which point of each period verifies, from 0.
        offset: usize,
    },
    /// Points whose temperature is within `tol_c` of one of `temps_c` verify; the
    /// others model. Every listed temperature must match at least one point.
    HoldOutTemperatures {
        /// Temperatures held out, °C.
        temps_c: Vec<f64>,
        /// Matching tolerance, °C.
        tol_c: f64,
    },
    /// `round(fraction·N)` points, drawn by a Fisher–Yates shuffle driven by a
    /// ChaCha8 generator seeded with `seed`, verify; the others model. The same seed
    /// and the same points give the same split on every platform.
    Random {
        /// Fraction of the points that verify, in (0, 1).
        fraction: f64,
        /// Seed of the ChaCha8 generator.
        seed: u64,
    },
}

impl fmt::Display for SplitStrategy {
    /// A phrase for messages: `separate runs`, `every k-th point, k = 5, offset 2`, ….
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SeparateRuns => write!(f, "separate runs"),
            Self::EveryKth { k, offset } => write!(f, "every k-th point, k = {k}, offset {offset}"),
            Self::HoldOutTemperatures { temps_c, tol_c } => {
                let list: Vec<String> = temps_c.iter().map(|t| format!("{t}")).collect();
                write!(f, "hold out {} °C (± {tol_c} °C)", list.join(", "))
            }
            Self::Random { fraction, seed } => {
                write!(f, "random fraction {fraction} with seed {seed}")
            }
        }
    }
}

/// The result of a split: the strategy and, for each set, the indices of its points
/// (ascending).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Split {
    /// The strategy that produced it.
    pub strategy: SplitStrategy,
    /// Indices of the modelling points.
    pub modelling: Vec<usize>,
    /// Indices of the verification points.
    pub verification: Vec<usize>,
}

/// Why a split could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SplitError {
    /// A strategy parameter is out of range.
    #[error("split '{strategy}': {name} = {value}: expected {expected}")]
    BadParam {
        /// The strategy, as a phrase.
        strategy: String,
        /// The parameter.
        name: &'static str,
        /// Its value, as text.
        value: String,
        /// What it must be.
        expected: &'static str,
    },
    /// A point has no set although the strategy keeps the sets the points carry.
    #[error(
        "split 'separate runs': point #{index} (data row {row}) has no set; every point \
         needs 'modelling' or 'verification' in its set column, or give a verification file"
    )]
    Unassigned {
        /// Index of the point, from 0.
        index: usize,
        /// Its data row, from 1 (header and comments not counted).
        row: usize,
    },
    /// A held-out temperature matches no point.
    #[error("split '{strategy}': no point within {tol_c} °C of {temp_c} °C")]
    NoMatch {
        /// The strategy, as a phrase.
        strategy: String,
        /// The unmatched temperature, °C.
        temp_c: f64,
        /// The tolerance, °C.
        tol_c: f64,
    },
    /// One of the sets came out empty.
    #[error(
        "split '{strategy}' leaves the {empty} set empty ({modelling} modelling, \
         {verification} verification points of {total})"
    )]
    EmptySet {
        /// The strategy, as a phrase.
        strategy: String,
        /// `modelling` or `verification`.
        empty: &'static str,
        /// Modelling points.
        modelling: usize,
        /// Verification points.
        verification: usize,
        /// All points.
        total: usize,
    },
}

/// Mark the modelling run's points as modelling and the verification run's as
/// verification, and put them in one list (modelling first), ready for
/// [`SplitStrategy::SeparateRuns`].
pub fn join_runs(
    modelling: Vec<CalibrationPoint>,
    verification: Vec<CalibrationPoint>,
) -> Vec<CalibrationPoint> {
    let mark = |role| {
        move |mut p: CalibrationPoint| {
            p.set = Some(role);
            p
        }
    };
    modelling
        .into_iter()
        .map(mark(SetRole::Modelling))
        .chain(verification.into_iter().map(mark(SetRole::Verification)))
        .collect()
}

/// Apply `strategy` to `points`: set every point's `set` and return the index lists.
/// On error the points are left unchanged. A split that leaves either set empty is an
/// error naming the strategy and the counts.
pub fn apply(
    strategy: &SplitStrategy,
    points: &mut [CalibrationPoint],
) -> Result<Split, SplitError> {
    let roles = roles(strategy, points)?;
    let (mut modelling, mut verification) = (Vec::new(), Vec::new());
    for (i, role) in roles.iter().enumerate() {
        match role {
            SetRole::Modelling => modelling.push(i),
            SetRole::Verification => verification.push(i),
        }
    }
    let empty = match (modelling.is_empty(), verification.is_empty()) {
        (true, _) => Some("modelling"),
        (false, true) => Some("verification"),
        (false, false) => None,
    };
    if let Some(empty) = empty {
        return Err(SplitError::EmptySet {
            strategy: strategy.to_string(),
            empty,
            modelling: modelling.len(),
            verification: verification.len(),
            total: points.len(),
        });
    }
    for (p, role) in points.iter_mut().zip(roles) {
        p.set = Some(role);
    }
    Ok(Split {
        strategy: strategy.clone(),
        modelling,
        verification,
    })
}

/// The role of every point under `strategy`, without changing the points.
fn roles(
    strategy: &SplitStrategy,
    points: &[CalibrationPoint],
) -> Result<Vec<SetRole>, SplitError> {
    let by = |verify: bool| {
        if verify {
            SetRole::Verification
        } else {
            SetRole::Modelling
        }
    };
    let bad = |name, value: String, expected| SplitError::BadParam {
        strategy: strategy.to_string(),
        name,
        value,
        expected,
    };
    match strategy {
        SplitStrategy::SeparateRuns => points
            .iter()
            .enumerate()
            .map(|(index, p)| {
                p.set.ok_or(SplitError::Unassigned {
                    index,
                    row: index + 1,
                })
            })
            .collect(),
        &SplitStrategy::EveryKth { k, offset } => {
            if k < 2 {
                return Err(bad("k", k.to_string(), "at least 2"));
            }
            if offset >= k {
                return Err(bad("offset", offset.to_string(), "less than k"));
            }
            Ok((0..points.len()).map(|i| by(i % k == offset)).collect())
        }
        SplitStrategy::HoldOutTemperatures { temps_c, tol_c } => {
            if !(tol_c.is_finite() && *tol_c >= 0.0) {
                return Err(bad("tol_c", tol_c.to_string(), "a non-negative tolerance"));
            }
            if temps_c.is_empty() {
                return Err(bad("temps_c", "[]".into(), "at least one temperature"));
            }
            let near = |p: &CalibrationPoint, t: f64| (p.temperature_c - t).abs() <= *tol_c;
            for &t in temps_c {
                if !t.is_finite() {
                    return Err(bad("temps_c", t.to_string(), "finite temperatures"));
                }
                if !points.iter().any(|p| near(p, t)) {
                    return Err(SplitError::NoMatch {
                        strategy: strategy.to_string(),
                        temp_c: t,
                        tol_c: *tol_c,
                    });
                }
            }
            Ok(points
                .iter()
                .map(|p| by(temps_c.iter().any(|&t| near(p, t))))
                .collect())
        }
        &SplitStrategy::Random { fraction, seed } => {
            if !(fraction > 0.0 && fraction < 1.0) {
                return Err(bad(
                    "fraction",
                    fraction.to_string(),
                    "a fraction in (0, 1)",
                ));
            }
            let n = points.len();
            let n_verify = (fraction * n as f64).round() as usize;
            let mut order: Vec<usize> = (0..n).collect();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for i in (1..n).rev() {
                order.swap(i, uniform_below(&mut rng, i as u64 + 1) as usize);
            }
            let mut roles = vec![SetRole::Modelling; n];
            for &i in &order[..n_verify.min(n)] {
                roles[i] = SetRole::Verification;
            }
            Ok(roles)
        }
    }
}

/// A uniform integer in `0..n` (n ≥ 1) by rejection sampling on raw 64-bit outputs,
/// so the sequence depends only on the ChaCha8 stream, not on a library's sampling
/// algorithm.
fn uniform_below(rng: &mut impl Rng, n: u64) -> u64 {
    // The largest multiple of n that fits: values at or above it would bias the modulo.
    let limit = u64::MAX - u64::MAX % n;
    loop {
        let x = rng.next_u64();
        if x < limit {
            return x % n;
        }
    }
}

#[cfg(test)]
mod tests;
