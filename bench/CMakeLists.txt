# The benchmark binaries of the engine's hot paths (every library is defined before this folder).
# Run them with medians:  build/bench/sim_bench --benchmark_repetitions=5
#                         --benchmark_report_aggregates_only=true
#                         build/bench/chain_bench [--repeat N] [--file F --fs HZ]
# engine/match/matcher_bench sits beside the matcher; diagctl bench loads a running diagd.
if(NOT BEARINGDX_BUILD_BENCH)
  return()
endif()

# The enhancement chain per window: synthetic, every CWRU window (BEARINGDX_CWRU_DIR), 48 kHz.
add_executable(chain_bench chain_bench.cc)
target_link_libraries(chain_bench PRIVATE bdx_dsp bdx_io)
target_compile_definitions(chain_bench PRIVATE BDX_CWRU_DIR="${BEARINGDX_CWRU_DIR}")

# The simulator: a database row, model and structure creation, records at 12 and 48 kHz.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE bdx_sim bdx_io benchmark::benchmark)
target_compile_definitions(sim_bench PRIVATE BDX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# What recording an asset's history adds to each Diagnose: the queued append against an inline
# SQLite transaction.
add_executable(asset_history_bench asset_history_bench.cc)
target_link_libraries(asset_history_bench PRIVATE bdx_server)
