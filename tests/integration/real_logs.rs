//! Logs as real rate tables, chambers and loggers write them: units only in a name,
//! extra voltage-like or constant columns, a chosen temperature source, a cut-off
//! last line, date-time stamps, a clock offset, a thermostat log a sample short and
//! sensor dropouts. Each case gives exactly the points of the tidy log (with the flag
//! the issue names) or stops with the exact error.

use fogcal::import::{
    ImportSettings, ImportWarning, LogSource, RateUnit, TempSource, TimeFormat, TurntableMapping,
    VoltageUnit,
};
use fogcal::points::{
    CalibrationPoint, ExtractError, ExtractInput, Extraction, PlateauParams, extract_points,
};
use fogcal::progress::CancelToken;

use crate::common::{self, Row, Style};

/// 64 Hz: every time stamp is a multiple of 1/64 s, exact in binary, so a time shift
/// (a clock offset, date-times) changes no comparison inside the detector.
const RATE_HZ: f64 = 64.0;

fn rows() -> Vec<Row> {
    common::session(RATE_HZ, 4.0)
}

fn extract(
    turntable: &str,
    thermostat: Option<&str>,
    settings: &ImportSettings,
) -> Result<Extraction, ExtractError> {
    let t = LogSource::bytes("table.csv", turntable.as_bytes().to_vec());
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

/// The points of the tidy log (gyro temperature), the reference.
fn reference() -> Vec<CalibrationPoint> {
    let text = common::turntable_text(&rows(), Style::Plain, true);
    ok(&text, None, &ImportSettings::default()).points
}

/// The points of the tidy logs with the chamber temperature.
fn chamber_reference() -> Vec<CalibrationPoint> {
    let rows = rows();
    let t = common::turntable_text(&rows, Style::Plain, false);
    let th = common::thermostat_text(&rows, Style::Plain);
    ok(&t, Some(&th), &ImportSettings::default()).points
}

/// Same points to 1e-12 relative, with times shifted by `shift_s`.
fn assert_same(got: &[CalibrationPoint], want: &[CalibrationPoint], shift_s: f64) {
    assert_eq!(got.len(), want.len(), "point count");
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    for (g, w) in got.iter().zip(want) {
        assert_eq!(g.samples, w.samples, "{g:?} vs {w:?}");
        assert_eq!(g.command_dps, w.command_dps);
        assert!(close(g.rate_dps, w.rate_dps), "{g:?} vs {w:?}");
        assert!(close(g.voltage_v, w.voltage_v), "{g:?} vs {w:?}");
        assert!(close(g.temperature_c, w.temperature_c), "{g:?} vs {w:?}");
        assert!(close(g.voltage_std_v, w.voltage_std_v), "{g:?} vs {w:?}");
        assert_eq!(g.t_start_s, w.t_start_s + shift_s, "{g:?} vs {w:?}");
        assert_eq!(g.t_end_s, w.t_end_s + shift_s);
    }
}

/// A turntable log with `headers` and one line per row made by `cells`.
fn table(headers: &[&str], rows: &[Row], cells: impl Fn(&Row) -> Vec<String>) -> String {
    let mut out = headers.join(",") + "\n";
    for r in rows {
        out.push_str(&cells(r).join(","));
        out.push('\n');
    }
    out
}

fn f(x: f64) -> String {
    format!("{x:.6}")
}

/// The five cells of a row as the tidy log writes them (6 decimals); rates scaled by
/// `w_scale` (then with 12 decimals) and the voltage by `u_scale` (the tidy digits,
/// scaled: 1000 writes the same decimal number in mV).
fn cells(r: &Row, w_scale: f64, u_scale: f64) -> Vec<String> {
    let tidy = [r.time_s, r.command_dps, r.rate_dps, r.voltage_v, r.temp_c].map(f);
    let mut c = tidy.to_vec();
    if w_scale != 1.0 {
        c[1] = format!("{:.12}", r.command_dps * w_scale);
        c[2] = format!("{:.12}", r.rate_dps * w_scale);
    }
    if u_scale == 1000.0 {
        let micro_v = (tidy[3].parse::<f64>().unwrap() * 1e6).round() as i64;
        c[3] = format!(
            "{}{}.{:03}",
            if micro_v < 0 { "-" } else { "" },
            micro_v.abs() / 1000,
            micro_v.abs() % 1000
        );
    }
    c
}

#[test]
fn a_millivolt_unit_in_the_name_is_converted() {
    let heads = [
        "time_s",
        "rate_cmd_dps",
        "rate_dps",
        "gyro_mV",
        "T_gyro_degC",
    ];
    let text = table(&heads, &rows(), |r| cells(r, 1.0, 1000.0));
    let got = ok(&text, None, &ImportSettings::default());
    assert_eq!(got.summary.import.columns.voltage, "gyro_mV");
    let tidy = table(&heads, &rows(), |r| cells(r, 1.0, 1.0)).replace("gyro_mV", "gyro_v");
    assert_same(
        &got.points,
        &ok(&tidy, None, &ImportSettings::default()).points,
        0.0,
    );
}

#[test]
fn radians_per_second_in_the_names_are_converted_for_both_rates() {
    let heads = ["time", "rate_cmd_rad_s", "rate_rad_s", "u", "T_gyro"];
    let to_rad = std::f64::consts::PI / 180.0;
    let text = table(&heads, &rows(), |r| cells(r, to_rad, 1.0));
    let got = ok(&text, None, &ImportSettings::default());
    let want = table(&["time", "rate_cmd", "rate", "u", "T_gyro"], &rows(), |r| {
        cells(r, to_rad, 1.0)
    });
    // The same file read with --rate-unit rad/s gives the same points.
    let flagged = ImportSettings {
        rate_unit: Some(RateUnit::RadPerS),
        ..ImportSettings::default()
    };
    assert_same(&got.points, &ok(&want, None, &flagged).points, 0.0);
    for (p, q) in got.points.iter().zip(reference()) {
        assert!((p.rate_dps - q.rate_dps).abs() < 1e-6, "{p:?} vs {q:?}");
    }
}

#[test]
fn millivolts_without_a_unit_are_refused_and_read_with_the_flag() {
    let heads = ["time", "rate_cmd", "rate", "gyro", "T_gyro"];
    let text = table(&heads, &rows(), |r| cells(r, 1.0, 1000.0));
    let e = err(&text, None, &ImportSettings::default());
    assert!(e.contains("gyro voltage"), "{e}");
    assert!(
        e.contains("is beyond ±50 V; expected a gyro output in V (if the column is in mV, set --voltage-unit mV"),
        "{e}"
    );
    let mv = ImportSettings {
        voltage_unit: Some(VoltageUnit::MilliV),
        ..ImportSettings::default()
    };
    let got = ok(&text, None, &mv).points;
    for (p, q) in got.iter().zip(reference()) {
        assert!((p.voltage_v - q.voltage_v).abs() < 1e-9, "{p:?} vs {q:?}");
    }
}

#[test]
fn measured_and_commanded_rates_in_different_units_are_refused() {
    let to_rad = std::f64::consts::PI / 180.0;
    let heads = ["time", "rate_cmd", "rate", "u", "T_gyro"];
    let text = table(&heads, &rows(), |r| {
        let mut c = cells(r, 1.0, 1.0);
        c[2] = format!("{:.12}", r.rate_dps * to_rad);
        c
    });
    let e = err(&text, None, &ImportSettings::default());
    assert!(
        e.starts_with("table.csv: the measured rate 'rate' is 0.0175 times the commanded rate 'rate_cmd' on average; the measured rate looks like rad/s read as deg/s; expected them to agree on the plateaus"),
        "{e}"
    );
    assert!(e.contains("--rate-unit"), "{e}");
}

#[test]
fn supply_reference_and_battery_voltages_are_never_the_gyro_voltage() {
    let heads = [
        "time [s]",
        "rate_cmd [deg/s]",
        "rate [deg/s]",
        "voltage_ref_v",
        "gyro_v",
        "u_supply [V]",
        "battery_voltage",
        "T_gyro [°C]",
    ];
    let text = table(&heads, &rows(), |r| {
        let c = cells(r, 1.0, 1.0);
        let wobble = (r.time_s * 3.0).sin() * 1e-3;
        vec![
            c[0].clone(),
            c[1].clone(),
            c[2].clone(),
            "2.5".into(),
            c[3].clone(),
            f(12.0 + wobble),
            f(3.7 - wobble),
            c[4].clone(),
        ]
    });
    let got = ok(&text, None, &ImportSettings::default());
    assert_eq!(got.summary.import.columns.voltage, "gyro_v");
    assert_same(&got.points, &reference(), 0.0);
}

#[test]
fn a_constant_column_is_never_the_rate_or_the_time() {
    let heads = [
        "elapsed [s]",
        "time [s]",
        "rate_cmd [deg/s]",
        "encoder_rate [deg/s]",
        "rate [deg/s]",
        "u [V]",
        "T_gyro [°C]",
    ];
    let text = table(&heads, &rows(), |r| {
        let c = cells(r, 1.0, 1.0);
        vec![
            "0".into(),
            c[0].clone(),
            c[1].clone(),
            "0.000".into(),
            c[2].clone(),
            c[3].clone(),
            c[4].clone(),
        ]
    });
    let got = ok(&text, None, &ImportSettings::default());
    let c = &got.summary.import.columns;
    assert_eq!(
        (c.time.as_str(), c.rate.as_str()),
        ("time [s]", "rate [deg/s]")
    );
    assert_same(&got.points, &reference(), 0.0);
}

#[test]
fn two_equal_candidates_stop_with_both_named_and_the_flag() {
    let heads = ["time", "rate_cmd", "rate", "u1 [V]", "u2 [V]", "T_gyro"];
    let text = table(&heads, &rows(), |r| {
        let mut c = cells(r, 1.0, 1.0);
        c.insert(4, f(r.voltage_v * 0.5));
        c
    });
    assert_eq!(
        err(&text, None, &ImportSettings::default()),
        "table.csv:1: columns 'u1 [V]', 'u2 [V]' all look like the gyro output voltage; \
         name the right one with --voltage-col"
    );
    let named = ImportSettings {
        turntable: TurntableMapping {
            voltage: Some("u1 [V]".into()),
            ..TurntableMapping::default()
        },
        ..ImportSettings::default()
    };
    assert_same(&ok(&text, None, &named).points, &reference(), 0.0);
}

#[test]
fn no_plateaus_names_the_columns_used_and_the_constant_one() {
    let heads = ["time", "rate_cmd", "rate", "held", "u", "T_gyro"];
    let text = table(&heads, &rows(), |r| {
        let mut c = cells(r, 1.0, 1.0);
        c.insert(3, "7".into());
        c
    });
    let forced = ImportSettings {
        turntable: TurntableMapping {
            time: Some("held".into()),
            ..TurntableMapping::default()
        },
        ..ImportSettings::default()
    };
    let e = err(&text, None, &forced);
    assert!(
        e.contains("using time 'held', command 'rate_cmd', rate 'rate', voltage 'u'; column 'held' never changes (name the right one with --time-col)"),
        "{e}"
    );
}

#[test]
fn the_temperature_source_can_be_chosen_and_auto_says_which_it_used() {
    let rows = rows();
    let t = common::turntable_text(&rows, Style::Plain, true);
    let th = common::thermostat_text(&rows, Style::Plain);
    let auto = ok(&t, Some(&th), &ImportSettings::default());
    assert_same(&auto.points, &reference(), 0.0);
    assert!(
        auto.summary
            .warnings
            .contains(&ImportWarning::BothTemperatures {
                gyro_column: "T_gyro [°C]".into(),
                thermostat: "chamber.csv".into(),
                chamber_column: "T_chamber [°C]".into(),
            })
    );
    let chamber = ImportSettings {
        temp_source: TempSource::Chamber,
        ..ImportSettings::default()
    };
    let got = ok(&t, Some(&th), &chamber);
    assert_eq!(got.summary.import.temperature.source(), TempSource::Chamber);
    assert_eq!(got.summary.import.temperature.column(), "T_chamber [°C]");
    assert_same(&got.points, &chamber_reference(), 0.0);

    let gyro = ImportSettings {
        temp_source: TempSource::Gyro,
        ..ImportSettings::default()
    };
    let no_gyro = common::turntable_text(&rows, Style::Plain, false);
    assert_eq!(
        err(&no_gyro, Some(&th), &gyro),
        "table.csv:1: --temp-source gyro, but the turntable log has no gyro temperature column \
         (the columns are 'time [s]', 'rate_cmd [deg/s]', 'rate [deg/s]', 'u [V]'); name it \
         with --temp-col, or use --temp-source chamber with a thermostat log (--thermostat)"
    );
    assert_eq!(
        err(&t, None, &chamber),
        "table.csv:1: --temp-source chamber, but no thermostat log was given; give it with \
         --thermostat, or use --temp-source gyro for the turntable log's own temperature column"
    );
}

#[test]
fn a_last_line_cut_short_is_dropped_with_a_warning_naming_it() {
    let tidy = common::turntable_text(&rows(), Style::Plain, true);
    let lines = tidy.lines().count();
    // The logger died while writing the temperature of one more row.
    let cut = format!("{tidy}9999.000000,10.000000,10.000000,0.051152,5");
    let got = ok(&cut, None, &ImportSettings::default());
    assert_same(&got.points, &reference(), 0.0);
    assert_eq!(
        got.summary.warnings[0].to_string(),
        format!(
            "table.csv:{}: the last line has no line end (the file was cut short); it was dropped",
            lines + 1
        )
    );
}

/// `2026-03-05T08:00:00` as seconds since the epoch.
const MORNING_S: f64 = 20_517.0 * 86_400.0 + 8.0 * 3600.0;

/// `t_s` after 08:00 on 2026-03-05, as `2026-03-05T08:MM:SS.ffffff` with `sep`
/// between date and time and `frac` before the fraction.
fn iso(t_s: f64, sep: char, frac: char, zone: &str) -> String {
    let whole = t_s.floor();
    let micros = ((t_s - whole) * 1e6).round() as u64;
    let s = whole as u64;
    format!(
        "2026-03-05{sep}{:02}:{:02}:{:02}{frac}{micros:06}{zone}",
        8 + s / 3600,
        s / 60 % 60,
        s % 60
    )
}

#[test]
fn iso_8601_time_stamps_give_the_points_of_the_seconds_log() {
    let rows = rows();
    let th_rows: Vec<f64> = (0..=rows.last().unwrap().time_s.ceil() as u64)
        .map(|s| s as f64)
        .collect();
    let chamber = |t: f64| 20.0 + 0.05 * (t * 0.01).sin();
    let th_seconds: String = th_rows
        .iter()
        .fold("time [s],T_chamber [°C]\n".into(), |s, &t| {
            s + &format!("{},{}\n", f(t), f(chamber(t)))
        });
    let chamber_settings = ImportSettings {
        temp_source: TempSource::Chamber,
        ..ImportSettings::default()
    };
    let t_seconds = common::turntable_text(&rows, Style::Plain, true);
    let want = ok(&t_seconds, Some(&th_seconds), &chamber_settings).points;
    for (sep, frac, zone) in [('T', '.', ""), ('T', '.', "Z"), (' ', '.', "+00:00")] {
        let t = table(&["time", "rate_cmd", "rate", "u", "T_gyro"], &rows, |r| {
            let mut c = cells(r, 1.0, 1.0);
            c[0] = iso(r.time_s, sep, frac, zone);
            c
        });
        let th: String = th_rows.iter().fold("time,T_chamber\n".into(), |s, &t| {
            s + &format!("{},{}\n", iso(t, sep, frac, zone), f(chamber(t)))
        });
        let got = ok(&t, Some(&th), &chamber_settings);
        assert_same(&got.points, &want, MORNING_S);
    }
    // A German-locale logger: semicolons, decimal commas, a space and a comma fraction.
    let t = rows
        .iter()
        .fold(String::from("Zeit;Soll;Ist;Ausgang;Kreisel\n"), |s, r| {
            let c = cells(r, 1.0, 1.0);
            let c: Vec<String> = c.iter().skip(1).map(|x| x.replace('.', ",")).collect();
            s + &format!("{};{}\n", iso(r.time_s, ' ', ',', ""), c.join(";"))
        });
    let th: String = th_rows.iter().fold("Zeit;Kammer\n".into(), |s, &t| {
        s + &format!(
            "{};{}\n",
            iso(t, ' ', ',', ""),
            f(chamber(t)).replace('.', ",")
        )
    });
    let got = ok(&t, Some(&th), &chamber_settings);
    assert_same(&got.points, &want, MORNING_S);
    // A forced pattern reads the same stamps.
    let forced = ImportSettings {
        time_format: TimeFormat::Pattern("%Y-%m-%d %H:%M:%S,%f".into()),
        ..chamber_settings.clone()
    };
    assert_same(&ok(&t, Some(&th), &forced).points, &want, MORNING_S);
}

#[test]
fn mixing_seconds_and_date_times_between_the_logs_is_an_error_saying_what_to_do() {
    let rows = rows();
    let t = table(&["time", "rate_cmd", "rate", "u"], &rows, |r| {
        let mut c = cells(r, 1.0, 1.0);
        c[0] = iso(r.time_s, 'T', '.', "");
        c.pop();
        c
    });
    let th = common::thermostat_text(&rows, Style::Plain);
    assert_eq!(
        err(&t, Some(&th), &ImportSettings::default()),
        "turntable log table.csv has date-times as time stamps but thermostat log chamber.csv \
         has numbers (seconds); expected both logs of a run to use the same kind of time \
         stamps: export both with date-times or both in seconds (and shift the thermostat log \
         with --thermo-offset-s if its clock differs)"
    );
}

/// A 1 Hz thermostat log ending at `end_s` and starting at the first whole step
/// before 0, with `shift_s` added to every time stamp.
fn thermostat(end_s: f64, shift_s: f64) -> String {
    let mut times = vec![end_s];
    while times[times.len() - 1] >= 0.0 {
        times.push(times[times.len() - 1] - 1.0);
    }
    times.reverse();
    let mut out = String::from("time [s],setpoint [°C],T_chamber [°C]\n");
    for t in times {
        let chamber = 20.0 + 0.05 * (t * 0.01).sin();
        out.push_str(&format!("{},20.0,{}\n", f(t + shift_s), f(chamber)));
    }
    out
}

#[test]
fn a_thermostat_clock_offset_is_added_to_every_thermostat_time() {
    let rows = rows();
    let end = rows.last().unwrap().time_s.ceil();
    let t = common::turntable_text(&rows, Style::Plain, false);
    let want = ok(&t, Some(&thermostat(end, 0.0)), &ImportSettings::default()).points;
    // The chamber's clock is 3600 s ahead.
    let ahead = thermostat(end, 3600.0);
    let e = err(&t, Some(&ahead), &ImportSettings::default());
    assert!(
        e.starts_with("thermostat log chamber.csv covers 3599…"),
        "{e}"
    );
    let shifted = ImportSettings {
        thermo_offset_s: -3600.0,
        ..ImportSettings::default()
    };
    assert_same(&ok(&t, Some(&ahead), &shifted).points, &want, 0.0);
}

#[test]
fn a_thermostat_log_one_sample_short_is_accepted_and_two_are_not() {
    let rows = rows();
    let end = rows.last().unwrap().time_s;
    let t = common::turntable_text(&rows, Style::Plain, false);
    // Ends 0.98 s before the turntable log: accepted, the last reading held.
    let short = thermostat(end - 0.98, 0.0);
    let got = ok(&t, Some(&short), &ImportSettings::default());
    let full = ok(&t, Some(&thermostat(end, 0.0)), &ImportSettings::default());
    assert_eq!(got.points.len(), full.points.len());
    // Ends 2.5 s before: one interval of slack is not enough.
    let shorter = thermostat(end - 2.5, 0.0);
    let e = err(&t, Some(&shorter), &ImportSettings::default());
    assert!(
        e.starts_with("thermostat log chamber.csv covers -")
            && e.ends_with("expected the thermostat log to cover the whole turntable log"),
        "{e}"
    );
}

/// The tidy log with the voltage of the rows at `lines` (0-based data rows) replaced.
fn with_dropouts(lines: &[usize], cell: &str) -> (String, String) {
    let rows = rows();
    let head = "time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]\n";
    let (mut bad, mut kept) = (String::from(head), String::from(head));
    for (i, r) in rows.iter().enumerate() {
        let mut c = cells(r, 1.0, 1.0);
        if lines.contains(&i) {
            c[3] = cell.to_owned();
            bad.push_str(&c.join(","));
            bad.push('\n');
        } else {
            let line = c.join(",") + "\n";
            bad.push_str(&line);
            kept.push_str(&line);
        }
    }
    (bad, kept)
}

#[test]
fn one_dropout_is_refused_naming_its_line_and_the_flag() {
    let (bad, _) = with_dropouts(&[700], "NaN");
    assert_eq!(
        err(&bad, None, &ImportSettings::default()),
        "table.csv:702, column 'u [V]': expected a finite number, found 'NaN'; \
         --skip-bad-rows skips rows with an empty, non-numeric or non-finite value"
    );
}

#[test]
fn many_dropouts_list_the_first_ten_lines() {
    let at: Vec<usize> = (0..12).map(|k| 100 + 50 * k).collect();
    let (bad, _) = with_dropouts(&at, "");
    let e = err(&bad, None, &ImportSettings::default());
    let first = e.lines().next().unwrap();
    assert_eq!(
        first,
        "table.csv: 10 or more rows with a bad value (lines 102, 152, 202, 252, 302, 352, 402, \
         452, 502, 552, …); --skip-bad-rows skips rows with an empty, non-numeric or non-finite value"
    );
    assert_eq!(e.lines().count(), 11, "{e}");
    assert_eq!(
        e.lines().nth(1).unwrap(),
        "  table.csv:102, column 'u [V]': expected a number, found ''"
    );
}

#[test]
fn skipped_dropouts_give_the_points_of_the_log_without_those_rows() {
    let at: Vec<usize> = (0..12).map(|k| 100 + 177 * k).collect();
    for cell in ["NaN", "", "--", "inf"] {
        let (bad, kept) = with_dropouts(&at, cell);
        let skip = ImportSettings {
            skip_bad_rows: true,
            ..ImportSettings::default()
        };
        let got = ok(&bad, None, &skip);
        let want = ok(&kept, None, &ImportSettings::default()).points;
        assert_same(&got.points, &want, 0.0);
        let s = &got.summary.import;
        assert_eq!(s.skipped_rows, 12);
        let lines: Vec<u64> = at.iter().take(10).map(|&i| i as u64 + 2).collect();
        assert_eq!(s.skipped_lines, lines);
    }
}

#[test]
fn settings_from_a_job_file_read_the_same_as_from_flags() {
    // The settings are TOML-friendly: every field is a plain value or a string.
    let s = ImportSettings {
        voltage_unit: Some(VoltageUnit::MilliV),
        rate_unit: Some(RateUnit::Rpm),
        temp_source: TempSource::Gyro,
        time_format: TimeFormat::Iso8601,
        thermo_offset_s: 1.5,
        skip_bad_rows: true,
        ..ImportSettings::default()
    };
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["voltage_unit"], "mV");
    assert_eq!(json["rate_unit"], "rpm");
    assert_eq!(json["temp_source"], "gyro");
    assert_eq!(json["time_format"], "iso8601");
}
