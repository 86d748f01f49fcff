// .mat struct fields as variables ("bearing.gs"), as a recording of another layout stores
// its signal, rate and speed; and damaged structs never reach matio.
#include <gtest/gtest.h>
#include <matio.h>

#include <string>
#include <vector>

#include "engine/io/io_test_util.h"
#include "engine/io/mat_test_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

using Code = Status::Code;

// bearing = struct(gs = 16 samples, sr = 48828, rate = 25, load = 270)
std::string StructFile(const testing::TempDir& dir, matio_compression compression) {
  const std::string path = dir.File("struct.mat");
  mat_t* mat = Create(path);
  AddStruct(mat, "bearing",
            {{"gs", Ramp(16, 0.1)}, {"sr", {48828}}, {"rate", {25}}, {"load", {270}}}, compression);
  Mat_Close(mat);
  return path;
}

class MatStructTest : public ::testing::TestWithParam<matio_compression> {};

TEST_P(MatStructTest, FieldsAreReadByDottedName) {
  testing::TempDir dir;
  ReadOptions o;
  o.variable = "bearing.gs";
  o.fs_variable = "bearing.sr";
  o.rpm_variable = "bearing.rate";
  Recording rec;
  const Status s = ReadMatFile(StructFile(dir, GetParam()), o, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.variable, "bearing.gs");
  EXPECT_EQ(rec.samples_g, Ramp(16, 0.1));
  EXPECT_EQ(rec.sample_rate_hz, 48828);
  EXPECT_EQ(rec.shaft_speed_rpm, 25);
}

TEST_P(MatStructTest, TheOnlyVectorFieldIsTheSignalWithoutAFlag) {
  testing::TempDir dir;
  Recording rec;
  const Status s = ReadMatFile(StructFile(dir, GetParam()), {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.variable, "bearing.gs");  // sr, rate and load are scalars
}

TEST_P(MatStructTest, MissingFieldListsTheFieldsPresent) {
  testing::TempDir dir;
  ReadOptions o;
  o.variable = "bearing.nope";
  Recording rec;
  const Status s = ReadMatFile(StructFile(dir, GetParam()), o, &rec);
  EXPECT_EQ(s.code(), Code::kNotFound);
  EXPECT_NE(s.message().find("bearing.gs, bearing.sr, bearing.rate, bearing.load"),
            std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("--variable"), std::string::npos) << s.message();
}

// Every truncation and many single-byte overwrites of a struct file: an error or the whole
// signal, never a crash or garbage (under ASan, no read past a buffer either).
TEST_P(MatStructTest, DamagedStructsNeverCrashNorReturnGarbage) {
  testing::TempDir dir;
  const std::string bytes = testing::ReadBytes(StructFile(dir, GetParam()));
  ReadOptions o;
  o.variable = "bearing.gs";
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    Recording rec;
    const Status s = ReadMatFile(dir.Write("cut.mat", bytes.substr(0, cut)), o, &rec);
    EXPECT_FALSE(s.ok()) << "cut at " << cut;
    EXPECT_NE(s.code(), Code::kInternal) << s.ToString();
  }
  const int failures = ReadEveryByteOverwrite(dir, bytes, o, 16);
  EXPECT_GT(failures, 0);
}

INSTANTIATE_TEST_SUITE_P(Compression, MatStructTest,
                         ::testing::Values(MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB));

}  // namespace
}  // namespace bdx
