#include "engine/match/baseline_rule.h"

#include <algorithm>
#include <cmath>

namespace bdx {
namespace {

// Linear interpolation between the order statistics of sorted `v` at fraction q in [0, 1].
double Quantile(const std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

bool BaselineRuleOptions::IsValid(std::string* error) const {
  if (min_windows < 1) {
    *error = "min_windows must be >= 1";
    return false;
  }
  if (!std::isfinite(kurtosis_margin) || kurtosis_margin < 1) {
    *error = "kurtosis_margin must be finite and >= 1";
    return false;
  }
  if (!std::isfinite(line_margin) || line_margin < 1) {
    *error = "line_margin must be finite and >= 1";
    return false;
  }
  return true;
}

FeatureSpread ComputeSpread(std::vector<double> values) {
  FeatureSpread s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.median = Quantile(values, 0.5);
  s.p99 = Quantile(values, 0.99);
  for (double& v : values) v = std::fabs(v - s.median);
  std::sort(values.begin(), values.end());
  constexpr double kMadToSigma = 1.4826;  // 1 / Φ⁻¹(3/4)
  s.mad = kMadToSigma * Quantile(values, 0.5);
  return s;
}

double LiftedThreshold(double global, double healthy_p99, double margin, double offset) {
  if (global <= 0) return 0;
  return std::max(global, offset + margin * (healthy_p99 - offset));
}

Status DeriveBaseline(const std::vector<Features>& healthy, const MatcherOptions& global,
                      const BaselineRuleOptions& options, AssetBaseline* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("baseline options: " + error);
  if (static_cast<int>(healthy.size()) < options.min_windows) {
    return Status::InvalidArgument("baseline: " + std::to_string(healthy.size()) +
                                   " window(s) given, at least " +
                                   std::to_string(options.min_windows) + " needed");
  }
  std::vector<FeatureVector> rows;
  rows.reserve(healthy.size());
  for (const Features& f : healthy) rows.push_back(ToFeatureVector(f.indices, f.envelope));
  std::vector<double> column(healthy.size());
  for (int k = 0; k < kBaselineFeatureCount; ++k) {
    for (size_t w = 0; w < healthy.size(); ++w) {
      column[w] = k < kRowFeatureCount ? rows[w][k] : healthy[w].kurtosis_ar;
    }
    out->features[k] = ComputeSpread(column);
  }
  for (size_t w = 0; w < healthy.size(); ++w) {
    // The lines the rules will read for such a window (a fast one's may come from above the
    // analysis band), so that the threshold stands over the healthy machine's own.
    column[w] = StrongestRaceLine(
        RuleLines(healthy[w].envelope, healthy[w].shaft_comb, healthy[w].wideband));
  }
  const FeatureSpread top_line = ComputeSpread(column);
  out->windows = static_cast<int>(healthy.size());
  constexpr double kGaussianKurtosis = 3;
  out->detection_kurtosis =
      LiftedThreshold(global.detection_kurtosis, out->features[kRowFeatureCount].p99,
                      options.kurtosis_margin, kGaussianKurtosis);
  out->envelope_line_min_ratio =
      LiftedThreshold(global.envelope_line_min_ratio, top_line.p99, options.line_margin);
  return Status::Ok();
}

}  // namespace bdx
