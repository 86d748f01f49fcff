# Benchmarks live beside their modules (engine/dsp, engine/sim) and in diagctl bench.
