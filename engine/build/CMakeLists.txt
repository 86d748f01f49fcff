# engine/build: simulator → feature chain → database rows (a build spec, its plan, the worker
# pool that runs it), and joining shards built apart.
add_library(bdx_build_spec build_spec.cc)
target_link_libraries(bdx_build_spec PUBLIC bdx_core PRIVATE bdx_sim)
add_library(bdx_build build_generator.cc build_plan.cc calibrated_spec.cc default_backends.cc merge_shards.cc
  reference_rows.cc clearance_fit.cc
  fault_calibration.cc)
target_link_libraries(bdx_build PUBLIC bdx_build_spec bdx_store bdx_dsp bdx_sim Threads::Threads)

bdx_add_test(build_test SOURCES build_generator_test.cc fault_calibration_test.cc clearance_fit_test.cc
             LIBS bdx_build
             LABELS unit)
