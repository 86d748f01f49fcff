#include "engine/match/matcher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>
#include <utility>

#include "engine/match/synthetic_build.h"

namespace bdx {
namespace {

// The nearest row alone gives the size (step 4c off): the tests of steps 0–5 check which row.
MatcherOptions NearestRow() {
  MatcherOptions o;
  o.size_neighbours = 1;
  return o;
}

void SplitFeatures(const double* f, Indices* idx, EnvelopeEvidence* env) {
  FromFeatureVector(f, idx, env);
}

// The answer to a query of features q at 1797 rpm in `mode` (the match must succeed).
MatchResult MatchFeatures(const Matcher& m, const FeatureVector& q, MatchMode mode) {
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(q.data(), &idx, &env);
  MatchResult r;
  EXPECT_TRUE(m.Match(idx, env, {1797, NAN, mode}, &r).ok());
  return r;
}

TEST(Matcher, QueryEqualToARowReturnsThatRow) {
  const RangeTable t = RangeTable::PaperDefault();
  auto build = MakeBuild({MakeCondition(1, 1797, 0, t), MakeCondition(2, 1730, 0, t)});
  Matcher m(build, NearestRow());
  for (MatchMode mode : {MatchMode::kPaper, MatchMode::kIndicesAndEnvelope}) {
    const ConditionRows& c = build->conditions()[1];  // 1797 (sorted by rpm)
    ASSERT_EQ(c.condition.shaft_speed_rpm, 1797);
    for (size_t i = 0; i < c.size(); ++i) {
      Indices idx;
      EnvelopeEvidence env;
      SplitFeatures(c.row(i), &idx, &env);
      MatchQuery q;
      q.shaft_speed_rpm = 1797;
      q.mode = mode;
      MatchResult r;
      ASSERT_TRUE(m.Match(idx, env, q, &r).ok());
      EXPECT_EQ(r.condition_index, 1u);
      EXPECT_EQ(r.row_index, i);
      EXPECT_EQ(r.location, c.location[i]);
      EXPECT_EQ(r.width_mm, c.width_mm[i]);
      EXPECT_EQ(r.range_code, c.range_code[i]);
      EXPECT_NEAR(r.distance, 0.0, 1e-12);
      EXPECT_NEAR(r.confidence, 1.0, 1e-9);
      EXPECT_EQ(r.best_distance_by_location[static_cast<int>(c.location[i]) - 1], r.distance);
      ASSERT_EQ(r.condition_rpms, std::vector<double>{1797});
    }
  }
}

TEST(Matcher, DistanceIsRmsOfZScores) {
  // Two rows, one feature varying: z-scores are ±1, so a query at row 0 is sqrt(4/1) = 2 from
  // row 1 in the one informative feature (the other features are constant: weight 0).
  const RangeTable t = RangeTable::PaperDefault();
  ConditionRows c;
  c.condition.shaft_speed_rpm = 1797;
  FeatureVector a{}, b{};
  a.fill(1.0);
  b.fill(1.0);
  b[0] = 3.0;
  AddRow(&c, Location::kInnerRace, 0.1, t, a);
  AddRow(&c, Location::kOuterRace, 0.1, t, b);
  Matcher m(MakeBuild({c}), NearestRow());
  EXPECT_EQ(m.feature_inverse_scale()[1], 0.0);
  EXPECT_DOUBLE_EQ(m.feature_inverse_scale()[0], 1.0);  // σ of {1, 3}
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(a.data(), &idx, &env);
  MatchResult r;
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &r).ok());
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_DOUBLE_EQ(r.best_distance_by_location[static_cast<int>(Location::kOuterRace) - 1], 2.0);
  EXPECT_TRUE(std::isinf(r.best_distance_by_location[static_cast<int>(Location::kBall) - 1]));
  // Halfway between: equal distance to both locations, no confidence.
  idx.impulse_factor = 2.0;
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &r).ok());
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_DOUBLE_EQ(r.confidence, 0.0);
  // A quarter of the way from row 0: d1 = 0.5, d2 = 1.5, confidence = 1 − 1/3.
  idx.impulse_factor = 1.5;
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &r).ok());
  EXPECT_DOUBLE_EQ(r.distance, 0.5);
  EXPECT_NEAR(r.confidence, 2.0 / 3.0, 1e-12);
}

