# The engine: no gRPC in here. One static library per stage, each owned by its folder, in
# dependency order: core ← dsp, io, sim ← store ← match; build needs store, dsp and sim.
add_subdirectory(core)
add_subdirectory(dsp)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(store)
add_subdirectory(match)
add_subdirectory(build)
