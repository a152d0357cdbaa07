use super::*;

fn data() -> (Vec<Input>, Vec<f64>) {
    let inputs: Vec<Input> = (0..60)
        .map(|i| Input::new(-1.0 + (i % 12) as f64 / 5.5, -20.0 + 10.0 * (i / 12) as f64))
        .collect();
    // A smooth surface plus a deterministic ±0.05 "noise" pattern.
    let t = inputs
        .iter()
        .enumerate()
        .map(|(i, p)| {
            5.0 * (1.3 * p.voltage_v).sin()
                + 0.02 * p.temperature_c
                + if i % 2 == 0 { 0.05 } else { -0.05 }
        })
        .collect();
    (inputs, t)
}

fn run(params: &TuneParams, x: &[Input], t: &[f64]) -> TuneResult {
    tune(
        params,
        Samples {
            inputs: x,
            targets: t,
        },
        None,
        &mut |_| {},
        &CancelToken::new(),
    )
    .unwrap()
}

#[test]
fn the_chosen_cell_is_the_simplest_float32_safe_one_within_one_standard_error() {
    let (x, t) = data();
    let r = run(&TuneParams::default(), &x, &t);
    let min = r
        .cells
        .iter()
        .map(|c| c.cv_rms)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.cells[r.min_cv].cv_rms, min);
    // Held-out error can't beat the noise floor by much, nor be worse than the spread of t.
    assert!(min > 0.02 && min < 1.0, "{min}");
    assert!(r.f32_safe);
    let chosen = r.best_cell();
    // The cell's float32 figure is what the network trained with its settings shows.
    let m = chosen
        .params(RbfParams::new())
        .check()
        .unwrap()
        .fit(&x, &t, |_| {}, &CancelToken::new())
        .unwrap();
    assert_eq!(
        Some(crate::rbf::single::f32_max_deviation(&m, F32_CHECK_GRID)),
        chosen.f32_deviation
    );
    assert!(chosen.f32_deviation.unwrap() <= F32_SCREEN_DPS);
    // Every cell the choice depends on was measured: those with a smaller CV RMS than
    // the best safe one are all unsafe, and the safe cells within one standard error
    // of it were compared.
    let f32_of = |c: &TuneCell| {
        c.f32_deviation.unwrap_or_else(|| {
            let m = c
                .params(RbfParams::new())
                .check()
                .unwrap()
                .fit(&x, &t, |_| {}, &CancelToken::new())
                .unwrap();
            crate::rbf::single::f32_max_deviation(&m, F32_CHECK_GRID)
        })
    };
    let safe = || r.cells.iter().filter(|c| f32_of(c) <= F32_SCREEN_DPS);
    let best_safe = safe().map(|c| c.cv_rms).fold(f64::INFINITY, f64::min);
    let se = safe().find(|c| c.cv_rms == best_safe).unwrap().cv_se;
    assert!(chosen.cv_rms <= best_safe + se);
    // No safe cell within one standard error has fewer neurons, or as many and a
    // smaller weight norm.
    for c in safe().filter(|c| c.cv_rms <= best_safe + se) {
        assert!(
            c.neurons > chosen.neurons
                || (c.neurons == chosen.neurons && c.weight_norm >= chosen.weight_norm),
            "{c:?} is simpler than the chosen {chosen:?}"
        );
    }
}

fn cell(cv_rms: f64, cv_se: f64, neurons: usize, weight_norm: f64, f32_deviation: f64) -> TuneCell {
    TuneCell {
        spread: 1.0,
        goal: 1e-3,
        regularization: 1e-6,
        cv_rms,
        cv_se,
        neurons,
        train_mse: 0.0,
        weight_norm,
        verification_rms: None,
        f32_deviation: Some(f32_deviation),
    }
}

