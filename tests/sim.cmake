# Simulator tests that cross module lines (engine/sim + engine/io through bdxtool simulate).
bdx_add_test(sim_simulate_command_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_simulate_command_test.cc
  LIBS bdx_offline LABELS unit)
