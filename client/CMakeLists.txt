# diagctl: the command-line client of diagd. bdx_client holds everything but main() for the
# tests. `diagctl simulate` and `diagctl calibrate` run bdxtool's commands (offline/).
# Figures of a diagnosis's evidence, drawn with PLplot (pngcairo for PNG, svg for SVG).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(bdx_plot plot.cc plot_stream.cc)
target_link_libraries(bdx_plot PUBLIC bdx_core PRIVATE PkgConfig::PLPLOT)

add_library(bdx_client
  rpc_client.cc windowing.cc evaluation.cc synthetic_window.cc
  recording_diagnosis.cc answer_text.cc health_command.cc diagnose_command.cc db_command.cc
  evaluate_command.cc bench_command.cc jobs_command.cc bearing_command.cc fidelity.cc
  fidelity_command.cc recording_features.cc calibrate_faults_command.cc
  calibrate_clearance_command.cc calibration_inputs.cc evidence_plots.cc
  report.cc asset_command.cc)
target_link_libraries(bdx_client PUBLIC bdx_cli bdx_proto bdx_proto_convert bdx_core bdx_io bdx_match
                                        bdx_store bdx_dsp bdx_build bdx_plot gRPC::grpc++)

add_executable(diagctl diagctl_main.cc simulate_plot.cc)
target_link_libraries(diagctl PRIVATE bdx_client bdx_offline)

bdx_add_test(client_test
  SOURCES windowing_test.cc evaluation_test.cc fidelity_test.cc answer_text_test.cc
          calibrate_faults_command_test.cc
  LIBS bdx_client LABELS unit)
bdx_add_test(plot_test SOURCES plot_test.cc LIBS bdx_plot bdx_dsp LABELS unit)
