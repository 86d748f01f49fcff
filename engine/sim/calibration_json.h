// Reading a calibration JSON (`diagctl calibrate --out`, kind "bdx_calibration/1"): the
// simulator parameters it carries and its fitted measurement noise. Shared by diagd's
// regeneration and `diagctl simulate --calibration`.
#ifndef BEARINGDX_ENGINE_SIM_CALIBRATION_JSON_H_
#define BEARINGDX_ENGINE_SIM_CALIBRATION_JSON_H_

#include <string>
#include <utility>
#include <vector>

#include "engine/core/status.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

// The simulator parameters of the "simulator" object (rayleigh_alpha_1_s, rayleigh_beta_s,
// support_radial_stiffness_n_m, support_tangential_stiffness_n_m, sensor_mount_hz,
// sensor_mount_damping_ratio; and the model options cage_slip_jitter, cage_slip_correlation_s,
// diametral_clearance_um, axial_preload_n, and the boolean pit_contact_ellipse;
// machine_radial_load_n and contact_damping_n_s_m, which the reference-fault calibration
// fits), applied over *out.
// *found is false when there is none (e.g. "{}"). InvalidArgument for text that is not a JSON
// object, an unknown key or a value that is not a positive number.
Status SimulatorOptionsFromCalibration(const std::string& json, SimulatorOptions* out, bool* found);

// The fitted "noise_g_rms" (g RMS, on the healthy recording). *found is false when there is
// none. InvalidArgument for text that is not a JSON object or a negative / non-finite value.
Status CalibrationNoiseGRms(const std::string& json, double* noise_g_rms, bool* found);

// The fitted background model, "background": {"model": "ar", "sample_rate_hz": FS,
// "ar_coefficients": [a_1, …, a_p], …} (engine/sim/background.h): the AR colouring of the
// noise_g_rms background at FS. *found is false when there is none (a white-noise calibration,
// kind bdx_calibration/1). InvalidArgument for another model, a missing or non-positive rate,
// or coefficients that are not numbers or not a stable filter.
Status CalibrationBackgroundAr(const std::string& json, std::vector<double>* ar,
                               double* sample_rate_hz, bool* found);

// The background for a simulation at sample_rate_hz: *ar from the calibration (empty when it
// has none). InvalidArgument when its model was fitted at another rate (an AR model holds for
// its own rate only).
Status CalibrationBackgroundForRate(const std::string& json, double sample_rate_hz,
                                    std::vector<double>* ar);

// `base` (a calibration JSON object) with `simulator` values set in its "simulator" object
// (added or replaced) and the fields of `fields` (a JSON object) set at the top level: how a
// later fit extends the calibration it started from. InvalidArgument when either is not a
// JSON object; the result is checked as SimulatorOptionsFromCalibration reads it.
Status ExtendCalibration(const std::string& base,
                         const std::vector<std::pair<std::string, double>>& simulator,
                         const std::string& fields, std::string* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_CALIBRATION_JSON_H_
