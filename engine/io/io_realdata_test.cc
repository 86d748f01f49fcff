// Every shared CWRU recording reads as the manifest says; damaged copies fail cleanly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/io/manifest.h"
#include "engine/io/signal_file.h"
#include "engine/io/signal_writer.h"
#include "tests/cwru_data.h"

namespace bdx {
namespace {

namespace fs = std::filesystem;

// The manifest rows the reader is checked against, read with a tiny independent TSV split so
// that this test does not depend on engine/io/manifest (tested on its own).
struct Row {
  std::string file, de_variable;
  double rpm = 0, sample_rate_hz = 0;
  size_t de_samples = 0;
};

std::vector<Row> LoadRows() {
  std::ifstream in(testing::CwruFile("MANIFEST.tsv"));
  std::string line;
  std::vector<std::string> header;
  std::vector<Row> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    size_t start = 0;
    for (;;) {
      const size_t tab = s.find('\t', start);
      f.push_back(s.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) return f;
      start = tab + 1;
    }
  };
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f = split(line);
    if (header.empty()) {
      header = f;
      continue;
    }
    Row r;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) {
      if (header[i] == "file") r.file = f[i];
      if (header[i] == "de_variable") r.de_variable = f[i];
      if (header[i] == "rpm") r.rpm = std::stod(f[i]);
      if (header[i] == "sample_rate_hz") r.sample_rate_hz = std::stod(f[i]);
      if (header[i] == "de_samples") r.de_samples = std::stoul(f[i]);
    }
    rows.push_back(r);
  }
  return rows;
}

TEST(MatReaderRealData, EveryManifestFileReadsWithManifestCountVariableAndRpm) {
  BDX_REQUIRE_CWRU();
  const std::vector<Row> rows = LoadRows();
  ASSERT_EQ(rows.size(), 19u);
  for (const Row& row : rows) {
    SCOPED_TRACE(row.file);
    ReadOptions options;
    options.sample_rate_hz = row.sample_rate_hz;
    Recording rec;
    const Status s = ReadMatFile(testing::CwruFile(row.file), options, &rec);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(rec.samples_g.size(), row.de_samples);
    EXPECT_EQ(rec.variable, row.de_variable);
    EXPECT_EQ(rec.shaft_speed_rpm, row.rpm);
    EXPECT_EQ(rec.sample_rate_hz, row.sample_rate_hz);
    // Accelerometer data in g: finite, not constant, within the sensor's range.
    double lo = rec.samples_g[0], hi = rec.samples_g[0];
    for (double v : rec.samples_g) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    EXPECT_LT(lo, hi);
    EXPECT_LT(std::max(-lo, hi), 50.0);
  }
}

