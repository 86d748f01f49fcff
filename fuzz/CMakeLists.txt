# libFuzzer targets (clang only; the top-level CMakeLists.txt adds this folder only for clang).
# tools/fuzz.sh configures build-fuzz with -fsanitize=fuzzer-no-link,address,undefined for all
# code; here each target also links the libFuzzer driver. server/validation.cc is compiled in
# directly so that the targets do not pull gRPC.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  return()
endif()

function(bdx_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

bdx_add_fuzzer(fuzz_diagnose
  SOURCES fuzz_diagnose.cc ${CMAKE_SOURCE_DIR}/server/validation.cc LIBS bdx_dsp bdx_core)
bdx_add_fuzzer(fuzz_read_mat SOURCES fuzz_read_signal.cc LIBS bdx_io DEFINES BDX_FUZZ_READER=0)
bdx_add_fuzzer(fuzz_read_csv SOURCES fuzz_read_signal.cc LIBS bdx_io DEFINES BDX_FUZZ_READER=1)
bdx_add_fuzzer(fuzz_read_wav SOURCES fuzz_read_signal.cc LIBS bdx_io DEFINES BDX_FUZZ_READER=2)
bdx_add_fuzzer(fuzz_database SOURCES fuzz_database.cc LIBS bdx_match bdx_dsp)

# The seed corpora generator (an ordinary program).
add_executable(make_fuzz_seeds make_fuzz_seeds.cc)
target_link_libraries(make_fuzz_seeds PRIVATE bdx_match PkgConfig::MATIO PkgConfig::SNDFILE
                                               SQLite::SQLite3)
