// The flags that describe a bearing's geometry, shared by `diagctl bearing add` (sent to diagd
// as an AddBearingRequest) and `bdxtool build-shard` (a user bearing built locally), so that
// both spell, bound and check them alike.
#ifndef BEARINGDX_CLI_BEARING_FLAGS_H_
#define BEARINGDX_CLI_BEARING_FLAGS_H_

#include <string>
#include <vector>

#include "cli/command_line.h"
#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

// What the flags give, as given; 0 for a ring dimension not given.
struct BearingFlagValues {
  int num_balls = 0;
  double ball_diameter_mm = 0;
  double pitch_diameter_mm = 0;
  double contact_angle_deg = 0;
  double bore_mm = 0;
  double outside_diameter_mm = 0;
  double width_mm = 0;
};

// --balls, --ball-diameter-mm, --pitch-diameter-mm, --contact-angle-deg, --bore-mm,
// --outside-diameter-mm, --width-mm.
const std::vector<FlagSpec>& BearingGeometryFlags();
// Whether any of them is given.
bool HasBearingGeometryFlags(const ParsedArgs& a);
// Their values: --balls, --ball-diameter-mm and --pitch-diameter-mm are required.
// InvalidArgument naming the flag.
Status BearingFlagValuesFromArgs(const ParsedArgs& a, BearingFlagValues* out);
// The geometry they describe under `designation`, made whole by CompleteUserBearing.
Status BearingGeometryFromFlagValues(const BearingFlagValues& v, const std::string& designation,
                                     BearingGeometry* out, bool* ring_dimensions_estimated);

}  // namespace bdx

#endif  // BEARINGDX_CLI_BEARING_FLAGS_H_
