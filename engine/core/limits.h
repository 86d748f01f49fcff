// The one source of the input limits every layer enforces: the server's window validation,
// the feature chain, the simulator, database builds and the protos' comments all quote these.
#ifndef BEARINGDX_ENGINE_CORE_LIMITS_H_
#define BEARINGDX_ENGINE_CORE_LIMITS_H_

namespace bdx::limits {

// Sample rate of a window or a simulated record, Hz. Below 1 kHz the fault band (kHz) is
// gone; 200 kHz is above any accelerometer front end we expect.
inline constexpr double kMinSampleRateHz = 1000;
inline constexpr double kMaxSampleRateHz = 200000;
// Shaft speed, rpm. Slower than 30 rpm gives too few shaft turns per window; 30,000 rpm is
// faster than any catalog ball bearing runs.
inline constexpr double kMinShaftSpeedRpm = 30;
inline constexpr double kMaxShaftSpeedRpm = 30000;
// Samples of one simulated record (duration × rate), e.g. 10 s at 200 kHz: bounds a
// database row's memory (output and feature buffers, ≈ 50 bytes a sample) and its time.
inline constexpr double kMaxSimulatedSamples = 2.0e6;
// Additive background of a simulated record, g RMS (SimulationRequest::noise_g_rms).
inline constexpr double kMaxNoiseGRms = 1000;

}  // namespace bdx::limits

#endif  // BEARINGDX_ENGINE_CORE_LIMITS_H_
