//! Client addresses are counted by rate limits but never kept as they are: every limit on
//! addresses is keyed by an HMAC-SHA256 of the address (by its [`address_key`]: an IPv6
//! one by its /64) under a per-deployment key. The key is made at random by the first
//! server to start and kept in the store (`deployment_keys`), so servers sharing a
//! PostgreSQL count one address in one bucket. Whoever reads both the key and the buckets
//! could still try every IPv4 address; the buckets are therefore deleted within minutes
//! (`crate::forgetting`).

use std::fmt;
use std::net::{IpAddr, Ipv6Addr};

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;
use sqlx::AnyPool;

/// How a client address is counted by every limit: an IPv4 address as itself, an IPv6
/// address by its /64 (one subscriber's network: a host picks any address in it at will,
/// so a /128 costs nothing new), an IPv4-mapped IPv6 address as the IPv4 one; then hashed
/// ([`AddressHasher::hash`]).
fn address_key(address: IpAddr) -> IpAddr {
    match address {
        IpAddr::V4(_) => address,
        IpAddr::V6(v6) => match v6.to_ipv4_mapped() {
            Some(v4) => IpAddr::V4(v4),
            None => IpAddr::V6(Ipv6Addr::from(u128::from(v6) & !u128::from(u64::MAX))),
        },
    }
}

const KEY_NAME: &str = "address-hash";

/// The first 128 bits of an address's keyed hash: what buckets and queues are keyed by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct AddressHash(u128);

impl fmt::Display for AddressHash {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:032x}", self.0)
    }
}

pub struct AddressHasher {
    key: Vec<u8>,
}

impl AddressHasher {
    /// The deployment's key, made and stored if this is the first server to start.
    pub async fn load(pool: &AnyPool) -> sqlx::Result<Self> {
        let mut fresh = [0u8; 32];
        getrandom::fill(&mut fresh).map_err(|e| sqlx::Error::Protocol(format!("no randomness: {e}")))?;
        let fresh: String = fresh.iter().map(|b| format!("{b:02x}")).collect();
        // ON CONFLICT: two servers starting at once agree on the one stored first.
        sqlx::query("INSERT INTO deployment_keys (name, value) VALUES ($1, $2) ON CONFLICT (name) DO NOTHING")
            .bind(KEY_NAME)
            .bind(&fresh)
            .execute(pool)
            .await?;
        let (value,): (String,) = sqlx::query_as("SELECT value FROM deployment_keys WHERE name = $1")
            .bind(KEY_NAME)
            .fetch_one(pool)
            .await?;
        Ok(Self::with_key(value.as_bytes()))
    }

    pub fn with_key(key: &[u8]) -> Self {
        Self { key: key.to_vec() }
    }

    /// The hash of `address` (counted by its [`address_key`]).
    pub fn hash(&self, address: IpAddr) -> AddressHash {
        let mut mac = Hmac::<Sha256>::new_from_slice(&self.key).expect("HMAC takes a key of any length");
        mac.update(address_key(address).to_string().as_bytes());
        let digest = mac.finalize().into_bytes();
        AddressHash(u128::from_be_bytes(
            digest[..16].try_into().expect("SHA-256 has 32 bytes"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ipv6_address_counts_by_its_64_and_an_ipv4_one_by_itself() {
        let key = |a: &str| address_key(a.parse().unwrap());
        assert_eq!(key("2001:db8:1:2:aaaa::1"), key("2001:db8:1:2:ffff:1:2:3"));
        assert_eq!(key("2001:db8:1:2:aaaa::1"), "2001:db8:1:2::".parse::<IpAddr>().unwrap());
        assert_ne!(key("2001:db8:1:2::1"), key("2001:db8:1:3::1"));
        assert_ne!(key("203.0.113.9"), key("203.0.113.10"));
        assert_eq!(key("::ffff:203.0.113.9"), key("203.0.113.9"));
    }

    #[test]
    fn one_network_one_hash_and_the_key_matters() {
        let h = AddressHasher::with_key(b"k1");
        let a = |s: &str| s.parse::<IpAddr>().unwrap();
        assert_eq!(h.hash(a("2001:db8::1")), h.hash(a("2001:db8::2")));
        assert_ne!(h.hash(a("192.0.2.1")), h.hash(a("192.0.2.2")));
        assert_ne!(
            h.hash(a("192.0.2.1")),
            AddressHasher::with_key(b"k2").hash(a("192.0.2.1"))
        );
        assert_eq!(h.hash(a("192.0.2.1")).to_string().len(), 32);
    }
}
