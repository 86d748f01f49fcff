#include "engine/build/clearance_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/build/build_spec.h"
#include "engine/dsp/stats.h"
#include "engine/sim/calibration_json.h"

namespace bdx {
namespace {

double Score(const std::vector<ReferenceFault>& healthy, const std::vector<FeatureVector>& sim,
             double missing) {
  double total = 0;
  for (size_t r = 0; r < healthy.size(); ++r) {
    for (int k : kClearanceFitFeatures) {
      total += SoftL1(LogRatioOrMissing(healthy[r].real[k], sim[r][k], missing));
    }
  }
  return total / static_cast<double>(healthy.size());
}

// The standard deviation of Score over `resamples` bootstrap resamples of each recording's
// seeds (`rows`: reference-major, `seeds` per recording); NaN for fewer than 2 resamples.
double ScoreStandardError(const std::vector<ReferenceFault>& healthy,
                          const std::vector<FeatureVector>& rows, int seeds, int resamples,
                          double missing) {
  if (resamples < 2) return NAN;
  std::mt19937_64 rng(20261224);  // fixed: the fit stays deterministic
  std::uniform_int_distribution<int> pick(0, seeds - 1);
  std::vector<FeatureVector> sample(static_cast<size_t>(seeds));
  std::vector<FeatureVector> medians(healthy.size());
  std::vector<double> scores;
  scores.reserve(static_cast<size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (size_t r = 0; r < healthy.size(); ++r) {
      for (FeatureVector& row : sample) row = rows[r * static_cast<size_t>(seeds) + pick(rng)];
      medians[r] = ColumnMedians(sample.data(), sample.size());
    }
    scores.push_back(Score(healthy, medians, missing));
  }
  return StandardDeviation(scores.data(), scores.size());
}

}  // namespace

bool ClearanceFitOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    *error = m;
    return false;
  };
  if (clearances_um.empty()) return fail("clearances_um must name at least one clearance");
  for (size_t i = 0; i < clearances_um.size(); ++i) {
    if (!(clearances_um[i] > 0 && clearances_um[i] <= 500))
      return fail("clearances_um must each be in (0, 500] um");
    if (i > 0 && !(clearances_um[i] > clearances_um[i - 1]))
      return fail("clearances_um must be ascending and distinct");
  }
  for (size_t i = 0; i < preloads_n.size(); ++i) {
    if (!(preloads_n[i] >= 0 && preloads_n[i] <= 10000))
      return fail("preloads_n must each be in [0, 10000] N");
    if (i > 0 && !(preloads_n[i] > preloads_n[i - 1]))
      return fail("preloads_n must be ascending and distinct");
  }
  if (seeds < 1 || seeds > 256) return fail("seeds must be in [1, 256]");
  if (!(duration_s > 0 && duration_s <= 60)) return fail("duration_s must be in (0, 60] s");
  if (!(sample_rate_hz >= 1000 && sample_rate_hz <= 1e6))
    return fail("sample_rate_hz must be in [1000, 1e6]");
  if (!(missing_feature_log_ratio > 0 && std::isfinite(missing_feature_log_ratio)))
    return fail("missing_feature_log_ratio must be > 0");
  if (threads < 1 || threads > 256) return fail("threads must be in [1, 256]");
  if (bootstrap_resamples < 0 || bootstrap_resamples > 100000)
    return fail("bootstrap_resamples must be in [0, 100000]");
  return true;
}

bool ClearanceFitSummary::WithinOneSe(int c) const {
  if (c == chosen) return true;
  if (c < 0 || c >= static_cast<int>(score.size()) || chosen >= static_cast<int>(score_se.size()))
    return false;
  return score[c] <= score[chosen] + score_se[chosen];  // false for a NaN error
}

