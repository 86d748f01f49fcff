#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "offline/calibrate_command.h"
#include "offline/simulate_command.h"

namespace bdx {
namespace {

struct Result {
  int code;
  std::string out, err;
};

Result RunCommand(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = RunSimulateCommand(args, out, err);
  return {code, out.str(), err.str()};
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("bdx_sim_cmd_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(SimulateCommand, WritesCsvWithHeaderAndOneRowPerSample) {
  const std::string path = TempPath("or.csv");
  const Result r = RunCommand({"--bearing", "6205-2RS", "--rpm", "1797", "--defect",
                               "outer:0.1778:0.2794@0", "--duration", "0.05", "--fs", "12000",
                               "--out", path, "--noise-g", "0.01", "--seed", "7"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("600 samples"), std::string::npos) << r.out;
  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "time_s,acceleration_g");
  int rows = 0;
  while (std::getline(in, line))
    if (!line.empty()) ++rows;
  EXPECT_EQ(rows, 600);
  std::filesystem::remove(path);
}

TEST(SimulateCommand, SameSeedGivesIdenticalWav) {
  const std::string a = TempPath("a.wav"), b = TempPath("b.wav");
  for (const std::string& p : {a, b}) {
    const Result r =
        RunCommand({"--rpm=1750", "--defect", "inner:0.3:0.1", "--defect", "ball:0.2:0.1",
                    "--duration", "0.05", "--fs", "12000", "--out", p, "--noise-g", "0.1"});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string ca((std::istreambuf_iterator<char>(fa)), {});
  const std::string cb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_GT(ca.size(), 600 * 4u);
  // Compare the sample data: libsndfile's PEAK chunk carries a write timestamp.
  const size_t da = ca.find("data"), db = cb.find("data");
  ASSERT_NE(da, std::string::npos);
  ASSERT_NE(db, std::string::npos);
  EXPECT_TRUE(ca.substr(da) == cb.substr(db)) << "sample data differ";
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(SimulateCommand, UsageErrorsExitTwoAndNameTheProblem) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::string out = TempPath("x.csv");
  const std::vector<Case> cases = {
      {{"--duration", "1", "--fs", "12000", "--out", out}, "--rpm is required"},
      {{"--rpm", "abc", "--duration", "1", "--fs", "12000", "--out", out}, "--rpm"},
      {{"--rpm", "1797", "--duration", "1", "--fs", "12000", "--out", out, "--defect",
        "cage:0.1:0.1"},
       "LOC must be outer, inner or ball"},
      {{"--rpm", "1797", "--duration", "1", "--fs", "12000", "--out", out, "--defect", "outer:0.1"},
       "LOC:WIDTH_MM:DEPTH_MM"},
      {{"--rpm", "1797", "--duration", "1", "--fs", "12000", "--out", "x.mp3"}, ".csv or .wav"},
      {{"--rpm", "1797", "--duration", "1", "--fs", "12000.5", "--out", "x.wav"}, "whole number"},
      {{"--bearing", "nope", "--rpm", "1797", "--duration", "1", "--fs", "12000", "--out", out},
       "unknown bearing"},
      {{"--rpm", "1797", "--bogus", "1"}, "unknown flag --bogus"},
      {{"--rpm", "1797", "--duration", "1", "--fs", "10", "--out", out}, "--fs"},
  };
  for (const Case& c : cases) {
    const Result r = RunCommand(c.args);
    EXPECT_EQ(r.code, 2) << c.needle;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(SimulateCommand, HelpPrintsUsageAndSucceeds) {
  const Result r = RunCommand({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--defect"), std::string::npos);
}

TEST(SimulateCommand, UnwritableOutputIsAFailure) {
  const Result r = RunCommand(
      {"--rpm", "1797", "--duration", "0.01", "--fs", "12000", "--out", "/nonexistent-dir/x.csv"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The "rms X g" of the command's summary line.
double PrintedRms(const std::string& out) {
  const size_t at = out.find("rms ");
  return at == std::string::npos ? -1 : std::stod(out.substr(at + 4));
}

TEST(SimulateCommand, CalibrationSetsTheHousingAndSuppliesTheFittedNoise) {
  const std::string cal = TempPath("cal.json");
  {
    std::ofstream f(cal);
    f << R"({"kind":"bdx_calibration/1","noise_g_rms":0.5,"simulator":)"
      << R"({"rayleigh_alpha_1_s":200,"support_radial_stiffness_n_m":5e7,)"
      << R"("support_tangential_stiffness_n_m":5e7}})";
  }
  const std::vector<std::string> base = {"--rpm", "1797", "--duration", "0.05", "--fs", "12000"};
  auto run = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    a.push_back("--out");
    a.push_back(out);
    return RunCommand(a);
  };
  const std::string plain = TempPath("plain.wav"), housing = TempPath("housing.wav"),
                    noisy = TempPath("noisy.wav");
  const Result a = run({"--noise-g", "0"}, plain);
  const Result b = run({"--noise-g", "0", "--calibration", cal}, housing);
  const Result c = run({"--calibration", cal}, noisy);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(ReadAll(plain), ReadAll(housing));  // another housing, another record
  // Without --noise-g the calibration's 0.5 g of fitted noise is added.
  EXPECT_LT(PrintedRms(b.out), 0.2) << b.out;
  EXPECT_NEAR(PrintedRms(c.out), std::hypot(PrintedRms(b.out), 0.5), 0.05) << c.out;
  // A calibration naming an unknown parameter is a usage error that names it.
  {
    std::ofstream f(cal);
    f << R"({"simulator":{"stiffness":1}})";
  }
  const Result bad = run({"--calibration", cal}, noisy);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("simulator.stiffness"), std::string::npos) << bad.err;
  EXPECT_EQ(run({"--calibration", TempPath("missing.json")}, noisy).code, 2);
  for (const std::string& p : {cal, plain, housing, noisy}) std::remove(p.c_str());
}

// A calibration with a background model colours the noise: the same seed gives another record
// than white noise, of the same RMS; a model fitted at another rate is refused.
TEST(SimulateCommand, CalibrationBackgroundColoursTheNoise) {
  const std::string white = TempPath("white.json"), coloured = TempPath("coloured.json");
  {
    std::ofstream f(white);
    f << R"({"kind":"bdx_calibration/1","noise_g_rms":0.5,"simulator":{}})";
    std::ofstream g(coloured);
    g << R"({"kind":"bdx_calibration/2","noise_g_rms":0.5,"simulator":{},)"
      << R"("background":{"model":"ar","sample_rate_hz":12000,"ar_coefficients":[1.2,-0.6]}})";
  }
  auto run = [&](const std::string& cal, const std::string& fs, const std::string& out) {
    return RunCommand(
        {"--rpm", "1797", "--duration", "1", "--fs", fs, "--calibration", cal, "--out", out});
  };
  const std::string a = TempPath("white.wav"), b = TempPath("coloured.wav");
  const Result ra = run(white, "12000", a), rb = run(coloured, "12000", b);
  ASSERT_EQ(ra.code, 0) << ra.err;
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_NE(ReadAll(a), ReadAll(b));
  EXPECT_NEAR(PrintedRms(rb.out), PrintedRms(ra.out), 0.1 * PrintedRms(ra.out)) << rb.out;
  const Result wrong_rate = run(coloured, "24000", b);
  EXPECT_EQ(wrong_rate.code, 2);
  EXPECT_NE(wrong_rate.err.find("12000"), std::string::npos) << wrong_rate.err;
  // Without a background (--noise-g 0) the model's rate does not matter.
  EXPECT_EQ(RunCommand({"--rpm", "1797", "--duration", "0.05", "--fs", "24000", "--noise-g", "0",
                        "--calibration", coloured, "--out", b})
                .code,
            0);
  for (const std::string& p : {white, coloured, a, b}) std::remove(p.c_str());
}

// calibrate's search ranges: LO:HI with 0 < LO < HI, named in the refusal, before any fit.
TEST(CalibrateCommand, RefusesASearchRangeThatIsNotLoBelowHi) {
  const std::string healthy = TempPath("healthy.csv");
  ASSERT_EQ(RunCommand({"--rpm", "1797", "--duration", "0.5", "--fs", "12000", "--out", healthy,
                        "--noise-g", "0.01"})
                .code,
            0);
  for (const auto& [flag, value] :
       std::vector<std::pair<std::string, std::string>>{{"--mount-hz", "5000:2000"},
                                                        {"--housing-radius-mm", "30"},
                                                        {"--housing-radius-mm", "x:40"}}) {
    std::ostringstream out, err;
    EXPECT_EQ(
        RunCalibrateCommand({healthy, "--rpm", "1797", "--fs", "12000", flag, value}, out, err), 2)
        << flag << " " << value;
    EXPECT_NE(err.str().find(flag + " must be LO:HI"), std::string::npos) << err.str();
  }
  std::remove(healthy.c_str());
}

}  // namespace
}  // namespace bdx
