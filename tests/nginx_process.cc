#include "tests/nginx_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace bdx::testing {
namespace {

bool Accepts(int port) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  const bool up = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  close(fd);
  return up;
}

// "<seconds>s" scaled, in ms (at least 1 ms).
std::string ScaledMs(double seconds, double scale) {
  return std::to_string(std::max<long>(1, std::lround(seconds * scale * 1000))) + "ms";
}

}  // namespace

bool ShippedNginxServerConf(const std::string& path,
                            const std::map<std::string, std::string>& hosts, int listen_port,
                            double timeout_scale, std::string* conf, std::string* error) {
  const std::string text = ReadFileText(path);
  if (text.empty()) {
    *error = "cannot read " + path;
    return false;
  }
  // Upstream servers: "server HOST:50051 ..." → the mapped loopback address.
  std::string out;
  const std::regex server_re(R"((\bserver\s+)([A-Za-z0-9.-]+):50051)");
  std::set<std::string> unmapped;
  auto begin = std::sregex_iterator(text.begin(), text.end(), server_re);
  size_t at = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out += text.substr(at, m.position(0) - at);
    auto h = hosts.find(m[2].str());
    if (h == hosts.end()) {
      unmapped.insert(m[2].str());
      out += m[0].str();
    } else {
      out += m[1].str() + h->second;
    }
    at = m.position(0) + m.length(0);
  }
  out += text.substr(at);
  if (!unmapped.empty()) {
    *error = path + " names upstream hosts the test does not run:";
    for (const std::string& u : unmapped) *error += " " + u;
    return false;
  }
  const std::regex listen_re(R"(\blisten\s+\d+\s+http2;)");
  if (!std::regex_search(out, listen_re)) {
    *error = path + " has no 'listen PORT http2;'";
    return false;
  }
  out = std::regex_replace(out, listen_re,
                           "listen 127.0.0.1:" + std::to_string(listen_port) + " http2;");
  // Timeouts: "<name>_timeout <N>s;" scaled.
  const std::regex timeout_re(R"((\b\w+_timeout\s+)(\d+)s;)");
  std::string scaled;
  at = 0;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), timeout_re);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    scaled += out.substr(at, m.position(0) - at);
    scaled += m[1].str() + ScaledMs(std::stod(m[2].str()), timeout_scale) + ";";
    at = m.position(0) + m.length(0);
  }
  scaled += out.substr(at);
  *conf = scaled;
  return true;
}

NginxProcess::~NginxProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

bool NginxProcess::Start(const std::string& dir, const std::string& server_conf, int listen_port,
                         double timeout_scale, std::string* error) {
  log_ = dir + "/nginx-error.log";
  const std::string conf = dir + "/nginx.conf";
  {
    std::ofstream out(conf);
    out << "daemon off;\nmaster_process off;\nworker_processes 1;\n"
        << "pid " << dir << "/nginx.pid;\nerror_log " << log_ << " info;\n"
        << "events { worker_connections 256; }\n"
        << "http {\n  access_log off;\n"
        << "  client_body_temp_path " << dir << "/body;\n"
        << "  proxy_temp_path " << dir << "/proxy;\n"
        << "  fastcgi_temp_path " << dir << "/fastcgi;\n"
        << "  uwsgi_temp_path " << dir << "/uwsgi;\n"
        << "  scgi_temp_path " << dir
        << "/scgi;\n"
        // nginx's defaults, scaled like the shipped file's own timeouts: whatever the file
        // leaves at its default fires as early (relative to diagd's) as it would in production.
        << "  client_header_timeout " << ScaledMs(60, timeout_scale) << ";\n"
        << "  client_body_timeout " << ScaledMs(60, timeout_scale) << ";\n"
        << "  send_timeout " << ScaledMs(60, timeout_scale) << ";\n"
        << "  keepalive_timeout " << ScaledMs(75, timeout_scale) << ";\n"
        << "  grpc_connect_timeout " << ScaledMs(60, timeout_scale) << ";\n"
        << "  grpc_read_timeout " << ScaledMs(60, timeout_scale) << ";\n"
        << "  grpc_send_timeout " << ScaledMs(60, timeout_scale) << ";\n"
        << server_conf << "\n}\n";
  }
  std::vector<std::string> args = {kNginxPath, "-e", log_, "-p", dir, "-c", conf};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string out_path = dir + "/nginx.out";
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc = posix_spawn(&pid_, kNginxPath, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    *error = "cannot start nginx";
    return false;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      *error = "nginx exited: " + ReadFileText(out_path) + ReadFileText(log_);
      return false;
    }
    if (Accepts(listen_port)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  *error = "nginx did not listen within 30 s: " + ReadFileText(log_);
  return false;
}

std::string NginxProcess::Log() const { return ReadFileText(log_); }

bool LbDeployment::Start(const std::string& dir,
                         const std::array<std::vector<std::string>, 3>& args, double timeout_scale,
                         std::string* error) {
  std::map<std::string, std::string> hosts;
  for (size_t i = 0; i < diagd.size(); ++i) {
    std::vector<std::string> a = args[i];
    a.insert(a.end(), {"--log-level", "debug"});
    if (!diagd[i].Start(BDX_DIAGD_PATH, a, dir, error)) {
      *error = std::string(kNames[i]) + ": " + *error;
      return false;
    }
    hosts[kNames[i]] = diagd[i].address();
  }
  port = FreeLoopbackPort();
  std::string conf;
  if (!ShippedNginxServerConf(BDX_DEPLOY_DIR "/nginx-grpc.conf", hosts, port, timeout_scale, &conf,
                              error)) {
    return false;
  }
  return nginx.Start(dir, conf, port, timeout_scale, error);
}

int LoggedCalls(const DiagdProcess& d, const std::string& method) {
  const std::string log = d.Log();
  const std::string key = "rpc=" + method + " ";
  int n = 0;
  for (size_t at = log.find(key); at != std::string::npos; at = log.find(key, at + 1)) ++n;
  return n;
}

bool DiagdHasFlag(const std::string& diagd, const std::string& flag) {
  TempDir dir;
  CommandResult r = RunCommand(diagd, {"--help"}, dir.path());
  return r.out.find("--" + flag + " ") != std::string::npos;
}

}  // namespace bdx::testing
