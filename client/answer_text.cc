#include "client/answer_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace bdx {

namespace pb = bearingdx::v1;

std::string EvidenceText(const pb::DiagnoseResponse& r) {
  const pb::EnvelopeEvidence& e = r.envelope();
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "BPFO %.1f Hz %.1fx, BPFI %.1f Hz %.1fx (sidebands %.1fx), 2xBSF %.1f Hz %.1fx, "
                "FTF %.1f Hz %.1fx, shaft %.1f Hz %.1fx; residual kurtosis %.2f; matched %.0f rpm",
                e.bpfo_hz(), e.bpfo(), e.bpfi_hz(), e.bpfi(), e.bpfi_sidebands(), 2 * e.bsf_hz(),
                e.bsf2(), e.ftf_hz(), e.ftf(), e.shaft_hz(), e.shaft(), r.kurtosis_residual(),
                r.matched_shaft_speed_rpm());
  std::string text = buf;
  if (r.wideband().sample_rate_hz() > 0) {  // the window was also searched above the band
    const pb::WidebandEvidence& w = r.wideband();
    std::snprintf(buf, sizeof buf,
                  "; at %.0f Hz (band %.0f-%.0f Hz): BPFO %.1fx, BPFI %.1fx (sidebands %.1fx), "
                  "2xBSF %.1fx, residual kurtosis %.2f",
                  w.sample_rate_hz(), w.band_low_hz(), w.band_high_hz(), w.bpfo(), w.bpfi(),
                  w.bpfi_sidebands(), w.bsf2(), w.kurtosis_residual());
    text += buf;
  }
  if (r.estimated_shaft_speed_rpm() > 0) {  // no tachometer: say what the search found
    std::snprintf(buf, sizeof buf, "; speed estimated %.1f rpm (confidence %.2f)",
                  r.estimated_shaft_speed_rpm(), r.speed_estimate_confidence());
    text += buf;
  }
  return text;
}

std::array<double, 3> DecidedLineRatios(const pb::DiagnoseResponse& r) {
  if (r.lines_from_wideband())
    return {r.wideband().bpfo(), r.wideband().bpfi(), r.wideband().bsf2()};
  return {r.envelope().bpfo(), r.envelope().bpfi(), r.envelope().bsf2()};
}

namespace {

// The shaft-order combs of the lines the decision read (as DecidedLineRatios).
const pb::ShaftOrderComb& DecidedShaftComb(const pb::DiagnoseResponse& r) {
  return r.lines_from_wideband() ? r.wideband().shaft_comb() : r.shaft_comb();
}

// The strongest of the three defect lines the decision read, by name and ratio, and where
// they came from ("" for the analysis band).
void StrongestLine(const pb::DiagnoseResponse& r, const char** name, double* ratio,
                   std::string* where) {
  const auto [bpfo, bpfi, bsf2] = DecidedLineRatios(r);
  *name = "BPFO";
  *ratio = bpfo;
  if (bpfi > *ratio) *name = "BPFI", *ratio = bpfi;
  if (bsf2 > *ratio) *name = "2xBSF", *ratio = bsf2;
  where->clear();
  if (r.lines_from_wideband()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " in the %.0f-%.0f Hz band at %.0f Hz",
                  r.wideband().band_low_hz(), r.wideband().band_high_hz(),
                  r.wideband().sample_rate_hz());
    *where = buf;
  }
}

}  // namespace

