// Cutting a recording into non-overlapping analysis windows, and per-file majority votes.
#ifndef BEARINGDX_CLIENT_WINDOWING_H_
#define BEARINGDX_CLIENT_WINDOWING_H_

#include <cstddef>
#include <vector>

namespace bdx {

struct WindowSpan {
  size_t start = 0;   // first sample
  size_t length = 0;  // samples
};

// Non-overlapping windows of round(window_s · fs) samples from the start; a trailing rest
// shorter than a window is dropped. A recording shorter than one window gives one window of
// all its samples (the server decides whether that is long enough). Empty when n == 0.
std::vector<WindowSpan> CutWindows(size_t n, double sample_rate_hz, double window_s);

// Index of the most frequent value in `votes` (values 0..num_values-1); ties go to the
// smaller value. -1 when `votes` is empty.
int MajorityVote(const std::vector<int>& votes, int num_values);

// A recording's size answer from its windows: the median of their widths (mm; the mean of
// the two middle values for an even count) and the lower median of their range codes, so a
// window or two sized far off do not move it. All zero when there are no windows.
struct MedianSize {
  double width_mm = 0;
  int range_code = 0;
  size_t windows = 0;  // windows the medians are over
};
MedianSize MedianOfWindows(std::vector<double> widths_mm, std::vector<int> range_codes);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_WINDOWING_H_
