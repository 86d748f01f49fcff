#include "client/fidelity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "cli/json_writer.h"
#include "client/evaluation.h"  // LocationIndex
#include "engine/dsp/stats.h"

namespace bdx {

const std::array<const char*, kFidelityFeatureCount> kFidelityFeatureNames = {
    "impulse_factor", "margin_factor", "mean_frequency", "spectral_skewness", "spectral_kurtosis",
    "rms_ratio",      "bpfo",          "bpfi",           "bpfi_sidebands",    "bsf2"};

namespace {

// Short column headings for the text tables, in kFidelityFeatureNames order.
constexpr std::array<const char*, kFidelityFeatureCount> kShort = {
    "impulse",  "margin", "meanfreq", "skew",    "kurt",
    "rmsratio", "BPFO",   "BPFI",     "BPFI-sb", "2xBSF"};

// A table line: the label, then each cell, then `tail`.
std::string Line(const char* label, const std::vector<std::string>& cells,
                 const std::string& tail = "") {
  char cell[64];
  std::snprintf(cell, sizeof cell, "  %-18s", label);
  std::string line = cell;
  for (const std::string& c : cells) line += c;
  return line + tail + "\n";
}

// A line of values, each scale × value printed with `format`, then `tail`.
template <size_t N>
std::string Row(const char* label, const std::array<double, N>& v, const char* format,
                double scale = 1, const std::string& tail = "") {
  std::vector<std::string> cells;
  char cell[64];
  for (double x : v) {
    std::snprintf(cell, sizeof cell, format, scale * x);
    cells.emplace_back(cell);
  }
  return Line(label, cells, tail);
}

std::string Header(const char* label) {
  std::vector<std::string> cells;
  char cell[64];
  for (const char* name : kShort) {
    std::snprintf(cell, sizeof cell, " %9s", name);
    cells.emplace_back(cell);
  }
  return Line(label, cells);
}

// "500_1000", ... for band b (JSON key stems).
std::string BandKey(int b) {
  char key[32];
  std::snprintf(key, sizeof key, "%.0f_%.0f", kStructuralBandEdgesHz[b],
                kStructuralBandEdgesHz[b + 1]);
  return key;
}

// band_share_<prefix>real_500_1000 ..., band_share_<prefix>sim_..., <prefix>band_overlap.
void AddBands(const BandShares& real, const BandShares& sim, double overlap,
              const std::string& prefix, JsonObject* o) {
  for (int b = 0; b < kStructuralBandCount; ++b) {
    o->Add("band_share_" + prefix + "real_" + BandKey(b), real[b])
        .Add("band_share_" + prefix + "sim_" + BandKey(b), sim[b]);
  }
  o->Add(prefix + "band_overlap", overlap);
}

std::string BandHeader(const char* label) {
  std::vector<std::string> cells;
  char cell[64];
  for (int b = 0; b < kStructuralBandCount; ++b) {
    std::snprintf(cell, sizeof cell, " %4.1f-%.1fk", kStructuralBandEdgesHz[b] / 1000,
                  kStructuralBandEdgesHz[b + 1] / 1000);
    cells.emplace_back(cell);
  }
  return Line(label, cells);
}

// Band shares in percent.
std::string BandRow(const char* label, const BandShares& v, const std::string& tail = "") {
  return Row(label, v, " %9.1f", 100, tail);
}

}  // namespace

FidelityVector FidelityFeatures(const double* row) {
  FidelityVector v;
  std::copy(row, row + kFidelityFeatureCount, v.begin());
  return v;
}

FidelityVector FeatureMedians(const std::vector<FidelityVector>& vectors) {
  return ColumnMedians(vectors.data(), vectors.size());
}

Status FindSimulatedReference(const std::vector<ConditionRows>& conditions, Location location,
                              double width_mm, double outer_angle_deg, double rpm, int k,
                              SimulatedReference* out) {
  if (conditions.empty()) return Status::InvalidArgument("the build has no condition");
  if (k < 1) return Status::InvalidArgument("neighbours must be at least 1");
  const ConditionRows* best = &conditions[0];
  for (const ConditionRows& c : conditions) {
    if (std::abs(c.condition.shaft_speed_rpm - rpm) <
        std::abs(best->condition.shaft_speed_rpm - rpm)) {
      best = &c;
    }
  }
  // A row's pit position (0 where the build stores none) and its distance around the circle
  // from the recording's, degrees.
  const auto angle_of = [best](size_t i) {
    return best->angle_deg.empty() ? 0 : best->angle_deg[i];
  };
  const auto angle_gap = [outer_angle_deg](double a) { return AngleGapDeg(a, outer_angle_deg); };
  double nearest_gap = INFINITY;
  if (location == Location::kOuterRace) {
    for (size_t i = 0; i < best->size(); ++i) {
      if (best->location[i] == location)
        nearest_gap = std::min(nearest_gap, angle_gap(angle_of(i)));
    }
  }
  std::vector<size_t> candidates;
  for (size_t i = 0; i < best->size(); ++i) {
    if (best->location[i] != location) continue;
    if (location == Location::kOuterRace && angle_gap(angle_of(i)) > nearest_gap) continue;
    candidates.push_back(i);
  }
  if (candidates.empty()) {
    char rpm_text[32];
    std::snprintf(rpm_text, sizeof rpm_text, "%.0f", best->condition.shaft_speed_rpm);
    return Status::NotFound("the build has no " + FidelityClassName(location) +
                            " row at its condition of " + rpm_text + " rpm");
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](size_t a, size_t b) {
    return std::abs(best->width_mm[a] - width_mm) < std::abs(best->width_mm[b] - width_mm);
  });
  candidates.resize(std::min(candidates.size(), static_cast<size_t>(k)));
  std::vector<FidelityVector> rows;
  SimulatedReference ref;
  ref.width_min_mm = best->width_mm[candidates[0]];
  ref.width_max_mm = ref.width_min_mm;
  for (size_t i : candidates) {
    rows.push_back(FidelityFeatures(best->row(i)));
    ref.width_min_mm = std::min(ref.width_min_mm, best->width_mm[i]);
    ref.width_max_mm = std::max(ref.width_max_mm, best->width_mm[i]);
  }
  ref.median = FeatureMedians(rows);
  ref.condition_rpm = best->condition.shaft_speed_rpm;
  ref.condition_load = best->condition.radial_load_n;
  ref.rows = static_cast<int>(rows.size());
  *out = ref;
  return Status::Ok();
}