std::string ReasonText(const pb::DiagnoseResponse& r) {
  const char* line = nullptr;
  double ratio = 0;
  std::string where;
  StrongestLine(r, &line, &ratio, &where);
  char buf[360];
  switch (r.decision_basis()) {
    case pb::DECISION_BASIS_NO_DEFECT_EVIDENCE:
      std::snprintf(buf, sizeof buf,
                    "no defect evidence: the residual is not impulsive (kurtosis %.2f) and no "
                    "fault line stands out (strongest %s %.1fx%s)",
                    r.kurtosis_residual(), line, ratio, where.c_str());
      break;
    case pb::DECISION_BASIS_ENVELOPE_LINE:
      std::snprintf(buf, sizeof buf,
                    "the %s line (%.1fx its background%s) decides the location; the nearest "
                    "simulated signature pointed elsewhere",
                    line, ratio, where.c_str());
      break;
    case pb::DECISION_BASIS_IMPULSES_WITHOUT_RACE_LINE:
      std::snprintf(buf, sizeof buf,
                    "impulsive (residual kurtosis %.2f) with no race line: taken as a ball defect",
                    r.kurtosis_residual());
      break;
    case pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN: {
      const pb::ShaftOrderComb& c = DecidedShaftComb(r);
      std::snprintf(buf, sizeof buf,
                    "impulsive (residual kurtosis %.2f) with no race line, struck every second "
                    "shaft turn (the shaft's half orders %.1fx): a looseness, not a bearing "
                    "defect; check the fits and the mounting",
                    r.kurtosis_residual(), c.half_orders());
      break;
    }
    default:
      std::snprintf(buf, sizeof buf,
                    "nearest simulated signature (distance %.2f); strongest line %s %.1fx%s",
                    r.distance(), line, ratio, where.c_str());
      break;
  }
  std::string reason = buf;
  if (r.impacts_at_shaft_rate()) {
    const double shaft = r.lines_from_wideband() ? r.wideband().shaft() : r.envelope().shaft();
    std::snprintf(buf, sizeof buf,
                  "; but the impacts repeat once per shaft turn (shaft line %.1fx), as a loose "
                  "or rubbing part, a coupling, or an inner race with a smeared BPFI makes "
                  "them: check those too",
                  shaft);
    reason += buf;
  }
  if (r.race_line_on_shaft_comb() &&
      r.decision_basis() == pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN) {
    reason +=
        "; a line in a race's slip search lay on those half orders and was not read as a "
        "race line";
  } else if (r.race_line_on_shaft_comb()) {
    const pb::ShaftOrderComb& c = DecidedShaftComb(r);
    const bool half = c.step_orders() < 1;
    std::snprintf(buf, sizeof buf,
                  "; a line in a race's slip search lay on the shaft's %s orders (their median "
                  "%.1fx) and was not read as a race line: impacts every %s, as %s makes them",
                  half ? "half" : "integer", half ? c.half_orders() : c.integer_orders(),
                  half ? "second shaft turn" : "shaft turn",
                  half ? "a looseness" : "a knock, a rub or a loose part");
    reason += buf;
  }
  if (r.inner_line_on_shaft_comb() && r.envelope().shaft_hz() > 0) {
    const pb::ShaftOrderComb& c = DecidedShaftComb(r);
    const double order = std::round(r.envelope().bpfi_hz() / r.envelope().shaft_hz());
    const double gap_hz = std::fabs(r.envelope().bpfi_hz() - order * r.envelope().shaft_hz());
    std::snprintf(buf, sizeof buf,
                  "; but BPFI lies %.2f Hz from %gx the shaft speed, where the shaft's integer "
                  "orders stand (their median %.1fx): a knock or a rub every shaft turn makes "
                  "the same lines, and only windows of %.0f s or more (lines narrower than "
                  "that gap) tell them apart",
                  gap_hz, order, c.integer_orders(), std::ceil(2.0 / std::max(gap_hz, 0.01)));
    reason += buf;
  }
  return reason;
}

void EvidenceFlagTally::Add(const pb::DiagnoseResponse& r) {
  wideband_read_ += r.lines_from_wideband() ? 1 : 0;
  shaft_rate_impacts_ += r.impacts_at_shaft_rate() ? 1 : 0;
  shaft_comb_lines_ += r.race_line_on_shaft_comb() ? 1 : 0;
  looseness_ += r.decision_basis() == pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN ? 1 : 0;
  inner_on_shaft_comb_ += r.inner_line_on_shaft_comb() ? 1 : 0;
}

void EvidenceFlagTally::AddJson(JsonObject* summary) const {
  summary->Add("wideband_lines_windows", wideband_read_)
      .Add("shaft_rate_impact_windows", shaft_rate_impacts_)
      .Add("shaft_comb_line_windows", shaft_comb_lines_)
      .Add("looseness_windows", looseness_)
      .Add("inner_line_on_shaft_comb_windows", inner_on_shaft_comb_);
}

