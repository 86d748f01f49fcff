# Regeneration-job integration tests (label integration): a real diagd on loopback runs
# database regeneration jobs with the real simulator on tiny grids.
bdx_add_process_test(jobs_integration_test
  SOURCES jobs_integration_test.cc
  LIBS SQLite::SQLite3
  LABELS integration)

bdx_add_test(jobs_calibrate_test
  SOURCES jobs_calibrate_realdata_test.cc
  LIBS bdx_service_test_support
  LABELS integration realdata)
target_compile_definitions(jobs_calibrate_test PRIVATE BDX_DIAGCTL_PATH="$<TARGET_FILE:diagctl>")
add_dependencies(jobs_calibrate_test diagctl)
