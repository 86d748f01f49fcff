#include "tests/service_test_db.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "engine/store/database.h"

namespace bdx::testing {

Status SyntheticSimulate(const SimulationRequest& request, std::vector<double>* accel_g) {
  const size_t n = static_cast<size_t>(std::llround(request.duration_s * request.sample_rate_hz));
  accel_g->assign(n, 0.0);
  std::mt19937_64 rng(request.seed);
  std::normal_distribution<double> noise(0.0, 0.03);
  const FaultFrequencies f = ComputeFaultFrequencies(request.bearing, request.shaft_speed_rpm);
  const double fs = request.sample_rate_hz;
  for (size_t i = 0; i < n; ++i) (*accel_g)[i] = noise(rng);
  for (const DefectSpec& d : request.defects) {
    double rate_hz = f.bpfo_hz;
    if (d.location == Location::kInnerRace) rate_hz = f.bpfi_hz;
    if (d.location == Location::kBall) rate_hz = 2 * f.bsf_hz;
    const double peak_g = 0.2 + 2.0 * d.width_mm;
    const double period_s = 1.0 / rate_hz;
    for (size_t i = 0; i < n; ++i) {
      const double t = i / fs;
      const double since = std::fmod(t, period_s);
      double a = peak_g * std::exp(-since / 0.0008) * std::sin(2 * std::numbers::pi * 3000 * since);
      if (d.location == Location::kInnerRace) {
        a *= 0.6 + 0.4 * std::cos(2 * std::numbers::pi * f.shaft_hz * t);  // load-zone passage
      }
      (*accel_g)[i] += a;
    }
  }
  for (double& v : *accel_g) v = static_cast<double>(static_cast<float>(v));
  return Status::Ok();
}

BuildSpec TestBuildSpec(const std::string& version) {
  BuildSpec spec;
  spec.bearing = "6205-2RS";
  spec.widths.start_mm = 0.1;
  spec.widths.stop_mm = 0.5;
  spec.widths.step_mm = 0.2;
  spec.shaft_speeds_rpm = {1797};
  spec.duration_s = 0.5;
  spec.sample_rate_hz = 12000;
  spec.healthy_rows = 2;
  spec.seed = 7;
  spec.version = version;
  return spec;
}

Status MakeTestDatabase(const std::string& path, const std::string& version) {
  std::unique_ptr<Database> db;
  BDX_RETURN_IF_ERROR(Database::Open(path, DatabaseOptions{}, &db));
  // The real FeatureExtractor featurizer, with the synthetic model in place of the simulator.
  GeneratorOptions options = DefaultGeneratorOptions();
  options.threads = 2;
  options.simulate = SyntheticSimulate;
  options.simulator_version = "service-test-synthetic/1";
  GenerateResult result;
  return GenerateBuild(db.get(), TestBuildSpec(version), options, &result);
}

}  // namespace bdx::testing
