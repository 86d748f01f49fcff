// The operating clearance fitted on HEALTHY recordings (issue 12 item 1: the load zone from
// radial load and clearance, where a healthy record constrains it).
//
// A healthy bearing vibrates at its ball-pass rate by itself: the balls entering and leaving the
// load zone change the bearing's stiffness (varying compliance). With a clearance of several µm
// and only the rotor's weight, one or two balls carry the load and hand it on abruptly, so the
// simulated healthy bearing shows an impulsive BPFO train: with the CWRU calibration's path,
// an envelope line of 7–9 over its background at 3–10 µm, where the healthy record shows none
// (1.8), and a mean frequency 27–32 % low (the grid `diagctl calibrate-clearance` prints).
// Near zero clearance (a mounted bearing's interference fit takes up most of the unmounted
// 5–20 µm) the load spreads over the lower half of the balls and the hand-over is smooth. So
// the healthy record's indices and envelope lines do constrain the operating clearance.
//
// The fit simulates `seeds` healthy rows at each healthy recording's speed for each candidate
// clearance, with the base calibration's transfer path and background (the rows a database
// built with the result would hold), and scores the mean over recordings of
// Σ_k SoftL1(ln real_k − ln sim_k) over kClearanceFitFeatures; the candidate of lowest score is
// the answer. A grid, not a local search: the score is a step (a line appears or not), and the
// grid's table is the evidence a reader checks. Each score carries its standard error over the
// simulated rows (a bootstrap of the seeds), and the summary names the candidates that score
// within one standard error of the best: those the record cannot tell from the answer.
//
// An axial preload (a motor's wave spring) can be scanned beside the clearance: above a few
// newtons every ball stays loaded, the abrupt hand-over is gone whatever the clearance, and the
// healthy record can tell a preloaded bearing from an unpreloaded one (docs/calibration.md, "A
// wave spring's preload"). The grid is then every clearance at every preload.
#ifndef BEARINGDX_ENGINE_BUILD_CLEARANCE_FIT_H_
#define BEARINGDX_ENGINE_BUILD_CLEARANCE_FIT_H_

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/build/reference_rows.h"
#include "engine/core/bearing.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"

namespace bdx {

// Compared features (FeatureVector indices): impulse and margin factor, mean frequency,
// spectral kurtosis, RMS ratio, and the BPFO, BPFI and 2×BSF lines. Not the spectral skewness,
// whose sign a healthy row may not share, nor the BPFI sidebands (a BPFI line's neighbours).
inline constexpr std::array<int, 8> kClearanceFitFeatures = {0, 1, 2, 4, 5, 6, 7, 9};

struct ClearanceFitOptions {
  // Candidate diametral operating clearances, µm, each in (0, 500]; ascending, distinct.
  std::vector<double> clearances_um = {0.5, 1, 1.5, 2, 2.5, 3, 4, 6, 10, 15, 20};
  // Candidate axial preloads, N, each in [0, 10000]; ascending, distinct. Empty: the base
  // calibration's preload only (the clearance alone is fitted).
  std::vector<double> preloads_n;
  // Simulated healthy rows per recording and candidate (seeds 1..seeds), each duration_s long
  // at sample_rate_hz (the database's rate).
  int seeds = 16;
  double duration_s = 1;
  double sample_rate_hz = 12000;
  // Resamples of the seeds (with replacement) for each score's standard error; 0: not
  // estimated. Deterministic (a fixed generator).
  int bootstrap_resamples = 200;
  // A feature that is not positive and finite on either side counts as this |ln ratio|.
  double missing_feature_log_ratio = 3;
  int threads = 2;  // simulations in parallel
  // Called after each candidate: its index, clearance (µm), axial preload (N) and score.
  std::function<void(int candidate, double clearance_um, double preload_n, double score)> progress;
  bool IsValid(std::string* error) const;
};

struct ClearanceFitSummary {
  // Per candidate (every clearance at each preload, the preloads outer): its clearance, µm, and
  // axial preload, N.
  std::vector<double> clearances_um;
  std::vector<double> preloads_n;
  bool preload_fitted = false;  // preloads were scanned (else each is the base's)
  std::vector<double> score;    // per candidate: mean over recordings of Σ SoftL1
  // Per candidate: the score's bootstrap standard error over the seeds (NaN: not estimated).
  std::vector<double> score_se;
  // Per candidate and recording: the simulated medians.
  std::vector<std::vector<FeatureVector>> sim;
  std::vector<std::string> recordings;  // names
  std::vector<FeatureVector> real;      // per recording, its medians
  double start_clearance_um = 0;        // the base calibration's, µm
  double start_preload_n = 0;           // the base calibration's axial preload, N
  int chosen = 0;                       // the answer's index: the lowest score
  // The answer, µm and N (NaN without candidates).
  double clearance_um() const {
    return chosen < static_cast<int>(clearances_um.size()) ? clearances_um[chosen] : NAN;
  }
  double preload_n() const {
    return chosen < static_cast<int>(preloads_n.size()) ? preloads_n[chosen] : NAN;
  }
  // Candidate c scores within one standard error (the best's) of the best: the record does
  // not tell it from the answer. False where the error was not estimated, except the best.
  bool WithinOneSe(int c) const;
  std::string BriefReport() const;  // one line, and the span the record cannot tell apart
  std::string FullReport() const;   // the grid: score and ln(real/sim) per feature
};

// Fits the clearance for `bearing` to `healthy` (location kNone, real = the per-feature medians
// of each recording, shaft_speed_rpm its speed) on top of `base_calibration_json` (a healthy
// calibration; "" = the default model and noiseless rows). Deterministic.
// InvalidArgument for invalid options, no recording, or a recording with a fault location.
Status FitClearanceToHealthyRecordings(const BearingGeometry& bearing,
                                       const std::string& base_calibration_json,
                                       const std::vector<ReferenceFault>& healthy,
                                       const ClearanceFitOptions& options,
                                       ClearanceFitSummary* out);

// `base_calibration_json` with "simulator"."diametral_clearance_um" (and, when the preload was
// scanned, "axial_preload_n") set to the fit and a "clearance_fit" object (the recordings,
// candidates and scores); its kind and "fitted_on" (a healthy recording) are kept.
Status ClearanceFitJson(const std::string& base_calibration_json,
                        const ClearanceFitSummary& summary, std::string* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_CLEARANCE_FIT_H_
