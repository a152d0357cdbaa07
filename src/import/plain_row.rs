//! Reading a plain row of a turntable log in one pass: the cells are read while the
//! delimiters are looked for, instead of splitting the line first.
//!
//! Most rows of a log are plain: numbers and delimiters, nothing else. For them the
//! general path (split at the delimiters, trim each cell, read it) does the same
//! work twice; [`plain_row`] does it once and gives up on anything unusual, which
//! then takes the general path and gets its error message there.

use super::chunks::RowSpec;
use super::header::Conversion;
use super::number::scan_number;
use super::time::TimeParser;

/// What [`plain_row`] does with a field.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    /// Not read.
    Skip,
    /// The time, in the column's unit.
    Time(Conversion),
    /// `values[k]`, in the column's unit.
    Value(usize, Conversion),
}

/// What [`plain_row`] does with each field of a row, and the decimal separator.
#[derive(Clone, Debug)]
pub(super) struct Slots {
    slots: Vec<Slot>,
    sep: u8,
}

impl Slots {
    /// The slots of `spec`'s rows; `None` when the time column is not numeric, the
    /// decimal separator is also the delimiter or one column has two roles: then
    /// every row takes the general path.
    pub(super) fn of(spec: &RowSpec) -> Option<Self> {
        let sep = if spec.decimal_comma { b',' } else { b'.' };
        if spec.time_parser != TimeParser::Seconds || sep == spec.delimiter || spec.fields == 0 {
            return None;
        }
        let mut slots = vec![Slot::Skip; spec.fields];
        let mut assign = |index: usize, slot: Slot| match slots.get_mut(index) {
            // A column read for two roles is left to `parse_row`.
            Some(s) if *s == Slot::Skip => {
                *s = slot;
                Some(())
            }
            _ => None,
        };
        assign(spec.time.index, Slot::Time(spec.time.conversion))?;
        for (k, col) in spec.values.iter().enumerate() {
            if let Some(c) = col {
                assign(c.index, Slot::Value(k, c.conversion))?;
            }
        }
        Some(Self { slots, sep })
    }
}

