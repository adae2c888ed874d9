//! Compact binary columns for the page: little-endian typed arrays in base64
//! (RFC 4648, with padding), which the page decodes into `Float32Array`s.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Base64 of `bytes` (RFC 4648 section 4, padded).
pub fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Base64 of the values as little-endian `f32` (NaN stays NaN).
pub fn f32_base64(values: impl IntoIterator<Item = f64>) -> String {
    let bytes: Vec<u8> = values
        .into_iter()
        .flat_map(|v| (v as f32).to_le_bytes())
        .collect();
    base64(&bytes)
}

/// Base64 of the values as bytes.
pub fn u8_base64(values: impl IntoIterator<Item = u8>) -> String {
    base64(&values.into_iter().collect::<Vec<u8>>())
}

/// Base64 of the values as little-endian `u32`.
pub fn u32_base64(values: impl IntoIterator<Item = u32>) -> String {
    let bytes: Vec<u8> = values.into_iter().flat_map(u32::to_le_bytes).collect();
    base64(&bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc4648_test_vectors() {
        // RFC 4648 section 10.
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, enc) in cases {
            assert_eq!(base64(plain.as_bytes()), enc, "{plain:?}");
        }
    }

    #[test]
    fn f32_bytes_are_little_endian() {
        // 1.0f32 = 0x3F800000 -> bytes 00 00 80 3F -> "AACAPw==".
        assert_eq!(f32_base64([1.0]), "AACAPw==");
        assert_eq!(u32_base64([1]), "AQAAAA==");
    }
}
