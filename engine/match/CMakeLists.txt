# engine/match: nearest-signature matching and its decision policy over a loaded Build, and
# the Diagnoser (window → features → answer) that the server, evaluator and tests call.
add_library(bdx_match matcher.cc match_decision.cc model_scatter.cc diagnoser.cc baseline_rule.cc)
target_link_libraries(bdx_match PUBLIC bdx_store bdx_dsp bdx_core)

bdx_add_test(match_test SOURCES matcher_test.cc model_scatter_test.cc diagnoser_test.cc baseline_rule_test.cc LIBS bdx_match LABELS unit)

if(BEARINGDX_BUILD_BENCH)
  add_executable(matcher_bench matcher_bench.cc)
  target_link_libraries(matcher_bench PRIVATE bdx_match benchmark::benchmark)
endif()
