// Runs a real diagd (or diagctl) as a child process for the integration tests, and the
// client-side steps every such test shares: deadlines, a connected channel, a valid window.
#ifndef BEARINGDX_TESTS_SERVICE_PROCESS_H_
#define BEARINGDX_TESTS_SERVICE_PROCESS_H_

#include <grpcpp/grpcpp.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bearingdx/v1/database_admin.pb.h"
#include "bearingdx/v1/diagnosis.pb.h"
#include "engine/core/location.h"

namespace bdx::testing {

// A fresh temporary folder, removed (with its content) on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

class DiagdProcess {
 public:
  ~DiagdProcess();  // SIGKILLs a child still running

  // Starts `binary` with `args` plus --listen 127.0.0.1:0 --port-file <dir>/port, and waits
  // (up to 60 s) until the port file appears. False (with the log tail in *error) if diagd
  // exits or never writes it. stderr goes to <dir>/diagd.log.
  bool Start(const std::string& binary, const std::vector<std::string>& args,
             const std::string& dir, std::string* error);
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }
  // A new insecure channel to this diagd, connected (waits up to `timeout_s`); nullptr when it
  // does not connect in time.
  std::shared_ptr<grpc::Channel> Connect(double timeout_s = 30) const;

  // Sends `signal` and waits (up to 60 s) for the exit; the wait status, or -1 on timeout.
  int SignalAndWait(int signal);
  std::string Log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string log_path_;
};

// A loopback TCP port that was free a moment ago (for servers that report no bound port).
int FreeLoopbackPort();
// GET http://127.0.0.1:`port``path` over HTTP/1.0: the whole response ("" on failure).
std::string HttpGet(int port, const std::string& path);
// The whole content of a text file ("" when it cannot be read).
std::string ReadFileText(const std::string& path);

// now + `s` seconds (negative: already past), for ClientContext::set_deadline.
std::chrono::system_clock::time_point DeadlineIn(double s);

// A valid Diagnose request: `duration_s` of the synthetic model (tests/service_test_db.h) for a
// 6205-2RS at 1797 rpm, 12 kHz, with one defect of `width_mm` at `location` (kNone: healthy).
bearingdx::v1::DiagnoseRequest SyntheticWindowRequest(Location location, double width_mm,
                                                      double duration_s, uint64_t seed = 1);

// A small regeneration for job tests: inner and outer widths 0.1 mm to `stop_mm` in 0.1-mm
// steps plus `healthy_rows` healthy rows, at 1797 rpm, 0.2-s records.
bearingdx::v1::StartRegenerationRequest TinyRegenerationRequest(const std::string& version,
                                                                double stop_mm = 0.2,
                                                                int healthy_rows = 1);

// A request carrying `samples` at 12 kHz, 1797 rpm.
bearingdx::v1::DiagnoseRequest RequestForSamples(const std::vector<double>& samples);

// Starts `binary args...` without waiting, stdout and stderr to the given files (truncated).
// The pid, or -1.
pid_t SpawnProcess(const std::string& binary, const std::vector<std::string>& args,
                   const std::string& out_path, const std::string& err_path);

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal / not started
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs `binary args...` to completion (with `env_extra` "K=V" entries added) and captures
// stdout/stderr through files in `dir`.
CommandResult RunCommand(const std::string& binary, const std::vector<std::string>& args,
                         const std::string& dir, const std::vector<std::string>& env_extra = {});

}  // namespace bdx::testing

#endif  // BEARINGDX_TESTS_SERVICE_PROCESS_H_
