#include "client/simulate_plot.h"

#include <algorithm>
#include <cstdlib>

#include "cli/command_line.h"
#include "client/evidence_plots.h"
#include "client/plot.h"
#include "engine/dsp/evidence.h"
#include "engine/dsp/features.h"
#include "engine/io/signal_file.h"
#include "offline/simulate_command.h"

namespace bdx {
namespace {

// The value of --name in args ("--name V" or "--name=V"), or "".
std::string FlagValue(const std::vector<std::string>& args, const std::string& name) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--" + name && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind("--" + name + "=", 0) == 0) return args[i].substr(name.size() + 3);
  }
  return "";
}

}  // namespace

Status PlotRecording(const std::string& path, const BearingGeometry& geometry,
                     double shaft_speed_rpm, double window_s, const std::string& title,
                     const std::string& location, const std::string& dir) {
  Recording rec;
  BDX_RETURN_IF_ERROR(ReadSignalFile(path, ReadOptions(), &rec));
  const size_t n =
      std::min(rec.samples_g.size(), static_cast<size_t>(window_s * rec.sample_rate_hz));
  FeatureExtractor chain;
  Features features;
  BDX_RETURN_IF_ERROR(chain.Extract(rec.samples_g.data(), n, rec.sample_rate_hz, shaft_speed_rpm,
                                    geometry, &features));
  Evidence evidence;
  BDX_RETURN_IF_ERROR(CollectEvidence(chain, features, EvidenceOptions(), &evidence));
  PlotAnswer answer;
  answer.title = title;
  answer.line_caption = "simulated defect";
  if (!LocationFromString(location, &answer.location)) answer.location = Location::kNone;
  PlotOptions options;
  options.dir = dir;
  options.name = PlotStem(path);
  return WritePlots(evidence, answer, options, nullptr);
}

int RunSimulateAndPlot(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                       const BearingResolver& resolve) {
  std::vector<std::string> sim_args;
  std::string plot_dir;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--plot" && i + 1 < args.size()) {
      plot_dir = args[++i];
    } else if (args[i].rfind("--plot=", 0) == 0) {
      plot_dir = args[i].substr(7);
    } else {
      sim_args.push_back(args[i]);
    }
  }
  const bool help = std::find(args.begin(), args.end(), "--help") != args.end();
  const int code = RunSimulateCommand(sim_args, out, err, resolve);
  if (help) {
    out << "  --plot DIR            diagctl only: also draw the first second of the record\n"
           "                        (envelope spectrum, waveforms, spectrum; PNG and SVG)\n";
  }
  if (code != kExitOk || plot_dir.empty()) return code;
  const std::string file = FlagValue(sim_args, "out");
  const std::string defect = FlagValue(sim_args, "defect");
  const std::string location = defect.empty() ? "none" : defect.substr(0, defect.find(':'));
  BearingGeometry bearing;  // resolved once more: the simulation succeeded with it
  if (Status s = resolve(FlagValue(sim_args, "bearing"), &bearing); !s.ok()) {
    err << "diagctl simulate: --plot: " << s.message() << "\n";
    return kExitFailure;
  }
  const std::string title = "simulated " + PlotStem(file) + ": " +
                            (defect.empty() ? std::string("healthy") : "defect " + defect) + ", " +
                            FlagValue(sim_args, "rpm") + " rpm";
  if (Status s = PlotRecording(file, bearing, std::atof(FlagValue(sim_args, "rpm").c_str()), 1.0,
                               title, location, plot_dir);
      !s.ok()) {
    err << "diagctl simulate: --plot: " << s.message() << "\n";
    return kExitFailure;
  }
  out << "plots: " << plot_dir << "/" << PlotStem(file)
      << "-{envelope,waveforms,spectrum}.{png,svg}\n";
  return kExitOk;
}

}  // namespace bdx
