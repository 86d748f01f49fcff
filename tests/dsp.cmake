# Real-data checks of the enhancement chain (engine/dsp) on the CWRU recordings.
bdx_add_test(envelope_cwru_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/envelope_cwru_test.cc
  LIBS bdx_dsp bdx_io
  LABELS realdata)

# The tachometer-free speed search on every CWRU window (engine/dsp/speed_estimate.h).
bdx_add_test(speed_estimate_cwru_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/speed_estimate_cwru_test.cc
  LIBS bdx_dsp bdx_io
  LABELS realdata)
