// How diagctl tells a person what one window's answer rests on: the fault frequencies (Hz) with
// each line's strength over its background, the residual kurtosis, the matched speed, and a
// one-line reason for the decision; and the flag for an answer not to act on alone.
#ifndef BEARINGDX_CLIENT_ANSWER_TEXT_H_
#define BEARINGDX_CLIENT_ANSWER_TEXT_H_

#include <array>
#include <map>
#include <string>

#include "bearingdx/v1/diagnosis.pb.h"
#include "cli/json_writer.h"

namespace bdx {

// Below this confidence an answer is flagged "low confidence": another location is nearly as
// close (confidence = 1 − d_best / d_other_location, engine/match/matcher.h step 5).
inline constexpr double kLowConfidence = 0.3;

// "BPFO 107.4 Hz 9.7x, BPFI 162.2 Hz 48.0x (sidebands 21.3x), 2xBSF 141.2 Hz 4.8x, FTF 11.9 Hz
// 1.2x; residual kurtosis 6.35; matched 1797 rpm" — each ratio is the line's peak over the
// median of its local background (about 1–3 means no line).
std::string EvidenceText(const bearingdx::v1::DiagnoseResponse& r);

// The BPFO, BPFI and 2×BSF ratios the decision read: the wideband lines when
// lines_from_wideband, else the analysis band's (engine/core/signature.h, RuleLines).
std::array<double, 3> DecidedLineRatios(const bearingdx::v1::DiagnoseResponse& r);

// Why the location was answered, in one sentence, from decision_basis and the evidence.
std::string ReasonText(const bearingdx::v1::DiagnoseResponse& r);

// What a "none" rests on, in a few words: "no defect evidence", or "a looseness: impacts every
// second shaft turn" (DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN).
const char* NoneText(const bearingdx::v1::DiagnoseResponse& r);

// Which healthy baseline served the window: "asset pump-7 (its AR model and thresholds)",
// or "" when the window named no asset (its own AR fit and the global thresholds).
std::string BaselineText(const bearingdx::v1::DiagnoseResponse& r);

// An angle from the load centre (6:00) as a clock position: 0 -> "6:00", 90 -> "3:00",
// 180 -> "12:00", 270 -> "9:00" (to the nearest minute; clockwise seen from the sensor side, as
// CWRU's labels: 3:00 is a quarter turn from 6:00).
std::string ClockPosition(double angle_deg);

// Outer answers of a build with several outer positions: "outer pit at 3:00" or "outer pit
// position not determined: 6:00, 3:00 (...)"; "" for other answers and for 6:00 from a build
// of that position only (not a measurement).
std::string OuterPositionText(const bearingdx::v1::DiagnoseResponse& r);

// A recording's outer pit position over its outer windows, for a file's summary line. Add each
// outer answer; Text() is "" when no answer came from a build of several positions, else
// "outer pit at 3:00 in 7 of 10 windows" (the positions told apart, most windows first) or
// "outer pit position not determined in any of 10 windows".
class OuterPositionTally {
 public:
  void Add(const bearingdx::v1::DiagnoseResponse& r);
  std::string Text() const;
  int windows() const { return windows_; }
  int undetermined() const { return undetermined_; }
  // Windows per determined position, as clock positions ("3:00").
  const std::map<std::string, int>& placed() const { return placed_; }

 private:
  bool measured_ = false;  // some answer came from a build of several positions
  int windows_ = 0;
  int undetermined_ = 0;
  std::map<std::string, int> placed_;
};

// A file's windows whose answers carry each evidence flag, for the file summary: lines read
// above the analysis band, impacts once per shaft turn, a looseness, a race-like line on the
// shaft's orders, an inner-race BPFI on the standing integer orders.
class EvidenceFlagTally {
 public:
  void Add(const bearingdx::v1::DiagnoseResponse& r);
  // The JSON summary's counts: wideband_lines_windows, shaft_rate_impact_windows,
  // shaft_comb_line_windows, looseness_windows, inner_line_on_shaft_comb_windows.
  void AddJson(JsonObject* summary) const;
  // "; lines read above the analysis band in 2 of 10 windows; ..." for the flags seen, "" when
  // none.
  std::string Text(size_t windows) const;

 private:
  int wideband_read_ = 0;        // the rules read the lines above the analysis band
  int shaft_rate_impacts_ = 0;   // ball answers whose impacts repeat once per shaft turn
  int shaft_comb_lines_ = 0;     // a race-like line on a shaft-order comb, not read as one
  int looseness_ = 0;            // "none": struck every second shaft turn
  int inner_on_shaft_comb_ = 0;  // inner answers whose BPFI lies on the standing integer comb
};

// Fault answers the model does not describe (fit_ratio > 1): "outside the model: 3.7x farther
// from every signature than the model's own windows; the size is not known (...)"; "" for
// others.
std::string ModelFitText(const bearingdx::v1::DiagnoseResponse& r);

// True for a fault answer with confidence below kLowConfidence.
bool LowConfidence(const bearingdx::v1::DiagnoseResponse& r);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_ANSWER_TEXT_H_
