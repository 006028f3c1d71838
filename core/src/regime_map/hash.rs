//! A stable 64-bit hash of a preset (FNV-1a over its canonical TOML text), so
//! that the parts of one map can be told from the parts of another.
//!
//! Conventions: the canonical text is [`Preset::to_toml_string`] (fields in
//! declaration order, materials sorted by name), hashed byte by byte with the
//! 64-bit FNV-1a function (offset basis 0xcbf29ce484222325, prime
//! 0x100000001b3). The result does not depend on the platform, the process or
//! the Rust version (unlike `std`'s randomly keyed `DefaultHasher`); it is
//! written as 16 lower-case hex digits. FNV-1a is not cryptographic: it tells
//! honest mistakes apart (a part computed with another preset), not forgeries.

use crate::preset::Preset;

/// FNV-1a 64-bit offset basis.
const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a 64-bit prime.
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a 64 of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// The hash of a preset's canonical text, as 16 hex digits.
pub fn preset_hash(preset: &Preset) -> String {
    text_hash(&preset.to_toml_string())
}

/// The hash of a canonical preset text, as 16 hex digits.
pub fn text_hash(text: &str) -> String {
    format!("{:016x}", fnv1a64(text.as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // From the FNV reference test suite (Fowler, Noll, Vo).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn preset_hash_sees_every_key() {
        let p = Preset::builtin("default").unwrap();
        let h = preset_hash(&p);
        assert_eq!(h, preset_hash(&p.clone()));
        assert_eq!(h.len(), 16);
        let mut q = p.clone();
        q.set("solver.recorded_periods", "511").unwrap();
        assert_ne!(h, preset_hash(&q));
    }
}
