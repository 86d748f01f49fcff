-- bearingdx schema 1: bearings, builds, their range-code tables, operating conditions and rows.
-- Applied by Database::Open in one transaction; the version lives in PRAGMA user_version.

CREATE TABLE schema_migrations (
  version     INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,
  applied_utc TEXT NOT NULL
);

-- One row per bearing designation (a custom geometry needs its own designation).
CREATE TABLE bearings (
  id                  INTEGER PRIMARY KEY,
  designation         TEXT NOT NULL UNIQUE COLLATE NOCASE CHECK (length(designation) > 0),
  num_balls           INTEGER NOT NULL CHECK (num_balls > 0),
  ball_diameter_mm    REAL NOT NULL CHECK (ball_diameter_mm > 0),
  pitch_diameter_mm   REAL NOT NULL CHECK (pitch_diameter_mm > ball_diameter_mm),
  contact_angle_rad   REAL NOT NULL,
  bore_mm             REAL NOT NULL CHECK (bore_mm > 0),
  outside_diameter_mm REAL NOT NULL CHECK (outside_diameter_mm > bore_mm),
  width_mm            REAL NOT NULL CHECK (width_mm > 0)
);

-- A build is one complete damage-index database. Only a complete build may be active, and a
-- bearing has at most one active build (partial unique index below).
CREATE TABLE builds (
  id                    INTEGER PRIMARY KEY,
  version               TEXT NOT NULL UNIQUE CHECK (length(version) > 0),
  bearing_id            INTEGER NOT NULL REFERENCES bearings(id),
  simulator_version     TEXT NOT NULL,
  simulator_params_json TEXT NOT NULL DEFAULT '{}',
  calibration_json      TEXT NOT NULL DEFAULT '{}',
  spec_json             TEXT NOT NULL DEFAULT '{}',
  created_utc           TEXT NOT NULL,
  updated_utc           TEXT NOT NULL,
  state                 TEXT NOT NULL DEFAULT 'building'
                        CHECK (state IN ('building', 'complete', 'failed', 'cancelled')),
  active                INTEGER NOT NULL DEFAULT 0 CHECK (active IN (0, 1)),
  error                 TEXT NOT NULL DEFAULT '',
  CHECK (active = 0 OR state = 'complete')
);
CREATE UNIQUE INDEX builds_one_active_per_bearing ON builds (bearing_id) WHERE active = 1;

-- Defect-range codes of a build (paper §6.3). Code 0 is healthy (lower = upper = 0); a defect
-- code covers [lower_mm, upper_mm), or [lower_mm, upper_mm] when upper_inclusive = 1.
CREATE TABLE range_codes (
  build_id        INTEGER NOT NULL REFERENCES builds(id) ON DELETE CASCADE,
  code            INTEGER NOT NULL CHECK (code >= 0),
  lower_mm        REAL NOT NULL CHECK (lower_mm >= 0),
  upper_mm        REAL NOT NULL CHECK (upper_mm >= lower_mm),
  upper_inclusive INTEGER NOT NULL DEFAULT 0 CHECK (upper_inclusive IN (0, 1)),
  PRIMARY KEY (build_id, code)
);

CREATE TABLE operating_conditions (
  id              INTEGER PRIMARY KEY,
  build_id        INTEGER NOT NULL REFERENCES builds(id) ON DELETE CASCADE,
  shaft_speed_rpm REAL NOT NULL CHECK (shaft_speed_rpm > 0),
  radial_load_n   REAL NOT NULL DEFAULT 0 CHECK (radial_load_n >= 0),
  UNIQUE (build_id, shaft_speed_rpm, radial_load_n)
);

-- One simulated point: its defect and its features (six indices, six envelope ratios).
-- grid_index is the point's place in the generator's task list, so a resumed build knows
-- which points are already committed.
CREATE TABLE rows (
  id                 INTEGER PRIMARY KEY,
  condition_id       INTEGER NOT NULL REFERENCES operating_conditions(id) ON DELETE CASCADE,
  grid_index         INTEGER NOT NULL CHECK (grid_index >= 0),
  location           TEXT NOT NULL CHECK (location IN ('none', 'inner', 'outer', 'ball')),
  width_mm           REAL NOT NULL CHECK (width_mm >= 0),
  depth_mm           REAL NOT NULL CHECK (depth_mm >= 0),
  range_code         INTEGER NOT NULL CHECK (range_code >= 0),
  seed               INTEGER NOT NULL,
  impulse_factor     REAL NOT NULL,
  margin_factor      REAL NOT NULL,
  mean_frequency     REAL NOT NULL,
  spectral_skewness  REAL NOT NULL,
  spectral_kurtosis  REAL NOT NULL,
  rms_ratio          REAL NOT NULL,
  env_bpfo           REAL NOT NULL,
  env_bpfi           REAL NOT NULL,
  env_bpfi_sidebands REAL NOT NULL,
  env_bsf2           REAL NOT NULL,
  env_ftf            REAL NOT NULL,
  env_shaft          REAL NOT NULL,
  UNIQUE (condition_id, grid_index),
  CHECK ((location = 'none') = (range_code = 0))
);

-- Rows can only be added to a build that is still being built.
CREATE TRIGGER rows_only_into_building_builds
BEFORE INSERT ON rows
WHEN (SELECT b.state FROM builds b JOIN operating_conditions c ON c.build_id = b.id
      WHERE c.id = NEW.condition_id) IS NOT 'building'
BEGIN
  SELECT RAISE(ABORT, 'rows can only be added to a build in state building');
END;
