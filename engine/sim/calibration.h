// Calibration of the model on a measured healthy recording (paper §3.3), two parts:
//
// 1. The transfer path. The healthy spectrum constrains the path that every impact travels:
//    (and bounds the model's own healthy vibration, which may not exceed it; see
//    CalibrationOptions::own_excess_weight)
//    the housing's resonances and damping and the sensor mount. The model's path from a radial
//    force on the outer raceway at the load centre to the sensor, |H(f)| (BearingModel::
//    ContactToSensorResponse, times the anti-alias filter), is fitted in shape to the measured
//    amplitude spectrum (or its continuous part, without discrete tones that no broadband
//    contact excitation makes: CalibrationOptions::tone_window_hz), taking the machine's
//    broadband background as the excitation. The objective is the J-divergence of paper eq. 15 at
//    the best scale factor (the excitation's level is not a model parameter): a global stage (NLopt
//    DIRECT-L) then a local one (BOBYQA) to a tolerance, over log α_R, log β_R, log support
//    stiffness (radial and tangential), log sensor-mount frequency and damping ratio, and
//    optionally the housing ring's outer radius (CalibrationOptions::fits_housing).
// 2. The background. The machine's healthy vibration that the model does not carry is an AR
//    model (background.h) of the recording's power spectrum less that of the fitted model's
//    own healthy record, so that model + background has the recording's spectrum.
//
// Radial load and clearance do not enter the linear path; the healthy model's own vibration is
// ≈ 1 % of the recording's power, so they are left at their defaults.
#ifndef BEARINGDX_ENGINE_SIM_CALIBRATION_H_
#define BEARINGDX_ENGINE_SIM_CALIBRATION_H_

#include <vector>

#include "engine/core/status.h"
#include "engine/sim/background.h"
#include "engine/sim/simulate.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

// J(y₁, y₂) = 1/(2m) Σ_j (Q₁ⱼ/Q₂ⱼ + Q₂ⱼ/Q₁ⱼ − 2) over m lines (paper eq. 15); both spectra
// must have the same length and positive lines (see BandSpectrum's floor).
double JDivergence(const std::vector<double>& q1, const std::vector<double>& q2);
// min over c > 0 of J(c·q1, q2), with c = √(Σ q₂/q₁ / Σ q₁/q₂) in closed form: the distance of
// the spectra's shapes. *scale (optional) receives c.
double ScaledJDivergence(const std::vector<double>& q1, const std::vector<double>& q2,
                         double* scale = nullptr);

struct CalibrationOptions {
  // Band compared, Hz: below it the recording holds shaft/electrical lines the model does
  // not carry; 5.5 kHz keeps under a 12 kHz recording's anti-alias edge.
  double min_hz = 500;
  double max_hz = 5500;
  int segment = 1024;  // Welch segment (power of two), samples; Hann, 50 % overlap
  // Lines below floor_fraction × the largest line are raised to it (zero-line guard).
  double floor_fraction = 1e-4;
  // > 0: the path is fitted to the recording's continuous spectrum, each line replaced by the
  // median of the lines within ±tone_window_hz / 2, Hz. A discrete tone (the supply's
  // harmonics, the shaft's, a fan's) is not the structure's response to the contacts'
  // broadband excitation, yet a shape fit chases it: in the CWRU healthy record three tones at
  // 4.14-4.38 kHz, 120 Hz apart (twice the 60 Hz supply), carry 72 % of the band's power.
  // 300 Hz is wider than such a cluster and narrower than a structural resonance with ζ ≥ 5 %
  // at 3 kHz. The background (part 2) keeps the raw spectrum, tones and all. 0 (the default,
  // that of the shipped calibration): the raw lines. docs/calibration.md, "The healthy
  // record's tones", gives what the continuous target changes.
  double tone_window_hz = 0;
  // Simulated healthy record for the model's own RMS and spectrum (the background's
  // residual), s.
  double record_s = 2;
  // Simulated healthy row (model + background) on which the result's row J figures are taken,
  // s; longer gives a steadier Welch estimate. 0 skips them.
  double row_s = 5;
  // Evaluations of the global (DIRECT-L) stage; the local (BOBYQA) stage then runs until a
  // step changes every log parameter by less than local_xtol or J by less than local_ftol
  // (relative), or local_max_evaluations.
  int global_evaluations = 1500;
  int local_max_evaluations = 1500;
  double local_xtol = 1e-5;
  double local_ftol = 1e-9;
  // Search box, factors either side of the start for the damping and support stiffness; the
  // mount's frequency in [mount_min_hz, mount_max_hz] and ζ in [mount_min_zeta, mount_max_zeta].
  // A prior, not a fit: magnetic-base and adhesive accelerometer mounts resonate at 2–7 kHz or
  // above (stud mounts far above the band). Without it the healthy spectrum's downward tilt is
  // matched by a 550 Hz "mount" acting as a low-pass, which strips the impacts of their
  // high-frequency content (docs/calibration.md, "Calibration v2").
  // The Rayleigh damping's box is damping_factor either side of the start (a prior as well: the
  // start's ζ ≈ 1–2 % at 3 kHz times 10 covers bolted steel housings' 1–10 %; with 100 the fit
  // reaches ζ > 0.5, a dashpot rather than a structure).
  double factor = 100;
  double damping_factor = 10;
  double mount_min_hz = 2000;
  double mount_max_hz = 6000;
  double mount_min_zeta = 0.005;
  double mount_max_zeta = 0.5;
  // Both > 0: the housing ring's outer radius (SimulatorOptions::housing_outer_radius_mm) is
  // fitted as well, within [housing_min_outer_radius_mm, housing_max_outer_radius_mm] mm. Its
  // wall sets the ring's flexural (ovalling) modes: with the assumed 36 mm they lie above
  // 9 kHz and the ring is rigid in band, so that the path reads only the projection of each
  // contact force on the sensor's direction; a thinner wall brings them into band. The lower
  // bound must exceed the outer raceway's radius. 0 (the default): kept at the start's.
  double housing_min_outer_radius_mm = 0;
  double housing_max_outer_radius_mm = 0;
  bool fits_housing() const {
    return housing_min_outer_radius_mm > 0 && housing_max_outer_radius_mm > 0;
  }
  // The fitted model's own healthy vibration (noise-free, own_record_s of it) may not exceed
  // the recording's spectrum: the objective adds own_excess_weight × the mean over the lines
  // of max(0, ln(own / recording)) (nepers). 0 switches the bound off (and the simulations).
  double own_excess_weight = 1;
  double own_record_s = 0.25;
  // The AR background model. Order up to 256 on a 4096-sample (0.34 s, 2.9 Hz) Welch segment
  // keeps the record's narrow lines (a simulated healthy row's J to the record: 0.033, against
  // 0.117 with order 64 on 1024 samples), at 256 multiply-adds a sample.
  BackgroundFitOptions background{/*min_order=*/8, /*max_order=*/256};
  // Welch segment of the background's residual spectrum, samples (power of two ≥ 2 × its max
  // order); the model's own record (record_s) must hold at least one.
  int background_segment = 4096;
  bool IsValid(std::string* error) const;
};

