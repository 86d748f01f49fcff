#include "engine/match/diagnoser.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace bdx {

Diagnoser::Diagnoser(std::shared_ptr<const Matcher> matcher) : matcher_(std::move(matcher)) {
  bool any = false;
  for (const ConditionRows& c : build().conditions()) {
    if (c.size() == 0) continue;
    const double rpm = c.condition.shaft_speed_rpm;
    min_rpm_ = any ? std::min(min_rpm_, rpm) : rpm;
    max_rpm_ = any ? std::max(max_rpm_, rpm) : rpm;
    any = true;
  }
}

Status Diagnoser::CheckSpeedCovered(double shaft_speed_rpm) const {
  if (!std::isfinite(shaft_speed_rpm) || shaft_speed_rpm <= 0) {
    return Status::InvalidArgument("shaft_speed_rpm must be finite and > 0");
  }
  if (max_rpm_ <= 0) return Status::Ok();  // no rows: the matcher says so
  const double low = min_rpm_ * (1 - kSpeedMarginFraction);
  const double high = max_rpm_ * (1 + kSpeedMarginFraction);
  if (shaft_speed_rpm >= low && shaft_speed_rpm <= high) return Status::Ok();
  char msg[320];
  std::snprintf(msg, sizeof msg,
                "shaft speed %.6g rpm is outside database %s, which covers %.6g-%.6g rpm "
                "(%.6g-%.6g rpm with its %.0f %% margin); regenerate a database at this speed "
                "(diagctl db regenerate --rpm %.6g ...)",
                shaft_speed_rpm, build().version().c_str(), min_rpm_, max_rpm_, low, high,
                100 * kSpeedMarginFraction, shaft_speed_rpm);
  return Status::FailedPrecondition(msg);
}

template <typename Sample>
Status Diagnoser::DiagnoseSamples(const Sample* samples_g, size_t n, const DiagnoseQuery& query,
                                  FeatureExtractor* workspace, Diagnosis* out) const {
  BDX_RETURN_IF_ERROR(CheckSpeedCovered(query.shaft_speed_rpm));  // before the costly chain
  if (query.baseline != nullptr) {
    BDX_RETURN_IF_ERROR(workspace->ExtractWithArModel(
        samples_g, n, query.sample_rate_hz, query.shaft_speed_rpm, build().bearing(),
        query.baseline->ar_coefficients, &out->features));
  } else {
    BDX_RETURN_IF_ERROR(workspace->Extract(samples_g, n, query.sample_rate_hz,
                                           query.shaft_speed_rpm, build().bearing(),
                                           &out->features));
  }
  return Decide(out->features, query, out);
}

Status Diagnoser::Diagnose(const float* samples_g, size_t n, const DiagnoseQuery& query,
                           FeatureExtractor* workspace, Diagnosis* out) const {
  return DiagnoseSamples(samples_g, n, query, workspace, out);
}

Status Diagnoser::Diagnose(const double* samples_g, size_t n, const DiagnoseQuery& query,
                           FeatureExtractor* workspace, Diagnosis* out) const {
  return DiagnoseSamples(samples_g, n, query, workspace, out);
}

Status Diagnoser::Decide(const Features& features, const DiagnoseQuery& query,
                         Diagnosis* out) const {
  BDX_RETURN_IF_ERROR(CheckSpeedCovered(query.shaft_speed_rpm));
  out->features = features;
  return DecideCovered(query, out);
}

Status Diagnoser::DecideCovered(const DiagnoseQuery& query, Diagnosis* out) const {
  const Features& features = out->features;
  MatchQuery q;
  q.shaft_speed_rpm = query.shaft_speed_rpm;
  q.mode = query.mode;
  if (query.baseline != nullptr) {
    q.detection_kurtosis = query.baseline->detection_kurtosis;
    q.envelope_line_min_ratio = query.baseline->envelope_line_min_ratio;
  }
  BDX_RETURN_IF_ERROR(matcher_->Match(features, q, &out->match));
  const auto& conditions = build().conditions();
  out->matched_shaft_speed_rpm = 0;
  out->matched_load_n = 0;
  if (out->match.condition_index < conditions.size()) {
    const ConditionInfo& c = conditions[out->match.condition_index].condition;
    out->matched_shaft_speed_rpm = c.shaft_speed_rpm;
    out->matched_load_n = c.radial_load_n;
  }
  return Status::Ok();
}

}  // namespace bdx
