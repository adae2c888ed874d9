//! Run ids: a stable hash of a run's point, so that resuming and sharding find
//! the same runs whatever the order they ran in.

/// 64-bit FNV-1a (Fowler, Noll, Vo): h = (h XOR byte) * 0x100000001b3 from
/// 0xcbf29ce484222325. Stable across platforms and compiler versions.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The id of a run: 16 hex digits of the hash of its values (`key=value` lines,
/// values as TOML) and its seed.
pub fn run_id(values: &[(String, toml::Value)], seed: u64) -> String {
    let mut text = String::new();
    for (k, v) in values {
        text.push_str(k);
        text.push('=');
        text.push_str(&v.to_string());
        text.push('\n');
    }
    text.push_str(&format!("simulation.seed={seed}\n"));
    format!("{:016x}", fnv1a(text.as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // From the FNV reference test suite.
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn ids_depend_on_values_and_seed() {
        let v = vec![("current.north".to_string(), toml::Value::Float(0.1))];
        assert_eq!(run_id(&v, 1), run_id(&v, 1));
        assert_ne!(run_id(&v, 1), run_id(&v, 2));
        let w = vec![("current.north".to_string(), toml::Value::Float(0.2))];
        assert_ne!(run_id(&v, 1), run_id(&w, 1));
        assert_eq!(run_id(&v, 1).len(), 16);
    }
}
