//! The before/after table of the paper's section 4.6: max, min and RMS of the rate
//! error before compensation (Δω of the nominal calibration) and after it (ω − ω̂),
//! with % reductions, for the modelling and the verification set, for the RBF
//! error model, the RBF rate model and the polynomial baseline side by side.

use crate::calib::{ErrorStats, Nominal, Reduction};
use crate::points::CalibrationPoint;

/// The models compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// RBF network learning Δω = f(u, T) (the paper's method).
    RbfError,
    /// RBF network learning ω = f(u, T) directly.
    RbfRate,
    /// Bivariate polynomial p(u, T) learning Δω.
    Polynomial,
}

impl ModelKind {
    /// Every model, in table order.
    pub const ALL: [Self; 3] = [Self::RbfError, Self::RbfRate, Self::Polynomial];

    /// Column heading.
    pub fn label(self) -> &'static str {
        match self {
            Self::RbfError => "RBF Δω",
            Self::RbfRate => "RBF ω",
            Self::Polynomial => "polynomial",
        }
    }

    /// Tooltip of the column.
    pub fn hint(self) -> &'static str {
        match self {
            Self::RbfError => {
                "RBF network learning the rate error Δω = f(u, T); ω_est = ω_c + Δω_est (the paper's method)"
            }
            Self::RbfRate => {
                "RBF network learning the rate ω = f(u, T) directly (the paper's reference [3]); same spread and goal"
            }
            Self::Polynomial => {
                "Least-squares polynomial p(u, T) learning Δω, degree chosen by 5-fold cross-validation"
            }
        }
    }
}

/// One model's figures on one set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct After {
    /// Which model.
    pub kind: ModelKind,
    /// Statistics of ω − ω̂, deg/s.
    pub stats: ErrorStats,
    /// Reduction from before, %.
    pub reduction: Reduction,
}

/// The figures of one set.
#[derive(Clone, Debug, PartialEq)]
pub struct SetFigures {
    /// Δω of the nominal calibration, deg/s.
    pub before: ErrorStats,
    /// After compensation, per model.
    pub after: Vec<After>,
}

impl SetFigures {
    /// The figures of one model.
    pub fn of(&self, kind: ModelKind) -> Option<&After> {
        self.after.iter().find(|a| a.kind == kind)
    }
}

/// The whole table.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultsTable {
    /// Modelling set (fitting quality).
    pub modelling: SetFigures,
    /// Verification set (the honest test).
    pub verification: SetFigures,
}

impl ResultsTable {
    /// Compute the table; `est(kind, p)` is a model's compensated rate ω̂ of point `p`.
    pub fn new(
        pool: &[CalibrationPoint],
        modelling: &[usize],
        verification: &[usize],
        nominal: Nominal,
        est: &dyn Fn(ModelKind, &CalibrationPoint) -> f64,
    ) -> anyhow::Result<Self> {
        let figures = |idx: &[usize]| -> anyhow::Result<SetFigures> {
            let pts: Vec<CalibrationPoint> = idx.iter().map(|&i| pool[i].clone()).collect();
            let before = ErrorStats::of_delta_omega(&nominal, &pts)?;
            let after = ModelKind::ALL
                .into_iter()
                .map(|kind| {
                    let residuals: Vec<f64> =
                        pts.iter().map(|p| p.rate_dps - est(kind, p)).collect();
                    let stats = ErrorStats::from_errors_dps(&residuals)?;
                    let reduction = Reduction::between(&before, &stats)?;
                    Ok(After {
                        kind,
                        stats,
                        reduction,
                    })
                })
                .collect::<anyhow::Result<Vec<_>>>()?;
            Ok(SetFigures { before, after })
        };
        Ok(Self {
            modelling: figures(modelling)?,
            verification: figures(verification)?,
        })
    }
}
