// A token bucket: the per-stream window rate limit of DiagnoseStream.
#ifndef BEARINGDX_SERVER_TOKEN_BUCKET_H_
#define BEARINGDX_SERVER_TOKEN_BUCKET_H_

#include <algorithm>
#include <chrono>

namespace bdx {

// `rate_per_s` tokens a second, holding at most `burst` (starts full). Not thread-safe: one
// per stream.
class TokenBucket {
 public:
  using Clock = std::chrono::steady_clock;
  TokenBucket(double rate_per_s, double burst, Clock::time_point now)
      : rate_per_s_(rate_per_s), burst_(burst), tokens_(burst), last_(now) {}
  // Takes one token if there is one (after refilling for the time since the last call).
  bool TryTake(Clock::time_point now) {
    if (now > last_) {
      tokens_ = std::min(
          burst_, tokens_ + rate_per_s_ * std::chrono::duration<double>(now - last_).count());
      last_ = now;
    }
    if (tokens_ < 1) return false;
    tokens_ -= 1;
    return true;
  }

 private:
  double rate_per_s_;
  double burst_;
  double tokens_;
  Clock::time_point last_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_TOKEN_BUCKET_H_
