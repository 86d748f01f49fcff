// diagctl's commands. Each takes the words after its name and returns an exit code
// (cli/command_line.h: 0 ok, 1 failure, 2 usage, 3 server unreachable).
#ifndef BEARINGDX_CLIENT_COMMANDS_H_
#define BEARINGDX_CLIENT_COMMANDS_H_

#include <ostream>
#include <string>
#include <vector>

#include "client/rpc_client.h"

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
int RunJobs(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_COMMANDS_H_
