//! Header cells: the column's name, its unit, and the unit conversion to fogcal's
//! base units (s, deg/s, V, °C).
//!
//! Lab software writes units in many ways: `Rate [deg/s]`, `Temp (°C)`, `u [V]`,
//! `Zeit (s)`, `omega [rad/s]`, `Uout [mV]`. A trailing `[...]` or `(...)` is a unit
//! when it looks like one (it contains `/` or `°`, or is at most three characters);
//! otherwise, as in `T (sensor 1)`, it is part of the name.

use std::fmt;

/// What a unit measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitKind {
    /// Time.
    Time,
    /// Angular rate.
    Rate,
    /// Voltage.
    Voltage,
    /// Temperature.
    Temperature,
}

/// A unit fogcal can convert from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// Seconds (base unit of time).
    Seconds,
    /// Milliseconds.
    Milliseconds,
    /// Microseconds (a counter of µs).
    Microseconds,
    /// Minutes.
    Minutes,
    /// Hours.
    Hours,
    /// Degrees per second (base unit of rate).
    DegPerS,
    /// Radians per second.
    RadPerS,
    /// Revolutions per minute (1 rpm = 6 deg/s).
    Rpm,
    /// Revolutions per second (1 rev/s = 360 deg/s).
    RevPerS,
    /// Volts (base unit of voltage).
    Volts,
    /// Millivolts.
    Millivolts,
    /// Degrees Celsius (base unit of temperature).
    Celsius,
    /// Kelvin (°C = K − 273.15).
    Kelvin,
    /// Degrees Fahrenheit (°C = (°F − 32)·5/9).
    Fahrenheit,
}

impl Unit {
    /// Parse a unit as written in a header, in brackets, in parentheses, as a name
    /// suffix or in a units row: one grammar for all of them. Case and spaces do not
    /// matter, `°` and `º` read as `deg`, and the micro sign (U+00B5) and Greek mu
    /// (U+03BC) as `u`: time `s`, `ms`, `us`/`µs`, `min`, `h`; rate `deg/s`, `°/s`,
    /// `dps`, `rad/s`, `rpm`, `rev/s`; voltage `V`, `mV`; temperature `°C`, `degC`,
    /// `C`, `K`, `°F`, `degF`, `F`.
    pub fn parse(text: &str) -> Option<Self> {
        let t: String = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .flat_map(char::to_lowercase)
            .collect::<String>()
            .replace(['°', 'º'], "deg")
            .replace(['\u{b5}', '\u{3bc}'], "u");
        Some(match t.as_str() {
            "s" | "sec" | "secs" | "second" | "seconds" => Self::Seconds,
            "ms" | "msec" => Self::Milliseconds,
            "us" | "usec" => Self::Microseconds,
            "min" => Self::Minutes,
            "h" | "hr" => Self::Hours,
            "deg/s" | "deg/sec" | "dps" | "degs^-1" | "degs-1" | "grd/s" => Self::DegPerS,
            "rad/s" | "rads^-1" | "rads-1" => Self::RadPerS,
            "rpm" | "u/min" | "1/min" => Self::Rpm,
            "rev/s" | "rps" => Self::RevPerS,
            "v" => Self::Volts,
            "mv" => Self::Millivolts,
            "degc" | "c" | "celsius" => Self::Celsius,
            "k" | "kelvin" => Self::Kelvin,
            "degf" | "f" | "fahrenheit" => Self::Fahrenheit,
            _ => return None,
        })
    }

    /// What the unit measures.
    pub fn kind(self) -> UnitKind {
        match self {
            Self::Seconds
            | Self::Milliseconds
            | Self::Microseconds
            | Self::Minutes
            | Self::Hours => UnitKind::Time,
            Self::DegPerS | Self::RadPerS | Self::Rpm | Self::RevPerS => UnitKind::Rate,
            Self::Volts | Self::Millivolts => UnitKind::Voltage,
            Self::Celsius | Self::Kelvin | Self::Fahrenheit => UnitKind::Temperature,
        }
    }

