// The arithmetic of `diagctl fidelity` (DESIGN §3): real recordings' features beside those of
// the database rows at the same location, width and speed, their ratios, and per-class
// summaries. Pure: no files, no signal processing (client/fidelity_command.cc does those).
#ifndef BEARINGDX_CLIENT_FIDELITY_H_
#define BEARINGDX_CLIENT_FIDELITY_H_

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "engine/core/location.h"
#include "engine/core/status.h"
#include "engine/dsp/band_power.h"
#include "engine/dsp/stats.h"  // FiniteMedian
#include "engine/match/matcher.h"
#include "engine/store/build.h"

namespace bdx {

// The compared features: the six indices, then the BPFO, BPFI, BPFI-sideband and 2×BSF
// envelope ratios. These are the first ten entries of a row's FeatureVector (build.h).
inline constexpr int kFidelityFeatureCount = 10;
inline constexpr int kFidelityIndexCount = 6;  // the first six are the indices
using FidelityVector = std::array<double, kFidelityFeatureCount>;
// JSON key stems, e.g. "impulse_factor" -> impulse_factor_real / _sim / _ratio.
extern const std::array<const char*, kFidelityFeatureCount> kFidelityFeatureNames;

// The target for each index: median |log(real/sim)| <= log 1.5 over fault recordings.
inline constexpr double kFidelityIndexTargetRatio = 1.5;

// The ten compared features of a full feature vector (indices then envelope).
FidelityVector FidelityFeatures(const double* row);

// Per-feature FiniteMedian over `vectors` (all NaN when empty).
FidelityVector FeatureMedians(const std::vector<FidelityVector>& vectors);

// The database rows a recording is compared with.
struct SimulatedReference {
  FidelityVector median{};    // per-feature median over the chosen rows
  double condition_rpm = 0;   // shaft speed of the condition used, rev/min
  double condition_load = 0;  // its radial load, N
  int rows = 0;               // rows the median is over (<= k)
  double width_min_mm = 0;    // narrowest width among them, mm
  double width_max_mm = 0;    // widest width among them, mm
};

// Of `conditions`, the one whose rpm is nearest `rpm` (the first on a tie); of its rows at
// `location` (kNone: the healthy rows) and, for an outer recording of a build with outer pits at
// several positions, at the position nearest `outer_angle_deg` (degrees from the load centre,
// around the circle), the `k` whose width is nearest `width_mm` (earlier rows first on a tie);
// their per-feature median. NotFound when that condition has no row at `location`;
// InvalidArgument when `conditions` is empty or k < 1.
Status FindSimulatedReference(const std::vector<ConditionRows>& conditions, Location location,
                              double width_mm, double outer_angle_deg, double rpm, int k,
                              SimulatedReference* out);

// One recording's comparison.
struct FidelityRecord {
  std::string file;
  Location location = Location::kNone;  // the manifest's class
  double width_mm = 0;                  // the manifest's fault width, mm (0 for normal)
  double rpm = 0;                       // shaft speed used, rev/min
  int windows = 0;                      // windows whose features went into `real`
  int failed_windows = 0;               // windows the feature chain rejected
  FidelityVector real{};                // per-feature median over the windows
  SimulatedReference sim;
  FidelityVector ratio{};  // real / sim (NaN when sim is 0 or either is not finite)
  // |ln(real / sim)|: +inf when real and sim differ in sign (or one is 0), NaN when either is
  // not finite.
  FidelityVector abs_log_ratio{};
  // Where the raw signal's power lies (engine/dsp/band_power.h): the median share per
  // structural band over the recording's windows, and over records simulated with the build's
  // calibration at its location, width, depth, position and speed (the rows' own model,
  // background included); their BandOverlap. NaN when not computed.
  BandShares band_real = NanBandShares();
  BandShares band_sim = NanBandShares();
  double band_overlap = std::nan("");
  // The floor under the impacts (engine/dsp/floor_level.h: the 20th percentile of the 1-ms
  // RMS), g: the median over the windows (at the analysis rate) and over the same simulated
  // records, and real / sim. NaN when not computed.
  double floor_real_g = std::nan("");
  double floor_sim_g = std::nan("");
  double floor_ratio = std::nan("");
  // The level of the whole signal, impacts and background: the RMS (mean removed), g, median
  // over the windows (at the analysis rate) and over the same simulated records, and real /
  // sim. The chain's features are scale-free; this says how loud the model's pits are. NaN
  // when not computed.
  double rms_real_g = std::nan("");
  double rms_sim_g = std::nan("");
  double level_ratio = std::nan("");
  // Median over the windows of the fit ratio at the recording's own location (engine/match
  // matcher.h step 4d, indices and envelope): its nearest row of that location over the model's
  // own scatter; 1 or less, the model describes the recording. NaN when not computed.
  double fit_ratio = std::nan("");
};

// The median over `windows` (full feature vectors, row layout) of the fit ratio at `location`
// that `matcher` gives each at `rpm` (indices and envelope, detection off: every location is
// searched); NaN when no window gives one.
double MedianFitRatioAt(const Matcher& matcher, Location location, double rpm,
                        const std::vector<FeatureVector>& windows);

// Fills record->ratio and record->abs_log_ratio from real and sim.median.
void ComputeRatios(FidelityRecord* record);

// Per-class (or all-fault) summary of the recordings' ratios.
struct FidelitySummary {
  std::string name;  // "normal", "inner", "outer", "ball" or "all_faults"
  int recordings = 0;
  FidelityVector median_ratio{};  // median over recordings of real/sim
  // Median over recordings of |ln(real/sim)|, a recording whose real and simulated differ in
  // sign counting as +infinity (inf when they differ in at least half).
  FidelityVector median_abs_log_ratio{};
  std::array<int, kFidelityFeatureCount> sign_differs{};  // recordings whose signs differ
  BandShares median_band_real = NanBandShares();          // per band, median over recordings
  BandShares median_band_sim = NanBandShares();
  double median_band_overlap = std::nan("");  // median over recordings of band_overlap
  double median_fit_ratio = std::nan("");     // median over recordings of fit_ratio
  double median_floor_ratio = std::nan("");   // median over recordings of floor_ratio
  double median_level_ratio = std::nan("");   // median over recordings of level_ratio
};

// "normal" for kNone, else LocationToString.
std::string FidelityClassName(Location location);

// One summary per class present, in the order normal, inner, outer, ball; then one named
// "all_faults" over every fault recording (when there is any).
std::vector<FidelitySummary> Summarise(const std::vector<FidelityRecord>& records);

// True when every index's median |log ratio| of `all_faults` is <= ln 1.5.
bool IndicesWithinTarget(const FidelitySummary& all_faults);

// One JSON object (no newline), "type": "recording" / "summary"; keys in fidelity.cc.
std::string RecordJson(const FidelityRecord& record);
std::string SummaryJson(const FidelitySummary& summary);

// The readable report: a block per recording (real, sim, ratio per feature) and the summary
// tables.
std::string FidelityText(const std::vector<FidelityRecord>& records,
                         const std::vector<FidelitySummary>& summaries);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_FIDELITY_H_
