//! Logs derived from the simulator's clean modelling run the way other lab equipment,
//! Excel and LabVIEW write them: °F and K temperatures as suffixes, brackets or flags,
//! a microsecond counter, a units row under the names, Excel's `sep=` line, Fortran
//! `D` exponents, and a number format every row fails. Each gives the clean log's
//! points (same plateaus and samples, values within 1e-9 relative) or stops with a
//! message naming the file, line, column, what was expected and the flag.

use std::sync::OnceLock;

use fogcal::import::{ImportSettings, ImportWarning, LogSource, TempSource, TempUnit};
use fogcal::points::{
    CalibrationPoint, ExtractError, ExtractInput, Extraction, PlateauParams, extract_points,
};
use fogcal::progress::CancelToken;
use fogcal::sim::{ExperimentPlan, GyroModel, simulate, write_thermostat_log, write_turntable_log};

/// The clean turntable and thermostat logs of the simulator's modelling run.
fn clean() -> &'static (String, String) {
    static LOGS: OnceLock<(String, String)> = OnceLock::new();
    LOGS.get_or_init(|| {
        let session = simulate(&GyroModel::default(), &ExperimentPlan::paper(), 25).unwrap();
        let run = session.runs()[0];
        let (mut t, mut th) = (Vec::new(), Vec::new());
        write_turntable_log(&mut t, run.turntable_rows()).unwrap();
        write_thermostat_log(&mut th, run.thermostat_rows()).unwrap();
        (
            String::from_utf8(t).unwrap(),
            String::from_utf8(th).unwrap(),
        )
    })
}

fn extract(
    turntable: &str,
    thermostat: Option<&str>,
    settings: &ImportSettings,
) -> Result<Extraction, ExtractError> {
    extract_bytes(turntable.as_bytes().to_vec(), thermostat, settings)
}

fn extract_bytes(
    turntable: Vec<u8>,
    thermostat: Option<&str>,
    settings: &ImportSettings,
) -> Result<Extraction, ExtractError> {
    let t = LogSource::bytes("table.csv", turntable);
    let th = thermostat.map(|s| LogSource::bytes("chamber.csv", s.as_bytes().to_vec()));
    extract_points(
        &ExtractInput {
            turntable: &t,
            thermostat: th.as_ref(),
            settings,
        },
        PlateauParams::default(),
        &mut |_| {},
        &CancelToken::new(),
    )
}

fn ok(turntable: &str, thermostat: Option<&str>, settings: &ImportSettings) -> Extraction {
    extract(turntable, thermostat, settings).unwrap_or_else(|e| panic!("{e}"))
}

fn err(turntable: &str, thermostat: Option<&str>, settings: &ImportSettings) -> String {
    match extract(turntable, thermostat, settings) {
        Ok(x) => panic!("expected an error, got {} points", x.points.len()),
        Err(e) => e.to_string(),
    }
}

/// The clean log's points with the gyro temperature.
fn gyro_reference() -> &'static [CalibrationPoint] {
    static P: OnceLock<Vec<CalibrationPoint>> = OnceLock::new();
    P.get_or_init(|| ok(&clean().0, None, &ImportSettings::default()).points)
}

/// The clean logs' points with the chamber temperature.
fn chamber_reference() -> &'static [CalibrationPoint] {
    static P: OnceLock<Vec<CalibrationPoint>> = OnceLock::new();
    P.get_or_init(|| {
        let s = ImportSettings {
            temp_source: TempSource::Chamber,
            ..ImportSettings::default()
        };
        ok(&clean().0, Some(&clean().1), &s).points
    })
}

/// The same plateaus and samples, every value within 1e-9 relative.
fn assert_same(got: &[CalibrationPoint], want: &[CalibrationPoint]) {
    assert_eq!(got.len(), want.len(), "point count");
    assert!(want.len() >= 100, "the reference has {} points", want.len());
    for (g, w) in got.iter().zip(want) {
        assert_close(g, w);
    }
}

