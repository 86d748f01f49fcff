# Cross-module tests (integration, physics verification, real data). Each area keeps its
# tests in its own fragment so that parallel work does not collide in one file.
include(${CMAKE_CURRENT_SOURCE_DIR}/dsp.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/db.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/jobs.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/deploy.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/accuracy.cmake OPTIONAL)
