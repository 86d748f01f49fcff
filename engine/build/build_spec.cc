#include "engine/build/build_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "engine/core/limits.h"
#include "engine/sim/background.h"  // ArProcessGain: a background colouring must be stable

namespace bdx {
namespace {

std::string Num(double v) { return SpecNumber(v); }

}  // namespace

// A JSON string literal (quotes, backslashes and control characters escaped).
std::string JsonString(const std::string& v) {
  std::string o = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string SpecNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

bool WidthGrid::IsValid(std::string* error) const {
  if (!std::isfinite(start_mm) || !std::isfinite(stop_mm) || !std::isfinite(step_mm)) {
    *error = "widths: start, stop and step must be finite";
    return false;
  }
  if (start_mm <= 0) {
    *error =
        "widths: start_mm must be > 0 (a defect of width 0 is a healthy bearing; use "
        "healthy_rows), got " +
        Num(start_mm);
    return false;
  }
  if (stop_mm < start_mm) {
    *error = "widths: stop_mm " + Num(stop_mm) + " is below start_mm " + Num(start_mm);
    return false;
  }
  if (step_mm <= 0) {
    *error = "widths: step_mm must be > 0, got " + Num(step_mm);
    return false;
  }
  if ((stop_mm - start_mm) / step_mm > 100000) {
    *error = "widths: more than 100000 widths";
    return false;
  }
  return true;
}

std::vector<double> WidthGrid::Values() const {
  std::vector<double> v;
  const int64_t n = static_cast<int64_t>(std::floor((stop_mm - start_mm) / step_mm + 1e-9)) + 1;
  for (int64_t i = 0; i < n; ++i) {
    // Rounded to 1 nm so that 0.05 + 2·0.05 is stored as 0.15, not 0.15000000000000002.
    v.push_back(std::round((start_mm + static_cast<double>(i) * step_mm) * 1e6) / 1e6);
  }
  return v;
}

Status WidthGrid::Parse(const std::string& text, WidthGrid* out) {
  std::vector<double> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == nullptr || *end != '\0') {
      return Status::InvalidArgument("widths '" + text + "': '" + item + "' is not a number");
    }
    parts.push_back(v);
  }
  WidthGrid g;
  if (parts.size() == 1) {
    g = {parts[0], parts[0], 1.0};
  } else if (parts.size() == 3) {
    g = {parts[0], parts[1], parts[2]};
  } else {
    return Status::InvalidArgument("widths '" + text + "' must be START:STOP:STEP (mm)");
  }
  std::string error;
  if (!g.IsValid(&error)) return Status::InvalidArgument(error);
  *out = g;
  return Status::Ok();
}

bool BuildSpec::IsValid(std::string* error) const {
  if (bearing.empty()) {
    *error = "bearing is empty";
    return false;
  }
  std::set<int> seen_loc;
  for (Location l : locations) {
    if (l == Location::kNone) {
      *error = "locations: 'none' is not a defect location (use healthy_rows)";
      return false;
    }
    if (!seen_loc.insert(static_cast<int>(l)).second) {
      *error = "locations: " + std::string(LocationToString(l)) + " is listed twice";
      return false;
    }
  }
  if (!locations.empty() && !widths.IsValid(error)) return false;
  if (!range_table.IsValid(error)) return false;
  if (!locations.empty()) {
    for (double w : widths.Values()) {
      RangeCode rc;
      Status s = range_table.CodeForWidth(w, &rc);
      if (!s.ok()) {
        *error = "widths: " + s.message();
        return false;
      }
    }
  }
  if (!std::isfinite(depth_mm) || depth_mm <= 0 || depth_mm > 10) {
    *error = "depth_mm must be in (0, 10], got " + Num(depth_mm);
    return false;
  }
  if (!std::isfinite(defect_angle_deg)) {
    *error = "defect_angle_deg must be finite";
    return false;
  }
  if (outer_angles_deg.size() > 36) {
    *error =
        "outer_angles_deg: at most 36 positions, got " + std::to_string(outer_angles_deg.size());
    return false;
  }
  std::set<double> seen_angle;
  for (double a : outer_angles_deg) {
    if (!(a >= 0 && a < 360)) {
      *error = "outer_angles_deg: " + Num(a) + " is not in [0, 360) degrees";
      return false;
    }
    if (!seen_angle.insert(a).second) {
      *error = "outer_angles_deg: " + Num(a) + " is listed twice";
      return false;
    }
  }
  if (shaft_speeds_rpm.empty()) {
    *error = "shaft_speeds_rpm is empty";
    return false;
  }
  std::set<double> seen_rpm;
  for (double r : shaft_speeds_rpm) {
    if (!std::isfinite(r) || r < limits::kMinShaftSpeedRpm || r > limits::kMaxShaftSpeedRpm) {
      *error = "shaft_speeds_rpm: " + Num(r) + " is not in [" + Num(limits::kMinShaftSpeedRpm) +
               ", " + Num(limits::kMaxShaftSpeedRpm) + "]";
      return false;
    }
    if (!seen_rpm.insert(r).second) {
      *error = "shaft_speeds_rpm: " + Num(r) + " is listed twice";
      return false;
    }
  }
  if (!std::isfinite(radial_load_n) || radial_load_n < 0) {
    *error = "radial_load_n must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(duration_s) || duration_s <= 0 || duration_s > 60) {
    *error = "duration_s must be in (0, 60], got " + Num(duration_s);
    return false;
  }
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz < limits::kMinSampleRateHz ||
      sample_rate_hz > limits::kMaxSampleRateHz) {
    *error = "sample_rate_hz must be in [" + Num(limits::kMinSampleRateHz) + ", " +
             Num(limits::kMaxSampleRateHz) + "] Hz, got " + Num(sample_rate_hz);
    return false;
  }
  // One row's record is held in memory (with its feature buffers) while it is analysed.
  if (duration_s * sample_rate_hz > limits::kMaxSimulatedSamples) {
    *error = "duration_s * sample_rate_hz must be <= " + Num(limits::kMaxSimulatedSamples) +
             " samples per row (got " + Num(duration_s * sample_rate_hz) +
             "): shorten --duration or lower --fs";
    return false;
  }
  if (!std::isfinite(noise_g_rms) || noise_g_rms < 0) {
    *error = "noise_g_rms must be finite and >= 0";
    return false;
  }
  if (double gain = 0; noise_ar.size() > 512 || !ArProcessGain(noise_ar, &gain).ok()) {
    *error = "noise_ar must be a stable AR filter of at most 512 coefficients";
    return false;
  }
  if (healthy_rows < 0 || healthy_rows > 1000) {
    *error = "healthy_rows must be in [0, 1000], got " + std::to_string(healthy_rows);
    return false;
  }
  const size_t first = calibration_json.find_first_not_of(" \t\r\n");
  const size_t last = calibration_json.find_last_not_of(" \t\r\n");
  if (!calibration_json.empty() && (first == std::string::npos || calibration_json[first] != '{' ||
                                    calibration_json[last] != '}')) {
    *error = "calibration_json must be a JSON object";
    return false;
  }
  if (RowCount() == 0) {
    *error = "the spec produces no rows (no locations and healthy_rows = 0)";
    return false;
  }
  return true;
}