/// One point equal to another: samples, command, values within 1e-9 relative.
fn assert_close(g: &CalibrationPoint, w: &CalibrationPoint) {
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    {
        assert_eq!(g.samples, w.samples, "{g:?} vs {w:?}");
        assert_eq!(g.command_dps.is_some(), w.command_dps.is_some());
        let pairs = [
            (g.rate_dps, w.rate_dps),
            (g.voltage_v, w.voltage_v),
            (g.temperature_c, w.temperature_c),
            (g.voltage_std_v, w.voltage_std_v),
            (g.t_start_s, w.t_start_s),
            (g.t_end_s, w.t_end_s),
            (g.command_dps.unwrap_or(0.0), w.command_dps.unwrap_or(0.0)),
        ];
        for (a, b) in pairs {
            assert!(close(a, b), "{a} vs {b}: {g:?} vs {w:?}");
        }
    }
}

/// `text` with its first line replaced by `header` and each data row's cells mapped
/// by `cells`.
fn derive(text: &str, header: &str, mut cells: impl FnMut(&mut Vec<String>)) -> String {
    let mut lines = text.lines();
    lines.next();
    let mut out = format!("{header}\n");
    for line in lines {
        let mut c: Vec<String> = line.split(',').map(str::to_owned).collect();
        cells(&mut c);
        out.push_str(&c.join(","));
        out.push('\n');
    }
    out
}

fn num(cell: &str) -> f64 {
    cell.parse().unwrap()
}

/// `x` in °F with enough digits that reading it back loses nothing at 1e-9.
fn fahrenheit(cell: &str) -> String {
    format!("{:.12}", num(cell) * 1.8 + 32.0)
}

/// The clean turntable log without its gyro temperature column.
fn without_gyro_temp() -> String {
    derive(
        &clean().0,
        "time [s],rate_cmd [deg/s],rate [deg/s],u [V]",
        |c| {
            c.pop();
        },
    )
}

#[test]
fn a_fahrenheit_chamber_spelled_any_way_gives_the_celsius_points() {
    let table = without_gyro_temp();
    for name in [
        "chamber_F",
        "chamber_degF",
        "chamber [degF]",
        "chamber [°F]",
        "chamber [F]",
        "chamber (°F)",
        "T_chamber (degF)",
    ] {
        let th = derive(
            &clean().1,
            &format!("time [s],setpoint [°C],{name}"),
            |c| {
                c[2] = fahrenheit(&c[2]);
            },
        );
        let got = ok(&table, Some(&th), &ImportSettings::default());
        assert_same(&got.points, chamber_reference());
    }
}

#[test]
fn a_fahrenheit_gyro_sensor_suffix_gives_the_celsius_points() {
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],gyro_temp_F";
    let text = derive(&clean().0, header, |c| c[4] = fahrenheit(&c[4]));
    let got = ok(&text, None, &ImportSettings::default());
    assert_eq!(
        got.summary.import.columns.temp.as_deref(),
        Some("gyro_temp_F")
    );
    assert_same(&got.points, gyro_reference());
}

#[test]
fn temp_unit_flags_declare_fahrenheit_and_kelvin_per_log() {
    // A °F chamber beside a gyro sensor in K: each log its own unit.
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro";
    let kelvin = derive(&clean().0, header, |c| {
        c[4] = format!("{:.12}", num(&c[4]) + 273.15);
    });
    let th = derive(&clean().1, "time [s],setpoint [°C],T_chamber", |c| {
        c[2] = fahrenheit(&c[2]);
    });
    let settings = ImportSettings {
        temp_unit: Some(TempUnit::K),
        thermo_temp_unit: Some(TempUnit::F),
        temp_source: TempSource::Gyro,
        ..ImportSettings::default()
    };
    assert_same(&ok(&kelvin, Some(&th), &settings).points, gyro_reference());
    let chamber = ImportSettings {
        temp_source: TempSource::Chamber,
        ..settings
    };
    assert_same(
        &ok(&kelvin, Some(&th), &chamber).points,
        chamber_reference(),
    );
}