void ComputeRatios(FidelityRecord* record) {
  for (int f = 0; f < kFidelityFeatureCount; ++f) {
    const double real = record->real[f];
    const double sim = record->sim.median[f];
    const bool ok = std::isfinite(real) && std::isfinite(sim) && sim != 0;
    const double ratio = ok ? real / sim : std::nan("");
    record->ratio[f] = ratio;
    // Real and simulated of opposite signs (or one of them 0) are as far apart as a ratio can
    // say: +infinity, not a value left out of the medians.
    record->abs_log_ratio[f] = !std::isfinite(ratio) ? std::nan("")
                               : ratio > 0           ? std::abs(std::log(ratio))
                                                     : INFINITY;
  }
}

double MedianFitRatioAt(const Matcher& matcher, Location location, double rpm,
                        const std::vector<FeatureVector>& windows) {
  std::vector<double> fits;
  for (const FeatureVector& f : windows) {
    Indices indices;
    EnvelopeEvidence envelope;
    FromFeatureVector(f.data(), &indices, &envelope);
    MatchResult r;
    if (!matcher.Match(indices, envelope, {rpm, NAN, MatchMode::kIndicesAndEnvelope}, &r).ok())
      continue;
    fits.push_back(r.fit_ratio_by_location[LocationIndex(location)]);
  }
  return FiniteMedian(std::move(fits));
}

std::string FidelityClassName(Location location) {
  return location == Location::kNone ? "normal" : std::string(LocationToString(location));
}

