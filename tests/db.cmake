# Cross-module tests of engine/db: the generator with the real simulator and feature chain,
# and the default-database tool with the database it shipped.
if(TARGET bdx_dbgen)
  bdx_add_test(db_generator_integration_test
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/db_generator_integration_test.cc
    LIBS bdx_dbgen
    LABELS integration)
  bdx_add_test(db_make_default_db_test
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/db_make_default_db_test.cc
    LIBS bdx_db
    LABELS integration)
  if(TARGET db_make_default_db_test)
    add_dependencies(db_make_default_db_test bdx_make_default_db)
    get_filename_component(bdx_db_repo_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
    target_compile_definitions(db_make_default_db_test PRIVATE
      BDX_MAKE_DEFAULT_DB_BIN="$<TARGET_FILE:bdx_make_default_db>"
      BDX_SOURCE_DIR="${bdx_db_repo_root}")
  endif()
endif()
