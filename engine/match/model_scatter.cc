#include "engine/match/model_scatter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bdx {

double NearestOtherRowQuantile(const std::vector<double>& rows, size_t stride, int used,
                               const double* weight, const std::vector<Location>& location,
                               Location at, const ModelScatterOptions& options) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<size_t> members;
  for (size_t i = 0; i < location.size(); ++i) {
    if (location[i] == at) members.push_back(i);
  }
  int weighted = 0;
  for (int k = 0; k < used; ++k) weighted += weight[k] != 0;
  if (members.size() < 2 || weighted == 0 || options.max_probes == 0) return nan;
  const size_t probes = std::min(options.max_probes, members.size());
  std::vector<double> nearest;
  nearest.reserve(probes);
  for (size_t p = 0; p < probes; ++p) {
    // Evenly spread over the members (their grid order: widths, positions).
    const size_t i = members[p * members.size() / probes];
    const double* a = rows.data() + i * stride;
    double best = INFINITY;
    for (size_t j : members) {
      if (j == i) continue;
      const double* b = rows.data() + j * stride;
      double d2 = 0;
      for (int k = 0; k < used; ++k) d2 += weight[k] * (a[k] - b[k]) * (a[k] - b[k]);
      best = std::min(best, d2);
    }
    nearest.push_back(std::sqrt(best / weighted));
  }
  // The lower empirical quantile: the smallest distance with at least q of the probes at or
  // below it.
  const size_t k = static_cast<size_t>(
      std::ceil(std::clamp(options.quantile, 0.0, 1.0) * static_cast<double>(probes)));
  const size_t idx = std::min(probes - 1, k == 0 ? 0 : k - 1);
  std::nth_element(nearest.begin(), nearest.begin() + static_cast<ptrdiff_t>(idx), nearest.end());
  return nearest[idx];
}

}  // namespace bdx