#[test]
fn a_temp_unit_flag_over_a_celsius_header_is_used_and_said() {
    let text = derive(
        &clean().0,
        "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]",
        |c| {
            c[4] = fahrenheit(&c[4]);
        },
    );
    let settings = ImportSettings {
        temp_unit: Some(TempUnit::F),
        ..ImportSettings::default()
    };
    let got = ok(&text, None, &settings);
    assert_same(&got.points, gyro_reference());
    let said = got.summary.import.warnings.iter().any(|w| {
        matches!(w, ImportWarning::UnitOverridden { flag: "--temp-unit", used, .. } if used == "F")
    });
    assert!(said, "{:?}", got.summary.import.warnings);
}

#[test]
fn a_microsecond_counter_gives_the_points_in_seconds() {
    for name in ["t_us", "time [us]", "time [µs]", "Zeit (µs)"] {
        let header = format!("{name},rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]");
        let text = derive(&clean().0, &header, |c| {
            // The clean log's times are whole ms: whole µs exactly.
            c[0] = format!("{}", (num(&c[0]) * 1e6).round() as i64);
        });
        assert_same(
            &ok(&text, None, &ImportSettings::default()).points,
            gyro_reference(),
        );
    }
}

/// The clean turntable log in rad/s, names without units and a units row under them.
fn with_units_row() -> String {
    let to_rad = std::f64::consts::PI / 180.0;
    derive(
        &clean().0,
        "time,rate_cmd,rate,u,T_gyro\ns,rad/s,rad/s,V,degC",
        |c| {
            c[1] = format!("{:e}", num(&c[1]) * to_rad);
            c[2] = format!("{:e}", num(&c[2]) * to_rad);
        },
    )
}

#[test]
fn a_units_row_under_the_names_is_applied() {
    let text = with_units_row();
    assert_same(
        &ok(&text, None, &ImportSettings::default()).points,
        gyro_reference(),
    );
    let declared = ImportSettings {
        header_rows: Some(2),
        ..ImportSettings::default()
    };
    assert_same(&ok(&text, None, &declared).points, gyro_reference());
}

#[test]
fn skipping_bad_rows_never_drops_a_units_row() {
    let settings = ImportSettings {
        header_rows: Some(1),
        skip_bad_rows: true,
        ..ImportSettings::default()
    };
    assert_eq!(
        err(&with_units_row(), None, &settings),
        "table.csv:2, column 'time': 's,rad/s,rad/s,V,degC' looks like a second header row \
         (names or units), not data; expected numbers from the line after the header (line 1); \
         if N lines come before the data give --header-rows N (a units row among them is applied)"
    );
}

#[test]
fn a_units_row_with_an_unknown_unit_stops_with_the_flag_and_then_the_unit() {
    let text = with_units_row().replacen("s,rad/s,rad/s", "s,rad/min,rad/s", 1);
    let e = err(&text, None, &ImportSettings::default());
    assert!(
        e.starts_with(
            "table.csv:2, column 'time': 's,rad/min,rad/s,V,degC' looks like a second header row"
        ),
        "{e}"
    );
    let declared = ImportSettings {
        header_rows: Some(2),
        ..ImportSettings::default()
    };
    assert_eq!(
        err(&text, None, &declared),
        "table.csv:1, column 'rate_cmd': unit 'rad/min' cannot be used for the commanded table \
         rate; expected one of deg/s, °/s, dps, rad/s, rpm, rev/s"
    );
}

#[test]
fn an_excel_sep_line_sets_the_delimiter() {
    let text = format!("sep=;\n{}", clean().0.replace(',', ";"));
    let got = ok(&text, None, &ImportSettings::default());
    assert_eq!(got.summary.import.dialect.delimiter, b';');
    assert_same(&got.points, gyro_reference());
}

