-- bearingdx assets: per-machine healthy baselines (engine/core/asset_baseline.h) and the
-- history of each asset's diagnoses (the newest Database::kAssetHistoryKeep per asset are kept;
-- older ones are pruned in the transaction that appends).
CREATE TABLE assets (
  id                      TEXT PRIMARY KEY,
  bearing                 TEXT NOT NULL,
  database_version        TEXT NOT NULL,
  sample_rate_hz          REAL NOT NULL CHECK (sample_rate_hz > 0),
  shaft_speed_rpm         REAL NOT NULL CHECK (shaft_speed_rpm > 0),
  window_s                REAL NOT NULL CHECK (window_s > 0),
  windows                 INTEGER NOT NULL CHECK (windows > 0),
  -- baseline windows the global thresholds answer with a defect
  flagged_windows         INTEGER NOT NULL DEFAULT 0 CHECK (flagged_windows >= 0),
  -- a_1 ... a_p at the analysis rate, space-separated, each exact (%.17g)
  ar_coefficients         TEXT NOT NULL,
  detection_kurtosis      REAL NOT NULL,
  envelope_line_min_ratio REAL NOT NULL,
  created_utc             TEXT NOT NULL
);
-- One row per asset and feature (engine/core/asset_baseline.h, BaselineFeatureNames).
CREATE TABLE asset_features (
  asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
  feature  TEXT NOT NULL,
  median   REAL NOT NULL,
  mad      REAL NOT NULL,
  p99      REAL NOT NULL,
  PRIMARY KEY (asset_id, feature)
);
CREATE TABLE asset_history (
  id               INTEGER PRIMARY KEY,
  asset_id         TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
  time_utc         TEXT NOT NULL,
  location         TEXT NOT NULL CHECK (location IN ('none', 'inner', 'outer', 'ball')),
  range_code       INTEGER NOT NULL,
  width_mm         REAL NOT NULL,
  confidence       REAL NOT NULL,
  rms_g            REAL NOT NULL,
  database_version TEXT NOT NULL
);
CREATE INDEX asset_history_by_asset ON asset_history (asset_id, id);
