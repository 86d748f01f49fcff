// diagd: the bearingdx gRPC server. See `diagd --help` and server/options.h.
//
// Signals are never handled asynchronously: SIGTERM, SIGINT and SIGHUP are blocked before any
// thread starts (gRPC's threads inherit the mask) and the main thread takes them with
// sigwait, so no gRPC call ever runs in a signal handler.
//   SIGTERM/SIGINT: health NOT_SERVING, drain in-flight work (--shutdown-grace-s), exit 0.
//   SIGHUP: reload the active database builds from --db.
// Exit codes: 0 clean shutdown (or --help/--version), 1 start-up failure, 2 bad flags.
// Database files are built offline by bdxtool build-shard / merge-shards (offline/).
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>
#include <vector>

#include "server/options.h"
#include "server/server.h"

#ifndef BDX_DEFAULT_DB_PATH
#define BDX_DEFAULT_DB_PATH ""
#endif

namespace {

// Writes the port to `path` through a temporary sibling, so a reader never sees half a file.
bool WritePortFile(const std::string& path, int port) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << port << "\n";
    if (!out.flush()) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  // The offline database commands moved to bdxtool (offline/): say so rather than parse them
  // as server flags.
  if (argc > 1 &&
      (std::string(argv[1]) == "build-shard" || std::string(argv[1]) == "merge-shards")) {
    std::cerr << "diagd " << argv[1] << " moved to the offline tool: bdxtool " << argv[1]
              << " (same flags)\n";
    return 2;
  }

  bdx::ServerOptions options;
  options.default_db = BDX_DEFAULT_DB_PATH;
  options.threads = std::max(1u, std::thread::hardware_concurrency());
  options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bdx::Status s = bdx::ParseServerOptions(argc, argv, bdx::BearingdxEnvironment(), &options);
  if (!s.ok()) {
    std::cerr << "diagd: " << s.message() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << bdx::ServerUsage();
    return 0;
  }
  if (options.version) {
    std::cout << "diagd " << bdx::DiagdVersion() << "\n";
    return 0;
  }
  std::string error;
  if (!options.IsValid(&error)) {
    std::cerr << "diagd: " << error << "\n";
    return 2;
  }

  // Logs go to stderr, one line per event; stdout stays free for tools.
  auto logger = spdlog::stderr_color_mt("diagd");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %^%l%$ %v", spdlog::pattern_time_type::utc);
  spdlog::set_level(spdlog::level::from_str(options.log_level));

  bdx::DiagServer server;
  s = server.Start(options);
  if (!s.ok()) {
    spdlog::critical("cannot start: {}", s.ToString());
    return 1;
  }
  if (!options.port_file.empty() && !WritePortFile(options.port_file, server.port())) {
    spdlog::critical("cannot write --port-file {}", options.port_file);
    server.Shutdown(0);
    return 1;
  }

  while (true) {
    int sig = 0;
    if (sigwait(&signals, &sig) != 0) continue;
    if (sig == SIGHUP) {
      spdlog::info("SIGHUP: reloading the active database builds");
      if (bdx::Status r = server.Reload(); !r.ok()) spdlog::error("reload: {}", r.ToString());
      continue;
    }
    spdlog::info("{} received", sig == SIGTERM ? "SIGTERM" : "SIGINT");
    break;
  }
  server.Shutdown(options.shutdown_grace_s);
  return 0;
}
