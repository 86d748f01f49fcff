// Where a defect is. Shared by the simulator, the database, the matcher and the protos.
#ifndef BEARINGDX_ENGINE_CORE_LOCATION_H_
#define BEARINGDX_ENGINE_CORE_LOCATION_H_

#include <string_view>

namespace bdx {

// Values match the proto enum bearingdx.v1.Location (0 is reserved there for UNSPECIFIED).
enum class Location { kNone = 1, kInnerRace = 2, kOuterRace = 3, kBall = 4 };

// "none", "inner", "outer", "ball" (the CLI and JSON spelling, DESIGN §3).
std::string_view LocationToString(Location loc);
// Accepts the spellings above (case-insensitive) and "normal" for kNone. False if unknown.
bool LocationFromString(std::string_view s, Location* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_CORE_LOCATION_H_
