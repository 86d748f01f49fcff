#include "cli/command_line.h"

#include <gtest/gtest.h>

namespace bdx {
namespace {

const CommandSpec kSpec = {
    "diagnose",
    "FILE...",
    "test",
    {{"rpm", "R", "speed"}, {"json", "", "json"}, {"defect", "D", "defect", true}}};

TEST(ParseCommandArgs, SplitsFlagsValuesAndPositionals) {
  ParsedArgs a;
  ASSERT_TRUE(
      ParseCommandArgs({"a.mat", "--rpm", "1797", "b.csv", "--json", "--defect=x", "--defect", "y"},
                       kSpec, &a)
          .ok());
  EXPECT_EQ(a.positionals(), (std::vector<std::string>{"a.mat", "b.csv"}));
  double rpm = 0;
  ASSERT_TRUE(a.GetDouble("rpm", 0, 1, 1e5, &rpm).ok());
  EXPECT_DOUBLE_EQ(rpm, 1797);
  EXPECT_TRUE(a.Has("json"));
  EXPECT_EQ(a.GetAll("defect"), (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(a.help());
}

TEST(ParseCommandArgs, ASingleValuedFlagGivenTwiceTakesTheLastValue) {
  // `db regenerate $(cat deploy/default-db.args) --version NEW` overrides the file's version.
  ParsedArgs a;
  ASSERT_TRUE(ParseCommandArgs({"--rpm", "1", "--rpm=2"}, kSpec, &a).ok());
  EXPECT_EQ(a.Get("rpm"), "2");
  ASSERT_TRUE(ParseCommandArgs({"--defect", "x", "--defect", "y"}, kSpec, &a).ok());
  EXPECT_EQ(a.GetAll("defect").size(), 2u);  // repeatable flags keep every value
}

TEST(ParseCommandArgs, ReportsUnknownMissingAndBadValues) {
  ParsedArgs a;
  EXPECT_NE(ParseCommandArgs({"--nope"}, kSpec, &a).message().find("--nope"), std::string::npos);
  EXPECT_NE(ParseCommandArgs({"--rpm"}, kSpec, &a).message().find("missing value"),
            std::string::npos);
  ASSERT_TRUE(ParseCommandArgs({"--rpm", "fast"}, kSpec, &a).ok());
  double rpm = 0;
  Status s = a.GetDouble("rpm", 0, 1, 10, &rpm);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("--rpm"), std::string::npos);
  ASSERT_TRUE(ParseCommandArgs({"--rpm", "100"}, kSpec, &a).ok());
  EXPECT_NE(a.GetDouble("rpm", 0, 1, 10, &rpm).message().find("[1, 10]"), std::string::npos);
}

TEST(ParseCommandArgs, HelpIsAlwaysAcceptedAndUsageListsEveryFlag) {
  ParsedArgs a;
  ASSERT_TRUE(ParseCommandArgs({"--help"}, kSpec, &a).ok());
  EXPECT_TRUE(a.help());
  const std::string usage = CommandUsage(kSpec);
  for (const FlagSpec& f : kSpec.flags) EXPECT_NE(usage.find("--" + f.name), std::string::npos);
}

}  // namespace
}  // namespace bdx
