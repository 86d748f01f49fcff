// The simulator's facade: one call from a request to a sampled housing acceleration.
// Contract shared with diagctl simulate, the database builder and the regeneration jobs;
// the detailed model (geometry, FE ring, contacts, integrator) lives beside it.
#ifndef BEARINGDX_ENGINE_SIM_SIMULATE_H_
#define BEARINGDX_ENGINE_SIM_SIMULATE_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/status.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

// The simulator's model and numerics version, recorded with every build it produces; bump it
// with any change that alters its output for the same request.
inline constexpr char kSimulatorVersion[] = "bdx_sim/0.1";

// One local defect (paper §4).
struct DefectSpec {
  Location location = Location::kOuterRace;  // kInnerRace, kOuterRace or kBall
  double width_mm = 0.1778;                  // l, along the rolling direction
  double depth_mm = 0.2794;                  // h
  double angle_deg = 0;  // outer: fixed position from the load direction (0 = load centre,
                         // i.e. 6:00 under gravity); inner/ball: initial phase
                         // (inner: position at t = 0 from the load centre; ball: spin
                         // angle of the pit on ball 0, 0 = facing the outer race)
};

struct SimulationRequest {
  BearingGeometry bearing;  // from FindBearing or user-defined
  double shaft_speed_rpm = 1797;
  double radial_load_n = 0;         // extra radial load on the shaft, N (gravity always acts)
  std::vector<DefectSpec> defects;  // empty: healthy bearing
  double duration_s = 1.0;          // recorded length after the start-up transient is discarded
  double sample_rate_hz = 12000;    // output rate after anti-alias decimation
  // Additive background (the machine's vibration the model does not carry, plus sensor
  // noise), g RMS: white, or coloured by noise_ar.
  double noise_g_rms = 0;
  // AR coefficients a_1 … a_p of the background at sample_rate_hz (engine/sim/background.h;
  // diagctl calibrate fits them on the healthy recording); must be stable. Empty: white.
  std::vector<double> noise_ar;
  uint64_t seed = 1;  // noise seed; same request + seed → bit-identical output
  // Polled every few hundred integration steps (empty: never); when it returns true the run
  // stops with Cancelled, so that a cancelled job or a shutdown does not wait for a record.
  std::function<bool()> cancelled;
  bool IsValid(std::string* error) const;
};

// Runs the rigid-flexible coupling model (default parameters, or a calibrated set given by
// the detailed API) and writes the sensor acceleration in g, sample_rate_hz · duration_s
// samples.
Status SimulateAcceleration(const SimulationRequest& request, std::vector<double>* accel_g);
// The same with an explicit (e.g. calibrated) parameter set; the model itself is in
// engine/sim/bearing_model.h for callers that reuse one model across threads.
Status SimulateAcceleration(const SimulationRequest& request, const SimulatorOptions& options,
                            std::vector<double>* accel_g);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_SIMULATE_H_
