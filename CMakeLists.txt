cmake_minimum_required(VERSION 3.25)
project(bearingdx VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The one setting through which tests and benchmarks find the CWRU recordings (DESIGN §4).
# The environment variable BEARINGDX_CWRU_DIR overrides it when tests run.
set(BEARINGDX_CWRU_DIR "${CMAKE_SOURCE_DIR}/../shared/data/cwru" CACHE PATH
    "Folder with the CWRU .mat recordings and MANIFEST.tsv")
option(BEARINGDX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BEARINGDX_BUILD_BENCH "Build the benchmark binaries" ON)
option(BEARINGDX_SANITIZE "Build with ASan + UBSan" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(BEARINGDX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(NLopt REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED)
find_package(prometheus-cpp REQUIRED)

if(BEARINGDX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(BEARINGDX_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Every source path is included from the repository root: #include "engine/dsp/ar.h".
include_directories(${CMAKE_SOURCE_DIR})

# bdx_add_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
function(bdx_add_test name)
  if(NOT BEARINGDX_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # gtest_discover_tests splits list-valued properties: escape the separators of LABELS.
  string(REPLACE ";" "\\;" labels "${T_LABELS}")
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "BEARINGDX_CWRU_DIR=${BEARINGDX_CWRU_DIR}" LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(engine)
add_subdirectory(proto)
add_subdirectory(cli)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(offline)
add_subdirectory(bench)
add_subdirectory(tests)
# libFuzzer targets: only with clang (tools/fuzz.sh configures such a build).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND EXISTS ${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
