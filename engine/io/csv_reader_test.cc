// CSV reader: column choice, time column, comments, and malformed files with line numbers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/io/io_test_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

using Code = Status::Code;

Status ReadText(const std::string& text, const ReadOptions& options, Recording* rec) {
  testing::TempDir dir;
  return ReadCsvFile(dir.Write("x.csv", text), options, rec);
}

TEST(CsvReader, SingleColumnWithoutHeaderTakesTheRateFromOptions) {
  ReadOptions options;
  options.sample_rate_hz = 25600;
  Recording rec;
  ASSERT_TRUE(ReadText("0.5\n-1.25e-3\n+2\n3.0\n", options, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{0.5, -1.25e-3, 2, 3}));
  EXPECT_EQ(rec.sample_rate_hz, 25600);
  EXPECT_EQ(rec.variable, "column 1");
  ASSERT_TRUE(ReadText("1\n2\n", {}, &rec).ok());
  EXPECT_EQ(rec.sample_rate_hz, 0);  // unknown: the caller must supply it
}

TEST(CsvReader, TimeColumnGivesTheRateAndAccelerationColumnIsChosen) {
  Recording rec;
  const Status s = ReadText(
      "# written by a test\n"
      "time_s,acceleration_g,temperature_c\n"
      "0.000,1.5,20\n"
      "0.001,2.5,20\n"
      "\n"
      "0.002,3.5,21  # inline comment\n",
      {}, &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rec.samples_g, (std::vector<double>{1.5, 2.5, 3.5}));
  EXPECT_EQ(rec.sample_rate_hz, 1000);
  EXPECT_EQ(rec.variable, "acceleration_g");
}

TEST(CsvReader, TimeColumnMayBeNamedTimeOrT) {
  for (const char* name : {"time", "t", "Time"}) {
    Recording rec;
    const std::string text = std::string(name) + ",acc\n0,1\n0.00002048,2\n0.00004096,3\n";
    const Status s = ReadText(text, {}, &rec);
    ASSERT_TRUE(s.ok()) << name << ": " << s.ToString();
    EXPECT_NEAR(rec.sample_rate_hz, 48828.125, 1e-6) << name;
    EXPECT_EQ(rec.samples_g, (std::vector<double>{1, 2, 3})) << name;
  }
}

TEST(CsvReader, TimeColumnRateWinsOverOptionsRate) {
  ReadOptions options;
  options.sample_rate_hz = 48000;
  Recording rec;
  ASSERT_TRUE(ReadText("time_s,a\n0,1\n0.5,2\n1.0,3\n", options, &rec).ok());
  EXPECT_EQ(rec.sample_rate_hz, 2);
  EXPECT_EQ(rec.variable, "a");
}

TEST(CsvReader, ChannelNameIndexAndLastColumnRules) {
  const std::string text = "time_s;DE;FE;BA\r\n0;1;2;3\r\n0.5;4;5;6\r\n";
  Recording rec;
  ASSERT_TRUE(ReadText(text, {}, &rec).ok());  // default channel "DE" names a column
  EXPECT_EQ(rec.samples_g, (std::vector<double>{1, 4}));
  ReadOptions options;
  options.channel = "ba";  // case-insensitive
  ASSERT_TRUE(ReadText(text, options, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{3, 6}));
  options.channel = "2";  // 0-based index
  ASSERT_TRUE(ReadText(text, options, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{2, 5}));
  EXPECT_EQ(rec.variable, "FE");
  options.channel = "4";
  EXPECT_EQ(ReadText(text, options, &rec).code(), Code::kNotFound);
  options.channel = "vertical";
  const Status s = ReadText(text, options, &rec);
  EXPECT_EQ(s.code(), Code::kNotFound);
  EXPECT_NE(s.message().find("time_s, DE, FE, BA"), std::string::npos) << s.message();
  // Default channel with neither DE nor acceleration_g: the last non-time column.
  ASSERT_TRUE(ReadText("x\ty\ttime_s\n1\t2\t0\n3\t4\t0.1\n", {}, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{2, 4}));
  EXPECT_EQ(rec.sample_rate_hz, 10);
}