std::string ClearanceFitSummary::BriefReport() const {
  const auto [cmin, cmax] = std::minmax_element(clearances_um.begin(), clearances_um.end());
  const bool none = clearances_um.empty();
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "clearance fit on %zu healthy recording(s): %.2f um (score %.3f; the base's "
                "%.2f um), over %zu candidates %.2f-%.2f um",
                recordings.size(), clearance_um(), score.empty() ? NAN : score[chosen],
                start_clearance_um, clearances_um.size(), none ? NAN : *cmin, none ? NAN : *cmax);
  std::string brief = buf;
  if (preload_fitted) {
    const auto [pmin, pmax] = std::minmax_element(preloads_n.begin(), preloads_n.end());
    std::snprintf(buf, sizeof(buf), "; axial preload %.1f N (the base's %.1f N), over %.1f-%.1f N",
                  preload_n(), start_preload_n, none ? NAN : *pmin, none ? NAN : *pmax);
    brief += buf;
  }
  if (!score_se.empty() && std::isfinite(score_se[chosen])) {
    // The span of the candidates the record cannot tell from the answer.
    double c_lo = INFINITY, c_hi = -INFINITY, p_lo = INFINITY, p_hi = -INFINITY;
    int n = 0;
    for (int c = 0; c < static_cast<int>(score.size()); ++c) {
      if (!WithinOneSe(c)) continue;
      ++n;
      c_lo = std::min(c_lo, clearances_um[c]);
      c_hi = std::max(c_hi, clearances_um[c]);
      p_lo = std::min(p_lo, preloads_n[c]);
      p_hi = std::max(p_hi, preloads_n[c]);
    }
    std::snprintf(buf, sizeof(buf),
                  "; within one standard error of the best (+-%.3f): %d of %zu candidates, "
                  "%.2f-%.2f um",
                  score_se[chosen], n, score.size(), c_lo, c_hi);
    brief += buf;
    if (preload_fitted) {
      std::snprintf(buf, sizeof(buf), ", %.1f-%.1f N", p_lo, p_hi);
      brief += buf;
    }
  }
  return brief;
}

std::string ClearanceFitSummary::FullReport() const {
  std::ostringstream o;
  o << BriefReport() << "\n";
  for (size_t r = 0; r < recordings.size(); ++r) {
    o << recordings[r] << ": ln(real/sim) per candidate\n";
    o << "  clearance_um preload_n  score    +-se ";
    for (int k : kClearanceFitFeatures) {
      char h[16];
      std::snprintf(h, sizeof(h), " %9s", RowFeatureShortName(k));
      o << h;
    }
    o << "\n";
    for (size_t c = 0; c < clearances_um.size(); ++c) {
      // '*' the answer, '~' a candidate within one standard error of it.
      const int ci = static_cast<int>(c);
      char line[96];
      std::snprintf(line, sizeof(line), "%c %11.2f %9.1f %6.3f %7.3f ",
                    ci == chosen ? '*' : (WithinOneSe(ci) ? '~' : ' '), clearances_um[c],
                    preloads_n[c], score[c], c < score_se.size() ? score_se[c] : NAN);
      o << line;
      for (int k : kClearanceFitFeatures) {
        char v[16];
        std::snprintf(v, sizeof(v), " %+9.2f", LogRatioOrMissing(real[r][k], sim[c][r][k], NAN));
        o << v;
      }
      o << "\n";
    }
  }
  return o.str();
}

