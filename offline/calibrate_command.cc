#include "offline/calibrate_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>

#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "engine/core/bearing.h"
#include "engine/dsp/features.h"
#include "engine/dsp/resampler.h"
#include "engine/io/file_util.h"
#include "engine/io/signal_file.h"
#include "engine/sim/axial_preload.h"
#include "engine/sim/calibration.h"
#include "engine/sim/decimator.h"

namespace bdx {
namespace {

// The model's output rate the calibration compares at: the analysis rate every window and
// database row is brought to (FeatureOptions::analysis_rate_hz), 12 kHz.
const double kModelRateHz = FeatureOptions().analysis_rate_hz;

// The recording at kModelRateHz: as it is at that rate; an integer multiple through the
// anti-alias FIR decimator (the shipped calibrations were made so, from 48 kHz); any other rate
// above it through the band-limited resampler that diagnosis uses. A rate below it lacks the top
// of the fitted bands (500-5500 Hz) and is refused.
Status ToModelRate(const Recording& rec, std::vector<double>* out) {
  const double fs = rec.sample_rate_hz;
  if (fs < kModelRateHz * (1 - 1e-9)) {
    char msg[200];
    std::snprintf(
        msg, sizeof msg,
        "its rate %g Hz is below the model's %g Hz: the fit compares bands up to 5.5 kHz, "
        "which the recording does not hold",
        fs, kModelRateHz);
    return Status::InvalidArgument(msg);
  }
  const double ratio = fs / kModelRateHz;
  const int factor = static_cast<int>(std::lround(ratio));
  if (factor == 1 && std::fabs(ratio - 1) <= 1e-9) {
    *out = rec.samples_g;
    return Status::Ok();
  }
  if (std::fabs(ratio - factor) <= 1e-9) {
    return DecimateRecord(rec.samples_g, DecimatorDesign{.factor = factor}, out);
  }
  out->assign(Resampler::OutputLength(rec.samples_g.size(), fs, kModelRateHz), 0.0);
  Resampler().Resample(rec.samples_g.data(), rec.samples_g.size(), fs, kModelRateHz, out->data());
  return Status::Ok();
}

const CommandSpec kSpec = {
    "calibrate",
    "FILE [--fs HZ] [--rpm R] [--bearing B] [--seconds S] [--global-evaluations N]\n"
    "       [--local-evaluations N] [--json] [--out FILE]",
    "Fits the simulator's transfer path (Rayleigh damping alpha_R, beta_R, housing support\n"
    "stiffness, sensor-mount resonator) so that the shape of the path from the load-zone\n"
    "contact to the sensor is closest to the HEALTHY recording's spectrum by the J-divergence\n"
    "(paper eq. 15): a global search (DIRECT-L) then a local one (BOBYQA) to convergence. Then\n"
    "fits the recording's coloured background (an AR model) and its level. FILE must be a\n"
    "healthy recording (.mat/.csv/.wav) at 12 kHz or above: an integer multiple of 12 kHz is\n"
    "decimated (anti-alias FIR) first, any other rate resampled (Kaiser-windowed sinc, as\n"
    "diagnosis does). Prints J before and after, per band, and the fit.\n"
    "Model options a healthy record cannot show are set a priori and written with the fit\n"
    "(\"a_priori\" says where each comes from): the cage's random slip, and optionally an\n"
    "axial spring preload, which loads every ball and so lets a race defect strike all round\n"
    "the shaft's turn (--axial-preload-n motor: SKF's guide for motor bearings). The pit model\n"
    "(a hole against the contact ellipse, or a slot across the groove) is written with them.",
    {{"fs", "HZ", "sample rate of FILE when it carries none (CWRU .mat: 12000 or 48000)"},
     {"rpm", "R", "shaft speed, rpm (default: from the file, e.g. CWRU X<nnn>RPM)"},
     {"bearing", "B", "bearing designation [6205-2RS]"},
     {"channel", "CH", "channel: DE|FE|BA for .mat, a column for CSV [DE]"},
     {"seconds", "S", "use at most the first S seconds of the recording [10]"},
     {"load-n", "N", "extra radial load, N [0]"},
     {"global-evaluations", "N", "evaluations of the global stage [1500]"},
     {"local-evaluations", "N", "most evaluations of the local stage [1500]"},
     {"max-evaluations", "N", "caps both stages at N (quick runs)"},
     {"record-s", "S", "simulated healthy record for the model's own RMS and spectrum, s [2]"},
     {"row-s", "S", "simulated healthy row for the row J figures, s (0: skip) [5]"},
     {"mount-hz", "LO:HI", "search range of the sensor-mount resonance, Hz [2000:6000]"},
     {"housing-radius-mm", "LO:HI",
      "also fit the housing ring's outer radius, mm (its wall sets the ring's modes) [36]"},
     {"tone-window-hz", "HZ",
      "the path is fitted to the recording's running median over HZ, which drops discrete "
      "tones (electrical, shaft) [0: the raw lines]"},
     {"ar-max-order", "P", "largest order of the background's AR model (AIC picks) [256]"},
     {"ar-segment", "N", "Welch segment of the background's spectrum, samples [4096]"},
     {"cage-slip", "R", "a-priori cage slip, RMS relative (bearings slip 1-2 %) [0.015; 0: none]"},
     {"axial-preload-n", "N",
      "a-priori axial preload, N, or motor (SKF's guide: 7.5 N per mm of bore) [0: none]"},
     {"pit-model", "M", "hole (against the contact ellipse) or slot (across the groove) [hole]"},
     {"out", "FILE", "write the calibration JSON (for db regenerate --calibration)"},
     {"json", "", "JSON output"}}};

// "LO:HI" with 0 < LO < HI into *lo, *hi; false (and nothing written) otherwise.
bool ParseRange(const std::string& text, double* lo, double* hi) {
  char* end = nullptr;
  const double l = std::strtod(text.c_str(), &end);
  const double h = (end && *end == ':') ? std::strtod(end + 1, &end) : 0;
  if (!end || *end != '\0' || !(l > 0 && h > l)) return false;
  *lo = l;
  *hi = h;
  return true;
}

}  // namespace

int RunCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                        const BearingResolver& resolve) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl calibrate: expected one FILE\n" << CommandUsage(kSpec);
    return kExitUsage;
  }
  const std::string file = a.positionals()[0];
  double fs = 0, rpm = 0, seconds = 0, load = 0, record_s = 0, row_s = 0, slip = 0, preload = 0,
         tone_window_hz = 0;
  const std::string pit_model = a.Get("pit-model", "hole");
  if (pit_model != "hole" && pit_model != "slot") {
    err << "diagctl calibrate: --pit-model must be hole or slot, got '" << pit_model << "'\n";
    return kExitUsage;
  }
  // "motor" is resolved once the bearing is known.
  const bool motor_preload = a.Get("axial-preload-n") == "motor";
  int global_evaluations = 0, local_evaluations = 0, max_evaluations = 0, ar_order = 0,
      ar_segment = 0;
  for (const Status& s :
       {a.GetDouble("fs", 0, 1000, 1e6, &fs), a.GetDouble("rpm", 0, 1, 60000, &rpm),
        a.GetDouble("seconds", 10, 0.1, 3600, &seconds), a.GetDouble("load-n", 0, 0, 1e7, &load),
        a.GetDouble("record-s", 2, 0.05, 10, &record_s), a.GetDouble("row-s", 5, 0, 60, &row_s),
        a.GetDouble("tone-window-hz", CalibrationOptions().tone_window_hz, 0, 2000,
                    &tone_window_hz),
        a.GetInt("global-evaluations", 1500, 0, 100000, &global_evaluations),
        a.GetInt("local-evaluations", 1500, 1, 100000, &local_evaluations),
        a.GetInt("max-evaluations", 100000, 1, 100000, &max_evaluations),
        a.GetInt("ar-max-order", 256, 8, 512, &ar_order),
        a.GetInt("ar-segment", 4096, 64, 65536, &ar_segment),
        a.GetDouble("cage-slip", kAPrioriCageSlip, 0, 0.2, &slip),
        motor_preload ? Status::Ok() : a.GetDouble("axial-preload-n", 0, 0, 1e5, &preload)}) {
    if (!s.ok()) {
      err << "diagctl calibrate: " << s.message() << "\n";
      return kExitUsage;
    }
  }
  ReadOptions ro;
  ro.channel = a.Get("channel", "DE");
  ro.sample_rate_hz = fs;
  Recording rec;
  if (Status s = ReadSignalFile(file, ro, &rec); !s.ok()) {
    err << "diagctl calibrate: " << s.message() << "\n";
    return kExitFailure;
  }
  if (rec.sample_rate_hz <= 0) {
    err << "diagctl calibrate: " << file << " carries no sample rate: pass --fs HZ\n";
    return kExitUsage;
  }
  if (rpm == 0) rpm = rec.shaft_speed_rpm;
  if (rpm <= 0) {
    err << "diagctl calibrate: " << file << " carries no shaft speed: pass --rpm R\n";
    return kExitUsage;
  }
  const size_t keep =
      std::min(rec.samples_g.size(), static_cast<size_t>(seconds * rec.sample_rate_hz));
  rec.samples_g.resize(keep);
  std::vector<double> measured;
  if (Status s = ToModelRate(rec, &measured); !s.ok()) {
    err << "diagctl calibrate: " << file << ": " << s.message() << "\n";
    return kExitFailure;
  }
  // The recording's mean is not vibration.
  double mean = 0;
  for (double v : measured) mean += v;
  mean /= static_cast<double>(std::max<size_t>(1, measured.size()));
  for (double& v : measured) v -= mean;

  SimulationRequest request;
  if (Status s = resolve(a.Get("bearing", kDefaultBearing), &request.bearing); !s.ok()) {
    err << "diagctl calibrate: --bearing: " << s.message() << "\n";
    return kExitUsage;
  }
  request.shaft_speed_rpm = rpm;
  request.radial_load_n = load;
  request.sample_rate_hz = kModelRateHz;
  request.duration_s = record_s;
  CalibrationOptions co;
  co.record_s = record_s;
  co.row_s = row_s;
  co.tone_window_hz = tone_window_hz;
  co.background.max_order = ar_order;
  co.background_segment = ar_segment;
  // The search ranges given as LO:HI, each left at its default when absent.
  for (auto [flag, lo, hi] : {std::tuple{"mount-hz", &co.mount_min_hz, &co.mount_max_hz},
                              std::tuple{"housing-radius-mm", &co.housing_min_outer_radius_mm,
                                         &co.housing_max_outer_radius_mm}}) {
    if (a.Has(flag) && !ParseRange(a.Get(flag), lo, hi)) {
      err << "diagctl calibrate: --" << flag << " must be LO:HI with 0 < LO < HI\n";
      return kExitUsage;
    }
  }
  co.global_evaluations = std::min(global_evaluations, max_evaluations);
  co.local_max_evaluations = std::min(local_evaluations, max_evaluations);
  CalibrationResult result;
  SimulatorOptions start;
  // The a-priori model options, in the fit's model too: the preload stiffens the contacts the
  // path runs through.
  if (motor_preload) preload = MotorAxialPreloadN(request.bearing);
  start.cage_slip_jitter = slip;
  start.axial_preload_n = preload;
  start.pit_contact_ellipse = pit_model == "hole";
  std::string a_priori;
  if (slip > 0) {
    a_priori = "simulator.cage_slip_jitter " + JsonNumber(slip) +
               (a.Has("cage-slip") ? ": given (--cage-slip)"
                                   : ": the cage's random slip, in the 1-2 % that rolling "
                                     "bearings show (Randall & Antoni 2011); not fitted");
  }
  if (preload > 0) {
    if (!a_priori.empty()) a_priori += "; ";
    a_priori +=
        "simulator.axial_preload_n " + JsonNumber(preload) +
        (!motor_preload ? ": given (--axial-preload-n)"
                        : ": SKF's axial spring preload for deep-groove ball bearings in electric "
                          "motors, F = k d with k = 0.0075 kN/mm (the middle of 0.005-0.01) and d "
                          "the bore, mm (--axial-preload-n motor); not fitted");
  }
  if (Status s = CalibrateToHealthyRecording(request, measured, start, co, &result); !s.ok()) {
    err << "diagctl calibrate: " << s.message() << "\n";
    return kExitFailure;
  }
  const SimulatorOptions& f = result.options;
  JsonObject simulator_object;  // the fitted path and the a-priori model options
  simulator_object.Add("rayleigh_alpha_1_s", f.rayleigh_alpha_1_s)
      .Add("rayleigh_beta_s", f.rayleigh_beta_s)
      .Add("support_radial_stiffness_n_m", f.support_radial_stiffness_n_m)
      .Add("support_tangential_stiffness_n_m", f.support_tangential_stiffness_n_m)
      .Add("sensor_mount_hz", f.sensor_mount_hz)
      .Add("sensor_mount_damping_ratio", f.sensor_mount_damping_ratio);
  if (slip > 0) simulator_object.Add("cage_slip_jitter", slip);
  if (preload > 0) simulator_object.Add("axial_preload_n", preload);
  if (co.fits_housing()) simulator_object.Add("housing_outer_radius_mm", f.housing_outer_radius_mm);
  simulator_object.Add("pit_contact_ellipse", start.pit_contact_ellipse);
  const std::string simulator = simulator_object.str();
  // Full precision: an AR filter with poles near the unit circle needs every digit.
  JsonArray ar;
  for (double a : result.background_ar) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.17g", a);
    ar.AddRaw(buf);
  }
  const std::string background = JsonObject()
                                     .Add("model", "ar")
                                     .Add("fitted_on", "healthy recording")
                                     .Add("sample_rate_hz", kModelRateHz)
                                     .Add("order", static_cast<int>(result.background_ar.size()))
                                     .AddRaw("ar_coefficients", ar.str())
                                     .str();
  JsonArray bands;
  for (const BandFit& b : result.bands) {
    bands.AddRaw(JsonObject()
                     .Add("lo_hz", b.lo_hz)
                     .Add("hi_hz", std::round(b.hi_hz))
                     .Add("measured_db", b.measured_db)
                     .Add("continuous_db", b.continuous_db)
                     .Add("path_start_db", b.path_start_db)
                     .Add("path_db", b.path_db)
                     .Add("row_db", b.row_db)
                     .Add("j_path_start", b.j_path_start)
                     .Add("j_path", b.j_path)
                     .str());
  }
  const std::string calibration =
      JsonObject()
          .Add("kind", "bdx_calibration/2")
          .Add("fitted_on", "healthy recording")
          .Add("a_priori", a_priori)
          .Add("source", file)
          .Add("bearing", request.bearing.designation)
          .Add("shaft_speed_rpm", rpm)
          .Add("sample_rate_hz", kModelRateHz)
          .Add("band_hz", std::to_string(static_cast<int>(co.min_hz)) + "-" +
                              std::to_string(static_cast<int>(co.max_hz)))
          .Add("objective", "transfer-path shape, scaled J-divergence")
          .Add("path_target", tone_window_hz > 0
                                  ? "the recording's running median over " +
                                        JsonNumber(tone_window_hz) + " Hz (tones dropped)"
                                  : "the recording's lines")
          .Add("j_divergence_start", result.j_divergence_start)
          .Add("j_divergence", result.j_divergence)
          .Add("own_excess_start_np", result.own_excess_start)
          .Add("own_excess_np", result.own_excess)
          .Add("evaluations", result.evaluations)
          .Add("global_evaluations", result.global_evaluations)
          .Add("local_evaluations", result.local_evaluations)
          .Add("local_converged", result.local_converged)
          .Add("kept_start", result.kept_start)
          .Add("j_row_start_white", result.j_row_start_white)
          .Add("j_row_white", result.j_row_white)
          .Add("j_row", result.j_row)
          .Add("measured_rms_g", result.measured_rms_g)
          .Add("simulated_rms_g", result.simulated_rms_g)
          .Add("noise_g_rms", result.noise_g_rms)
          .AddRaw("simulator", simulator)
          .AddRaw("background", background)
          .AddRaw("bands", bands.str())
          .str();
  if (a.Has("out")) {
    // Through a temporary sibling: a crash never leaves half a calibration behind.
    if (Status s = WriteFileAtomically(a.Get("out"), calibration + "\n"); !s.ok()) {
      err << "diagctl calibrate: --out: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  if (a.Has("json")) {
    out << calibration << "\n";
  } else {
    out << "recording:   " << file << " (" << rec.variable << ", " << rec.sample_rate_hz << " Hz"
        << (rec.sample_rate_hz != kModelRateHz ? " brought to 12000 Hz" : "") << ", " << rpm
        << " rpm)\n"
        << "path J:      " << JsonNumber(result.j_divergence_start) << " -> "
        << JsonNumber(result.j_divergence) << "  (" << result.global_evaluations << " global + "
        << result.local_evaluations << " local evaluations, local stage "
        << (result.local_converged ? "converged" : "stopped at its cap") << ")\n"
        << "model excess:" << JsonNumber(result.own_excess_start) << " -> "
        << JsonNumber(result.own_excess)
        << " Np (mean excess of the model's own healthy spectrum over the recording)\n"
        << "minimised:   path J + " << JsonNumber(co.own_excess_weight) << " x model excess: "
        << JsonNumber(result.j_divergence_start + co.own_excess_weight * result.own_excess_start)
        << " -> " << JsonNumber(result.j_divergence + co.own_excess_weight * result.own_excess)
        << (result.kept_start ? " (no better point found: the start is kept; raise the budget)"
                              : "")
        << "\n"
        << "row J:       " << JsonNumber(result.j_row_start_white) << " (start, white noise) -> "
        << JsonNumber(result.j_row_white) << " (fitted, white) -> " << JsonNumber(result.j_row)
        << " (fitted, AR background order " << result.background_ar.size() << ")\n"
        << "alpha_R:     " << JsonNumber(f.rayleigh_alpha_1_s) << " 1/s (start "
        << JsonNumber(start.rayleigh_alpha_1_s) << ")\n"
        << "beta_R:      " << JsonNumber(f.rayleigh_beta_s) << " s (start "
        << JsonNumber(start.rayleigh_beta_s) << ")\n"
        << "support k_r: " << JsonNumber(f.support_radial_stiffness_n_m) << " N/m (start "
        << JsonNumber(start.support_radial_stiffness_n_m) << ")\n"
        << "support k_t: " << JsonNumber(f.support_tangential_stiffness_n_m) << " N/m (start "
        << JsonNumber(start.support_tangential_stiffness_n_m) << ")\n"
        << "mount:       " << JsonNumber(f.sensor_mount_hz) << " Hz, zeta "
        << JsonNumber(f.sensor_mount_damping_ratio) << " (start: rigid)\n"
        << "noise:       " << JsonNumber(result.noise_g_rms) << " g RMS (measured "
        << JsonNumber(result.measured_rms_g) << " g, fitted model "
        << JsonNumber(result.simulated_rms_g) << " g, in quadrature)\n"
        << "pit model:   " << pit_model << "\n"
        << "a priori:    " << (a_priori.empty() ? "none" : a_priori) << "\n"
        << "path target: "
        << (tone_window_hz > 0 ? "running median over " + JsonNumber(tone_window_hz) + " Hz"
                               : std::string("the recording's lines"))
        << " (continuous dB)\n"
        << "band Hz        measured dB  continuous  path start  path fit   row dB   J start  J "
           "fit\n";
    for (const BandFit& b : result.bands) {
      char line[160];
      std::snprintf(line, sizeof(line),
                    "%5.0f-%-5.0f  %10.1f  %10.1f  %10.1f  %8.1f  %7.1f  %8.3g  %6.3g\n", b.lo_hz,
                    b.hi_hz, b.measured_db, b.continuous_db, b.path_start_db, b.path_db, b.row_db,
                    b.j_path_start, b.j_path);
      out << line;
    }
    if (a.Has("out")) out << "wrote " << a.Get("out") << "\n";
  }
  return kExitOk;
}

}  // namespace bdx
