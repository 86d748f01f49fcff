// diagctl simulate ... --plot DIR: bdxtool's simulate (offline/simulate_command.h), then the
// figures of client/plot.h for the first window of the simulated record, from the enhancement
// chain run locally (no server; there is no answer to show, so the title names the defects).
#ifndef BEARINGDX_CLIENT_SIMULATE_PLOT_H_
#define BEARINGDX_CLIENT_SIMULATE_PLOT_H_

#include <ostream>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/status.h"
#include "offline/simulate_command.h"

namespace bdx {

// Runs `diagctl simulate` with args; with --plot DIR (removed before the simulator sees the
// arguments) also draws DIR/STEM-{envelope,waveforms,spectrum}.{png,svg}, STEM the --out
// file's name. Exit codes as RunSimulateCommand.
// `resolve` finds --bearing's geometry (RunSimulateCommand).
int RunSimulateAndPlot(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                       const BearingResolver& resolve);

// The figures of the first `window_s` seconds of `path` (a simulated CSV/WAV) at
// `shaft_speed_rpm` for `bearing`, titled `title`; `location` is the defect simulated.
Status PlotRecording(const std::string& path, const BearingGeometry& bearing,
                     double shaft_speed_rpm, double window_s, const std::string& title,
                     const std::string& location, const std::string& dir);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_SIMULATE_PLOT_H_
