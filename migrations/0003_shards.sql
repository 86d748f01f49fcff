-- Sharded builds (bdxtool build-shard / merge-shards). A shard build holds the grid points
-- whose grid_index ≡ shard_index (mod shard_count) of one build spec; shards are merged into
-- one whole build and are never served themselves. A whole build is shard 0 of 1.
ALTER TABLE builds ADD COLUMN shard_count INTEGER NOT NULL DEFAULT 1 CHECK (shard_count >= 1);
ALTER TABLE builds ADD COLUMN shard_index INTEGER NOT NULL DEFAULT 0
  CHECK (shard_index >= 0 AND shard_index < shard_count);

CREATE TRIGGER shard_builds_are_never_active
BEFORE UPDATE OF active ON builds
WHEN NEW.active = 1 AND NEW.shard_count > 1
BEGIN
  SELECT RAISE(ABORT, 'a shard build cannot be active; merge the shards into a whole build');
END;