#[test]
fn an_edge_is_judged_by_a_tied_competing_cell_inside_the_grids() {
    let unsafe_dev = 10.0 * F32_SCREEN_DPS;
    // Cell 0 is the best and at an edge (the spread 9 below); its standard error is
    // 0.001, so cells within 1e-4 of its CV RMS are tied with it.
    let mut cells = [
        cell(0.0100, 0.001, 2, 1.0, 1e-5),
        // Tied and inside, but not float32-safe: does not compete.
        cell(0.01005, 0.001, 2, 1.0, unsafe_dev),
        // Inside, but 0.2 standard errors worse: not tied.
        cell(0.0102, 0.001, 2, 1.0, 1e-5),
        // Tied, safe and inside: the cell the edges are judged by.
        cell(0.01008, 0.001, 2, 1.0, 1e-5),
    ];
    for (i, c) in cells.iter_mut().enumerate() {
        c.spread = if i == 0 { 9.0 } else { 1.0 };
    }
    let choice = choose::Choice {
        chosen: 0,
        best_competing: 0,
        f32_safe: true,
    };
    let at_end = |c: &TuneCell| c.spread == 9.0;
    assert_eq!(choose::edge_cell(&cells, choice, at_end), 3);
    // Without the tied cell the best at the edge stands, and the grid widens there.
    assert_eq!(choose::edge_cell(&cells[..3], choice, at_end), 0);
    // A best inside every grid is its own.
    assert_eq!(choose::edge_cell(&cells, choice, |_| false), 0);
}

#[test]
fn a_network_that_single_precision_cannot_add_up_never_wins_over_a_safe_one() {
    let unsafe_dev = 10.0 * F32_SCREEN_DPS;
    let cells = [
        // The smallest CV RMS, but not float32-safe.
        cell(0.010, 0.001, 30, 1e6, unsafe_dev),
        // Safe; the best of the safe ones, with a standard error of 0.004.
        cell(0.020, 0.004, 40, 50.0, 1e-5),
        // Safe, within one standard error of 0.020, fewer neurons: the choice.
        cell(0.023, 0.002, 20, 80.0, 1e-5),
        // Safe, as few neurons, larger norm.
        cell(0.022, 0.002, 20, 90.0, 1e-5),
        // Safe and simplest, but outside one standard error.
        cell(0.025, 0.001, 5, 10.0, 1e-5),
        // Unsafe and simpler still.
        cell(0.021, 0.001, 3, 1e5, unsafe_dev),
    ];
    let mut cells = cells;
    let c = choose::choose(&mut cells, |_| unreachable!("every cell is measured"));
    assert_eq!(
        c,
        choose::Choice {
            chosen: 2,
            best_competing: 1,
            f32_safe: true
        }
    );
    assert_eq!(choose::min_cv(&cells), 0);
    // With no safe cell, all compete and the choice says so.
    let none_safe: Vec<TuneCell> = cells
        .iter()
        .map(|c| TuneCell {
            f32_deviation: Some(unsafe_dev),
            ..*c
        })
        .collect();
    let mut none_safe = none_safe;
    let c = choose::choose(&mut none_safe, |_| unreachable!("every cell is measured"));
    assert_eq!((c.best_competing, c.f32_safe), (0, false));
    // Within 0.010 + 0.001: only the best itself.
    assert_eq!(c.chosen, 0);

    // Measured lazily: only the cells the choice depends on.
    let devs: Vec<f64> = cells.iter().map(|c| c.f32_deviation.unwrap()).collect();
    let mut unknown: Vec<TuneCell> = cells
        .iter()
        .map(|c| TuneCell {
            f32_deviation: None,
            ..*c
        })
        .collect();
    let mut measured = Vec::new();
    let lazy = choose::choose(&mut unknown, |i| {
        measured.push(i);
        devs[i]
    });
    assert_eq!(lazy.chosen, 2);
    measured.sort_unstable();
    // CV order 0 (unsafe), 5 (unsafe), 1 (the best safe), then 3 and 2 within 0.020 +
    // 0.004; 4 (0.025) is outside and never measured.
    assert_eq!(measured, vec![0, 1, 2, 3, 5]);
    assert_eq!(unknown[4].f32_deviation, None);

    // What the result says about it.
    let result = |cells: Vec<TuneCell>, best: usize, f32_safe: bool| TuneResult {
        folds: 5,
        grouping: FoldGrouping::default(),
        spreads: vec![1.0],
        goals: vec![1e-3],
        regularizations: vec![1e-6],
        cells,
        best,
        min_cv: 0,
        f32_safe,
        edge_cell: 0,
        trend: None,
        trends: Vec::new(),
        trend_alone: None,
        widening: Widening {
            spread: Edge::AtLimit { steps: 2 },
            ..Widening::default()
        },
    };
    let r = result(cells.to_vec(), 2, true);
    let w = r.warnings();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].contains("spread is at the limit"), "{w:?}");
    assert!(w[1].contains("float32 safety costs accuracy") && w[1].contains("2.300e-2"));
    assert!(
        r.summary()
            .contains("at the documented limit of its grid (widened by 2)")
    );
    let r = result(none_safe, 0, false);
    assert!(
        r.warnings()
            .iter()
            .any(|w| w.contains("no setting of the search is float32-safe"))
    );
    assert!(r.summary().ends_with("choice no setting is float32-safe"));
}

