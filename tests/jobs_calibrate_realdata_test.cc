// Real data: `diagctl calibrate` on the CWRU normal baseline (healthy, 48 kHz, decimated to
// 12 kHz) lowers the J-divergence between the simulated and measured healthy spectra, and its
// --out file is a calibration JSON the server accepts. Skipped when the recordings are absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/cwru_data.h"
#include "tests/service_process.h"

namespace bdx::testing {
namespace {

// The number after "key": in a one-line JSON object (NaN when absent).
double JsonNumberField(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

TEST(JobsCalibrateRealData, CalibrationOnTheNormalBaselineLowersJ) {
  BDX_REQUIRE_CWRU();
  const std::string file = CwruFile("48k_Normal_0_97_part1.mat");
  if (!std::ifstream(file)) GTEST_SKIP() << file << " not found";
  TempDir dir;
  const std::string out = dir.File("calibration.json");
  CommandResult r = RunCommand(BDX_DIAGCTL_PATH,
                               {"calibrate", file, "--fs", "48000", "--max-evaluations", "10",
                                "--record-s", "0.3", "--json", "--out", out},
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double j0 = JsonNumberField(r.out, "j_divergence_start");
  const double j1 = JsonNumberField(r.out, "j_divergence");
  EXPECT_GT(j0, 0) << r.out;
  EXPECT_LT(j1, j0) << r.out;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"fitted_on\":\"healthy recording\""), std::string::npos);
  EXPECT_NE(text.str().find("\"rayleigh_alpha_1_s\":"), std::string::npos);
}

TEST(JobsCalibrate, HelpAndUsageErrors) {
  TempDir dir;
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"calibrate", "--help"}, dir.path()).exit_code, 0);
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"calibrate"}, dir.path()).exit_code, 2);
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"calibrate", dir.File("missing.mat")}, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.mat"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace bdx::testing
