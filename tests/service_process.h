// Runs a real diagd (or diagctl) as a child process for the integration tests.
#ifndef BEARINGDX_TESTS_SERVICE_PROCESS_H_
#define BEARINGDX_TESTS_SERVICE_PROCESS_H_

#include <sys/types.h>

#include <string>
#include <vector>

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

  // Sends `signal` and waits (up to 60 s) for the exit; the wait status, or -1 on timeout.
  int SignalAndWait(int signal);
  std::string Log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string log_path_;
};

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
