# (filled in by the engine/db work)
