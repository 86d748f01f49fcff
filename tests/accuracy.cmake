# Diagnosis accuracy on the real CWRU recordings (label realdata): the shipped default database
# with the in-process feature chain and matcher. The aggregation is diagctl's own
# (client/evaluation.cc and its two pure helpers), compiled in so that the test needs no gRPC.
if(TARGET bdx_io AND TARGET bdx_match AND TARGET bdx_dsp)
  get_filename_component(bdx_acc_repo_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
  bdx_add_test(accuracy_cwru_test
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/accuracy_cwru_test.cc ${CMAKE_CURRENT_LIST_DIR}/cwru_features.cc
            ${bdx_acc_repo_root}/client/evaluation.cc
            ${bdx_acc_repo_root}/cli/json_writer.cc
            ${bdx_acc_repo_root}/client/windowing.cc
    LIBS bdx_match bdx_dsp bdx_io
    LABELS realdata)
  if(TARGET accuracy_cwru_test)
    target_compile_definitions(accuracy_cwru_test PRIVATE BDX_SOURCE_DIR="${bdx_acc_repo_root}")
  endif()
endif()

# Every answer of the shipped database on the development recordings, against the recorded
# ones (tests/data/default_db_answers.tsv): refactorings must not change them.
if(TARGET bdx_io AND TARGET bdx_match AND TARGET bdx_dsp)
  bdx_add_test(answers_unchanged_test
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/answers_unchanged_test.cc
            ${CMAKE_CURRENT_LIST_DIR}/cwru_features.cc
            ${bdx_acc_repo_root}/client/windowing.cc
    LIBS bdx_match bdx_dsp bdx_io
    LABELS realdata)
  target_compile_definitions(answers_unchanged_test PRIVATE BDX_SOURCE_DIR="${bdx_acc_repo_root}")
endif()

# Sizing on held-out simulated windows against the shipped database (label accuracy): the
# estimator checked where the model is exact (tests/sizing_simulated_test.cc).
if(TARGET bdx_sim AND TARGET bdx_match)
  get_filename_component(bdx_size_repo_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
  bdx_add_test(sizing_simulated_test
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/sizing_simulated_test.cc
    LIBS bdx_match bdx_sim bdx_dsp
    LABELS accuracy)
  if(TARGET sizing_simulated_test)
    target_compile_definitions(sizing_simulated_test PRIVATE BDX_SOURCE_DIR="${bdx_size_repo_root}")
  endif()
endif()

# `diagctl fidelity` on the real CWRU recordings against the shipped database (label
# realdata): the report's structure and consistency, and its per-class summary printed.
if(TARGET diagctl)
  get_filename_component(bdx_fid_repo_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
  bdx_add_test(fidelity_realdata_test
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/fidelity_realdata_test.cc
    LABELS realdata)
  if(TARGET fidelity_realdata_test)
    add_dependencies(fidelity_realdata_test diagctl)
    target_compile_definitions(fidelity_realdata_test PRIVATE
      BDX_SOURCE_DIR="${bdx_fid_repo_root}" BDX_DIAGCTL_PATH="$<TARGET_FILE:diagctl>")
  endif()
endif()
