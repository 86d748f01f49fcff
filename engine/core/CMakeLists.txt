add_library(bdx_core status.cc bearing.cc location.cc)
target_link_libraries(bdx_core PUBLIC Threads::Threads)

bdx_add_test(core_test SOURCES bearing_test.cc LIBS bdx_core LABELS unit)
