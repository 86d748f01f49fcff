#include "engine/match/diagnoser.h"

namespace bdx {

template <typename Sample>
Status Diagnoser::DiagnoseSamples(const Sample* samples_g, size_t n, const DiagnoseQuery& query,
                                  FeatureExtractor* workspace, Diagnosis* out) const {
  BDX_RETURN_IF_ERROR(workspace->Extract(samples_g, n, query.sample_rate_hz, query.shaft_speed_rpm,
                                         build().bearing(), &out->features));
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
  if (&out->features != &features) out->features = features;
  MatchQuery q;
  q.shaft_speed_rpm = query.shaft_speed_rpm;
  q.mode = query.mode;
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
