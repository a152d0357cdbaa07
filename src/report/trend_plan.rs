//! Which trends a fit tries under the network: the one `--trend` names, or, for
//! `auto`, every polynomial degree up to [`TREND_MAX_DEGREE`] and every physical degree
//! up to [`MAX_PHYSICAL_DEGREE`], scored alone by the search's own folds.

use super::spec::{ModelSettings, ReportError};
use super::{Setting, TrendSetting};
use crate::calib::Nominal;
use crate::model_file::Target;
use crate::rbf::Input;
use crate::rbf::tune::{Samples, TrendCell, TuneParams, trends};
use crate::trend::{MAX_PHYSICAL_DEGREE, TrendSpec};

/// Highest polynomial degree `auto` tries as a trend. Degrees 9 and 10 scored best
/// alone by interleaved cross-validation on the `rough` simulated gyro (CV RMS 0.029
/// deg/s at degree 9 against 0.066 at 7) but oscillate between its temperature set
/// points: verification RMS 0.109 deg/s, against 0.026 for a network on the degree-8
/// search. The polynomial baseline goes up to
/// [`POLY_MAX_DEGREE`](super::POLY_MAX_DEGREE) when it cross-validates its own degree.
pub const TREND_MAX_DEGREE: usize = 8;

/// The trends a fit of `target` tries: the one to use when nothing is searched, and
/// the candidates the search scores alone.
#[derive(Clone, Debug, PartialEq)]
pub struct TrendPlan {
    /// The trend given (`None` with `auto`: the search chooses; or with `none`).
    pub given: Option<TrendSpec>,
    /// Every trend scored alone.
    pub candidates: Vec<TrendSpec>,
}

/// The physical trend of degree `degree` for `target`: for the error target it
/// predicts Δω of the nominal calibration `nominal`.
pub fn physical(degree: usize, target: Target, nominal: &Nominal) -> TrendSpec {
    TrendSpec::Physical {
        degree,
        nominal: match target {
            Target::Error => Some(*nominal),
            Target::Rate => None,
        },
    }
}

/// The plan of `spec` for `target` (see the module docs); none for exact `newrb`
/// (`regularization = 0`) with `auto`.
pub fn plan(spec: &ModelSettings, target: Target, nominal: &Nominal) -> TrendPlan {
    let given = |t: TrendSpec| TrendPlan {
        given: Some(t),
        candidates: vec![t],
    };
    match spec.trend {
        TrendSetting::None => TrendPlan {
            given: None,
            candidates: Vec::new(),
        },
        TrendSetting::Degree(d) => given(TrendSpec::Polynomial(d)),
        TrendSetting::Physical(d) => given(physical(d, target, nominal)),
        TrendSetting::Auto if spec.regularization == Setting::Given(0.0) => TrendPlan {
            given: None,
            candidates: Vec::new(),
        },
        TrendSetting::Auto => TrendPlan {
            given: None,
            candidates: (0..=TREND_MAX_DEGREE)
                .map(TrendSpec::Polynomial)
                .chain((0..=MAX_PHYSICAL_DEGREE).map(|d| physical(d, target, nominal)))
                .collect(),
        },
    }
}

/// The trend to train on without a search: the given one, or the best float32-safe
/// candidate alone by cross-validation (with its scores).
pub fn choose(
    plan: &TrendPlan,
    params: &TuneParams,
    x: &[Input],
    t: &[f64],
) -> Result<(Option<TrendSpec>, Vec<TrendCell>), ReportError> {
    if plan.given.is_some() || plan.candidates.is_empty() {
        return Ok((plan.given, Vec::new()));
    }
    let cells = trends::score_all(
        &TuneParams {
            trend_candidates: plan.candidates.clone(),
            ..params.clone()
        },
        Samples {
            inputs: x,
            targets: t,
        },
    )
    .map_err(|source| ReportError::Tune {
        target: "trend",
        source,
    })?;
    Ok((trends::best(&cells).map(|i| cells[i].trend), cells))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trend_flag_values_parse_and_print_as_the_flag_spells_them() {
        for (text, setting) in [
            ("physical", TrendSetting::Physical(2)),
            ("physical:3", TrendSetting::Physical(3)),
            ("physical:0", TrendSetting::Physical(0)),
            ("7", TrendSetting::Degree(7)),
            ("auto", TrendSetting::Auto),
        ] {
            let parsed: TrendSetting = text.parse().unwrap();
            assert_eq!(parsed, setting);
            assert_eq!(parsed.to_string().parse::<TrendSetting>().unwrap(), setting);
        }
        let e = "physical:5".parse::<TrendSetting>().unwrap_err();
        assert!(e.contains("0 to 4"), "{e}");
        assert!("physical:x".parse::<TrendSetting>().is_err());
    }

    #[test]
    fn auto_tries_every_family_and_degree_and_physical_error_trends_carry_the_nominal() {
        let nominal = Nominal {
            k0_v_per_dps: 8.4e-3,
            u0_v: 0.0126,
        };
        let p = plan(&ModelSettings::default(), Target::Error, &nominal);
        assert_eq!(p.given, None);
        assert_eq!(
            p.candidates.len(),
            TREND_MAX_DEGREE + 1 + MAX_PHYSICAL_DEGREE + 1
        );
        assert!(p.candidates.contains(&TrendSpec::Physical {
            degree: 3,
            nominal: Some(nominal)
        }));
        let given = ModelSettings {
            trend: TrendSetting::Physical(1),
            ..ModelSettings::default()
        };
        let p = plan(&given, Target::Rate, &nominal);
        let one = TrendSpec::Physical {
            degree: 1,
            nominal: None,
        };
        assert_eq!((p.given, p.candidates), (Some(one), vec![one]));
    }
}
