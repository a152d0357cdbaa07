//! Behaviour of the import as a whole: guessing columns from lab headers, joining a
//! thermostat log, and naming the place of every bad input.

use super::*;
use crate::progress::CancelToken;

fn read(
    text: &str,
    mapping: &TurntableMapping,
    thermostat: Option<&ThermostatLog>,
) -> Result<(Vec<TurntableSample>, ImportSummary), ImportError> {
    let source = LogSource::bytes("table.csv", text.as_bytes().to_vec());
    let mut samples = Vec::new();
    let settings = ImportSettings {
        turntable: mapping.clone(),
        ..ImportSettings::default()
    };
    let summary = stream_turntable(
        &source,
        &settings,
        thermostat,
        &mut |_| {},
        &CancelToken::new(),
        &mut |s| samples.push(*s),
    )?;
    Ok((samples, summary))
}

fn columns(text: &str) -> TurntableColumns {
    read(text, &TurntableMapping::default(), None)
        .unwrap_or_else(|e| panic!("{text}: {e}"))
        .1
        .columns
}

#[test]
fn guesses_the_simulator_headers() {
    let c = columns("time [s],rate_cmd [deg/s],rate [deg/s],u [V],T_gyro [°C]\n0,10,9.99,0.1,20\n");
    assert_eq!(c.time, "time [s]");
    assert_eq!(c.command.as_deref(), Some("rate_cmd [deg/s]"));
    assert_eq!(c.rate, "rate [deg/s]");
    assert_eq!(c.voltage, "u [V]");
    assert_eq!(c.temp.as_deref(), Some("T_gyro [°C]"));
}

/// Header line, then the columns expected for time, command, rate, voltage, temperature.
type Expected<'a> = (
    &'a str,
    &'a str,
    Option<&'a str>,
    &'a str,
    &'a str,
    Option<&'a str>,
);

#[test]
fn guesses_other_plausible_lab_headers() {
    // (header line, expected time, command, rate, voltage, temperature)
    let cases: [Expected; 7] = [
        (
            "Zeit (s),Soll,Ist,Ausgang,Temp Kreisel",
            "Zeit (s)",
            Some("Soll"),
            "Ist",
            "Ausgang",
            Some("Temp Kreisel"),
        ),
        (
            "Time (s),cmd,omega,Uout,gyro temp",
            "Time (s)",
            Some("cmd"),
            "omega",
            "Uout",
            Some("gyro temp"),
        ),
        (
            "Zeit,commanded rate,table rate,voltage,T",
            "Zeit",
            Some("commanded rate"),
            "table rate",
            "voltage",
            Some("T"),
        ),
        (
            "t,omega_set,omega,u,T",
            "t",
            Some("omega_set"),
            "omega",
            "u",
            Some("T"),
        ),
        (
            "timestamp,measured rate (°/s),Vout (mV)",
            "timestamp",
            None,
            "measured rate (°/s)",
            "Vout (mV)",
            None,
        ),
        (
            "T_chamber [°C],u [V],ω [rad/s],t [s]",
            "t [s]",
            None,
            "ω [rad/s]",
            "u [V]",
            Some("T_chamber [°C]"),
        ),
        (
            "elapsed time [min],set rate [dps],actual rate [dps],gyro output [V],temperature [K]",
            "elapsed time [min]",
            Some("set rate [dps]"),
            "actual rate [dps]",
            "gyro output [V]",
            Some("temperature [K]"),
        ),
    ];
    for (head, time, command, rate, voltage, temp) in cases {
        let n = head.split(',').count();
        let row = vec!["1"; n].join(",");
        let text = format!("{head}\n{row}\n");
        let got = read(
            &text,
            &TurntableMapping::default(),
            thermostat_for_all_time().as_ref(),
        )
        .unwrap_or_else(|e| panic!("{head}: {e}"))
        .1
        .columns;
        assert_eq!(got.time, time, "{head}");
        assert_eq!(got.command.as_deref(), command, "{head}");
        assert_eq!(got.rate, rate, "{head}");
        assert_eq!(got.voltage, voltage, "{head}");
        assert_eq!(got.temp.as_deref(), temp, "{head}");
    }
}

fn thermostat_for_all_time() -> Option<ThermostatLog> {
    let source = LogSource::bytes("chamber.csv", &b"time,T_chamber\n-1e9,20\n1e9,20\n"[..]);
    Some(read_thermostat_from(&source, &ImportSettings::default()).unwrap())
}