TEST(MatReaderRealData, DispatchByExtensionAndNoRateWhenNotGiven) {
  BDX_REQUIRE_CWRU();
  Recording rec;
  const Status s = ReadSignalFile(testing::CwruFile("12k_Drive_End_B007_0_118.mat"), {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.sample_rate_hz, 0.0);
  EXPECT_EQ(rec.variable, "X118_DE_time");
}

TEST(MatReaderRealData, OtherChannelsAndMissingChannelListsVariables) {
  BDX_REQUIRE_CWRU();
  const std::string path = testing::CwruFile("12k_Drive_End_IR007_0_105.mat");
  ReadOptions options;
  options.channel = "FE";
  Recording rec;
  ASSERT_TRUE(ReadMatFile(path, options, &rec).ok());
  EXPECT_EQ(rec.variable, "X105_FE_time");
  options.channel = "ba";  // case-insensitive
  ASSERT_TRUE(ReadMatFile(path, options, &rec).ok());
  EXPECT_EQ(rec.variable, "X105_BA_time");
  options.channel = "XX";
  const Status s = ReadMatFile(path, options, &rec);
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("X105_DE_time"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("X105RPM"), std::string::npos) << s.message();
}

TEST(SignalWriterRealData, RealRecordingRoundTripsThroughCsvAndWav) {
  BDX_REQUIRE_CWRU();
  ReadOptions options;
  options.sample_rate_hz = 12000;
  Recording mat;
  ASSERT_TRUE(ReadMatFile(testing::CwruFile("12k_Drive_End_IR007_0_105.mat"), options, &mat).ok());
  const fs::path dir = fs::temp_directory_path() / ("bdx_io_rt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"x.csv", "x.wav"}) {
    SCOPED_TRACE(name);
    const std::string path = (dir / name).string();
    ASSERT_TRUE(WriteSignalFile(path, mat.samples_g, mat.sample_rate_hz).ok());
    Recording back;
    const Status s = ReadSignalFile(path, {}, &back);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(back.sample_rate_hz, 12000);
    ASSERT_EQ(back.samples_g.size(), mat.samples_g.size());
    const bool is_wav = std::string(name) == "x.wav";
    for (size_t i = 0; i < mat.samples_g.size(); ++i) {
      const double want = is_wav ? static_cast<float>(mat.samples_g[i]) : mat.samples_g[i];
      ASSERT_EQ(back.samples_g[i], want) << i;
    }
  }
  fs::remove_all(dir);
}

class TruncatedRealMatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bdx_io_damaged_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string WritePrefix(const std::string& name, size_t bytes) {
    std::ifstream in(testing::CwruFile("12k_Drive_End_B007_0_118.mat"), std::ios::binary);
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary).write(data.data(), std::min(bytes, data.size()));
    return path;
  }
  fs::path dir_;
};

TEST_F(TruncatedRealMatTest, TruncatedRealFileIsCorruption) {
  BDX_REQUIRE_CWRU();
  const size_t full = fs::file_size(testing::CwruFile("12k_Drive_End_B007_0_118.mat"));
  for (size_t cut : {full / 2, full - 1, size_t{200}, size_t{130}, size_t{100}}) {
    SCOPED_TRACE(cut);
    Recording rec;
    const Status s = ReadMatFile(WritePrefix("cut.mat", cut), {}, &rec);
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.ToString();
  }
}

TEST(ManifestRealData, SharedManifestHas19RowsWithExpectedClasses) {
  BDX_REQUIRE_CWRU();
  std::vector<ManifestEntry> rows;
  const Status s = ReadManifest(testing::CwruFile("MANIFEST.tsv"), &rows);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(rows.size(), 19u);
  int count[5] = {0, 0, 0, 0, 0};
  for (const ManifestEntry& e : rows) {
    SCOPED_TRACE(e.file);
    ++count[static_cast<int>(e.location)];
    EXPECT_TRUE(fs::exists(testing::CwruFile(e.file)));
    if (e.location == Location::kNone) {
      EXPECT_EQ(e.width_mm, 0);
      EXPECT_EQ(e.sample_rate_hz, 48000);
    } else {
      EXPECT_EQ(e.sample_rate_hz, 12000);
      EXPECT_EQ(e.depth_mm, 0.2794);
      EXPECT_TRUE(e.width_mm == 0.1778 || e.width_mm == 0.3556 || e.width_mm == 0.5334);
      EXPECT_EQ(e.outer_position, e.location == Location::kOuterRace ? "6:00" : "");
    }
    // The file name carries the record number after the last '_' (before .mat / _part1).
    EXPECT_NE(e.file.find("_" + std::to_string(e.cwru_number)), std::string::npos);
  }
  EXPECT_EQ(count[static_cast<int>(Location::kNone)], 1);
  EXPECT_EQ(count[static_cast<int>(Location::kInnerRace)], 6);
  EXPECT_EQ(count[static_cast<int>(Location::kOuterRace)], 6);
  EXPECT_EQ(count[static_cast<int>(Location::kBall)], 6);
}

}  // namespace
}  // namespace bdx
