// The speed search without a tachometer (engine/dsp/speed_estimate.h) on the CWRU
// recordings: every 1-s window, from a nominal speed of 1750 rpm (the middle of the rig's
// 1730-1797 rpm), against the speed each file records (X<nnn>RPM).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/dsp/speed_estimate.h"
#include "engine/io/signal_file.h"
#include "tests/cwru_data.h"

namespace bdx {
namespace {

TEST(SpeedEstimateCwru, MostWindowsLandWithinOnePercentOfTheRecordedSpeed) {
  if (!testing::CwruAvailable()) {
    if (testing::CwruRequired()) FAIL() << "CWRU data missing at " << testing::CwruDir();
    GTEST_SKIP() << "CWRU data missing at " << testing::CwruDir();
  }
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  int windows = 0, within = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::CwruDir())) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".mat") continue;
    ReadOptions ro;
    ro.sample_rate_hz = name.rfind("48k_", 0) == 0 ? 48000 : 12000;
    Recording rec;
    ASSERT_TRUE(ReadMatFile(entry.path().string(), ro, &rec).ok()) << name;
    if (rec.shaft_speed_rpm <= 0) continue;
    const size_t w = static_cast<size_t>(ro.sample_rate_hz);
    std::vector<float> x(w);
    for (size_t start = 0; start + w <= rec.samples_g.size(); start += w) {
      for (size_t i = 0; i < w; ++i) x[i] = static_cast<float>(rec.samples_g[start + i]);
      SpeedEstimate e;
      ASSERT_TRUE(EstimateShaftSpeed(x.data(), w, ro.sample_rate_hz, 1750, g, {}, &e).ok());
      ++windows;
      within += std::abs(e.shaft_speed_rpm - rec.shaft_speed_rpm) <= 0.01 * rec.shaft_speed_rpm;
    }
  }
  ASSERT_GT(windows, 100);
  std::printf("speed within 1%% of the recorded rpm: %d of %d windows (%.1f %%)\n", within, windows,
              100.0 * within / windows);
  EXPECT_GE(within, 0.95 * windows);  // 96.2 % reached (175 of 182)
}

}  // namespace
}  // namespace bdx
