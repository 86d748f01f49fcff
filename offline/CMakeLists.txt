# bdxtool: the offline work (simulate, calibrate, build-shard, merge-shards), no server.
# bdx_offline holds the commands (diagctl also runs simulate and calibrate from it).
add_library(bdx_offline simulate_command.cc calibrate_command.cc build_commands.cc)
target_link_libraries(bdx_offline PUBLIC bdx_cli bdx_build bdx_sim bdx_io bdx_dsp bdx_core
                                         spdlog::spdlog)

add_executable(bdxtool bdxtool_main.cc)
target_link_libraries(bdxtool PRIVATE bdx_offline)
