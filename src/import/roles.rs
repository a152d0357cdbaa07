//! Which column is which: explicit mappings first, then a guess from header names
//! and units.
//!
//! Each role scores every header: a name match scores 1–3 (3 for a direct name such
//! as `time`, `u`, `rate_cmd`, `T_gyro`), a unit of the role's kind adds 2, and a unit
//! of another kind rules the column out. Roles are guessed in a fixed order (command
//! before measured rate, so `rate_cmd` is not taken for the measured rate; time before
//! temperature, so lowercase `t` is time and uppercase `T` temperature), each taking
//! the best-scoring column still free. A tie for the best is an error that asks for
//! an explicit mapping rather than a silent pick.

use crate::location::Location;

use super::error::{ImportError, Role};
use super::header::{Conversion, Header, Unit, UnitKind, accepted_units};

/// Words that mark a set point or command (not a measured value).
const COMMAND_WORDS: &[&str] = &[
    "cmd",
    "command",
    "commanded",
    "set",
    "setpoint",
    "sp",
    "soll",
    "sollwert",
    "target",
    "demand",
    "nominal",
    "ref",
    "reference",
    "vorgabe",
];
const TIME_WORDS: &[&str] = &["time", "zeit", "timestamp", "elapsed", "zeitstempel"];
const RATE_WORDS: &[&str] = &[
    "rate",
    "omega",
    "speed",
    "velocity",
    "w",
    "drehrate",
    "winkelgeschwindigkeit",
    "angular",
];
const MEASURED_WORDS: &[&str] = &[
    "meas",
    "measured",
    "actual",
    "ist",
    "table",
    "turntable",
    "encoder",
    "pv",
];
const VOLTAGE_WORDS: &[&str] = &[
    "voltage", "volt", "volts", "spannung", "uout", "vout", "ugyro",
];
const OUTPUT_WORDS: &[&str] = &["output", "out", "signal", "ausgang"];
const TEMP_WORDS: &[&str] = &["temp", "temperature", "temperatur", "tgyro", "tchamber"];
/// Words that mark a voltage other than the gyro's output (supply, battery, reference).
const SUPPLY_WORDS: &[&str] = &[
    "supply",
    "battery",
    "bat",
    "batt",
    "vbat",
    "vcc",
    "vdd",
    "vin",
    "power",
    "psu",
    "bus",
    "ref",
    "reference",
    "excitation",
];
const GYRO_WORDS: &[&str] = &[
    "gyro", "sensor", "internal", "int", "fog", "ofog", "imu", "kreisel",
];
const CHAMBER_WORDS: &[&str] = &[
    "chamber", "ambient", "amb", "room", "oven", "kammer", "klima",
];

/// The kind of quantity a role holds.
fn kind(role: Role) -> UnitKind {
    match role {
        Role::Time | Role::ThermoTime => UnitKind::Time,
        Role::Command | Role::Rate => UnitKind::Rate,
        Role::Voltage => UnitKind::Voltage,
        Role::Temp | Role::ThermoTemp => UnitKind::Temperature,
    }
}

