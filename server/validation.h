// Checks a window before any work is done on it, so that every user error comes back as
// INVALID_ARGUMENT / NOT_FOUND with a message naming the field and the violated limit.
#ifndef BEARINGDX_SERVER_VALIDATION_H_
#define BEARINGDX_SERVER_VALIDATION_H_

#include <cstddef>
#include <string>

#include "engine/core/limits.h"
#include "engine/core/status.h"

namespace bdx {

struct WindowLimits {
  double min_duration_s = 0.1;   // shorter windows cannot resolve the fault lines
  double max_duration_s = 10.0;  // protects memory and latency
  // Rate and speed ranges: engine/core/limits.h.
  double min_sample_rate_hz = limits::kMinSampleRateHz;
  double max_sample_rate_hz = limits::kMaxSampleRateHz;
  double min_shaft_speed_rpm = limits::kMinShaftSpeedRpm;
  double max_shaft_speed_rpm = limits::kMaxShaftSpeedRpm;
  bool IsValid(std::string* error) const;
};

// The fields of a Window (bearingdx.v1.Window) that validation looks at.
struct WindowView {
  const float* samples = nullptr;  // acceleration, g
  size_t num_samples = 0;
  double sample_rate_hz = 0;
  double shaft_speed_rpm = 0;
};

// OK, or InvalidArgument (samples empty, too short, too long, NaN/Inf at an index; rate or
// speed out of range). Field names are those of the proto, prefixed "window.". The bearing is
// resolved against the database's table (DatabaseRegistry::ResolveBearing).
Status ValidateWindow(const WindowView& w, const WindowLimits& limits);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_VALIDATION_H_
