//! What can go wrong when setting up or training a network.

/// A training setting that is out of range (found by [`RbfParams::check`](super::RbfParams::check)).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// `spread` must be a positive, finite distance.
    #[error("spread = {0}: expected a positive, finite distance in network input units")]
    Spread(f64),
    /// `goal` must be a finite, non-negative mean squared error.
    #[error("goal = {0}: expected a finite mean squared error ≥ 0")]
    Goal(f64),
    /// `max_neurons` must allow at least one neuron.
    #[error("max_neurons = 0: expected at least 1 neuron")]
    MaxNeurons,
    /// `regularization` must be a finite ridge parameter `λ ≥ 0`.
    #[error("regularization = {0}: expected a finite ridge parameter λ ≥ 0 (0: exact newrb)")]
    Regularization(f64),
    /// The trend's degree is beyond its family's limit.
    #[error(
        "{1} trend degree {0}: expected 0 to {max} for a polynomial, 0 to {pmax} for physical",
        max = crate::poly::MAX_DEGREE,
        pmax = crate::trend::MAX_PHYSICAL_DEGREE
    )]
    Trend(usize, &'static str),
}

/// Why a network could not be trained.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// There is nothing to train on.
    #[error("no training samples")]
    NoSamples,
    /// The trend could not be fitted.
    #[error("trend: {0}")]
    Trend(#[from] crate::poly::PolyError),
    /// Inputs and targets differ in length.
    #[error("{inputs} inputs but {targets} targets: expected one target per input")]
    LengthMismatch {
        /// Number of inputs.
        inputs: usize,
        /// Number of targets.
        targets: usize,
    },
    /// More samples than the dense `Q×Q` kernel matrix is allowed to hold.
    #[error(
        "{samples} training samples: at most {max} are supported (the kernel matrix \
         needs Q² × 8 bytes)"
    )]
    TooManySamples {
        /// Number of samples given.
        samples: usize,
        /// The limit, [`MAX_SAMPLES`](super::MAX_SAMPLES).
        max: usize,
    },
    /// An input or target is NaN or infinite.
    #[error("training sample {index}: {field} = {value}, expected a finite number")]
    NonFinite {
        /// 0-based sample index.
        index: usize,
        /// `voltage_v`, `temperature_c` or `target`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// Scaling made an input non-finite (a modelling range near the `f64` limits).
    #[error("training sample {index}: its scaled input is not finite")]
    ScaledNonFinite {
        /// 0-based sample index.
        index: usize,
    },
    /// A goal given to [`CheckedParams::fit_goals`](super::CheckedParams::fit_goals)
    /// is negative or not finite.
    #[error("goal = {goal}: expected a finite mean squared error ≥ 0")]
    InvalidGoal {
        /// The goal.
        goal: f64,
    },
    /// The [`CancelToken`](crate::progress::CancelToken) was set.
    #[error("training cancelled after {neurons} neurons")]
    Cancelled {
        /// Neurons added before the cancellation was seen.
        neurons: usize,
    },
}