#[test]
fn fortran_d_exponents_are_read() {
    let fortran = |cell: &str| {
        let e = format!("{:e}", num(cell));
        let (m, x) = e.split_once('e').unwrap();
        let x: i32 = x.parse().unwrap();
        format!("{m}D{}{:02}", if x < 0 { '-' } else { '+' }, x.abs())
    };
    let header = clean().0.lines().next().unwrap().to_owned();
    let text = derive(&clean().0, &header, |c| {
        for cell in &mut c[1..4] {
            *cell = fortran(cell);
        }
    });
    assert!(text.contains("D+02,"), "{}", &text[..300]);
    assert_same(
        &ok(&text, None, &ImportSettings::default()).points,
        gyro_reference(),
    );
}

#[test]
fn skipping_more_than_one_percent_of_the_rows_is_refused_with_the_cell_and_the_flag() {
    // A unit written into every rate cell: every row fails the same way.
    let header = clean().0.lines().next().unwrap().to_owned();
    let text = derive(&clean().0, &header, |c| {
        c[2] = format!("{} dps", c[2]);
    });
    let settings = ImportSettings {
        skip_bad_rows: true,
        ..ImportSettings::default()
    };
    let e = err(&text, None, &settings);
    let first = text.lines().nth(1).unwrap().split(',').nth(2).unwrap();
    assert!(e.starts_with("table.csv: "), "{e}");
    assert!(
        e.contains("rows (100.00 %) have a bad value, more than the 1 %"),
        "{e}"
    );
    assert!(e.contains("table.csv:2, column 'rate [deg/s]'"), "{e}");
    assert!(first.ends_with(" dps") && e.contains(first), "{e}");
    assert!(e.contains("--max-bad-rows-pct"), "{e}");
}

#[test]
fn up_to_the_limit_bad_rows_are_skipped_and_beyond_it_refused() {
    let header = clean().0.lines().next().unwrap().to_owned();
    // Every 150th row empties its voltage: 0.67 % of the rows.
    let mut k = 0;
    let text = derive(&clean().0, &header, |c| {
        k += 1;
        if k % 150 == 0 {
            c[3].clear();
        }
    });
    let rows = text.lines().count() as u64 - 1;
    let settings = ImportSettings {
        skip_bad_rows: true,
        ..ImportSettings::default()
    };
    let got = ok(&text, None, &settings);
    assert_eq!(got.summary.import.skipped_rows, rows / 150);
    let strict = ImportSettings {
        max_bad_rows_pct: 0.5,
        ..settings
    };
    let e = err(&text, None, &strict);
    assert!(
        e.contains("more than the 0.5 %") && e.contains("--max-bad-rows-pct"),
        "{e}"
    );
}

#[test]
fn the_clean_log_has_no_gap_inside_a_commanded_step() {
    let got = ok(&clean().0, None, &ImportSettings::default());
    let gaps: Vec<_> = got
        .summary
        .import
        .warnings
        .iter()
        .filter(|w| matches!(w, ImportWarning::TimeGap { .. }))
        .collect();
    assert!(gaps.is_empty(), "{gaps:?}");
}

