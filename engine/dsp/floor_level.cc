#include "engine/dsp/floor_level.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bdx {

bool FloorLevelOptions::IsValid(std::string* error) const {
  if (!(block_s > 0 && block_s <= 1)) {
    *error = "block_s must be in (0, 1] s";
    return false;
  }
  if (!(quantile > 0 && quantile < 1)) {
    *error = "quantile must be in (0, 1)";
    return false;
  }
  return true;
}

Status FloorLevel(const double* x, size_t n, double fs_hz, const FloorLevelOptions& options,
                  double* floor) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("floor level: " + error);
  if (!(fs_hz > 0)) return Status::InvalidArgument("floor level: fs_hz must be > 0");
  const size_t block = static_cast<size_t>(std::lround(options.block_s * fs_hz));
  if (block < 2) return Status::InvalidArgument("floor level: a block holds under 2 samples");
  const size_t blocks = n / block;
  if (blocks < 10) return Status::InvalidArgument("floor level: fewer than 10 blocks");
  double mean = 0;
  for (size_t i = 0; i < blocks * block; ++i) mean += x[i];
  mean /= static_cast<double>(blocks * block);
  std::vector<double> ms(blocks);
  for (size_t b = 0; b < blocks; ++b) {
    double s = 0;
    for (size_t i = b * block; i < (b + 1) * block; ++i) s += (x[i] - mean) * (x[i] - mean);
    ms[b] = s / static_cast<double>(block);
  }
  // The lower order statistic at the quantile (a block's own value).
  const auto at = ms.begin() + static_cast<ptrdiff_t>(options.quantile * (blocks - 1));
  std::nth_element(ms.begin(), at, ms.end());
  *floor = std::sqrt(*at);
  return Status::Ok();
}

}  // namespace bdx
