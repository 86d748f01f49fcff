# (filled in by the engine/sim work)