/// The time and values of `line` when it is a plain row: exactly `spec.fields`
/// fields, no quote or NUL byte, every used cell a number that
/// [`scan_number`] reads whole, with no surrounding space. `None` for anything else,
/// and such a line goes through [`Records::split`] and [`parse_row`](super::chunks::parse_row); a plain row
/// gets the same numbers from both ways.
///
/// Reading the cells while looking for the delimiters, in one pass over the line,
/// rather than splitting the line and then trimming and reading each cell, takes
/// about 30 % off the time of `fogcal points` on the 10 M-row benchmark log
/// (`benches/import.rs`).
#[inline]
pub(super) fn plain_row(line: &[u8], spec: &RowSpec, slots: &Slots) -> Option<(f64, [f64; 4])> {
    let mut time_s = f64::NAN;
    let mut values = [f64::NAN; 4];
    let mut rest = line;
    let last = slots.slots.len() - 1;
    for (i, slot) in slots.slots.iter().enumerate() {
        let len = match *slot {
            Slot::Skip => match memchr::memchr3(spec.delimiter, b'"', 0, rest) {
                Some(at) if rest[at] == spec.delimiter => at,
                Some(_) => return None,
                None => rest.len(),
            },
            Slot::Time(conversion) => {
                let (x, n) = scan_number(rest, slots.sep)?;
                time_s = conversion.apply(x);
                n
            }
            Slot::Value(k, conversion) => {
                let (x, n) = scan_number(rest, slots.sep)?;
                *values.get_mut(k)? = conversion.apply(x);
                n
            }
        };
        rest = &rest[len..];
        if i == last {
            if !rest.is_empty() {
                return None;
            }
        } else {
            match rest.split_first() {
                Some((&c, tail)) if c == spec.delimiter => rest = tail,
                _ => return None,
            }
        }
    }
    Some((time_s, values))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use proptest::prelude::*;

    use super::*;
    use crate::import::chunks::parse_row;
    use crate::import::records::Records;
    use crate::import::roles::Found;

    fn found(index: usize, scale: f64) -> Option<Found> {
        Some(Found {
            index,
            conversion: Conversion { scale, offset: 0.0 },
            overridden: None,
        })
    }

    /// Six fields: time (ms), an unused one, command, rate, voltage (mV), temperature.
    fn spec(delimiter: u8, decimal_comma: bool) -> RowSpec {
        RowSpec {
            delimiter,
            decimal_comma,
            fields: 6,
            time: Found {
                index: 0,
                conversion: Conversion {
                    scale: 1e-3,
                    offset: 0.0,
                },
                overridden: None,
            },
            time_parser: TimeParser::Seconds,
            values: [found(2, 1.0), found(3, 1.0), found(4, 1e-3), found(5, 1.0)],
        }
    }

    /// The general path: split the line, then read each used cell.
    fn general(line: &[u8], spec: &RowSpec) -> Option<(f64, [f64; 4])> {
        let mut text = line.to_vec();
        text.push(b'\n');
        let mut records = Records::new(&text[..], Path::new("log.csv"), spec.delimiter);
        if !records.next_record().ok()? || records.len() != spec.fields {
            return None;
        }
        parse_row(&records, spec).ok()
    }

    fn bits(row: Option<(f64, [f64; 4])>) -> Option<(u64, [u64; 4])> {
        row.map(|(t, v)| (t.to_bits(), v.map(f64::to_bits)))
    }

    #[test]
    fn reads_a_plain_row_as_the_general_path_does() {
        let spec = spec(b',', false);
        let slots = Slots::of(&spec).unwrap();
        let line = b"34200050,note,-300.000,-299.9871,-1234.5678,1e1";
        let row = plain_row(line, &spec, &slots);
        assert!(row.is_some());
        assert_eq!(bits(row), bits(general(line, &spec)));
        assert_eq!(row.unwrap().0, 34200.05);
    }

    #[test]
    fn leaves_every_unusual_line_to_the_general_path() {
        let spec = spec(b';', true);
        let slots = Slots::of(&spec).unwrap();
        for line in [
            &b"1;x;2;3;4;5;6"[..],
            b"1;x;2;3;4",
            b"1;\"x\";2;3;4;5",
            b"1;x\0;2;3;4;5",
            b" 1;x;2;3;4;5",
            b"1;x;2 ;3;4;5",
            b"1;x;;3;4;5",
            b"1;x;2;3;4;NaN",
            b"1;x;2;3;4;1.5",
            b"1;x;2;3;4;12345678901234567890",
            b"# comment",
            b"",
        ] {
            assert_eq!(
                plain_row(line, &spec, &slots),
                None,
                "{}",
                line.escape_ascii()
            );
        }
    }

    #[test]
    fn is_not_used_for_date_times_or_a_column_with_two_roles() {
        let mut iso = spec(b',', false);
        iso.time_parser = TimeParser::Iso;
        assert!(Slots::of(&iso).is_none());
        let mut twice = spec(b',', false);
        twice.values[1] = found(2, 1.0);
        assert!(Slots::of(&twice).is_none());
        assert!(Slots::of(&spec(b',', true)).is_none());
    }

    /// A cell as a lab log might write it, or garbage.
    fn cell() -> impl Strategy<Value = String> {
        prop_oneof![
            4 => (any::<i32>(), 0u32..7).prop_map(|(m, d)| {
                let x = f64::from(m) / 10f64.powi(d as i32);
                format!("{x:.*}", d as usize)
            }),
            1 => any::<f64>().prop_map(|x| format!("{x}")),
            1 => any::<f64>().prop_map(|x| format!("{x:e}")),
            1 => "[-+ 0-9.,eE\"x#]{0,12}",
        ]
    }

    proptest! {
        #[test]
        fn a_plain_row_reads_bit_for_bit_as_the_general_path(
            cells in proptest::collection::vec(cell(), 4..8),
            comma: bool,
        ) {
            let (delimiter, spec) = if comma { (b';', spec(b';', true)) } else { (b',', spec(b',', false)) };
            let sep = if comma { "," } else { "." };
            let line = cells
                .iter()
                .map(|c| if comma { c.replace('.', sep) } else { c.clone() })
                .collect::<Vec<_>>()
                .join(&char::from(delimiter).to_string());
            let slots = Slots::of(&spec).unwrap();
            if let Some(row) = plain_row(line.as_bytes(), &spec, &slots) {
                prop_assert_eq!(bits(Some(row)), bits(general(line.as_bytes(), &spec)), "{}", line);
            }
        }

        #[test]
        fn a_row_of_short_decimals_is_plain(
            values in proptest::collection::vec((any::<i32>(), 0usize..7), 6),
        ) {
            let spec = spec(b',', false);
            let slots = Slots::of(&spec).unwrap();
            let line = values
                .iter()
                .map(|&(m, d)| format!("{:.*}", d, f64::from(m) / 10f64.powi(d as i32)))
                .collect::<Vec<_>>()
                .join(",");
            let row = plain_row(line.as_bytes(), &spec, &slots);
            prop_assert!(row.is_some(), "{}", line);
            prop_assert_eq!(bits(row), bits(general(line.as_bytes(), &spec)));
        }
    }
}