#[test]
fn a_gap_inside_a_plateau_keeps_one_point_from_the_longer_side_and_names_the_lines() {
    let reference = gyro_reference();
    let cut = &reference[40];
    let (from, to) = (cut.t_start_s + 2.2, cut.t_start_s + 3.4);
    let mut lines: Vec<&str> = clean().0.lines().collect();
    let time = |l: &str| num(l.split(',').next().unwrap());
    let first_cut = lines
        .iter()
        .position(|l| !l.starts_with('t') && time(l) > from)
        .unwrap();
    lines.retain(|l| l.starts_with('t') || !(from < time(l) && time(l) <= to));
    let text = lines.join("\n") + "\n";
    // Line numbers of the derived file: the header is line 1.
    let (line_before, line_after) = (first_cut as u64, first_cut as u64 + 1);
    let got = ok(&text, None, &ImportSettings::default());
    let warned = got.summary.import.warnings.iter().find_map(|w| match w {
        ImportWarning::TimeGap {
            line_before: b,
            line_after: a,
            ..
        } => Some((*b, *a)),
        _ => None,
    });
    assert_eq!(warned, Some((line_before, line_after)));
    assert_eq!(got.points.len(), reference.len());
    for (i, (g, w)) in got.points.iter().zip(reference).enumerate() {
        if i != 40 {
            assert_close(g, w);
        }
    }
    // Both sides, computed from the rows: before the gap from the clean plateau's
    // first averaged sample; after it from one settle time (1 s) past its first
    // sample to the clean plateau's end. Both last the 2 s dwell, so without the
    // bridge the step would give two points.
    let rows: Vec<Vec<f64>> = lines[1..]
        .iter()
        .map(|l| l.split(',').map(num).collect())
        .filter(|c: &Vec<f64>| cut.t_start_s <= c[0] && c[0] <= cut.t_end_s)
        .collect();
    let t_after = rows.iter().find(|c| c[0] > to).unwrap()[0];
    let before: Vec<&Vec<f64>> = rows.iter().filter(|c| c[0] <= from).collect();
    let after: Vec<&Vec<f64>> = rows.iter().filter(|c| c[0] - t_after >= 1.0).collect();
    let dwell = |side: &[&Vec<f64>]| side[side.len() - 1][0] - side[0][0];
    assert!(dwell(&before) >= 2.0 && dwell(&after) >= 2.0);
    let kept = if dwell(&before) > dwell(&after) {
        &before
    } else {
        &after
    };
    let p = &got.points[40];
    assert_eq!(p.samples, kept.len() as u64);
    let mean = kept.iter().map(|c| c[2]).sum::<f64>() / kept.len() as f64;
    assert!(
        (p.rate_dps - mean).abs() <= 1e-9 * mean.abs().max(1.0),
        "{p:?} vs {mean}"
    );
    assert_eq!(
        (p.t_start_s, p.t_end_s),
        (kept[0][0], kept[kept.len() - 1][0])
    );
}

#[test]
fn a_latin1_header_and_a_utf8_bom_give_the_clean_points() {
    let text = &clean().0;
    assert!(text.lines().next().unwrap().contains("[°C]"));
    // Latin-1: every character of the log is one byte (° is 0xB0).
    let latin1: Vec<u8> = text
        .chars()
        .map(|c| u8::try_from(u32::from(c)).unwrap())
        .collect();
    assert!(latin1.contains(&0xB0) && std::str::from_utf8(&latin1).is_err());
    let got = extract_bytes(latin1, None, &ImportSettings::default()).unwrap();
    assert_eq!(
        got.summary.import.columns.temp.as_deref(),
        Some("T_gyro [°C]")
    );
    assert_same(&got.points, gyro_reference());
    let bom = [b"\xEF\xBB\xBF".as_slice(), text.as_bytes()].concat();
    let got = extract_bytes(bom, None, &ImportSettings::default()).unwrap();
    assert_same(&got.points, gyro_reference());
}

#[test]
fn utf16_text_is_named_as_such_with_the_way_to_convert_it() {
    let text = &clean().0[..2000];
    let le: Vec<u8> = [0xFF, 0xFE]
        .into_iter()
        .chain(text.encode_utf16().flat_map(u16::to_le_bytes))
        .collect();
    let be: Vec<u8> = text.encode_utf16().flat_map(u16::to_be_bytes).collect();
    for (bytes, name) in [(le, "UTF-16LE"), (be, "UTF-16BE")] {
        let e = extract_bytes(bytes, None, &ImportSettings::default())
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.starts_with(&format!(
                "table.csv: {name} text (Excel's \"Unicode text\")"
            )),
            "{e}"
        );
        assert!(e.contains("CSV UTF-8") && e.contains("iconv"), "{e}");
    }
}