TEST(Matcher, PicksTheNearestConditionBySpeed) {
  const RangeTable t = RangeTable::PaperDefault();
  // The same feature vector means "inner 0.1 mm" at 1797 rpm but "ball 0.6 mm" at 1730 rpm.
  const FeatureVector f = SyntheticFeatures(Location::kOuterRace, 0.33, 0);
  ConditionRows fast = MakeCondition(1, 1797, 0, t);
  ConditionRows slow = MakeCondition(2, 1730, 0, t);
  AddRow(&fast, Location::kInnerRace, 0.1, t, f);
  AddRow(&slow, Location::kBall, 0.6, t, f);
  Matcher m(MakeBuild({fast, slow}), NearestRow());
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(f.data(), &idx, &env);
  MatchResult r;
  ASSERT_TRUE(m.Match(idx, env, {1794, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_EQ(r.condition_rpms, std::vector<double>{1797});
  ASSERT_TRUE(m.Match(idx, env, {1733, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.location, Location::kBall);
  EXPECT_EQ(r.width_mm, 0.6);
  EXPECT_EQ(r.condition_rpms, std::vector<double>{1730});
  // Between the two speeds (beyond the tolerance of either) both are searched.
  ASSERT_TRUE(m.Match(idx, env, {1760, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.condition_rpms.size(), 2u);
  EXPECT_NEAR(r.distance, 0.0, 1e-12);
  // Beyond the fastest speed there is no bracketing neighbour.
  ASSERT_TRUE(m.Match(idx, env, {1900, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.condition_rpms, std::vector<double>{1797});
}

TEST(Matcher, KnownLoadPicksTheNearestLoad) {
  const RangeTable t = RangeTable::PaperDefault();
  const FeatureVector f = SyntheticFeatures(Location::kOuterRace, 0.33, 0);
  ConditionRows light = MakeCondition(1, 1797, 0, t);
  ConditionRows heavy = MakeCondition(2, 1797, 500, t);
  AddRow(&light, Location::kInnerRace, 0.1, t, f);
  AddRow(&heavy, Location::kOuterRace, 0.45, t, f);
  Matcher m(MakeBuild({light, heavy}), NearestRow());
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(f.data(), &idx, &env);
  MatchResult r;
  ASSERT_TRUE(m.Match(idx, env, {1797, 400, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.location, Location::kOuterRace);
  EXPECT_EQ(r.range_code, 4);
  ASSERT_TRUE(m.Match(idx, env, {1797, 10, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.location, Location::kInnerRace);
  // Unknown load: both conditions at that speed are searched.
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok());
  EXPECT_EQ(r.condition_rpms.size(), 2u);
}

TEST(Matcher, PaperAndEnvelopeModesDifferWhenOnlyTheEnvelopeSeparates) {
  const RangeTable t = RangeTable::PaperDefault();
  ConditionRows c = MakeCondition(1, 1797, 0, t);
  // Two rows whose indices are almost equal but whose envelope evidence differs strongly.
  FeatureVector inner = SyntheticFeatures(Location::kNone, 1.5, 0);
  FeatureVector outer = inner;
  outer[0] += 0.02;  // a hair away in the indices
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) {
    inner[k] = k == kIndexFeatureCount + 1 ? 40.0 : 1.0;  // strong BPFI line
    outer[k] = k == kIndexFeatureCount ? 40.0 : 1.0;      // strong BPFO line
  }
  AddRow(&c, Location::kInnerRace, 0.15, t, inner);
  AddRow(&c, Location::kOuterRace, 0.35, t, outer);
  Matcher m(MakeBuild({c}), NearestRow());
  // Query: the inner row's indices, the outer row's envelope.
  FeatureVector q = inner;
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) q[k] = outer[k];
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(q.data(), &idx, &env);
  MatchResult paper, full;
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &paper).ok());
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kIndicesAndEnvelope}, &full).ok());
  EXPECT_EQ(paper.location, Location::kInnerRace);
  EXPECT_EQ(paper.range_code, 2);
  EXPECT_EQ(full.location, Location::kOuterRace);
  EXPECT_EQ(full.range_code, 3);
}

TEST(Matcher, RangeCodeComesFromTheBuildsTable) {
  const RangeTable custom({{0, 0, 0, false}, {10, 0.0, 0.3, false}, {20, 0.3, 1.0, true}});
  ConditionRows c = MakeCondition(1, 1797, 0, custom);
  Matcher m(MakeBuild({c}, custom), NearestRow());
  for (size_t i = 0; i < c.size(); ++i) {
    Indices idx;
    EnvelopeEvidence env;
    SplitFeatures(c.row(i), &idx, &env);
    MatchResult r;
    ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok());
    if (c.location[i] == Location::kNone) {
      EXPECT_EQ(r.range_code, 0);
      EXPECT_EQ(r.range_upper_mm, 0);
    } else if (c.width_mm[i] < 0.3 - 1e-12) {
      EXPECT_EQ(r.range_code, 10) << c.width_mm[i];
      EXPECT_EQ(r.range_upper_mm, 0.3);
    } else {
      EXPECT_EQ(r.range_code, 20) << c.width_mm[i];
      EXPECT_EQ(r.range_lower_mm, 0.3);
      EXPECT_EQ(r.range_upper_mm, 1.0);
    }
  }
}

TEST(Matcher, RejectsBadQueries) {
  const RangeTable t = RangeTable::PaperDefault();
  Matcher m(MakeBuild({MakeCondition(1, 1797, 0, t)}), NearestRow());
  Indices idx{1, 2, 0.1, 0.5, 3, 1.2};
  EnvelopeEvidence env{1, 1, 1, 1, 1, 1};
  MatchResult r;
  EXPECT_EQ(m.Match(idx, env, {0, NAN, MatchMode::kPaper}, &r).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(m.Match(idx, env, {1797, -5, MatchMode::kPaper}, &r).code(),
            Status::Code::kInvalidArgument);
  idx.margin_factor = std::numeric_limits<double>::infinity();
  EXPECT_EQ(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &r).code(),
            Status::Code::kInvalidArgument);
  Matcher empty(MakeBuild({}));
  idx.margin_factor = 2;
  EXPECT_EQ(empty.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &r).code(),
            Status::Code::kFailedPrecondition);
}

TEST(Matcher, ConcurrentMatchesAgreeWithSerialOnes) {
  const RangeTable t = RangeTable::PaperDefault();
  auto build = MakeBuild({MakeCondition(1, 1797, 0, t), MakeCondition(2, 1750, 0, t)});
  const Matcher m(build, NearestRow());
  const ConditionRows& c = build->conditions()[0];
  std::vector<MatchResult> serial(c.size());
  auto query = [&](size_t i, MatchResult* r) {
    Indices idx;
    EnvelopeEvidence env;
    SplitFeatures(c.row(i), &idx, &env);
    idx.impulse_factor *= 1.01;  // off-row, so distances are not all 0
    return m.Match(idx, env, {1760, NAN, MatchMode::kIndicesAndEnvelope}, r);
  };
  for (size_t i = 0; i < c.size(); ++i) ASSERT_TRUE(query(i, &serial[i]).ok());
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  threads.reserve(mismatches.size());
  for (int t_id = 0; t_id < 4; ++t_id) {
    threads.emplace_back([&, t_id] {
      for (int rep = 0; rep < 20; ++rep) {
        for (size_t i = 0; i < c.size(); ++i) {
          MatchResult r;
          if (!query(i, &r).ok() || r.row_index != serial[i].row_index ||
              r.distance != serial[i].distance) {
            ++mismatches[t_id];
          }
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int n : mismatches) EXPECT_EQ(n, 0);
}

// Envelope arbitration (matcher.h, step 4): a query whose indices sit on an outer-race row but
// whose envelope shows a dominant BPFI line is diagnosed inner race, with lowered confidence.
ConditionRows ArbitrationCondition(const RangeTable& t) {
  ConditionRows c;
  c.condition.id = 1;
  c.condition.shaft_speed_rpm = 1797;
  FeatureVector healthy{}, inner{}, outer{};
  for (int k = 0; k < kIndexFeatureCount; ++k) {
    healthy[k] = 1.0 + 0.1 * k;
    inner[k] = 3.0 + 0.2 * k;
    outer[k] = 5.0 - 0.3 * k;
  }
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) healthy[k] = inner[k] = outer[k] = 2;
  // BPFO, BPFI: the inner row has a clean BPFI line, the outer row both lines alike.
  inner[kIndexFeatureCount] = 2;
  inner[kIndexFeatureCount + 1] = 40;
  outer[kIndexFeatureCount] = 8;
  outer[kIndexFeatureCount + 1] = 8;
  AddRow(&c, Location::kNone, 0, t, healthy);
  AddRow(&c, Location::kInnerRace, 0.3, t, inner);
  AddRow(&c, Location::kOuterRace, 0.15, t, outer);
  return c;
}

TEST(Matcher, DominantEnvelopeLineOverrulesIndicesAndLowersConfidence) {
  const RangeTable t = RangeTable::PaperDefault();
  const ConditionRows c = ArbitrationCondition(t);
  FeatureVector q{};
  for (int k = 0; k < kRowFeatureCount; ++k) q[k] = c.row(2)[k];  // the outer row ...
  q[kIndexFeatureCount] = 5;                                      // ... BPFO 5,
  q[kIndexFeatureCount + 1] = 12;                                 // BPFI 12: dominant
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(q.data(), &idx, &env);

  MatcherOptions off;
  off.envelope_line_min_ratio = 0;
  MatchResult plain, arbitrated;
  ASSERT_TRUE(Matcher(MakeBuild({c}), off)
                  .Match(idx, env, {1797, NAN, MatchMode::kIndicesAndEnvelope}, &plain)
                  .ok());
  EXPECT_EQ(plain.location, Location::kOuterRace);
  EXPECT_FALSE(plain.envelope_overridden);

  Matcher m(MakeBuild({c}), NearestRow());
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kIndicesAndEnvelope}, &arbitrated).ok());
  EXPECT_EQ(arbitrated.location, Location::kInnerRace);
  EXPECT_TRUE(arbitrated.envelope_overridden);
  EXPECT_DOUBLE_EQ(arbitrated.width_mm, 0.3);
  EXPECT_EQ(arbitrated.range_code, 3);
  EXPECT_LE(arbitrated.confidence, MatcherOptions().envelope_override_confidence_factor);
  EXPECT_GT(arbitrated.distance, plain.distance);  // the inner row is farther in features

  // The paper mode never looks at the envelope.
  MatchResult paper;
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &paper).ok());
  EXPECT_EQ(paper.location, Location::kOuterRace);
  EXPECT_FALSE(paper.envelope_overridden);
}

// Matches row `from`'s features of condition 0 with its BPFO and BPFI ratios replaced.
MatchResult MatchWithLines(const Matcher& m, size_t from, double bpfo, double bpfi) {
  FeatureVector q{};
  for (int k = 0; k < kRowFeatureCount; ++k) q[k] = m.build().conditions()[0].row(from)[k];
  q[kIndexFeatureCount] = bpfo;
  q[kIndexFeatureCount + 1] = bpfi;
  return MatchFeatures(m, q, MatchMode::kIndicesAndEnvelope);
}

TEST(Matcher, LineBelowThresholdOrNotDominantLeavesTheNearestRow) {
  const RangeTable t = RangeTable::PaperDefault();
  Matcher m(MakeBuild({ArbitrationCondition(t)}), NearestRow());
  for (const auto& [bpfo, bpfi] : {std::pair{2.0, 5.0}, std::pair{9.0, 12.0}}) {
    const MatchResult r = MatchWithLines(m, 2, bpfo, bpfi);
    EXPECT_EQ(r.location, Location::kOuterRace) << "BPFO " << bpfo << " BPFI " << bpfi;
    EXPECT_FALSE(r.envelope_overridden);
  }
}

// A window far from every row (a machine unlike the model) whose nearest row is inner and whose
// BPFI line is dominant: the small margin between locations does not make the answer less sure
// than the line (matcher.h, step 5).
TEST(Matcher, ASignatureAndALineThatAgreeAreAtLeastAsSureAsTheLine) {
  const RangeTable t = RangeTable::PaperDefault();
  // Inner and outer rows apart in index 0, every row apart in index 1; envelope ratios all 2
  // (constant over the build: no weight in the distance).
  ConditionRows c;
  c.condition.id = 1;
  c.condition.shaft_speed_rpm = 1797;
  FeatureVector healthy{}, inner{}, outer{};
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) healthy[k] = inner[k] = outer[k] = 2;
  healthy[0] = 0, inner[0] = 1, outer[0] = -1;
  healthy[1] = -0.1, inner[1] = 0.1, outer[1] = 0;
  AddRow(&c, Location::kNone, 0, t, healthy);
  AddRow(&c, Location::kInnerRace, 0.3, t, inner);
  AddRow(&c, Location::kOuterRace, 0.15, t, outer);
  Matcher m(MakeBuild({c}), NearestRow());
  FeatureVector q = inner;
  q[0] = 0.8;                     // nearest the inner row
  q[1] = 30;                      // and far from every row
  q[kIndexFeatureCount + 1] = 9;  // BPFI 9 against BPFO and 2xBSF 2: a dominant line
  const MatchResult with_line = MatchFeatures(m, q, MatchMode::kIndicesAndEnvelope);
  ASSERT_EQ(with_line.location, Location::kInnerRace);
  EXPECT_EQ(with_line.basis, DecisionBasis::kSignature);
  EXPECT_FALSE(with_line.envelope_overridden);
  EXPECT_NEAR(with_line.confidence, 1 - 2.0 / 9, 1e-12);
  // The margin between locations alone (arbitration off, or paper mode): near 0.
  MatcherOptions off = NearestRow();
  off.envelope_line_min_ratio = 0;
  const MatchResult margin =
      MatchFeatures(Matcher(MakeBuild({c}), off), q, MatchMode::kIndicesAndEnvelope);
  EXPECT_EQ(margin.location, Location::kInnerRace);
  EXPECT_LT(margin.confidence, 0.1);
  EXPECT_LT(MatchFeatures(m, q, MatchMode::kPaper).confidence, 0.1);
}

