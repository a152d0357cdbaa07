//! The model's numerical health as the report prints it: named figures, each with an
//! optional status, filled by whoever computes them (conditioning of the design,
//! weight magnitudes, float32 agreement, …).

use serde::{Deserialize, Serialize};

use crate::model_file::{F32_SAFE_DPS, Health};

/// How a health figure stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HealthStatus {
    /// Within its expected range.
    Ok,
    /// Worth a look; the model may still be usable.
    Warning,
    /// Outside its range: the model should not be used as is.
    Problem,
}

impl HealthStatus {
    /// The word printed.
    pub fn label(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Warning => "warning",
            Self::Problem => "problem",
        }
    }
}

/// One health figure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HealthItem {
    /// What it is, e.g. `condition number of the design`.
    pub name: String,
    /// Its value as printed, with unit.
    pub value: String,
    /// How it stands, when judged.
    #[serde(default)]
    pub status: Option<HealthStatus>,
    /// What it means or what to do.
    #[serde(default)]
    pub note: String,
}

/// The report's numerical-health section.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NumericalHealth {
    /// The figures, in the order printed.
    pub items: Vec<HealthItem>,
}

impl NumericalHealth {
    /// A section from any JSON object: one item per key (nested objects flattened to
    /// `outer.inner`), the value printed as JSON writes it, no status.
    pub fn from_json(value: &serde_json::Value) -> Self {
        fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<HealthItem>) {
            match v {
                serde_json::Value::Object(map) => {
                    for (k, v) in map {
                        let name = if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        };
                        walk(&name, v, out);
                    }
                }
                serde_json::Value::String(s) => out.push(item(prefix, s.clone())),
                other => out.push(item(prefix, other.to_string())),
            }
        }
        fn item(name: &str, value: String) -> HealthItem {
            HealthItem {
                name: name.to_owned(),
                value,
                status: None,
                note: String::new(),
            }
        }
        let mut items = Vec::new();
        walk("", value, &mut items);
        Self { items }
    }
}

impl NumericalHealth {
    /// The section of a model's measured health ([`Health`]): the weight magnitudes,
    /// the condition estimate and the float32 deviation, the last judged against
    /// [`F32_SAFE_DPS`].
    pub fn of_health(h: &Health) -> Self {
        let safe = h.is_f32_safe();
        Self {
            items: vec![
                HealthItem {
                    name: "sum of |weights|".into(),
                    value: format!("{:.3e} deg/s", h.weight_abs_sum),
                    status: None,
                    note: String::new(),
                },
                HealthItem {
                    name: "largest |weight|".into(),
                    value: format!("{:.3e} deg/s", h.weight_abs_max),
                    status: None,
                    note: String::new(),
                },
                HealthItem {
                    name: "condition estimate".into(),
                    value: format!("{:.3e}", h.condition),
                    status: None,
                    note: "how much the neurons' contributions exceed the correction they \
                           sum to (1: no cancellation)"
                        .into(),
                },
                HealthItem {
                    name: "float32 deviation over the modelling range".into(),
                    value: format!("{:.3e} deg/s ({}² grid)", h.f32_max_deviation_dps, h.grid),
                    status: Some(if safe {
                        HealthStatus::Ok
                    } else {
                        HealthStatus::Problem
                    }),
                    note: h.warning().unwrap_or_else(|| {
                        format!("float32-safe: within {F32_SAFE_DPS:e} deg/s of the double model")
                    }),
                },
            ],
        }
    }
}
