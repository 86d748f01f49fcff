// diagctl calibrate-faults MANIFEST.tsv --base CAL: the reference-fault calibration
// (engine/build/fault_calibration.h), local (no server). Fits the machine-wide load zone,
// contact damping and cage slip (optionally the support and the background's level) to the
// manifest's labelled fault recordings, on top of a healthy calibration, and writes the
// extended calibration JSON for db regenerate --calibration.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/calibration_inputs.h"
#include "client/commands.h"
#include "client/recording_features.h"
#include "engine/build/fault_calibration.h"
#include "engine/io/manifest.h"

namespace bdx {
namespace {

const CommandSpec kSpec = {
    "calibrate-faults",
    "MANIFEST.tsv --base CAL.json [--leave-out FAULT]... [--only FAULT]... [--out FILE]\n"
    "       [--seeds N] [--global-evaluations N] [--local-evaluations N] [--json]",
    "Reference-fault calibration, reported as FITTED ON FAULTS. A healthy calibration (--base,\n"
    "from diagctl calibrate) fixes the transfer path and the background; a healthy record\n"
    "cannot show how hard a pit strikes, nor which resonance carries the impacts. This fits\n"
    "the machine-wide static radial load, operating clearance, contact (lubricant) damping and\n"
    "cage slip so that rows simulated at each labelled fault recording's location, width,\n"
    "depth and speed have its features (the median over its windows of impulse and margin\n"
    "factor, mean frequency, spectral kurtosis, RMS ratio and its own race line); with\n"
    "--support-range also the housing support stiffness, to the recordings' power shares in\n"
    "0.5-1, 1-2, 2-3, 3-4 and 4-5.5 kHz; with --max-background-gain also the level of the\n"
    "background under the impacts (a damaged bearing's floor over the healthy record's);\n"
    "with --max-preload-n also a wave spring's axial preload, which loads every ball.\n"
    "NLopt DIRECT-L then BOBYQA. One parameter set for all recordings, never one per file.\n"
    "A FAULT is one damaged bearing, LOCATION:WIDTH_MM (outer ones may add @CLOCK, e.g.\n"
    "outer:0.1778@6:00): every recording of it, at any load. Use --leave-out to validate on a\n"
    "fault the fit has not seen. Normal recordings are skipped.\n"
    "Writes the base calibration extended with the fit (kind bdx_calibration/3).",
    {{"base", "FILE", "the healthy calibration JSON to start from (required)"},
     {"bearing", "B", "bearing designation [6205-2RS]"},
     {"leave-out", "FAULT", "exclude this fault's recordings (repeatable)"},
     {"only", "FAULT", "fit on this fault's recordings only (repeatable)"},
     {"data-dir", "DIR", "folder of the recordings (default: the manifest's folder)"},
     {"channel", "CH", "CWRU channel [DE]"},
     {"window-s", "S", "window length of the recordings' medians, s [1]"},
     {"seeds", "N", "simulated rows per recording and evaluation [2]"},
     {"global-evaluations", "N", "evaluations of the global stage [60]"},
     {"local-evaluations", "N", "most evaluations of the local stage [80]"},
     {"threads", "N", "simulations in parallel [2]"},
     {"max-load-n", "N", "upper end of the static radial load searched, N [2000]"},
     {"support-range", "R",
      "also fit the housing support stiffness over [1/R, R] x the base's, to the recordings'\n"
      "power by band [1: keep the base's]"},
     {"max-background-gain", "G",
      "also fit the background's RMS over [1, G] x the base's, its colour kept [1: keep it]"},
     {"max-preload-n", "N",
      "also fit an axial preload over [0, N] N, which loads every ball [0: keep the base's]"},
     {"out", "FILE", "write the extended calibration JSON (atomically)"},
     {"json", "", "print the summary as one JSON object"},
     {"quiet", "", "no progress lines on stderr"}}};

// "outer:0.1778@6:00" for an entry; the clock part only for outer faults that name one.
std::string FaultKey(const ManifestEntry& e) {
  char w[32];
  std::snprintf(w, sizeof(w), "%g", e.width_mm);
  std::string key = std::string(LocationToString(e.location)) + ":" + w;
  if (e.location == Location::kOuterRace && !e.outer_position.empty()) {
    key += "@" + e.outer_position;
  }
  return key;
}

// The same key from a flag value, normalised (the width through %g) so that 0.17780 matches.
Status ParseFaultKey(const std::string& text, std::string* out) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) {
    return Status::InvalidArgument("fault '" + text + "' must be LOCATION:WIDTH_MM[@CLOCK]");
  }
  Location loc = Location::kNone;
  if (!LocationFromString(text.substr(0, colon), &loc) || loc == Location::kNone) {
    return Status::InvalidArgument("fault '" + text + "': location must be inner, outer or ball");
  }
  const size_t at = text.find('@', colon);
  const std::string width = text.substr(colon + 1, at == std::string::npos ? at : at - colon - 1);
  char* end = nullptr;
  const double w = std::strtod(width.c_str(), &end);
  if (width.empty() || *end != '\0' || !(w > 0)) {
    return Status::InvalidArgument("fault '" + text + "': width must be a number of mm above 0");
  }
  ManifestEntry e;
  e.location = loc;
  e.width_mm = w;
  if (at != std::string::npos) e.outer_position = text.substr(at + 1);
  *out = FaultKey(e);
  return Status::Ok();
}

