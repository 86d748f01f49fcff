// diagctl evaluate MANIFEST.tsv: every recording of a labelled manifest through diagd.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/answer_text.h"
#include "client/commands.h"
#include "client/evaluation.h"
#include "client/evidence_plots.h"
#include "client/recording_diagnosis.h"
#include "client/report.h"
#include "engine/core/range_table.h"
#include "engine/io/file_util.h"
#include "engine/io/manifest.h"
#include "proto/location_convert.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

Location FromProto(pb::Location l) {
  Location out = Location::kNone;
  return LocationFromProto(l, &out) ? out : Location::kNone;
}

// Figures of the file's most confident window of its majority location, under
// report_dir/plots; their paths relative to report_dir go to f->plots.
Status PlotMajorityWindow(const RepresentativeWindow& shown, const int counts[kLocationCount],
                          const std::string& report_dir, ReportFile* f) {
  int majority = 0;
  for (int k = 1; k < kLocationCount; ++k) {
    if (counts[k] > counts[majority]) majority = k;
  }
  const std::string name(LocationToString(static_cast<Location>(majority + 1)));
  const pb::DiagnoseResponse* r = shown.For(name, &f->plotted_window);
  if (r == nullptr) return Status::Ok();
  PlotOptions plot;
  plot.dir = (std::filesystem::path(report_dir) / "plots").string();
  plot.name = PlotStem(f->file);
  plot.svg = false;
  std::vector<std::string> written;
  BDX_RETURN_IF_ERROR(PlotResponse(
      *r, f->file + " window " + std::to_string(f->plotted_window) + ": " + AnswerSummary(*r), plot,
      &written));
  for (const std::string& path : written) {
    f->plots.push_back("plots/" + std::filesystem::path(path).filename().string());
  }
  return Status::Ok();
}

}  // namespace

