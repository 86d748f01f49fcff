#include "engine/match/matcher.h"

#include <algorithm>
#include <cmath>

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
  }
  return "signature";
}

namespace {

// The codes of the range table whose intervals meet [width_low_mm, width_high_mm] (healthy:
// the answer's code alone).
std::vector<int> CodesSpanned(const RangeTable& table, const MatchResult& r) {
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

// Feature offsets of the three defect line families in a row (EnvelopeEvidence order).
constexpr int kBpfoFeature = kIndexFeatureCount + 0;
constexpr int kBpfiFeature = kIndexFeatureCount + 1;
constexpr int kBsf2Feature = kIndexFeatureCount + 3;

}  // namespace

void Matcher::Transform(double* f) const {
  for (int k = kIndexFeatureCount; k < kRowFeatureCount; ++k) {
    f[k] = std::log(std::max(f[k], options_.envelope_floor));
  }
}

Matcher::Matcher(std::shared_ptr<const Build> build, const MatcherOptions& options)
    : build_(std::move(build)), options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) options_ = MatcherOptions();
  const auto& conds = build_->conditions();
  normalised_.resize(conds.size());
  // Transformed copies, then mean and population standard deviation over every row.
  FeatureVector sum{}, sum_sq{};
  size_t n = 0;
  for (size_t c = 0; c < conds.size(); ++c) {
    for (size_t i = 0; i < conds[c].size(); ++i) {
      if (conds[c].location[i] != Location::kNone) continue;
      const double* f = conds[c].row(i);
      healthy_line_ceiling_ =
          std::max({healthy_line_ceiling_, f[kBpfoFeature], f[kBpfiFeature], f[kBsf2Feature]});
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
}

namespace {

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
  // Step 4c: width and depth of the lower-median row by width (a row's own pair), and the
  // smallest and largest width; r unchanged when nothing was offered.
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

}  // namespace

Status Matcher::Match(const Indices& indices, const EnvelopeEvidence& envelope,
                      const MatchQuery& query, MatchResult* out) const {
  FeatureVector q = ToFeatureVector(indices, envelope);
  const int used = query.mode == MatchMode::kPaper ? kIndexFeatureCount : kRowFeatureCount;
  for (int k = 0; k < used; ++k) {
    if (!std::isfinite(q[k])) {
      return Status::InvalidArgument(std::string(k < kIndexFeatureCount ? "indices" : "envelope") +
                                     " feature " + std::to_string(k % kIndexFeatureCount) +
                                     " is not finite");
    }
  }
  if (!std::isfinite(query.shaft_speed_rpm) || query.shaft_speed_rpm <= 0) {
    return Status::InvalidArgument("shaft_speed_rpm must be finite and > 0");
  }
  const bool load_known = !std::isnan(query.radial_load_n);
  if (load_known && (!std::isfinite(query.radial_load_n) || query.radial_load_n < 0)) {
    return Status::InvalidArgument("radial_load_n must be finite and >= 0 (or NaN: unknown)");
  }
  const auto& conds = build_->conditions();
  if (build_->row_count() == 0) {
    return Status::FailedPrecondition("build " + build_->version() + " has no rows");
  }

  // 1. Conditions to search (see the file comment).
  const double rpm = query.shaft_speed_rpm;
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
    // The nearest speed on the other side of the query, if any.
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

  // 2–3. Normalise the query and scan the rows.
  Transform(q.data());
  int weighted = 0;
  for (int k = 0; k < used; ++k) {
    q[k] = (q[k] - mean_[k]) * inv_scale_[k];
    if (inv_scale_[k] != 0) ++weighted;
  }
  const double inv_n = 1.0 / std::max(weighted, 1);
  // With detection on, "none" is the detector's answer alone (step 0): the signature search
  // is among the defect rows.
  const bool detect = query.mode == MatchMode::kIndicesAndEnvelope &&
                      options_.detection_kurtosis > 0 && std::isfinite(query.residual_kurtosis);
  MatchResult r;
  r.best_distance_by_location.fill(INFINITY);
  double best_sq = INFINITY;
  std::array<double, 4> best_loc_sq;
  best_loc_sq.fill(INFINITY);
  std::array<size_t, 4> best_loc_condition{}, best_loc_row{};
  // Step 4c's neighbours, per location (the answered one is known only after step 4b).
  const bool size_from_neighbours = options_.size_neighbours > 1;
  std::array<NearestRows, 4> neighbours = {
      NearestRows(options_.size_neighbours), NearestRows(options_.size_neighbours),
      NearestRows(options_.size_neighbours), NearestRows(options_.size_neighbours)};
  for (size_t c : selected) {
    const ConditionRows& cr = conds[c];
    const double* rows = normalised_[c].data();
    r.condition_rpms.push_back(cr.condition.shaft_speed_rpm);
    for (size_t i = 0; i < cr.size(); ++i) {
      const double* f = rows + i * kRowFeatureCount;
      double d2 = 0;
      for (int k = 0; k < used; ++k) d2 += (q[k] - f[k]) * (q[k] - f[k]);
      const int li = static_cast<int>(cr.location[i]) - 1;
      if (size_from_neighbours && cr.location[i] != Location::kNone)
        neighbours[li].Offer(d2, cr.width_mm[i], cr.depth_mm[i]);
      if (d2 < best_loc_sq[li]) {
        best_loc_sq[li] = d2;
        best_loc_condition[li] = c;
        best_loc_row[li] = i;
      }
      if (d2 < best_sq && !(detect && cr.location[i] == Location::kNone)) {
        best_sq = d2;
        r.condition_index = c;
        r.row_index = i;
      }
    }
  }
  for (int l = 0; l < 4; ++l) r.best_distance_by_location[l] = std::sqrt(best_loc_sq[l] * inv_n);
  const int none_index = static_cast<int>(Location::kNone) - 1;
  if (!std::isfinite(best_sq)) {  // a build of healthy rows only
    best_sq = best_loc_sq[none_index];
    r.condition_index = best_loc_condition[none_index];
    r.row_index = best_loc_row[none_index];
  }

  // 0. Detection: no impulsive content and no fault line, no defect.
  const double top_line = std::max({envelope.bpfo, envelope.bpfi, envelope.bsf2});
  // (With arbitration off, envelope_line_min_ratio = 0, no line counts and the kurtosis decides.)
  const bool line_present =
      options_.envelope_line_min_ratio > 0 &&
      top_line >= std::max(options_.envelope_line_min_ratio, healthy_line_ceiling_);
  if (detect && !line_present && query.residual_kurtosis <= options_.detection_kurtosis) {
    r.basis = DecisionBasis::kNoDefectEvidence;
    r.location = Location::kNone;
    r.distance = std::sqrt(best_loc_sq[none_index] * inv_n);  // +inf without healthy rows
    if (std::isfinite(best_loc_sq[none_index])) {
      r.condition_index = best_loc_condition[none_index];
      r.row_index = best_loc_row[none_index];
    }
    RangeCode code;
    if (Status s = build_->range_table().Find(0, &code); !s.ok()) {
      return Status::Internal("build " + build_->version() + ": " + s.message());
    }
    r.range_code = code.code;
    r.range_lower_mm = code.lower_mm;
    r.range_upper_mm = code.upper_mm;
    r.codes_spanned = {code.code};
    r.confidence = std::clamp((options_.detection_kurtosis - query.residual_kurtosis) /
                                  (options_.detection_kurtosis - 3.0),
                              0.0, 1.0);
    *out = std::move(r);
    return Status::Ok();
  }

  // 4. Envelope arbitration.
  if (query.mode == MatchMode::kIndicesAndEnvelope && options_.envelope_line_min_ratio > 0) {
    const struct {
      double ratio;
      Location location;
    } lines[3] = {{envelope.bpfo, Location::kOuterRace},
                  {envelope.bpfi, Location::kInnerRace},
                  {envelope.bsf2, Location::kBall}};
    int top = 0;
    for (int k = 1; k < 3; ++k) {
      if (lines[k].ratio > lines[top].ratio) top = k;
    }
    bool dominant = lines[top].ratio >= options_.envelope_line_min_ratio &&
                    lines[top].ratio >= healthy_line_ceiling_;
    for (int k = 0; k < 3 && dominant; ++k) {
      if (k != top && lines[top].ratio < options_.envelope_line_dominance * lines[k].ratio)
        dominant = false;
    }
    const int li = static_cast<int>(lines[top].location) - 1;
    const Location nearest_location = conds[r.condition_index].location[r.row_index];
    if (dominant && nearest_location != lines[top].location && std::isfinite(best_loc_sq[li])) {
      r.envelope_overridden = true;
      r.basis = DecisionBasis::kEnvelopeLine;
      r.condition_index = best_loc_condition[li];
      r.row_index = best_loc_row[li];
      best_sq = best_loc_sq[li];
    }
  }

  // 4b. Impacts without a race line (detection on, no line, κ above the threshold): a race
  // defect struck by every ball gives a regular train at BPFO or BPFI; a ball defect meets
  // the races only while it faces them, with a wandering spin axis and a cage-rate passage
  // through the load zone, so its train is irregular and 2×BSF is often smeared. Impulsive
  // content with no race line is therefore taken as a ball defect.
  const int ball_index = static_cast<int>(Location::kBall) - 1;
  if (detect && !line_present && std::isfinite(best_loc_sq[ball_index]) &&
      conds[r.condition_index].location[r.row_index] != Location::kBall) {
    r.basis = DecisionBasis::kImpulsesWithoutRaceLine;
    r.condition_index = best_loc_condition[ball_index];
    r.row_index = best_loc_row[ball_index];
    best_sq = best_loc_sq[ball_index];
  }

  const ConditionRows& win = conds[r.condition_index];
  r.location = win.location[r.row_index];
  r.width_mm = r.width_low_mm = r.width_high_mm = win.width_mm[r.row_index];
  r.depth_mm = win.depth_mm[r.row_index];
  r.distance = std::sqrt(best_sq * inv_n);
  if (r.location != Location::kNone && size_from_neighbours) {
    neighbours[static_cast<int>(r.location) - 1].SizeInto(&r);
  }
  RangeCode code;
  Status s = r.location == Location::kNone ? build_->range_table().Find(0, &code)
                                           : build_->range_table().CodeForWidth(r.width_mm, &code);
  if (!s.ok()) s = build_->range_table().Find(win.range_code[r.row_index], &code);
  if (!s.ok()) return Status::Internal("build " + build_->version() + ": " + s.message());
  r.range_code = code.code;
  r.range_lower_mm = code.lower_mm;
  r.range_upper_mm = code.upper_mm;
  r.codes_spanned = CodesSpanned(build_->range_table(), r);

  // 5. Confidence from the margin to the best row of another location.
  double other = INFINITY;
  for (int l = 0; l < 4; ++l) {
    if (l != static_cast<int>(r.location) - 1)
      other = std::min(other, r.best_distance_by_location[l]);
  }
  if (!std::isfinite(other)) {
    r.confidence = 1.0 / (1.0 + r.distance);
  } else if (other <= 0) {
    r.confidence = 0;
  } else {
    r.confidence = std::clamp(1.0 - r.distance / other, 0.0, 1.0);
  }
  if (r.basis == DecisionBasis::kImpulsesWithoutRaceLine) {
    // Only the absence of a race line points at the ball: report how far the impulsiveness
    // stands above the detection threshold, scaled down like an overruled signature.
    r.confidence =
        options_.envelope_override_confidence_factor *
        std::clamp(1.0 - options_.detection_kurtosis / query.residual_kurtosis, 0.0, 1.0);
  }
  if (r.envelope_overridden) {
    // The indices preferred another location: the margin above is negative (clamped to 0);
    // report instead how much the line stands out, scaled down for the disagreement.
    double runner_up = 0;
    for (double v : {envelope.bpfo, envelope.bpfi, envelope.bsf2}) {
      if (v < std::max({envelope.bpfo, envelope.bpfi, envelope.bsf2}))
        runner_up = std::max(runner_up, v);
    }
    const double top = std::max({envelope.bpfo, envelope.bpfi, envelope.bsf2});
    r.confidence = options_.envelope_override_confidence_factor *
                   std::clamp(1.0 - std::max(runner_up, healthy_line_ceiling_) / top, 0.0, 1.0);
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace bdx
