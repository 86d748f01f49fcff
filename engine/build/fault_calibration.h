// Reference-fault calibration (issue 12 item 5), reported as FITTED ON FAULTS: a healthy record
// constrains the transfer path and the background (engine/sim/calibration.h) but not how hard
// a pit strikes on this machine — how many balls carry the load as a pit passes, how the
// lubricant film softens each impact, how regularly the cage turns. When a user has labelled
// fault recordings of the machine, this fits those machine-wide parameters to them:
//
//   machine_radial_load_n   static radial load beyond the rotor weight, N (the load zone)
//   diametral_clearance_um  operating clearance, µm (the load zone)
//   contact_damping_n_s_m   lubricant-film damping in each Hertz contact, N·s/m (impact)
//   cage_slip_jitter        RMS relative cage-speed jitter (how periodic the impacts are)
//   support_stiffness_factor  × the base's housing support stiffness, radial and tangential
//                           together (which resonance carries the impacts to the sensor)
//   background_gain         × the base's background RMS (the damaged bearing's own floor)
//
// The healthy record cannot place the support: 95 % of a healthy row's power is the fitted
// background, and the rows agree with the record's band shares whatever the support, while a
// simulated pit puts its power where the support puts the ring's resonance (README, "The
// band"). An impact excites the structure broadband, so a fault recording's band shares do
// show it: with the support free they enter the objective beside the features.
//
// Nor can it show the floor under a damaged bearing's impacts: the healthy record gives every
// row its own background, while a damaged bearing adds broadband noise of its own (the pit's
// edges, debris, a rougher race; in CWRU each fault is also a separately mounted bearing), and
// the impulse factor and the race lines read the impacts against that floor. The gain scales
// the background's RMS and keeps its colour.
//
// One set for every recording: never a per-file constant. The objective is the mean over the
// recordings of Σ_k ρ(ln real_k − ln sim_k), ρ(l) = 2(√(1 + l²) − 1) (soft L1: a recording
// without any signature does not dominate), over the compared features (impulse and margin
// factor, mean frequency, spectral kurtosis, RMS ratio, and the recording's own race line in
// the envelope) and, when the support is fitted and a reference has them, the shares of its raw
// signal's power in the five structural bands (each floored at kFaultFitBandShareFloor), sim the
// per-feature median over `seeds` rows simulated at the recording's location, width, depth and
// speed with the base calibration's transfer path and background: the rows a database built with
// the result would hold. NLopt DIRECT-L over the box, then BOBYQA from its best point.
#ifndef BEARINGDX_ENGINE_BUILD_FAULT_CALIBRATION_H_
#define BEARINGDX_ENGINE_BUILD_FAULT_CALIBRATION_H_

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/build/reference_rows.h"
#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"