#[test]
fn converts_units_named_in_the_header() {
    let text = "t [ms],omega [rad/s],u [mV],T [K]\n1500,3.141592653589793,250,293.15\n";
    let (s, _) = read(text, &TurntableMapping::default(), None).unwrap();
    assert!((s[0].time_s - 1.5).abs() < 1e-12);
    assert!((s[0].rate_dps - 180.0).abs() < 1e-12);
    assert!((s[0].voltage_v - 0.25).abs() < 1e-12);
    assert!((s[0].temp_c - 20.0).abs() < 1e-12);
}

#[test]
fn an_explicit_mapping_overrides_the_guess() {
    let text = "a,b,c,d\n0,1,2,3\n";
    let mapping = TurntableMapping {
        time: Some("a".into()),
        command: None,
        rate: Some("c".into()),
        voltage: Some("B".into()),
        temp: Some("d".into()),
        unused: vec![],
    };
    let (s, summary) = read(text, &mapping, None).unwrap();
    assert_eq!(
        (s[0].rate_dps, s[0].voltage_v, s[0].temp_c),
        (2.0, 1.0, 3.0)
    );
    assert_eq!(summary.columns.command, None);
}

#[test]
fn joins_the_thermostat_by_time_when_the_log_has_no_temperature() {
    let th = read_thermostat_from(
        &LogSource::bytes(
            "chamber.csv",
            &b"time [s],setpoint [\xC2\xB0C],T_chamber [\xC2\xB0C]\n0,20,10\n10,20,20\n"[..],
        ),
        &ImportSettings::default(),
    )
    .unwrap();
    let (s, summary) = read(
        "time,cmd,rate,u\n2,0,0,0\n7.5,0,0.1,0.01\n",
        &TurntableMapping::default(),
        Some(&th),
    )
    .unwrap();
    assert!((s[0].temp_c - 12.0).abs() < 1e-12);
    assert!((s[1].temp_c - 17.5).abs() < 1e-12);
    assert!(matches!(summary.temperature, TempUsed::Chamber { .. }));
}

#[test]
fn rejects_a_thermostat_log_that_ends_before_the_turntable_log() {
    let th = read_thermostat_from(
        &LogSource::bytes(
            "chamber.csv",
            &b"time,T\n0,20\n1,20\n2,20\n3,20\n4,20\n5,20\n6,20\n7,20\n8,20\n9,20\n10,20\n"[..],
        ),
        &ImportSettings::default(),
    )
    .unwrap();
    // One sample interval (1 s) past the end is still covered: 11 s is, 12 s is not.
    let err = read(
        "time,rate,u\n5,0,0\n11,0,0\n12,0,0\n",
        &TurntableMapping::default(),
        Some(&th),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "thermostat log chamber.csv covers 0…10 s but turntable log table.csv spans 5…12 s \
         (first sample outside at table.csv:4, column 'time'); expected the thermostat log \
         to cover the whole turntable log"
    );
}

#[test]
fn refuses_a_log_without_any_temperature() {
    let err = read("time,rate,u\n0,0,0\n", &TurntableMapping::default(), None).unwrap_err();
    assert!(matches!(err, ImportError::NoTemperature(_)), "{err}");
    assert!(
        err.to_string().starts_with("table.csv:1: no temperature"),
        "{err}"
    );
}

#[test]
fn names_the_flag_when_a_column_is_missing_or_misnamed() {
    let err = read("time,rate,T\n0,0,0\n", &TurntableMapping::default(), None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "table.csv:1: no column for the gyro output voltage; the columns are 'time', 'rate', 'T'; \
         name it with --voltage-col"
    );
    let mapping = TurntableMapping {
        voltage: Some("Uout".into()),
        ..Default::default()
    };
    let err = read("time,rate,u,T\n0,0,0,0\n", &mapping, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "table.csv:1: no column named 'Uout' (given for the gyro output voltage with --voltage-col); \
         the columns are 'time', 'rate', 'u', 'T'"
    );
}

#[test]
fn asks_for_a_mapping_when_two_columns_look_alike() {
    let err = read(
        "time,rate a,rate b,u,T\n0,0,0,0,0\n",
        &TurntableMapping::default(),
        None,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "table.csv:1: columns 'rate a', 'rate b' all look like the measured table rate; \
         name the right one with --rate-col"
    );
}

#[test]
fn rejects_a_unit_that_does_not_fit_the_role() {
    let err = read(
        "time,rate [rad/min],u,T\n0,0,0,0\n",
        &TurntableMapping::default(),
        None,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "table.csv:1, column 'rate [rad/min]': unit 'rad/min' cannot be used for the measured \
         table rate; expected one of deg/s, °/s, dps, rad/s, rpm, rev/s"
    );
}

