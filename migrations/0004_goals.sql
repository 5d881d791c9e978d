-- 0004: goals dispatched through the API, the active map, and an index for the audit log.

CREATE TABLE goals (
  id              INTEGER PRIMARY KEY,
  created_utc     TEXT    NOT NULL,
  author          TEXT    NOT NULL,
  spec            TEXT    NOT NULL,          -- JSON: the waypoints as requested
  state           TEXT    NOT NULL DEFAULT 'active'
                  CHECK (state IN ('active', 'arrived', 'failed', 'cancelled', 'stopped',
                                   'superseded')),
  finished_utc    TEXT,
  failure_code    TEXT    NOT NULL DEFAULT '',
  failure_message TEXT    NOT NULL DEFAULT ''
) STRICT;

-- The map version the chair navigates on (at most one row).
CREATE TABLE active_map (
  singleton  INTEGER PRIMARY KEY CHECK (singleton = 1),
  version_id INTEGER NOT NULL REFERENCES map_versions(id)
) STRICT;

CREATE INDEX audit_log_by_time ON audit_log (time_utc);
