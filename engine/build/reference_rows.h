// The rows a database built with a calibration would hold at a recording's condition, reduced to
// per-feature medians: what the calibrations that compare the model with recordings
// (fault_calibration.h on labelled faults, clearance_fit.h on healthy records) evaluate again
// and again with different model options.
#ifndef BEARINGDX_ENGINE_BUILD_REFERENCE_ROWS_H_
#define BEARINGDX_ENGINE_BUILD_REFERENCE_ROWS_H_

#include <memory>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"
#include "engine/dsp/band_power.h"
#include "engine/dsp/features.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

// A recording of the machine, reduced to the per-feature median over its windows (the row
// layout of signature.h), with the condition its rows are simulated at.
struct ReferenceFault {
  std::string name;                          // the recording, for reports
  Location location = Location::kInnerRace;  // kNone: a healthy recording (a healthy row)
  double width_mm = 0;                       // l, along the rolling direction, mm
  double depth_mm = 0;                       // h, mm
  double shaft_speed_rpm = 0;                // rev/min
  double angle_deg = 0;  // outer: the pit's position from the load centre (DefectSpec)
  FeatureVector real{};  // per-feature median over its windows
  // Per-band median over its windows of the raw signal's structural band shares
  // (engine/dsp/band_power.h); NaN where not known.
  BandShares real_bands = NanBandShares();
};

// A short name of a FeatureVector entry for reports ("impulse", ..., "2xBSF"); "?" outside.
const char* RowFeatureShortName(int k);
// ln(real/sim), or `missing` where either side is not positive and finite.
double LogRatioOrMissing(double real, double sim, double missing);
// Soft L1 of a log ratio, 2(√(1 + l²) − 1): quadratic near 0, linear far out, so that a
// recording the model cannot describe does not dominate a fit.
double SoftL1(double log_ratio);

// What ReferenceRowSimulator::Medians simulates beyond `options`, and what else it measures on the
// same rows.
struct ReferenceMedianExtras {
  // Per reference, the per-band median of the raw record's structural band shares
  // (engine/dsp/band_power.h); null: not measured.
  std::vector<BandShares>* band_shares = nullptr;
  // Per reference, the median of the raw record's floor level (engine/dsp/floor_level.h),
  // g; null: not measured.
  std::vector<double>* floor_g = nullptr;
  // Per reference, the median of the raw record's RMS (its mean removed), g: the level of the
  // whole record, impacts and background; null: not measured.
  std::vector<double>* rms_g = nullptr;
  // Every simulated row's features, reference-major (row r·seeds + s is reference r, seed
  // s + 1): what a caller resamples for the medians' uncertainty; null: not kept.
  std::vector<FeatureVector>* rows = nullptr;
  // × the base's background RMS (its colour kept).
  double background_gain = 1;
};

// Simulates rows with a base calibration's background and, per call, any model options.
// Not thread-safe: one per fit (it runs its own threads).
class ReferenceRowSimulator {
 public:
  // Reads the model options, background level and colour (at sample_rate_hz) of
  // `base_calibration_json` ("" or "{}": the default model, noiseless rows). Each call to
  // Medians simulates `seeds` rows (seeds 1..seeds) of duration_s per reference on `threads`
  // threads. InvalidArgument for a calibration that does not parse.
  static Status Create(const BearingGeometry& bearing, const std::string& base_calibration_json,
                       int seeds, double duration_s, double sample_rate_hz, int threads,
                       std::unique_ptr<ReferenceRowSimulator>* out);

  // The base calibration's model options (the start of a fit).
  const SimulatorOptions& base_options() const { return base_; }

  // For each reference, the per-feature median over its `seeds` rows simulated with `options`
  // at its location (none: a healthy row), width, depth, position and speed. Deterministic.
  Status Medians(const SimulatorOptions& options, const std::vector<ReferenceFault>& references,
                 std::vector<FeatureVector>* medians, const ReferenceMedianExtras& extras = {});
  // The base calibration's background, g RMS (0: noiseless rows).
  double noise_g_rms() const { return noise_g_rms_; }
  int seeds() const { return seeds_; }  // rows per reference and call

 private:
  ReferenceRowSimulator() = default;

  BearingGeometry bearing_;
  SimulatorOptions base_;
  double noise_g_rms_ = 0;        // background, g RMS
  std::vector<double> noise_ar_;  // its AR colouring at sample_rate_hz_; empty: white
  int seeds_ = 1;
  double duration_s_ = 1;          // s
  double sample_rate_hz_ = 12000;  // Hz
  // One feature chain per thread, built once: buffers and FFT plans are not rebuilt per row.
  std::vector<std::unique_ptr<FeatureExtractor>> extractors_;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_REFERENCE_ROWS_H_
