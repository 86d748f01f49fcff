// Small synthetic builds for the engine/match tests: features that vary smoothly with width and
// clearly with location, at any speed, with no simulator or database behind them.
#ifndef BEARINGDX_ENGINE_MATCH_SYNTHETIC_BUILD_H_
#define BEARINGDX_ENGINE_MATCH_SYNTHETIC_BUILD_H_

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "engine/core/range_table.h"
#include "engine/core/signature.h"
#include "engine/store/build.h"

namespace bdx {

// Appends one row to a condition.
inline void AddRow(ConditionRows* c, Location loc, double width_mm, const RangeTable& table,
                   const FeatureVector& f) {
  c->features.insert(c->features.end(), f.begin(), f.end());
  c->location.push_back(loc);
  c->width_mm.push_back(width_mm);
  c->depth_mm.push_back(loc == Location::kNone ? 0 : 0.28);
  RangeCode rc{};
  if (loc != Location::kNone) {
    EXPECT_TRUE(table.CodeForWidth(width_mm, &rc).ok());
  }
  c->range_code.push_back(rc.code);
  c->grid_index.push_back(static_cast<int64_t>(c->grid_index.size()));
}

// Features that vary smoothly with width and clearly with location (a stand-in for the chain).
inline FeatureVector SyntheticFeatures(Location loc, double width_mm, double rpm) {
  const double l = static_cast<int>(loc);
  FeatureVector f{};
  for (int k = 0; k < kRowFeatureCount; ++k) {
    f[k] = 2.0 + std::sin(1.3 * k + 2.1 * l) * (1.0 + 3.0 * width_mm) + 0.001 * rpm * (k % 3);
  }
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) f[k] = std::abs(f[k]) + 1.0;
  return f;
}

inline ConditionRows MakeCondition(int64_t id, double rpm, double load_n, const RangeTable& table) {
  ConditionRows c;
  c.condition.id = id;
  c.condition.shaft_speed_rpm = rpm;
  c.condition.radial_load_n = load_n;
  AddRow(&c, Location::kNone, 0, table, SyntheticFeatures(Location::kNone, 0, rpm));
  for (Location loc : {Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
    for (double w = 0.05; w <= 0.7 + 1e-9; w += 0.05) {
      AddRow(&c, loc, w, table, SyntheticFeatures(loc, w, rpm));
    }
  }
  return c;
}

inline std::shared_ptr<const Build> MakeBuild(std::vector<ConditionRows> conds,
                                              RangeTable table = RangeTable::PaperDefault()) {
  BuildInfo info;
  info.version = "synthetic";
  info.state = BuildState::kComplete;
  std::shared_ptr<const Build> b;
  Status s = Build::FromParts(info, std::move(table), std::move(conds), &b);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return b;
}

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_MATCH_SYNTHETIC_BUILD_H_
