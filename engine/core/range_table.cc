#include "engine/core/range_table.h"

#include <cmath>
#include <set>
#include <sstream>

namespace bdx {

RangeTable RangeTable::PaperDefault() {
  return RangeTable({{0, 0.0, 0.0, false},
                     {1, 0.0, 0.1, false},
                     {2, 0.1, 0.2, false},
                     {3, 0.2, 0.4, false},
                     {4, 0.4, 0.5, false},
                     {5, 0.5, 0.6, false},
                     {6, 0.6, 0.7, false},
                     {7, 0.7, 2.0, true}});
}

bool RangeTable::IsValid(std::string* error) const {
  std::set<int> seen;
  bool have_healthy = false;
  const RangeCode* prev = nullptr;
  for (size_t i = 0; i < codes_.size(); ++i) {
    const RangeCode& c = codes_[i];
    std::ostringstream who;
    who << "range_codes[" << i << "] (code " << c.code << ")";
    if (!seen.insert(c.code).second) {
      *error = who.str() + ": duplicate code";
      return false;
    }
    if (!std::isfinite(c.lower_mm) || !std::isfinite(c.upper_mm)) {
      *error = who.str() + ": bounds must be finite";
      return false;
    }
    if (c.code == 0) {
      if (c.lower_mm != 0 || c.upper_mm != 0) {
        *error = who.str() + ": the healthy code 0 must have lower_mm = upper_mm = 0";
        return false;
      }
      have_healthy = true;
      continue;
    }
    if (c.code < 0) {
      *error = who.str() + ": code must be >= 0";
      return false;
    }
    if (c.lower_mm < 0 || !(c.lower_mm < c.upper_mm)) {
      *error = who.str() + ": needs 0 <= lower_mm < upper_mm";
      return false;
    }
    if (prev != nullptr) {
      if (c.code <= prev->code) {
        *error = who.str() + ": defect codes must increase";
        return false;
      }
      if (std::abs(c.lower_mm - prev->upper_mm) > 1e-12) {
        *error = who.str() +
                 ": lower_mm must equal the previous code's upper_mm (intervals "
                 "are contiguous)";
        return false;
      }
      if (prev->upper_inclusive) {
        *error = who.str() + ": only the last defect code may include its upper bound";
        return false;
      }
    }
    prev = &c;
  }
  if (!have_healthy) {
    *error = "range_codes: the healthy code 0 is missing";
    return false;
  }
  if (prev == nullptr) {
    *error = "range_codes: no defect code";
    return false;
  }
  return true;
}

Status RangeTable::CodeForWidth(double width_mm, RangeCode* out) const {
  double lo = 0, hi = 0;
  bool any = false;
  for (const RangeCode& c : codes_) {
    if (c.code == 0) continue;
    if (!any) lo = c.lower_mm;
    any = true;
    hi = c.upper_mm;
    const bool below_upper = c.upper_inclusive ? width_mm <= c.upper_mm : width_mm < c.upper_mm;
    if (width_mm >= c.lower_mm && below_upper) {
      *out = c;
      return Status::Ok();
    }
  }
  std::ostringstream msg;
  msg << "width_mm " << width_mm << " lies outside the range table";
  if (any) msg << " (codes cover " << lo << " to " << hi << " mm)";
  return Status::NotFound(msg.str());
}

Status RangeTable::Find(int code, RangeCode* out) const {
  for (const RangeCode& c : codes_) {
    if (c.code == code) {
      *out = c;
      return Status::Ok();
    }
  }
  return Status::NotFound("range code " + std::to_string(code) + " is not in the table");
}

}  // namespace bdx
