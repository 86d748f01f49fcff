// diagctl fidelity MANIFEST.tsv: real recordings' features beside the database rows at the
// same location, width and speed (local: no server). Arithmetic in client/fidelity.cc.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

#include "cli/command_line.h"
#include "client/commands.h"
#include "client/fidelity.h"
#include "client/recording_features.h"
#include "engine/build/reference_rows.h"
#include "engine/core/bearing.h"
#include "engine/dsp/features.h"
#include "engine/io/manifest.h"
#include "engine/io/signal_file.h"
#include "engine/store/build.h"
#include "engine/store/database.h"

namespace bdx {
namespace {

// Fills each record's band_sim (and band_overlap), floor_sim_g (and floor_ratio) and rms_sim_g
// (and level_ratio) from `seeds` records of window_s simulated with the build's calibration at
// refs[i], at the analysis rate (the rate database rows are simulated at).
Status SimulatedSignalShape(const Build& build, int seeds, double window_s,
                            const std::vector<ReferenceFault>& refs,
                            std::vector<FidelityRecord>* records) {
  const double fs_hz = FeatureOptions().analysis_rate_hz;
  std::unique_ptr<ReferenceRowSimulator> sim;
  // At least 0.25 s: a few Welch segments, whatever --window-s the real windows use.
  BDX_RETURN_IF_ERROR(ReferenceRowSimulator::Create(
      build.bearing(), build.info().calibration_json, seeds, std::max(window_s, 0.25), fs_hz,
      static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), &sim));
  std::vector<FeatureVector> medians;
  std::vector<BandShares> shares;
  std::vector<double> floors, levels;
  BDX_RETURN_IF_ERROR(sim->Medians(sim->base_options(), refs, &medians,
                                   {.band_shares = &shares, .floor_g = &floors, .rms_g = &levels}));
  for (size_t i = 0; i < records->size(); ++i) {
    FidelityRecord& r = (*records)[i];
    r.band_sim = shares[i];
    r.band_overlap = BandOverlap(r.band_real, shares[i]);
    r.floor_sim_g = floors[i];
    r.floor_ratio = floors[i] > 0 ? r.floor_real_g / floors[i] : std::nan("");
    r.rms_sim_g = levels[i];
    r.level_ratio = levels[i] > 0 ? r.rms_real_g / levels[i] : std::nan("");
  }
  return Status::Ok();
}

}  // namespace

