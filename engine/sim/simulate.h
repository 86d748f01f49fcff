// The simulator's facade: one call from a request to a sampled housing acceleration.
// Contract shared with diagctl simulate, the database builder and the regeneration jobs;
// the detailed model (geometry, FE ring, contacts, integrator) lives beside it.
#ifndef BEARINGDX_ENGINE_SIM_SIMULATE_H_
#define BEARINGDX_ENGINE_SIM_SIMULATE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/status.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

// The simulator's model and numerics version, recorded with every build it produces; bump it
// with any change that alters its output for the same request.
// 0.2: default step from mode_steps 6 and max_step_s 5 µs (was 10 and 4 µs), incremental
// shaft/cage trigonometry, reciprocal masses.
inline constexpr char kSimulatorVersion[] = "bdx_sim/0.2";

// One local defect (paper §4).
struct DefectSpec {
  Location location = Location::kOuterRace;  // kInnerRace, kOuterRace or kBall
  double width_mm = 0.1778;                  // l, along the rolling direction
  double depth_mm = 0.2794;                  // h
  // w, across the rolling direction, mm: used by the 2-D pit
  // (SimulatorOptions::pit_contact_ellipse); 0 = width_mm (a round EDM hole, as CWRU's).
  double across_mm = 0;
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
// The same with an explicit (e.g. calibrated) parameter set. Both build the bearing's
// structure (ring FE and its reduction, ≈ 10 ms) for this one call; callers simulating many
// requests of one bearing build it once instead (below).
Status SimulateAcceleration(const SimulationRequest& request, const SimulatorOptions& options,
                            std::vector<double>* accel_g);

// The request-independent part of the model: geometry, material, masses, Hertz contacts and
// the reduced ring FE (engine/sim/bearing_structure.h). Immutable once built.
class BearingStructure;

// Builds the structure of `bearing` under `options`, once for any number of requests.
Status CreateBearingStructure(const BearingGeometry& bearing, const SimulatorOptions& options,
                              std::shared_ptr<const BearingStructure>* out);
// Simulates `request` (whose bearing must have the structure's geometry) with the
// structure's options: bit-identical to SimulateAcceleration(request, options, accel_g).
// Thread-safe: any number of threads may share one structure; each call builds its own
// condition and state, and takes no lock.
Status SimulateAcceleration(const std::shared_ptr<const BearingStructure>& structure,
                            const SimulationRequest& request, std::vector<double>* accel_g);

// Structures by (geometry, options), built on first use and then shared: the database
// builder's simulate back end, so that a build's rows and workers reuse one structure per
// bearing. Thread-safe (a mutex held only to find or build a structure, once per call, never
// while simulating). Keeps the `capacity` most recently used structures.
class StructureCache {
 public:
  explicit StructureCache(size_t capacity = 8) : capacity_(capacity < 1 ? 1 : capacity) {}
  StructureCache(const StructureCache&) = delete;
  StructureCache& operator=(const StructureCache&) = delete;

  Status Get(const BearingGeometry& bearing, const SimulatorOptions& options,
             std::shared_ptr<const BearingStructure>* out);
  Status Simulate(const SimulationRequest& request, const SimulatorOptions& options,
                  std::vector<double>* accel_g);
  // Structures built so far (misses), for tests and logs.
  int64_t structures_built() const;

 private:
  struct Entry {
    BearingGeometry bearing;
    SimulatorOptions options;
    std::shared_ptr<const BearingStructure> structure;
  };
  const size_t capacity_;
  mutable std::mutex mu_;
  std::vector<Entry> entries_;  // most recently used last
  int64_t built_ = 0;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_SIMULATE_H_
