# diagctl: the command-line client. bdx_client holds everything but main() for the tests.
# Argument parsing shared by every diagctl command (and the simulate helper library).
add_library(bdx_command_line command_line.cc)
target_link_libraries(bdx_command_line PUBLIC bdx_core)

add_library(bdx_client
  json_writer.cc rpc_client.cc windowing.cc evaluation.cc synthetic_window.cc
  recording_diagnosis.cc health_command.cc diagnose_command.cc db_command.cc
  evaluate_command.cc bench_command.cc jobs_command.cc regenerate_flags.cc fidelity.cc
  fidelity_command.cc)
target_link_libraries(bdx_client PUBLIC bdx_command_line bdx_proto bdx_core bdx_io bdx_match bdx_dsp gRPC::grpc++)

# Calibration JSON → simulator options and noise (diagd's regeneration, diagctl simulate).
if(TARGET bdx_sim AND NOT TARGET bdx_calibration_json)
  add_library(bdx_calibration_json calibration_json.cc)
  target_link_libraries(bdx_calibration_json PUBLIC bdx_core bdx_sim protobuf::libprotobuf)
endif()

add_executable(diagctl diagctl_main.cc)
target_link_libraries(diagctl PRIVATE bdx_client)
# `diagctl simulate` is the simulator helper's library (client/simulate_command.{h,cc});
# dispatch to it when it is built.
if(NOT TARGET bdx_simulate_command AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/simulate_command.cc
   AND TARGET bdx_sim)
  add_library(bdx_simulate_command simulate_command.cc)
  target_link_libraries(bdx_simulate_command PUBLIC bdx_sim bdx_io bdx_core bdx_calibration_json
                                                     bdx_command_line)
endif()
if(TARGET bdx_simulate_command)
  target_link_libraries(diagctl PRIVATE bdx_simulate_command)
  target_compile_definitions(diagctl PRIVATE BDX_HAVE_SIMULATE_COMMAND=1)
endif()

bdx_add_test(client_test
  SOURCES command_line_test.cc json_writer_test.cc windowing_test.cc evaluation_test.cc
          fidelity_test.cc
  LIBS bdx_client LABELS unit)
# `diagctl calibrate`: the simulator calibration on a healthy recording (needs bdx_sim).
if(TARGET bdx_sim)
  add_library(bdx_calibrate_command calibrate_command.cc)
  target_link_libraries(bdx_calibrate_command PUBLIC bdx_client bdx_sim bdx_io bdx_core)
  target_link_libraries(diagctl PRIVATE bdx_calibrate_command)
  target_compile_definitions(diagctl PRIVATE BDX_HAVE_CALIBRATE_COMMAND=1)
endif()
