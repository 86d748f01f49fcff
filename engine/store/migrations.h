// The schema migrations compiled into the binary (migrations/NNNN_name.sql, embedded at build
// time by embed_migrations.cmake) and the code that applies them. Internal to engine/store.
#ifndef BEARINGDX_ENGINE_STORE_MIGRATIONS_H_
#define BEARINGDX_ENGINE_STORE_MIGRATIONS_H_

#include <string>
#include <vector>

#include "engine/core/status.h"

struct sqlite3;

namespace bdx::internal {

struct EmbeddedMigration {
  const char* name;  // file name without extension, e.g. "0001_core_schema"
  const char* sql;
};

// In file-name order. Defined in the generated migrations_embedded.cc.
const std::vector<EmbeddedMigration>& EmbeddedMigrations();

// Checks that the embedded names are numbered 1, 2, ... in order (a build defect otherwise:
// Internal).
Status CheckMigrationNumbering();

// Applies every migration numbered above the file's user_version, each in its own
// IMMEDIATE transaction that also sets user_version and records the migration in
// schema_migrations. `version` is updated as they commit.
Status ApplyMigrations(sqlite3* db, const std::string& path, int* version);

}  // namespace bdx::internal

#endif  // BEARINGDX_ENGINE_STORE_MIGRATIONS_H_