#[test]
fn with_a_trend_every_fold_fits_its_own_and_the_goals_measure_what_it_leaves() {
    let (x, t) = data();
    let params = TuneParams {
        spreads: Some(vec![0.7]),
        regularizations: Some(vec![1e-6]),
        folds: Some(3),
        score_extrapolation: true,
        trend: Some(crate::trend::TrendSpec::Polynomial(2)),
        ..TuneParams::default()
    };
    let r = run(&params, &x, &t);
    // The default goals are those of the residual of the degree-2 trend (the grid may
    // have widened beyond them).
    let xy: Vec<[f64; 2]> = x.iter().map(|p| [p.voltage_v, p.temperature_c]).collect();
    let p = crate::poly::PolyParams::new(2).fit(&xy, &t).unwrap();
    let left: Vec<f64> = xy
        .iter()
        .zip(&t)
        .map(|(a, b)| b - p.predict(a[0], a[1]))
        .collect();
    for g in default_goals(&left) {
        assert!(
            r.goals.iter().any(|h| (h / g - 1.0).abs() < 1e-12),
            "goal {g} missing from {:?}",
            r.goals
        );
    }
    // A cell's CV RMS is that of networks whose trend was fitted on the fold's
    // training samples alone.
    let cell = r.best_cell();
    let fit = cell
        .params(RbfParams::new().trend(Some(crate::trend::TrendSpec::Polynomial(2))))
        .check()
        .unwrap();
    let mut sse = 0.0;
    for f in 0..3 {
        let keep: Vec<usize> = (0..x.len()).filter(|i| i % 3 != f).collect();
        let xs: Vec<Input> = keep.iter().map(|&i| x[i]).collect();
        let ts: Vec<f64> = keep.iter().map(|&i| t[i]).collect();
        let m = fit.fit(&xs, &ts, |_| {}, &CancelToken::new()).unwrap();
        assert_eq!(m.trend().map(|p| p.degree()), Some(2));
        sse += (f..x.len())
            .step_by(3)
            .map(|i| (t[i] - m.predict_input(x[i])).powi(2))
            .sum::<f64>();
    }
    approx::assert_relative_eq!(
        cell.cv_rms,
        (sse / x.len() as f64).sqrt(),
        max_relative = 1e-12
    );
}

