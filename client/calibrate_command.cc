#include "client/calibrate_command.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "client/command_line.h"
#include "client/json_writer.h"
#include "engine/core/bearing.h"
#include "engine/io/signal_file.h"
#include "engine/sim/calibration.h"
#include "engine/sim/decimator.h"

namespace bdx {
namespace {

// The model's output rate the calibration compares at (the database's rate).
constexpr double kModelRateHz = 12000;

const CommandSpec kSpec = {
    "calibrate",
    "FILE [--fs HZ] [--rpm R] [--bearing B] [--seconds S] [--max-evaluations N] [--json]\n"
    "       [--out FILE]",
    "Fits the simulator's Rayleigh damping (alpha_R, beta_R) and housing support stiffness so\n"
    "that the simulated HEALTHY spectrum is closest to the recording's by the J-divergence\n"
    "(paper eq. 15), locally. FILE must be a healthy recording (.mat/.csv/.wav); a rate above\n"
    "12 kHz that is an integer multiple of it is decimated (anti-alias FIR) first. Prints J\n"
    "before and after and the fitted parameters.",
    {{"fs", "HZ", "sample rate of FILE when it carries none (CWRU .mat: 12000 or 48000)"},
     {"rpm", "R", "shaft speed, rpm (default: from the file, e.g. CWRU X<nnn>RPM)"},
     {"bearing", "B", "bearing designation [6205-2RS]"},
     {"channel", "CH", "channel: DE|FE|BA for .mat, a column for CSV [DE]"},
     {"seconds", "S", "use at most the first S seconds of the recording [10]"},
     {"load-n", "N", "extra radial load, N [0]"},
     {"max-evaluations", "N", "simulations in the search [60]"},
     {"record-s", "S", "simulated record per evaluation, s [0.5]"},
     {"out", "FILE", "write the calibration JSON (for db regenerate --calibration)"},
     {"json", "", "JSON output"}}};

// Anti-alias decimation by an integer factor (linear-phase FIR, delay compensated).
Status Decimate(const std::vector<double>& in, int factor, std::vector<double>* out) {
  DecimatorDesign design;
  design.factor = factor;
  std::vector<double> taps;
  BDX_RETURN_IF_ERROR(DesignDecimationFilter(design, &taps));
  const int64_t delay = static_cast<int64_t>(taps.size() - 1) / 2;
  const int64_t n = static_cast<int64_t>(in.size());
  out->clear();
  for (int64_t k = 0; k * factor < n; ++k) {
    const int64_t centre = k * factor;
    double acc = 0;
    for (size_t t = 0; t < taps.size(); ++t) {
      const int64_t i = centre + delay - static_cast<int64_t>(t);
      if (i >= 0 && i < n) acc += taps[t] * in[static_cast<size_t>(i)];
    }
    out->push_back(acc);
  }
  return Status::Ok();
}

}  // namespace

int RunCalibrateCommand(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl calibrate: expected one FILE\n" << CommandUsage(kSpec);
    return kExitUsage;
  }
  const std::string file = a.positionals()[0];
  double fs = 0, rpm = 0, seconds = 0, load = 0, record_s = 0;
  int max_evaluations = 0;
  for (Status s :
       {a.GetDouble("fs", 0, 1000, 1e6, &fs), a.GetDouble("rpm", 0, 1, 60000, &rpm),
        a.GetDouble("seconds", 10, 0.1, 3600, &seconds), a.GetDouble("load-n", 0, 0, 1e7, &load),
        a.GetDouble("record-s", 0.5, 0.05, 10, &record_s),
        a.GetInt("max-evaluations", 60, 1, 10000, &max_evaluations)}) {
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
  const double ratio = rec.sample_rate_hz / kModelRateHz;
  const int factor = static_cast<int>(std::lround(ratio));
  if (factor < 1 || std::fabs(ratio - factor) > 1e-9) {
    err << "diagctl calibrate: the recording's rate " << rec.sample_rate_hz
        << " Hz must be an integer multiple of " << kModelRateHz << " Hz\n";
    return kExitFailure;
  }
  const size_t keep =
      std::min(rec.samples_g.size(), static_cast<size_t>(seconds * rec.sample_rate_hz));
  rec.samples_g.resize(keep);
  std::vector<double> measured;
  if (factor == 1) {
    measured = rec.samples_g;
  } else if (Status s = Decimate(rec.samples_g, factor, &measured); !s.ok()) {
    err << "diagctl calibrate: decimating: " << s.message() << "\n";
    return kExitFailure;
  }
  // The recording's mean is not vibration.
  double mean = 0;
  for (double v : measured) mean += v;
  mean /= static_cast<double>(std::max<size_t>(1, measured.size()));
  for (double& v : measured) v -= mean;

  SimulationRequest request;
  if (Status s = FindBearing(a.Get("bearing", "6205-2RS"), &request.bearing); !s.ok()) {
    err << "diagctl calibrate: --bearing: " << s.message() << "\n";
    return kExitUsage;
  }
  request.shaft_speed_rpm = rpm;
  request.radial_load_n = load;
  request.sample_rate_hz = kModelRateHz;
  request.duration_s = record_s;
  CalibrationOptions co;
  co.record_s = record_s;
  co.max_evaluations = max_evaluations;
  CalibrationResult result;
  const SimulatorOptions start;
  if (Status s = CalibrateToHealthyRecording(request, measured, start, co, &result); !s.ok()) {
    err << "diagctl calibrate: " << s.message() << "\n";
    return kExitFailure;
  }
  const SimulatorOptions& f = result.options;
  const std::string simulator =
      JsonObject()
          .Add("rayleigh_alpha_1_s", f.rayleigh_alpha_1_s)
          .Add("rayleigh_beta_s", f.rayleigh_beta_s)
          .Add("support_radial_stiffness_n_m", f.support_radial_stiffness_n_m)
          .Add("support_tangential_stiffness_n_m", f.support_tangential_stiffness_n_m)
          .str();
  const std::string calibration =
      JsonObject()
          .Add("kind", "bdx_calibration/1")
          .Add("fitted_on", "healthy recording")
          .Add("source", file)
          .Add("bearing", request.bearing.designation)
          .Add("shaft_speed_rpm", rpm)
          .Add("sample_rate_hz", kModelRateHz)
          .Add("band_hz", std::to_string(static_cast<int>(co.min_hz)) + "-" +
                              std::to_string(static_cast<int>(co.max_hz)))
          .Add("j_divergence_start", result.j_divergence_start)
          .Add("j_divergence", result.j_divergence)
          .Add("evaluations", result.evaluations)
          .Add("measured_rms_g", result.measured_rms_g)
          .Add("simulated_rms_g", result.simulated_rms_g)
          .Add("noise_g_rms", result.noise_g_rms)
          .AddRaw("simulator", simulator)
          .str();
  if (a.Has("out")) {
    const std::string path = a.Get("out");
    std::ofstream o(path);
    o << calibration << "\n";
    if (!o) {
      err << "diagctl calibrate: --out " << path << ": cannot write\n";
      return kExitFailure;
    }
  }
  if (a.Has("json")) {
    out << calibration << "\n";
  } else {
    out << "recording:   " << file << " (" << rec.variable << ", " << rec.sample_rate_hz << " Hz"
        << (factor > 1 ? " decimated to 12000 Hz" : "") << ", " << rpm << " rpm)\n"
        << "J before:    " << JsonNumber(result.j_divergence_start) << "\n"
        << "J after:     " << JsonNumber(result.j_divergence) << "  (" << result.evaluations
        << " simulations)\n"
        << "alpha_R:     " << JsonNumber(f.rayleigh_alpha_1_s) << " 1/s (start "
        << JsonNumber(start.rayleigh_alpha_1_s) << ")\n"
        << "beta_R:      " << JsonNumber(f.rayleigh_beta_s) << " s (start "
        << JsonNumber(start.rayleigh_beta_s) << ")\n"
        << "support k_r: " << JsonNumber(f.support_radial_stiffness_n_m) << " N/m (start "
        << JsonNumber(start.support_radial_stiffness_n_m) << ")\n"
        << "support k_t: " << JsonNumber(f.support_tangential_stiffness_n_m) << " N/m (start "
        << JsonNumber(start.support_tangential_stiffness_n_m) << ")\n"
        << "noise:       " << JsonNumber(result.noise_g_rms) << " g RMS (measured "
        << JsonNumber(result.measured_rms_g) << " g, fitted model "
        << JsonNumber(result.simulated_rms_g) << " g, in quadrature)\n";
    if (a.Has("out")) out << "wrote " << a.Get("out") << "\n";
  }
  return kExitOk;
}

}  // namespace bdx
