#include "offline/simulate_command.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/command_line.h"
#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/io/signal_writer.h"
#include "engine/sim/calibration_json.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// The flags, and the text of --help.
const CommandSpec& Spec() {
  static const CommandSpec spec{
      "simulate",
      "--rpm R --duration S --fs HZ --out FILE [--bearing B] [--load-n N]\n"
      "       [--defect LOC:WIDTH_MM:DEPTH_MM[@DEG]]... [--noise-g G] [--seed N]\n"
      "       [--calibration FILE]",
      "Runs the rigid-flexible coupling bearing simulator locally (no server) and writes the\n"
      "housing acceleration at the sensor (12 o'clock), in g.\n\n"
      "example: diagctl simulate --rpm 1797 --defect outer:0.1778:0.2794 --duration 1\n"
      "         --fs 12000 --out or007.csv",
      {{"bearing", "B", "catalog designation (default 6205-2RS)"},
       {"rpm", "R", "shaft speed, rpm (1..60000)"},
       {"load-n", "N", "extra radial load on the shaft, N, downward (default 0; gravity acts)"},
       {"defect", "SPEC",
        "LOC:WIDTH_MM:DEPTH_MM[@DEG], LOC outer|inner|ball;\n"
        "                           DEG: outer-race position from the load centre (0 = 6\n"
        "                           o'clock) or inner/ball initial phase; none = healthy",
        /*repeatable=*/true},
       {"duration", "S", "recorded length, s (0..600], after the start-up transient"},
       {"fs", "HZ", "output sample rate, Hz (1000..1e6; whole Hz for .wav)"},
       {"out", "FILE", ".csv (header time_s,acceleration_g) or .wav (32-bit float)"},
       {"noise-g", "G",
        "background noise, g RMS (default 0, or the calibration's); white,\n"
        "                           or coloured by the calibration's background model"},
       {"seed", "N", "noise seed (default 1); same arguments + seed = identical file"},
       {"calibration", "FILE",
        "calibration JSON (diagctl calibrate --out): the fitted\n"
        "                           housing, as the database builds use it"}}};
  return spec;
}

bool ParseDefect(const std::string& spec, DefectSpec* d, std::string* error) {
  const std::string where = "--defect '" + spec + "': ";
  std::string body = spec, angle;
  const size_t at = body.find('@');
  if (at != std::string::npos) {
    angle = body.substr(at + 1);
    body = body.substr(0, at);
  }
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t colon = body.find(':', start);
    parts.push_back(body.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 3) {
    *error = where + "expected LOC:WIDTH_MM:DEPTH_MM[@DEG]";
    return false;
  }
  Location loc;
  if (!LocationFromString(parts[0], &loc) ||
      (loc != Location::kOuterRace && loc != Location::kInnerRace && loc != Location::kBall)) {
    *error = where + "LOC must be outer, inner or ball";
    return false;
  }
  d->location = loc;
  if (!ParseNumber(parts[1], &d->width_mm) || !(d->width_mm > 0 && d->width_mm <= 10)) {
    *error = where + "WIDTH_MM must be a number in (0, 10]";
    return false;
  }
  if (!ParseNumber(parts[2], &d->depth_mm) || !(d->depth_mm > 0 && d->depth_mm <= 5)) {
    *error = where + "DEPTH_MM must be a number in (0, 5]";
    return false;
  }
  d->angle_deg = 0;
  if (at != std::string::npos && !ParseNumber(angle, &d->angle_deg)) {
    *error = where + "DEG must be a number";
    return false;
  }
  return true;
}

std::string LowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

int RunSimulateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                       const BearingResolver& resolve) {
  auto usage = [&err](const std::string& msg) {
    err << "diagctl simulate: " << msg << "\n(see diagctl simulate --help)\n";
    return kExitUsage;
  };
  ParsedArgs flags;
  if (int code; !ParseCommandArgsOrExit(args, Spec(), out, err, &flags, &code, "diagctl")) {
    return code;
  }
  for (const char* required : {"rpm", "duration", "fs", "out"}) {
    if (!flags.Has(required)) return usage(std::string("--") + required + " is required");
  }
  SimulationRequest req;
  if (Status s = resolve(flags.Get("bearing"), &req.bearing); !s.ok()) return usage(s.message());
  double seed = 1;
  Status s = flags.GetDouble("rpm", 0, 1, 60000, &req.shaft_speed_rpm);
  if (s.ok()) s = flags.GetDouble("load-n", 0, 0, 1e6, &req.radial_load_n);
  if (s.ok()) s = flags.GetDouble("duration", 0, 1e-6, 600, &req.duration_s);
  if (s.ok()) s = flags.GetDouble("fs", 0, 1000, 1e6, &req.sample_rate_hz);
  if (s.ok()) s = flags.GetDouble("noise-g", 0, 0, 1000, &req.noise_g_rms);
  if (s.ok()) s = flags.GetDouble("seed", 1, 0, 9007199254740992.0, &seed);
  if (!s.ok()) return usage(s.message());
  if (seed != std::floor(seed)) return usage("--seed must be a whole number");
  req.seed = static_cast<uint64_t>(seed);
  std::string error;
  for (const std::string& spec : flags.GetAll("defect")) {
    DefectSpec d;
    if (!ParseDefect(spec, &d, &error)) return usage(error);
    req.defects.push_back(d);
  }
  const std::string path = flags.Get("out");
  const std::string ext = LowerExtension(path);
  if (ext != ".csv" && ext != ".wav") return usage("--out '" + path + "' must end in .csv or .wav");
  if (ext == ".wav" && req.sample_rate_hz != std::floor(req.sample_rate_hz))
    return usage("--fs must be a whole number of Hz for a .wav file");
  SimulatorOptions sim;
  if (flags.Has("calibration")) {
    const std::string cal_path = flags.Get("calibration");
    std::ifstream in(cal_path);
    if (!in) return usage("--calibration: cannot read '" + cal_path + "'");
    std::stringstream text;
    text << in.rdbuf();
    bool found = false, has_noise = false;
    double noise = 0;
    s = SimulatorOptionsFromCalibration(text.str(), &sim, &found);
    if (s.ok()) s = CalibrationNoiseGRms(text.str(), &noise, &has_noise);
    if (!s.ok()) return usage("--calibration " + cal_path + ": " + s.message());
    if (!found) return usage("--calibration " + cal_path + ": no \"simulator\" parameters");
    if (has_noise && !flags.Has("noise-g")) req.noise_g_rms = noise;
    // The calibration's coloured background (its healthy recording's AR model), when there is
    // a background to colour.
    std::vector<double> ar;
    double ar_rate = 0;
    bool has_ar = false;
    s = CalibrationBackgroundAr(text.str(), &ar, &ar_rate, &has_ar);  // checked in any case
    if (s.ok() && req.noise_g_rms > 0)
      s = CalibrationBackgroundForRate(text.str(), req.sample_rate_hz, &req.noise_ar);
    if (!s.ok()) return usage("--calibration " + cal_path + ": " + s.message());
  }
  if (!req.IsValid(&error)) return usage(error);

  const auto start = std::chrono::steady_clock::now();
  std::vector<double> accel;
  if (s = SimulateAcceleration(req, sim, &accel); !s.ok()) {
    err << "diagctl simulate: simulation failed: " << s.ToString() << "\n";
    return s.code() == Status::Code::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (s = WriteSignalFile(path, accel, req.sample_rate_hz, req.shaft_speed_rpm); !s.ok()) {
    err << "diagctl simulate: cannot write " << path << ": " << s.ToString() << "\n";
    return kExitFailure;
  }
  double sum2 = 0, peak = 0;
  for (double v : accel) {
    sum2 += v * v;
    peak = std::max(peak, std::abs(v));
  }
  out << "wrote " << accel.size() << " samples (" << req.duration_s << " s at "
      << req.sample_rate_hz << " Hz, " << req.bearing.designation << ", " << req.shaft_speed_rpm
      << " rpm, "
      << (req.defects.empty() ? std::string("healthy")
                              : std::to_string(req.defects.size()) + " defect(s)")
      << ") to " << path << ": rms " << std::sqrt(sum2 / accel.size()) << " g, peak " << peak
      << " g, simulated in " << seconds << " s\n";
  return kExitOk;
}

}  // namespace bdx
