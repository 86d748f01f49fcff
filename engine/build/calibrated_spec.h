// A build spec with its calibration applied: the fitted background (noise level and AR
// colouring) the calibration JSON carries, and a simulate back end that runs the calibrated
// simulator parameters. One home for what the server's regeneration jobs and the offline
// build-shard command both do with a spec's calibration.
#ifndef BEARINGDX_ENGINE_BUILD_CALIBRATED_SPEC_H_
#define BEARINGDX_ENGINE_BUILD_CALIBRATED_SPEC_H_

#include "engine/build/build_generator.h"
#include "engine/build/build_spec.h"
#include "engine/core/status.h"

namespace bdx {

// Checks spec->calibration_json (InvalidArgument for one that is not a calibration, as
// SimulatorOptionsFromCalibration, engine/sim/calibration_json.h). A spec without noise (0)
// takes the calibration's fitted "noise_g_rms" when it has one, and a background with noise
// gets the calibration's AR colouring at the spec's rate (InvalidArgument when it was fitted
// at another rate).
Status ApplyCalibrationBackground(BuildSpec* spec);

// A spec with no background at all (no noise level given, none from a calibration) would
// build noiseless rows: deterministic healthy signatures whose envelope lines stand 10-30x
// over their floor, so that no real window ever looks healthy or matches. It gets instead a
// white background of kUncalibratedBackgroundRatio × the AC RMS of the bearing's simulated
// healthy record (first speed, the spec's rate, 1 s) — a stand-in until the user calibrates
// on a healthy recording of the machine (diagctl calibrate), which replaces it.
// *healthy_rms_g (may be null) gets that RMS; a spec with a background is left as it is.
inline constexpr double kUncalibratedBackgroundRatio = 10.0;
Status ApplyDefaultBackground(BuildSpec* spec, const BearingGeometry& bearing,
                              const SimulateFn& simulate, double* healthy_rms_g);

// `base` with its simulate back end running the simulator with the parameters of
// spec.calibration_json when it carries any (else `base` unchanged).
Status GeneratorOptionsForSpec(const BuildSpec& spec, const GeneratorOptions& base,
                               GeneratorOptions* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_CALIBRATED_SPEC_H_
