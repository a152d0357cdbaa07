//! Which modelling sample goes into which cross-validation fold.

use serde::{Deserialize, Serialize};

use super::{Samples, TuneError, TuneParams};
use crate::rbf::scaling::Input;

/// How samples are grouped into folds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FoldGrouping {
    /// Sample `i` in fold `i % k`: deterministic and interleaved, so each fold spans
    /// the rates and temperatures of a session stored in sweep order.
    #[default]
    Interleaved,
    /// Whole temperature plateaus held out together: the distinct temperatures
    /// (values closer than 1/200 of the range count as one), in ascending order, go to
    /// folds `0, 1, …, k − 1, 0, …`.
    Temperature,
    /// Whole rate plateaus held out together, recognised by their gyro output u in
    /// the same way.
    Rate,
}

impl FoldGrouping {
    /// The name in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Interleaved => "interleaved",
            Self::Temperature => "temperature",
            Self::Rate => "rate",
        }
    }
}

/// The fold of every sample, or `None` when grouping gives fewer than `k` groups.
pub fn assign(grouping: FoldGrouping, inputs: &[Input], k: usize) -> Option<Vec<usize>> {
    let key = |p: &Input| match grouping {
        FoldGrouping::Temperature => p.temperature_c,
        _ => p.voltage_v,
    };
    if grouping == FoldGrouping::Interleaved {
        return Some((0..inputs.len()).map(|i| i % k).collect());
    }
    let mut order: Vec<usize> = (0..inputs.len()).collect();
    order.sort_by(|&a, &b| key(&inputs[a]).total_cmp(&key(&inputs[b])));
    let (lo, hi) = match (order.first(), order.last()) {
        (Some(&a), Some(&b)) => (key(&inputs[a]), key(&inputs[b])),
        _ => return None,
    };
    let gap = (hi - lo) / 200.0;
    let mut fold = vec![0; inputs.len()];
    let mut level = 0usize;
    let mut prev = lo;
    for &i in &order {
        let v = key(&inputs[i]);
        if v - prev > gap {
            level += 1;
        }
        prev = v;
        fold[i] = level % k;
    }
    (level + 1 >= k).then_some(fold)
}

/// One fold before its trend is fitted: training inputs, training targets, and the
/// indices of the modelling samples it holds out.
pub(super) type RawFold = (Vec<Input>, Vec<f64>, Vec<usize>);

/// The folds of a search: each fold's training inputs and targets and the indices of
/// the modelling samples it holds out (after [`assign`]; without
/// [`TuneParams::score_extrapolation`], held-out samples outside the box of their
/// fold's training inputs are trained on instead).
pub(super) fn build(
    params: &TuneParams,
    modelling: Samples<'_>,
    k: usize,
) -> Result<Vec<RawFold>, TuneError> {
    let fold_of = assign(params.grouping, modelling.inputs, k).ok_or(TuneError::Groups {
        folds: k,
        grouping: params.grouping.as_str(),
    })?;
    let folds_data: Vec<(Vec<Input>, Vec<f64>, Vec<usize>)> = (0..k)
        .map(|f| {
            let (mut x, mut y, mut held) = (Vec::new(), Vec::new(), Vec::new());
            for (i, (p, &t)) in modelling.inputs.iter().zip(modelling.targets).enumerate() {
                if fold_of[i] == f {
                    held.push(i);
                } else {
                    x.push(*p);
                    y.push(t);
                }
            }
            (x, y, held)
        })
        .collect();
    let folds_data = if params.score_extrapolation {
        folds_data
    } else {
        super::score::interpolation_folds(folds_data, modelling)
    };
    if folds_data
        .iter()
        .any(|(x, _, held)| x.is_empty() || held.is_empty())
    {
        return Err(TuneError::Folds {
            folds: k,
            samples: modelling.inputs.len(),
        });
    }
    Ok(folds_data)
}
