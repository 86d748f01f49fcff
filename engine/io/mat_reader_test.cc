// .mat reader on files written here with matio: CWRU naming rules, types, damaged files.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/io_test_util.h"
#include "engine/io/mat_test_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

using Code = Status::Code;

bool ReadFileBytes(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return static_cast<bool>(in);
}

bool WriteFileBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

TEST(MatReader, MatchesChannelBySuffixNotByFileNumber) {
  testing::TempDir dir;
  const std::string path = dir.File("174.mat");
  mat_t* mat = Create(path);
  ASSERT_NE(mat, nullptr);
  AddDoubles(mat, "X173_DE_time", Ramp(9, 0.25));
  AddDoubles(mat, "X173_FE_time", Ramp(9, -0.5));
  AddDoubles(mat, "X173RPM", {1730});
  Mat_Close(mat);

  ReadOptions options;
  options.sample_rate_hz = 12000;
  Recording rec;
  ASSERT_TRUE(ReadMatFile(path, options, &rec).ok());
  EXPECT_EQ(rec.variable, "X173_DE_time");
  EXPECT_EQ(rec.samples_g, Ramp(9, 0.25));
  EXPECT_EQ(rec.shaft_speed_rpm, 1730);
  EXPECT_EQ(rec.sample_rate_hz, 12000);

  options.channel = "FE";
  ASSERT_TRUE(ReadMatFile(path, options, &rec).ok());
  EXPECT_EQ(rec.samples_g, Ramp(9, -0.5));
}

TEST(MatReader, SeveralChannelVariablesPickTheOneMatchingTheRpmVariable) {
  testing::TempDir dir;
  const std::string path = dir.File("99.mat");
  mat_t* mat = Create(path);
  AddDoubles(mat, "X098_DE_time", Ramp(5, 1));
  AddDoubles(mat, "X099_DE_time", Ramp(7, 2));
  AddDoubles(mat, "X099RPM", {1772});
  Mat_Close(mat);
  Recording rec;
  ASSERT_TRUE(ReadMatFile(path, {}, &rec).ok());
  EXPECT_EQ(rec.variable, "X099_DE_time");
  EXPECT_EQ(rec.samples_g.size(), 7u);
  EXPECT_EQ(rec.shaft_speed_rpm, 1772);
}

TEST(MatReader, SeveralChannelVariablesWithoutRpmPickTheFirstAndRpmZero) {
  testing::TempDir dir;
  const std::string path = dir.File("x.mat");
  mat_t* mat = Create(path);
  AddDoubles(mat, "X216_DE_time", Ramp(6, 1));
  AddDoubles(mat, "X217_DE_time", Ramp(8, 1));
  Mat_Close(mat);
  Recording rec;
  ASSERT_TRUE(ReadMatFile(path, {}, &rec).ok());
  EXPECT_EQ(rec.variable, "X216_DE_time");
  EXPECT_EQ(rec.samples_g.size(), 6u);
  EXPECT_EQ(rec.shaft_speed_rpm, 0);
  EXPECT_EQ(rec.sample_rate_hz, 0);  // .mat carries no rate and none was given
}

TEST(MatReader, ConvertsSingleAndIntegerClassesAndRowVectors) {
  testing::TempDir dir;
  const std::string path = dir.File("types.mat");
  mat_t* mat = Create(path);
  AddVar<float>(mat, "X001_DE_time", MAT_C_SINGLE, MAT_T_SINGLE, {0.5f, -1.25f, 3.0f}, 1, 3);
  AddVar<int16_t>(mat, "X001_FE_time", MAT_C_INT16, MAT_T_INT16, {-32768, 7, 32767}, 3, 1);
  Mat_Close(mat);
  Recording rec;
  ASSERT_TRUE(ReadMatFile(path, {}, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{0.5, -1.25, 3.0}));
  ReadOptions fe;
  fe.channel = "FE";
  ASSERT_TRUE(ReadMatFile(path, fe, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{-32768, 7, 32767}));
}

