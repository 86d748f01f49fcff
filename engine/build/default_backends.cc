// The real back ends of the generator, kept apart so that a binary injecting its own does not
// link the simulator or the feature chain.
#include "engine/build/build_generator.h"
#include "engine/dsp/features.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

class ExtractorFeaturizer : public RowFeaturizer {
 public:
  explicit ExtractorFeaturizer(const FeatureOptions& options) : extractor_(options) {}
  Status Compute(const std::vector<double>& accel_g, double sample_rate_hz, double shaft_speed_rpm,
                 const BearingGeometry& bearing, Features* out) override {
    return extractor_.Extract(accel_g.data(), accel_g.size(), sample_rate_hz, shaft_speed_rpm,
                              bearing, out);
  }

 private:
  FeatureExtractor extractor_;
};

}  // namespace

std::unique_ptr<RowFeaturizer> MakeFeatureExtractorFeaturizer(const FeatureOptions& options) {
  return std::make_unique<ExtractorFeaturizer>(options);
}

GeneratorOptions DefaultGeneratorOptions(const FeatureOptions& features) {
  GeneratorOptions o;
  o.simulate = [](const SimulationRequest& req, std::vector<double>* out) {
    return SimulateAcceleration(req, out);
  };
  o.featurizer = [features] { return MakeFeatureExtractorFeaturizer(features); };
  o.simulator_version = kSimulatorVersion;
  return o;
}

}  // namespace bdx