    /// The conversion `base = scale·x + offset` to the base unit of its kind.
    pub fn conversion(self) -> Conversion {
        let scale = |scale| Conversion { scale, offset: 0.0 };
        match self {
            Self::Seconds | Self::DegPerS | Self::Volts | Self::Celsius => Conversion::IDENTITY,
            Self::Milliseconds | Self::Millivolts => scale(1e-3),
            Self::Microseconds => scale(1e-6),
            Self::Minutes => scale(60.0),
            Self::Hours => scale(3600.0),
            Self::RadPerS => scale(180.0 / std::f64::consts::PI),
            Self::Rpm => scale(6.0),
            Self::RevPerS => scale(360.0),
            Self::Kelvin => Conversion {
                scale: 1.0,
                offset: -273.15,
            },
            // (F − 32)·5/9 = (5/9)·F − 160/9.
            Self::Fahrenheit => Conversion {
                scale: 5.0 / 9.0,
                offset: -160.0 / 9.0,
            },
        }
    }

    /// The unit as fogcal writes it (`s`, `µs`, `deg/s`, `°C`, `°F`, …).
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Seconds => "s",
            Self::Milliseconds => "ms",
            Self::Microseconds => "µs",
            Self::Minutes => "min",
            Self::Hours => "h",
            Self::DegPerS => "deg/s",
            Self::RadPerS => "rad/s",
            Self::Rpm => "rpm",
            Self::RevPerS => "rev/s",
            Self::Volts => "V",
            Self::Millivolts => "mV",
            Self::Celsius => "°C",
            Self::Kelvin => "K",
            Self::Fahrenheit => "°F",
        }
    }
}

/// The units accepted for a kind of quantity, for messages.
pub fn accepted_units(kind: UnitKind) -> &'static str {
    match kind {
        UnitKind::Time => "s, ms, us, µs, min, h",
        UnitKind::Rate => "deg/s, °/s, dps, rad/s, rpm, rev/s",
        UnitKind::Voltage => "V, mV",
        UnitKind::Temperature => "°C, degC, C, K, °F, degF, F",
    }
}

/// A linear unit conversion `base = scale·x + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conversion {
    /// Factor to the base unit.
    pub scale: f64,
    /// Offset added after scaling (non-zero only for K and °F → °C).
    pub offset: f64,
}

impl Conversion {
    /// No conversion: the column is in the base unit already.
    pub const IDENTITY: Self = Self {
        scale: 1.0,
        offset: 0.0,
    };

    /// `x` in the base unit.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        if self == Self::IDENTITY {
            x
        } else {
            self.scale * x + self.offset
        }
    }
}

/// One header cell, split into name and unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// The cell as written (trimmed), e.g. `Rate [deg/s]`.
    pub raw: String,
    /// The name without the unit, e.g. `Rate`.
    pub name: String,
    /// The unit text, e.g. `deg/s`, when the header carries one.
    pub unit_text: Option<String>,
    /// The parsed unit, when fogcal knows it.
    pub unit: Option<Unit>,
    /// The name lowercased and split into alphanumeric words (`T_gyro` → `t`, `gyro`).
    pub(crate) words: Vec<String>,
}

impl Header {
    /// Split a header cell into name and unit.
    pub fn parse(cell: &str) -> Self {
        let raw = cell.trim().to_owned();
        let (name, unit_text) = split_unit(&raw);
        let unit = unit_text.as_deref().and_then(Unit::parse);
        let words = words(&name);
        Self {
            raw,
            name,
            unit_text,
            unit,
            words,
        }
    }

    /// Whether `requested` (from a mapping) names this column: the whole header, or
    /// the name without its unit, compared case-insensitively and ignoring
    /// punctuation (`rate`, `Rate [deg/s]`, `T gyro` all name `T_gyro [°C]`).
    pub fn is_named(&self, requested: &str) -> bool {
        let requested = requested.trim();
        self.raw.eq_ignore_ascii_case(requested)
            || self.name.eq_ignore_ascii_case(requested)
            || (!self.words.is_empty() && words(requested) == self.words)
    }
}

