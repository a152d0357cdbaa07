//! The before/after table of the paper's section 4.6, as the workbench shows it: max,
//! min and RMS of the rate error before compensation (Δω of the nominal calibration)
//! and after it (ω − ω_est), with % reductions, for the modelling and the verification
//! set, and for the three models the library's report compares on the same split.

use crate::calib::{ErrorStats, Reduction, StatsError};
use crate::report::{Method, Report};

/// The models compared, in table order.
pub const METHODS: [Method; 3] = [Method::RbfError, Method::RbfRate, Method::Polynomial];

/// Short column heading of a method.
pub fn method_label(m: Method) -> &'static str {
    match m {
        Method::RbfError => "RBF Δω",
        Method::RbfRate => "RBF ω",
        Method::Polynomial => "polynomial",
    }
}

/// Tooltip of a method.
pub fn method_hint(m: Method) -> &'static str {
    match m {
        Method::RbfError => {
            "RBF network learning the rate error Δω = f(u, T); ω_est = ω_c + Δω_est (the paper's method)"
        }
        Method::RbfRate => {
            "RBF network learning the rate ω = f(u, T) directly (the paper's reference [3])"
        }
        Method::Polynomial => {
            "Least-squares polynomial p(u, T) learning Δω, degree chosen by cross-validation"
        }
    }
}

/// One model's figures on one set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct After {
    /// Which model.
    pub method: Method,
    /// Statistics of ω − ω_est, deg/s.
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
    pub fn of(&self, method: Method) -> Option<&After> {
        self.after.iter().find(|a| a.method == method)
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
    /// The table of a report; the modelling set's reductions (which the report does
    /// not state) are computed the same way as the verification set's.
    pub fn of_report(r: &Report) -> Result<Self, StatsError> {
        let mut modelling = SetFigures {
            before: r.modelling.before,
            after: Vec::new(),
        };
        let mut verification = SetFigures {
            before: r.verification.before,
            after: Vec::new(),
        };
        for row in &r.comparison {
            modelling.after.push(After {
                method: row.method,
                stats: row.modelling_after,
                reduction: Reduction::between(&r.modelling.before, &row.modelling_after)?,
            });
            verification.after.push(After {
                method: row.method,
                stats: row.verification_after,
                reduction: row.reduction_pct,
            });
        }
        Ok(Self {
            modelling,
            verification,
        })
    }
}
