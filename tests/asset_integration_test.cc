// Per-asset healthy baselines end to end (issue 14 item 6), with real diagd and diagctl
// processes serving the shipped database: register a healthy baseline, then the asset's other
// healthy windows are answered none, a faulty recording of the same bearing type is located
// (each answer naming the baseline that served), and `asset history` lists both. The CWRU
// recordings when present (the normal record 97, 48 kHz: its first 1.5 s are the baseline,
// the rest the other healthy windows; inner-race record 209, 12 kHz, the fault); simulated
// ones (diagctl simulate) when absent, except under CI=true, where absence fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/signal_file.h"
#include "engine/io/signal_writer.h"
#include "tests/cwru_data.h"
#include "tests/service_process.h"

namespace bdx::testing {
namespace {

// The baseline's windows and the other healthy windows: 0.25 s, since the CWRU normal record
// is only 2.5 s long. The faulty recording is diagnosed in diagctl's default 1-s windows (the
// asset's thresholds, from shorter windows' wider spread, are then if anything cautious).
constexpr char kWindowS[] = "0.25";

struct AssetRecordings {
  std::string baseline, healthy, faulty;
  std::string faulty_location;  // "inner" or "outer"
};

// Writes samples [from, to) of `rec` as a WAV that carries its rate and speed.
void WriteSlice(const Recording& rec, double rpm, size_t from, size_t to, const std::string& path) {
  const std::vector<double> part(rec.samples_g.begin() + from, rec.samples_g.begin() + to);
  ASSERT_TRUE(WriteSignalFile(path, part, rec.sample_rate_hz, rpm).ok()) << path;
}

void Prepare(const TempDir& dir, AssetRecordings* r) {
  if (CwruAvailable()) {
    ReadOptions o;
    o.sample_rate_hz = 48000;
    Recording normal;
    ASSERT_TRUE(ReadSignalFile(CwruFile("48k_Normal_0_97_part1.mat"), o, &normal).ok());
    const size_t split = static_cast<size_t>(1.5 * normal.sample_rate_hz);
    r->baseline = dir.File("baseline.wav");
    r->healthy = dir.File("healthy.wav");
    ASSERT_NO_FATAL_FAILURE(WriteSlice(normal, 1796, 0, split, r->baseline));
    ASSERT_NO_FATAL_FAILURE(WriteSlice(normal, 1796, split, normal.samples_g.size(), r->healthy));
    r->faulty = CwruFile("12k_Drive_End_IR021_0_209.mat");  // rate and speed: MANIFEST.tsv
    r->faulty_location = "inner";
    return;
  }
  ASSERT_FALSE(CwruRequired()) << "CI=true but the CWRU recordings are not at '" << CwruDir()
                               << "' (set BEARINGDX_CWRU_DIR)";
  std::cerr << "CWRU recordings absent: simulated recordings stand in\n";
  const std::vector<std::string> common = {"simulate", "--rpm", "1797", "--fs", "12000"};
  const struct {
    std::string* path;
    std::string name, duration, seed, defect;
  } runs[] = {{&r->baseline, "baseline.wav", "1.5", "11", ""},
              {&r->healthy, "healthy.wav", "1", "12", ""},
              {&r->faulty, "faulty.wav", "1", "13", "outer:0.3:0.2"}};
  for (const auto& run : runs) {
    *run.path = dir.File(run.name);
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--duration", run.duration, "--seed", run.seed, "--out", *run.path});
    if (!run.defect.empty()) args.insert(args.end(), {"--defect", run.defect});
    const CommandResult c = RunCommand(BDX_DIAGCTL_PATH, args, dir.path());
    ASSERT_EQ(c.exit_code, 0) << c.err;
  }
  r->faulty_location = "outer";
}

// The JSON lines of `out` that hold `key` (e.g. "\"window\":").
std::vector<std::string> LinesWith(const std::string& out, const std::string& key) {
  std::vector<std::string> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.find(key) != std::string::npos) lines.push_back(line);
  }
  return lines;
}

class AssetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_.File("admin.token")) << "asset-admin-secret\n";
    std::filesystem::permissions(dir_.File("admin.token"), std::filesystem::perms::owner_read,
                                 std::filesystem::perm_options::replace);
    std::string error;
    ASSERT_TRUE(diagd_.Start(
        BDX_DIAGD_PATH,
        {"--db", dir_.File("bdx.db"), "--default-db", std::string(BDX_DEPLOY_DIR) + "/default.db",
         "--admin-token-file", dir_.File("admin.token"), "--threads", "2"},
        dir_.path(), &error))
        << error;
  }
  // diagctl against this diagd; `admin` adds the admin token.
  CommandResult Diagctl(std::vector<std::string> args, bool admin = false) {
    std::vector<std::string> global = {"--server", diagd_.address(), "--timeout-s", "120"};
    if (admin) global.insert(global.end(), {"--token-file", dir_.File("admin.token")});
    args.insert(args.begin(), global.begin(), global.end());
    return RunCommand(BDX_DIAGCTL_PATH, args, dir_.path());
  }
  CommandResult Register(const std::string& id, const std::string& file,
                         std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"asset",     "register",   id,
                                     "--bearing", "6205-2RS",   "--baseline",
                                     file,        "--window-s", kWindowS};
    args.insert(args.end(), extra.begin(), extra.end());
    return Diagctl(args, /*admin=*/true);
  }

  TempDir dir_;
  DiagdProcess diagd_;
};