#[test]
fn a_thermostat_logging_once_a_minute_gives_the_points_within_a_measured_error() {
    // The clean thermostat log samples every second; keep every 60th row.
    let header = clean().1.lines().next().unwrap().to_owned();
    let mut sparse = format!("{header}\n");
    for (k, line) in clean().1.lines().skip(1).enumerate() {
        if k % 60 == 0 {
            sparse.push_str(line);
            sparse.push('\n');
        }
    }
    let settings = ImportSettings {
        temp_source: TempSource::Chamber,
        ..ImportSettings::default()
    };
    let got = ok(&clean().0, Some(&sparse), &settings);
    let want = chamber_reference();
    assert_eq!(got.points.len(), want.len());
    assert_eq!(got.summary.thermostat.as_ref().unwrap().interval_s, 60.0);
    let worst = got
        .points
        .iter()
        .zip(want)
        .map(|(g, w)| {
            assert_eq!((g.samples, g.t_start_s), (w.samples, w.t_start_s));
            (g.temperature_c - w.temperature_c).abs()
        })
        .fold(0.0, f64::max);
    // Measured: 0.40 °C at worst over the run's points (seed 25), against the 1 s log.
    // Linear interpolation between readings a minute apart misses the chamber's
    // noise and its approach to a set point; it stays below the 0.5 °C tolerance.
    assert!(worst < 0.5, "{worst} °C");
}

/// The warnings about temperature-like columns no role took, as (column, message).
fn unused_temperature_warnings(x: &Extraction) -> Vec<(String, String)> {
    x.summary
        .import
        .warnings
        .iter()
        .filter_map(|w| match w {
            ImportWarning::UnusedTemperatureColumn { column, .. } => {
                Some((column.clone(), w.to_string()))
            }
            _ => None,
        })
        .collect()
}

#[test]
fn a_gyro_sensor_column_in_another_labs_words_is_read_by_its_unit() {
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],Gyro sensor [degC]";
    let text = derive(&clean().0, header, |_| {});
    let got = ok(&text, Some(&clean().1), &ImportSettings::default());
    assert_eq!(
        got.summary.import.columns.temp.as_deref(),
        Some("Gyro sensor [degC]")
    );
    assert_same(&got.points, gyro_reference());
    assert!(unused_temperature_warnings(&got).is_empty());
}

#[test]
fn a_temperature_column_no_rule_takes_is_named_with_the_flag_and_the_chamber_used() {
    // No unit and one word: no role's name rule takes `GyroTemp`.
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],GyroTemp";
    let text = derive(&clean().0, header, |_| {});
    let got = ok(&text, Some(&clean().1), &ImportSettings::default());
    assert_same(&got.points, chamber_reference());
    let said = unused_temperature_warnings(&got);
    assert_eq!(said.len(), 1, "{said:?}");
    let (column, message) = &said[0];
    assert_eq!(column, "GyroTemp");
    for part in [
        "'GyroTemp'",
        "--temp-col",
        "chamber temperature",
        "chamber.csv",
    ] {
        assert!(message.contains(part), "{part} in {message}");
    }
    // The flag it names gives the gyro's points.
    let mut settings = ImportSettings::default();
    settings.turntable.temp = Some("GyroTemp".into());
    let flagged = ok(&text, Some(&clean().1), &settings);
    assert_same(&flagged.points, gyro_reference());
    assert!(unused_temperature_warnings(&flagged).is_empty());
}