#[test]
fn a_cell_scores_exactly_the_folds_it_describes() {
    let (x, t) = data();
    let params = TuneParams {
        spreads: Some(vec![0.7]),
        goals: Some(vec![1e-2]),
        regularizations: Some(vec![0.0]),
        folds: Some(3),
        score_extrapolation: true,
        ..TuneParams::default()
    };
    let r = tune(
        &params,
        Samples {
            inputs: &x,
            targets: &t,
        },
        Some(Samples {
            inputs: &x,
            targets: &t,
        }),
        &mut |_| {},
        &CancelToken::new(),
    )
    .unwrap();
    assert_eq!(r.widening, Widening::default());
    let fit = RbfParams::new().spread(0.7).goal(1e-2).check().unwrap();
    let mut sse = 0.0;
    let mut fold_rms = Vec::new();
    for f in 0..3 {
        let keep: Vec<usize> = (0..x.len()).filter(|i| i % 3 != f).collect();
        let xs: Vec<Input> = keep.iter().map(|&i| x[i]).collect();
        let ts: Vec<f64> = keep.iter().map(|&i| t[i]).collect();
        let m = fit.fit(&xs, &ts, |_| {}, &CancelToken::new()).unwrap();
        let s = (f..x.len())
            .step_by(3)
            .map(|i| (t[i] - m.predict_input(x[i])).powi(2))
            .sum::<f64>();
        sse += s;
        fold_rms.push((s / 20.0).sqrt());
    }
    let cell = r.best_cell();
    approx::assert_relative_eq!(
        cell.cv_rms,
        (sse / x.len() as f64).sqrt(),
        max_relative = 1e-12
    );
    let mean = fold_rms.iter().sum::<f64>() / 3.0;
    let sd = (fold_rms.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    approx::assert_relative_eq!(cell.cv_se, sd / 3f64.sqrt(), max_relative = 1e-9);
    let whole = fit.fit(&x, &t, |_| {}, &CancelToken::new()).unwrap();
    assert_eq!(cell.neurons, whole.neurons());
    approx::assert_relative_eq!(
        cell.verification_rms.unwrap(),
        whole.training().train_mse.sqrt(),
        max_relative = 1e-9
    );
}

#[test]
fn a_grid_widens_at_the_edge_holding_the_best_up_to_its_limit() {
    let mut a = grid::Axis::default(vec![1.0, 2.0, 4.0]);
    // Best inside: nothing to do.
    assert!(!a.widen_at(2.0));
    assert_eq!(a.edge(2.0), Edge::Inside);
    // Best at the top: two more points of the grid's own ratio.
    assert!(a.widen_at(4.0));
    assert_eq!(a.values, vec![1.0, 2.0, 4.0, 8.0, 16.0]);
    assert_eq!(a.edge(8.0), Edge::Widened { steps: 2 });
    // Up to the limit, ten times the default top, and no further.
    assert!(a.widen_at(16.0));
    assert_eq!(a.values.last(), Some(&40.0));
    assert!(!a.widen_at(40.0));
    assert_eq!(a.edge(40.0), Edge::AtLimit { steps: 4 });
    // A given grid never widens.
    let mut g = grid::Axis::given(vec![4.0, 1.0]);
    assert!(!g.widen_at(4.0));
    assert_eq!(g.edge(4.0), Edge::Given);
}

#[test]
fn the_goal_grid_reaches_the_trend_alone_and_widens_only_downwards() {
    let t = [0.0, 1.0, 2.0, 3.0];
    let var = 1.25;
    let goals = default_goals(&t);
    // From the network's smallest (var(t): the trend alone) down to var(t)·10⁻⁸.
    assert_eq!(goals[0], var);
    assert_eq!(goals[1], var / 2.0);
    assert!((goals[goals.len() - 1] / (var * 1e-8) - 1.0).abs() < 1e-12);
    assert!(goals.windows(2).all(|w| w[1] < w[0]), "{goals:?}");
    let mut a = grid::Axis::default_goals(goals);
    // At the top nothing lies beyond (a larger goal trains the same network), so the
    // grid does not grow there and the best there is no limit to report.
    assert!(!a.widen_at(var));
    assert!(!a.is_end(var));
    assert_eq!(a.edge(var), Edge::Inside);
    // At the bottom it widens by decades.
    let bottom = a.values[0];
    assert!(a.is_end(bottom));
    assert!(a.widen_at(bottom));
    assert!((a.values[0] / (bottom / 100.0) - 1.0).abs() < 1e-12);
}

#[test]
fn the_search_ends_with_the_best_inside_every_default_grid_or_at_its_limit() {
    let (x, t) = data();
    let r = run(&TuneParams::default(), &x, &t);
    let best = r.cells[r.edge_cell];
    let default_spreads = default_spreads(&x, InputMode::Scaled);
    for (edge, values, v, default_len) in [
        (
            r.widening.spread,
            &r.spreads,
            best.spread,
            default_spreads.len(),
        ),
        (
            r.widening.regularization,
            &r.regularizations,
            best.regularization,
            default_regularizations().len(),
        ),
    ] {
        let at_end = v == values[0] || v == values[values.len() - 1];
        match edge {
            Edge::Inside => assert!(!at_end && values.len() == default_len),
            Edge::Widened { steps } => {
                assert!(!at_end && values.len() == default_len + steps)
            }
            Edge::AtLimit { .. } => assert!(at_end),
            Edge::Given => panic!("a default grid is not given"),
        }
    }
}

#[test]
fn rejects_impossible_fold_counts() {
    let (x, t) = data();
    let s = Samples {
        inputs: &x[..4],
        targets: &t[..4],
    };
    let params = TuneParams {
        folds: Some(5),
        ..TuneParams::default()
    };
    let err = tune(&params, s, None, &mut |_| {}, &CancelToken::new()).unwrap_err();
    assert_eq!(
        err,
        TuneError::Folds {
            folds: 5,
            samples: 4
        }
    );
}

#[test]
fn temperature_folds_hold_out_whole_temperatures() {
    let (x, _) = data();
    let f = folds::assign(FoldGrouping::Temperature, &x, 5).unwrap();
    for (p, &fold) in x.iter().zip(&f) {
        // Temperatures −20, −10, …, 20 °C are levels 0…4.
        assert_eq!(fold, ((p.temperature_c + 20.0) / 10.0).round() as usize);
    }
    assert!(folds::assign(FoldGrouping::Temperature, &x, 6).is_none());
}

/// Readings of Eq. 1 (kd = 4 V, kg = 2.1e-3 rad per deg/s, u0 drifting with T) with a
/// little noise, and their Δω for K0 = kd·kg, u0 = 0.
fn eq1_samples() -> (Vec<Input>, Vec<f64>, crate::calib::Nominal) {
    let nominal = crate::calib::Nominal {
        k0_v_per_dps: 4.0 * 2.1e-3,
        u0_v: 0.0,
    };
    let (mut x, mut t) = (Vec::new(), Vec::new());
    let mut k = 0u32;
    for temp in [-30.0, -10.0, 10.0, 30.0, 50.0] {
        for i in -6..=6 {
            let w = 50.0 * f64::from(i);
            // Deterministic ±0.5 mV "noise".
            k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            let noise = (f64::from(k >> 16) / 65_536.0 - 0.5) * 1e-3;
            let u = 1e-4 * temp + 4.0 * (2.1e-3 * w).sin() + noise;
            x.push(Input::new(u, temp));
            t.push(w - nominal.omega_c_dps(u));
        }
    }
    (x, t, nominal)
}

#[test]
fn the_choice_never_loses_to_the_best_float32_safe_trend_alone_by_more_than_its_standard_error() {
    let (x, t, nominal) = eq1_samples();
    let candidates: Vec<crate::trend::TrendSpec> = (0..=4)
        .map(crate::trend::TrendSpec::Polynomial)
        .chain((0..=2).map(|degree| crate::trend::TrendSpec::Physical {
            degree,
            nominal: Some(nominal),
        }))
        .collect();
    let params = TuneParams {
        spreads: Some(vec![0.3, 1.0]),
        regularizations: Some(vec![1e-6]),
        trend_candidates: candidates.clone(),
        ..TuneParams::default()
    };
    let r = run(&params, &x, &t);
    assert_eq!(r.trends.len(), candidates.len());
    // The physical trend is the sensor's own curve: it beats every polynomial here.
    let best = trends::best(&r.trends).unwrap();
    assert_eq!(r.trends[best].trend.family(), "physical");
    assert_eq!(r.trend, Some(r.trends[best].trend));
    let b = &r.trends[best];
    let limit = b.cv_rms.unwrap() + b.cv_se;
    assert!(
        r.trend_alone.is_some() || r.best_cell().cv_rms <= limit,
        "chosen CV RMS {} against the trend alone's {limit}",
        r.best_cell().cv_rms
    );
}
