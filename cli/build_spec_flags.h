// The flags that describe a database build (bearing, widths, speeds, ...), shared by
// `diagctl db regenerate` (sent to diagd as a StartRegenerationRequest) and `bdxtool
// build-shard` (built locally), so that both spell, default and check them alike.
#ifndef BEARINGDX_CLI_BUILD_SPEC_FLAGS_H_
#define BEARINGDX_CLI_BUILD_SPEC_FLAGS_H_

#include <vector>

#include "cli/command_line.h"
#include "engine/build/build_spec.h"
#include "engine/core/status.h"

namespace bdx {

// --bearing, --widths, --rpm, --locations, --depth-mm, --duration, --fs, --load-n, --noise-g,
// --seed, --healthy-rows, --version, --calibration.
const std::vector<FlagSpec>& BuildSpecFlags();
// a followed by b.
std::vector<FlagSpec> ConcatFlags(const std::vector<FlagSpec>& a, const std::vector<FlagSpec>& b);

// The spec those flags give, every flag not given at BuildSpec's default; --calibration FILE is
// read into calibration_json (applying it is the caller's: ApplyCalibrationBackground,
// engine/build/calibrated_spec.h) and the bearing designation is kept as given (the catalog
// that builds it resolves it). InvalidArgument naming the flag. The description is the
// caller's.
Status BuildSpecFromArgs(const ParsedArgs& a, BuildSpec* spec);

}  // namespace bdx

#endif  // BEARINGDX_CLI_BUILD_SPEC_FLAGS_H_
