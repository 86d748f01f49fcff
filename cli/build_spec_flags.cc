#include "cli/build_spec_flags.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/core/location.h"

namespace bdx {

const std::vector<FlagSpec>& BuildSpecFlags() {
  static const std::vector<FlagSpec> flags = {
      {"bearing", "B", "bearing designation, e.g. 6205-2RS (required)"},
      {"widths", "START:STOP:STEP", "defect widths, mm, inclusive (required)"},
      {"rpm", "R1,R2,...", "shaft speeds, rpm: one operating condition each (required)"},
      {"locations", "L1,L2", "defect locations: inner,outer,ball [all three]"},
      {"depth-mm", "H", "defect depth, mm [0.2794]"},
      {"outer-angles-deg", "A1,A2",
       "outer pit positions, degrees from the load centre (0 = 6:00, 90 = 3:00, 180 = 12:00) [0]"},
      {"duration", "S", "simulated record per row, s [1]"},
      {"fs", "HZ", "simulated sample rate, Hz [12000]"},
      {"load-n", "N", "extra radial load, N [0]"},
      {"noise-g", "G", "additive measurement noise, g RMS [the calibration's noise_g_rms, else 0]"},
      {"seed", "N", "base of the per-row seeds [1]"},
      {"healthy-rows", "N", "healthy rows per condition [2]"},
      {"version", "V", "the new build's version [<bearing>-<UTC time>]"},
      {"calibration", "FILE", "calibration JSON (bdxtool calibrate --out) stored with the build"},
  };
  return flags;
}

std::vector<FlagSpec> ConcatFlags(const std::vector<FlagSpec>& a, const std::vector<FlagSpec>& b) {
  std::vector<FlagSpec> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

Status BuildSpecFromArgs(const ParsedArgs& a, BuildSpec* spec) {
  if (!a.Has("bearing")) return Status::InvalidArgument("--bearing B is required");
  if (!a.Has("widths")) return Status::InvalidArgument("--widths START:STOP:STEP is required");
  if (!a.Has("rpm")) return Status::InvalidArgument("--rpm R1,R2,... is required");
  BuildSpec s;
  s.bearing = a.Get("bearing");  // resolved by whoever builds it (the server's catalog)
  // START:STOP:STEP or one width.
  std::vector<double> w;
  std::stringstream ss(a.Get("widths"));
  std::string item;
  while (std::getline(ss, item, ':')) {
    double v = 0;
    BDX_RETURN_IF_ERROR(ParseFlagNumber(item, "widths", &v));
    w.push_back(v);
  }
  if (w.size() == 1) w = {w[0], w[0], 1.0};
  if (w.size() != 3) return Status::InvalidArgument("--widths must be START:STOP:STEP (mm)");
  s.widths = {w[0], w[1], w[2]};
  s.shaft_speeds_rpm.clear();
  BDX_RETURN_IF_ERROR(ParseFlagNumberList(a.Get("rpm"), "rpm", &s.shaft_speeds_rpm));
  if (a.Has("locations")) {
    std::vector<std::string> items;
    BDX_RETURN_IF_ERROR(SplitFlagList(a.Get("locations"), "locations", &items));
    s.locations.clear();
    for (const std::string& text : items) {
      Location l = Location::kNone;
      if (!LocationFromString(text, &l) || l == Location::kNone) {
        return Status::InvalidArgument("--locations: '" + text + "' is not inner, outer or ball");
      }
      s.locations.push_back(l);
    }
  }
  BDX_RETURN_IF_ERROR(a.GetDouble("depth-mm", s.depth_mm, 1e-6, 10, &s.depth_mm));
  if (a.Has("outer-angles-deg")) {
    BDX_RETURN_IF_ERROR(
        ParseFlagNumberList(a.Get("outer-angles-deg"), "outer-angles-deg", &s.outer_angles_deg));
  }
  BDX_RETURN_IF_ERROR(a.GetDouble("duration", s.duration_s, 1e-3, 60, &s.duration_s));
  BDX_RETURN_IF_ERROR(a.GetDouble("fs", s.sample_rate_hz, 1000, 1e6, &s.sample_rate_hz));
  BDX_RETURN_IF_ERROR(a.GetDouble("load-n", s.radial_load_n, 0, 1e7, &s.radial_load_n));
  BDX_RETURN_IF_ERROR(a.GetDouble("noise-g", s.noise_g_rms, 0, 1e3, &s.noise_g_rms));
  int seed = 0;
  BDX_RETURN_IF_ERROR(a.GetInt("seed", static_cast<int>(s.seed), 0, 2000000000, &seed));
  s.seed = seed == 0 ? s.seed : static_cast<uint64_t>(seed);  // 0: the default, as the RPC
  BDX_RETURN_IF_ERROR(a.GetInt("healthy-rows", s.healthy_rows, 0, 1000, &s.healthy_rows));
  s.version = a.Get("version");
  if (a.Has("calibration")) {
    std::ifstream in(a.Get("calibration"));
    if (!in) {
      return Status::InvalidArgument("--calibration " + a.Get("calibration") + ": cannot read");
    }
    std::ostringstream text;
    text << in.rdbuf();
    s.calibration_json = text.str();
    if (s.calibration_json.empty()) s.calibration_json = "{}";
  }
  std::string error;
  if (!s.IsValid(&error)) return Status::InvalidArgument(error);
  *spec = std::move(s);
  return Status::Ok();
}

}  // namespace bdx
