# Service integration tests (label integration): a real diagd on loopback against a database
# built through the database API, driven by C++ gRPC stubs, by diagctl, and by a Python
# grpcio client.

# The test database: the real generator + FeatureExtractor, fed by a fast synthetic model.
add_library(bdx_service_test_support STATIC service_test_db.cc service_process.cc)
target_link_libraries(bdx_service_test_support PUBLIC bdx_build bdx_core bdx_proto gRPC::grpc++)

# grpc.reflection.v1alpha (list_services subset) for the test client only.
bdx_generate_proto(bdx_service_reflection_srcs
  ROOT "${CMAKE_CURRENT_SOURCE_DIR}" OUT "${CMAKE_CURRENT_BINARY_DIR}/gen"
  PROTOS service_reflection.proto)
add_library(bdx_service_reflection_proto STATIC ${bdx_service_reflection_srcs})
target_compile_options(bdx_service_reflection_proto PRIVATE -w)
target_include_directories(bdx_service_reflection_proto PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/gen")
target_link_libraries(bdx_service_reflection_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# A test that drives real diagd/diagctl processes: BDX_DIAGD_PATH and BDX_DIAGCTL_PATH name
# them (and BDX_DEPLOY_DIR the deploy folder), and they are built first.
function(bdx_add_process_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  bdx_add_test(${name} SOURCES ${T_SOURCES} LIBS bdx_service_test_support bdx_proto ${T_LIBS}
               LABELS ${T_LABELS})
  target_compile_definitions(${name} PRIVATE
    BDX_DIAGD_PATH="$<TARGET_FILE:diagd>" BDX_DIAGCTL_PATH="$<TARGET_FILE:diagctl>"
    BDX_DEPLOY_DIR="${CMAKE_SOURCE_DIR}/deploy")
  add_dependencies(${name} diagd diagctl)
endfunction()

bdx_add_process_test(service_integration_test
  SOURCES service_integration_test.cc
  LIBS bdx_service_reflection_proto
  LABELS integration)
bdx_add_process_test(service_startup_test
  SOURCES service_startup_test.cc
  LIBS bdx_service_reflection_proto
  LABELS integration)

# The database's lifecycle (activate, delete, checksums, read-only replicas, disk full).
bdx_add_process_test(lifecycle_integration_test
  SOURCES lifecycle_integration_test.cc
  LIBS SQLite::SQLite3
  LABELS integration)

# Security and denial-of-service hardening, against a real diagd.
bdx_add_process_test(hardening_integration_test
  SOURCES hardening_integration_test.cc
  LABELS integration)

# The metrics operators alert on, scraped from a real diagd's --metrics-listen.
bdx_add_process_test(metrics_integration_test
  SOURCES metrics_integration_test.cc
  LIBS bdx_client
  LABELS integration)

# Per-asset healthy baselines and history (issue 14 item 6): the shipped database, CWRU data.
bdx_add_process_test(asset_integration_test
  SOURCES asset_integration_test.cc
  LIBS bdx_io
  LABELS integration)

# ---- Python grpcio client -------------------------------------------------------------------
add_executable(service_make_test_db service_make_test_db.cc)
target_link_libraries(service_make_test_db PRIVATE bdx_service_test_support)

find_program(BDX_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# Under CI (CI=true) a missing Python client is an error, not a skipped test.
if("$ENV{CI}" STREQUAL "true")
  set(bdx_py_missing FATAL_ERROR)
else()
  set(bdx_py_missing STATUS)
endif()
if(NOT BDX_SYSTEM_PYTHON OR NOT BDX_GRPC_PYTHON_PLUGIN)
  message(${bdx_py_missing} "Python service test skipped: /usr/bin/python3 or grpc_python_plugin missing")
  return()
endif()
execute_process(COMMAND ${BDX_SYSTEM_PYTHON} -c "import grpc, google.protobuf"
                RESULT_VARIABLE bdx_py_grpc_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT bdx_py_grpc_rc EQUAL 0)
  message(${bdx_py_missing} "Python service test skipped: python3-grpcio / python3-protobuf missing")
  return()
endif()

# Test-only Python stubs: health and reflection under their own module names (a generated
# grpc/ package would shadow grpcio).
set(bdx_py_test_stubs "${CMAKE_CURRENT_BINARY_DIR}/python_test")
bdx_generate_proto(unused_health ROOT "${CMAKE_SOURCE_DIR}/proto/grpc/health/v1"
  PYTHON_OUT "${bdx_py_test_stubs}" PY_TARGET bdx_py_health_stubs PROTOS health.proto)
bdx_generate_proto(unused_refl ROOT "${CMAKE_CURRENT_SOURCE_DIR}"
  PYTHON_OUT "${bdx_py_test_stubs}" PY_TARGET bdx_py_reflection_stubs
  PROTOS service_reflection.proto)

set(bdx_py_db "${CMAKE_CURRENT_BINARY_DIR}/service_python_test.db")
add_test(NAME service_python_make_db COMMAND service_make_test_db "${bdx_py_db}")
set_tests_properties(service_python_make_db PROPERTIES
  FIXTURES_SETUP bdx_service_python_db LABELS integration)
add_test(NAME service_python_client
  COMMAND ${BDX_SYSTEM_PYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/python/service_client_test.py"
          --diagd "$<TARGET_FILE:diagd>" --db "${bdx_py_db}"
          --stubs "${BDX_PYTHON_STUBS_DIR}" --test-stubs "${bdx_py_test_stubs}"
          --work-dir "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(service_python_client PROPERTIES
  FIXTURES_REQUIRED bdx_service_python_db LABELS integration TIMEOUT 300)


# DiagnoseRequest.include_evidence and diagctl diagnose --plot, against a real diagd.
bdx_add_process_test(evidence_integration_test
  SOURCES evidence_integration_test.cc
  LABELS integration)

# diagctl evaluate --report and a figure rendered by headless Chromium (required when CI=true).
find_package(ZLIB REQUIRED)
bdx_add_process_test(report_render_test
  SOURCES report_render_test.cc png_pixels.cc
  LIBS ZLIB::ZLIB
  LABELS integration)

# Issue 14's walk-through: a bearing added over gRPC, built, and located from CSV and from a
# MATLAB struct, while the 6205-2RS build keeps answering.
bdx_add_process_test(any_bearing_integration_test
  SOURCES any_bearing_integration_test.cc
  LIBS bdx_io PkgConfig::MATIO
  LABELS integration)
