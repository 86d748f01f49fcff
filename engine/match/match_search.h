// The working state of one Matcher::Match call, shared by its steps (matcher.cc: the
// conditions and the row scan; match_decision.cc: detection, arbitration, size, confidence).
// Internal to engine/match.
#ifndef BEARINGDX_ENGINE_MATCH_MATCH_SEARCH_H_
#define BEARINGDX_ENGINE_MATCH_MATCH_SEARCH_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "engine/core/range_table.h"
#include "engine/core/signature.h"
#include "engine/match/matcher.h"

namespace bdx {
namespace internal {

// The k rows nearest the query among those offered (k ≤ kMaxSizeNeighbours): a max-heap on
// distance in a fixed buffer, so that Match allocates nothing for it.
class NearestRows {
 public:
  explicit NearestRows(int k) : k_(static_cast<size_t>(k)) {}
  void Offer(double d2, double width_mm, double depth_mm) {
    if (n_ < k_) {
      heap_[n_++] = {d2, width_mm, depth_mm};
      std::push_heap(heap_.begin(), End());
    } else if (d2 < heap_[0].d2) {
      std::pop_heap(heap_.begin(), End());
      heap_[n_ - 1] = {d2, width_mm, depth_mm};
      std::push_heap(heap_.begin(), End());
    }
  }
  // Step 4c: width and depth of the lower-median row by width (a row's own), and the smallest
  // and largest width; r unchanged when nothing was offered.
  void SizeInto(MatchResult* r) {
    if (n_ == 0) return;
    std::sort(heap_.begin(), End(),
              [](const Near& a, const Near& b) { return a.width_mm < b.width_mm; });
    const Near& mid = heap_[(n_ - 1) / 2];
    r->width_mm = mid.width_mm;
    r->depth_mm = mid.depth_mm;
    r->width_low_mm = heap_[0].width_mm;
    r->width_high_mm = heap_[n_ - 1].width_mm;
  }

 private:
  struct Near {
    double d2;
    double width_mm, depth_mm;
    bool operator<(const Near& o) const { return d2 < o.d2; }
  };
  std::array<Near, MatcherOptions::kMaxSizeNeighbours>::iterator End() {
    return heap_.begin() + static_cast<ptrdiff_t>(n_);
  }
  size_t k_;
  size_t n_ = 0;
  std::array<Near, MatcherOptions::kMaxSizeNeighbours> heap_;
};

// Per location, indexed by static_cast<int>(Location) − 1 (none, inner, outer, ball).
inline int LocationSlot(Location l) { return static_cast<int>(l) - 1; }

struct MatchSearch {
  MatchSearch() { best_loc_sq.fill(INFINITY); }
  FeatureVector query{};  // transformed and z-scored (steps 2)
  int used = 0;           // features the mode compares: 6 or 12
  double inv_n = 1;       // 1 / number of weighted features among them
  // Detection on (step 0): "none" is the detector's answer alone, the search is among defect
  // rows.
  bool detect = false;
  // The thresholds in force: the query's (an asset's), else the options' (steps 0, 4, 5).
  double detection_kurtosis = 0;
  double line_min_ratio = 0;
  bool line_present = false;       // a BPFO, BPFI or 2×BSF line above the line threshold
  int dominant_line = -1;          // step 4's dominant family (0 BPFO, 1 BPFI, 2 2×BSF), or -1
  std::vector<size_t> conditions;  // searched, into build->conditions()
  double best_sq = INFINITY;       // squared distance of the answer's row (× n)
  std::array<double, 4> best_loc_sq;
  std::array<size_t, 4> best_loc_condition{}, best_loc_row{};
};

// The codes of the range table whose intervals meet [width_low_mm, width_high_mm] (healthy:
// the answer's code alone).
inline std::vector<int> CodesSpanned(const RangeTable& table, const MatchResult& r) {
  if (r.location == Location::kNone) return {r.range_code};
  std::vector<int> codes;
  for (const RangeCode& c : table.codes()) {
    if (c.code == 0) continue;
    const bool below =
        c.upper_inclusive ? r.width_low_mm > c.upper_mm : r.width_low_mm >= c.upper_mm;
    if (below || r.width_high_mm < c.lower_mm) continue;
    codes.push_back(c.code);
  }
  if (codes.empty()) codes.push_back(r.range_code);  // outside the table: the answer's own
  std::sort(codes.begin(), codes.end());
  return codes;
}

}  // namespace internal
}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_MATCH_SEARCH_H_
