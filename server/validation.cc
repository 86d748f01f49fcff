#include "server/validation.h"

#include <cmath>
#include <sstream>

namespace bdx {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

bool WindowLimits::IsValid(std::string* error) const {
  if (!(min_duration_s > 0 && max_duration_s >= min_duration_s)) {
    *error = "window duration limits must satisfy 0 < min <= max";
    return false;
  }
  if (!(min_sample_rate_hz > 0 && max_sample_rate_hz >= min_sample_rate_hz)) {
    *error = "sample rate limits must satisfy 0 < min <= max";
    return false;
  }
  if (!(min_shaft_speed_rpm > 0 && max_shaft_speed_rpm >= min_shaft_speed_rpm)) {
    *error = "shaft speed limits must satisfy 0 < min <= max";
    return false;
  }
  return true;
}

Status ValidateWindow(const WindowView& w, const WindowLimits& limits) {
  // Rate first: the duration checks need it.
  if (!std::isfinite(w.sample_rate_hz) || w.sample_rate_hz <= 0) {
    return Status::InvalidArgument("window.sample_rate_hz must be a positive number of Hz, got " +
                                   Num(w.sample_rate_hz));
  }
  if (w.sample_rate_hz < limits.min_sample_rate_hz ||
      w.sample_rate_hz > limits.max_sample_rate_hz) {
    return Status::InvalidArgument(
        "window.sample_rate_hz must be in [" + Num(limits.min_sample_rate_hz) + ", " +
        Num(limits.max_sample_rate_hz) + "] Hz, got " + Num(w.sample_rate_hz));
  }
  if (!std::isfinite(w.shaft_speed_rpm) || w.shaft_speed_rpm <= 0) {
    return Status::InvalidArgument("window.shaft_speed_rpm must be a positive number of rpm, got " +
                                   Num(w.shaft_speed_rpm));
  }
  if (w.shaft_speed_rpm < limits.min_shaft_speed_rpm ||
      w.shaft_speed_rpm > limits.max_shaft_speed_rpm) {
    return Status::InvalidArgument(
        "window.shaft_speed_rpm must be in [" + Num(limits.min_shaft_speed_rpm) + ", " +
        Num(limits.max_shaft_speed_rpm) + "] rpm, got " + Num(w.shaft_speed_rpm));
  }
  if (w.num_samples == 0 || w.samples == nullptr) {
    return Status::InvalidArgument("window.samples is empty");
  }
  const double duration_s = static_cast<double>(w.num_samples) / w.sample_rate_hz;
  // Small tolerance: a window of exactly the minimum length must pass despite rounding.
  if (duration_s < limits.min_duration_s * (1 - 1e-9)) {
    return Status::InvalidArgument("window.samples is too short: " + std::to_string(w.num_samples) +
                                   " samples at " + Num(w.sample_rate_hz) + " Hz is " +
                                   Num(duration_s) + " s, the minimum is " +
                                   Num(limits.min_duration_s) + " s");
  }
  if (duration_s > limits.max_duration_s * (1 + 1e-9)) {
    return Status::InvalidArgument("window.samples is too long: " + std::to_string(w.num_samples) +
                                   " samples at " + Num(w.sample_rate_hz) + " Hz is " +
                                   Num(duration_s) + " s, the maximum is " +
                                   Num(limits.max_duration_s) + " s");
  }
  for (size_t i = 0; i < w.num_samples; ++i) {
    if (!std::isfinite(w.samples[i])) {
      return Status::InvalidArgument("window.samples[" + std::to_string(i) + "] is " +
                                     (std::isnan(w.samples[i]) ? "NaN" : "infinite") +
                                     "; every sample must be finite");
    }
  }
  return Status::Ok();
}

}  // namespace bdx
