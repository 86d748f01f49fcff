#include "server/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace bdx {
namespace {

struct Case {
  const char* name;
  size_t n;
  double fs, rpm;
  float poison;  // written at index 5 when not 0
  Status::Code code;
  const char* substring;
};

TEST(ValidateWindow, EachBadFieldGetsItsCodeAndAMessageNamingIt) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Case cases[] = {
      {"ok", 12000, 12000, 1797, 0, Status::Code::kOk, ""},
      {"nan", 12000, 12000, 1797, nan, Status::Code::kInvalidArgument, "samples[5] is NaN"},
      {"inf", 12000, 12000, 1797, inf, Status::Code::kInvalidArgument, "samples[5] is infinite"},
      {"empty", 0, 12000, 1797, 0, Status::Code::kInvalidArgument, "samples is empty"},
      {"short", 1199, 12000, 1797, 0, Status::Code::kInvalidArgument, "too short"},
      {"long", 120001, 12000, 1797, 0, Status::Code::kInvalidArgument, "too long"},
      {"rate0", 12000, 0, 1797, 0, Status::Code::kInvalidArgument, "sample_rate_hz"},
      {"rate_high", 12000, 1e7, 1797, 0, Status::Code::kInvalidArgument, "200000"},
      {"rpm_negative", 12000, 12000, -5, 0, Status::Code::kInvalidArgument, "shaft_speed_rpm"},
      {"rpm_absurd", 12000, 12000, 1e6, 0, Status::Code::kInvalidArgument, "30000"},
  };
  const WindowLimits limits;  // 0.1 .. 10 s
  for (const Case& c : cases) {
    std::vector<float> samples(c.n, 0.01f);
    if (c.poison != 0 && c.n > 5) samples[5] = c.poison;
    WindowView w;
    w.samples = samples.data();
    w.num_samples = samples.size();
    w.sample_rate_hz = c.fs;
    w.shaft_speed_rpm = c.rpm;
    Status s = ValidateWindow(w, limits);
    EXPECT_EQ(s.code(), c.code) << c.name << ": " << s.ToString();
    EXPECT_NE(s.message().find(c.substring), std::string::npos) << c.name << ": " << s.message();
  }
}

TEST(ValidateWindow, ExactMinimumAndMaximumDurationsPass) {
  const WindowLimits limits;
  for (size_t n : {size_t{1200}, size_t{120000}}) {
    std::vector<float> samples(n, 0.0f);
    WindowView w{samples.data(), n, 12000, 1797};
    EXPECT_TRUE(ValidateWindow(w, limits).ok()) << n;
  }
}

}  // namespace
}  // namespace bdx
