#include "client/regenerate_flags.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace bdx {

namespace pb = bearingdx::v1;

const std::vector<FlagSpec>& RegenerationSpecFlags() {
  static const std::vector<FlagSpec> flags = {
      {"bearing", "B", "bearing designation, e.g. 6205-2RS (required)"},
      {"widths", "START:STOP:STEP", "defect widths, mm, inclusive (required)"},
      {"rpm", "R1,R2,...", "shaft speeds, rpm: one operating condition each (required)"},
      {"locations", "L1,L2", "defect locations: inner,outer,ball [all three]"},
      {"depth-mm", "H", "defect depth, mm [0.2794]"},
      {"duration", "S", "simulated record per row, s [1]"},
      {"fs", "HZ", "simulated sample rate, Hz [12000]"},
      {"load-n", "N", "extra radial load, N [0]"},
      {"noise-g", "G", "additive measurement noise, g RMS [the calibration's noise_g_rms, else 0]"},
      {"seed", "N", "base of the per-row seeds [1]"},
      {"healthy-rows", "N", "healthy rows per condition [2]"},
      {"version", "V", "the new build's version [<bearing>-<UTC time>]"},
      {"calibration", "FILE", "calibration JSON (diagctl calibrate --out) stored with the build"},
  };
  return flags;
}

std::vector<FlagSpec> ConcatFlags(const std::vector<FlagSpec>& a, const std::vector<FlagSpec>& b) {
  std::vector<FlagSpec> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

namespace {

Status SplitList(const std::string& text, const std::string& flag, std::vector<std::string>* out) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) return Status::InvalidArgument("--" + flag + " '" + text + "': empty item");
    out->push_back(item);
  }
  if (out->empty()) return Status::InvalidArgument("--" + flag + " is empty");
  return Status::Ok();
}

Status ParseNumber(const std::string& text, const std::string& flag, double* out) {
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(*out)) {
    return Status::InvalidArgument("--" + flag + ": '" + text + "' is not a number");
  }
  return Status::Ok();
}

}  // namespace

Status RegenerationRequestFromArgs(const ParsedArgs& a, pb::StartRegenerationRequest* r) {
  if (!a.Has("bearing")) return Status::InvalidArgument("--bearing B is required");
  if (!a.Has("widths")) return Status::InvalidArgument("--widths START:STOP:STEP is required");
  if (!a.Has("rpm")) return Status::InvalidArgument("--rpm R1,R2,... is required");
  r->set_bearing(a.Get("bearing"));
  // START:STOP:STEP or one width.
  std::vector<double> w;
  std::stringstream ss(a.Get("widths"));
  std::string item;
  while (std::getline(ss, item, ':')) {
    double v = 0;
    BDX_RETURN_IF_ERROR(ParseNumber(item, "widths", &v));
    w.push_back(v);
  }
  if (w.size() == 1) w = {w[0], w[0], 1.0};
  if (w.size() != 3) return Status::InvalidArgument("--widths must be START:STOP:STEP (mm)");
  r->mutable_widths()->set_start_mm(w[0]);
  r->mutable_widths()->set_stop_mm(w[1]);
  r->mutable_widths()->set_step_mm(w[2]);
  std::vector<std::string> items;
  BDX_RETURN_IF_ERROR(SplitList(a.Get("rpm"), "rpm", &items));
  for (const std::string& s : items) {
    double v = 0;
    BDX_RETURN_IF_ERROR(ParseNumber(s, "rpm", &v));
    r->add_shaft_speed_rpm(v);
  }
  if (a.Has("locations")) {
    items.clear();
    BDX_RETURN_IF_ERROR(SplitList(a.Get("locations"), "locations", &items));
    for (const std::string& s : items) {
      if (s == "inner") {
        r->add_locations(pb::LOCATION_INNER_RACE);
      } else if (s == "outer") {
        r->add_locations(pb::LOCATION_OUTER_RACE);
      } else if (s == "ball") {
        r->add_locations(pb::LOCATION_BALL);
      } else {
        return Status::InvalidArgument("--locations: '" + s + "' is not inner, outer or ball");
      }
    }
  }
  double v = 0;
  BDX_RETURN_IF_ERROR(a.GetDouble("depth-mm", 0, 1e-6, 10, &v));
  r->set_depth_mm(v);
  BDX_RETURN_IF_ERROR(a.GetDouble("duration", 0, 1e-3, 60, &v));
  r->set_duration_s(v);
  BDX_RETURN_IF_ERROR(a.GetDouble("fs", 0, 1000, 1e6, &v));
  r->set_sample_rate_hz(v);
  if (a.Has("load-n")) {
    BDX_RETURN_IF_ERROR(a.GetDouble("load-n", 0, 0, 1e7, &v));
    r->add_radial_load_n(v);
  }
  BDX_RETURN_IF_ERROR(a.GetDouble("noise-g", 0, 0, 1e3, &v));
  r->set_noise_g_rms(v);
  int seed = 0;
  BDX_RETURN_IF_ERROR(a.GetInt("seed", 0, 0, 2000000000, &seed));
  r->set_seed(static_cast<uint64_t>(seed));
  if (a.Has("healthy-rows")) {
    int h = 0;
    BDX_RETURN_IF_ERROR(a.GetInt("healthy-rows", 2, 0, 1000, &h));
    r->set_healthy_rows(h);
  }
  r->set_version(a.Get("version"));
  if (a.Has("calibration")) {
    std::ifstream in(a.Get("calibration"));
    if (!in)
      return Status::InvalidArgument("--calibration " + a.Get("calibration") + ": cannot read");
    std::ostringstream text;
    text << in.rdbuf();
    r->set_calibration_json(text.str());
  }
  return Status::Ok();
}

}  // namespace bdx