std::vector<FidelitySummary> Summarise(const std::vector<FidelityRecord>& records) {
  std::vector<FidelitySummary> out;
  auto summarise = [&](const std::string& name, auto selected) {
    FidelitySummary s;
    s.name = name;
    std::vector<FidelityVector> ratios, logs;
    std::vector<double> overlaps, fits, floors, levels;
    std::vector<BandShares> real, sim;
    for (const FidelityRecord& r : records) {
      if (!selected(r)) continue;
      ratios.push_back(r.ratio);
      logs.push_back(r.abs_log_ratio);
      overlaps.push_back(r.band_overlap);
      fits.push_back(r.fit_ratio);
      floors.push_back(r.floor_ratio);
      levels.push_back(r.level_ratio);
      real.push_back(r.band_real);
      sim.push_back(r.band_sim);
    }
    if (ratios.empty()) return;
    s.recordings = static_cast<int>(ratios.size());
    s.median_ratio = FeatureMedians(ratios);
    for (int f = 0; f < kFidelityFeatureCount; ++f) {
      // The median keeps the recordings whose signs differ (+infinity); NaN: not measured.
      std::vector<double> column;
      for (const FidelityVector& l : logs) {
        column.push_back(l[f]);
        s.sign_differs[f] += std::isinf(l[f]);
      }
      s.median_abs_log_ratio[f] = Median(std::move(column));
    }
    s.median_band_overlap = FiniteMedian(std::move(overlaps));
    s.median_fit_ratio = FiniteMedian(std::move(fits));
    s.median_floor_ratio = FiniteMedian(std::move(floors));
    s.median_level_ratio = FiniteMedian(std::move(levels));
    s.median_band_real = ColumnMedians(real.data(), real.size());
    s.median_band_sim = ColumnMedians(sim.data(), sim.size());
    out.push_back(s);
  };
  for (Location l :
       {Location::kNone, Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
    summarise(FidelityClassName(l), [l](const FidelityRecord& r) { return r.location == l; });
  }
  summarise("all_faults", [](const FidelityRecord& r) { return r.location != Location::kNone; });
  return out;
}

bool IndicesWithinTarget(const FidelitySummary& all_faults) {
  const double target = std::log(kFidelityIndexTargetRatio);
  for (int f = 0; f < kFidelityIndexCount; ++f) {
    if (!(all_faults.median_abs_log_ratio[f] <= target)) return false;
  }
  return true;
}

std::string RecordJson(const FidelityRecord& r) {
  JsonObject o;
  o.Add("type", "recording")
      .Add("file", r.file)
      .Add("class", FidelityClassName(r.location))
      .Add("width_mm", r.width_mm)
      .Add("rpm", r.rpm)
      .Add("windows", r.windows)
      .Add("failed_windows", r.failed_windows)
      .Add("sim_condition_rpm", r.sim.condition_rpm)
      .Add("sim_condition_load_n", r.sim.condition_load)
      .Add("sim_rows", r.sim.rows)
      .Add("sim_width_min_mm", r.sim.width_min_mm)
      .Add("sim_width_max_mm", r.sim.width_max_mm)
      .Add("fit_ratio", r.fit_ratio)
      .Add("floor_real_g", r.floor_real_g)
      .Add("floor_sim_g", r.floor_sim_g)
      .Add("floor_ratio", r.floor_ratio)
      .Add("rms_real_g", r.rms_real_g)
      .Add("rms_sim_g", r.rms_sim_g)
      .Add("level_ratio", r.level_ratio);
  for (int f = 0; f < kFidelityFeatureCount; ++f) {
    const std::string stem = kFidelityFeatureNames[f];
    o.Add(stem + "_real", r.real[f])
        .Add(stem + "_sim", r.sim.median[f])
        .Add(stem + "_ratio", r.ratio[f])
        .Add(stem + "_abs_log_ratio", r.abs_log_ratio[f]);
  }
  AddBands(r.band_real, r.band_sim, r.band_overlap, "", &o);
  return o.str();
}

std::string SummaryJson(const FidelitySummary& s) {
  JsonObject o;
  o.Add("type", "summary")
      .Add("class", s.name)
      .Add("recordings", s.recordings)
      .Add("median_fit_ratio", s.median_fit_ratio)
      .Add("median_floor_ratio", s.median_floor_ratio)
      .Add("median_level_ratio", s.median_level_ratio);
  for (int f = 0; f < kFidelityFeatureCount; ++f) {
    const std::string stem = kFidelityFeatureNames[f];
    o.Add(stem + "_median_ratio", s.median_ratio[f])
        .Add(stem + "_median_abs_log_ratio", s.median_abs_log_ratio[f])
        .Add(stem + "_sign_differs", s.sign_differs[f]);
  }
  AddBands(s.median_band_real, s.median_band_sim, s.median_band_overlap, "median_", &o);
  if (s.name == "all_faults") {
    o.Add("index_target_abs_log_ratio", std::log(kFidelityIndexTargetRatio))
        .Add("indices_within_target", IndicesWithinTarget(s));
  }
  return o.str();
}

std::string FidelityText(const std::vector<FidelityRecord>& records,
                         const std::vector<FidelitySummary>& summaries) {
  std::ostringstream out;
  for (const FidelityRecord& r : records) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "%s: %s, width %.4f mm, %.0f rpm, %d windows (%d failed); sim: %d rows at "
                  "%.0f rpm / %.0f N, widths %.4f-%.4f mm\n",
                  r.file.c_str(), FidelityClassName(r.location).c_str(), r.width_mm, r.rpm,
                  r.windows, r.failed_windows, r.sim.rows, r.sim.condition_rpm,
                  r.sim.condition_load, r.sim.width_min_mm, r.sim.width_max_mm);
    out << line << Header("") << Row("real", r.real, " %9.4g") << Row("sim", r.sim.median, " %9.4g")
        << Row("real/sim", r.ratio, " %9.3f");
    if (!std::isnan(r.fit_ratio)) {
      char fit[96];
      std::snprintf(fit, sizeof fit, "  fit ratio %.2f (median over the windows)\n", r.fit_ratio);
      out << fit;
    }
    if (!std::isnan(r.floor_ratio)) {
      char floor[160];
      std::snprintf(floor, sizeof floor,
                    "  floor under the impacts (20th percentile of the 1-ms RMS): real %.4f g, "
                    "sim %.4f g, real/sim %.2f\n",
                    r.floor_real_g, r.floor_sim_g, r.floor_ratio);
      out << floor;
    }
    if (!std::isnan(r.level_ratio)) {
      char level[128];
      std::snprintf(level, sizeof level,
                    "  level (RMS of the whole signal): real %.4f g, sim %.4f g, real/sim %.2f\n",
                    r.rms_real_g, r.rms_sim_g, r.level_ratio);
      out << level;
    }
    if (!std::isnan(r.band_overlap)) {
      char overlap[96];
      std::snprintf(overlap, sizeof overlap, "  power by band, %% (overlap %.2f)\n",
                    r.band_overlap);
      out << overlap << BandHeader("") << BandRow("real", r.band_real)
          << BandRow("sim", r.band_sim);
    }
    out << "\n";
  }
  out << "median real/sim over each class's recordings\n" << Header("class (recordings)");
  for (const FidelitySummary& s : summaries) {
    const std::string label = s.name + " (" + std::to_string(s.recordings) + ")";
    out << Row(label.c_str(), s.median_ratio, " %9.3f");
  }
  out << "\nmedian |ln(real/sim)| over each class's recordings (target for the indices over "
         "all faults: <= ln 1.5 = 0.405)\n"
      << Header("class (recordings)");
  for (const FidelitySummary& s : summaries) {
    const std::string label = s.name + " (" + std::to_string(s.recordings) + ")";
    out << Row(label.c_str(), s.median_abs_log_ratio, " %9.3f");
    if (s.name == "all_faults") {
      std::string differ;
      for (int f = 0; f < kFidelityFeatureCount; ++f) {
        if (s.sign_differs[f] == 0) continue;
        differ += (differ.empty() ? "" : ", ") + std::string(kFidelityFeatureNames[f]) + " in " +
                  std::to_string(s.sign_differs[f]);
      }
      if (!differ.empty()) {
        out << "  real and simulated differ in sign (|ln| +inf) over the fault recordings: "
            << differ << " of " << s.recordings << "\n";
      }
      out << "  indices within target: " << (IndicesWithinTarget(s) ? "yes" : "no") << "\n";
    }
  }
  // One summary field per class under a heading; skipped when no class has it (NaN).
  auto per_class = [&](const char* heading, double FidelitySummary::*field) {
    bool any = false;
    for (const FidelitySummary& s : summaries) any |= !std::isnan(s.*field);
    if (!any) return;
    out << heading;
    for (const FidelitySummary& s : summaries) {
      char line[96];
      std::snprintf(line, sizeof line, "  %-22s %6.2f\n",
                    (s.name + " (" + std::to_string(s.recordings) + ")").c_str(), s.*field);
      out << line;
    }
  };
  per_class(
      "\nmedian fit ratio over each class's recordings (nearest row of the recording's "
      "location over the model's own scatter; <= 1: the model describes it)\n",
      &FidelitySummary::median_fit_ratio);
  per_class(
      "\nmedian floor ratio over each class's recordings (real / sim of the level between "
      "impacts; the rows carry the healthy record's background)\n",
      &FidelitySummary::median_floor_ratio);
  per_class(
      "\nmedian level ratio over each class's recordings (real / sim of the whole signal's RMS, "
      "impacts and background: how loud the model's pits are)\n",
      &FidelitySummary::median_level_ratio);
  bool bands = false;
  for (const FidelitySummary& s : summaries) bands |= !std::isnan(s.median_band_overlap);
  if (bands) {
    out << "\nwhere the raw signal's power lies: median share per band over each class's "
           "recordings, %, real / sim, and the median overlap (1: alike)\n"
        << BandHeader("class (recordings)");
    for (const FidelitySummary& s : summaries) {
      char label[64], overlap[48];
      std::snprintf(label, sizeof label, "%s real", s.name.c_str());
      out << BandRow(label, s.median_band_real);
      std::snprintf(label, sizeof label, "%s sim", s.name.c_str());
      std::snprintf(overlap, sizeof overlap, "  overlap %.2f", s.median_band_overlap);
      out << BandRow(label, s.median_band_sim, overlap);
    }
  }
  return out.str();
}

}  // namespace bdx
