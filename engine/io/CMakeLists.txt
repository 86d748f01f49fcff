# Readers and writers for recordings (.mat, .csv, .wav) and the CWRU manifest.
add_library(bdx_io
  file_util.cc
  signal_file.cc
  mat_reader.cc
  mat_structure.cc
  csv_reader.cc
  wav_reader.cc
  signal_writer.cc
  manifest.cc)
# zlib: to check compressed MAT variables before matio reads them (matio depends on it anyway).
find_package(ZLIB REQUIRED)
target_link_libraries(bdx_io PUBLIC bdx_core PRIVATE PkgConfig::MATIO PkgConfig::SNDFILE ZLIB::ZLIB)

bdx_add_test(io_test
  SOURCES mat_reader_test.cc mat_struct_test.cc csv_reader_test.cc wav_reader_test.cc signal_writer_test.cc
          manifest_test.cc file_util_test.cc
  LIBS bdx_io PkgConfig::MATIO PkgConfig::SNDFILE
  LABELS unit)
bdx_add_test(io_realdata_test
  SOURCES io_realdata_test.cc
  LIBS bdx_io
  LABELS realdata)

# tools/fetch-cwru.sh, offline: a file:// server checks the checksum and naming logic.
find_program(BDX_CURL curl)
find_program(BDX_SHA256SUM sha256sum)
if(BEARINGDX_BUILD_TESTS AND BDX_CURL AND BDX_SHA256SUM)
  add_test(NAME FetchCwru.VerifiesChecksumsOffline
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fetch_cwru_test.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/fetch-cwru.sh)
  set_tests_properties(FetchCwru.VerifiesChecksumsOffline PROPERTIES LABELS unit)
endif()