int RunFidelity(const Args& args, std::ostream& out, std::ostream& err) {
  static const CommandSpec kSpec = {
      "fidelity",
      "MANIFEST.tsv [--db FILE] [--bearing B | --version V] [--neighbours K] [--json]",
      "Measures the model gap: for each labelled recording of a manifest (the format of the\n"
      "CWRU MANIFEST.tsv: file, location, diameter_mm, rpm, sample_rate_hz, ...), the median\n"
      "over its windows of the six indices and the BPFO, BPFI, BPFI-sideband and 2xBSF\n"
      "envelope ratios, computed locally with the diagnosis feature chain, beside the median\n"
      "of the same features over the database rows at the recording's location (healthy rows\n"
      "for normal recordings), of the condition nearest its speed, whose width is nearest its\n"
      "manifest width (the K nearest); and real/sim per feature. Then, per class and feature,\n"
      "the median real/sim and the median |ln(real/sim)| over the class's recordings, and over\n"
      "all fault recordings (target for each index: <= ln 1.5). Then where the raw signal's\n"
      "power lies: its share in 0.5-1, 1-2, 2-3, 3-4 and 4-5.5 kHz, the recording's windows\n"
      "beside records simulated with the build's calibration at its location, width, depth\n"
      "and speed (an impact excites the structure broadband, so a fault recording's shares\n"
      "show which resonances carry it to the sensor), and their overlap (1: alike); and the\n"
      "floor under the impacts (the 20th percentile of the 1-ms RMS) and the whole signal's\n"
      "level (its RMS: how loud the model's pits are), real / sim. No\n"
      "server: the database file is read directly. Speed: the file's, else the manifest's;\n"
      "rate: likewise. Each recording's fit ratio is the median over its windows of the\n"
      "distance to the nearest row of its location over the model's own scatter there\n"
      "(<= 1: the model describes it; diagd's answers carry the same fit_ratio).",
      {{"db", "FILE", "database file, opened read-only (default: deploy/default.db)"},
       {"bearing", "B", "bearing whose active build is compared (default 6205-2RS)"},
       {"version", "V", "compare this build version instead of the active one"},
       {"neighbours", "K", "database rows per recording, nearest widths (default 5)"},
       {"band-seeds", "N",
        "records simulated per recording for the band shares and floor (default 3; 0: none)"},
       {"data-dir", "DIR", "folder of the recordings (default: the manifest's folder)"},
       {"window-s", "S", "window length, s (default 1)"},
       {"channel", "CH", "CWRU channel (default DE)"},
       {"json", "", "one JSON object per line: each recording, then each class summary"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl fidelity: give exactly one MANIFEST.tsv (see --help)\n";
    return kExitUsage;
  }
  double window_s = 1;
  int neighbours = 5;
  if (Status s = a.GetDouble("window-s", 1, 1e-3, 600, &window_s); !s.ok()) {
    err << "diagctl fidelity: " << s.message() << "\n";
    return kExitUsage;
  }
  if (Status s = a.GetInt("neighbours", 5, 1, 1000000, &neighbours); !s.ok()) {
    err << "diagctl fidelity: " << s.message() << "\n";
    return kExitUsage;
  }
  int band_seeds = 3;
  if (Status s = a.GetInt("band-seeds", 3, 0, 100, &band_seeds); !s.ok()) {
    err << "diagctl fidelity: " << s.message() << "\n";
    return kExitUsage;
  }
  if (a.Has("version") && a.Has("bearing")) {
    err << "diagctl fidelity: give --bearing or --version, not both\n";
    return kExitUsage;
  }
  const std::string manifest_path = a.positionals()[0];
  std::vector<ManifestEntry> entries;
  if (Status s = ReadManifest(manifest_path, &entries); !s.ok()) {
    err << "diagctl fidelity: " << s.message() << "\n";
    return kExitFailure;
  }
  const std::string data_dir =
      a.Get("data-dir", std::filesystem::path(manifest_path).parent_path().string());
  if (!data_dir.empty() && !std::filesystem::is_directory(data_dir)) {
    err << "diagctl fidelity: data folder '" << data_dir << "' does not exist\n";
    return kExitFailure;
  }
  const std::string bearing_name = a.Get("bearing", "6205-2RS");
  BearingGeometry bearing;
  if (Status s = FindBearing(bearing_name, &bearing); !s.ok()) {
    err << "diagctl fidelity: " << s.message() << "\n";
    return kExitUsage;
  }

  const std::string db_path = a.Get("db", "deploy/default.db");
  DatabaseOptions dbo;
  dbo.read_only = true;
  dbo.create_if_missing = false;
  std::unique_ptr<Database> db;
  if (Status s = Database::Open(db_path, dbo, &db); !s.ok()) {
    err << "diagctl fidelity: " << db_path << ": " << s.message() << "\n";
    return kExitFailure;
  }
  std::shared_ptr<const Build> build;
  const Status bs = a.Has("version") ? Build::LoadVersion(db.get(), a.Get("version"), &build)
                                     : Build::LoadActive(db.get(), bearing_name, &build);
  if (!bs.ok()) {
    err << "diagctl fidelity: " << db_path << ": "
        << (a.Has("version") ? "version '" + a.Get("version") + "'" : "bearing " + bearing_name)
        << ": " << bs.message() << "\n";
    return kExitFailure;
  }
  // The features of the real windows are computed for the build's bearing.
  bearing = build->bearing();

  const bool json = a.Has("json");
  int exit_code = kExitOk;
  const Matcher matcher(build);  // for each window's fit ratio at the recording's location
  FeatureExtractor fx;
  std::vector<FidelityRecord> records;
  std::vector<ReferenceFault> refs;  // records[i]'s condition, for its simulated band shares
  for (const ManifestEntry& e : entries) {
    FidelityRecord r;
    r.file = e.file;
    r.location = e.location;
    r.width_mm = e.width_mm;
    RecordingFeatures rf;
    if (Status s = ManifestRecordingFeatures(e, data_dir, a.Get("channel", "DE"), window_s, bearing,
                                             &fx, &rf);
        !s.ok()) {
      err << "diagctl fidelity: " << s.message() << "\n";
      exit_code = kExitFailure;
      continue;
    }
    r.rpm = rf.rpm;
    r.windows = rf.windows;
    r.failed_windows = rf.failed_windows;
    r.real = FidelityFeatures(rf.median.data());
    // The recording's condition (an outer pit's position among it), for the rows it is
    // compared with and its simulated band shares.
    ReferenceFault ref;
    if (Status s = ManifestReferenceFault(e, r.rpm, &ref); !s.ok()) {
      err << "diagctl fidelity: " << e.file << ": " << s.message() << "\n";
      exit_code = kExitFailure;
      continue;
    }
    if (Status s = FindSimulatedReference(build->conditions(), e.location, e.width_mm,
                                          ref.angle_deg, r.rpm, neighbours, &r.sim);
        !s.ok()) {
      err << "diagctl fidelity: " << e.file << ": build " << build->version() << ": " << s.message()
          << "\n";
      exit_code = kExitFailure;
      continue;
    }
    ComputeRatios(&r);
    r.fit_ratio = MedianFitRatioAt(matcher, e.location, r.rpm, rf.window_features);
    r.band_real = rf.band_share_median;
    r.floor_real_g = rf.floor_median_g;
    r.rms_real_g = rf.rms_median_g;
    refs.push_back(ref);
    records.push_back(std::move(r));
  }
  if (band_seeds > 0 && !records.empty()) {
    if (Status s = SimulatedSignalShape(*build, band_seeds, window_s, refs, &records); !s.ok()) {
      err << "diagctl fidelity: simulated records (bands, floor): " << s.message() << "\n";
      exit_code = kExitFailure;
    }
  }
  if (json) {
    for (const FidelityRecord& r : records) out << RecordJson(r) << "\n";
  }
  const std::vector<FidelitySummary> summaries = Summarise(records);
  if (json) {
    for (const FidelitySummary& s : summaries) out << SummaryJson(s) << "\n";
  } else {
    out << "database " << db_path << ", build " << build->version() << ", " << neighbours
        << " nearest-width rows per recording\n\n"
        << FidelityText(records, summaries);
  }
  return exit_code;
}

}  // namespace bdx
