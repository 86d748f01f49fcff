// Writers: exact round trips through the readers, refusal of bad input, atomic replacement.
#include "engine/io/signal_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "engine/io/io_test_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

using Code = Status::Code;

std::vector<double> Noise(size_t n, double scale) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, scale);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

TEST(SignalWriter, CsvRoundTripsValuesAndRateExactly) {
  testing::TempDir dir;
  for (double rate : {12000.0, 48000.0, 25600.0, 1.0}) {
    SCOPED_TRACE(rate);
    std::vector<double> x = Noise(20000, 3.0);
    x[5] = 1e-300;
    x[6] = -123456789.125;
    x[7] = 0.1;
    const std::string path = dir.File("sig.csv");
    ASSERT_TRUE(WriteSignalFile(path, x, rate).ok());
    Recording rec;
    const Status s = ReadSignalFile(path, {}, &rec);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(rec.samples_g, x);
    EXPECT_EQ(rec.sample_rate_hz, rate);
    EXPECT_EQ(rec.variable, "acceleration_g");
    EXPECT_EQ(testing::ReadBytes(path).substr(0, 23), "time_s,acceleration_g\n0");
  }
}

TEST(SignalWriter, CsvNonIntegerRateRoundTripsClosely) {
  testing::TempDir dir;
  const std::string path = dir.File("sig.csv");
  const std::vector<double> x = Noise(5000, 1.0);
  ASSERT_TRUE(WriteSignalFile(path, x, 12345.6).ok());
  Recording rec;
  ASSERT_TRUE(ReadSignalFile(path, {}, &rec).ok());
  EXPECT_NEAR(rec.sample_rate_hz, 12345.6, 12345.6 * 1e-10);
}

TEST(SignalWriter, WavRoundTripsAsFloat32WithRate) {
  testing::TempDir dir;
  std::vector<double> x = Noise(30000, 2.0);
  x[0] = 7.5;  // beyond +-1: a float WAV stores g unscaled
  const std::string path = dir.File("sig.wav");
  ASSERT_TRUE(WriteSignalFile(path, x, 48000).ok());
  Recording rec;
  const Status s = ReadSignalFile(path, {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.sample_rate_hz, 48000);
  ASSERT_EQ(rec.samples_g.size(), x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(rec.samples_g[i], static_cast<double>(static_cast<float>(x[i]))) << i;
  }
  // 44-byte canonical header (or a little more with a fact chunk) + 4 bytes per sample.
  const auto bytes = std::filesystem::file_size(path);
  EXPECT_GE(bytes, 44 + 4 * x.size());
  EXPECT_LE(bytes, 100 + 4 * x.size());
}

TEST(SignalWriter, WavCarriesTheShaftSpeedAndReadsItBack) {
  testing::TempDir dir;
  const std::vector<double> x = {0.5, -0.25, 0.125, 1.0};
  const std::string path = dir.File("a.wav");
  ASSERT_TRUE(WriteSignalFile(path, x, 12000, 1772.5).ok());
  Recording rec;
  ASSERT_TRUE(ReadSignalFile(path, {}, &rec).ok());
  EXPECT_EQ(rec.shaft_speed_rpm, 1772.5);
  EXPECT_EQ(rec.sample_rate_hz, 12000);
  EXPECT_EQ(rec.samples_g, x);
  // Without a speed the file carries none.
  ASSERT_TRUE(WriteSignalFile(path, x, 12000).ok());
  ASSERT_TRUE(ReadSignalFile(path, {}, &rec).ok());
  EXPECT_EQ(rec.shaft_speed_rpm, 0);
}

TEST(CsvReader, ShaftSpeedCommentGivesTheSpeed) {
  testing::TempDir dir;
  const std::string path = dir.Write("a.csv", "# shaft_speed_rpm: 1500\ntime,acc\n0,1\n0.5,2\n");
  Recording rec;
  ASSERT_TRUE(ReadSignalFile(path, {}, &rec).ok());
  EXPECT_EQ(rec.shaft_speed_rpm, 1500);
  EXPECT_EQ(rec.sample_rate_hz, 2);
}

TEST(SignalWriter, RefusesBadInputAndLeavesNoFiles) {
  testing::TempDir dir;
  const std::vector<double> x = {1, 2, 3};
  EXPECT_EQ(WriteSignalFile(dir.File("a.csv"), {}, 1000).code(), Code::kInvalidArgument);
  EXPECT_EQ(WriteSignalFile(dir.File("a.csv"), x, 0).code(), Code::kInvalidArgument);
  EXPECT_EQ(WriteSignalFile(dir.File("a.csv"), x, NAN).code(), Code::kInvalidArgument);
  EXPECT_EQ(WriteSignalFile(dir.File("a.csv"), {1, INFINITY}, 10).code(), Code::kInvalidArgument);
  EXPECT_EQ(WriteSignalFile(dir.File("a.wav"), x, 1000.5).code(), Code::kInvalidArgument);
  EXPECT_EQ(WriteSignalFile(dir.File("a.mat"), x, 1000).code(), Code::kInvalidArgument);
  EXPECT_EQ(WriteSignalFile(dir.File("no_such_dir/a.csv"), x, 1000).code(), Code::kIoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(SignalWriter, ReplacesAnExistingFileWholeAndLeavesNoTemporary) {
  testing::TempDir dir;
  const std::string path = dir.Write("sig.csv", "old content\n");
  ASSERT_TRUE(WriteSignalFile(path, {0.25, 0.5}, 2).ok());
  EXPECT_EQ(testing::ReadBytes(path), "time_s,acceleration_g\n0,0.25\n0.5,0.5\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace bdx
