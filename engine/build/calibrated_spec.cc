#include "engine/build/calibrated_spec.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "engine/core/limits.h"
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

Status ApplyDefaultBackground(BuildSpec* spec, const BearingGeometry& bearing,
                              const SimulateFn& simulate, double* healthy_rms_g) {
  if (spec->noise_g_rms > 0 || spec->shaft_speeds_rpm.empty()) return Status::Ok();
  SimulationRequest healthy;
  healthy.bearing = bearing;
  healthy.shaft_speed_rpm = spec->shaft_speeds_rpm.front();
  healthy.radial_load_n = spec->radial_load_n;
  healthy.duration_s = 1.0;
  healthy.sample_rate_hz = spec->sample_rate_hz;
  std::vector<double> accel_g;
  BDX_RETURN_IF_ERROR(simulate(healthy, &accel_g));
  if (accel_g.empty()) return Status::Internal("the healthy record for the background is empty");
  double mean = 0;
  for (double a : accel_g) mean += a;
  mean /= static_cast<double>(accel_g.size());
  double power = 0;
  for (double a : accel_g) power += (a - mean) * (a - mean);
  const double rms_g = std::sqrt(power / static_cast<double>(accel_g.size()));
  if (!(rms_g > 0) || !std::isfinite(rms_g)) {
    return Status::Internal("the simulated healthy record has no vibration to scale from");
  }
  if (healthy_rms_g != nullptr) *healthy_rms_g = rms_g;
  // Within what a simulation accepts (a 30,000-rpm model can rattle at ~100 g).
  spec->noise_g_rms = std::min(kUncalibratedBackgroundRatio * rms_g, limits::kMaxNoiseGRms);
  spec->noise_ar.clear();  // white: nothing measured to colour it with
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
