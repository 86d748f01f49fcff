// bdxtool's database commands: building a damage database (or one shard of it) into a file, and
// merging shard files, without starting the server (deploy/k8s/build/ runs them as an Indexed Job).
//
//   bdxtool build-shard --out FILE [--shard-index I] [--shard-count N] [build flags]
//   bdxtool merge-shards --out FILE SHARD.db...
//
// The build flags are those of `diagctl db regenerate`, with the same defaults and checks.
#ifndef BEARINGDX_OFFLINE_BUILD_COMMANDS_H_
#define BEARINGDX_OFFLINE_BUILD_COMMANDS_H_

#include <iosfwd>
#include <string>
#include <vector>

namespace bdx {

// True when `argv1` names an offline command ("build-shard", "merge-shards").
bool IsBuildCommand(const std::string& argv1);

// Runs the command named by args[0] with the words after it. `env_shard_index` is the value of
// JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs), or null. SIGTERM/SIGINT (which the caller
// has blocked) interrupt a build-shard cleanly: its committed rows stay in
// "<out>.building" and a rerun with the same flags resumes. Exit codes: 0 done, 1 failure,
// 2 usage.
int RunBuildCommand(const std::vector<std::string>& args, const char* env_shard_index,
                    std::ostream& out, std::ostream& err);

}  // namespace bdx

#endif  // BEARINGDX_OFFLINE_BUILD_COMMANDS_H_