#[test]
fn a_second_temperature_column_beside_the_gyro_one_is_named() {
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C],T_board [°C]";
    let text = derive(&clean().0, header, |c| {
        let board = format!("{}", num(&c[4]) + 3.0);
        c.push(board);
    });
    let got = ok(&text, None, &ImportSettings::default());
    assert_same(&got.points, gyro_reference());
    let said = unused_temperature_warnings(&got);
    assert_eq!(said.len(), 1, "{said:?}");
    assert_eq!(said[0].0, "T_board [°C]");
    assert!(said[0].1.contains("'T_gyro [°C]'"), "{}", said[0].1);
    // Marked unused, it is not reported.
    let mut settings = ImportSettings::default();
    settings.turntable.unused = vec!["T_board [°C]".into()];
    assert!(unused_temperature_warnings(&ok(&text, None, &settings)).is_empty());
}

/// `cell` as Excel writes it in a decimal-comma locale into a comma-separated file.
fn quoted_comma(cell: &str) -> String {
    format!("\"{}\"", cell.replace('.', ","))
}

#[test]
fn quoted_decimal_commas_in_a_comma_separated_file_are_read() {
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]";
    // Every cell but the commanded rate quoted, the time too.
    let text = derive(&clean().0, header, |c| {
        for i in [0, 2, 3, 4] {
            c[i] = quoted_comma(&c[i]);
        }
    });
    assert!(text.lines().nth(1).unwrap().contains(",\""), "{text:.200}");
    assert_same(
        &ok(&text, None, &ImportSettings::default()).points,
        gyro_reference(),
    );
    // The thermostat log's too.
    let th = derive(&clean().1, "time [s],setpoint [°C],T_chamber [°C]", |c| {
        c[0] = quoted_comma(&c[0]);
        c[2] = quoted_comma(&c[2]);
    });
    let chamber = ImportSettings {
        temp_source: TempSource::Chamber,
        ..ImportSettings::default()
    };
    assert_same(&ok(&text, Some(&th), &chamber).points, chamber_reference());
}

#[test]
fn a_quoted_cell_with_a_comma_and_a_point_is_still_refused_with_its_cell() {
    let header = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]";
    let text = derive(&clean().0, header, |c| {
        c[3] = format!("\"1,{}\"", c[3]);
    });
    let e = err(&text, None, &ImportSettings::default());
    for part in ["table.csv:2", "u [V]", "expected a number"] {
        assert!(e.contains(part), "{part} in {e}");
    }
}

fn gyro_chamber_apart(x: &Extraction) -> Vec<&ImportWarning> {
    x.summary
        .warnings
        .iter()
        .filter(|w| matches!(w, ImportWarning::GyroChamberApart { .. }))
        .collect()
}

#[test]
fn the_clean_gyro_sensor_and_chamber_agree_within_the_limit() {
    let got = ok(&clean().0, Some(&clean().1), &ImportSettings::default());
    assert!(gyro_chamber_apart(&got).is_empty());
    // Independently: every settled plateau's gyro mean against the chamber's points.
    let chamber = chamber_reference();
    let worst = got
        .points
        .iter()
        .zip(chamber)
        .filter(|(g, _)| g.temp_stable)
        .map(|(g, c)| (g.temperature_c - c.temperature_c).abs())
        .fold(0.0, f64::max);
    assert!(worst < fogcal::points::MAX_GYRO_CHAMBER_K, "{worst}");
}

#[test]
fn a_gyro_column_in_fahrenheit_labelled_celsius_is_refused_with_the_flag() {
    let text = derive(
        &clean().0,
        "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]",
        |c| c[4] = fahrenheit(&c[4]),
    );
    let e = err(&text, Some(&clean().1), &ImportSettings::default());
    for part in ["table.csv", "T_gyro [°C]", "°F read as °C", "--temp-unit F"] {
        assert!(e.contains(part), "{part} in {e}");
    }
    // Declared, it gives the clean points.
    let settings = ImportSettings {
        temp_unit: Some(TempUnit::F),
        ..ImportSettings::default()
    };
    assert_same(
        &ok(&text, Some(&clean().1), &settings).points,
        gyro_reference(),
    );
}

