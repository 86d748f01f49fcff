# (filled in by the engine/dsp work)
