# engine/store: the damage-index database on disk (SQLite: schema and migrations, builds and
# rows, jobs, lifecycle) and the immutable in-memory Build loaded from it. No DSP, no simulator.

# The migrations are compiled in, so the binaries work from any directory.
file(GLOB BDX_MIGRATION_FILES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/../../migrations/[0-9][0-9][0-9][0-9]_*.sql")
list(SORT BDX_MIGRATION_FILES)
string(REPLACE ";" "|" bdx_migration_arg "${BDX_MIGRATION_FILES}")
set(bdx_migrations_cc "${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cc")
add_custom_command(
  OUTPUT "${bdx_migrations_cc}"
  COMMAND "${CMAKE_COMMAND}" "-DOUT=${bdx_migrations_cc}" "-DFILES=${bdx_migration_arg}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake"
  DEPENDS ${BDX_MIGRATION_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake"
  COMMENT "Embedding migrations/*.sql"
  VERBATIM)

add_library(bdx_store
  database.cc
  database_bearings.cc
  database_builds.cc
  database_rows.cc
  database_jobs.cc
  database_assets.cc
  database_lifecycle.cc
  rows_checksum.cc
  migrations.cc
  build.cc
  sqlite_util.cc
  database_file.cc
  "${bdx_migrations_cc}")
target_link_libraries(bdx_store PUBLIC bdx_core SQLite::SQLite3 spdlog::spdlog)

bdx_add_test(store_test SOURCES database_test.cc database_bearings_test.cc database_assets_test.cc
             LIBS bdx_store LABELS unit)