/// How much `h` looks like `role` by its name alone (0 = not at all).
fn name_score(role: Role, h: &Header) -> u32 {
    let w = &h.words;
    let has = |set: &[&str]| w.iter().any(|x| set.contains(&x.as_str()));
    let only = |x: &str| w.len() == 1 && w[0] == x;
    let command = has(COMMAND_WORDS);
    let first_is_t = w.first().is_some_and(|x| x == "t");
    let bare = h.name.trim();
    match role {
        Role::Time | Role::ThermoTime => {
            if only("time") || only("zeit") || only("timestamp") || bare == "t" {
                3
            } else if has(TIME_WORDS) {
                2
            } else {
                u32::from(only("t"))
            }
        }
        Role::Command => match (command, has(RATE_WORDS) || has(&["table"])) {
            (true, true) => 3,
            (true, false) => 2,
            _ => 0,
        },
        Role::Rate if command => 0,
        Role::Rate => match (has(RATE_WORDS), has(MEASURED_WORDS)) {
            (true, true) => 3,
            (true, false) => 2,
            (false, true) => 1,
            _ => 0,
        },
        Role::Voltage => {
            let u_first = w.first().is_some_and(|x| x == "u" || x == "v");
            if has(VOLTAGE_WORDS) || (u_first && w.len() <= 2) {
                3
            } else if has(OUTPUT_WORDS) {
                2
            } else {
                u32::from(has(GYRO_WORDS) && !has(TEMP_WORDS) && !has(RATE_WORDS))
            }
        }
        Role::Temp | Role::ThermoTemp if command => 0,
        Role::Temp | Role::ThermoTemp => {
            let (near, far) = if role == Role::Temp {
                (GYRO_WORDS, CHAMBER_WORDS)
            } else {
                (CHAMBER_WORDS, GYRO_WORDS)
            };
            let temp_word = has(TEMP_WORDS) || first_is_t;
            if bare == "T" {
                2
            } else if temp_word && has(near) {
                3
            } else if has(TEMP_WORDS) || (first_is_t && has(far)) {
                2
            } else if role == Role::ThermoTemp {
                // In a thermostat log a chamber or "actual value" column is the
                // chamber temperature even without a temperature word.
                u32::from(
                    has(CHAMBER_WORDS) || has(&["ist", "istwert", "actual", "measured", "pv"]),
                )
            } else {
                u32::from(only("t"))
            }
        }
    }
}

/// Whether `h` looks like a temperature by its unit (°C, °F, K) or its name (a word
/// containing `temp`, a bare `T`, or `T_` before a gyro or chamber word), with no
/// unit of another kind. Used to report a temperature column no role took, so that a
/// gyro sensor in another lab's wording is not silently passed over.
pub(crate) fn looks_like_temperature(h: &Header) -> bool {
    let has = |set: &[&str]| h.words.iter().any(|x| set.contains(&x.as_str()));
    match h.unit.map(|u| u.kind()) {
        Some(UnitKind::Temperature) => true,
        Some(_) => false,
        None => {
            let first_is_t = h.words.first().is_some_and(|x| x == "t");
            h.words.iter().any(|w| w.contains("temp"))
                || h.name.trim() == "T"
                || (first_is_t && (has(GYRO_WORDS) || has(CHAMBER_WORDS)))
        }
    }
}

/// Whether the name of `h` rules it out for `role` whatever its unit: a set point or a
/// reference is never a measured rate, voltage or temperature, and a supply, battery
/// or reference voltage is never the gyro output.
fn ruled_out(role: Role, h: &Header) -> bool {
    let has = |set: &[&str]| h.words.iter().any(|x| set.contains(&x.as_str()));
    match role {
        // `T_gyro`, `temp_sensor`: a temperature, not the gyro's output.
        Role::Voltage => {
            has(COMMAND_WORDS)
                || has(SUPPLY_WORDS)
                || has(TEMP_WORDS)
                || (h.words.len() > 1 && h.words[0] == "t")
        }
        Role::Rate | Role::Temp | Role::ThermoTemp => has(COMMAND_WORDS),
        Role::Time | Role::ThermoTime | Role::Command => false,
    }
}

/// Whether a role can never be held by a column whose values never change: a time,
/// a measured rate or a gyro voltage always varies.
fn never_constant(role: Role) -> bool {
    matches!(
        role,
        Role::Time | Role::ThermoTime | Role::Rate | Role::Voltage
    )
}

/// How much `h` looks like `role`, names and units together.
fn score(role: Role, h: &Header) -> u32 {
    if ruled_out(role, h) {
        return 0;
    }
    let name = name_score(role, h);
    match h.unit.map(|u| u.kind()) {
        Some(k) if k != kind(role) => 0,
        // A unit alone never makes a command column: that needs a name.
        Some(_) if role == Role::Command && name == 0 => 0,
        Some(_) if name == 0 => 1,
        Some(_) => name + 2,
        None => name,
    }
}

