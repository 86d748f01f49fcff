// Matcher::Match's decision steps (matcher.h file comment, steps 0, 4, 4b, 4c and 5), on the
// search state the row scan left (match_search.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/match/match_search.h"
#include "engine/match/matcher.h"

namespace bdx {

using internal::LocationSlot;
using internal::MatchSearch;
using internal::NearestRows;

namespace {

// The race-line families, in the order of Matcher::healthy_line_ceiling_.
constexpr Location kLineLocation[3] = {Location::kOuterRace, Location::kInnerRace, Location::kBall};

// A window's BPFO, BPFI and 2×BSF ratios, in that order.
std::array<double, 3> LineRatios(const EnvelopeEvidence& e) { return {e.bpfo, e.bpfi, e.bsf2}; }

// The family of the strongest line (the first of equals).
int TopLine(const std::array<double, 3>& ratios) {
  int top = 0;
  for (int k = 1; k < 3; ++k) {
    if (ratios[k] > ratios[top]) top = k;
  }
  return top;
}

}  // namespace

bool Matcher::NoDefectEvidence(const EnvelopeEvidence& envelope, const MatchQuery& query,
                               MatchSearch* s) const {
  // A line is present when some family reaches the threshold and that family's healthy
  // ceiling. (With arbitration off, envelope_line_min_ratio = 0, no line counts and the
  // kurtosis decides.)
  const std::array<double, 3> ratios = LineRatios(envelope);
  s->line_present = false;
  for (int k = 0; k < 3 && s->line_min_ratio > 0; ++k) {
    s->line_present =
        s->line_present || ratios[k] >= std::max(s->line_min_ratio, healthy_line_ceiling_[k]);
  }
  return s->detect && !s->line_present && query.residual_kurtosis <= s->detection_kurtosis;
}

double Matcher::ImpulseConfidence(const MatchQuery& query, const MatchSearch& s) const {
  return options_.envelope_override_confidence_factor *
         std::clamp(1.0 - s.detection_kurtosis / query.residual_kurtosis, 0.0, 1.0);
}

Status Matcher::AnswerNoDefect(const MatchQuery& query, const MatchSearch& s, DecisionBasis basis,
                               MatchResult* r) const {
  const int none = LocationSlot(Location::kNone);
  r->basis = basis;
  r->location = Location::kNone;
  r->distance = std::sqrt(s.best_loc_sq[none] * s.inv_n);  // +inf without healthy rows
  if (std::isfinite(s.best_loc_sq[none])) {
    r->condition_index = s.best_loc_condition[none];
    r->row_index = s.best_loc_row[none];
  }
  RangeCode code;
  if (Status st = build_->range_table().Find(0, &code); !st.ok()) {
    return Status::Internal("build " + build_->version() + ": " + st.message());
  }
  r->range_code = code.code;
  r->range_lower_mm = code.lower_mm;
  r->range_upper_mm = code.upper_mm;
  r->codes_spanned = {code.code};
  // Step 0: how far below the detection threshold; step 0b: how far above it, as step 4b's.
  r->confidence = basis == DecisionBasis::kImpactsEverySecondTurn
                      ? ImpulseConfidence(query, s)
                      : std::clamp((s.detection_kurtosis - query.residual_kurtosis) /
                                       (s.detection_kurtosis - 3.0),
                                   0.0, 1.0);
  return Status::Ok();
}

int Matcher::DominantLine(const EnvelopeEvidence& envelope, const MatchSearch& s) const {
  if (s.line_min_ratio <= 0) return -1;
  const std::array<double, 3> ratios = LineRatios(envelope);
  const int top = TopLine(ratios);
  if (!(ratios[top] >= s.line_min_ratio && ratios[top] >= healthy_line_ceiling_[top])) return -1;
  for (int k = 0; k < 3; ++k) {
    const bool k_is_line = ratios[k] >= std::max(s.line_min_ratio, healthy_line_ceiling_[k]);
    if (k != top && k_is_line && ratios[top] < options_.envelope_line_dominance * ratios[k]) {
      return -1;
    }
  }
  return top;
}

double Matcher::LineConfidence(const EnvelopeEvidence& envelope, int family) const {
  const std::array<double, 3> ratios = LineRatios(envelope);
  double runner_up = 0;
  for (int k = 0; k < 3; ++k) {
    if (k != family) runner_up = std::max(runner_up, ratios[k]);
  }
  return std::clamp(1.0 - std::max(runner_up, healthy_line_ceiling_[family]) / ratios[family], 0.0,
                    1.0);
}

void Matcher::ArbitrateByEnvelope(const EnvelopeEvidence& envelope, MatchSearch* s,
                                  MatchResult* r) const {
  const int top = s->dominant_line = DominantLine(envelope, *s);
  if (top < 0) return;
  const Location line_location = kLineLocation[top];
  const int li = LocationSlot(line_location);
  const Location nearest = build_->conditions()[r->condition_index].location[r->row_index];
  if (nearest != line_location && std::isfinite(s->best_loc_sq[li])) {
    r->envelope_overridden = true;
    r->basis = DecisionBasis::kEnvelopeLine;
    r->condition_index = s->best_loc_condition[li];
    r->row_index = s->best_loc_row[li];
    s->best_sq = s->best_loc_sq[li];
  }
}

void Matcher::PreferBallWithoutRaceLine(MatchSearch* search, MatchResult* r) const {
  const MatchSearch& s = *search;
  // A race defect struck by every ball gives a regular train at BPFO or BPFI; a ball defect
  // meets the races only while it faces them, with a wandering spin axis and a cage-rate
  // passage through the load zone, so its train is irregular and 2×BSF is often smeared.
  // Impulsive content with no race line is therefore taken as a ball defect.
  const int ball = LocationSlot(Location::kBall);
  if (s.detect && !s.line_present && std::isfinite(s.best_loc_sq[ball]) &&
      build_->conditions()[r->condition_index].location[r->row_index] != Location::kBall) {
    r->basis = DecisionBasis::kImpulsesWithoutRaceLine;
    r->condition_index = s.best_loc_condition[ball];
    r->row_index = s.best_loc_row[ball];
    search->best_sq = s.best_loc_sq[ball];
  }
}

void Matcher::FlagShaftRateImpacts(const EnvelopeEvidence& lines, const MatchSearch& s,
                                   MatchResult* r) const {
  // A ball defect's impacts come at BSF (2×BSF) and pass the load zone at the cage rate; impacts
  // once per shaft turn are a rotating part's: a loose or rubbing part, a coupling, or an inner
  // race whose BPFI train is smeared. Only said, never decided on: a line at f_r alone does
  // not tell those apart.
  r->impacts_at_shaft_rate = s.detect && !s.line_present && s.line_min_ratio > 0 &&
                             r->location == Location::kBall &&
                             lines.shaft >= std::max(s.line_min_ratio, healthy_shaft_ceiling_);
}

Status Matcher::AnswerWithSize(MatchSearch* s, MatchResult* r) const {
  const ConditionRows& win = build_->conditions()[r->condition_index];
  r->location = win.location[r->row_index];
  r->width_mm = r->width_low_mm = r->width_high_mm = win.width_mm[r->row_index];
  r->depth_mm = win.depth_mm[r->row_index];
  r->outer_angle_deg = win.angle_deg[r->row_index];
  r->outer_angles_spanned.assign(1, r->outer_angle_deg);
  r->distance = std::sqrt(s->best_sq * s->inv_n);
  if (r->location != Location::kNone) SizeFromRows(*s, r);
  if (r->location == Location::kOuterRace) r->outer_positions_in_build = outer_positions_;
  RangeCode code;
  Status st = r->location == Location::kNone
                  ? build_->range_table().Find(0, &code)
                  : build_->range_table().CodeForWidth(r->width_mm, &code);
  if (!st.ok()) st = build_->range_table().Find(win.range_code[r->row_index], &code);
  if (!st.ok()) return Status::Internal("build " + build_->version() + ": " + st.message());
  r->range_code = code.code;
  r->range_lower_mm = code.lower_mm;
  r->range_upper_mm = code.upper_mm;
  r->codes_spanned = internal::CodesSpanned(build_->range_table(), *r);
  // The answer's distance is the best of its location's (steps 3, 4, 4b).
  r->fit_ratio = r->fit_ratio_by_location[LocationSlot(r->location)];
  return Status::Ok();
}

void Matcher::SetFitRatios(const MatchSearch& s, MatchResult* r) const {
  const int mode = s.used == kIndexFeatureCount ? 0 : 1;
  for (int slot = 0; slot < 4; ++slot) {
    double scatter = 0;
    for (size_t c : s.conditions) {
      const double v = scatter_[c][mode][slot];
      if (v > scatter) scatter = v;  // NaN never wins
    }
    const double d = r->best_distance_by_location[slot];
    r->fit_ratio_by_location[slot] =
        scatter > 0 && std::isfinite(d) ? d / scatter : std::numeric_limits<double>::quiet_NaN();
  }
}

void Matcher::SizeFromRows(const MatchSearch& s, MatchResult* r) const {
  // One pass over the rows of the answer's location: the size neighbours share its position
  // too (an outer pit away from the load centre looks like a smaller one at 6:00, so
  // neighbours of several positions would mix the widths of different pits), while the
  // interval spans the rows of any position within the distance factor.
  const bool neighbours = options_.size_neighbours > 1;
  const double factor = options_.size_interval_distance_factor;
  const int slot = LocationSlot(r->location);
  const bool widen = factor > 1 && std::isfinite(s.best_loc_sq[slot]);
  const double limit_sq = widen ? s.best_loc_sq[slot] * factor * factor : -1;
  const bool outer = r->location == Location::kOuterRace;
  NearestRows nearest(options_.size_neighbours);
  double low_mm = r->width_low_mm, high_mm = r->width_high_mm;
  const double* q = s.query.data();
  for (size_t c : s.conditions) {
    const ConditionRows& cr = build_->conditions()[c];
    const double* rows = normalised_[c].data();
    for (size_t i = 0; i < cr.size(); ++i) {
      if (cr.location[i] != r->location) continue;
      const double* f = rows + i * kRowFeatureCount;
      double d2 = 0;
      for (int k = 0; k < s.used; ++k) d2 += (q[k] - f[k]) * (q[k] - f[k]);
      if (neighbours && (!outer || cr.angle_deg[i] == r->outer_angle_deg)) {
        nearest.Offer(d2, cr.width_mm[i], cr.depth_mm[i]);
      }
      if (d2 > limit_sq) continue;
      low_mm = std::min(low_mm, cr.width_mm[i]);
      high_mm = std::max(high_mm, cr.width_mm[i]);
      // An outer position whose rows fit nearly as well is not told apart from the answer's.
      auto& spanned = r->outer_angles_spanned;
      if (outer && std::find(spanned.begin(), spanned.end(), cr.angle_deg[i]) == spanned.end()) {
        spanned.push_back(cr.angle_deg[i]);
      }
    }
  }
  nearest.SizeInto(r);
  r->width_low_mm = std::min(r->width_low_mm, low_mm);
  r->width_high_mm = std::max(r->width_high_mm, high_mm);
  std::sort(r->outer_angles_spanned.begin(), r->outer_angles_spanned.end());
}

void Matcher::SetConfidence(const EnvelopeEvidence& envelope, const MatchQuery& query,
                            const MatchSearch& search, MatchResult* r) const {
  // The margin to the best row of another location.
  double other = INFINITY;
  for (int l = 0; l < 4; ++l) {
    if (l != LocationSlot(r->location)) other = std::min(other, r->best_distance_by_location[l]);
  }
  if (!std::isfinite(other)) {
    r->confidence = 1.0 / (1.0 + r->distance);
  } else if (other <= 0) {
    r->confidence = 0;
  } else {
    r->confidence = std::clamp(1.0 - r->distance / other, 0.0, 1.0);
  }
  // Only the absence of a race line points at the ball.
  if (r->basis == DecisionBasis::kImpulsesWithoutRaceLine)
    r->confidence = ImpulseConfidence(query, search);
  const int line = search.dominant_line;  // step 4's (-1 in paper mode, which has no step 4)
  if (r->envelope_overridden) {
    // The indices preferred another location: the margin above is negative (clamped to 0);
    // report instead how much the line stands out, scaled down for the disagreement.
    r->confidence = options_.envelope_override_confidence_factor * LineConfidence(envelope, line);
  } else if (r->basis == DecisionBasis::kSignature && line >= 0 &&
             kLineLocation[line] == r->location) {
    // The nearest signature and a dominant line agree: a window far from every row (a machine
    // unlike the model) has a small margin between locations, but the line is evidence of its
    // own, so the answer is at least as sure as the line (and surer than an overruled one).
    r->confidence = std::max(r->confidence, LineConfidence(envelope, line));
  }
}

}  // namespace bdx