// BPFI 8 is under 1.5x BPFO 5.5, but BPFO 5.5 is under the threshold of 6: no line, so it
// cannot make BPFI ambiguous, and BPFI overrules the outer row.
TEST(Matcher, ALineBesideNoOtherLineIsDominant) {
  const RangeTable t = RangeTable::PaperDefault();
  Matcher m(MakeBuild({ArbitrationCondition(t)}), NearestRow());
  const MatchResult r = MatchWithLines(m, 2, 5.5, 8);
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_TRUE(r.envelope_overridden);
  EXPECT_EQ(MatchWithLines(m, 2, 6.0, 8).location, Location::kOuterRace)
      << "BPFO 6 is a line: BPFI 8 is not 1.5x it";
}

// The healthy rows' noise ceiling is per line family: a healthy row with a BPFO line of its own
// (a simulated healthy bearing's varying compliance) raises the bar for BPFO lines only
// (MatcherDetection.ALineCountsOnlyAboveItsOwnFamilysHealthyCeiling: BPFO 8 below it is no line).
TEST(Matcher, HealthyLineCeilingIsPerFamily) {
  const RangeTable t = RangeTable::PaperDefault();
  ConditionRows c = ArbitrationCondition(t);
  c.features[kIndexFeatureCount] = 10;  // the healthy row (row 0): BPFO 10
  Matcher m(MakeBuild({c}), NearestRow());
  // BPFI 8 (over the threshold 6 and the healthy BPFI ceiling 2) overrules the outer row...
  const MatchResult r = MatchWithLines(m, 2, 2, 8);
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_TRUE(r.envelope_overridden);
  // ... its confidence measured against the runner-up line, not the BPFO ceiling of 10.
  EXPECT_NEAR(r.confidence, MatcherOptions().envelope_override_confidence_factor * (1 - 2.0 / 8),
              1e-12);
}