/// A role to find a column for.
pub(crate) struct Want<'a> {
    /// The role.
    pub role: Role,
    /// The column named by the user, if any (else guessed).
    pub explicit: Option<&'a str>,
    /// Whether the import fails without it.
    pub required: bool,
    /// The unit the user declared for the column (overrides the header's).
    pub unit: Option<Unit>,
}

/// What is known about each column before roles are assigned.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct ColumnFacts {
    /// Columns the user marked unused: never guessed.
    pub unused: Vec<bool>,
    /// Columns whose values were the same in every sampled row: never guessed for a
    /// role that must vary.
    pub constant: Vec<bool>,
}

impl ColumnFacts {
    /// Facts for `headers`: the columns named in `unused`, and the constant ones.
    pub fn new(headers: &[Header], unused: &[String], constant: Vec<bool>) -> Self {
        Self {
            unused: headers
                .iter()
                .map(|h| unused.iter().any(|u| h.raw == u.trim()))
                .collect(),
            constant,
        }
    }

    /// Whether the user marked column `i` unused.
    pub fn unused(&self, i: usize) -> bool {
        self.unused.get(i).copied().unwrap_or(false)
    }

    fn constant(&self, i: usize) -> bool {
        self.constant.get(i).copied().unwrap_or(false)
    }
}

/// A column found for a role: its index and the conversion to base units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Found {
    /// 0-based column index.
    pub index: usize,
    /// Conversion of its values to the role's base unit.
    pub conversion: Conversion,
    /// The header's own unit when a declared unit overrode a different one.
    pub overridden: Option<Unit>,
}

/// `'a', 'b', 'c'`.
pub(crate) fn quoted_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    names
        .into_iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reject duplicate header names (empty names excepted: trailing delimiters).
pub(crate) fn check_unique(headers: &[Header], at: &Location) -> Result<(), ImportError> {
    for (j, h) in headers.iter().enumerate() {
        if h.raw.is_empty() {
            continue;
        }
        if let Some(i) = headers[..j].iter().position(|g| g.raw == h.raw) {
            return Err(ImportError::DuplicateColumn {
                at: at.clone(),
                column: h.raw.clone(),
                first: i + 1,
                second: j + 1,
            });
        }
    }
    Ok(())
}

