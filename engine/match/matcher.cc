#include "engine/match/matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/match/match_search.h"
#include "engine/match/model_scatter.h"

namespace bdx {

bool MatcherOptions::IsValid(std::string* error) const {
  if (!std::isfinite(exact_rpm_tolerance) || exact_rpm_tolerance < 0) {
    *error = "exact_rpm_tolerance must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(envelope_floor) || envelope_floor <= 0) {
    *error = "envelope_floor must be finite and > 0";
    return false;
  }
  if (!std::isfinite(envelope_line_min_ratio) || envelope_line_min_ratio < 0) {
    *error = "envelope_line_min_ratio must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(envelope_line_dominance) || envelope_line_dominance < 1) {
    *error = "envelope_line_dominance must be finite and >= 1";
    return false;
  }
  if (!(envelope_override_confidence_factor >= 0 && envelope_override_confidence_factor <= 1)) {
    *error = "envelope_override_confidence_factor must be in [0, 1]";
    return false;
  }
  if (!std::isfinite(detection_kurtosis) || (detection_kurtosis != 0 && detection_kurtosis <= 3)) {
    *error = "detection_kurtosis must be > 3 (Gaussian) or 0 (detection off)";
    return false;
  }
  if (!(size_interval_distance_factor >= 1 && size_interval_distance_factor <= 100)) {
    *error = "size_interval_distance_factor must be in [1, 100]";
    return false;
  }
  if (!(fit_quantile >= 0 && fit_quantile < 1)) {
    *error = "fit_quantile must be in [0, 1) (0: the model check off)";
    return false;
  }
  if (size_neighbours < 1 || size_neighbours > kMaxSizeNeighbours) {
    *error = "size_neighbours must be in [1, " + std::to_string(kMaxSizeNeighbours) + "]";
    return false;
  }
  return true;
}

const char* DecisionBasisToString(DecisionBasis b) {
  switch (b) {
    case DecisionBasis::kSignature:
      return "signature";
    case DecisionBasis::kEnvelopeLine:
      return "envelope_line";
    case DecisionBasis::kNoDefectEvidence:
      return "no_defect_evidence";
    case DecisionBasis::kImpulsesWithoutRaceLine:
      return "impulses_without_race_line";
    case DecisionBasis::kImpactsEverySecondTurn:
      return "impacts_every_second_turn";
  }
  return "signature";
}

namespace {

// Feature offsets of the BPFO, BPFI and 2×BSF lines in a row (EnvelopeEvidence order), in
// the order of Matcher::healthy_line_ceiling_.
constexpr int kLineFeature[3] = {kIndexFeatureCount + 0, kIndexFeatureCount + 1,
                                 kIndexFeatureCount + 3};
// Feature offset of the shaft-rate line f_r (EnvelopeEvidence order).
constexpr int kShaftFeature = kIndexFeatureCount + 5;

}  // namespace

void Matcher::Transform(double* f) const {
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) {
    f[k] = std::log(std::max(f[k], options_.envelope_floor));
  }
}

