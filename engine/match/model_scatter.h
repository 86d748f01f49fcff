// The model's own scatter of signatures: how far a window that the database's model simulates
// lies from the database, the scale against which a measured window's distance is read.
//
// For the rows of one condition and one location, a row's distance to the nearest OTHER row
// (the matcher's RMS z-score distance over a mode's features, matcher.h step 3) is the
// distance at which a window of the model — another draw of its background, cage slip and
// impacts, a width between the grid's — meets its nearest signature. The q-quantile of that
// distance over the rows is the model's scatter: q of the model's own windows lie within it.
// A measured window several times farther is one the model does not describe (a machine
// unlike the model), and the widths of its nearest rows say nothing about its size.
#ifndef BEARINGDX_ENGINE_MATCH_MODEL_SCATTER_H_
#define BEARINGDX_ENGINE_MATCH_MODEL_SCATTER_H_

#include <cstddef>
#include <vector>

#include "engine/core/location.h"

namespace bdx {

struct ModelScatterOptions {
  double quantile = 0.95;  // of the nearest-other-row distances, in (0, 1)
  // Rows whose nearest other row is searched (evenly spread over the location's rows; all
  // when there are fewer). Each is compared with every row, so the cost is probes × rows.
  size_t max_probes = 256;
};

// rows: the condition's normalised features, row-major, `stride` values a row, of which the
// first `used` are compared; weight[k] (k < used) is 1 for a feature the distance counts and
// 0 for one it does not (a constant feature); location: each row's location. Returns the
// options' quantile of the distance from the probed rows of `at` to their nearest other row
// of `at`, the squared differences summed over the weighted features and divided by their
// count; NaN with fewer than two rows of `at` or no weighted feature.
double NearestOtherRowQuantile(const std::vector<double>& rows, size_t stride, int used,
                               const double* weight, const std::vector<Location>& location,
                               Location at, const ModelScatterOptions& options = {});

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_MODEL_SCATTER_H_
