#include "client/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "cli/json_writer.h"
#include "client/windowing.h"
#include "engine/dsp/stats.h"

namespace bdx {
namespace {

double Ratio(double num, double den) {
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

std::string Pct(double f) {
  if (!std::isfinite(f)) return "   -  ";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%5.1f%%", 100 * f);
  return buf;
}

const Location kAll[kLocationCount] = {Location::kNone, Location::kInnerRace, Location::kOuterRace,
                                       Location::kBall};

// Σ s.*num / Σ s.*den over the fault classes (inner, outer, ball).
template <typename Num, typename Den>
double FaultClassRatio(const std::array<ClassStats, kLocationCount>& stats, Num ClassStats::*num,
                       Den ClassStats::*den) {
  double n = 0, d = 0;
  for (int i = 1; i < kLocationCount; ++i) {
    n += static_cast<double>(stats[i].*num);
    d += static_cast<double>(stats[i].*den);
  }
  return Ratio(n, d);
}

}  // namespace

bool CarriesClearLine(double bpfo, double bpfi, double bsf2) {
  const double top = std::max({bpfo, bpfi, bsf2});
  if (!(top >= 6.0)) return false;
  for (double v : {bpfo, bpfi, bsf2}) {
    if (v != top && v >= 6.0 && !(top >= 1.5 * v)) return false;  // another line beside it
  }
  return true;
}

MedianSize LocatedMedianSize(Location truth, const std::vector<WindowOutcome>& windows) {
  if (truth == Location::kNone) return MedianSize();
  std::vector<double> widths_mm;
  std::vector<int> codes;
  for (const WindowOutcome& w : windows) {
    if (w.location != truth) continue;
    widths_mm.push_back(w.width_mm);
    codes.push_back(w.range_code);
  }
  return MedianOfWindows(std::move(widths_mm), std::move(codes));
}

void Evaluation::AddFile(const std::string& file, Location truth, double truth_width_mm,
                         int truth_code, const std::vector<WindowOutcome>& windows,
                         int64_t failed_windows, double truth_outer_angle_deg) {
  ClassStats& s = stats_[LocationIndex(truth)];
  s.failed_windows += failed_windows;
  std::vector<int> votes;
  for (const WindowOutcome& w : windows) {
    ++s.windows;
    ++confusion_[LocationIndex(truth)][LocationIndex(w.location)];
    if (w.clear_line) {
      ++s.clear_line_windows;
      if (!w.evidence_disagrees) ++s.clear_line_agree;
    }
    s.wideband_windows += w.wideband_analysed ? 1 : 0;
    s.wideband_decided += w.lines_from_wideband ? 1 : 0;
    votes.push_back(LocationIndex(w.location));
    if (w.location != truth) continue;
    ++s.windows_correct;
    if (truth != Location::kNone) {
      ++s.code_windows;
      if (w.range_code == truth_code) ++s.code_correct;
      s.width_abs_error_sum_mm += std::abs(w.width_mm - truth_width_mm);
      if (truth_width_mm >= w.width_low_mm && truth_width_mm <= w.width_high_mm) ++s.interval_hits;
      if (std::isfinite(w.fit_ratio)) s.fit_ratios.push_back(w.fit_ratio);
      s.interval_widths_mm.push_back(w.width_high_mm - w.width_low_mm);
      if (w.size_determined) {
        ++s.determined_windows;
        if (w.range_code == truth_code) ++s.determined_code_correct;
      }
      if (truth == Location::kOuterRace && std::isfinite(truth_outer_angle_deg)) {
        ++s.position_windows;
        // Within a minute of arc, as the stored grid positions are exact.
        if (AngleGapDeg(w.outer_position_deg, truth_outer_angle_deg) < 1.0 / 60) {
          ++s.position_correct;
        }
      }
    }
  }
  if (const MedianSize m = LocatedMedianSize(truth, windows); m.windows > 0) {
    ++s.size_files;
    if (m.range_code == truth_code) ++s.size_files_code_correct;
    s.size_files_width_abs_error_sum_mm += std::abs(m.width_mm - truth_width_mm);
  }
  if (windows.empty()) return;  // a file with no answered window has no vote
  ++s.files;
  if (MajorityVote(votes, kLocationCount) == LocationIndex(truth)) ++s.files_correct;
}

double Evaluation::WindowAccuracy(Location l) const {
  const ClassStats& s = stats_[LocationIndex(l)];
  return Ratio(s.windows_correct, s.windows);
}

double Evaluation::FileAccuracy(Location l) const {
  const ClassStats& s = stats_[LocationIndex(l)];
  return Ratio(s.files_correct, s.files);
}

double Evaluation::RangeCodeAccuracy() const {
  return FaultClassRatio(stats_, &ClassStats::code_correct, &ClassStats::code_windows);
}

double Evaluation::MeanWidthErrorMm() const {
  return FaultClassRatio(stats_, &ClassStats::width_abs_error_sum_mm, &ClassStats::code_windows);
}

double Evaluation::SizeDeterminedRate() const {
  return FaultClassRatio(stats_, &ClassStats::determined_windows, &ClassStats::code_windows);
}

double Evaluation::DeterminedRangeCodeAccuracy() const {
  return FaultClassRatio(stats_, &ClassStats::determined_code_correct,
                         &ClassStats::determined_windows);
}

std::vector<double> Evaluation::Pooled(std::vector<double> ClassStats::*figure, Location l) const {
  std::vector<double> all;
  for (Location c : {Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
    if (l != Location::kNone && c != l) continue;
    const std::vector<double>& v = stats_[LocationIndex(c)].*figure;
    all.insert(all.end(), v.begin(), v.end());
  }
  return all;
}

double Evaluation::WithinModelRate() const {
  const std::vector<double> all = Pooled(&ClassStats::fit_ratios, Location::kNone);
  return Ratio(
      static_cast<double>(std::count_if(all.begin(), all.end(), [](double f) { return f <= 1; })),
      static_cast<double>(all.size()));
}

double Evaluation::MedianFitRatio(Location l) const {
  return FiniteMedian(Pooled(&ClassStats::fit_ratios, l));
}

double Evaluation::MedianIntervalWidthMm() const {
  return FiniteMedian(Pooled(&ClassStats::interval_widths_mm, Location::kNone));
}

double Evaluation::WidthIntervalCoverage() const {
  return FaultClassRatio(stats_, &ClassStats::interval_hits, &ClassStats::code_windows);
}

double Evaluation::FileRangeCodeAccuracy() const {
  return FaultClassRatio(stats_, &ClassStats::size_files_code_correct, &ClassStats::size_files);
}

double Evaluation::FileMedianWidthErrorMm() const {
  return FaultClassRatio(stats_, &ClassStats::size_files_width_abs_error_sum_mm,
                         &ClassStats::size_files);
}

double Evaluation::OuterPositionAccuracy() const {
  const ClassStats& s = stats_[LocationIndex(Location::kOuterRace)];
  return Ratio(s.position_correct, s.position_windows);
}

double Evaluation::ClearLineAgreement() const {
  int64_t n = 0, agree = 0;
  for (const ClassStats& s : stats_) n += s.clear_line_windows, agree += s.clear_line_agree;
  return Ratio(agree, n);
}

double Evaluation::HealthyFalseAlarmRate() const {
  const ClassStats& s = stats_[LocationIndex(Location::kNone)];
  return Ratio(s.windows - s.windows_correct, s.windows);
}

double Evaluation::OverallWindowAccuracy() const {
  double n = 0, ok = 0;
  for (const ClassStats& s : stats_) {
    n += s.windows;
    ok += s.windows_correct;
  }
  return Ratio(ok, n);
}

int64_t Evaluation::FailedWindows() const {
  int64_t n = 0;
  for (const ClassStats& s : stats_) n += s.failed_windows;
  return n;
}

std::string Evaluation::ToText() const {
  std::ostringstream os;
  os << "class   windows  loc-acc(window)  files  loc-acc(file)  code-acc  width-err-mm  failed\n";
  for (Location l : kAll) {
    const ClassStats& s = stats_[LocationIndex(l)];
    char line[160];
    std::snprintf(
        line, sizeof line, "%-6s  %7lld  %15s  %5lld  %13s  %8s  %12s  %6lld\n",
        std::string(LocationToString(l)).c_str(), static_cast<long long>(s.windows),
        Pct(Ratio(s.windows_correct, s.windows)).c_str(), static_cast<long long>(s.files),
        Pct(Ratio(s.files_correct, s.files)).c_str(),
        l == Location::kNone ? "" : Pct(Ratio(s.code_correct, s.code_windows)).c_str(),
        l == Location::kNone || s.code_windows == 0
            ? ""
            : std::to_string(s.width_abs_error_sum_mm / s.code_windows).substr(0, 6).c_str(),
        static_cast<long long>(s.failed_windows));
    os << line;
  }
  os << "\noverall window location accuracy: " << Pct(OverallWindowAccuracy()) << "\n"
     << "range-code accuracy (correctly located fault windows): " << Pct(RangeCodeAccuracy())
     << "\n"
     << "mean |width error| (correctly located fault windows): ";
  if (std::isfinite(MeanWidthErrorMm())) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f mm", MeanWidthErrorMm());
    os << buf;
  } else {
    os << "-";
  }
  os << "\ntrue width inside the answer's width interval (located fault windows): "
     << Pct(WidthIntervalCoverage());
  if (std::isfinite(MedianIntervalWidthMm())) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (median interval %.3f mm wide)", MedianIntervalWidthMm());
    os << buf;
  }
  os << "\nwithin the model's scatter (fit ratio <= 1; located fault windows): "
     << Pct(WithinModelRate());
  {
    char buf[160];
    std::snprintf(buf, sizeof buf, "; median fit ratio %.2f (inner %.2f, outer %.2f, ball %.2f)",
                  MedianFitRatio(), MedianFitRatio(Location::kInnerRace),
                  MedianFitRatio(Location::kOuterRace), MedianFitRatio(Location::kBall));
    os << buf;
  }
  os << "\nsize determined (interval within one code, window within the model; located fault "
        "windows): "
     << Pct(SizeDeterminedRate()) << ", its code right: " << Pct(DeterminedRangeCodeAccuracy());
  os << "\nrange-code accuracy (per file: median of its located windows): "
     << Pct(FileRangeCodeAccuracy()) << "\n"
     << "mean |width error| (per file: median of its located windows): ";
  if (std::isfinite(FileMedianWidthErrorMm())) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f mm", FileMedianWidthErrorMm());
    os << buf;
  } else {
    os << "-";
  }
  if (stats_[LocationIndex(Location::kOuterRace)].position_windows > 0) {
    os << "\nouter pit position right (located outer windows of known position): "
       << Pct(OuterPositionAccuracy());
  }
  int64_t line_windows = 0;
  for (const ClassStats& s : stats_) line_windows += s.clear_line_windows;
  os << "\nindices and envelope agree (windows with a clear race line): "
     << Pct(ClearLineAgreement()) << " of " << line_windows;
  int64_t wideband_windows = 0;
  for (const ClassStats& s : stats_) wideband_windows += s.wideband_windows;
  if (wideband_windows > 0) {
    os << "\nwindows also searched above the analysis band (recorded at >= 18 kHz): "
       << wideband_windows << "; the rules read those lines (the stronger) in, by true class:";
    for (Location l : kAll) {
      os << " " << LocationToString(l) << " " << stats_[LocationIndex(l)].wideband_decided << "/"
         << stats_[LocationIndex(l)].wideband_windows;
    }
  }
  os << "\nhealthy false-alarm rate: " << Pct(HealthyFalseAlarmRate()) << "\n"
     << "\nconfusion (rows truth, columns predicted; windows):\n        ";
  for (Location p : kAll) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%7s", std::string(LocationToString(p)).c_str());
    os << buf;
  }
  os << "\n";
  for (Location t : kAll) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%-8s", std::string(LocationToString(t)).c_str());
    os << buf;
    for (Location p : kAll) {
      std::snprintf(buf, sizeof buf, "%7lld",
                    static_cast<long long>(confusion_[LocationIndex(t)][LocationIndex(p)]));
      os << buf;
    }
    os << "\n";
  }
  return os.str();
}

