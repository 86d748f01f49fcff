// The in-memory, immutable form of one complete build: what the matcher searches. Loaded once
// from the database (the active build of a bearing or a named version) and shared read-only
// between threads through std::shared_ptr<const Build>.
#ifndef BEARINGDX_ENGINE_STORE_BUILD_H_
#define BEARINGDX_ENGINE_STORE_BUILD_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/range_table.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/store/database.h"

namespace bdx {

// The rows of one operating condition as contiguous arrays (structure of arrays; row i's
// features are features[i * kRowFeatureCount ... + kRowFeatureCount)).
struct ConditionRows {
  ConditionInfo condition;       // id, rpm, load
  std::vector<double> features;  // size() * kRowFeatureCount, row-major
  std::vector<Location> location;
  std::vector<double> width_mm;
  std::vector<double> depth_mm;
  // Outer rows' pit position from the load centre, degrees (RowRecord::angle_deg); may be left
  // empty by FromParts' callers (all 0).
  std::vector<double> angle_deg;
  std::vector<int> range_code;
  std::vector<int64_t> grid_index;
  size_t size() const { return location.size(); }
  const double* row(size_t i) const { return features.data() + i * kRowFeatureCount; }
};

class Build {
 public:
  // Loads a complete build by version. NotFound for an unknown version; FailedPrecondition
  // when that build is not complete (an incomplete build is never served).
  static Status LoadVersion(Database* db, const std::string& version,
                            std::shared_ptr<const Build>* out);
  // Loads the active build of a bearing ("" means "6205-2RS"). FailedPrecondition when the
  // bearing has no active build.
  static Status LoadActive(Database* db, const std::string& designation,
                           std::shared_ptr<const Build>* out);
  // Assembles a build from parts already in memory (tests, tools). InvalidArgument when the
  // range table is invalid, a condition's arrays disagree in size, or a feature is not finite.
  static Status FromParts(BuildInfo info, RangeTable range_table,
                          std::vector<ConditionRows> conditions, std::shared_ptr<const Build>* out);

  const BuildInfo& info() const { return info_; }
  const std::string& version() const { return info_.version; }
  const BearingGeometry& bearing() const { return info_.bearing; }
  const RangeTable& range_table() const { return range_table_; }
  // Ordered by shaft speed (rpm), then load (N).
  const std::vector<ConditionRows>& conditions() const { return conditions_; }
  size_t row_count() const;
  // The distinct positions of the outer-race rows, degrees from the load centre, ascending;
  // empty without outer rows (a build without the axis has its outer rows at 0).
  std::vector<double> OuterPositionsDeg() const;

 private:
  Build() = default;
  BuildInfo info_;
  RangeTable range_table_;
  std::vector<ConditionRows> conditions_;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_STORE_BUILD_H_
