# (filled in by the engine/io work)
