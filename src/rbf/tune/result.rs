//! The outcome of a search ([`TuneResult`]): every cell scored, the chosen one, the
//! trends alone and what the grid edges and the float32 rule did.

use serde::{Deserialize, Serialize};

use super::*;

/// The outcome of a search: every cell, ordered by spread, then λ, then goal
/// (descending), the cell chosen and the one with the smallest CV RMS.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TuneResult {
    /// Folds used.
    pub folds: usize,
    /// How samples were grouped into folds.
    #[serde(default)]
    pub grouping: FoldGrouping,
    /// Spreads tried, ascending.
    pub spreads: Vec<f64>,
    /// Goals tried, descending.
    pub goals: Vec<f64>,
    /// Ridge parameters tried, ascending.
    #[serde(default)]
    pub regularizations: Vec<f64>,
    /// Every cell tried.
    pub cells: Vec<TuneCell>,
    /// Index of the chosen cell (the one-standard-error rule, see the module docs).
    pub best: usize,
    /// Index of the cell with the smallest CV RMS, float32-safe or not.
    #[serde(default)]
    pub min_cv: usize,
    /// Whether the chosen network is float32-safe (whether any cell is).
    #[serde(default)]
    pub f32_safe: bool,
    /// What the search did at the edges of its grids.
    #[serde(default)]
    pub widening: Widening,
    /// Index of the cell the grids' edges were judged by: the smallest CV RMS of the
    /// competing (float32-safe) cells, or a competing cell tied with it
    /// ([`EDGE_TIE_SE`]) inside every grid.
    #[serde(default)]
    pub edge_cell: usize,
    /// The trend under every network of the search.
    #[serde(default)]
    pub trend: Option<crate::trend::TrendSpec>,
    /// The candidate trends alone, scored by the same folds.
    #[serde(default)]
    pub trends: Vec<TrendCell>,
    /// Index into [`trends`](Self::trends) when the chosen network's CV RMS exceeded
    /// the best float32-safe trend alone's by more than its standard error: the model
    /// is then that trend with the network's smallest goal (the trend alone).
    #[serde(default)]
    pub trend_alone: Option<usize>,
}

impl TuneResult {
    /// The chosen setting.
    pub fn best_cell(&self) -> &TuneCell {
        &self.cells[self.best]
    }

    /// What the search did, for people: each parameter's grid (given, inside,
    /// widened, at its limit) and how the float32 rule weighed on the choice.
    pub fn summary(&self) -> String {
        let edge = |name: &str, e: Edge| match e {
            Edge::Given => format!("{name} given"),
            Edge::Inside => format!("{name} inside its default grid"),
            Edge::Widened { steps } => format!("{name} inside its grid widened by {steps}"),
            Edge::AtLimit { steps } => {
                format!("{name} at the documented limit of its grid (widened by {steps})")
            }
        };
        let w = &self.widening;
        let chosen = self.best_cell();
        let min = &self.cells[self.min_cv];
        let safety = if !self.f32_safe {
            "no setting is float32-safe".to_owned()
        } else {
            match min.f32_deviation {
                Some(d) if self.min_cv != self.best && !choose::screens(d) => format!(
                    "float32-safe; the smallest CV RMS, {:.3e} against the chosen {:.3e}, was \
                     not (float32 off by {d:.1e})",
                    min.cv_rms, chosen.cv_rms
                ),
                _ => "float32-safe".to_owned(),
            }
        };
        let trend = match (self.trend_alone, self.trend) {
            (Some(i), _) => format!("; the {} trend alone", self.trends[i].trend),
            (None, Some(t)) if !self.trends.is_empty() => format!(
                "; networks on the {t} trend (best of {} trends alone)",
                self.trends.len()
            ),
            _ => String::new(),
        };
        format!(
            "{}-fold CV ({}), {} settings: {}; {}; {}; choice {}{trend}",
            self.folds,
            self.grouping.as_str(),
            self.cells.len(),
            edge("spread", w.spread),
            edge("goal", w.goal),
            edge("λ", w.regularization),
            safety
        )
    }

    /// Warnings for people: a best setting at a grid's limit, a float32 rule that cost
    /// more than one standard error of CV RMS, or no float32-safe setting at all.
    pub fn warnings(&self) -> Vec<String> {
        let mut out: Vec<String> = self.widening.warning().into_iter().collect();
        let chosen = self.best_cell();
        let min = &self.cells[self.min_cv];
        if !self.f32_safe {
            out.push(
                "no setting of the search is float32-safe; give a polynomial trend \
                 (--trend auto) or export with --precision f64 or --format lut"
                    .into(),
            );
        } else if chosen.cv_rms > min.cv_rms + min.cv_se {
            out.push(format!(
                "float32 safety costs accuracy here: the chosen setting's CV RMS is {:.3e}, \
                 the best one's {:.3e} (not float32-safe); a polynomial trend (--trend auto) \
                 usually keeps both",
                chosen.cv_rms, min.cv_rms
            ));
        }
        if let Some(t) = self.trend_alone.map(|i| &self.trends[i]) {
            out.push(format!(
                "every network cross-validated worse than the {} trend alone (CV RMS {:.3e} \
                 against {:.3e} ± {:.1e}): the model is that trend alone",
                t.trend,
                chosen.cv_rms,
                t.cv_rms.unwrap_or(f64::NAN),
                t.cv_se
            ));
        }
        out
    }

    /// The cells of goal index `g` at the chosen λ, in order of spread: one curve.
    pub fn curve(&self, g: usize) -> impl Iterator<Item = &TuneCell> {
        let goal = self.goals.get(g).copied().unwrap_or(f64::NAN);
        let lambda = self.best_cell().regularization;
        self.cells
            .iter()
            .filter(move |c| c.goal == goal && c.regularization == lambda)
    }
}
