// diagctl calibrate-clearance MANIFEST.tsv --base CAL: the operating clearance fitted on the
// manifest's HEALTHY recordings (engine/build/clearance_fit.h), local (no server), on top of a
// healthy calibration; writes the calibration with it for db regenerate --calibration.
#include <cstdio>

#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/calibration_inputs.h"
#include "client/commands.h"
#include "client/recording_features.h"
#include "engine/build/clearance_fit.h"
#include "engine/io/manifest.h"

namespace bdx {
namespace {

const CommandSpec kSpec = {
    "calibrate-clearance",
    "MANIFEST.tsv --base CAL.json [--clearances-um C1,C2,...] [--preloads-n P1,P2,...] "
    "[--seeds N]\n    [--out FILE] [--json]",
    "Fits the bearing's operating (diametral) clearance to the manifest's HEALTHY recordings,\n"
    "on top of a healthy calibration (--base, from diagctl calibrate). A healthy bearing shows\n"
    "its balls' varying compliance: with several um of clearance and a light load one ball\n"
    "carries the load and hands it on abruptly, a BPFO train that a healthy record may not show.\n"
    "For each candidate clearance it simulates healthy rows at each recording's speed with the\n"
    "base calibration's path and background, and scores the soft-L1 sum of ln(real/sim) over\n"
    "impulse and margin factor, mean frequency, spectral kurtosis, RMS ratio and the BPFO, BPFI\n"
    "and 2xBSF lines (real: the median over the recording's windows); the lowest score wins.\n"
    "Each score carries its standard error (a bootstrap of the seeds), and the grid marks '~'\n"
    "the candidates within one standard error of the best: the record cannot tell them apart.\n"
    "With --preloads-n every clearance is tried at each axial preload (a motor's wave spring:\n"
    "above a few newtons every ball stays loaded and the hand-over is gone), and the calibration\n"
    "gets both. Fault recordings are skipped: nothing here is fitted on a fault. Prints the\n"
    "whole grid.",
    {{"base", "FILE", "the healthy calibration JSON to start from (required)"},
     {"bearing", "B", "bearing designation [6205-2RS]"},
     {"clearances-um", "C1,C2",
      "candidate clearances, um, ascending [0.5,1,1.5,2,2.5,3,4,6,10,15,20]"},
     {"preloads-n", "P1,P2",
      "candidate axial preloads, N, ascending, each tried at every clearance [the base's]"},
     {"data-dir", "DIR", "folder of the recordings (default: the manifest's folder)"},
     {"channel", "CH", "CWRU channel [DE]"},
     {"window-s", "S", "window length of the recordings' medians, s [1]"},
     {"seeds", "N", "simulated healthy rows per recording and candidate [16]"},
     {"bootstrap", "N", "resamples of the seeds for each score's standard error (0: none) [200]"},
     {"threads", "N", "simulations in parallel [2]"},
     {"out", "FILE", "write the calibration JSON with the fitted clearance (atomically)"},
     {"json", "", "print the summary as one JSON object"},
     {"quiet", "", "no progress lines on stderr"}}};

std::string SummaryJson(const ClearanceFitSummary& s, const std::string& calibration) {
  JsonArray candidates, recordings;
  for (size_t c = 0; c < s.clearances_um.size(); ++c) {
    candidates.AddRaw(JsonObject()
                          .Add("clearance_um", s.clearances_um[c])
                          .Add("axial_preload_n", s.preloads_n[c])
                          .Add("score", s.score[c])
                          .Add("score_se", s.score_se[c])
                          .Add("within_one_se", s.WithinOneSe(static_cast<int>(c)))
                          .str());
  }
  for (const std::string& r : s.recordings) recordings.AddString(r);
  return JsonObject()
      .Add("start_clearance_um", s.start_clearance_um)
      .Add("clearance_um", s.clearance_um())
      .Add("start_axial_preload_n", s.start_preload_n)
      .Add("axial_preload_n", s.preload_n())
      .Add("preload_fitted", s.preload_fitted)
      .AddRaw("recordings", recordings.str())
      .AddRaw("candidates", candidates.str())
      .AddRaw("calibration", calibration)
      .str();
}

}  // namespace

int RunCalibrateClearance(const Args& args, std::ostream& out, std::ostream& err,
                          const BearingResolver& resolve) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  const char* const kName = "diagctl calibrate-clearance: ";
  CalibrationInputs in;
  if (int code = ReadCalibrationInputs(a, kName, resolve, err, &in); code != kExitOk) return code;
  ClearanceFitOptions co;
  double window_s = 1;
  std::vector<Status> checks = {
      a.GetDouble("window-s", 1, 1e-3, 600, &window_s),
      a.GetInt("seeds", co.seeds, 1, 256, &co.seeds),
      a.GetInt("bootstrap", co.bootstrap_resamples, 0, 100000, &co.bootstrap_resamples),
      a.GetInt("threads", co.threads, 1, 256, &co.threads)};
  if (a.Has("clearances-um")) {
    co.clearances_um.clear();
    checks.push_back(
        ParseFlagNumberList(a.Get("clearances-um"), "clearances-um", &co.clearances_um));
  }
  if (a.Has("preloads-n")) {
    checks.push_back(ParseFlagNumberList(a.Get("preloads-n"), "preloads-n", &co.preloads_n));
  }
  std::string error;
  if (!co.IsValid(&error)) checks.push_back(Status::InvalidArgument(error));
  for (const Status& s : checks) {
    if (!s.ok()) {
      err << kName << s.message() << "\n";
      return kExitUsage;
    }
  }
  std::vector<ReferenceFault> healthy;
  FeatureExtractor fx;
  for (const ManifestEntry& e : in.entries) {
    if (e.location != Location::kNone) continue;
    RecordingFeatures rf;
    if (Status s = ManifestRecordingFeatures(e, in.data_dir, a.Get("channel", "DE"), window_s,
                                             in.bearing, &fx, &rf);
        !s.ok()) {
      err << kName << s.message() << "\n";
      return kExitFailure;
    }
    ReferenceFault r;
    if (Status s = ManifestReferenceFault(e, rf.rpm, &r); !s.ok()) {
      err << kName << e.file << ": " << s.message() << "\n";
      return kExitFailure;
    }
    r.real = rf.median;
    healthy.push_back(std::move(r));
  }
  if (healthy.empty()) {
    err << kName << "no healthy (normal) recording in " << in.manifest_path << "\n";
    return kExitUsage;
  }
  if (!a.Has("quiet")) {
    const size_t preloads = co.preloads_n.empty() ? 1 : co.preloads_n.size();
    err << "fitting the clearance" << (co.preloads_n.empty() ? "" : " and the axial preload")
        << " on " << healthy.size() << " healthy recording(s), "
        << co.clearances_um.size() * preloads << " candidates x " << co.seeds << " rows\n";
    co.progress = [&err](int, double clearance_um, double preload_n, double score) {
      char line[112];
      std::snprintf(line, sizeof(line), "clearance %.2f um, preload %.1f N: score %.4f\n",
                    clearance_um, preload_n, score);
      err << line << std::flush;
    };
  }
  ClearanceFitSummary summary;
  if (Status s = FitClearanceToHealthyRecordings(in.bearing, in.base, healthy, co, &summary);
      !s.ok()) {
    err << kName << s.message() << "\n";
    return kExitFailure;
  }
  std::string calibration;
  if (Status s = ClearanceFitJson(in.base, summary, &calibration); !s.ok()) {
    err << kName << s.message() << "\n";
    return kExitFailure;
  }
  return WriteCalibrationOutputs(a, kName, calibration, SummaryJson(summary, calibration),
                                 summary.FullReport(), out, err);
}

}  // namespace bdx
