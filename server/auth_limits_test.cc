// The token checks and token files (server/auth.h), the per-stream rate limiter
// (server/token_bucket.h) and the escaping of client strings in logs (server/log_safe.h).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

#include "server/auth.h"
#include "server/log_safe.h"
#include "server/token_bucket.h"

namespace bdx {
namespace {

using std::chrono::milliseconds;

TEST(ConstantTimeEquals, AcceptsOnlyTheExactToken) {
  EXPECT_TRUE(ConstantTimeEquals("s3cret", "s3cret"));
  EXPECT_FALSE(ConstantTimeEquals("s3creT", "s3cret"));
  EXPECT_FALSE(ConstantTimeEquals("s3cre", "s3cret"));         // a prefix
  EXPECT_FALSE(ConstantTimeEquals("s3crets3cret", "s3cret"));  // the secret repeated
  EXPECT_FALSE(ConstantTimeEquals("", "s3cret"));
  EXPECT_FALSE(ConstantTimeEquals("x", ""));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
  // A difference in the last byte only is still a difference.
  const std::string a(4096, 'a');
  std::string b = a;
  b.back() = 'b';
  EXPECT_FALSE(ConstantTimeEquals(b, a));
}

TEST(TokenBucket, StartsFullThenRefusesUntilTimeRefillsIt) {
  const TokenBucket::Clock::time_point t0{};
  TokenBucket bucket(10, 10, t0);  // 10 windows/s, one second's burst
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(bucket.TryTake(t0)) << i;
  EXPECT_FALSE(bucket.TryTake(t0));
  EXPECT_FALSE(bucket.TryTake(t0 + milliseconds(50)));  // half a token
  EXPECT_TRUE(bucket.TryTake(t0 + milliseconds(100)));  // one token back
  EXPECT_FALSE(bucket.TryTake(t0 + milliseconds(100)));
  // A long pause refills to the burst, not beyond.
  int taken = 0;
  while (bucket.TryTake(t0 + milliseconds(60000))) ++taken;
  EXPECT_EQ(taken, 10);
}

TEST(TokenBucket, SustainedRateMatchesTheLimit) {
  TokenBucket::Clock::time_point t{};
  TokenBucket bucket(100, 100, t);
  int taken = 0;
  // 10 s of attempts every 1 ms: 100 burst + 100/s × 10 s.
  for (int i = 0; i <= 10000; ++i, t += milliseconds(1)) taken += bucket.TryTake(t);
  EXPECT_NEAR(taken, 100 + 1000, 2);
}

TEST(AdminAccess, AnyConfiguredTokenClosesDatabaseAdmin) {
  EXPECT_EQ(AdminAccessFor("", ""), AdminAccess::kOpen);
  EXPECT_EQ(AdminAccessFor("adm", ""), AdminAccess::kToken);
  EXPECT_EQ(AdminAccessFor("adm", "rd"), AdminAccess::kToken);
  // A read token alone must not leave DatabaseAdmin open.
  EXPECT_EQ(AdminAccessFor("", "rd"), AdminAccess::kDisabled);
}

class TokenFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/bdx-token-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/token";
  }
  void TearDown() override {
    unlink(path_.c_str());
    rmdir(dir_.c_str());
  }
  void Write(const std::string& content, mode_t mode) {
    std::ofstream(path_) << content;
    ASSERT_EQ(chmod(path_.c_str(), mode), 0);
  }
  std::string dir_, path_;
};

TEST_F(TokenFileTest, PrivateFileGivesTheTokenWithoutTrailingWhitespaceAndNoWarning) {
  Write("s3cret \n\n", 0600);
  std::string token, warning = "stale";
  ASSERT_TRUE(ReadTokenFile(path_, "--admin-token-file", &token, &warning).ok());
  EXPECT_EQ(token, "s3cret");
  EXPECT_EQ(warning, "");
}

TEST_F(TokenFileTest, WorldReadableFileWarnsWithItsModeAndTheFix) {
  Write("s3cret\n", 0644);
  std::string token, warning;
  ASSERT_TRUE(ReadTokenFile(path_, "--read-token-file", &token, &warning).ok());
  EXPECT_EQ(token, "s3cret");
  EXPECT_NE(warning.find("--read-token-file"), std::string::npos) << warning;
  EXPECT_NE(warning.find("0644"), std::string::npos) << warning;
  EXPECT_NE(warning.find("chmod 600"), std::string::npos) << warning;
  EXPECT_EQ(warning.find("s3cret"), std::string::npos) << "the warning shows the token";
}

TEST_F(TokenFileTest, EmptyOrMissingFileIsRefusedNamingTheFlag) {
  Write(" \n", 0600);
  std::string token, warning;
  Status s = ReadTokenFile(path_, "--admin-token-file", &token, &warning);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("--admin-token-file"), std::string::npos) << s.ToString();
  s = ReadTokenFile(dir_ + "/missing", "--admin-token-file", &token, &warning);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
}

TEST(LogSafe, ControlCharactersCannotSplitOrForgeALine) {
  EXPECT_EQ(LogSafe("pump-7"), "pump-7");
  EXPECT_EQ(LogSafe("a\nrpc=Diagnose code=OK"), "a\\nrpc=Diagnose code=OK");
  EXPECT_EQ(LogSafe("x\r\ty"), "x\\r\\ty");
  EXPECT_EQ(LogSafe(std::string("a\0b\x1b[31m", 8)), "a\\x00b\\x1b[31m");
  EXPECT_EQ(LogSafe("say \"hi\" \\ bye"), "say \\\"hi\\\" \\\\ bye");
  EXPECT_EQ(LogSafe("\xc3\xa9"), "\\xc3\\xa9");  // bytes outside ASCII, one by one
  const std::string escaped = LogSafe(std::string(1000, '\n'));
  EXPECT_EQ(escaped.find('\n'), std::string::npos);
}

TEST(LogSafe, LongInputIsCutAndMarkedWithItsLength) {
  const std::string s = LogSafe(std::string(300, 'a'), 256);
  EXPECT_EQ(s, std::string(256, 'a') + "...(300 bytes)");
}

}  // namespace
}  // namespace bdx
