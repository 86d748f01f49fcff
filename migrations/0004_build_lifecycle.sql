-- bearingdx schema 4: a checksum of each complete build's rows, verified whenever a build is
-- loaded (a damaged row would otherwise be served: integrity_check sees only the file's
-- structure), and the description given when the build was requested.
-- Complete builds of older files are sealed by Database::Open right after this migration.
ALTER TABLE builds ADD COLUMN rows_checksum TEXT NOT NULL DEFAULT '';
ALTER TABLE builds ADD COLUMN description TEXT NOT NULL DEFAULT '';