// Healthy, inner, outer and ball rows; every envelope ratio 2 (no line) but each race row's own.
ConditionRows DetectionCondition(const RangeTable& t) {
  ConditionRows c;
  c.condition.id = 1;
  c.condition.shaft_speed_rpm = 1797;
  FeatureVector rows[4] = {};
  for (int l = 0; l < 4; ++l) {
    for (int k = 0; k < kIndexFeatureCount; ++k) rows[l][k] = 1.0 + l + 0.1 * k * (l + 1);
    for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) rows[l][k] = 2;
  }
  rows[1][kIndexFeatureCount + 1] = 30;  // inner: BPFI
  rows[2][kIndexFeatureCount] = 30;      // outer: BPFO
  AddRow(&c, Location::kNone, 0, t, rows[0]);
  AddRow(&c, Location::kInnerRace, 0.3, t, rows[1]);
  AddRow(&c, Location::kOuterRace, 0.15, t, rows[2]);
  AddRow(&c, Location::kBall, 0.55, t, rows[3]);
  return c;
}

// The query: row `from`'s indices with every envelope ratio 2, then the given overrides.
MatchResult MatchDetection(const Matcher& m, size_t from, double kurtosis, double bpfi = 2,
                           double bpfo = 2, double shaft = 2) {
  FeatureVector q{};
  for (int k = 0; k < kIndexFeatureCount; ++k) q[k] = m.build().conditions()[0].row(from)[k];
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) q[k] = 2;
  q[kIndexFeatureCount] = bpfo;
  q[kIndexFeatureCount + 1] = bpfi;
  q[kIndexFeatureCount + 5] = shaft;
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(q.data(), &idx, &env);
  MatchQuery query;
  query.shaft_speed_rpm = 1797;
  query.residual_kurtosis = kurtosis;
  MatchResult r;
  EXPECT_TRUE(m.Match(idx, env, query, &r).ok());
  return r;
}

TEST(MatcherDetection, NoImpulsesAndNoLineIsNoneWhateverTheNearestRow) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  const MatchResult r = MatchDetection(m, 2, 3.1);  // the outer row's indices, no line
  EXPECT_EQ(r.location, Location::kNone);
  EXPECT_EQ(r.basis, DecisionBasis::kNoDefectEvidence);
  EXPECT_EQ(r.range_code, 0);
  EXPECT_EQ(r.width_mm, 0);
  EXPECT_NEAR(r.confidence, (3.5 - 3.1) / 0.5, 1e-12);
  EXPECT_STREQ(DecisionBasisToString(r.basis), "no_defect_evidence");
}

TEST(MatcherDetection, ImpulsiveWindowIsNeverAnsweredHealthy) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  // Exactly the healthy row's features, but impulsive and without a line: a ball defect.
  const MatchResult r = MatchDetection(m, 0, 8.0);
  EXPECT_EQ(r.location, Location::kBall);
  EXPECT_EQ(r.basis, DecisionBasis::kImpulsesWithoutRaceLine);
  EXPECT_DOUBLE_EQ(r.width_mm, 0.55);
  EXPECT_NEAR(r.confidence, 0.5 * (1 - 3.5 / 8.0), 1e-12);
}

