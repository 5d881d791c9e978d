-- 0003: accounts and their bearer tokens (only the SHA-256 of a token is stored).

CREATE TABLE accounts (
  id          INTEGER PRIMARY KEY,
  name        TEXT    NOT NULL UNIQUE,
  role        TEXT    NOT NULL CHECK (role IN ('operator', 'rider', 'viewer')),
  created_utc TEXT    NOT NULL
) STRICT;

CREATE TABLE tokens (
  id           INTEGER PRIMARY KEY,
  account_id   INTEGER NOT NULL REFERENCES accounts(id) ON DELETE CASCADE,
  sha256_hex   TEXT    NOT NULL UNIQUE,
  created_utc  TEXT    NOT NULL,
  revoked_utc  TEXT
) STRICT;