int RunEvaluate(const ClientOptions& options, const Args& args, std::ostream& out,
                std::ostream& err) {
  static const CommandSpec kSpec = {
      "evaluate",
      "MANIFEST.tsv [--data-dir DIR] [--bearing B] [--window-s S] [--json] [--report DIR]",
      "Diagnoses every window of every recording in a manifest (the format of the CWRU\n"
      "MANIFEST.tsv: the columns file, location, diameter_mm, rpm and sample_rate_hz are\n"
      "required; a column bearing names each file's bearing, else --bearing, else the\n"
      "server's default; a .mat file's signal is its de_variable when that column is there,\n"
      "else the CWRU naming) and reports\n"
      "per-class location accuracy (windows, and files by majority vote), range-code accuracy\n"
      "and mean |width error| among correctly located fault windows, the healthy false-alarm\n"
      "rate and the confusion matrix. The truth range code comes from the manifest width\n"
      "through the paper's intervals (0.1778 mm -> 2, 0.3556 -> 3, 0.5334 -> 5).\n"
      "Rate: the file's, else the manifest's; speed: the file's, else the manifest's.\n"
      "--report DIR also writes DIR/index.html (per-class accuracy, confusion matrix, true vs\n"
      "estimated width scatter, per-file table) with each file's figures (envelope spectrum,\n"
      "waveforms, spectrum of its most confident majority window) under DIR/plots; no\n"
      "network or scripts needed to view it.",
      {{"data-dir", "DIR", "folder of the recordings (default: the manifest's folder)"},
       {"bearing", "B", "bearing of every file without a bearing column (default: 6205-2RS)"},
       {"window-s", "S", "window length, s (default 1)"},
       {"channel", "CH", "CWRU channel (default DE)"},
       {"db-version", "V", "database build to match against (default: the active one)"},
       {"mode", "M",
        "'indices' (the paper), 'indices+envelope' (default) or 'both' (side by side)"},
       {"json", "", "print the report as one JSON object"},
       {"report", "DIR", "write an HTML report with figures to DIR/index.html"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl evaluate: give exactly one MANIFEST.tsv (see --help)\n";
    return kExitUsage;
  }
  double window_s = 1;
  if (Status s = a.GetDouble("window-s", 1, 1e-3, 600, &window_s); !s.ok()) {
    err << "diagctl: " << s.message() << "\n";
    return kExitUsage;
  }
  WindowRequestTemplate tmpl;
  tmpl.database_version = a.Get("db-version");
  tmpl.bearing = a.Get("bearing");
  const std::string mode = a.Get("mode", "indices+envelope");
  std::vector<std::pair<std::string, pb::MatchMode>> modes;
  if (mode == "indices" || mode == "both") modes.emplace_back("indices", pb::MATCH_MODE_INDICES);
  if (mode == "indices+envelope" || mode == "both") {
    modes.emplace_back("indices+envelope", pb::MATCH_MODE_INDICES_AND_ENVELOPE);
  }
  if (modes.empty()) {
    err << "diagctl: --mode must be 'indices', 'indices+envelope' or 'both'\n";
    return kExitUsage;
  }
  const std::string manifest_path = a.positionals()[0];
  std::vector<ManifestEntry> entries;
  if (Status s = ReadManifest(manifest_path, &entries); !s.ok()) {
    err << "diagctl evaluate: " << s.message() << "\n";
    return kExitFailure;
  }
  const std::string data_dir =
      a.Get("data-dir", std::filesystem::path(manifest_path).parent_path().string());
  const bool json = a.Has("json");
  ReportOptions report;
  report.dir = a.Get("report");
  report.title = "bearingdx evaluation of " + manifest_path;
  report.subtitle = "mode " + modes[0].first + ", windows of " + a.Get("window-s", "1") + " s";
  if (!report.dir.empty() && modes.size() > 1) {
    err << "diagctl: --report takes one --mode, not 'both'\n";
    return kExitUsage;
  }
  tmpl.include_evidence = !report.dir.empty();
  std::vector<ReportFile> report_files;

  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);
  const RangeTable ranges = RangeTable::PaperDefault();

  int exit_code = kExitOk;
  std::vector<Evaluation> evals(modes.size());
  std::vector<JsonArray> files_json(modes.size());
  std::vector<std::ostringstream> file_lines(modes.size());  // per mode, printed after
  // Each recording is read once and diagnosed in every mode asked for.
  for (const ManifestEntry& e : entries) {
    const std::string path = (std::filesystem::path(data_dir) / e.file).string();
    int truth_code = 0;
    if (e.location != Location::kNone) {
      RangeCode rc;
      if (Status s = ranges.CodeForWidth(e.width_mm, &rc); s.ok()) truth_code = rc.code;
    }
    // An outer fault's position, when the manifest gives one (NaN: not scored).
    double truth_angle_deg = std::nan("");
    if (e.location == Location::kOuterRace && !e.outer_position.empty() &&
        !OuterPositionAngleDeg(e.outer_position, &truth_angle_deg).ok()) {
      truth_angle_deg = std::nan("");
    }
    ReadOptions read;
    read.channel = a.Get("channel", "DE");
    read.sample_rate_hz = e.sample_rate_hz;
    // The manifest names the drive-end signal of a .mat file; another channel is found by the
    // CWRU naming.
    const std::string extension = AsciiLower(std::filesystem::path(e.file).extension().string());
    if (extension == ".mat" && !a.Has("channel") && !e.de_variable.empty()) {
      read.variable = e.de_variable;
    }
    WindowRequestTemplate file_tmpl = tmpl;
    if (!e.bearing.empty()) file_tmpl.bearing = e.bearing;
    Recording rec;
    if (Status s = ReadSignalFile(path, read, &rec); !s.ok()) {
      err << "diagctl evaluate: " << s.message() << "\n";
      exit_code = kExitFailure;
      continue;
    }
    if (!(rec.sample_rate_hz > 0)) rec.sample_rate_hz = e.sample_rate_hz;
    if (!(rec.shaft_speed_rpm > 0)) rec.shaft_speed_rpm = e.rpm;
    const auto spans = CutWindows(rec.samples_g.size(), rec.sample_rate_hz, window_s);
    for (size_t m = 0; m < modes.size(); ++m) {
      file_tmpl.match_mode = modes[m].second;
      std::vector<WindowOutcome> outcomes;
      RepresentativeWindow shown;
      grpc::Status st = DiagnoseWindows(
          stub.get(), options, rec, spans, file_tmpl, [&](size_t i, const pb::DiagnoseResponse& r) {
            if (r.error_code() != 0) return;  // counted below with the unanswered ones
            if (tmpl.include_evidence) shown.Add(i, r);
            outcomes.push_back(
                {FromProto(r.location()), r.range_code(), r.width_mm(), r.width_low_mm(),
                 r.width_high_mm(), r.size_determined(), r.outer_position_deg(),
                 std::apply(CarriesClearLine, DecidedLineRatios(r)), r.evidence_disagrees(),
                 r.has_fit_ratio() ? r.fit_ratio() : std::nan(""),
                 r.wideband().sample_rate_hz() > 0, r.lines_from_wideband()});
          });
      if (!st.ok()) {
        err << "diagctl evaluate: " << e.file << ": " << FormatStatus(st) << "\n";
        if (ExitCodeForStatus(st) == kExitUnreachable) return kExitUnreachable;
        exit_code = kExitFailure;
      }
      // Windows answered with an error or not at all (stream cut short) count as failed.
      const int64_t failed =
          static_cast<int64_t>(spans.size()) - static_cast<int64_t>(outcomes.size());
      evals[m].AddFile(e.file, e.location, e.width_mm, truth_code, outcomes, failed,
                       truth_angle_deg);
      int counts[kLocationCount] = {0, 0, 0, 0};
      for (const WindowOutcome& o : outcomes) ++counts[LocationIndex(o.location)];
      const MedianSize size = LocatedMedianSize(e.location, outcomes);
      if (tmpl.include_evidence) {
        ReportFile f;
        f.file = e.file;
        f.truth = e.location;
        f.truth_width_mm = e.width_mm;
        f.truth_code = truth_code;
        f.windows = static_cast<int64_t>(spans.size());
        f.failed_windows = failed;
        for (int k = 0; k < kLocationCount; ++k) f.votes[k] = counts[k];
        f.size = size;
        if (Status ps = PlotMajorityWindow(shown, counts, report.dir, &f); !ps.ok()) {
          err << "diagctl evaluate: --report: " << ps.message() << "\n";
          return kExitFailure;
        }
        report_files.push_back(std::move(f));
      }
      if (json) {
        JsonObject f;
        f.Add("file", e.file)
            .Add("truth", LocationToString(e.location))
            .Add("truth_width_mm", e.width_mm)
            .Add("truth_range_code", truth_code)
            .Add("windows", static_cast<int64_t>(spans.size()))
            .Add("failed_windows", failed)
            .Add("none", counts[0])
            .Add("inner", counts[1])
            .Add("outer", counts[2])
            .Add("ball", counts[3]);
        if (size.windows > 0) {
          f.Add("width_mm_median", size.width_mm).Add("range_code_median", size.range_code);
        }
        files_json[m].AddRaw(f.str());
      } else {
        char line[256];
        std::snprintf(line, sizeof line,
                      "%-34s truth %-5s code %d: none %d inner %d outer %d ball %d (failed %lld)",
                      e.file.c_str(), std::string(LocationToString(e.location)).c_str(), truth_code,
                      counts[0], counts[1], counts[2], counts[3], static_cast<long long>(failed));
        file_lines[m] << line;
        if (size.windows > 0) {
          std::snprintf(line, sizeof line, "; median width %.3f mm (code %d)", size.width_mm,
                        size.range_code);
          file_lines[m] << line;
        }
        file_lines[m] << "\n";
      }
    }
  }
  if (!report.dir.empty()) {
    if (Status rs = WriteReport(evals[0], report_files, report); !rs.ok()) {
      err << "diagctl evaluate: --report: " << rs.message() << "\n";
      return kExitFailure;
    }
    err << "diagctl evaluate: report written to " << report.dir << "/index.html\n";
  }
  for (size_t m = 0; m < modes.size(); ++m) {
    if (evals[m].FailedWindows() > 0) exit_code = kExitFailure;
    if (json) continue;
    if (modes.size() > 1) out << "==== mode " << modes[m].first << " ====\n";
    out << file_lines[m].str() << "\n" << evals[m].ToText() << (modes.size() > 1 ? "\n" : "");
  }
  // One report: {... , "files": [...]}; with --mode both {"indices": ..., "indices+envelope": ...}.
  auto report_json = [&](size_t m) {
    std::string report = evals[m].ToJson();
    report.pop_back();
    return report + ",\"files\":" + files_json[m].str() + "}";
  };
  if (json && modes.size() == 1) {
    out << report_json(0) << "\n";
  } else if (json) {
    out << "{\"" << modes[0].first << "\":" << report_json(0) << ",\"" << modes[1].first
        << "\":" << report_json(1) << "}\n";
  } else if (modes.size() > 1) {
    out << "side by side (window level)         indices  indices+envelope\n";
    auto row = [&](const char* what, double x, double y, const char* unit) {
      char line[160];
      const bool mm = std::string(unit) == " mm";
      std::snprintf(line, sizeof line,
                    mm ? "  %-32s %7.3f%s %9.3f%s\n" : "  %-32s %7.1f%s %9.1f%s\n", what, x, unit,
                    y, unit);
      out << line;
    };
    const Evaluation& p = evals[0];
    const Evaluation& d = evals[1];
    row("location, all windows", 100 * p.OverallWindowAccuracy(), 100 * d.OverallWindowAccuracy(),
        " %");
    for (Location l : {Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
      const std::string what = "location, " + std::string(LocationToString(l));
      row(what.c_str(), 100 * p.WindowAccuracy(l), 100 * d.WindowAccuracy(l), " %");
    }
    row("healthy false alarms", 100 * p.HealthyFalseAlarmRate(), 100 * d.HealthyFalseAlarmRate(),
        " %");
    row("range code (located windows)", 100 * p.RangeCodeAccuracy(), 100 * d.RangeCodeAccuracy(),
        " %");
    row("mean |width error|", p.MeanWidthErrorMm(), d.MeanWidthErrorMm(), " mm");
    row("true width inside interval", 100 * p.WidthIntervalCoverage(),
        100 * d.WidthIntervalCoverage(), " %");
    row("range code (file median)", 100 * p.FileRangeCodeAccuracy(),
        100 * d.FileRangeCodeAccuracy(), " %");
    row("mean |width error| (file median)", p.FileMedianWidthErrorMm(), d.FileMedianWidthErrorMm(),
        " mm");
  }
  return exit_code;
}

}  // namespace bdx
