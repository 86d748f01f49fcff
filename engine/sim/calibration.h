// Calibration of the model's transmission path on a measured healthy recording (paper
// §3.3): the Rayleigh damping (α_R, β_R) and the housing support stiffness are tuned so
// that the simulated healthy spectrum is closest to the measured one by the J-divergence
// of paper eq. 15.
#ifndef BEARINGDX_ENGINE_SIM_CALIBRATION_H_
#define BEARINGDX_ENGINE_SIM_CALIBRATION_H_

#include <vector>

#include "engine/core/status.h"
#include "engine/sim/simulate.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

// J(y₁, y₂) = 1/(2m) Σ_j (Q₁ⱼ/Q₂ⱼ + Q₂ⱼ/Q₁ⱼ − 2) over m lines (paper eq. 15); both spectra
// must have the same length and positive lines (see BandSpectrum's floor).
double JDivergence(const std::vector<double>& q1, const std::vector<double>& q2);

struct CalibrationOptions {
  // Band compared, Hz: below it the recording holds shaft/electrical lines the model does
  // not carry; 5.5 kHz keeps under a 12 kHz recording's anti-alias edge.
  double min_hz = 500;
  double max_hz = 5500;
  int segment = 1024;  // Welch segment (power of two), samples; Hann, 50 % overlap
  // Lines below floor_fraction × the largest line are raised to it (zero-line guard).
  double floor_fraction = 1e-4;
  double record_s = 0.5;     // simulated record per evaluation, s
  int max_evaluations = 60;  // simulations in the Nelder–Mead search
  bool IsValid(std::string* error) const;
};

// Amplitude spectrum (√ Welch PSD) of x at fs, lines in [min_hz, max_hz].
Status BandSpectrum(const std::vector<double>& x, double fs, const CalibrationOptions& options,
                    std::vector<double>* lines);

struct CalibrationResult {
  SimulatorOptions options;       // start with the fitted α_R, β_R and support stiffness
  double j_divergence_start = 0;  // J of the starting parameters
  double j_divergence = 0;        // J of the fitted ones
  int evaluations = 0;
  double measured_rms_g = 0;   // RMS of the measured recording, g
  double simulated_rms_g = 0;  // RMS of the fitted model's healthy record (no noise), g
  // Additive measurement noise that closes the RMS gap: √(measured² − simulated²), g RMS.
  double noise_g_rms = 0;
};

// request: the healthy recording's conditions (bearing, speed, load; defects must be empty;
// its sample_rate_hz must equal the recording's). Searches log α_R, log β_R and log of the
// support stiffness (radial and tangential scaled together) from `start` with NLopt's
// Nelder–Mead, then fits the additive noise RMS (see CalibrationResult).
Status CalibrateToHealthyRecording(const SimulationRequest& request,
                                   const std::vector<double>& measured_g,
                                   const SimulatorOptions& start, const CalibrationOptions& options,
                                   CalibrationResult* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_CALIBRATION_H_