/// Find a column for every wanted role (`None` for an optional role without one).
/// `at` is the header line, for errors.
pub(crate) fn resolve(
    headers: &[Header],
    wants: &[Want<'_>],
    facts: &ColumnFacts,
    at: &Location,
) -> Result<Vec<Option<Found>>, ImportError> {
    let chosen = assign(headers, wants, facts, vec![None; headers.len()], at)?;
    chosen
        .iter()
        .zip(wants)
        .map(|(c, want)| {
            c.map(|index| found(&headers[index], index, want, at))
                .transpose()
        })
        .collect()
}

/// The column of `index`, with the conversion of its unit (declared, or from the
/// header) to the role's base unit.
fn found(h: &Header, index: usize, want: &Want<'_>, at: &Location) -> Result<Found, ImportError> {
    let role = want.role;
    if let Some(unit) = want.unit {
        return Ok(Found {
            index,
            conversion: unit.conversion(),
            overridden: h.unit.filter(|&u| u != unit),
        });
    }
    let conversion = match (&h.unit_text, h.unit) {
        (None, _) => Conversion::IDENTITY,
        (Some(_), Some(u)) if u.kind() == kind(role) => u.conversion(),
        (Some(text), _) => {
            return Err(ImportError::UnknownUnit {
                at: Location {
                    column: Some(h.raw.clone()),
                    ..at.clone()
                },
                unit: text.clone(),
                role,
                accepted: accepted_units(kind(role)),
            });
        }
    };
    Ok(Found {
        index,
        conversion,
        overridden: None,
    })
}

/// Column indices for `wants`: explicit mappings, then guesses among the columns not
/// `taken` already.
fn assign(
    headers: &[Header],
    wants: &[Want<'_>],
    facts: &ColumnFacts,
    mut taken: Vec<Option<Role>>,
    at: &Location,
) -> Result<Vec<Option<usize>>, ImportError> {
    let available = || quoted_list(headers.iter().map(|h| h.raw.as_str()));
    let mut chosen: Vec<Option<usize>> = vec![None; wants.len()];
    for (k, want) in wants.iter().enumerate() {
        let Some(requested) = want.explicit else {
            continue;
        };
        let exact = headers.iter().position(|h| h.raw == requested.trim());
        let named: Vec<usize> = (0..headers.len())
            .filter(|&i| headers[i].is_named(requested))
            .collect();
        let index = match (exact, named.as_slice()) {
            (Some(i), _) => i,
            (None, [i]) => *i,
            (None, []) => {
                return Err(ImportError::NoSuchColumn {
                    at: at.clone(),
                    role: want.role,
                    requested: requested.to_owned(),
                    available: available(),
                });
            }
            (None, many) => {
                return Err(ImportError::AmbiguousColumn {
                    at: at.clone(),
                    role: want.role,
                    candidates: quoted_list(many.iter().map(|&i| headers[i].raw.as_str())),
                });
            }
        };
        if let Some(first) = taken[index] {
            return Err(ImportError::ColumnUsedTwice {
                at: at.clone(),
                column: headers[index].raw.clone(),
                first,
                second: want.role,
            });
        }
        taken[index] = Some(want.role);
        chosen[k] = Some(index);
    }
    for (k, want) in wants.iter().enumerate() {
        if chosen[k].is_some() {
            continue;
        }
        let scores: Vec<u32> = headers
            .iter()
            .enumerate()
            .map(|(i, h)| {
                let constant = facts.constant(i) && never_constant(want.role);
                if taken[i].is_some() || facts.unused(i) || constant {
                    0
                } else {
                    score(want.role, h)
                }
            })
            .collect();
        let best = scores.iter().copied().max().unwrap_or(0);
        if best == 0 {
            if want.required {
                let constant: Vec<&str> = (0..headers.len())
                    .filter(|&i| {
                        facts.constant(i)
                            && never_constant(want.role)
                            && taken[i].is_none()
                            && score(want.role, &headers[i]) > 0
                    })
                    .map(|i| headers[i].raw.as_str())
                    .collect();
                let note = if constant.is_empty() {
                    String::new()
                } else {
                    format!(
                        " ({} never changes, so it cannot be {})",
                        quoted_list(constant),
                        want.role
                    )
                };
                return Err(ImportError::MissingColumn {
                    at: at.clone(),
                    role: want.role,
                    available: available(),
                    note,
                });
            }
            continue;
        }
        let tied: Vec<usize> = (0..headers.len()).filter(|&i| scores[i] == best).collect();
        if tied.len() > 1 {
            return Err(ImportError::AmbiguousColumn {
                at: at.clone(),
                role: want.role,
                candidates: quoted_list(tied.iter().map(|&i| headers[i].raw.as_str())),
            });
        }
        taken[tied[0]] = Some(want.role);
        chosen[k] = Some(tied[0]);
    }
    Ok(chosen)
}

/// The roles a guess would give each column (no explicit mappings; roles that are
/// missing or ambiguous are left unassigned), for a column-mapping view.
pub(crate) fn guess(headers: &[Header], roles: &[Role], facts: &ColumnFacts) -> Vec<Option<Role>> {
    let at = Location::file(std::path::Path::new(""));
    let mut taken = vec![None; headers.len()];
    for &role in roles {
        let wants = [Want {
            role,
            explicit: None,
            required: false,
            unit: None,
        }];
        if let Ok(chosen) = assign(headers, &wants, facts, taken.clone(), &at)
            && let Some(Some(index)) = chosen.first()
        {
            taken[*index] = Some(role);
        }
    }
    taken
}