// Impacts once per shaft turn with no race line (a loose part's, a rub's, or an inner race's
// with its BPFI smeared) are still answered ball, but flagged; a line at f_r below the threshold
// (6) or the healthy rows' own f_r ceiling, or beside a race line, is not flagged.
TEST(MatcherDetection, ImpulsesOncePerShaftTurnAreFlaggedAndStillAnsweredBall) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  const MatchResult knock = MatchDetection(m, 0, 8.0, 2, 2, /*shaft=*/13);
  EXPECT_EQ(knock.location, Location::kBall);
  EXPECT_EQ(knock.basis, DecisionBasis::kImpulsesWithoutRaceLine);
  EXPECT_TRUE(knock.impacts_at_shaft_rate);
  EXPECT_FALSE(MatchDetection(m, 0, 8.0, 2, 2, /*shaft=*/5).impacts_at_shaft_rate);
  const MatchResult inner = MatchDetection(m, 0, 8.0, /*bpfi=*/20, 2, /*shaft=*/13);
  EXPECT_EQ(inner.location, Location::kInnerRace);
  EXPECT_FALSE(inner.impacts_at_shaft_rate);

  ConditionRows loud_shaft = DetectionCondition(RangeTable::PaperDefault());
  loud_shaft.features[kIndexFeatureCount + 5] = 15;  // the healthy row (row 0) carries f_r 15
  Matcher ceiling(MakeBuild({loud_shaft}), NearestRow());
  EXPECT_FALSE(MatchDetection(ceiling, 0, 8.0, 2, 2, /*shaft=*/13).impacts_at_shaft_rate);
  EXPECT_TRUE(MatchDetection(ceiling, 0, 8.0, 2, 2, /*shaft=*/16).impacts_at_shaft_rate);
}

TEST(MatcherDetection, ALineRevealsADefectWithoutImpulsiveness) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  const MatchResult r = MatchDetection(m, 0, 3.1, /*bpfi=*/20);
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_NE(r.basis, DecisionBasis::kNoDefectEvidence);
}

// Detection (step 0) measures a line against its own family's healthy ceiling: with a healthy
// row carrying BPFO 10, a non-impulsive window with BPFO 8 shows no defect, one with BPFI 8 does.
TEST(MatcherDetection, ALineCountsOnlyAboveItsOwnFamilysHealthyCeiling) {
  ConditionRows c = DetectionCondition(RangeTable::PaperDefault());
  c.features[kIndexFeatureCount] = 10;  // the healthy row (row 0): BPFO 10
  Matcher m(MakeBuild({c}), NearestRow());
  EXPECT_EQ(MatchDetection(m, 0, 3.1, /*bpfi=*/2, /*bpfo=*/8).basis,
            DecisionBasis::kNoDefectEvidence);
  const MatchResult r = MatchDetection(m, 0, 3.1, /*bpfi=*/8);
  EXPECT_NE(r.basis, DecisionBasis::kNoDefectEvidence);
  EXPECT_EQ(r.location, Location::kInnerRace);
}

// Features with the indices of row `row` of m's first condition and every envelope ratio 2
// (no line).
Features RowIndicesWithFlatLines(const Matcher& m, int row) {
  FeatureVector q{};
  for (int k = 0; k < kIndexFeatureCount; ++k) q[k] = m.build().conditions()[0].row(row)[k];
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) q[k] = 2;
  Features f;
  SplitFeatures(q.data(), &f.indices, &f.envelope);
  return f;
}

// A window whose impacts ring above the analysis band (engine/dsp/wideband.h): its row
// features show no line and no impulsiveness, its wideband lines a dominant BPFO.
TEST(MatcherDetection, WidebandLinesDecideWhenStrongerThanTheAnalysisBands) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  Features f = RowIndicesWithFlatLines(m, 3);
  f.kurtosis_ar = 3.05;
  MatchQuery query;
  query.shaft_speed_rpm = 1797;
  MatchResult r;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kNone) << "without the wideband lines: no defect evidence";
  EXPECT_FALSE(r.lines_from_wideband);

  f.wideband.sample_rate_hz = 48000;
  f.wideband.lines = f.envelope;
  f.wideband.lines.bpfo = 20;  // BPFO 20 against BPFI and 2xBSF 2
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_TRUE(r.lines_from_wideband);
  EXPECT_EQ(r.location, Location::kOuterRace);
  EXPECT_EQ(r.basis, DecisionBasis::kEnvelopeLine);  // the nearest row is the ball row
  EXPECT_NEAR(r.confidence, 0.5 * (1 - 2.0 / 20), 1e-12);

  // Weaker than the analysis band's own line: the row features' lines are read.
  f.envelope.bpfi = 30;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_FALSE(r.lines_from_wideband);
  EXPECT_EQ(r.location, Location::kInnerRace);
}

