# Real-data checks of the enhancement chain (engine/dsp) on the CWRU recordings.
bdx_add_test(envelope_cwru_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/envelope_cwru_test.cc
  LIBS bdx_dsp bdx_io
  LABELS realdata)
