// Real data: `diagctl calibrate` on the CWRU normal baseline (healthy, 48 kHz, decimated to
// 12 kHz) lowers the J-divergence between the simulated and measured healthy spectra, and its
// --out file is a calibration JSON the server accepts. Skipped when the recordings are absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
                               {"calibrate", file, "--fs", "48000", "--global-evaluations", "100",
                                "--local-evaluations", "100", "--record-s", "0.5", "--row-s", "2",
                                "--axial-preload-n", "motor", "--json", "--out", out},
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double j0 = JsonNumberField(r.out, "j_divergence_start");
  const double j1 = JsonNumberField(r.out, "j_divergence");
  EXPECT_GT(j0, 0) << r.out;
  EXPECT_LT(j1, j0) << r.out;
  // The row the database would get (model + the record's AR background) is at least 2x closer
  // to the recording than the uncalibrated model with white noise (measured: 0.10 vs 0.82).
  const double row0 = JsonNumberField(r.out, "j_row_start_white");
  const double row1 = JsonNumberField(r.out, "j_row");
  EXPECT_GT(row0, 0) << r.out;
  EXPECT_LT(row1, 0.5 * row0) << r.out;
  // Band by band (500-1000-2000-3000-4000-5500 Hz) the calibrated row's power is within 3 dB
  // of the recording's (measured: within 0.3 dB where the fitted model stays under the
  // recording, 1.3 dB in 1-2 kHz where its own vibration exceeds it). 100 + 100 evaluations
  // reach the J of the full 1500-evaluation search (0.2293) in 10 s.
  int bands = 0;
  for (size_t at = r.out.find("\"measured_db\":"); at != std::string::npos;
       at = r.out.find("\"measured_db\":", at + 1), ++bands) {
    const std::string rest = r.out.substr(at);
    const double measured = JsonNumberField(rest, "measured_db");
    const double row = JsonNumberField(rest, "row_db");
    EXPECT_NEAR(row, measured, 3.0) << rest.substr(0, 200);
  }
  EXPECT_EQ(bands, 5) << r.out;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"fitted_on\":\"healthy recording\""), std::string::npos);
  EXPECT_NE(text.str().find("\"rayleigh_alpha_1_s\":"), std::string::npos);
  EXPECT_NE(text.str().find("\"sensor_mount_hz\":"), std::string::npos);
  EXPECT_NE(text.str().find("\"background\":{\"model\":\"ar\""), std::string::npos);
  // The a-priori model options, and where they come from: the 1.5 % slip by default, and for
  // the 6205's 25-mm bore SKF's motor preload of 187.5 N.
  EXPECT_NE(text.str().find("\"cage_slip_jitter\":0.015"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"axial_preload_n\":187.5"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"pit_contact_ellipse\":true"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"a_priori\":\"simulator.cage_slip_jitter"), std::string::npos);
}

TEST(JobsCalibrate, HelpAndUsageErrors) {
  TempDir dir;
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"calibrate", "--help"}, dir.path()).exit_code, 0);
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"calibrate"}, dir.path()).exit_code, 2);
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"calibrate", dir.File("missing.mat")}, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.mat"), std::string::npos) << r.err;
  // A bad a-priori option is a usage error naming its flag, before any file is read.
  const std::vector<std::pair<std::string, std::string>> bad = {{"--axial-preload-n", "-1"},
                                                                {"--axial-preload-n", "big"},
                                                                {"--pit-model", "cone"},
                                                                {"--cage-slip", "0.5"}};
  for (const auto& [flag, value] : bad) {
    r = RunCommand(BDX_DIAGCTL_PATH, {"calibrate", "x.mat", flag, value}, dir.path());
    EXPECT_EQ(r.exit_code, 2) << flag << " " << value;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
  }
}

TEST(JobsCalibrate, TakesARecordAtAnyRateAboveTheModelsAndRefusesOneBelow) {
  // A healthy record at 20 kHz (not a multiple of the model's 12 kHz: IMS-style recorders) is
  // resampled and fitted; one at 10 kHz lacks the top of the fitted bands and is refused.
  TempDir dir;
  for (const char* fs : {"20000", "10000"}) {
    const std::string csv = dir.File(std::string("healthy-") + fs + ".csv");
    CommandResult sim = RunCommand(BDX_DIAGCTL_PATH,
                                   {"simulate", "--rpm", "1797", "--duration", "1", "--fs", fs,
                                    "--noise-g", "0.05", "--out", csv},
                                   dir.path());
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    CommandResult r = RunCommand(
        BDX_DIAGCTL_PATH,
        {"calibrate", csv, "--rpm", "1797", "--max-evaluations", "6", "--record-s", "0.5",
         "--row-s", "0", "--ar-max-order", "32", "--ar-segment", "1024", "--seconds", "1"},
        dir.path());
    if (std::string(fs) == "20000") {
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_NE(r.out.find("20000 Hz brought to 12000 Hz"), std::string::npos) << r.out;
    } else {
      EXPECT_EQ(r.exit_code, 1) << r.out;
      EXPECT_NE(r.err.find("10000 Hz is below the model's 12000 Hz"), std::string::npos) << r.err;
    }
  }
}

}  // namespace
}  // namespace bdx::testing
