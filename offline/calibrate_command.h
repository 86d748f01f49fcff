// `diagctl calibrate FILE`: fits the simulator's transmission path (Rayleigh damping and the
// housing support stiffness, engine/sim/calibration.h, paper §3.3) to a measured HEALTHY
// recording, locally (no server), and prints the J-divergence before and after and the
// fitted parameters. `--out FILE` writes the calibration JSON that `diagctl db regenerate
// --calibration FILE` sends to the server (the build stores it and simulates with it).
#ifndef BEARINGDX_OFFLINE_CALIBRATE_COMMAND_H_
#define BEARINGDX_OFFLINE_CALIBRATE_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

#include "engine/core/bearing.h"

namespace bdx {

// args: the words after "calibrate". Exit code 0 ok, 2 usage error, 1 failure. `resolve`
// finds --bearing's geometry (the built-in catalog by default).
int RunCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                        const BearingResolver& resolve = FindBearing);

}  // namespace bdx

#endif  // BEARINGDX_OFFLINE_CALIBRATE_COMMAND_H_