// Amplitude spectrum (√ Welch PSD) of x at fs, lines in [min_hz, max_hz].
Status BandSpectrum(const std::vector<double>& x, double fs, const CalibrationOptions& options,
                    std::vector<double>* lines);
// The model's transfer path |H(f)| · |anti-alias filter| at the lines of BandSpectrum, g/N
// (the load-centre contact to the sensor; see the file comment).
Status TransferPathSpectrum(const SimulationRequest& request, const SimulatorOptions& options,
                            const CalibrationOptions& calibration, std::vector<double>* lines);

// The fit in one band of the compared range.
struct BandFit {
  double lo_hz = 0, hi_hz = 0;
  double measured_db = 0;    // mean power of the recording's lines, dB re 1 g²
  double continuous_db = 0;  // the same of its continuous part, the path's target
  double path_start_db = 0;  // of the scaled transfer path, start parameters
  double path_db = 0;        // of the scaled transfer path, fitted parameters
  double row_db = 0;         // of the calibrated healthy row (model + background)
  double j_path_start = 0;   // J of the path's shape over this band's lines, start
  double j_path = 0;         // the same, fitted
};

struct CalibrationResult {
  SimulatorOptions options;       // start with the fitted path parameters
  double j_divergence_start = 0;  // transfer-path J (ScaledJDivergence) at the start
  double j_divergence = 0;        // the same, fitted
  // Mean excess of the model's own healthy spectrum over the recording's, nepers (see
  // CalibrationOptions::own_excess_weight), at the start and fitted; the objective minimised
  // is j_divergence + own_excess_weight × own_excess.
  double own_excess_start = 0;
  double own_excess = 0;
  int global_evaluations = 0;  // evaluations of each stage
  int local_evaluations = 0;
  int evaluations = 0;           // both
  bool local_converged = false;  // the local stage stopped on its tolerance, not its cap
  // The search found no point better than `start` (a small budget): `start` is returned, and
  // the J and excess figures are its own.
  bool kept_start = false;
  double measured_rms_g = 0;   // RMS of the measured recording, g
  double simulated_rms_g = 0;  // RMS of the fitted model's healthy record (no noise), g
  // The background, g RMS: the recording's power spectrum less the fitted model's, band by
  // band (FitResidualBackgroundAr); ≈ √(measured² − simulated²) where the model nowhere
  // exceeds the recording.
  double noise_g_rms = 0;
  std::vector<double> background_ar;  // its AR colouring at the request's rate
  // J of a simulated healthy row against the recording (row_s > 0): the start parameters with
  // white noise (the uncalibrated model), the fitted ones with white noise (the model before the
  // coloured background) and with the coloured background (what the database rows get).
  double j_row_start_white = 0;
  double j_row_white = 0;
  double j_row = 0;
  std::vector<BandFit> bands;  // 500–1000, 1000–2000, 2000–3000, 3000–4000, 4000–max Hz
};

// request: the healthy recording's conditions (bearing, speed, load; defects must be empty;
// its sample_rate_hz must equal the recording's). Fits the transfer path from `start`, then
// the background (see the file comment).
Status CalibrateToHealthyRecording(const SimulationRequest& request,
                                   const std::vector<double>& measured_g,
                                   const SimulatorOptions& start, const CalibrationOptions& options,
                                   CalibrationResult* out);

// The path's target from a recording's BandSpectrum lines at fs: their running median over
// options.tone_window_hz (the lines themselves when that is under two lines).
std::vector<double> ContinuousSpectrum(const std::vector<double>& lines, double fs,
                                       const CalibrationOptions& options);

// Part 1 alone, against given target lines (BandSpectrum of a recording, or its
// ContinuousSpectrum): fills options, the J figures and the evaluation counts of *out.
Status FitTransferPath(const SimulationRequest& request, const std::vector<double>& target,
                       const SimulatorOptions& start, const CalibrationOptions& options,
                       CalibrationResult* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_CALIBRATION_H_
