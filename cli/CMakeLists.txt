# cli: flag parsing, JSON output lines ("--flag value", "--flag=value", --help from a spec) and the flags several
# commands share (the build-spec flags of diagctl db regenerate and bdxtool build-shard). Used
# by every binary; no gRPC, no simulator.
add_library(bdx_cli command_line.cc bearing_flags.cc build_spec_flags.cc json_writer.cc)
target_link_libraries(bdx_cli PUBLIC bdx_core bdx_build_spec)

bdx_add_test(cli_test SOURCES bearing_flags_test.cc command_line_test.cc json_writer_test.cc LIBS bdx_cli
             LABELS unit)
