// `diagctl fidelity MANIFEST.tsv --json` on the real CWRU recordings against the shipped
// database (a private copy): one object per recording and one per class, every number
// finite, ratio == real/sim, and the per-class summary printed for the README.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cwru_data.h"

namespace bdx {
namespace {

namespace fs = std::filesystem;

const char* const kFeatures[] = {
    "impulse_factor", "margin_factor", "mean_frequency", "spectral_skewness", "spectral_kurtosis",
    "rms_ratio",      "bpfo",          "bpfi",           "bpfi_sidebands",    "bsf2"};

// Flat JSON object -> key -> raw value text (strings without their quotes).
std::map<std::string, std::string> ParseFlat(const std::string& line) {
  static const std::regex kPair(R"re("([a-z0-9_]+)":("([^"]*)"|[^,}]+))re");
  std::map<std::string, std::string> out;
  for (auto it = std::sregex_iterator(line.begin(), line.end(), kPair);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out[m[1]] = m[3].matched ? m[3].str() : m[2].str();
  }
  return out;
}

double Number(const std::map<std::string, std::string>& o, const std::string& key) {
  auto it = o.find(key);
  if (it == o.end() || it->second == "null") return std::nan("");
  return std::stod(it->second);
}

// Runs `command`, returns its stdout; *rc gets the exit status.
std::string RunCommand(const std::string& command, int* rc) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 65536> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// A private copy of the shipped database: opening (WAL) must not touch the shipped file.
fs::path PrivateDatabaseCopy() {
  const fs::path source = fs::path(BDX_SOURCE_DIR) / "deploy" / "default.db";
  EXPECT_TRUE(fs::exists(source)) << source;
  fs::path copy =
      fs::path(::testing::TempDir()) / ("bdx_fidelity_" + std::to_string(::getpid()) + ".db");
  fs::copy_file(source, copy, fs::copy_options::overwrite_existing);
  return copy;
}

constexpr const char* kBands[] = {"500_1000", "1000_2000", "2000_3000", "3000_4000", "4000_5500"};

TEST(FidelityRealDataTest, JsonReportIsCompleteFiniteAndConsistent) {
  BDX_REQUIRE_CWRU();
  const fs::path copy = PrivateDatabaseCopy();
  const std::string manifest = testing::CwruFile("MANIFEST.tsv");
  int rc = -1;
  const std::string out = RunCommand(std::string(BDX_DIAGCTL_PATH) + " fidelity '" + manifest +
                                         "' --json --db '" + copy.string() + "'",
                                     &rc);
  fs::remove(copy);
  EXPECT_EQ(rc, 0);

  int manifest_rows = 0;
  {
    std::ifstream in(manifest);
    std::string line;
    while (std::getline(in, line)) manifest_rows += !line.empty() && line[0] != '#';
    --manifest_rows;  // the header
  }
  std::istringstream lines(out);
  std::string line;
  int recordings = 0;
  std::map<std::string, std::map<std::string, std::string>> summaries;
  while (std::getline(lines, line)) {
    const auto o = ParseFlat(line);
    ASSERT_TRUE(o.count("type")) << line;
    if (o.at("type") == "summary") {
      summaries[o.at("class")] = o;
      continue;
    }
    ASSERT_EQ(o.at("type"), "recording") << line;
    ++recordings;
    EXPECT_GT(Number(o, "windows"), 0) << line;
    EXPECT_GE(Number(o, "sim_rows"), 1) << line;
    for (const char* f : kFeatures) {
      const std::string stem = f;
      const double real = Number(o, stem + "_real");
      const double sim = Number(o, stem + "_sim");
      const double ratio = Number(o, stem + "_ratio");
      ASSERT_TRUE(std::isfinite(real) && std::isfinite(sim) && std::isfinite(ratio))
          << stem << " in " << line;
      EXPECT_NEAR(ratio, real / sim, 1e-4 * std::abs(real / sim)) << stem << " in " << line;
      if (ratio > 0) {
        EXPECT_NEAR(Number(o, stem + "_abs_log_ratio"), std::abs(std::log(ratio)), 1e-4)
            << stem << " in " << line;
      }
    }
    // Band shares: each side a distribution over the five bands (medians per band over the
    // windows or records, so the sum is 1 only nearly); the overlap is Σ min.
    double real_sum = 0, sim_sum = 0, overlap = 0;
    for (const char* band : kBands) {
      const double real = Number(o, std::string("band_share_real_") + band);
      const double sim = Number(o, std::string("band_share_sim_") + band);
      ASSERT_TRUE(real >= 0 && sim >= 0) << band << " in " << line;
      real_sum += real;
      sim_sum += sim;
      overlap += std::min(real, sim);
    }
    EXPECT_NEAR(real_sum, 1, 0.05) << line;
    EXPECT_NEAR(sim_sum, 1, 0.05) << line;
    EXPECT_NEAR(Number(o, "band_overlap"), overlap, 1e-6) << line;
    // The fit ratio is a distance over a positive scatter: finite and positive.
    EXPECT_GT(Number(o, "fit_ratio"), 0) << line;
    // The floor is a level, g, on both sides, and its ratio is theirs.
    const double floor_real = Number(o, "floor_real_g"), floor_sim = Number(o, "floor_sim_g");
    ASSERT_GT(floor_real, 0) << line;
    ASSERT_GT(floor_sim, 0) << line;
    EXPECT_NEAR(Number(o, "floor_ratio"), floor_real / floor_sim, 1e-4 * floor_real / floor_sim)
        << line;
    // So is the whole signal's level, and it lies above the floor on both sides.
    const double rms_real = Number(o, "rms_real_g"), rms_sim = Number(o, "rms_sim_g");
    EXPECT_GT(rms_real, floor_real) << line;
    EXPECT_GT(rms_sim, floor_sim) << line;
    EXPECT_NEAR(Number(o, "level_ratio"), rms_real / rms_sim, 1e-4 * rms_real / rms_sim) << line;
  }
  EXPECT_EQ(recordings, manifest_rows);
  for (const char* cls : {"normal", "inner", "outer", "ball", "all_faults"}) {
    ASSERT_TRUE(summaries.count(cls)) << cls << " summary missing:\n" << out;
  }
  std::printf("median real/sim (median |ln real/sim|) per class, shipped database:\n%-18s",
              "feature");
  for (const auto& [cls, o] : summaries) std::printf(" %20s", cls.c_str());
  std::printf("\n");
  for (const char* f : kFeatures) {
    std::printf("%-18s", f);
    for (const auto& [cls, o] : summaries) {
      const double r = Number(o, std::string(f) + "_median_ratio");
      const double l = Number(o, std::string(f) + "_median_abs_log_ratio");
      EXPECT_TRUE(std::isfinite(r)) << cls << " " << f;  // skewness ratios may be < 0
      std::printf(" %11.3f (%6.3f)", r, l);
    }
    std::printf("\n");
  }
  std::printf("indices within ln 1.5 over all faults: %s\n",
              summaries["all_faults"]["indices_within_target"].c_str());
  std::printf("power by band, %% real / sim (median over the class), and median overlap:\n");
  for (const auto& [cls, o] : summaries) {
    std::printf("%-11s", cls.c_str());
    for (const char* band : kBands) {
      std::printf(" %s %5.1f/%5.1f", band,
                  100 * Number(o, std::string("band_share_median_real_") + band),
                  100 * Number(o, std::string("band_share_median_sim_") + band));
    }
    std::printf("  overlap %.2f\n", Number(o, "median_band_overlap"));
  }
  std::printf("median fit ratio at the recording's location (<= 1: the model describes it):");
  for (const auto& [cls, o] : summaries)
    std::printf(" %s %.2f", cls.c_str(), Number(o, "median_fit_ratio"));
  std::printf("\nmedian floor ratio, real / sim (the level between impacts):");
  for (const auto& [cls, o] : summaries)
    std::printf(" %s %.2f", cls.c_str(), Number(o, "median_floor_ratio"));
  std::printf("\nmedian level ratio, real / sim (the whole signal's RMS):");
  for (const auto& [cls, o] : summaries)
    std::printf(" %s %.2f", cls.c_str(), Number(o, "median_level_ratio"));
  std::printf("\n");
  // The healthy calibration gives the rows the healthy record's spectrum (path and coloured
  // background): its shares must agree (grid-7: overlap 0.94). The faults' overlap is the
  // model gap this report measures (grid-7: 0.23), not a pass mark.
  EXPECT_GE(Number(summaries["normal"], "median_band_overlap"), 0.8);
  // Likewise the healthy record lies within the model's own scatter of healthy rows (grid-7:
  // fit ratio 0.50); the faults lie 3.2-4.6x outside theirs, the gap, not a pass mark.
  EXPECT_LE(Number(summaries["normal"], "median_fit_ratio"), 1.0);
  // And the healthy rows carry the healthy record's background at its RMS, so the level
  // between impacts agrees too (grid-7: 1.14); the faults' 0.3-3.2 are the gap.
  EXPECT_GT(Number(summaries["normal"], "median_floor_ratio"), 0.8);
  EXPECT_LT(Number(summaries["normal"], "median_floor_ratio"), 1.25);
  // And so does the healthy record's whole level: the background's RMS was fitted with the
  // model's own healthy part beside it. The faults' level ratios are the gap.
  EXPECT_GT(Number(summaries["normal"], "median_level_ratio"), 0.8);
  EXPECT_LT(Number(summaries["normal"], "median_level_ratio"), 1.25);
}

TEST(FidelityRealDataTest, MissingManifestAndUnknownVersionAreClearFailures) {
  int rc = -1;
  RunCommand(std::string(BDX_DIAGCTL_PATH) + " fidelity /nonexistent/MANIFEST.tsv 2>/dev/null",
             &rc);
  EXPECT_EQ(rc, 1);
  RunCommand(std::string(BDX_DIAGCTL_PATH) + " fidelity 2>/dev/null", &rc);
  EXPECT_EQ(rc, 2);
  const std::string help = RunCommand(std::string(BDX_DIAGCTL_PATH) + " fidelity --help", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(help.find("deploy/default.db"), std::string::npos) << help;
  BDX_REQUIRE_CWRU();
  const fs::path copy = PrivateDatabaseCopy();
  const std::string cmd = std::string(BDX_DIAGCTL_PATH) + " fidelity '" +
                          testing::CwruFile("MANIFEST.tsv") + "' --db '" + copy.string() +
                          "' --version no-such-version 2>&1";
  const std::string err = RunCommand(cmd, &rc);
  fs::remove(copy);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("no-such-version"), std::string::npos) << err;
}

}  // namespace
}  // namespace bdx
