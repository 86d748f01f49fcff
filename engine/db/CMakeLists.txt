# engine/db: the damage-index database (SQLite), the in-memory build, the matcher, and the
# build generator. bdx_db needs no simulator or DSP code; bdx_dbgen adds them.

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

add_library(bdx_db
  database.cc
  database_lifecycle.cc
  rows_checksum.cc
  migrations.cc
  range_table.cc
  build.cc
  matcher.cc
  sqlite_util.cc
  database_file.cc
  merge_shards.cc
  "${bdx_migrations_cc}")
target_link_libraries(bdx_db PUBLIC bdx_core SQLite::SQLite3 spdlog::spdlog)

bdx_add_test(db_unit_test
  SOURCES database_test.cc range_table_test.cc matcher_test.cc
  LIBS bdx_db
  LABELS unit)

if(BEARINGDX_BUILD_BENCH)
  add_executable(matcher_bench matcher_bench.cc)
  target_link_libraries(matcher_bench PRIVATE bdx_db benchmark::benchmark)
endif()

# The generator needs the simulator and the feature chain (added before engine/db).
if(NOT (TARGET bdx_dsp AND TARGET bdx_sim))
  message(STATUS "bdx_dbgen skipped: bdx_dsp or bdx_sim is not defined yet")
  return()
endif()
add_library(bdx_dbgen build_generator.cc default_backends.cc)
target_link_libraries(bdx_dbgen PUBLIC bdx_db bdx_dsp bdx_sim Threads::Threads)

bdx_add_test(db_generator_test
  SOURCES build_generator_test.cc
  LIBS bdx_dbgen
  LABELS unit)
