#include "engine/build/calibrated_spec.h"

#include <memory>
#include <vector>

#include "engine/sim/calibration_json.h"
#include "engine/sim/simulate.h"

namespace bdx {

Status ApplyCalibrationBackground(BuildSpec* spec) {
  SimulatorOptions unused;
  bool found = false;
  BDX_RETURN_IF_ERROR(SimulatorOptionsFromCalibration(spec->calibration_json, &unused, &found));
  if (spec->noise_g_rms == 0) {
    double noise = 0;
    bool has_noise = false;
    BDX_RETURN_IF_ERROR(CalibrationNoiseGRms(spec->calibration_json, &noise, &has_noise));
    if (has_noise) spec->noise_g_rms = noise;
  }
  // The background's colouring (fitted on the calibration's healthy recording), if any and if
  // there is a background to colour; the call checks the JSON's background in any case.
  std::vector<double> ar;
  double ar_rate = 0;
  bool has_ar = false;
  BDX_RETURN_IF_ERROR(CalibrationBackgroundAr(spec->calibration_json, &ar, &ar_rate, &has_ar));
  if (spec->noise_g_rms > 0) {
    BDX_RETURN_IF_ERROR(CalibrationBackgroundForRate(spec->calibration_json, spec->sample_rate_hz,
                                                     &spec->noise_ar));
  }
  return Status::Ok();
}

Status GeneratorOptionsForSpec(const BuildSpec& spec, const GeneratorOptions& base,
                               GeneratorOptions* out) {
  SimulatorOptions calibrated;
  bool found = false;
  BDX_RETURN_IF_ERROR(SimulatorOptionsFromCalibration(spec.calibration_json, &calibrated, &found));
  *out = base;
  if (found) {
    // One structure per bearing for every row and worker, as DefaultGeneratorOptions does.
    auto structures = std::make_shared<StructureCache>();
    out->simulate = [calibrated, structures](const SimulationRequest& req,
                                             std::vector<double>* accel_g) {
      return structures->Simulate(req, calibrated, accel_g);
    };
  }
  return Status::Ok();
}

}  // namespace bdx