namespace bdx {

// The fitted machine-wide parameters.
struct FaultFitParameters {
  double machine_radial_load_n = 0;     // N
  double diametral_clearance_um = 10;   // µm
  double contact_damping_n_s_m = 20;    // N·s/m
  double cage_slip_jitter = 0;          // relative RMS
  double support_stiffness_factor = 1;  // × the base's support stiffness (radial, tangential)
  double background_gain = 1;           // × the base's background RMS (its colour kept)
  double axial_preload_n = 0;           // N: a wave spring's (SimulatorOptions::axial_preload_n)
};

// Band shares below this (a fraction of the power) count as this in the fit's log ratios: a
// band that holds almost nothing on both sides says nothing about the resonance.
inline constexpr double kFaultFitBandShareFloor = 0.01;

// The compared features (indices into FeatureVector) are kFaultFitIndexFeatures plus the
// race line of the recording's location.
inline constexpr std::array<int, 5> kFaultFitIndexFeatures = {0, 1, 2, 4, 5};
// The envelope feature (FeatureVector index) of a location's own line: BPFO, BPFI or 2×BSF.
int RaceLineFeature(Location location);

struct FaultCalibrationOptions {
  // Search box (the start is the base calibration's value, or the default model's).
  double max_machine_radial_load_n = 2000;  // N; searched on ln(10 N + load)
  double min_clearance_um = 0.5;            // µm
  double max_clearance_um = 25;             // µm
  // N·s/m, searched on its log: 1/4 to 10× the lubricant film's default 20. Above ≈ 225 the
  // explicit contact damping shortens the integration step (bearing_model.cc: Δt ≤ m_b / 2c),
  // so a box to 2000 would make such evaluations up to 9× slower; and on 2 references it trades
  // against the load (400 N / 120 N·s/m and 931 N / 986 N·s/m give the same features).
  double min_contact_damping_n_s_m = 5;
  double max_contact_damping_n_s_m = 200;
  double max_cage_slip_jitter = 0.03;  // real bearings slip 1–2 %
  // The support factor is searched on its log over [1 / range, range]; 1 holds the base's (the
  // default). The band shares enter the objective only when the support is free: they are what
  // identifies it. Left out by default because on left-out CWRU faults (README, "Reference-fault
  // calibration") range 30 brings the rows' band shares to the recordings' (overlap 0.23 →
  // 0.84) but widens the impulse-factor gap and loses the range codes.
  double support_stiffness_range = 1;
  // The background gain is searched on its log over [1, max_background_gain]: damage adds noise
  // to the healthy floor, it does not take any away. 1 holds the base's (the default).
  double max_background_gain = 1;
  // The axial preload is searched on ln(10 N + preload) over [0, max_axial_preload_n] N: a
  // motor's wave spring loads every ball, which widens the load zone that the rotor's weight
  // alone leaves to one or two balls. 0 holds the base's (the default).
  double max_axial_preload_n = 0;
  // Simulated rows per recording (seeds 1..seeds) and their length, s, at sample_rate_hz,
  // the database's rate.
  int seeds = 2;
  double duration_s = 1;
  double sample_rate_hz = 12000;
  // Evaluations of the global stage (DIRECT-L); the local stage (BOBYQA) then runs until its
  // step is below local_xtol in every normalised parameter (the box mapped to [0, 1]) or
  // local_max_evaluations.
  int global_evaluations = 60;
  int local_max_evaluations = 80;
  double local_xtol = 2e-3;
  // A feature that is not positive and finite on either side counts as this |ln ratio|.
  double missing_feature_log_ratio = 3;
  int threads = 2;  // simulations in parallel
  // Called after each evaluation: its number (1-based) and objective, and the best so far.
  std::function<void(int evaluation, double objective, double best)> progress;
  bool IsValid(std::string* error) const;
};

// One recording's fit: ln(real/sim) per compared feature, before and after.
struct ReferenceFaultFit {
  std::string name;
  std::vector<int> features;       // FeatureVector indices compared
  std::vector<double> log_start;   // ln(real/sim) per feature at the start
  std::vector<double> log_fitted;  // the same at the fitted parameters
  FeatureVector sim_start{};       // simulated medians, start
  FeatureVector sim_fitted{};      // simulated medians, fitted
  // BandOverlap of the recording's band shares with the simulated ones (NaN without them).
  double band_overlap_start = std::nan("");
  double band_overlap_fitted = std::nan("");
};

struct FaultCalibrationSummary {
  FaultFitParameters start;
  FaultFitParameters fitted;
  // The base calibration's housing support, N/m (the factor's unit).
  double base_support_radial_n_m = 0;
  double base_support_tangential_n_m = 0;
  double base_noise_g_rms = 0;  // the base calibration's background, g RMS (the gain's unit)
  double objective_start = 0;   // mean over recordings of Σ ρ(ln real/sim)
  double objective = 0;
  int evaluations = 0;
  int global_evaluations = 0;
  int local_evaluations = 0;
  bool local_converged = false;  // stopped on its tolerance, not the cap
  std::vector<ReferenceFaultFit> recordings;
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // parameters and per-recording, per-feature ln ratios
};

// Fits the parameters above for `bearing` to `references`, starting from the transfer path,
// background and model options of `base_calibration_json` (a healthy calibration, whose
// noise_g_rms and AR colouring give each row its background; "" = the default model and
// noiseless rows). Every
// simulation is deterministic (seeds 1..options.seeds), so the objective is too.
// InvalidArgument for invalid options, no references, or a reference without a fault.
Status CalibrateOnReferenceFaults(const BearingGeometry& bearing,
                                  const std::string& base_calibration_json,
                                  const std::vector<ReferenceFault>& references,
                                  const FaultCalibrationOptions& options,
                                  FaultCalibrationSummary* out);

// `base_calibration_json` extended with the fit: its "simulator" object gets the four
// parameters (and the support when it moved), "noise_g_rms" is scaled by the background gain
// when that moved, "kind" becomes bdx_calibration/3, "fitted_on" says "healthy recording +
// reference faults" and "reference_faults" names the recordings and the objective.
Status FaultCalibrationJson(const std::string& base_calibration_json,
                            const FaultCalibrationSummary& summary,
                            const std::vector<ReferenceFault>& references, std::string* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_FAULT_CALIBRATION_H_
