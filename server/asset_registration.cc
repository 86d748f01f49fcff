#include "server/asset_registration.h"

#include <algorithm>
#include <string>
#include <vector>

#include "engine/match/diagnoser.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

std::string Prefix(int i) { return "baseline[" + std::to_string(i) + "]"; }

}  // namespace

Status ValidateAssetId(const std::string& id) {
  if (id.empty()) return Status::InvalidArgument("asset id is empty");
  if (id.size() > kMaxAssetIdLength) {
    return Status::InvalidArgument("asset id is longer than " + std::to_string(kMaxAssetIdLength) +
                                   " characters");
  }
  for (char c : id) {
    if (c <= ' ' || c > '~') {
      return Status::InvalidArgument(
          "asset id may hold only printable ASCII characters without spaces");
    }
  }
  return Status::Ok();
}

Status ValidateBaselineWindows(const pb::RegisterAssetRequest& request,
                               const WindowLimits& limits) {
  BDX_RETURN_IF_ERROR(ValidateAssetId(request.id()));
  if (request.baseline_size() == 0) return Status::InvalidArgument("baseline has no windows");
  const pb::Window& first = request.baseline(0);
  for (int i = 0; i < request.baseline_size(); ++i) {
    const pb::Window& w = request.baseline(i);
    WindowView view;
    view.samples = w.samples().data();
    view.num_samples = static_cast<size_t>(w.samples_size());
    view.sample_rate_hz = w.sample_rate_hz();
    view.shaft_speed_rpm = w.shaft_speed_rpm();
    if (Status s = ValidateWindow(view, limits); !s.ok()) {
      return s.WithContext(Prefix(i));
    }
    if (w.sample_rate_hz() != first.sample_rate_hz() ||
        w.shaft_speed_rpm() != first.shaft_speed_rpm()) {
      return Status::InvalidArgument(Prefix(i) +
                                     ": every baseline window must have the rate and speed of the "
                                     "first (one recording at one operating condition)");
    }
  }
  return Status::Ok();
}

Status ComputeBaseline(const pb::RegisterAssetRequest& request,
                       std::shared_ptr<const Matcher> matcher, const BaselineRuleOptions& rule,
                       FeatureExtractor* workspace, AssetBaseline* out) {
  const pb::Window& first = request.baseline(0);
  const double fs = first.sample_rate_hz();
  const double rpm = first.shaft_speed_rpm();
  *out = AssetBaseline();
  out->asset_id = request.id();
  out->bearing = matcher->build().bearing().designation;
  out->database_version = matcher->build().version();
  out->sample_rate_hz = fs;
  out->shaft_speed_rpm = rpm;
  out->window_s = first.samples_size() / fs;

  // Step 2: the windows joined back into the recording, as long as the extractor accepts.
  const FeatureOptions& fo = workspace->options();
  const size_t longest = static_cast<size_t>(static_cast<double>(fo.max_samples) /
                                             fo.analysis_rate_hz * fs * (1 - 1e-6));
  std::vector<float> joined;
  for (const pb::Window& w : request.baseline()) {
    const size_t take = std::min(static_cast<size_t>(w.samples_size()), longest - joined.size());
    joined.insert(joined.end(), w.samples().begin(), w.samples().begin() + take);
    if (joined.size() >= longest) break;
  }
  Diagnoser diagnoser(std::move(matcher));
  DiagnoseQuery query;
  query.sample_rate_hz = fs;
  query.shaft_speed_rpm = rpm;
  query.baseline = out;  // its AR model; its thresholds are 0 (off) until derived
  BDX_RETURN_IF_ERROR(
      workspace->FitArModel(joined.data(), joined.size(), fs, rpm, &out->ar_coefficients));

  // Step 3: Diagnose checks the speed against the build before the chain runs.
  std::vector<Features> healthy;
  for (int i = 0; i < request.baseline_size(); ++i) {
    const pb::Window& w = request.baseline(i);
    Diagnosis d;
    if (Status s = diagnoser.Diagnose(w.samples().data(), w.samples_size(), query, workspace, &d);
        !s.ok()) {
      return s.WithContext(Prefix(i));
    }
    healthy.push_back(d.features);
    // The same window under the global thresholds: would it be answered healthy?
    Diagnosis global;
    BDX_RETURN_IF_ERROR(diagnoser.Decide(d.features, DiagnoseQuery{fs, rpm}, &global));
    out->flagged_windows += global.match.location != Location::kNone;
  }
  return DeriveBaseline(healthy, MatcherOptions(), rule, out);
}

}  // namespace bdx