std::vector<double> BuildSpec::OuterAngles() const {
  return outer_angles_deg.empty() ? std::vector<double>{defect_angle_deg} : outer_angles_deg;
}

int64_t BuildSpec::RowCount(int shard_index, int shard_count) const {
  const int64_t widths_n = locations.empty() ? 0 : static_cast<int64_t>(widths.Values().size());
  int64_t location_grids = 0;  // width grids per condition: one per location, outer per angle
  for (Location l : locations) {
    location_grids += l == Location::kOuterRace ? static_cast<int64_t>(OuterAngles().size()) : 1;
  }
  const int64_t per_condition = healthy_rows + location_grids * widths_n;
  // Grid indices 0..per_condition-1 with index % count == shard.
  const int64_t in_shard = shard_count <= 1
                               ? per_condition
                               : (per_condition - shard_index + shard_count - 1) / shard_count;
  return static_cast<int64_t>(shaft_speeds_rpm.size()) * std::max<int64_t>(in_shard, 0);
}

std::string ShardedBuildVersion(const BuildSpec& spec) {
  if (!spec.version.empty()) return spec.version;
  uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bit
  for (unsigned char c : spec.ToJson()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return spec.bearing + "-" + hex;
}

std::string BuildSpec::ToJson() const {
  std::ostringstream o;
  o << "{\"bearing\":" << JsonString(bearing) << ",\"locations\":[";
  for (size_t i = 0; i < locations.size(); ++i) {
    o << (i ? "," : "") << '"' << LocationToString(locations[i]) << '"';
  }
  o << "],\"widths_mm\":{\"start\":" << Num(widths.start_mm) << ",\"stop\":" << Num(widths.stop_mm)
    << ",\"step\":" << Num(widths.step_mm) << "}"
    << ",\"depth_mm\":" << Num(depth_mm) << ",\"defect_angle_deg\":" << Num(defect_angle_deg);
  if (!outer_angles_deg.empty()) {  // absent when one position, so older specs read back unchanged
    o << ",\"outer_angles_deg\":[";
    for (size_t i = 0; i < outer_angles_deg.size(); ++i) {
      o << (i ? "," : "") << Num(outer_angles_deg[i]);
    }
    o << "]";
  }
  o << ",\"shaft_speeds_rpm\":[";
  for (size_t i = 0; i < shaft_speeds_rpm.size(); ++i) {
    o << (i ? "," : "") << Num(shaft_speeds_rpm[i]);
  }
  o << "],\"radial_load_n\":" << Num(radial_load_n) << ",\"duration_s\":" << Num(duration_s)
    << ",\"sample_rate_hz\":" << Num(sample_rate_hz) << ",\"noise_g_rms\":" << Num(noise_g_rms);
  if (!noise_ar.empty()) {  // absent when white, so that older specs read back unchanged
    o << ",\"noise_ar\":[";
    for (size_t i = 0; i < noise_ar.size(); ++i) o << (i ? "," : "") << Num(noise_ar[i]);
    o << "]";
  }
  o << ",\"seed\":" << seed << ",\"healthy_rows\":" << healthy_rows
    << ",\"calibration\":" << (calibration_json.empty() ? "{}" : calibration_json)
    << ",\"range_codes\":[";
  const auto& codes = range_table.codes();
  for (size_t i = 0; i < codes.size(); ++i) {
    o << (i ? "," : "") << "{\"code\":" << codes[i].code
      << ",\"lower_mm\":" << Num(codes[i].lower_mm) << ",\"upper_mm\":" << Num(codes[i].upper_mm)
      << ",\"upper_inclusive\":" << (codes[i].upper_inclusive ? "true" : "false") << "}";
  }
  o << "]}";
  return o.str();
}

}  // namespace bdx
