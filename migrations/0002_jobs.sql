-- bearingdx schema 2: regeneration jobs, persisted so that they survive a restart.
CREATE TABLE jobs (
  id             INTEGER PRIMARY KEY,
  spec_json      TEXT NOT NULL,
  state          TEXT NOT NULL DEFAULT 'queued'
                 CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  progress_done  INTEGER NOT NULL DEFAULT 0 CHECK (progress_done >= 0),
  progress_total INTEGER NOT NULL DEFAULT 0 CHECK (progress_total >= 0),
  error          TEXT NOT NULL DEFAULT '',
  build_id       INTEGER REFERENCES builds(id),
  created_utc    TEXT NOT NULL,
  updated_utc    TEXT NOT NULL
);
CREATE INDEX jobs_by_state ON jobs (state);
