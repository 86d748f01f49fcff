// bdxtool: the offline work of bearingdx, with no server: simulate a bearing, calibrate the
// simulator on a healthy recording, build a damage database (or one shard of it) into a file,
// and merge shard files.
//
//   bdxtool COMMAND [args...]      (bdxtool COMMAND --help describes each)
//
// Exit codes: 0 ok; 1 the command ran and failed; 2 usage error.
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "offline/build_commands.h"
#include "offline/calibrate_command.h"
#include "offline/simulate_command.h"

namespace {

const char kUsage[] =
    "usage: bdxtool COMMAND ...\n"
    "\n"
    "commands (all local, no server):\n"
    "  simulate ...       run the bearing simulator, write the housing acceleration (.csv/.wav)\n"
    "  calibrate FILE     fit the simulator to a healthy recording (writes a calibration JSON)\n"
    "  build-shard ...    build a damage database, or shard I of N, into a file\n"
    "  merge-shards ...   join shard files into one database\n"
    "\n"
    "'bdxtool COMMAND --help' describes each command.\n"
    "exit codes: 0 ok, 1 failure, 2 usage error.\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return bdx::kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "-h" || command == "--help" || command == "help") {
    std::cout << kUsage;
    return bdx::kExitOk;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "simulate") return bdx::RunSimulateCommand(args, std::cout, std::cerr);
  if (command == "calibrate") return bdx::RunCalibrateCommand(args, std::cout, std::cerr);
  if (bdx::IsBuildCommand(command)) {
    // SIGTERM/SIGINT are taken by one thread with sigwait (a build stops at a committed batch
    // and resumes on the next run), so every thread must have them blocked from the start.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGTERM);
    sigaddset(&signals, SIGINT);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    spdlog::set_default_logger(spdlog::stderr_color_mt("bdxtool"));
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %^%l%$ %v", spdlog::pattern_time_type::utc);
    // An Indexed Job gives each pod its shard in JOB_COMPLETION_INDEX (deploy/k8s/build/).
    return bdx::RunBuildCommand(std::vector<std::string>(argv + 1, argv + argc),
                                std::getenv("JOB_COMPLETION_INDEX"), std::cout, std::cerr);
  }
  std::cerr << "bdxtool: unknown command '" << command << "'\n" << kUsage;
  return bdx::kExitUsage;
}
