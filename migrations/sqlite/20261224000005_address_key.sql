-- The per-deployment key of the keyed hash that rate limits count client addresses by
-- (server/src/address_hash.rs): made once by the first server to start, read by every
-- server sharing the store, so they agree on one address's buckets. No address is stored.
CREATE TABLE deployment_keys (
    name TEXT PRIMARY KEY NOT NULL,
    value TEXT NOT NULL
);
