# Cross-module tests of engine/build: the generator with the real simulator and feature chain,
# bdxtool's offline build commands and the database they shipped.
bdx_add_test(db_generator_integration_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/db_generator_integration_test.cc
  LIBS bdx_build bdx_match
  LABELS integration)
# bdxtool build-shard / merge-shards, and the database they shipped (deploy/default.db).
bdx_add_test(db_build_shard_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/db_build_shard_test.cc
  LIBS bdx_match
  LABELS integration)
add_dependencies(db_build_shard_test bdxtool)
target_compile_definitions(db_build_shard_test PRIVATE
  BDX_BDXTOOL_PATH="$<TARGET_FILE:bdxtool>" BDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
