//! Per-participant completion codes (`--completion-secret`): each recruited participant's
//! code is derived from the study's secret and the recruiting service's participant id, so
//! a code passed from one worker to another does not check out for the second, and a
//! researcher can check every code without a list (`swarmcontrol check-code`, or the
//! researcher's completions download). HMAC-SHA256 keyed with the secret over a label and
//! the id; its first 50 bits in base32 (RFC 4648: A-Z, 2-7), 10 characters a person can
//! copy. 50 bits: guessing a given participant's code takes about 10^15 tries.

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;

/// Characters of a code.
pub const CODE_CHARS: usize = 10;

const ALPHABET: &[u8; 32] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZ234567";

/// The completion code of the recruiter's participant `participant` under `secret`.
pub fn participant_code(secret: &str, participant: &str) -> String {
    let mut mac = Hmac::<Sha256>::new_from_slice(secret.as_bytes()).expect("HMAC takes a key of any length");
    mac.update(b"swarmcontrol completion code v1\0");
    mac.update(participant.as_bytes());
    let digest = mac.finalize().into_bytes();
    let bits = digest[..8].iter().fold(0u64, |acc, b| acc << 8 | u64::from(*b));
    (0..CODE_CHARS)
        .map(|i| char::from(ALPHABET[(bits >> (59 - 5 * i) & 31) as usize]))
        .collect()
}

/// Whether `code` is `participant`'s under `secret` (case and spaces around it ignored, as a
/// person may type it; compared in constant time).
pub fn is_participant_code(secret: &str, participant: &str, code: &str) -> bool {
    let given = code.trim().to_ascii_uppercase();
    let expected = participant_code(secret, participant);
    given.len() == expected.len()
        && given
            .bytes()
            .zip(expected.bytes())
            .fold(0u8, |acc, (a, b)| acc | (a ^ b))
            == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_code_is_ten_base32_characters_fixed_by_secret_and_participant() {
        let code = participant_code("a study secret of some length", "5f1e2d3c4b5a69788796a5b4");
        // Computed apart (Python's hmac and base64): the derivation is documented
        // (docs/deploy.md) and must not change under a study's codes.
        assert_eq!(code, "UH7EJIUSBE");
        assert!(code.bytes().all(|b| ALPHABET.contains(&b)), "{code}");
        assert_eq!(
            code,
            participant_code("a study secret of some length", "5f1e2d3c4b5a69788796a5b4")
        );
        assert_ne!(
            code,
            participant_code("a study secret of some length", "5f1e2d3c4b5a69788796a5b5")
        );
        assert_ne!(
            code,
            participant_code("another study's secret", "5f1e2d3c4b5a69788796a5b4")
        );
        assert!(is_participant_code(
            "a study secret of some length",
            "5f1e2d3c4b5a69788796a5b4",
            &format!(" {} ", code.to_lowercase())
        ));
        assert!(!is_participant_code(
            "a study secret of some length",
            "someone-else",
            &code
        ));
    }
}