std::string EvidenceFlagTally::Text(size_t windows) const {
  const std::pair<int, const char*> flags[] = {
      {wideband_read_, "lines read above the analysis band in %d of %zu windows"},
      {shaft_rate_impacts_,
       "impacts once per shaft turn in %d of %zu windows (a loose or rubbing part makes them "
       "too)"},
      {looseness_,
       "impacts every second shaft turn (a looseness, not a bearing defect) in %d of %zu "
       "windows"},
      {shaft_comb_lines_,
       "a race-like line on the shaft's orders (not read as one) in %d of %zu windows"},
      {inner_on_shaft_comb_,
       "an inner-race BPFI on the shaft's standing integer orders (a knock every turn makes "
       "it too) in %d of %zu windows"}};
  std::string text;
  for (const auto& [n, format] : flags) {
    if (n == 0) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, format, n, windows);
    text += std::string("; ") + buf;
  }
  return text;
}

const char* NoneText(const pb::DiagnoseResponse& r) {
  return r.decision_basis() == pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN
             ? "a looseness: impacts every second shaft turn"
             : "no defect evidence";
}

std::string BaselineText(const pb::DiagnoseResponse& r) {
  if (r.asset_baseline_id().empty()) return "";
  return "asset " + r.asset_baseline_id() + " (its AR model and thresholds)";
}

std::string ClockPosition(double angle_deg) {
  // 30 degrees an hour; 6:00 at 0, decreasing hours as the angle grows (3:00 at 90).
  double minutes = std::fmod(6 * 60 - angle_deg * 2, 12 * 60);
  if (minutes < 0) minutes += 12 * 60;
  int m = static_cast<int>(std::lround(minutes)) % (12 * 60);
  int h = m / 60;
  m %= 60;
  if (h == 0) h = 12;
  char buf[16];
  std::snprintf(buf, sizeof buf, "%d:%02d", h, m);
  return buf;
}

std::string OuterPositionText(const pb::DiagnoseResponse& r) {
  if (r.location() != pb::LOCATION_OUTER_RACE) return "";
  const auto& spanned = r.outer_positions_spanned_deg();
  if (spanned.size() > 1) {
    std::string t = "outer pit position not determined: ";
    for (int i = 0; i < spanned.size(); ++i) {
      if (i) t += ", ";
      t += ClockPosition(spanned[i]);
    }
    return t + " (the size is uncertain with it)";
  }
  // A build of one position answers it without measuring it: said only when it is not the
  // load centre (a build made for pits elsewhere).
  if (r.outer_positions_in_build() <= 1 && r.outer_position_deg() == 0) return "";
  return "outer pit at " + ClockPosition(r.outer_position_deg());
}

void OuterPositionTally::Add(const pb::DiagnoseResponse& r) {
  if (r.location() != pb::LOCATION_OUTER_RACE) return;
  measured_ = measured_ || r.outer_positions_in_build() > 1;
  ++windows_;
  if (r.outer_positions_spanned_deg_size() > 1) {
    ++undetermined_;
  } else {
    ++placed_[ClockPosition(r.outer_position_deg())];
  }
}

std::string OuterPositionTally::Text() const {
  if (!measured_ || windows_ == 0) return "";
  const std::string of = " of " + std::to_string(windows_) + " windows";
  if (placed_.empty()) return "outer pit position not determined in any" + of;
  std::vector<std::pair<int, std::string>> by_count;
  for (const auto& [clock, n] : placed_) by_count.emplace_back(-n, clock);
  std::sort(by_count.begin(), by_count.end());
  std::string t = "outer pit at ";
  for (size_t i = 0; i < by_count.size(); ++i) {
    if (i) t += ", ";
    t += by_count[i].second + " in " + std::to_string(-by_count[i].first);
  }
  return t + of;
}

std::string ModelFitText(const pb::DiagnoseResponse& r) {
  if (r.location() == pb::LOCATION_NONE || !r.has_fit_ratio() || !(r.fit_ratio() > 1)) return "";
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "outside the model: %.1fx farther from every signature than the model's own "
                "windows; the size is not known (the database's model does not describe this "
                "machine)",
                r.fit_ratio());
  return buf;
}

bool LowConfidence(const pb::DiagnoseResponse& r) {
  return r.location() != pb::LOCATION_NONE && r.confidence() < kLowConfidence;
}

}  // namespace bdx