#[test]
fn reports_bad_cells_with_file_line_and_column() {
    let cases = [
        (
            "time,rate,u,T\n# c\n0,1,x,2\n",
            "table.csv:3, column 'u': expected a number, found 'x'; --skip-bad-rows skips rows with an empty, non-numeric or non-finite value",
        ),
        (
            "time,rate,u,T\n0,1,NaN,2\n",
            "table.csv:2, column 'u': expected a finite number, found 'NaN'; --skip-bad-rows skips rows with an empty, non-numeric or non-finite value",
        ),
        (
            "time,rate,u,T\n0,1,2\n",
            "table.csv:2: expected 4 fields as in the header (line 1), found 3",
        ),
        (
            "time,rate,u,T\n0,1,2,3,4\n",
            "table.csv:2: expected 4 fields as in the header (line 1), found 5",
        ),
        (
            "time,rate,u,rate\n0,1,2,3\n",
            "table.csv:1: duplicate column 'rate' (columns 2 and 4); expected unique names",
        ),
        (
            "",
            "table.csv: empty file; expected a header line naming the columns, then data rows",
        ),
        (
            "# only a comment\n\n",
            "table.csv: empty file; expected a header line naming the columns, then data rows",
        ),
        (
            "time,rate,u,T\n",
            "table.csv:1: header only; expected data rows after the header line",
        ),
        (
            "time,rate,u,T\n1,0,0,0\n0.5,0,0,0\n",
            "table.csv:3, column 'time': time goes backwards: 0.5 s after 1 s on line 2; expected time stamps that never decrease",
        ),
        (
            "time,rate,u,T\n1,0,\"0,0\n",
            "table.csv:2: unterminated quote; expected a closing '\"' on the same line",
        ),
    ];
    for (text, message) in cases {
        let err = read(text, &TurntableMapping::default(), None).unwrap_err();
        assert_eq!(err.to_string(), message, "{text:?}");
    }
}

#[test]
fn rejects_a_decimal_point_in_a_decimal_comma_file() {
    let mut text = String::from("time;rate;u;T\n");
    for i in 0..60 {
        text.push_str(&format!("{i},5;{};0,{i:02};3\n", i % 4));
    }
    text.push_str("60,5;1;2.5;3\n");
    let err = read(&text, &TurntableMapping::default(), None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "table.csv:62, column 'u': expected a number with a decimal comma, found '2.5'; --skip-bad-rows skips rows with an empty, non-numeric or non-finite value"
    );
}

#[test]
fn refuses_binary_garbage() {
    let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
    bytes.extend((0..=255u8).cycle().take(4000));
    let source = LogSource::bytes("image.png", bytes);
    let err = stream_turntable(
        &source,
        &ImportSettings::default(),
        None,
        &mut |_| {},
        &CancelToken::new(),
        &mut |_| panic!("no sample from garbage"),
    )
    .unwrap_err();
    assert!(matches!(err, ImportError::Binary { .. }), "{err}");
    assert!(
        err.to_string()
            .starts_with("image.png:1: not a text CSV file"),
        "{err}"
    );
}

#[test]
fn stops_when_cancelled() {
    let mut text = String::from("time,rate,u,T\n");
    for i in 0..300_000 {
        text.push_str(&format!("{i},{},{},20\n", i % 7, i % 3));
    }
    let source = LogSource::bytes("big.csv", text.into_bytes());
    let cancel = CancelToken::new();
    cancel.cancel();
    let mut reports = 0;
    let err = stream_turntable(
        &source,
        &ImportSettings::default(),
        None,
        &mut |p| {
            reports += 1;
            assert!(p.fraction().is_some_and(|f| f > 0.0 && f < 1.0));
        },
        &cancel,
        &mut |_| {},
    )
    .unwrap_err();
    assert!(matches!(err, ImportError::Cancelled(_)), "{err}");
    assert_eq!(reports, 1);
}

#[test]
fn previews_the_first_rows_and_the_guessed_roles() {
    let text = "# rig 2\ntime [s];setpoint [°C];T_chamber [°C]\n0;20;19,5\n1;20;19,6\n2;20;19,7\n";
    let p = preview(&LogSource::bytes("c.csv", text.as_bytes().to_vec()), 2, &[]).unwrap();
    assert_eq!(p.header_line, 2);
    assert!(p.dialect.decimal_comma);
    assert_eq!(
        p.rows,
        vec![
            (3, vec!["0".into(), "20".into(), "19,5".into()]),
            (4, vec!["1".into(), "20".into(), "19,6".into()]),
        ]
    );
    assert_eq!(
        p.thermostat_roles,
        vec![Some(Role::ThermoTime), None, Some(Role::ThermoTemp)]
    );
}
