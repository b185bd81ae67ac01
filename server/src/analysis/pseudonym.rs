//! The participant as the public downloads show them: a pseudonym, never our participant id.
//! The id is the value of the participant cookie, all it takes to act as that participant
//! (play as them, read their trials, see their stars: the trial view of `crate::trials::read` is
//! shown to its own participant for this reason), so a download that anyone may fetch must
//! not carry it.
//!
//! The pseudonym is SHA-256 of a fixed label and the id, its first 16 bytes in hex: the same
//! participant has the same pseudonym in every download, from every server, across restarts,
//! with no secret to keep or share. It cannot be turned back into the id by trying ids: ours
//! are random (version 4) UUIDs, 122 random bits. Imported trials are published under the
//! import's own pseudonym of their original value (`imported_participants`, random, drawn
//! once per value at import; `crate::trials::export` reads it): 88 rows of the 2013 export
//! carry an MD5 of the player's IP address, which no keyless hash would hide (hashing every
//! IPv4 address reverses it), so the original value is in no public answer.

use crate::trials::kinds::Origin;
use sha2::{Digest, Sha256};

/// Keeps these pseudonyms apart from any other hash of the same ids.
const LABEL: &[u8] = b"swarmcontrol participant pseudonym v1\0";

/// The `participant` column of a download: `origin:value`, the value a pseudonym of our id
/// for `live` and `ai` trials (for `ai`, the participant who watched the run), and for
/// `imported` ones the import's pseudonym, as the query gave it.
pub fn published_participant(origin: &str, participant: &str) -> String {
    if origin == Origin::Imported.as_str() {
        return format!("{origin}:{participant}");
    }
    format!("{origin}:{}", pseudonym(participant))
}

/// 32 lower-case hex digits for our participant id `id`.
pub fn pseudonym(id: &str) -> String {
    let digest = Sha256::new().chain_update(LABEL).chain_update(id.as_bytes()).finalize();
    digest[..16].iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ID: &str = "0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e3f";

    #[test]
    fn a_live_or_ai_participant_is_published_as_a_stable_pseudonym_without_the_id() {
        let live = published_participant("live", ID);
        assert_eq!(live, published_participant("live", ID), "the same every time");
        assert!(!live.contains(ID) && !live.contains(&ID[..8]), "{live}");
        let value = live.strip_prefix("live:").unwrap();
        assert_eq!(value.len(), 32);
        assert!(value.bytes().all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase()));
        assert_eq!(
            published_participant("ai", ID),
            format!("ai:{value}"),
            "one pseudonym per participant"
        );
        assert_ne!(pseudonym(ID), pseudonym("0b9c5f3e-6d0e-4c3a-9a53-0c6c6c1d2e40"));
    }

    #[test]
    fn the_pseudonym_is_the_documented_hash() {
        // SHA-256("swarmcontrol participant pseudonym v1\0" + id), first 16 bytes, as
        // docs/data-dictionary.md says (so a researcher can recompute it for their own id):
        // printf 'swarmcontrol participant pseudonym v1\0%s' ID | sha256sum | cut -c1-32
        assert_eq!(pseudonym(ID), "3dd07c55f830fb1d5e09553a53aa3200");
    }

    #[test]
    fn imported_pseudonyms_are_published_as_the_query_gives_them() {
        assert_eq!(published_participant("imported", "#NAME?"), "imported:#NAME?");
        assert_eq!(published_participant("imported", ""), "imported:");
    }
}
