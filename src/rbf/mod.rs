//! The RBF error model: MATLAB `newrb` training, prediction, tuning and baselines.
