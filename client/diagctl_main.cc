// diagctl: the command-line client of diagd (and the local simulator).
//
//   diagctl [--server HOST:PORT] [--timeout-s S] COMMAND [args...]
//
// Exit codes scripts can trust: 0 ok; 1 the command ran and something failed (a server error,
// a bad file, a failed window, NOT_SERVING); 2 usage error; 3 the server is unreachable.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "client/commands.h"
#include "client/simulate_plot.h"

// simulate and calibrate are bdxtool's (offline/); diagctl runs the same code under the
// names the interface contract gives them (simulate with diagctl's --plot on top).
#include "offline/calibrate_command.h"

namespace {

const char kUsage[] =
    "usage: diagctl [--server HOST:PORT] [--timeout-s S] [--token-file F] [--tls-ca F] COMMAND "
    "...\n"
    "\n"
    "commands:\n"
    "  health                      is diagd serving?\n"
    "  diagnose FILE...            diagnose recordings (.mat/.csv/.wav), window by window\n"
    "                              (--plot DIR: figures of the evidence, PNG and SVG)\n"
    "  db info|list                the server's database builds\n"
    "  db regenerate ...           start a database regeneration job (--wait: follow it)\n"
    "  evaluate MANIFEST.tsv       accuracy over a labelled set of recordings\n"
    "                              (--report DIR: DIR/index.html with figures)\n"
    "  fidelity MANIFEST.tsv       real vs simulated features per recording (local)\n"
    "  bench                       load generator: windows/s and latency percentiles\n"
    "  simulate ...                run the bearing simulator locally (= bdxtool simulate;\n"
    "                              --plot DIR: figures of the simulated record)\n"
    "  calibrate FILE              fit the simulator to a healthy recording (= bdxtool calibrate)\n"
    "  calibrate-faults MANIFEST   fit load zone, impact damping and slip to labelled fault\n"
    "                              recordings (local; reported as fitted on faults)\n"
    "  calibrate-clearance MANIFEST  fit the operating clearance to healthy recordings (local)\n"
    "  jobs list|get|watch|cancel  regeneration jobs: list, describe, follow, cancel\n"
    "  asset register|list|show|history  per-machine healthy baselines and diagnosis history\n"
    "\n"
    "global flags:\n"
    "  --server HOST:PORT   diagd address (default 127.0.0.1:50051; env BEARINGDX_SERVER)\n"
    "  --timeout-s S        deadline of each RPC, s (default 30; env BEARINGDX_TIMEOUT_S)\n"
    "  --token-file F       send 'authorization: Bearer <token>' (env BEARINGDX_TOKEN: the token)\n"
    "  --tls-ca F           use TLS, trusting the CA bundle F (PEM)\n"
    "  --tls-cert F         client certificate for mTLS (PEM), with --tls-key F\n"
    "\n"
    "'diagctl COMMAND --help' describes each command.\n"
    "exit codes: 0 ok, 1 failure, 2 usage error, 3 server unreachable.\n";

}  // namespace

int main(int argc, char** argv) {
  bdx::ClientOptions options;
  if (const char* env = std::getenv("BEARINGDX_SERVER"); env && *env) options.server = env;
  std::string timeout_text, token_file, tls_ca, tls_cert, tls_key;
  if (const char* env = std::getenv("BEARINGDX_TOKEN"); env && *env) options.token = env;
  if (const char* env = std::getenv("BEARINGDX_TIMEOUT_S"); env && *env) timeout_text = env;
  int i = 1;
  for (; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h" || a == "help") {
      std::cout << kUsage;
      return bdx::kExitOk;
    }
    if (a.rfind("--", 0) != 0) break;
    std::string name = a.substr(2), value;
    if (size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      std::cerr << "diagctl: --" << name << ": missing value\n";
      return bdx::kExitUsage;
    }
    if (name == "server") {
      options.server = value;
    } else if (name == "timeout-s") {
      timeout_text = value;
    } else if (name == "token-file") {
      token_file = value;
    } else if (name == "tls-ca") {
      tls_ca = value;
    } else if (name == "tls-cert") {
      tls_cert = value;
    } else if (name == "tls-key") {
      tls_key = value;
    } else {
      std::cerr << "diagctl: unknown global flag --" << name << "\n" << kUsage;
      return bdx::kExitUsage;
    }
  }
  if (!timeout_text.empty()) {
    char* end = nullptr;
    double t = std::strtod(timeout_text.c_str(), &end);
    if (*end != '\0' || !(t > 0) || t > 86400) {
      std::cerr << "diagctl: --timeout-s must be a number of seconds in (0, 86400], got '"
                << timeout_text << "'\n";
      return bdx::kExitUsage;
    }
    options.timeout_s = t;
  }
  if (!bdx::LoadClientSecrets(token_file, tls_ca, tls_cert, tls_key, &options, std::cerr)) {
    return bdx::kExitUsage;
  }
  if (i >= argc) {
    std::cerr << kUsage;
    return bdx::kExitUsage;
  }
  const std::string command = argv[i];
  const std::vector<std::string> args(argv + i + 1, argv + argc);
  if (command == "health") return bdx::RunHealth(options, args, std::cout, std::cerr);
  if (command == "diagnose") return bdx::RunDiagnose(options, args, std::cout, std::cerr);
  if (command == "db") return bdx::RunDb(options, args, std::cout, std::cerr);
  if (command == "evaluate") return bdx::RunEvaluate(options, args, std::cout, std::cerr);
  if (command == "fidelity") return bdx::RunFidelity(args, std::cout, std::cerr);
  if (command == "bench") return bdx::RunBench(options, args, std::cout, std::cerr);
  if (command == "jobs") return bdx::RunJobs(options, args, std::cout, std::cerr);
  if (command == "bearing") return bdx::RunBearing(options, args, std::cout, std::cerr);
  if (command == "asset") return bdx::RunAsset(options, args, std::cout, std::cerr);
  // Local commands: a bearing not built in comes from the server's bearings table.
  const bdx::BearingResolver resolve = [&options](std::string_view name, bdx::BearingGeometry* g) {
    return bdx::FetchBearing(options, name, g);
  };
  if (command == "calibrate") return bdx::RunCalibrateCommand(args, std::cout, std::cerr, resolve);
  if (command == "calibrate-faults") {
    return bdx::RunCalibrateFaults(args, std::cout, std::cerr, resolve);
  }
  if (command == "calibrate-clearance") {
    return bdx::RunCalibrateClearance(args, std::cout, std::cerr, resolve);
  }
  if (command == "simulate") return bdx::RunSimulateAndPlot(args, std::cout, std::cerr, resolve);
  std::cerr << "diagctl: unknown command '" << command << "'\n" << kUsage;
  return bdx::kExitUsage;
}
