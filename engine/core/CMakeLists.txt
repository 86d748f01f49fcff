# Status, bearing geometry and kinematics, and the value types every layer shares.
add_library(bdx_core status.cc bearing.cc location.cc signature.cc range_table.cc
                     asset_baseline.cc)
target_link_libraries(bdx_core PUBLIC Threads::Threads)

bdx_add_test(core_test SOURCES bearing_test.cc range_table_test.cc LIBS bdx_core LABELS unit)
