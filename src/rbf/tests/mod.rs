//! Tests of the training rule: an independent dense reference written after MATLAB's
//! `newrb.m`, hand-worked cases, and determinism.

mod agreement;
mod reference;
mod rule;
mod wide;