TEST_F(AssetTest, BaselineAnswersItsHealthyWindowsNoneLocatesAFaultAndKeepsBoth) {
  AssetRecordings rec;
  ASSERT_NO_FATAL_FAILURE(Prepare(dir_, &rec));
  CommandResult c = Register("pump-7", rec.baseline, {"--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err << diagd_.Log();
  EXPECT_NE(c.out.find("\"id\":\"pump-7\""), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("\"kurtosis_residual\":{\"median\":"), std::string::npos) << c.out;
  if (CwruAvailable()) {  // the real healthy record passes the global thresholds throughout
    EXPECT_NE(c.out.find("\"flagged_windows\":0,"), std::string::npos) << c.out;
  }

  c = Diagctl({"diagnose", rec.healthy, "--asset", "pump-7", "--window-s", kWindowS, "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::vector<std::string> healthy = LinesWith(c.out, "\"window\":");
  ASSERT_GE(healthy.size(), 4u) << c.out;
  for (const std::string& w : healthy) {
    EXPECT_NE(w.find("\"location\":\"none\""), std::string::npos) << w;
    EXPECT_NE(w.find("\"asset_baseline_id\":\"pump-7\""), std::string::npos) << w;
  }

  c = Diagctl({"diagnose", rec.faulty, "--asset", "pump-7", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::vector<std::string> faulty = LinesWith(c.out, "\"window\":");
  const auto located = std::count_if(faulty.begin(), faulty.end(), [&](const std::string& w) {
    return w.find("\"location\":\"" + rec.faulty_location + "\"") != std::string::npos;
  });
  EXPECT_GE(located * 10, static_cast<long>(faulty.size()) * 9) << c.out;  // ≥ 90 % of windows
  const std::vector<std::string> summary = LinesWith(c.out, "\"summary\":true");
  ASSERT_EQ(summary.size(), 1u) << c.out;
  EXPECT_NE(summary[0].find("\"location\":\"" + rec.faulty_location + "\""), std::string::npos);

  c = Diagctl({"asset", "history", "pump-7", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::vector<std::string> history = LinesWith(c.out, "\"location\":");
  ASSERT_EQ(history.size(), healthy.size() + faulty.size()) << c.out;
  for (size_t i = 0; i < healthy.size(); ++i) {  // oldest first: the healthy windows
    EXPECT_NE(history[i].find("\"location\":\"none\""), std::string::npos) << history[i];
  }
  EXPECT_NE(history.back().find("\"location\":\"" + rec.faulty_location + "\""), std::string::npos)
      << history.back();
  EXPECT_NE(history.back().find("\"time\":\"20"), std::string::npos) << history.back();

  c = Diagctl({"asset", "list"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("pump-7"), std::string::npos) << c.out;
  c = Diagctl({"asset", "show", "pump-7"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("AR model:    order "), std::string::npos) << c.out;
}

TEST_F(AssetTest, AnUnknownAssetIsNotFoundNamingIt) {
  AssetRecordings rec;
  ASSERT_NO_FATAL_FAILURE(Prepare(dir_, &rec));
  CommandResult c = Diagctl({"diagnose", rec.healthy, "--asset", "fan-3", "--json"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.out.find("asset 'fan-3' is not registered"), std::string::npos) << c.out;
  c = Diagctl({"asset", "history", "fan-3"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("NOT_FOUND"), std::string::npos) << c.err;
}

TEST_F(AssetTest, AFaultyBaselineIsStoredWithAWarning) {
  AssetRecordings rec;
  ASSERT_NO_FATAL_FAILURE(Prepare(dir_, &rec));
  const CommandResult c = Register("bad", rec.faulty);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("baseline windows look faulty under the global thresholds"),
            std::string::npos)
      << c.out;
}

TEST_F(AssetTest, RegistrationRefusesWhatCannotBeABaseline) {
  AssetRecordings rec;
  ASSERT_NO_FATAL_FAILURE(Prepare(dir_, &rec));
  // Too short: 0.5 s in 0.25-s windows is 2 windows, 3 are needed.
  Recording base;
  ASSERT_TRUE(ReadSignalFile(rec.baseline, ReadOptions(), &base).ok());
  const std::string short_file = dir_.File("short.wav");
  ASSERT_NO_FATAL_FAILURE(WriteSlice(base, base.shaft_speed_rpm, 0,
                                     static_cast<size_t>(0.5 * base.sample_rate_hz), short_file));
  CommandResult c = Register("short", short_file);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("INVALID_ARGUMENT"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("2 window(s) given, at least 3"), std::string::npos) << c.err;
  // A speed the shipped build does not serve.
  c = Register("fast", rec.baseline, {"--rpm", "20000"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("FAILED_PRECONDITION"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("outside database"), std::string::npos) << c.err;
  // Without the admin token.
  c = Diagctl({"asset", "register", "open", "--baseline", rec.baseline, "--window-s", kWindowS});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("UNAUTHENTICATED"), std::string::npos) << c.err;
  // Twice the same id.
  ASSERT_EQ(Register("pump-7", rec.baseline).exit_code, 0);
  c = Register("pump-7", rec.baseline);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("ALREADY_EXISTS"), std::string::npos) << c.err;
  // None of the refused ones was stored.
  c = Diagctl({"asset", "list", "--json"});
  EXPECT_EQ(LinesWith(c.out, "\"id\":").size(), 1u) << c.out;
}

}  // namespace
}  // namespace bdx::testing