std::string SummaryJson(const FaultCalibrationSummary& s, const std::string& calibration) {
  auto params = [](const FaultFitParameters& p) {
    return JsonObject()
        .Add("machine_radial_load_n", p.machine_radial_load_n)
        .Add("diametral_clearance_um", p.diametral_clearance_um)
        .Add("contact_damping_n_s_m", p.contact_damping_n_s_m)
        .Add("cage_slip_jitter", p.cage_slip_jitter)
        .Add("support_stiffness_factor", p.support_stiffness_factor)
        .Add("background_gain", p.background_gain)
        .Add("axial_preload_n", p.axial_preload_n)
        .str();
  };
  JsonArray recs;
  for (const ReferenceFaultFit& r : s.recordings) {
    JsonArray start, fitted, features;
    for (size_t k = 0; k < r.features.size(); ++k) {
      features.Add(r.features[k]);
      start.Add(r.log_start[k]);
      fitted.Add(r.log_fitted[k]);
    }
    recs.AddRaw(JsonObject()
                    .Add("name", r.name)
                    .AddRaw("features", features.str())
                    .AddRaw("log_ratio_start", start.str())
                    .AddRaw("log_ratio_fitted", fitted.str())
                    .Add("band_overlap_start", r.band_overlap_start)
                    .Add("band_overlap_fitted", r.band_overlap_fitted)
                    .str());
  }
  return JsonObject()
      .Add("objective_start", s.objective_start)
      .Add("objective", s.objective)
      .Add("evaluations", s.evaluations)
      .Add("global_evaluations", s.global_evaluations)
      .Add("local_evaluations", s.local_evaluations)
      .Add("local_converged", s.local_converged)
      .AddRaw("start", params(s.start))
      .AddRaw("fitted", params(s.fitted))
      .AddRaw("recordings", recs.str())
      .AddRaw("calibration", calibration)
      .str();
}

}  // namespace