Status FitClearanceToHealthyRecordings(const BearingGeometry& bearing,
                                       const std::string& base_calibration_json,
                                       const std::vector<ReferenceFault>& healthy,
                                       const ClearanceFitOptions& options,
                                       ClearanceFitSummary* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("clearance fit: " + error);
  if (healthy.empty()) {
    return Status::InvalidArgument("clearance fit needs at least one healthy recording");
  }
  for (const ReferenceFault& r : healthy) {
    if (r.location != Location::kNone) {
      return Status::InvalidArgument("recording " + r.name +
                                     " has a fault; the clearance is fitted on healthy ones");
    }
    if (!(r.shaft_speed_rpm > 0)) {
      return Status::InvalidArgument("recording " + r.name + " needs a shaft speed above 0");
    }
  }
  std::unique_ptr<ReferenceRowSimulator> rows;
  BDX_RETURN_IF_ERROR(ReferenceRowSimulator::Create(bearing, base_calibration_json, options.seeds,
                                                    options.duration_s, options.sample_rate_hz,
                                                    options.threads, &rows));
  *out = ClearanceFitSummary{};
  out->start_clearance_um = rows->base_options().diametral_clearance_um;
  out->start_preload_n = rows->base_options().axial_preload_n;
  out->preload_fitted = !options.preloads_n.empty();
  const std::vector<double> preloads =
      out->preload_fitted ? options.preloads_n : std::vector<double>{out->start_preload_n};
  for (const ReferenceFault& r : healthy) {
    out->recordings.push_back(r.name);
    out->real.push_back(r.real);
  }
  for (double preload_n : preloads) {
    for (double clearance_um : options.clearances_um) {
      SimulatorOptions so = rows->base_options();
      so.diametral_clearance_um = clearance_um;
      so.axial_preload_n = preload_n;
      std::vector<FeatureVector> sim, every_row;
      ReferenceMedianExtras extras;
      extras.rows = &every_row;
      BDX_RETURN_IF_ERROR(rows->Medians(so, healthy, &sim, extras));
      const int c = static_cast<int>(out->score.size());
      out->clearances_um.push_back(clearance_um);
      out->preloads_n.push_back(preload_n);
      out->score.push_back(Score(healthy, sim, options.missing_feature_log_ratio));
      out->score_se.push_back(ScoreStandardError(healthy, every_row, rows->seeds(),
                                                 options.bootstrap_resamples,
                                                 options.missing_feature_log_ratio));
      out->sim.push_back(std::move(sim));
      if (out->score[c] < out->score[out->chosen]) out->chosen = c;
      if (options.progress) options.progress(c, clearance_um, preload_n, out->score[c]);
    }
  }
  return Status::Ok();
}

Status ClearanceFitJson(const std::string& base_calibration_json,
                        const ClearanceFitSummary& summary, std::string* out) {
  std::ostringstream f;
  f.precision(9);
  f << "{\"clearance_fit\":{\"features\":\"impulse, margin, mean frequency, spectral kurtosis, "
       "RMS ratio, BPFO, BPFI, 2xBSF\",\"start_clearance_um\":"
    << summary.start_clearance_um << ",\"clearance_um\":" << summary.clearance_um();
  if (summary.preload_fitted) {
    f << ",\"start_axial_preload_n\":" << summary.start_preload_n
      << ",\"axial_preload_n\":" << summary.preload_n();
  }
  f << ",\"recordings\":[";
  for (size_t i = 0; i < summary.recordings.size(); ++i) {
    f << (i ? "," : "") << JsonString(summary.recordings[i]);
  }
  f << "],\"candidates\":[";
  for (size_t c = 0; c < summary.clearances_um.size(); ++c) {
    f << (c ? "," : "") << "{\"clearance_um\":" << summary.clearances_um[c];
    if (summary.preload_fitted) f << ",\"axial_preload_n\":" << summary.preloads_n[c];
    f << ",\"score\":" << summary.score[c];
    if (c < summary.score_se.size() && std::isfinite(summary.score_se[c]))
      f << ",\"score_se\":" << summary.score_se[c];
    f << ",\"within_one_se\":" << (summary.WithinOneSe(static_cast<int>(c)) ? "true" : "false")
      << "}";
  }
  f << "]}}";
  std::vector<std::pair<std::string, double>> fitted = {
      {"diametral_clearance_um", summary.clearance_um()}};
  if (summary.preload_fitted) fitted.push_back({"axial_preload_n", summary.preload_n()});
  return ExtendCalibration(base_calibration_json, fitted, f.str(), out);
}

}  // namespace bdx
