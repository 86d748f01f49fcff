// diagctl's commands. Each takes the words after its name and returns an exit code
// (cli/command_line.h: 0 ok, 1 failure, 2 usage, 3 server unreachable).
#ifndef BEARINGDX_CLIENT_COMMANDS_H_
#define BEARINGDX_CLIENT_COMMANDS_H_

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "bearingdx/v1/bearing.pb.h"
#include "client/rpc_client.h"
#include "engine/core/bearing.h"
#include "engine/core/status.h"

namespace bdx {

using Args = std::vector<std::string>;

int RunHealth(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err);
int RunDiagnose(const ClientOptions& options, const Args& args, std::ostream& out,
                std::ostream& err);
int RunDb(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err);
int RunEvaluate(const ClientOptions& options, const Args& args, std::ostream& out,
                std::ostream& err);
int RunBench(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err);
int RunDbRegenerate(const ClientOptions& options, const Args& args, std::ostream& out,
                    std::ostream& err);
// Local (no server): reads the database file directly.
int RunFidelity(const Args& args, std::ostream& out, std::ostream& err);
// Local: the reference-fault calibration (client/calibrate_faults_command.cc).
int RunCalibrateFaults(const Args& args, std::ostream& out, std::ostream& err,
                       const BearingResolver& resolve);
// Local: the operating clearance fitted on healthy recordings (calibrate_clearance_command.cc).
int RunCalibrateClearance(const Args& args, std::ostream& out, std::ostream& err,
                          const BearingResolver& resolve);
int RunJobs(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err);
int RunBearing(const ClientOptions& options, const Args& args, std::ostream& out,
               std::ostream& err);

// A bearing's geometry for a local command: the built-in catalog, else the server's bearings
// table (GetBearing). NotFound saying where it looked.
Status FetchBearing(const ClientOptions& options, std::string_view designation,
                    BearingGeometry* out);
// "9 balls of 7.940 mm on a 39.040 mm pitch, contact angle 0.0 deg".
std::string BearingGeometryLine(const bearingdx::v1::Bearing& b);
// asset register|list|show|history (client/asset_command.cc).
int RunAsset(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_COMMANDS_H_
