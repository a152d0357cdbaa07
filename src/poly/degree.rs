//! Choosing the polynomial degree by k-fold cross-validation.

use serde::{Deserialize, Serialize};

use super::{PolyError, PolyParams, check_samples};

/// The outcome of [`choose_degree`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DegreeChoice {
    /// The chosen total degree.
    pub degree: usize,
    /// Cross-validated RMS error for degrees 0, 1, …, in the targets' unit; `None`
    /// where a training fold had fewer samples than the degree has terms.
    pub cv_rms: Vec<Option<f64>>,
    /// Number of folds.
    pub folds: usize,
}

/// Choose the total degree (0 to `max_degree`) by `folds`-fold cross-validation.
///
/// Sample i belongs to fold `i % folds` (deterministic; interleaved, so that each fold
/// spans the rates and temperatures of a session stored in sweep order). For every
/// degree, a model is fitted on all folds but one and evaluated on the one left out;
/// the CV error is the RMS of all held-out residuals. The chosen degree is the lowest
/// whose CV error is within `max(1e-6·min, 1e-10·rms(targets))` of the smallest, so
/// that degrees equal to rounding do not win over simpler ones.
pub fn choose_degree(
    inputs: &[[f64; 2]],
    targets: &[f64],
    max_degree: usize,
    folds: usize,
) -> Result<DegreeChoice, PolyError> {
    check_samples(inputs, targets)?;
    PolyParams::new(max_degree).check()?;
    let n = inputs.len();
    if folds < 2 || folds > n {
        return Err(PolyError::BadFolds { folds, samples: n });
    }
    let mut cv_rms = Vec::with_capacity(max_degree + 1);
    'degrees: for degree in 0..=max_degree {
        let params = PolyParams::new(degree).check()?;
        let mut sse = 0.0;
        for fold in 0..folds {
            let (mut xi, mut yi) = (Vec::new(), Vec::new());
            for (i, (x, &y)) in inputs.iter().zip(targets).enumerate() {
                if i % folds != fold {
                    xi.push(*x);
                    yi.push(y);
                }
            }
            let model = match params.fit(&xi, &yi) {
                Ok(m) => m,
                // Higher degrees have more terms still: stop here.
                Err(PolyError::TooFewSamples { .. }) => break 'degrees,
                Err(e) => return Err(e),
            };
            sse += (fold..n)
                .step_by(folds)
                .map(|i| (targets[i] - model.predict(inputs[i][0], inputs[i][1])).powi(2))
                .sum::<f64>();
        }
        cv_rms.push(Some((sse / n as f64).sqrt()));
    }
    cv_rms.resize(max_degree + 1, None);
    let best = cv_rms
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let target_rms = (targets.iter().map(|y| y * y).sum::<f64>() / n as f64).sqrt();
    let slack = (1e-6 * best).max(1e-10 * target_rms);
    let degree = cv_rms
        .iter()
        .position(|e| e.is_some_and(|e| e <= best + slack))
        .ok_or(PolyError::TooFewSamples {
            degree: 0,
            terms: 1,
            samples: n - n.div_ceil(folds),
        })?;
    Ok(DegreeChoice {
        degree,
        cv_rms,
        folds,
    })
}
