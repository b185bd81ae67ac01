//! A small, stable, platform-independent hash (FNV-1a, 64 bit) for final-state fingerprints.
//! Stability matters more than quality here: the same bits must give the same hash on every
//! target and in every release, so no `std::hash` (whose output is not guaranteed stable).

const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// Incremental FNV-1a hasher.
#[derive(Clone, Debug)]
pub struct StateHasher(u64);

impl Default for StateHasher {
    fn default() -> Self {
        Self(OFFSET)
    }
}

impl StateHasher {
    pub fn bytes(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(PRIME);
        }
    }

    pub fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }

    /// Hashes the exact bit pattern of a float (so -0.0 and 0.0 differ, as they should here).
    pub fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }

    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// Formats a state hash the way records, logs and tests show it: 16 lower-case hex digits.
pub fn format_hash(hash: u64) -> String {
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vector() {
        let mut h = StateHasher::default();
        h.bytes(b"a");
        assert_eq!(h.finish(), 0xaf63_dc4c_8601_ec8c);
    }
}