// A BPFO line that the half-order comb of a looseness explains (ShaftOrderComb, envelope.h
// step 4) is not read as one, and impacts every second turn with no race line are a looseness's:
// "none" (step 0b), flagged; in the wideband set alike. Under an integer comb (impacts every
// turn, which an inner race with a smeared BPFI makes too) the impacts stay a ball's. An
// unmeasured comb (NaN) leaves the lines as they are.
TEST(MatcherDetection, ALineOnTheShaftsHalfOrderCombIsNotARaceLine) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  Features f = RowIndicesWithFlatLines(m, 0);
  f.kurtosis_ar = 8.0;  // impulsive
  f.envelope.bpfo = 9;
  MatchQuery query;
  query.shaft_speed_rpm = 1797;
  MatchResult r;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kOuterRace) << "no comb measured: BPFO 9 is a line";
  EXPECT_FALSE(r.race_line_on_shaft_comb);

  f.shaft_comb = {/*integer_orders=*/9, /*half_orders=*/9,
                  /*step_orders=*/0.5,  /*bpfo=*/2.5,
                  /*bpfi=*/2,           /*bsf2=*/2};
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kNone);
  EXPECT_EQ(r.basis, DecisionBasis::kImpactsEverySecondTurn);
  EXPECT_STREQ(DecisionBasisToString(r.basis), "impacts_every_second_turn");
  EXPECT_EQ(r.range_code, 0);
  EXPECT_NEAR(r.confidence, 0.5 * (1 - 3.5 / 8.0), 1e-12);
  EXPECT_TRUE(r.race_line_on_shaft_comb);

  f.shaft_comb.step_orders = 1;  // the integer orders' comb took the line
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kBall);
  EXPECT_EQ(r.basis, DecisionBasis::kImpulsesWithoutRaceLine);
  EXPECT_TRUE(r.race_line_on_shaft_comb);

  // The same comb lines above the analysis band.
  f.shaft_comb = ShaftOrderComb();
  f.envelope.bpfo = 2;
  f.wideband.sample_rate_hz = 48000;
  f.wideband.lines = f.envelope;
  f.wideband.lines.bpfo = 12;
  f.wideband.shaft_comb = {9, 9, 0.5, 2.5, 2, 2};
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kNone);
  EXPECT_EQ(r.basis, DecisionBasis::kImpactsEverySecondTurn);
  EXPECT_TRUE(r.race_line_on_shaft_comb);
  EXPECT_TRUE(r.lines_from_wideband) << "its comb-free BPFO 2.5 over our strongest 2";
}

// An inner-race answer whose BPFI lies on the standing integer comb (ShaftOrderComb::
// bpfi_on_comb) is flagged: a knock every turn makes the same lines in a short window. The
// answer stands; another location, or the paper mode, is not flagged.
TEST(MatcherDetection, AnInnerLineOnTheShaftsIntegerCombIsFlagged) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  Features f = RowIndicesWithFlatLines(m, 0);
  f.kurtosis_ar = 8.0;
  f.envelope.bpfi = 12;
  f.shaft_comb = {
      /*integer_orders=*/8, /*half_orders=*/2, /*step_orders=*/1,    /*bpfo=*/2,
      /*bpfi=*/12,          /*bsf2=*/2,        /*bpfi_on_comb=*/true};
  MatchQuery query;
  query.shaft_speed_rpm = 1797;
  MatchResult r;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_TRUE(r.inner_line_on_shaft_comb);
  EXPECT_FALSE(r.race_line_on_shaft_comb) << "the line was kept, not taken";

  f.shaft_comb.bpfi_on_comb = false;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_FALSE(r.inner_line_on_shaft_comb);

  f.shaft_comb.bpfi_on_comb = true;
  f.envelope.bpfi = 2;
  f.envelope.bpfo = 12;
  f.shaft_comb.bpfi = 2;
  f.shaft_comb.bpfo = 12;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_EQ(r.location, Location::kOuterRace);
  EXPECT_FALSE(r.inner_line_on_shaft_comb) << "an outer answer";

  query.mode = MatchMode::kPaper;
  f.envelope.bpfi = 12;
  f.envelope.bpfo = 2;
  ASSERT_TRUE(m.Match(f, query, &r).ok());
  EXPECT_FALSE(r.inner_line_on_shaft_comb) << "the paper mode reads no envelope";
}

TEST(MatcherDetection, OffWithoutTheResidualKurtosisOrInPaperMode) {
  Matcher m(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), NearestRow());
  MatchResult r = MatchDetection(m, 0, NAN);  // the healthy row itself
  EXPECT_EQ(r.location, Location::kNone);
  EXPECT_EQ(r.basis, DecisionBasis::kSignature);
  r = MatchDetection(m, 3, NAN);  // the ball row (its envelope is all 2 too)
  EXPECT_EQ(r.location, Location::kBall);
  MatcherOptions off;
  off.detection_kurtosis = 0;
  Matcher m_off(MakeBuild({DetectionCondition(RangeTable::PaperDefault())}), off);
  EXPECT_EQ(MatchDetection(m_off, 3, 3.1).location, Location::kBall);
}

TEST(Matcher, InvalidOptionsMakeEveryMatchInvalidArgumentNamingTheOption) {
  const RangeTable t = RangeTable::PaperDefault();
  MatcherOptions o = NearestRow();
  o.size_neighbours = 0;
  Matcher m(MakeBuild({MakeCondition(1, 1797, 0, t)}), o);
  MatchResult r;
  const Status s = m.Match(Indices{1, 2, 0.1, 0.5, 3, 1.2}, EnvelopeEvidence{1, 1, 1, 1, 1, 1},
                           {1797, NAN, MatchMode::kPaper}, &r);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("size_neighbours"), std::string::npos) << s.ToString();
}

TEST(MatcherDetection, RejectsAThresholdAtOrBelowTheGaussianKurtosis) {
  MatcherOptions o;
  o.detection_kurtosis = 3.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("detection_kurtosis"), std::string::npos) << error;
}

// One informative feature, f0 = 10 · width: unevenly spaced inner rows and one outer row.
std::shared_ptr<const Build> SizeBuild() {
  const RangeTable t = RangeTable::PaperDefault();
  ConditionRows c;
  c.condition.shaft_speed_rpm = 1797;
  for (double w : {0.1, 0.2, 0.3, 0.5, 0.52, 0.54}) {
    FeatureVector f{};
    f.fill(1.0);
    f[0] = 10 * w;
    AddRow(&c, Location::kInnerRace, w, t, f);
  }
  FeatureVector outer{};
  outer.fill(1.0);
  outer[0] = 4.0;  // nearer the query below than the inner 0.3 mm row
  AddRow(&c, Location::kOuterRace, 1.5, t, outer);
  return MakeBuild({c});
}

