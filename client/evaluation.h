// Accuracy of the service on a labelled set of recordings (diagctl evaluate): per-class
// location accuracy at window and file-majority level, range-code accuracy and width error
// among correctly located fault windows (per window and per file, the file's answer being the
// median of its windows), healthy false-alarm rate, confusion matrix.
#ifndef BEARINGDX_CLIENT_EVALUATION_H_
#define BEARINGDX_CLIENT_EVALUATION_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "client/windowing.h"
#include "engine/core/location.h"

namespace bdx {

// One diagnosed window.
struct WindowOutcome {
  Location location = Location::kNone;
  int range_code = 0;
  double width_mm = 0;
  double width_low_mm = 0;  // the answer's width interval, mm (DiagnoseResponse)
  double width_high_mm = 0;
  bool size_determined = true;      // the interval lies within one range code
  double outer_position_deg = 0;    // outer answers: the pit position answered, degrees
  bool clear_line = false;          // CarriesClearLine of the lines the decision read
  bool evidence_disagrees = false;  // the indices preferred another location than the line
  // The answer's distance over the model's own scatter (DiagnoseResponse.fit_ratio): ≤ 1 the
  // model describes the window; NaN when not measured.
  double fit_ratio = std::nan("");
  // The window was also searched above the analysis band (DiagnoseResponse.wideband: recorded
  // at 18 kHz or more), and the decision read those lines (lines_from_wideband).
  bool wideband_analysed = false;
  bool lines_from_wideband = false;
};

// A window carries a clear race line when the strongest of its BPFO, BPFI and 2×BSF envelope
// ratios is at least 6 and 1.5× each of the other two that reaches 6 too: the matcher's
// default arbitration rule (MatcherOptions::envelope_line_min_ratio, envelope_line_dominance)
// without the database's healthy ceilings.
bool CarriesClearLine(double bpfo, double bpfi, double bsf2);

// Index of a location in the per-class arrays: none, inner, outer, ball.
inline int LocationIndex(Location l) { return static_cast<int>(l) - 1; }

// How far apart two positions on the race are around the circle, degrees in [0, 180].
inline double AngleGapDeg(double a_deg, double b_deg) {
  const double d = std::fmod(std::abs(a_deg - b_deg), 360.0);
  return std::min(d, 360.0 - d);
}
inline constexpr int kLocationCount = 4;

struct ClassStats {
  int64_t windows = 0;
  int64_t windows_correct = 0;  // location right
  int64_t files = 0;
  int64_t files_correct = 0;  // majority location of the file's windows right
  // Fault classes: among windows whose location is right.
  int64_t code_windows = 0;
  int64_t code_correct = 0;
  double width_abs_error_sum_mm = 0;
  int64_t interval_hits = 0;               // truth width inside [width_low_mm, width_high_mm]
  int64_t determined_windows = 0;          // of those, the size determined (one code)
  int64_t determined_code_correct = 0;     // and that code right
  std::vector<double> fit_ratios;          // of those, each measured fit ratio
  std::vector<double> interval_widths_mm;  // of those, width_high_mm − width_low_mm
  // Fault classes, one size answer per file (MedianOfWindows over its correctly located
  // windows): files with at least one such window, code right, |median width − truth|.
  int64_t size_files = 0;
  int64_t size_files_code_correct = 0;
  double size_files_width_abs_error_sum_mm = 0;
  // Outer class, files whose manifest gives the pit's position: located windows and those
  // whose answered position (outer_position_deg) is that position.
  int64_t position_windows = 0;
  int64_t position_correct = 0;
  // Windows carrying a clear line (any answer), and those whose indices agreed with it.
  int64_t clear_line_windows = 0;
  int64_t clear_line_agree = 0;
  // Windows also searched above the analysis band, and those whose rules read those lines
  // (stronger than the analysis band's: DiagnoseResponse.lines_from_wideband).
  int64_t wideband_windows = 0;
  int64_t wideband_decided = 0;
  int64_t failed_windows = 0;  // the server answered with an error
};

// The size answer of a fault file: MedianOfWindows over its windows located as `truth`
// (windows == 0 when none is, or for a healthy file).
MedianSize LocatedMedianSize(Location truth, const std::vector<WindowOutcome>& windows);

class Evaluation {
 public:
  // `truth_code` comes from the truth width through the range table (0 for healthy).
  // `truth_outer_angle_deg`: an outer fault's position (manifest outer_position through
  // OuterPositionAngleDeg), NaN when unknown.
  void AddFile(const std::string& file, Location truth, double truth_width_mm, int truth_code,
               const std::vector<WindowOutcome>& windows, int64_t failed_windows,
               double truth_outer_angle_deg = std::nan(""));

  const std::array<ClassStats, kLocationCount>& stats() const { return stats_; }
  // confusion()[truth][predicted], window counts.
  const std::array<std::array<int64_t, kLocationCount>, kLocationCount>& confusion() const {
    return confusion_;
  }
  // Fractions; NaN where the denominator is 0.
  double WindowAccuracy(Location l) const;
  double FileAccuracy(Location l) const;
  double RangeCodeAccuracy() const;  // over all fault classes
  double MeanWidthErrorMm() const;   // over all fault classes
  // The same for the per-file size answer (median of the file's correctly located windows).
  double FileRangeCodeAccuracy() const;
  // Fraction of correctly located fault windows whose width interval holds the true width.
  double WidthIntervalCoverage() const;
  // Fraction of correctly located fault windows whose size the answer says is determined (one
  // range code), and the code accuracy among those: how often a confident code is given and
  // how often it is right.
  double SizeDeterminedRate() const;
  double DeterminedRangeCodeAccuracy() const;
  // Of the correctly located fault windows with a fit ratio, those the model describes (fit
  // ratio ≤ 1, matcher.h step 4d): where the database's signatures can size at all.
  double WithinModelRate() const;
  // The median fit ratio of the correctly located windows of one fault class, or of all fault
  // classes (kNone): how far the machine lies from the model, the model gap of step 4d as one
  // number. NaN without a measured ratio.
  double MedianFitRatio(Location l = Location::kNone) const;
  // The median width of the answers' width intervals over the correctly located fault windows,
  // mm: how much an interval that holds the truth says (NaN without such a window).
  double MedianIntervalWidthMm() const;
  double FileMedianWidthErrorMm() const;
  // Located outer windows of files with a known position whose answered position is right.
  double OuterPositionAccuracy() const;
  // Over every class: windows with a clear line whose indices and envelope agreed (issue 12's
  // target: >= 90 %).
  double ClearLineAgreement() const;
  double HealthyFalseAlarmRate() const;
  double OverallWindowAccuracy() const;
  int64_t FailedWindows() const;

  std::string ToText() const;
  std::string ToJson() const;

 private:
  // One per-window figure of one fault class's located windows, or of all fault classes
  // (kNone).
  std::vector<double> Pooled(std::vector<double> ClassStats::*figure, Location l) const;
  std::array<ClassStats, kLocationCount> stats_{};
  std::array<std::array<int64_t, kLocationCount>, kLocationCount> confusion_{};
};

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_EVALUATION_H_
