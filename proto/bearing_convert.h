// engine BearingGeometry ↔ bearingdx.v1.Bearing, shared by diagd (the bearing RPCs, database
// status) and diagctl (bearing add/show).
#ifndef BEARINGDX_PROTO_BEARING_CONVERT_H_
#define BEARINGDX_PROTO_BEARING_CONVERT_H_

#include "bearingdx/v1/bearing.pb.h"
#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

// The geometry fields of `out` (contact angle in degrees); leaves the output-only ones.
void BearingToProto(const BearingGeometry& g, bearingdx::v1::Bearing* out);

// A geometry from a request: ring dimensions given as 0 are estimated
// (EstimateRingDimensions; *ring_dimensions_estimated says so), then everything is validated.
// InvalidArgument naming the proto field (e.g. "bearing.pitch_diameter_mm must be > ...").
Status BearingFromProto(const bearingdx::v1::Bearing& in, BearingGeometry* g,
                        bool* ring_dimensions_estimated);

}  // namespace bdx

#endif  // BEARINGDX_PROTO_BEARING_CONVERT_H_