// A paper-mode query at 1797 rpm whose features are all 1 but feature 0 = f0.
MatchResult MatchAtFeature0(const Matcher& m, double f0) {
  FeatureVector q{};
  q.fill(1.0);
  q[0] = f0;
  return MatchFeatures(m, q, MatchMode::kPaper);
}

MatchResult MatchSize(int neighbours, double f0, double interval_factor = 1.25) {
  MatcherOptions o;
  o.size_neighbours = neighbours;
  o.size_interval_distance_factor = interval_factor;
  return MatchAtFeature0(Matcher(SizeBuild(), o), f0);
}

TEST(MatcherSize, IntervalSpansTheRowsNearlyAsCloseAsTheBestOnly) {
  // Query 4.9: inner rows 0.50 (0.1 away), 0.52 (0.3), 0.54 (0.5), 0.30 (1.9), 0.20 (2.9).
  const MatchResult tight = MatchSize(1, 4.9, 1.0);
  EXPECT_DOUBLE_EQ(tight.width_low_mm, 0.5);
  EXPECT_DOUBLE_EQ(tight.width_high_mm, 0.5);
  const MatchResult six = MatchSize(1, 4.9, 6.0);  // within 0.6
  EXPECT_DOUBLE_EQ(six.width_mm, 0.5);             // the estimate is the neighbours' still
  EXPECT_DOUBLE_EQ(six.width_low_mm, 0.5);
  EXPECT_DOUBLE_EQ(six.width_high_mm, 0.54);
  const MatchResult twenty = MatchSize(1, 4.9, 20.0);  // within 2.0: the 0.3 mm row too
  EXPECT_DOUBLE_EQ(twenty.width_low_mm, 0.3);
  EXPECT_DOUBLE_EQ(twenty.width_high_mm, 0.54);
  EXPECT_FALSE(twenty.size_determined());  // 0.3-0.54 mm spans codes 3-5
  // A query on a row keeps a point interval whatever the factor.
  const MatchResult on_row = MatchSize(1, 2.0, 20.0);
  EXPECT_DOUBLE_EQ(on_row.width_low_mm, 0.2);
  EXPECT_DOUBLE_EQ(on_row.width_high_mm, 0.2);
  MatcherOptions bad;
  bad.size_interval_distance_factor = 0.5;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("size_interval_distance_factor"), std::string::npos);
}

TEST(MatcherSize, WidthIsTheMedianOfTheNearestRowsAndTheirSpreadItsInterval) {
  // Query 4.9: nearest inner rows 0.50 (0.1 away), 0.52 (0.3), 0.54 (0.5).
  const MatchResult one = MatchSize(1, 4.9);
  EXPECT_EQ(one.location, Location::kInnerRace);
  EXPECT_DOUBLE_EQ(one.width_mm, 0.5);
  EXPECT_DOUBLE_EQ(one.width_low_mm, 0.5);
  EXPECT_DOUBLE_EQ(one.width_high_mm, 0.5);
  EXPECT_EQ(one.range_code, 5);
  const MatchResult three = MatchSize(3, 4.9);
  EXPECT_EQ(three.location, Location::kInnerRace);
  EXPECT_DOUBLE_EQ(three.width_mm, 0.52);
  EXPECT_DOUBLE_EQ(three.width_low_mm, 0.5);
  EXPECT_DOUBLE_EQ(three.width_high_mm, 0.54);
  EXPECT_EQ(three.range_code, 5);
  EXPECT_DOUBLE_EQ(three.distance, one.distance);  // the answer's distance is still the nearest
}

TEST(MatcherSize, NeighboursAreOnlyRowsOfTheAnsweredLocation) {
  // The outer row (0.9 away) is nearer than the inner 0.3 mm row (1.9) but is not inner.
  const MatchResult r = MatchSize(4, 4.9);
  EXPECT_EQ(r.location, Location::kInnerRace);
  EXPECT_DOUBLE_EQ(r.width_low_mm, 0.3);
  EXPECT_DOUBLE_EQ(r.width_high_mm, 0.54);
  EXPECT_DOUBLE_EQ(r.width_mm, 0.5);  // lower median of {0.3, 0.5, 0.52, 0.54}
  // More neighbours than rows of the location: all of them.
  const MatchResult all = MatchSize(50, 4.9);
  EXPECT_DOUBLE_EQ(all.width_low_mm, 0.1);
  EXPECT_DOUBLE_EQ(all.width_high_mm, 0.54);
}

// Outer rows at two positions whose features interleave: at 6:00 (0 degrees) 0.10-0.14 mm with
// feature 0 = 4.0, 4.2, 4.4; at 3:00 (90 degrees) 0.60-0.64 mm with 4.1, 4.3, 4.5 (a pit away
// from the load centre looks like a smaller one at 6:00).
std::shared_ptr<const Build> TwoPositionBuild() {
  const RangeTable t = RangeTable::PaperDefault();
  ConditionRows c;
  c.condition.shaft_speed_rpm = 1797;
  FeatureVector f{};
  f.fill(1.0);
  AddRow(&c, Location::kNone, 0, t, f);
  c.angle_deg.push_back(0);
  for (int i = 0; i < 3; ++i) {
    f[0] = 4.0 + 0.2 * i;
    AddRow(&c, Location::kOuterRace, 0.10 + 0.02 * i, t, f);
    c.angle_deg.push_back(0);
    f[0] = 4.1 + 0.2 * i;
    AddRow(&c, Location::kOuterRace, 0.60 + 0.02 * i, t, f);
    c.angle_deg.push_back(90);
  }
  return MakeBuild({c});
}

