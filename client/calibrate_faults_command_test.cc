#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/command_line.h"
#include "client/commands.h"

namespace bdx {
namespace {

int RunCommand(const std::vector<std::string>& args, std::string* err_text) {
  std::ostringstream out, err;
  const int code = RunCalibrateFaults(args, out, err, FindBearing);
  *err_text = err.str();
  return code;
}

// A manifest of one inner-race fault recording that is not there.
std::string TinyManifest() {
  const auto path =
      std::filesystem::temp_directory_path() / ("bdx-cf-" + std::to_string(::getpid()) + ".tsv");
  std::ofstream(path) << "file\tcwru_number\tlocation\touter_position\tdiameter_mm\tdepth_mm\t"
                         "load_hp\trpm\tsample_rate_hz\tde_variable\tde_samples\tsha256\n"
                      << "ir.mat\t105\tinner\t\t0.1778\t0.2794\t0\t1797\t12000\tX105_DE_time\t"
                         "121265\t"
                      << std::string(64, 'a') << "\n";
  return path.string();
}

TEST(CalibrateFaultsCommand, NeedsAManifestAndAHealthyBase) {
  std::string err;
  EXPECT_EQ(RunCommand({}, &err), kExitUsage);
  EXPECT_NE(err.find("MANIFEST"), std::string::npos) << err;
  const std::string manifest = TinyManifest();
  EXPECT_EQ(RunCommand({manifest}, &err), kExitUsage);
  EXPECT_NE(err.find("--base"), std::string::npos) << err;
  std::filesystem::remove(manifest);
}

TEST(CalibrateFaultsCommand, RejectsAFaultThatIsNotLocationColonWidth) {
  const std::string manifest = TinyManifest();
  std::string err;
  EXPECT_EQ(RunCommand({manifest, "--base", manifest, "--leave-out", "inner"}, &err), kExitUsage);
  EXPECT_NE(err.find("LOCATION:WIDTH_MM"), std::string::npos) << err;
  EXPECT_EQ(RunCommand({manifest, "--base", manifest, "--only", "healthy:0.2"}, &err), kExitUsage);
  EXPECT_NE(err.find("inner, outer or ball"), std::string::npos) << err;
  std::filesystem::remove(manifest);
}

TEST(CalibrateFaultsCommand, LeavingOutEveryFaultLeavesNothingToFitOn) {
  const std::string manifest = TinyManifest();
  std::string err;
  // The key is normalised: 0.17780 names the manifest's 0.1778 mm fault.
  EXPECT_EQ(RunCommand({manifest, "--base", manifest, "--leave-out", "inner:0.17780"}, &err),
            kExitUsage);
  EXPECT_NE(err.find("no fault recording left"), std::string::npos) << err;
  EXPECT_EQ(RunCommand({manifest, "--base", manifest, "--leave-out", "outer:0.5"}, &err),
            kExitUsage);
  EXPECT_NE(err.find("no recording of fault outer:0.5"), std::string::npos) << err;
  std::filesystem::remove(manifest);
}

TEST(CalibrateFaultsCommand, RejectsASupportRangeOrFloorGainBelowOne) {
  const std::string manifest = TinyManifest();
  std::string err;
  for (const char* flag : {"--support-range", "--max-background-gain"}) {
    for (const char* bad : {"0.5", "0", "-3", "x"}) {
      EXPECT_EQ(RunCommand({manifest, "--base", manifest, flag, bad}, &err), kExitUsage)
          << flag << " " << bad;
      EXPECT_NE(err.find(flag + 2), std::string::npos) << flag << " " << bad << ": " << err;
    }
  }
  std::filesystem::remove(manifest);
}

int RunClearance(const std::vector<std::string>& args, std::string* err_text) {
  std::ostringstream out, err;
  const int code = RunCalibrateClearance(args, out, err, FindBearing);
  *err_text = err.str();
  return code;
}

TEST(CalibrateClearanceCommand, NeedsABaseAndAHealthyRecording) {
  std::string err;
  EXPECT_EQ(RunClearance({}, &err), kExitUsage);
  EXPECT_NE(err.find("MANIFEST"), std::string::npos) << err;
  const std::string manifest = TinyManifest();
  EXPECT_EQ(RunClearance({manifest}, &err), kExitUsage);
  EXPECT_NE(err.find("--base"), std::string::npos) << err;
  // The manifest holds one fault recording and no healthy one: nothing is fitted on a fault.
  EXPECT_EQ(RunClearance({manifest, "--base", manifest}, &err), kExitUsage);
  EXPECT_NE(err.find("no healthy (normal) recording"), std::string::npos) << err;
  std::filesystem::remove(manifest);
}

TEST(CalibrateClearanceCommand, RejectsCandidatesThatAreNotAscendingNumbersInRange) {
  const std::string manifest = TinyManifest();
  std::string err;
  EXPECT_EQ(RunClearance({manifest, "--base", manifest, "--clearances-um", "1,x"}, &err),
            kExitUsage);
  EXPECT_NE(err.find("'x' is not a number"), std::string::npos) << err;
  EXPECT_EQ(RunClearance({manifest, "--base", manifest, "--clearances-um", "4,2"}, &err),
            kExitUsage);
  EXPECT_NE(err.find("ascending"), std::string::npos) << err;
  EXPECT_EQ(RunClearance({manifest, "--base", manifest, "--preloads-n", "0,-5"}, &err), kExitUsage);
  EXPECT_NE(err.find("preloads_n"), std::string::npos) << err;
  EXPECT_EQ(RunClearance({manifest, "--base", "/nonexistent/cal.json"}, &err), kExitFailure);
  EXPECT_NE(err.find("--base"), std::string::npos) << err;
  std::filesystem::remove(manifest);
}

}  // namespace
}  // namespace bdx