impl fmt::Display for Header {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.raw)
    }
}

/// `(name, unit)` from `name [unit]` or `name (unit)`.
fn split_unit(raw: &str) -> (String, Option<String>) {
    let split = |open: char, close: char| {
        let inner = raw.strip_suffix(close)?;
        let at = inner.rfind(open)?;
        let unit = inner[at + open.len_utf8()..].trim();
        let looks_like_unit = unit.contains('/')
            || unit.contains('°')
            || unit.contains('º')
            || (1..=3).contains(&unit.chars().count())
            || Unit::parse(unit).is_some();
        looks_like_unit.then(|| (inner[..at].trim().to_owned(), Some(unit.to_owned())))
    };
    split('[', ']')
        .or_else(|| split('(', ')'))
        .or_else(|| split_suffix(raw))
        .unwrap_or_else(|| (raw.to_owned(), None))
}

/// Unit suffixes recognised at the end of a name (`gyro_mV`, `rate_rad_s`, `T_degC`,
/// `chamber_degF`, `gyro_temp_F`, `t_us`), compared case-insensitively, longest
/// first, with the unit each stands for. A suffix of another kind than the column's
/// role (`u_F`) makes the column unusable for that role, never a silent conversion.
const UNIT_SUFFIXES: [(&str, &str); 17] = [
    ("_rad_s", "rad/s"),
    ("_deg_s", "deg/s"),
    ("_rev_s", "rev/s"),
    ("_rads", "rad/s"),
    ("_degc", "degC"),
    ("_degf", "degF"),
    ("_dps", "deg/s"),
    ("_rpm", "rpm"),
    ("_mv", "mV"),
    ("_ms", "ms"),
    ("_us", "us"),
    ("_µs", "us"),
    ("_v", "V"),
    ("_c", "degC"),
    ("_f", "degF"),
    ("_k", "K"),
    ("_s", "s"),
];

/// `(name, unit)` from `name_unit` with one of [`UNIT_SUFFIXES`] (a name must remain).
fn split_suffix(raw: &str) -> Option<(String, Option<String>)> {
    let lower = raw.to_ascii_lowercase();
    UNIT_SUFFIXES.iter().find_map(|&(suffix, unit)| {
        let stem = lower.strip_suffix(suffix)?;
        (!stem.trim_matches('_').is_empty())
            .then(|| (raw[..stem.len()].to_owned(), Some(unit.to_owned())))
    })
}

