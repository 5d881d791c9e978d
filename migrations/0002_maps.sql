-- 0002: maps, their immutable versions, named destinations and zones.

CREATE TABLE maps (
  id          INTEGER PRIMARY KEY,
  name        TEXT    NOT NULL UNIQUE,
  created_utc TEXT    NOT NULL,            -- ISO 8601, UTC
  created_by  TEXT    NOT NULL
) STRICT;

-- A version is never changed once written (a trigger refuses it), except for its approval.
-- The grid is an 8-bit grey PNG whose pixel is the cell's int8 value as a byte: 0..100
-- occupancy in percent, 255 unknown. Row 0 of the image is the grid's row 0 (the bottom).
CREATE TABLE map_versions (
  id           INTEGER PRIMARY KEY,
  map_id       INTEGER NOT NULL REFERENCES maps(id) ON DELETE CASCADE,
  number       INTEGER NOT NULL,           -- 1, 2, ... within its map
  parent_id    INTEGER REFERENCES map_versions(id),
  source       TEXT    NOT NULL CHECK (source IN ('slam', 'import', 'edit')),
  author       TEXT    NOT NULL,
  note         TEXT    NOT NULL DEFAULT '',
  width        INTEGER NOT NULL CHECK (width > 0),
  height       INTEGER NOT NULL CHECK (height > 0),
  resolution   REAL    NOT NULL CHECK (resolution > 0),  -- m per cell
  origin_x     REAL    NOT NULL,            -- lower-left corner of cell (0, 0), map frame, m
  origin_y     REAL    NOT NULL,
  grid_png     BLOB    NOT NULL,
  created_utc  TEXT    NOT NULL,
  approved_utc TEXT,
  approved_by  TEXT,
  UNIQUE (map_id, number)
) STRICT;

CREATE TRIGGER map_versions_immutable
BEFORE UPDATE OF map_id, number, parent_id, source, author, note, width, height, resolution,
                 origin_x, origin_y, grid_png, created_utc ON map_versions
BEGIN
  SELECT RAISE(ABORT, 'map versions are immutable');
END;

CREATE TABLE destinations (
  id      INTEGER PRIMARY KEY,
  map_id  INTEGER NOT NULL REFERENCES maps(id) ON DELETE CASCADE,
  name    TEXT    NOT NULL,
  x       REAL    NOT NULL,                 -- map frame, m
  y       REAL    NOT NULL,
  yaw     REAL    NOT NULL,                 -- heading on arrival, rad
  UNIQUE (map_id, name)
) STRICT;

CREATE TABLE zones (
  id          INTEGER PRIMARY KEY,
  map_id      INTEGER NOT NULL REFERENCES maps(id) ON DELETE CASCADE,
  name        TEXT    NOT NULL,
  kind        TEXT    NOT NULL CHECK (kind IN ('keep_out', 'slow')),
  speed_limit REAL    NOT NULL DEFAULT 0 CHECK (speed_limit >= 0),  -- slow zones, m/s
  polygon     TEXT    NOT NULL              -- JSON [[x, y], ...], map frame, m
) STRICT;
