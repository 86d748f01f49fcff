// Debian's nginx (nginx-light) run by a deployment test as an ordinary foreground process on
// loopback, serving deploy/nginx-grpc.conf (the file the compose profile "lb" mounts) with its
// upstream host names mapped to loopback diagd processes.
#ifndef BEARINGDX_TESTS_NGINX_PROCESS_H_
#define BEARINGDX_TESTS_NGINX_PROCESS_H_

#include <sys/types.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "tests/service_process.h"

namespace bdx::testing {

inline constexpr char kNginxPath[] = "/usr/sbin/nginx";

// deploy/nginx-grpc.conf's text with every "HOST:50051" of `hosts` replaced by its value (a
// loopback HOST:PORT) and its listener moved to 127.0.0.1:`listen_port`. Every "<name>_timeout
// <N>s" is multiplied by `timeout_scale` (in ms), so a test can check the timing of idle
// streams in seconds instead of minutes. False (with *error) when the file names an upstream
// host that `hosts` does not map, or cannot be read.
bool ShippedNginxServerConf(const std::string& path,
                            const std::map<std::string, std::string>& hosts, int listen_port,
                            double timeout_scale, std::string* conf, std::string* error);

// nginx in the foreground (no daemon, no master/worker split: it never changes user), all its
// files under `dir`. SIGKILLed on destruction.
class NginxProcess {
 public:
  ~NginxProcess();

  // Starts nginx with `server_conf` (server and upstream blocks) inside an http block whose
  // defaults for every timeout the shipped file may leave unset are nginx's own defaults
  // multiplied by `timeout_scale`; waits (up to 30 s) until `listen_port` accepts.
  bool Start(const std::string& dir, const std::string& server_conf, int listen_port,
             double timeout_scale, std::string* error);
  std::string Log() const;

 private:
  pid_t pid_ = -1;
  std::string log_;
};

// The compose profile "lb" on loopback: the writer (compose service "diagd") and the two
// replicas ("diagd-replica-1", "diagd-replica-2") as real diagd processes, each with
// --log-level debug (one line per call), behind nginx running the shipped configuration.
struct LbDeployment {
  static constexpr const char* kNames[3] = {"diagd", "diagd-replica-1", "diagd-replica-2"};
  std::array<DiagdProcess, 3> diagd;  // [0] the writer, [1] and [2] the replicas
  NginxProcess nginx;
  int port = 0;  // nginx's gRPC listener
  std::string address() const { return "127.0.0.1:" + std::to_string(port); }

  // Starts diagd i with args[i] (plus --log-level debug), then nginx with `timeout_scale`.
  bool Start(const std::string& dir, const std::array<std::vector<std::string>, 3>& args,
             double timeout_scale, std::string* error);
};

// How many calls of `method` (e.g. "Diagnose", "StartRegeneration") a diagd logged.
int LoggedCalls(const DiagdProcess& d, const std::string& method);

// Whether `diagd --help` lists --`flag`.
bool DiagdHasFlag(const std::string& diagd, const std::string& flag);

}  // namespace bdx::testing

#endif  // BEARINGDX_TESTS_NGINX_PROCESS_H_