/// Lowercase alphanumeric words of a name (`ω` reads as `omega`).
fn words(name: &str) -> Vec<String> {
    name.replace(['ω', 'Ω'], " omega ")
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_units_in_brackets_and_parentheses() {
        let h = Header::parse(" Rate [deg/s] ");
        assert_eq!((h.name.as_str(), h.unit), ("Rate", Some(Unit::DegPerS)));
        let h = Header::parse("Temp (°C)");
        assert_eq!((h.name.as_str(), h.unit), ("Temp", Some(Unit::Celsius)));
        let h = Header::parse("u [V]");
        assert_eq!((h.name.as_str(), h.unit), ("u", Some(Unit::Volts)));
        let h = Header::parse("Uout [mV]");
        assert_eq!(h.unit, Some(Unit::Millivolts));
        assert_eq!(h.unit.unwrap().conversion().apply(1500.0), 1.5);
    }

    #[test]
    fn recognises_units_written_as_name_suffixes() {
        let cases = [
            ("gyro_mV", "gyro", Unit::Millivolts),
            ("u_mv", "u", Unit::Millivolts),
            ("gyro_v", "gyro", Unit::Volts),
            ("rate_rad_s", "rate", Unit::RadPerS),
            ("omega_rads", "omega", Unit::RadPerS),
            ("rate_cmd_dps", "rate_cmd", Unit::DegPerS),
            ("T_gyro_degC", "T_gyro", Unit::Celsius),
            ("temp_c", "temp", Unit::Celsius),
            ("elapsed_s", "elapsed", Unit::Seconds),
            ("chamber_F", "chamber", Unit::Fahrenheit),
            ("chamber_degF", "chamber", Unit::Fahrenheit),
            ("gyro_temp_F", "gyro_temp", Unit::Fahrenheit),
            ("oven_K", "oven", Unit::Kelvin),
            ("t_us", "t", Unit::Microseconds),
            ("t_µs", "t", Unit::Microseconds),
            ("table_rev_s", "table", Unit::RevPerS),
        ];
        for (raw, name, unit) in cases {
            let h = Header::parse(raw);
            assert_eq!((h.name.as_str(), h.unit), (name, Some(unit)), "{raw}");
        }
        assert_eq!(Header::parse("_v").unit, None);
        assert_eq!(Header::parse("voltage").unit, None);
    }

    #[test]
    fn one_grammar_reads_a_unit_in_brackets_parentheses_or_a_units_row() {
        for text in ["[°F]", "[F]", "(°F)", "[degF]", "(degF)", "[ºF]"] {
            let h = Header::parse(&format!("chamber {text}"));
            assert_eq!(
                (h.name.as_str(), h.unit),
                ("chamber", Some(Unit::Fahrenheit))
            );
        }
        for text in ["us", "µs", "\u{3bc}s", "usec"] {
            assert_eq!(Unit::parse(text), Some(Unit::Microseconds), "{text}");
            let h = Header::parse(&format!("time [{text}]"));
            assert_eq!(h.unit, Some(Unit::Microseconds), "{text}");
        }
        let h = Header::parse("T_gyro [degC]");
        assert_eq!((h.name.as_str(), h.unit), ("T_gyro", Some(Unit::Celsius)));
        assert_eq!(Unit::parse("rev/s"), Some(Unit::RevPerS));
        assert_eq!(Unit::parse("kelvin"), Some(Unit::Kelvin));
    }

    #[test]
    fn converts_fahrenheit_microseconds_and_revolutions_by_their_definitions() {
        // The fixed points of the scales: water freezes at 32 °F and boils at 212 °F;
        // the two scales meet at −40.
        let f = Unit::Fahrenheit.conversion();
        for (degf, degc) in [(32.0, 0.0), (212.0, 100.0), (-40.0, -40.0), (-22.0, -30.0)] {
            assert!((f.apply(degf) - degc).abs() < 1e-12, "{degf} °F");
        }
        assert!((Unit::Microseconds.conversion().apply(1_500_000.0) - 1.5).abs() < 1e-12);
        assert_eq!(Unit::RevPerS.conversion().apply(2.0), 720.0);
    }

    #[test]
    fn keeps_a_descriptive_parenthesis_in_the_name() {
        let h = Header::parse("T (sensor 1)");
        assert_eq!((h.name.as_str(), h.unit_text), ("T (sensor 1)", None));
        assert_eq!(h.words, ["t", "sensor", "1"]);
    }

    #[test]
    fn records_an_unknown_unit_without_parsing_it() {
        let h = Header::parse("rate (rad/min)");
        assert_eq!(h.unit_text.as_deref(), Some("rad/min"));
        assert_eq!(h.unit, None);
    }

    #[test]
    fn converts_kelvin_radians_and_rpm_to_base_units() {
        let k = Unit::parse("K").unwrap().conversion();
        assert!((k.apply(293.15) - 20.0).abs() < 1e-12);
        let r = Unit::parse("rad/s").unwrap().conversion();
        assert!((r.apply(std::f64::consts::PI) - 180.0).abs() < 1e-12);
        assert_eq!(Unit::parse("rpm").unwrap().conversion().apply(50.0), 300.0);
    }

    #[test]
    fn a_mapping_names_a_column_with_or_without_its_unit() {
        let h = Header::parse("T_gyro [°C]");
        assert!(h.is_named("T_gyro [°C]"));
        assert!(h.is_named("t_gyro"));
        assert!(h.is_named("T gyro"));
        assert!(!h.is_named("T"));
    }
}