TEST(CsvReader, QuotedHeaderAndByteOrderMark) {
  Recording rec;
  ASSERT_TRUE(ReadText("\xEF\xBB\xBF\"time_s\",\"acceleration_g\"\n0,7\n0.25,8\n", {}, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{7, 8}));
  EXPECT_EQ(rec.sample_rate_hz, 4);
}

struct Malformed {
  const char* text;
  Code code;
  const char* message_part;
};

TEST(CsvReader, MalformedFilesNameTheLineAndProblem) {
  const Malformed cases[] = {
      {"time_s,acceleration_g\n0,1\n0.1,abc\n", Code::kCorruption, "line 3 column 2: 'abc'"},
      {"1\n2\nnan\n", Code::kCorruption, "line 3 column 1: 'nan' is NaN"},
      {"# c\n1\n-inf\n", Code::kCorruption, "line 3 column 1: '-inf' is infinite"},
      {"a,b\n1,2\n3\n", Code::kCorruption, "line 3 has 1 fields, expected 2"},
      {"a,b\n1,2\n3,4,5\n", Code::kCorruption, "line 3 has 3 fields"},
      {"1\n\n2x\n", Code::kCorruption, "line 3 column 1: '2x' is not a number"},
      {"a,b\n1,\n", Code::kCorruption, "line 2 column 2: '' is not a number"},
      {"", Code::kCorruption, "no data rows"},
      {"# only a comment\n\n", Code::kCorruption, "no data rows"},
      {"time_s,acceleration_g\n", Code::kCorruption, "no data rows"},
      {"time_s,acceleration_g\n0,1\n", Code::kCorruption, "at least 2 rows"},
      {"time_s,acceleration_g\n0,1\n0.1,1\n0.3,1\n0.4,1\n", Code::kCorruption,
       "not uniformly spaced"},
      {"time_s,acceleration_g\n0.2,1\n0.1,1\n0,1\n", Code::kCorruption, "does not increase"},
      {"time_s\n0\n1\n", Code::kCorruption, "only a time column"},
  };
  for (const Malformed& c : cases) {
    SCOPED_TRACE(c.text);
    Recording rec;
    const Status s = ReadText(c.text, {}, &rec);
    EXPECT_EQ(s.code(), c.code) << s.ToString();
    EXPECT_NE(s.message().find(c.message_part), std::string::npos) << s.message();
  }
}

TEST(CsvReader, BadPathsAndLimits) {
  testing::TempDir dir;
  Recording rec;
  EXPECT_EQ(ReadCsvFile(dir.File("absent.csv"), {}, &rec).code(), Code::kNotFound);
  EXPECT_EQ(ReadCsvFile(dir.path().string(), {}, &rec).code(), Code::kInvalidArgument);
  ReadOptions options;
  options.max_samples = 2;
  EXPECT_EQ(ReadText("1\n2\n3\n", options, &rec).code(), Code::kInvalidArgument);
  EXPECT_TRUE(ReadText("1\n2\n", options, &rec).ok());
  std::string binary(300, '\0');
  for (size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>(i * 37);
  EXPECT_EQ(ReadText(binary, {}, &rec).code(), Code::kCorruption);
}

TEST(SignalFile, DispatchesByExtension) {
  testing::TempDir dir;
  Recording rec;
  ASSERT_TRUE(ReadSignalFile(dir.Write("a.CSV", "1\n2\n"), {}, &rec).ok());
  EXPECT_EQ(rec.samples_g.size(), 2u);
  ASSERT_TRUE(ReadSignalFile(dir.Write("a.txt", "1\n2\n3\n"), {}, &rec).ok());
  EXPECT_EQ(rec.samples_g.size(), 3u);
  EXPECT_EQ(ReadSignalFile(dir.Write("a.mp3", "x"), {}, &rec).code(), Code::kInvalidArgument);
  EXPECT_EQ(ReadSignalFile(dir.Write("noext", "x"), {}, &rec).code(), Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