Matcher::Matcher(std::shared_ptr<const Build> build, const MatcherOptions& options)
    : build_(std::move(build)), options_(options) {
  // Invalid options: every Match says so (the same policy as FeatureExtractor); the defaults
  // serve meanwhile, so that the normalisation below is well defined.
  if (!options_.IsValid(&invalid_options_)) {
    options_ = MatcherOptions();
  } else {
    invalid_options_.clear();
  }
  const auto& conds = build_->conditions();
  normalised_.resize(conds.size());
  // Transformed copies, then mean and population standard deviation over every row.
  FeatureVector sum{}, sum_sq{};
  size_t n = 0;
  for (size_t c = 0; c < conds.size(); ++c) {
    for (size_t i = 0; i < conds[c].size(); ++i) {
      if (conds[c].location[i] != Location::kNone) continue;
      const double* f = conds[c].row(i);
      for (int k = 0; k < 3; ++k) {
        healthy_line_ceiling_[k] = std::max(healthy_line_ceiling_[k], f[kLineFeature[k]]);
      }
      healthy_shaft_ceiling_ = std::max(healthy_shaft_ceiling_, f[kShaftFeature]);
    }
    normalised_[c] = conds[c].features;
    for (size_t i = 0; i < conds[c].size(); ++i) {
      double* f = normalised_[c].data() + i * kRowFeatureCount;
      Transform(f);
      for (int k = 0; k < kRowFeatureCount; ++k) sum[k] += f[k];
      ++n;
    }
  }
  for (int k = 0; k < kRowFeatureCount; ++k) mean_[k] = n > 0 ? sum[k] / n : 0.0;
  for (size_t c = 0; c < conds.size(); ++c) {
    for (size_t i = 0; i < conds[c].size(); ++i) {
      const double* f = normalised_[c].data() + i * kRowFeatureCount;
      for (int k = 0; k < kRowFeatureCount; ++k) sum_sq[k] += (f[k] - mean_[k]) * (f[k] - mean_[k]);
    }
  }
  for (int k = 0; k < kRowFeatureCount; ++k) {
    const double sd = n > 0 ? std::sqrt(sum_sq[k] / n) : 0.0;
    // Relative test: a feature equal on every row up to rounding carries no information.
    inv_scale_[k] = sd > 1e-12 * std::max(1.0, std::abs(mean_[k])) ? 1.0 / sd : 0.0;
  }
  for (auto& rows : normalised_) {
    for (size_t i = 0; i < rows.size(); i += kRowFeatureCount) {
      for (int k = 0; k < kRowFeatureCount; ++k) {
        rows[i + k] = (rows[i + k] - mean_[k]) * inv_scale_[k];
      }
    }
  }
  outer_positions_ = static_cast<int>(build_->OuterPositionsDeg().size());
  // The model's own scatter (step 4d), per mode over the features it compares.
  FeatureVector weight{};
  for (int k = 0; k < kRowFeatureCount; ++k) weight[k] = inv_scale_[k] != 0 ? 1.0 : 0.0;
  ModelScatterOptions so;
  so.quantile = options_.fit_quantile;
  scatter_.resize(conds.size());
  for (size_t c = 0; c < conds.size(); ++c) {
    for (int mode = 0; mode < 2; ++mode) {
      for (int slot = 0; slot < 4; ++slot) {
        scatter_[c][mode][slot] =
            options_.fit_quantile > 0
                ? NearestOtherRowQuantile(normalised_[c], kRowFeatureCount,
                                          mode == 0 ? kIndexFeatureCount : kRowFeatureCount,
                                          weight.data(), conds[c].location,
                                          static_cast<Location>(slot + 1), so)
                : std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
}

Status Matcher::Match(const Indices& indices, const EnvelopeEvidence& envelope,
                      const MatchQuery& query, MatchResult* out) const {
  if (!invalid_options_.empty())
    return Status::InvalidArgument("matcher options: " + invalid_options_);
  internal::MatchSearch search;
  search.query = ToFeatureVector(indices, envelope);
  search.used = query.mode == MatchMode::kPaper ? kIndexFeatureCount : kRowFeatureCount;
  BDX_RETURN_IF_ERROR(CheckQuery(search, query));
  search.conditions = SelectConditions(query);
  search.detection_kurtosis =
      std::isnan(query.detection_kurtosis) ? options_.detection_kurtosis : query.detection_kurtosis;
  search.line_min_ratio = std::isnan(query.envelope_line_min_ratio)
                              ? options_.envelope_line_min_ratio
                              : query.envelope_line_min_ratio;
  search.detect = query.mode == MatchMode::kIndicesAndEnvelope && search.detection_kurtosis > 0 &&
                  std::isfinite(query.residual_kurtosis);
  MatchResult r;
  ScanRows(&search, &r);
  // The lines the rules read (file comment, step 0).
  const EnvelopeEvidence lines =
      RuleLines(envelope, query.shaft_comb, query.wideband, &r.lines_from_wideband);
  r.race_line_on_shaft_comb =
      query.mode == MatchMode::kIndicesAndEnvelope &&
      (query.shaft_comb.TookRaceLine(envelope, search.line_min_ratio) ||
       (query.wideband.analysed() &&
        query.wideband.shaft_comb.TookRaceLine(query.wideband.lines, search.line_min_ratio)));
  // Detection first: without impulses and without a line there is no defect to locate.
  if (NoDefectEvidence(lines, query, &search)) {
    BDX_RETURN_IF_ERROR(AnswerNoDefect(query, search, DecisionBasis::kNoDefectEvidence, &r));
    *out = std::move(r);
    return Status::Ok();
  }
  // Step 0b: impacts every second turn with no race line are a looseness's.
  const ShaftOrderComb& comb = r.lines_from_wideband ? query.wideband.shaft_comb : query.shaft_comb;
  if (search.detect && !search.line_present && comb.HalfOrdersStand()) {
    BDX_RETURN_IF_ERROR(AnswerNoDefect(query, search, DecisionBasis::kImpactsEverySecondTurn, &r));
    *out = std::move(r);
    return Status::Ok();
  }
  if (query.mode == MatchMode::kIndicesAndEnvelope) ArbitrateByEnvelope(lines, &search, &r);
  PreferBallWithoutRaceLine(&search, &r);
  BDX_RETURN_IF_ERROR(AnswerWithSize(&search, &r));
  FlagShaftRateImpacts(lines, search, &r);
  r.inner_line_on_shaft_comb = query.mode == MatchMode::kIndicesAndEnvelope &&
                               r.location == Location::kInnerRace && comb.bpfi_on_comb;
  SetConfidence(lines, query, search, &r);
  *out = std::move(r);
  return Status::Ok();
}

Status Matcher::CheckQuery(const internal::MatchSearch& search, const MatchQuery& query) const {
  for (int k = 0; k < search.used; ++k) {
    if (!std::isfinite(search.query[k])) {
      return Status::InvalidArgument(std::string(k < kIndexFeatureCount ? "indices" : "envelope") +
                                     " feature " + std::to_string(k % kIndexFeatureCount) +
                                     " is not finite");
    }
  }
  if (!std::isfinite(query.shaft_speed_rpm) || query.shaft_speed_rpm <= 0) {
    return Status::InvalidArgument("shaft_speed_rpm must be finite and > 0");
  }
  const double k = query.detection_kurtosis;
  if (!std::isnan(k) && (!std::isfinite(k) || (k != 0 && k <= 3))) {
    return Status::InvalidArgument(
        "detection_kurtosis must be > 3 (Gaussian) or 0 (detection off)");
  }
  const double line = query.envelope_line_min_ratio;
  if (!std::isnan(line) && (!std::isfinite(line) || line < 0)) {
    return Status::InvalidArgument("envelope_line_min_ratio must be finite and >= 0");
  }
  if (!std::isnan(query.radial_load_n) &&
      (!std::isfinite(query.radial_load_n) || query.radial_load_n < 0)) {
    return Status::InvalidArgument("radial_load_n must be finite and >= 0 (or NaN: unknown)");
  }
  if (build_->row_count() == 0) {
    return Status::FailedPrecondition("build " + build_->version() + " has no rows");
  }
  return Status::Ok();
}

std::vector<size_t> Matcher::SelectConditions(const MatchQuery& query) const {
  const auto& conds = build_->conditions();
  const double rpm = query.shaft_speed_rpm;
  const bool load_known = !std::isnan(query.radial_load_n);
  // The conditions at `at_rpm`: all of them, or the one nearest the query's load.
  auto group = [&](double at_rpm, std::vector<size_t>* sel) {
    size_t best = conds.size();
    for (size_t c = 0; c < conds.size(); ++c) {
      if (conds[c].condition.shaft_speed_rpm != at_rpm || conds[c].size() == 0) continue;
      if (!load_known) {
        sel->push_back(c);
      } else if (best == conds.size() ||
                 std::abs(conds[c].condition.radial_load_n - query.radial_load_n) <
                     std::abs(conds[best].condition.radial_load_n - query.radial_load_n)) {
        best = c;
      }
    }
    if (load_known && best != conds.size()) sel->push_back(best);
  };
  double nearest = 0, nearest_gap = INFINITY;
  for (const ConditionRows& c : conds) {
    if (c.size() == 0) continue;
    const double gap = std::abs(c.condition.shaft_speed_rpm - rpm);
    if (gap < nearest_gap) {
      nearest_gap = gap;
      nearest = c.condition.shaft_speed_rpm;
    }
  }
  std::vector<size_t> selected;
  group(nearest, &selected);
  if (nearest_gap > options_.exact_rpm_tolerance) {
    // The nearest speed on the other side of the query, if any: the two bracket it.
    double other = 0, other_gap = INFINITY;
    for (const ConditionRows& c : conds) {
      const double r = c.condition.shaft_speed_rpm;
      if (c.size() == 0 || (nearest < rpm ? r <= rpm : r >= rpm)) continue;
      if (std::abs(r - rpm) < other_gap) {
        other_gap = std::abs(r - rpm);
        other = r;
      }
    }
    if (std::isfinite(other_gap)) group(other, &selected);
  }
  return selected;
}

void Matcher::ScanRows(internal::MatchSearch* s, MatchResult* r) const {
  const auto& conds = build_->conditions();
  // Normalise the query as the rows were (step 2).
  Transform(s->query.data());
  int weighted = 0;
  for (int k = 0; k < s->used; ++k) {
    s->query[k] = (s->query[k] - mean_[k]) * inv_scale_[k];
    if (inv_scale_[k] != 0) ++weighted;
  }
  s->inv_n = 1.0 / std::max(weighted, 1);
  r->best_distance_by_location.fill(INFINITY);
  const double* q = s->query.data();
  for (size_t c : s->conditions) {
    const ConditionRows& cr = conds[c];
    const double* rows = normalised_[c].data();
    r->condition_rpms.push_back(cr.condition.shaft_speed_rpm);
    for (size_t i = 0; i < cr.size(); ++i) {
      const double* f = rows + i * kRowFeatureCount;
      double d2 = 0;
      for (int k = 0; k < s->used; ++k) d2 += (q[k] - f[k]) * (q[k] - f[k]);
      const int li = internal::LocationSlot(cr.location[i]);
      if (d2 < s->best_loc_sq[li]) {
        s->best_loc_sq[li] = d2;
        s->best_loc_condition[li] = c;
        s->best_loc_row[li] = i;
      }
      if (d2 < s->best_sq && !(s->detect && cr.location[i] == Location::kNone)) {
        s->best_sq = d2;
        r->condition_index = c;
        r->row_index = i;
      }
    }
  }
  for (int l = 0; l < 4; ++l) {
    r->best_distance_by_location[l] = std::sqrt(s->best_loc_sq[l] * s->inv_n);
  }
  SetFitRatios(*s, r);
  const int none = internal::LocationSlot(Location::kNone);
  if (!std::isfinite(s->best_sq)) {  // a build of healthy rows only
    s->best_sq = s->best_loc_sq[none];
    r->condition_index = s->best_loc_condition[none];
    r->row_index = s->best_loc_row[none];
  }
}

}  // namespace bdx
