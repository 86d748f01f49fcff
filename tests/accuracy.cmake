# Diagnosis accuracy on the real CWRU recordings (label realdata): the shipped default database
# through the engine Diagnoser. The aggregation is diagctl's own (client/evaluation.cc and its
# two pure helpers), compiled in so that the test needs no gRPC.
bdx_add_test(accuracy_cwru_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/accuracy_cwru_test.cc ${CMAKE_CURRENT_LIST_DIR}/cwru_features.cc
          ${CMAKE_SOURCE_DIR}/client/evaluation.cc ${CMAKE_SOURCE_DIR}/cli/json_writer.cc
          ${CMAKE_SOURCE_DIR}/client/windowing.cc
  LIBS bdx_match bdx_dsp bdx_io
  LABELS realdata)
target_compile_definitions(accuracy_cwru_test PRIVATE BDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Every answer of the shipped database on the development recordings, against the recorded
# ones (tests/data/default_db_answers.tsv): refactorings must not change them.
bdx_add_test(answers_unchanged_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/answers_unchanged_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/cwru_features.cc ${CMAKE_SOURCE_DIR}/client/windowing.cc
  LIBS bdx_match bdx_dsp bdx_io
  LABELS realdata)
target_compile_definitions(answers_unchanged_test PRIVATE BDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The recordings brought to 48 kHz and 25.6 kHz keep their answers (the wideband path a 12 kHz
# window never takes): tests/resampled_recordings_test.cc.
bdx_add_test(resampled_recordings_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/resampled_recordings_test.cc
          ${CMAKE_CURRENT_LIST_DIR}/cwru_features.cc ${CMAKE_SOURCE_DIR}/client/windowing.cc
  LIBS bdx_match bdx_dsp bdx_io
  LABELS realdata)
target_compile_definitions(resampled_recordings_test PRIVATE BDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Sizing on held-out simulated windows against the shipped database (label accuracy): the
# estimator checked where the model is exact (tests/sizing_simulated_test.cc).
bdx_add_test(sizing_simulated_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sizing_simulated_test.cc
  LIBS bdx_match bdx_sim bdx_dsp
  LABELS accuracy)
target_compile_definitions(sizing_simulated_test PRIVATE BDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The outer pit's position as a database axis: two small real builds, a 3:00 pit sized from the
# rows of its own position (tests/outer_position_test.cc).
bdx_add_test(outer_position_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/outer_position_test.cc
  LIBS bdx_build bdx_match bdx_sim bdx_dsp bdx_store
  LABELS accuracy)

# `diagctl fidelity` on the real CWRU recordings against the shipped database (label
# realdata): the report's structure and consistency, and its per-class summary printed.
bdx_add_test(fidelity_realdata_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/fidelity_realdata_test.cc
  LABELS realdata)
add_dependencies(fidelity_realdata_test diagctl)
target_compile_definitions(fidelity_realdata_test PRIVATE
  BDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BDX_DIAGCTL_PATH="$<TARGET_FILE:diagctl>")
