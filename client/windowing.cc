#include "client/windowing.h"

#include <algorithm>
#include <cmath>

namespace bdx {

std::vector<WindowSpan> CutWindows(size_t n, double sample_rate_hz, double window_s) {
  std::vector<WindowSpan> out;
  if (n == 0) return out;
  const size_t len = static_cast<size_t>(std::llround(window_s * sample_rate_hz));
  if (len == 0 || len >= n) {
    out.push_back({0, n});
    return out;
  }
  for (size_t start = 0; start + len <= n; start += len) out.push_back({start, len});
  return out;
}

int MajorityVote(const std::vector<int>& votes, int num_values) {
  if (votes.empty()) return -1;
  std::vector<int> count(num_values, 0);
  for (int v : votes) {
    if (v >= 0 && v < num_values) ++count[v];
  }
  int best = 0;
  for (int v = 1; v < num_values; ++v) {
    if (count[v] > count[best]) best = v;
  }
  return best;
}

MedianSize MedianOfWindows(std::vector<double> widths_mm, std::vector<int> range_codes) {
  MedianSize m;
  m.windows = widths_mm.size();
  if (!widths_mm.empty()) {
    std::sort(widths_mm.begin(), widths_mm.end());
    const size_t h = widths_mm.size() / 2;
    m.width_mm = widths_mm.size() % 2 ? widths_mm[h] : 0.5 * (widths_mm[h - 1] + widths_mm[h]);
  }
  if (!range_codes.empty()) {
    std::sort(range_codes.begin(), range_codes.end());
    m.range_code = range_codes[(range_codes.size() - 1) / 2];
  }
  return m;
}

}  // namespace bdx