int RunCalibrateFaults(const Args& args, std::ostream& out, std::ostream& err,
                       const BearingResolver& resolve) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  const char* const kName = "diagctl calibrate-faults: ";
  CalibrationInputs in;
  if (int code = ReadCalibrationInputs(a, kName, resolve, err, &in); code != kExitOk) return code;
  FaultCalibrationOptions fo;
  double window_s = 1;
  for (const Status& s :
       {a.GetDouble("window-s", 1, 1e-3, 600, &window_s),
        a.GetInt("seeds", fo.seeds, 1, 64, &fo.seeds),
        a.GetInt("global-evaluations", fo.global_evaluations, 0, 100000, &fo.global_evaluations),
        a.GetInt("local-evaluations", fo.local_max_evaluations, 0, 100000,
                 &fo.local_max_evaluations),
        a.GetInt("threads", fo.threads, 1, 256, &fo.threads),
        a.GetDouble("max-load-n", fo.max_machine_radial_load_n, 0, 1e5,
                    &fo.max_machine_radial_load_n),
        a.GetDouble("support-range", fo.support_stiffness_range, 1, 1000,
                    &fo.support_stiffness_range),
        a.GetDouble("max-background-gain", fo.max_background_gain, 1, 100, &fo.max_background_gain),
        a.GetDouble("max-preload-n", fo.max_axial_preload_n, 0, 1e4, &fo.max_axial_preload_n)}) {
    if (!s.ok()) {
      err << kName << s.message() << "\n";
      return kExitUsage;
    }
  }
  std::set<std::string> leave_out, only;
  for (const auto& [flag, set] : {std::pair{"leave-out", &leave_out}, std::pair{"only", &only}}) {
    for (const std::string& v : a.GetAll(flag)) {
      std::string key;
      if (Status s = ParseFaultKey(v, &key); !s.ok()) {
        err << kName << "--" << flag << ": " << s.message() << "\n";
        return kExitUsage;
      }
      set->insert(key);
    }
  }
  const BearingGeometry& bearing = in.bearing;
  const std::string& base = in.base;
  const std::string& manifest_path = in.manifest_path;
  const std::vector<ManifestEntry>& entries = in.entries;
  const std::string& data_dir = in.data_dir;

  // Every fault named must be in the manifest (checked before any recording is read).
  std::set<std::string> keys_seen;
  for (const ManifestEntry& e : entries) {
    if (e.location != Location::kNone) keys_seen.insert(FaultKey(e));
  }
  for (const std::set<std::string>* named : {&leave_out, &only}) {
    for (const std::string& k : *named) {
      if (!keys_seen.count(k)) {
        err << kName << "no recording of fault " << k << " in " << manifest_path << "\n";
        return kExitUsage;
      }
    }
  }
  // The reference recordings: the manifest's faults, less those left out.
  std::vector<ReferenceFault> refs;
  std::set<std::string> faults_used;
  FeatureExtractor fx;
  for (const ManifestEntry& e : entries) {
    if (e.location == Location::kNone) continue;
    const std::string key = FaultKey(e);
    if (leave_out.count(key) || (!only.empty() && !only.count(key))) continue;
    RecordingFeatures rf;
    if (Status s = ManifestRecordingFeatures(e, data_dir, a.Get("channel", "DE"), window_s, bearing,
                                             &fx, &rf);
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
    r.real_bands = rf.band_share_median;
    refs.push_back(std::move(r));
    faults_used.insert(key);
  }
  if (refs.empty()) {
    err << kName << "no fault recording left to fit on\n";
    return kExitUsage;
  }
  if (!a.Has("quiet")) {
    err << "fitting on " << refs.size() << " recordings of " << faults_used.size() << " faults:";
    for (const std::string& k : faults_used) err << " " << k;
    err << "\n";
    fo.progress = [&err](int n, double j, double best) {
      char line[96];
      std::snprintf(line, sizeof(line), "evaluation %d: objective %.4f (best %.4f)\n", n, j, best);
      err << line << std::flush;
    };
  }
  FaultCalibrationSummary summary;
  if (Status s = CalibrateOnReferenceFaults(bearing, base, refs, fo, &summary); !s.ok()) {
    err << kName << s.message() << "\n";
    return kExitFailure;
  }
  std::string calibration;
  if (Status s = FaultCalibrationJson(base, summary, refs, &calibration); !s.ok()) {
    err << kName << s.message() << "\n";
    return kExitFailure;
  }
  return WriteCalibrationOutputs(a, kName, calibration, SummaryJson(summary, calibration),
                                 summary.FullReport(), out, err);
}

}  // namespace bdx
