// StartRegenerationRequest ↔ BuildSpec: the defaults of a regeneration, its validation, and the
// JSON form persisted in the jobs table (so that a job resumed after a crash runs the identical
// spec).
#ifndef BEARINGDX_SERVER_REGENERATION_REQUEST_H_
#define BEARINGDX_SERVER_REGENERATION_REQUEST_H_

#include <string>

#include "bearingdx/v1/database_admin.pb.h"
#include "engine/build/build_spec.h"
#include "engine/build/calibrated_spec.h"  // GeneratorOptionsForSpec
#include "engine/core/status.h"

namespace bdx {

// Fills every defaulted field of `request` (bearing, locations, duration, depth, sample rate,
// seed, healthy rows) so that the stored request alone determines the build.
void FillRegenerationDefaults(bearingdx::v1::StartRegenerationRequest* request);

// The build spec of a (defaulted) request. InvalidArgument naming the field at fault (a bad
// grid, a repeated speed, more than one load, a calibration that is not a JSON object),
// NotFound for an unknown bearing. A request without noise (0) takes the calibration's
// fitted "noise_g_rms" when it has one (diagctl calibrate fits it on the healthy recording),
// and the background's AR colouring from its "background" (InvalidArgument when that was
// fitted at another rate than the build's).
Status SpecFromRequest(const bearingdx::v1::StartRegenerationRequest& request, BuildSpec* spec);

// Canonical JSON text of a request, and back. Corruption when the text does not parse.
std::string RequestToJson(const bearingdx::v1::StartRegenerationRequest& request);
Status RequestFromJson(const std::string& json, bearingdx::v1::StartRegenerationRequest* request);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_REGENERATION_REQUEST_H_
