// engine Location ↔ bearingdx.v1.Location, the one conversion the server and diagctl share.
#ifndef BEARINGDX_PROTO_LOCATION_CONVERT_H_
#define BEARINGDX_PROTO_LOCATION_CONVERT_H_

#include "bearingdx/v1/diagnosis.pb.h"
#include "engine/core/location.h"

namespace bdx {

bearingdx::v1::Location LocationToProto(Location location);
// kNone for LOCATION_NONE; false for LOCATION_UNSPECIFIED and unknown values.
bool LocationFromProto(int value, Location* location);

}  // namespace bdx

#endif  // BEARINGDX_PROTO_LOCATION_CONVERT_H_
