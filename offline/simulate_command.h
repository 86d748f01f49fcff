// `diagctl simulate`: runs the bearing simulator locally (no server) and writes the sensor
// acceleration to a CSV or WAV file (DESIGN §3).
#ifndef BEARINGDX_OFFLINE_SIMULATE_COMMAND_H_
#define BEARINGDX_OFFLINE_SIMULATE_COMMAND_H_

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

// args: the words after "simulate". Exit code 0 ok, 2 usage error, 1 failure. `resolve`: the
// built-in catalog (bdxtool), or the catalog then the server's bearings table (diagctl).
int RunSimulateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                       const BearingResolver& resolve = FindBearing);

}  // namespace bdx

#endif  // BEARINGDX_OFFLINE_SIMULATE_COMMAND_H_
