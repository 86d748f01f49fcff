// The flags that describe a database build (bearing, widths, speeds, ...), shared by
// `diagctl db regenerate` (sent to diagd as a StartRegenerationRequest) and
// `diagd build-shard` (built locally), so that both spell and check them alike.
#ifndef BEARINGDX_CLIENT_REGENERATE_FLAGS_H_
#define BEARINGDX_CLIENT_REGENERATE_FLAGS_H_

#include <vector>

#include "bearingdx/v1/database_admin.pb.h"
#include "client/command_line.h"
#include "engine/core/status.h"

namespace bdx {

// --bearing, --widths, --rpm, --locations, --depth-mm, --duration, --fs, --load-n, --noise-g,
// --seed, --healthy-rows, --version, --calibration.
const std::vector<FlagSpec>& RegenerationSpecFlags();
// a followed by b.
std::vector<FlagSpec> ConcatFlags(const std::vector<FlagSpec>& a, const std::vector<FlagSpec>& b);

// Fills the spec fields of `r` from those flags (description and activate are the caller's).
// InvalidArgument naming the flag; --calibration FILE is read here.
Status RegenerationRequestFromArgs(const ParsedArgs& a, bearingdx::v1::StartRegenerationRequest* r);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_REGENERATE_FLAGS_H_
