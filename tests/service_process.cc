#include "tests/service_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/service_test_db.h"

extern char** environ;

namespace bdx::testing {
namespace {

// fork + exec with stdout/stderr redirected; returns the child's pid (-1 on failure).
pid_t Spawn(const std::string& binary, const std::vector<std::string>& args,
            const std::string& out_path, const std::string& err_path,
            const std::vector<std::string>& env_extra, bool append_err = true) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const std::string& kv : env_extra) env_strings.push_back(kv);
  // Everything the child needs is built before fork: after it, only async-signal-safe calls.
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(binary.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (std::string& kv : env_strings) envp.push_back(kv.data());
  envp.push_back(nullptr);
  pid_t pid = fork();
  if (pid != 0) return pid;
  int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int err = open(err_path.c_str(), O_WRONLY | O_CREAT | (append_err ? O_APPEND : O_TRUNC), 0644);
  if (out >= 0) dup2(out, 1);
  if (err >= 0) dup2(err, 2);
  // Undo any blocked signals inherited from the test runner.
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  execve(binary.c_str(), argv.data(), envp.data());
  _exit(127);
}

}  // namespace

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "bdx-svc-XXXXXX").string();
  char* p = mkdtemp(tmpl.data());
  path_ = p ? p : "";
}

TempDir::~TempDir() {
  std::error_code ec;
  if (!path_.empty()) std::filesystem::remove_all(path_, ec);
}

DiagdProcess::~DiagdProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

bool DiagdProcess::Start(const std::string& binary, const std::vector<std::string>& args,
                         const std::string& dir, std::string* error) {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const std::string port_file = dir + "/port" + tag;
  log_path_ = dir + "/diagd" + tag + ".log";
  std::vector<std::string> full = args;
  full.insert(full.end(), {"--listen", "127.0.0.1:0", "--port-file", port_file});
  pid_ = Spawn(binary, full, dir + "/diagd" + tag + ".out", log_path_, {});
  if (pid_ < 0) {
    *error = "fork failed";
    return false;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      *error = "diagd exited (status " + std::to_string(status) + "): " + Log();
      return false;
    }
    std::ifstream in(port_file);
    if (in >> port_ && port_ > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  *error = "diagd did not write its port file within 60 s: " + Log();
  return false;
}

int DiagdProcess::SignalAndWait(int signal) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

std::string DiagdProcess::Log() const { return ReadFileText(log_path_); }

std::shared_ptr<grpc::Channel> DiagdProcess::Connect(double timeout_s) const {
  auto channel = grpc::CreateChannel(address(), grpc::InsecureChannelCredentials());
  return channel->WaitForConnected(DeadlineIn(timeout_s)) ? channel : nullptr;
}

std::chrono::system_clock::time_point DeadlineIn(double s) {
  return std::chrono::system_clock::now() +
         std::chrono::microseconds(static_cast<int64_t>(s * 1e6));
}

bearingdx::v1::DiagnoseRequest RequestForSamples(const std::vector<double>& samples) {
  bearingdx::v1::DiagnoseRequest r;
  for (double v : samples) r.mutable_window()->add_samples(static_cast<float>(v));
  r.mutable_window()->set_sample_rate_hz(12000);
  r.mutable_window()->set_shaft_speed_rpm(1797);
  return r;
}

bearingdx::v1::DiagnoseRequest SyntheticWindowRequest(Location location, double width_mm,
                                                      double duration_s, uint64_t seed) {
  SimulationRequest sim;
  sim.shaft_speed_rpm = 1797;
  sim.duration_s = duration_s;
  sim.sample_rate_hz = 12000;
  sim.seed = seed;
  if (location != Location::kNone) {
    DefectSpec d;
    d.location = location;
    d.width_mm = width_mm;
    sim.defects.push_back(d);
  }
  std::vector<double> samples;
  // A failure leaves no samples: the server then answers "window.samples is empty".
  if (!FindBearing("6205-2RS", &sim.bearing).ok() || !SyntheticSimulate(sim, &samples).ok()) {
    samples.clear();
  }
  return RequestForSamples(samples);
}

pid_t SpawnProcess(const std::string& binary, const std::vector<std::string>& args,
                   const std::string& out_path, const std::string& err_path) {
  return Spawn(binary, args, out_path, err_path, {}, /*append_err=*/false);
}

CommandResult RunCommand(const std::string& binary, const std::vector<std::string>& args,
                         const std::string& dir, const std::vector<std::string>& env_extra) {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const std::string out = dir + "/cmd" + tag + ".out", err = dir + "/cmd" + tag + ".err";
  CommandResult r;
  pid_t pid = Spawn(binary, args, out, err, env_extra);
  if (pid < 0) return r;
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.out = ReadFileText(out);
  r.err = ReadFileText(err);
  return r;
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int FreeLoopbackPort() {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

std::string HttpGet(int port, const std::string& path) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return "";
  }
  const std::string req = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
  std::string out;
  if (write(fd, req.data(), req.size()) == static_cast<ssize_t>(req.size())) {
    char buf[4096];
    for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) out.append(buf, n);
  }
  close(fd);
  return out;
}

bearingdx::v1::StartRegenerationRequest TinyRegenerationRequest(const std::string& version,
                                                                double stop_mm, int healthy_rows) {
  bearingdx::v1::StartRegenerationRequest r;
  r.set_bearing("6205-2RS");
  r.mutable_widths()->set_start_mm(0.1);
  r.mutable_widths()->set_stop_mm(stop_mm);
  r.mutable_widths()->set_step_mm(0.1);
  r.add_shaft_speed_rpm(1797);
  r.add_locations(bearingdx::v1::LOCATION_INNER_RACE);
  r.add_locations(bearingdx::v1::LOCATION_OUTER_RACE);
  r.set_healthy_rows(healthy_rows);
  r.set_duration_s(0.2);
  r.set_version(version);
  return r;
}

}  // namespace bdx::testing