TEST(Build, OuterPositionsAreTheDistinctPositionsOfTheOuterRows) {
  // The healthy row's 0 is not an outer position; 0 and 90 come three times each.
  EXPECT_EQ(TwoPositionBuild()->OuterPositionsDeg(), (std::vector<double>{0, 90}));
  // One outer row, its position left at the default 0.
  EXPECT_EQ(MakeBuild({DetectionCondition(RangeTable::PaperDefault())})->OuterPositionsDeg(),
            std::vector<double>{0});
}

TEST(MatcherSize, AnOuterPitIsSizedFromTheRowsOfItsOwnPosition) {
  MatcherOptions o;
  o.size_neighbours = 3;
  o.size_interval_distance_factor = 1;  // the neighbours alone
  // On the 0.10 mm 6:00 row; the three nearest rows of any position would be 0.10, 0.60, 0.12.
  MatchResult r = MatchAtFeature0(Matcher(TwoPositionBuild(), o), 4.0);
  EXPECT_EQ(r.location, Location::kOuterRace);
  EXPECT_EQ(r.outer_angle_deg, 0);
  EXPECT_DOUBLE_EQ(r.width_mm, 0.12);  // median of the 6:00 rows 0.10, 0.12, 0.14
  EXPECT_DOUBLE_EQ(r.width_low_mm, 0.10);
  EXPECT_DOUBLE_EQ(r.width_high_mm, 0.14);
  EXPECT_EQ(r.outer_angles_spanned, std::vector<double>{0});
  EXPECT_EQ(r.outer_positions_in_build, 2);
  // With the interval's factor the 3:00 rows that fit nearly as well widen the interval, and
  // their position is spanned: the position is not determined, nor the size.
  o.size_interval_distance_factor = 3;
  const Matcher widened(TwoPositionBuild(), o);
  r = MatchAtFeature0(widened, 4.0);  // on a row: within 3 x 0, nothing else
  EXPECT_EQ(r.outer_angles_spanned, std::vector<double>{0});
  r = MatchAtFeature0(widened, 3.9);  // 0.1 from the 0.10 mm 6:00 row, 0.2 from 0.60 mm at 3:00
  EXPECT_EQ(r.outer_angle_deg, 0);
  EXPECT_DOUBLE_EQ(r.width_mm, 0.12);
  EXPECT_DOUBLE_EQ(r.width_high_mm, 0.60);
  EXPECT_EQ(r.outer_angles_spanned, (std::vector<double>{0, 90}));
  EXPECT_FALSE(r.size_determined());
}

TEST(MatcherSize, AnIntervalWithinOneCodeIsDeterminedAndOneAcrossCodesIsNot) {
  // 0.50-0.54 mm lies in code 5 [0.5, 0.6): determined.
  const MatchResult three = MatchSize(3, 4.9);
  EXPECT_TRUE(three.size_determined());
  EXPECT_EQ(three.codes_spanned, (std::vector<int>{5}));
  // 0.3-0.54 mm meets code 3 [0.2, 0.4), 4 [0.4, 0.5) and 5: not determined, all three named.
  const MatchResult four = MatchSize(4, 4.9);
  EXPECT_FALSE(four.size_determined());
  EXPECT_EQ(four.codes_spanned, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(four.range_code, 5);  // the median's code, still reported
  // 0.1-0.54 mm: codes 2 (0.1 is code 2's lower bound, not code 1's) to 5.
  const MatchResult all = MatchSize(50, 4.9);
  EXPECT_EQ(all.codes_spanned, (std::vector<int>{2, 3, 4, 5}));
}

TEST(MatcherSize, AWindowFartherThanTheModelsOwnScatterHasNoDeterminedSize) {
  // Inner rows' nearest-other distances 1, 1, 1, 0.2, 0.2, 0.2 (f0 units): the 95 % scatter
  // is 1. Query 4.9 lies 0.1 from the 0.50 mm row; query 9 lies 3.6 from the 0.54 mm row.
  const MatchResult near = MatchSize(3, 4.9);
  EXPECT_NEAR(near.fit_ratio, 0.1, 1e-9);
  EXPECT_TRUE(near.size_determined());
  const MatchResult far = MatchSize(3, 9.0);
  EXPECT_EQ(far.location, Location::kInnerRace);
  EXPECT_NEAR(far.fit_ratio, 3.6, 1e-9);
  EXPECT_EQ(far.codes_spanned, (std::vector<int>{5}));  // the interval alone would say code 5
  EXPECT_FALSE(far.size_determined()) << "the model does not describe the window";
}

TEST(MatcherSize, TheModelCheckOffLeavesTheSizeToTheInterval) {
  MatcherOptions o;
  o.size_neighbours = 3;
  o.size_interval_distance_factor = 1.25;
  o.fit_quantile = 0;
  const Matcher m(SizeBuild(), o);
  FeatureVector q{};
  q.fill(1.0);
  q[0] = 9.0;
  Indices idx;
  EnvelopeEvidence env;
  SplitFeatures(q.data(), &idx, &env);
  MatchResult r;
  ASSERT_TRUE(m.Match(idx, env, {1797, NAN, MatchMode::kPaper}, &r).ok());
  EXPECT_TRUE(std::isnan(r.fit_ratio));
  EXPECT_TRUE(r.size_determined());
}

TEST(MatcherSize, RejectsAFitQuantileOutsideTheUnitInterval) {
  MatcherOptions o;
  std::string error;
  o.fit_quantile = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("fit_quantile"), std::string::npos) << error;
  o.fit_quantile = -0.1;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(MatcherSize, RejectsNeighbourCountsOutsideTheRange) {
  std::string error;
  MatcherOptions o;
  o.size_neighbours = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("size_neighbours"), std::string::npos) << error;
  o.size_neighbours = MatcherOptions::kMaxSizeNeighbours + 1;
  EXPECT_FALSE(o.IsValid(&error));
  o.size_neighbours = MatcherOptions::kMaxSizeNeighbours;
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

}  // namespace
}  // namespace bdx
