//! Nominal calibration (K0, u0), the angular-rate error Δω, error statistics,
//! scale-factor figures and modelling/verification splits.