std::string Evaluation::ToJson() const {
  JsonObject root;
  std::string classes = "{";
  for (Location l : kAll) {
    const ClassStats& s = stats_[LocationIndex(l)];
    JsonObject c;
    c.Add("windows", s.windows)
        .Add("windows_correct", s.windows_correct)
        .Add("window_location_accuracy", Ratio(s.windows_correct, s.windows))
        .Add("files", s.files)
        .Add("files_correct", s.files_correct)
        .Add("file_location_accuracy", Ratio(s.files_correct, s.files))
        .Add("failed_windows", s.failed_windows)
        .Add("wideband_windows", s.wideband_windows)
        .Add("wideband_decided", s.wideband_decided);
    if (l != Location::kNone) {
      c.Add("range_code_accuracy", Ratio(s.code_correct, s.code_windows))
          .Add("mean_width_error_mm", Ratio(s.width_abs_error_sum_mm, s.code_windows))
          .Add("width_interval_coverage", Ratio(s.interval_hits, s.code_windows))
          .Add("file_range_code_accuracy", Ratio(s.size_files_code_correct, s.size_files))
          .Add("file_median_width_error_mm",
               Ratio(s.size_files_width_abs_error_sum_mm, s.size_files));
    }
    if (classes.size() > 1) classes += ",";
    classes += JsonQuote(LocationToString(l)) + ":" + c.str();
  }
  classes += "}";
  std::string confusion = "{";
  for (Location t : kAll) {
    JsonObject row;
    for (Location p : kAll)
      row.Add(LocationToString(p), confusion_[LocationIndex(t)][LocationIndex(p)]);
    if (confusion.size() > 1) confusion += ",";
    confusion += JsonQuote(LocationToString(t)) + ":" + row.str();
  }
  confusion += "}";
  root.AddRaw("classes", classes)
      .Add("overall_window_location_accuracy", OverallWindowAccuracy())
      .Add("range_code_accuracy", RangeCodeAccuracy())
      .Add("mean_width_error_mm", MeanWidthErrorMm())
      .Add("width_interval_coverage", WidthIntervalCoverage())
      .Add("median_interval_width_mm", MedianIntervalWidthMm())
      .Add("within_model_rate", WithinModelRate())
      .Add("median_fit_ratio", MedianFitRatio())
      .Add("size_determined_rate", SizeDeterminedRate())
      .Add("determined_range_code_accuracy", DeterminedRangeCodeAccuracy())
      .Add("file_range_code_accuracy", FileRangeCodeAccuracy())
      .Add("file_median_width_error_mm", FileMedianWidthErrorMm())
      .Add("outer_position_accuracy", OuterPositionAccuracy())
      .Add("clear_line_agreement", ClearLineAgreement())
      .Add("healthy_false_alarm_rate", HealthyFalseAlarmRate())
      .Add("failed_windows", FailedWindows())
      .AddRaw("confusion", confusion);
  return root.str();
}

}  // namespace bdx
