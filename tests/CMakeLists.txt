# Cross-module tests (integration, physics verification, real data). Each area keeps its
# tests in its own fragment so that parallel work does not collide in one file. Every library
# and binary is defined before this folder, so the fragments need no guards.
if(NOT BEARINGDX_BUILD_TESTS)
  return()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/dsp.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/db.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/jobs.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/deploy.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/accuracy.cmake)

# The include layering of DESIGN §2 (engine ← cli ← server/offline; server never includes
# client/; no gRPC in the engine): tools/check-layering.py fails on any violation.
add_test(NAME layering COMMAND python3 "${CMAKE_SOURCE_DIR}/tools/check-layering.py"
                               "${CMAKE_SOURCE_DIR}")
set_tests_properties(layering PROPERTIES LABELS unit TIMEOUT 60)
# tools/impact_profile.py (README, "The gap in time") against a synthetic impact train of known
# decay, load zone and spread. NumPy and SciPy are Debian's (deploy/install-deps.sh): the
# system interpreter, not whichever python3 comes first on PATH.
find_program(BDX_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME impact_profile
         COMMAND "${BDX_SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/impact_profile_test.py"
                 "${CMAKE_SOURCE_DIR}")
set_tests_properties(impact_profile PROPERTIES LABELS unit TIMEOUT 120)
