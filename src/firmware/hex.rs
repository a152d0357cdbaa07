//! Intel HEX (Intel, "Hexadecimal Object File Format Specification", rev. A, 1988):
//! the record's bytes for EEPROM and flash programmers.
//!
//! Each line is `:LLAAAATT<data>CC`: byte count, 16-bit address, record type, data
//! and a checksum that makes the sum of all the line's bytes 0 modulo 256. Data go in
//! type-00 records of at most 16 bytes that never cross a 64 KiB boundary; a type-04
//! record (extended linear address) sets the upper 16 address bits before the first
//! data record at or above 64 KiB and at every 64 KiB boundary; a type-01 record ends
//! the file.

use std::fmt::Write as _;

/// Bytes per data record.
const LINE_BYTES: usize = 16;

/// Why bytes cannot be written at an address.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HexError {
    /// The bytes would pass the 32-bit address space.
    #[error(
        "--hex-address 0x{address:x} + {len} bytes passes 0xFFFFFFFF, the end of the 32-bit address space Intel HEX covers"
    )]
    Overflow {
        /// The start address.
        address: u64,
        /// Bytes to write.
        len: usize,
    },
}

/// One line: `:` count, address, type, data, checksum, CRLF-less newline.
fn line(out: &mut String, address: u16, kind: u8, data: &[u8]) {
    // data.len() ≤ 16 by construction of every caller.
    let count = data.len() as u8;
    let mut sum = count
        .wrapping_add((address >> 8) as u8)
        .wrapping_add(address as u8)
        .wrapping_add(kind);
    let _ = write!(out, ":{count:02X}{address:04X}{kind:02X}");
    for &b in data {
        sum = sum.wrapping_add(b);
        let _ = write!(out, "{b:02X}");
    }
    let _ = writeln!(out, "{:02X}", sum.wrapping_neg());
}

/// `bytes` as Intel HEX starting at `address`.
pub fn intel_hex(bytes: &[u8], address: u64) -> Result<String, HexError> {
    let end = address.checked_add(bytes.len() as u64);
    if end.is_none_or(|e| e > 1 << 32) {
        return Err(HexError::Overflow {
            address,
            len: bytes.len(),
        });
    }
    let mut out = String::new();
    let mut upper: Option<u64> = None;
    let mut at = 0usize;
    while at < bytes.len() {
        let addr = address + at as u64;
        let high = addr >> 16;
        if upper != Some(high) && (high != 0 || upper.is_some()) {
            line(&mut out, 0, 4, &(high as u16).to_be_bytes());
        }
        upper = Some(high);
        let to_boundary = (0x1_0000 - (addr & 0xFFFF)) as usize;
        let n = LINE_BYTES.min(bytes.len() - at).min(to_boundary);
        line(&mut out, (addr & 0xFFFF) as u16, 0, &bytes[at..at + n]);
        at += n;
    }
    line(&mut out, 0, 1, &[]);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decode Intel HEX independently: every checksum checked, addresses assembled
    /// from type-04 and type-00 records; (address, byte) pairs.
    fn decode(text: &str) -> Vec<(u64, u8)> {
        let mut upper = 0u64;
        let mut out = Vec::new();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            *lines.last().unwrap(),
            ":00000001FF",
            "the spec's EOF record ends the file"
        );
        for l in lines {
            assert!(l.starts_with(':'));
            let raw: Vec<u8> = (1..l.len())
                .step_by(2)
                .map(|k| u8::from_str_radix(&l[k..k + 2], 16).unwrap())
                .collect();
            let sum: u32 = raw.iter().map(|&b| u32::from(b)).sum();
            assert_eq!(sum % 256, 0, "checksum of {l}");
            let count = usize::from(raw[0]);
            assert_eq!(raw.len(), count + 5, "byte count of {l}");
            let addr = u64::from(u16::from_be_bytes([raw[1], raw[2]]));
            match raw[3] {
                0 => {
                    assert!(
                        addr + count as u64 <= 0x1_0000,
                        "a data record crosses 64 KiB"
                    );
                    for (k, &b) in raw[4..4 + count].iter().enumerate() {
                        out.push(((upper << 16) + addr + k as u64, b));
                    }
                }
                1 => assert_eq!(count, 0),
                4 => upper = u64::from(u16::from_be_bytes([raw[4], raw[5]])),
                t => panic!("unexpected record type {t}"),
            }
        }
        out
    }

    #[test]
    fn writes_the_specifications_own_end_of_file_record_and_checksums() {
        // The specification's example data record: 3 bytes at 0x0030 → checksum.
        let hex = intel_hex(&[0x02, 0x33, 0x7A], 0x30).unwrap();
        // 03 + 00 + 30 + 00 + 02 + 33 + 7A = 0xE2; two's complement 0x1E.
        assert_eq!(hex, ":0300300002337A1E\n:00000001FF\n");
    }

    #[test]
    fn places_every_byte_at_its_address_across_a_64_kib_boundary() {
        let bytes: Vec<u8> = (0..300u32).map(|k| (k * 7 % 251) as u8).collect();
        let start = 0x0801_FF80;
        let hex = intel_hex(&bytes, start).unwrap();
        assert!(
            hex.starts_with(":020000040801F1\n"),
            "type-04 record first: {hex}"
        );
        assert!(
            hex.contains(":020000040802F0\n"),
            "type-04 record at the boundary"
        );
        let decoded = decode(&hex);
        let expected: Vec<(u64, u8)> = bytes
            .iter()
            .enumerate()
            .map(|(k, &b)| (start + k as u64, b))
            .collect();
        assert_eq!(decoded, expected);
    }

    #[test]
    fn needs_no_extended_address_below_64_kib_and_refuses_to_pass_4_gib() {
        let hex = intel_hex(&[1; 40], 0).unwrap();
        assert!(!hex.contains(":02000004"));
        assert_eq!(decode(&hex).len(), 40);
        assert!(intel_hex(&[1; 40], 0xFFFF_FFF0).is_err());
        assert!(intel_hex(&[1; 16], 0xFFFF_FFF0).is_ok());
    }
}
