# The engine: no gRPC in here. One static library per concern, each owned by its folder.
add_subdirectory(core)
add_subdirectory(dsp)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(db)
