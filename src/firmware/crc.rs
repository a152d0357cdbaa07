//! CRC-32/ISO-HDLC, the CRC of zlib, PNG and Ethernet: polynomial 0x04C11DB7
//! (reflected 0xEDB88320), initial value and final XOR 0xFFFFFFFF, input and output
//! reflected. Its published check value, the CRC of the ASCII bytes `123456789`, is
//! 0xCBF43926 (Greg Cook's CRC catalogue, "CRC-32/ISO-HDLC").
//!
//! Bitwise, without a table: a record is a few hundred bytes and read once, and the C
//! evaluator computes it the same way, so both are the same 10 lines.

/// The reflected generator polynomial.
const POLY_REFLECTED: u32 = 0xEDB8_8320;

/// CRC-32/ISO-HDLC of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            let mask = (crc & 1).wrapping_neg();
            crc = (crc >> 1) ^ (POLY_REFLECTED & mask);
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gives_the_published_check_value_of_123456789() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn gives_the_crc_of_no_bytes_and_of_a_zlib_example() {
        assert_eq!(crc32(b""), 0);
        // zlib's crc32(0, "The quick brown fox jumps over the lazy dog", 43).
        assert_eq!(
            crc32(b"The quick brown fox jumps over the lazy dog"),
            0x414F_A339
        );
    }
}