TEST(MatReader, ReadsZlibCompressedVariables) {
  testing::TempDir dir;
  const std::string path = dir.File("z.mat");
  mat_t* mat = Create(path);
  AddDoubles(mat, "X300_DE_time", Ramp(1000, 0.001), MAT_COMPRESSION_ZLIB);
  AddDoubles(mat, "X300RPM", {1797}, MAT_COMPRESSION_ZLIB);
  Mat_Close(mat);
  Recording rec;
  const Status s = ReadMatFile(path, {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.samples_g, Ramp(1000, 0.001));
  EXPECT_EQ(rec.shaft_speed_rpm, 1797);
}

TEST(MatReader, ReadsV73HdfFiles) {
  testing::TempDir dir;
  const std::string path = dir.File("v73.mat");
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT73);
  if (mat == nullptr) GTEST_SKIP() << "this matio is built without HDF5 (no v7.3 support)";
  AddDoubles(mat, "X301_DE_time", Ramp(50, 0.5));
  AddDoubles(mat, "X301RPM", {1772});
  Mat_Close(mat);
  Recording rec;
  const Status s = ReadMatFile(path, {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.samples_g, Ramp(50, 0.5));
  EXPECT_EQ(rec.shaft_speed_rpm, 1772);
}

// A recorder that is not CWRU's: signal, rate and speed in variables of its own names.
std::string OtherLayoutFile(const testing::TempDir& dir, bool two_signals) {
  const std::string path = dir.File("other.mat");
  mat_t* mat = Create(path);
  AddDoubles(mat, "gs", Ramp(6, 0.5));
  if (two_signals) AddDoubles(mat, "gs_fan", Ramp(6, 0.25));
  AddDoubles(mat, "sr", {48828});
  AddDoubles(mat, "load", {1});
  AddDoubles(mat, "rate", {1500});
  Mat_Close(mat);
  return path;
}

TEST(MatReader, NamedVariablesGiveSignalRateAndSpeed) {
  testing::TempDir dir;
  const std::string path = OtherLayoutFile(dir, true);
  ReadOptions options;
  options.variable = "gs";
  options.fs_variable = "sr";
  options.rpm_variable = "rate";
  Recording rec;
  const Status s = ReadMatFile(path, options, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.variable, "gs");
  EXPECT_EQ(rec.samples_g, Ramp(6, 0.5));
  EXPECT_EQ(rec.sample_rate_hz, 48828);
  EXPECT_EQ(rec.shaft_speed_rpm, 1500);
}

TEST(MatReader, TheOnlyNumericVectorIsTheSignalWithoutCwruNames) {
  testing::TempDir dir;
  Recording rec;
  const Status s = ReadMatFile(OtherLayoutFile(dir, false), {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.variable, "gs");  // sr, load and rate are scalars
}

TEST(MatReader, SeveralSignalsWithoutASelectionSayHowToChoose) {
  testing::TempDir dir;
  Recording rec;
  const Status s = ReadMatFile(OtherLayoutFile(dir, true), {}, &rec);
  EXPECT_EQ(s.code(), Code::kNotFound);
  EXPECT_NE(s.message().find("--variable NAME"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("gs, gs_fan, sr, load, rate"), std::string::npos) << s.message();
}

TEST(MatReader, BadVariableSelectionsNameTheFlag) {
  testing::TempDir dir;
  const std::string path = OtherLayoutFile(dir, true);
  Recording rec;
  ReadOptions o;
  o.variable = "nope";
  Status s = ReadMatFile(path, o, &rec);
  EXPECT_EQ(s.code(), Code::kNotFound);
  EXPECT_NE(s.message().find("--variable"), std::string::npos) << s.message();
  o.variable = "bearing.gs";  // a struct field the file does not have
  s = ReadMatFile(path, o, &rec);
  EXPECT_EQ(s.code(), Code::kNotFound);
  EXPECT_NE(s.message().find("bearing.gs"), std::string::npos) << s.message();
  o.variable = "gs";
  o.fs_variable = "gs";  // a vector, not a scalar
  s = ReadMatFile(path, o, &rec);
  EXPECT_NE(s.code(), Code::kOk);
  EXPECT_NE(s.message().find("gs"), std::string::npos) << s.message();
}

TEST(MatReader, MissingChannelIsNotFoundAndListsVariables) {
  testing::TempDir dir;
  const std::string path = dir.File("a.mat");
  mat_t* mat = Create(path);
  AddDoubles(mat, "X010_DE_time", Ramp(4, 1));
  AddDoubles(mat, "other", Ramp(4, 1));
  Mat_Close(mat);
  ReadOptions options;
  options.channel = "BA";
  Recording rec;
  const Status s = ReadMatFile(path, options, &rec);
  EXPECT_EQ(s.code(), Code::kNotFound);
  EXPECT_NE(s.message().find("X010_DE_time, other"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("_BA_time"), std::string::npos) << s.message();
}

TEST(MatReader, ComplexVariableIsCorruption) {
  testing::TempDir dir;
  const std::string path = dir.File("complex.mat");
  mat_t* mat = Create(path);
  std::vector<double> re = {1, 2, 3}, im = {0, 1, 0};
  mat_complex_split_t z = {re.data(), im.data()};
  size_t dims[2] = {3, 1};
  matvar_t* v =
      Mat_VarCreate("X001_DE_time", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_COMPLEX);
  ASSERT_EQ(Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(v);
  Mat_Close(mat);
  Recording rec;
  const Status s = ReadMatFile(path, {}, &rec);
  EXPECT_EQ(s.code(), Code::kCorruption);
  EXPECT_NE(s.message().find("complex"), std::string::npos) << s.message();
}

// One bad variable per file, so each rule is exercised on its own.
struct BadCase {
  const char* what;
  void (*add)(mat_t*);
  const char* message_part;
};

TEST(MatReader, EachKindOfBadVariableIsCorruption) {
  const BadCase cases[] = {
      {"char",
       [](mat_t* m) {
         std::vector<char> t = {'a', 'b'};
         AddVar<char>(m, "X002_DE_time", MAT_C_CHAR, MAT_T_UINT8, t, 1, 2);
       },
       "not a numeric"},
      {"empty",
       [](mat_t* m) { AddVar<double>(m, "X003_DE_time", MAT_C_DOUBLE, MAT_T_DOUBLE, {}, 0, 0); },
       "empty"},
      {"matrix",
       [](mat_t* m) {
         AddVar<double>(m, "X004_DE_time", MAT_C_DOUBLE, MAT_T_DOUBLE, {1, 2, 3, 4, 5, 6}, 2, 3);
       },
       "2x3 matrix"},
      {"nan",
       [](mat_t* m) {
         AddDoubles(m, "X005_DE_time", {1.0, std::nan(""), 2.0});
       },
       "[1] is NaN"},
      {"inf",
       [](mat_t* m) {
         AddDoubles(m, "X006_DE_time", {1.0, 2.0, HUGE_VAL});
       },
       "[2] is infinite"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    testing::TempDir dir;
    const std::string path = dir.File("bad.mat");
    mat_t* mat = Create(path);
    c.add(mat);
    Mat_Close(mat);
    Recording rec;
    const Status s = ReadMatFile(path, {}, &rec);
    EXPECT_EQ(s.code(), Code::kCorruption) << s.ToString();
    EXPECT_NE(s.message().find(c.message_part), std::string::npos) << s.message();
  }
}

// An array name claiming gigabytes (fuzz/regressions/fuzz_read_mat-oom-name-length-4146fb7f,
// a 19-KB file on which matio allocated 3.3 GB) is refused before matio sees the file, for a
// numeric array and for a class we never read alike.
TEST(MatReader, NameLongerThanItsVariableIsCorruptionBeforeMatioAllocates) {
  for (const uint8_t mx_class : {uint8_t{6}, uint8_t{0}}) {
    SCOPED_TRACE(static_cast<int>(mx_class));
    testing::TempDir dir;
    const std::string path = dir.File("name.mat");
    mat_t* mat = Create(path);
    AddDoubles(mat, "X001_DE_time", Ramp(300, 1));
    Mat_Close(mat);
    std::string bytes;
    ASSERT_TRUE(ReadFileBytes(path, &bytes));
    // Header 128, element tag 8, then flags (16 bytes: class in the first byte of its data)
    // and dims (16 bytes); the name tag (miINT8, 12 bytes) follows at 128 + 8 + 32.
    constexpr size_t kFlags = 128 + 8 + 8, kNameTag = 128 + 8 + 32;
    ASSERT_EQ(bytes[kNameTag], 1);  // miINT8
    bytes[kFlags] = static_cast<char>(mx_class);
    const uint32_t huge = 0xC5A5000C;
    std::memcpy(&bytes[kNameTag + 4], &huge, 4);
    ASSERT_TRUE(WriteFileBytes(path, bytes));
    Recording rec;
    const Status s = ReadMatFile(path, {}, &rec);
    EXPECT_EQ(s.code(), Code::kCorruption) << s.ToString();
    EXPECT_NE(s.message().find("array name claims"), std::string::npos) << s.message();
  }
}

TEST(MatReader, MoreSamplesThanTheLimitIsInvalidArgument) {
  testing::TempDir dir;
  const std::string path = dir.File("big.mat");
  mat_t* mat = Create(path);
  AddDoubles(mat, "X001_DE_time", Ramp(100, 1));
  Mat_Close(mat);
  ReadOptions options;
  options.max_samples = 99;
  Recording rec;
  EXPECT_EQ(ReadMatFile(path, options, &rec).code(), Code::kInvalidArgument);
  options.max_samples = 100;
  EXPECT_TRUE(ReadMatFile(path, options, &rec).ok());
}

TEST(MatReader, BadPathsGiveTheRightCode) {
  testing::TempDir dir;
  Recording rec;
  EXPECT_EQ(ReadMatFile(dir.File("absent.mat"), {}, &rec).code(), Code::kNotFound);
  EXPECT_EQ(ReadMatFile(dir.path().string(), {}, &rec).code(), Code::kInvalidArgument);
  EXPECT_EQ(ReadMatFile(dir.Write("empty.mat", ""), {}, &rec).code(), Code::kCorruption);
  EXPECT_EQ(ReadMatFile(dir.Write("text.mat", "time_s,acceleration_g\n0,1\n"), {}, &rec).code(),
            Code::kCorruption);
  std::mt19937 rng(7);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  EXPECT_EQ(ReadMatFile(dir.Write("garbage.mat", garbage), {}, &rec).code(), Code::kCorruption);
  // A valid header followed by garbage.
  std::string header(128, ' ');
  header.replace(0, 19, "MATLAB 5.0 MAT-file");
  header[124] = 0x00;
  header[125] = 0x01;
  header[126] = 'I';
  header[127] = 'M';
  EXPECT_EQ(ReadMatFile(dir.Write("hdr.mat", header + garbage), {}, &rec).code(),
            Code::kCorruption);
  EXPECT_EQ(ReadMatFile(dir.Write("hdronly.mat", header), {}, &rec).code(), Code::kCorruption);
  ReadOptions bad;
  bad.sample_rate_hz = -1;
  EXPECT_EQ(ReadMatFile(dir.File("absent.mat"), bad, &rec).code(), Code::kInvalidArgument);
}

// Every truncation and many single-byte overwrites of a small valid file, uncompressed and
// zlib-compressed: an error or the right number of samples, never a crash or garbage (run
// under ASan with -DBEARINGDX_SANITIZE=ON to check the reads too).
class DamagedMatTest : public ::testing::TestWithParam<matio_compression> {};

TEST_P(DamagedMatTest, DamagedCopiesNeverCrashNorReturnGarbage) {
  testing::TempDir dir;
  const std::string good = dir.File("good.mat");
  mat_t* mat = Create(good);
  AddDoubles(mat, "X042_DE_time", Ramp(16, 0.1), GetParam());
  AddDoubles(mat, "X042RPM", {1750}, GetParam());
  Mat_Close(mat);
  const std::string bytes = testing::ReadBytes(good);
  ASSERT_GT(bytes.size(), 200u);
  Recording full;
  ASSERT_TRUE(ReadMatFile(good, {}, &full).ok());
  // A cut exactly after the first variable (uncompressed: padded to 8 bytes) leaves a valid
  // file without the rpm variable; every other cut is an error.
  size_t first_end = 128 + 8 + (uint8_t(bytes[132]) | (uint8_t(bytes[133]) << 8));
  if (GetParam() == MAT_COMPRESSION_NONE) first_end = (first_end + 7) / 8 * 8;
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    Recording rec;
    const Status s = ReadMatFile(dir.Write("cut.mat", bytes.substr(0, cut)), {}, &rec);
    if (cut == first_end) {
      ASSERT_TRUE(s.ok()) << s.ToString();
      EXPECT_EQ(rec.samples_g, full.samples_g);
      EXPECT_EQ(rec.shaft_speed_rpm, 0);
    } else {
      EXPECT_FALSE(s.ok()) << "cut at " << cut;
      EXPECT_NE(s.code(), Code::kInternal) << s.ToString();
    }
  }
  const int failures = ReadEveryByteOverwrite(dir, bytes, {}, 16);
  EXPECT_GT(failures, 0);  // the structure checks do reject some
}

INSTANTIATE_TEST_SUITE_P(Compression, DamagedMatTest,
                         ::testing::Values(MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB));

}  // namespace
}  // namespace bdx
