-- 0001: the store's own bookkeeping. Later migrations add maps, versions, destinations,
-- zones, accounts, goals and the SLAM graph.

-- Facts about this database (when and by which build it was created).
CREATE TABLE store_info (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) STRICT;

-- Who did what, append-only.
CREATE TABLE audit_log (
  id       INTEGER PRIMARY KEY,
  time_utc TEXT    NOT NULL,              -- ISO 8601, UTC
  actor    TEXT    NOT NULL,              -- account name or subsystem
  action   TEXT    NOT NULL,              -- e.g. "map.import"
  detail   TEXT    NOT NULL DEFAULT ''    -- JSON
) STRICT;
