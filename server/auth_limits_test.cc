// The shared token comparison and the per-stream rate limiter of server/diagnosis_service.h.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "server/diagnosis_service.h"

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

}  // namespace
}  // namespace bdx