#[test]
fn a_gyro_column_in_kelvin_labelled_celsius_is_refused_with_the_flag() {
    let text = derive(
        &clean().0,
        "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]",
        |c| c[4] = format!("{:.12}", num(&c[4]) + 273.15),
    );
    let e = err(&text, Some(&clean().1), &ImportSettings::default());
    for part in [
        "table.csv",
        "T_gyro [°C]",
        "kelvin read as °C",
        "--temp-unit K",
    ] {
        assert!(e.contains(part), "{part} in {e}");
    }
    // Declared, it gives the clean points (within the decimals the cells keep).
    let settings = ImportSettings {
        temp_unit: Some(TempUnit::K),
        ..ImportSettings::default()
    };
    let got = ok(&text, Some(&clean().1), &settings).points;
    let want = gyro_reference();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        assert_eq!(g.samples, w.samples);
        assert!(
            (g.temperature_c - w.temperature_c).abs() < 1e-9,
            "{g:?} {w:?}"
        );
    }
}

#[test]
fn a_chamber_log_in_fahrenheit_labelled_celsius_is_refused_with_the_flag() {
    let th = derive(&clean().1, "time [s],setpoint [°C],T_chamber [°C]", |c| {
        c[2] = fahrenheit(&c[2]);
    });
    let e = err(&clean().0, Some(&th), &ImportSettings::default());
    for part in ["chamber.csv", "T_chamber [°C]", "--thermo-temp-unit F"] {
        assert!(e.contains(part), "{part} in {e}");
    }
}

#[test]
fn a_gyro_sensor_far_from_the_chamber_is_warned_with_the_plateau() {
    let text = derive(
        &clean().0,
        "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]",
        |c| c[4] = format!("{:.12}", num(&c[4]) + 8.0),
    );
    let got = ok(&text, Some(&clean().1), &ImportSettings::default());
    let apart = gyro_chamber_apart(&got);
    assert_eq!(apart.len(), 1, "{:?}", got.summary.warnings);
    let ImportWarning::GyroChamberApart {
        count,
        gyro_c,
        chamber_c,
        ..
    } = apart[0]
    else {
        unreachable!()
    };
    let settled = got.points.iter().filter(|p| p.temp_stable).count();
    assert_eq!(*count, settled);
    assert!(
        (gyro_c - chamber_c - 8.0).abs() < 3.0,
        "{gyro_c} {chamber_c}"
    );
    let said = apart[0].to_string();
    for part in ["table.csv", "T_gyro [°C]", "chamber.csv", "--temp-unit"] {
        assert!(said.contains(part), "{part} in {said}");
    }
}

#[test]
fn a_session_import_refuses_a_fahrenheit_gyro_column_beside_a_chamber_log() {
    use fogcal::session::{RunInputs, RunKind, import_run};
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("table.csv");
    let chamber = dir.path().join("chamber.csv");
    let text = derive(
        &clean().0,
        "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]",
        |c| c[4] = fahrenheit(&c[4]),
    );
    std::fs::write(&table, &text).unwrap();
    std::fs::write(&chamber, &clean().1).unwrap();
    let inputs = RunInputs {
        turntable: Some(table.clone()),
        thermostat: Some(chamber.clone()),
        import: ImportSettings::default(),
    };
    let run = |inputs: &RunInputs| {
        import_run(RunKind::Modelling, inputs, &mut |_| {}, &CancelToken::new())
    };
    let e = run(&inputs).map(|_| ()).unwrap_err().to_string();
    for part in ["table.csv", "T_gyro [°C]", "--temp-unit F"] {
        assert!(e.contains(part), "{part} in {e}");
    }
    // The clean logs import with no such warning.
    std::fs::write(&table, &clean().0).unwrap();
    let imported = run(&inputs).unwrap();
    assert!(
        !imported
            .warnings
            .iter()
            .any(|w| matches!(w, ImportWarning::GyroChamberApart { .. })),
        "{:?}",
        imported.warnings
    );
}
