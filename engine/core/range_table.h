// Defect-range codes (paper §6.3): a width interval per code, stored per build as data so the
// matcher never hard-codes them.
#ifndef BEARINGDX_ENGINE_CORE_RANGE_TABLE_H_
#define BEARINGDX_ENGINE_CORE_RANGE_TABLE_H_

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// One code. Code 0 is reserved for "healthy" (no defect) and has lower = upper = 0.
// Defect codes cover [lower_mm, upper_mm), or [lower_mm, upper_mm] when upper_inclusive.
struct RangeCode {
  int code = 0;
  double lower_mm = 0;  // defect width, mm
  double upper_mm = 0;  // defect width, mm
  bool upper_inclusive = false;
  bool operator==(const RangeCode&) const = default;
};

// An ordered set of codes: code 0 (healthy) plus defect codes with contiguous,
// non-overlapping, increasing intervals.
class RangeTable {
 public:
  RangeTable() = default;
  explicit RangeTable(std::vector<RangeCode> codes) : codes_(std::move(codes)) {}

  // The paper's intervals: 0 healthy; 1 [0,0.1) 2 [0.1,0.2) 3 [0.2,0.4) 4 [0.4,0.5)
  // 5 [0.5,0.6) 6 [0.6,0.7) 7 [0.7,2.0] mm.
  static RangeTable PaperDefault();

  // Codes unique, code 0 present and degenerate, defect intervals increasing, each
  // lower < upper, contiguous (next lower == previous upper), only the last may be inclusive.
  bool IsValid(std::string* error) const;

  // The defect code whose interval holds width_mm. NotFound (naming the width and the covered
  // span) when no interval does.
  Status CodeForWidth(double width_mm, RangeCode* out) const;
  // The entry for `code`; NotFound if absent.
  Status Find(int code, RangeCode* out) const;

  const std::vector<RangeCode>& codes() const { return codes_; }

 private:
  std::vector<RangeCode> codes_;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_CORE_RANGE_TABLE_H_
