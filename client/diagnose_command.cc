// diagctl diagnose FILE... : every non-overlapping window of each recording through diagd.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/answer_text.h"
#include "client/commands.h"
#include "client/evidence_plots.h"
#include "client/recording_diagnosis.h"
#include "client/windowing.h"

namespace bdx {
namespace {

// The answer's range codes spanned, as a JSON array and as text ("1-7", "2,3").
std::string CodesJson(const bearingdx::v1::DiagnoseResponse& r) {
  JsonArray j;
  for (int c : r.range_codes_spanned()) j.Add(c);
  return j.str();
}

std::string CodesText(const bearingdx::v1::DiagnoseResponse& r) {
  const auto& c = r.range_codes_spanned();
  if (c.empty()) return "?";
  bool contiguous = true;
  for (int k = 1; k < c.size(); ++k) contiguous &= c[k] == c[k - 1] + 1;
  if (contiguous && c.size() > 2)
    return std::to_string(c[0]) + "-" + std::to_string(c[c.size() - 1]);
  std::string t;
  for (int v : c) {
    if (!t.empty()) t += ',';
    t += std::to_string(v);
  }
  return t;
}

namespace pb = bearingdx::v1;

std::string BaseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

const CommandSpec& Spec() {
  static const CommandSpec kSpec = {
      "diagnose",
      "FILE... [--rpm R] [--fs HZ] [--channel DE | --variable NAME] [--window-s S] [--json]\n"
      "    [--plot DIR [--plot-windows]]",
      "Reads each recording (CWRU .mat, CSV, WAV), cuts it into non-overlapping windows and\n"
      "asks diagd where the bearing is damaged and how badly. The sample rate comes from the\n"
      "file, else --fs, else a MANIFEST.tsv beside the file that lists it (CWRU .mat files\n"
      "carry no rate); the shaft speed from --rpm, else the file (CWRU X<nnn>RPM), else that\n"
      "manifest.\n"
      "--json prints one JSON object per window (file, window, start_s, location\n"
      "none|inner|outer|ball, range_code, width_mm, range_min_mm, range_max_mm, distance,\n"
      "confidence, db_version, ...; a failed window has error and code instead), then one\n"
      "summary object per file WITHOUT a \"window\" key (majority location and votes).\n"
      "--plot DIR asks the server for each answer's evidence and draws, per file, the most\n"
      "confident window of the majority location as DIR/STEM-envelope.{png,svg} (envelope\n"
      "spectrum with BPFO, BPFI +/- shaft, 2xBSF, FTF and shaft lines), STEM-waveforms (raw,\n"
      "AR residual, EVA output) and STEM-spectrum (the band the envelope used); with\n"
      "--plot-windows also STEM-wN-* for every window N.\n"
      "Exit: 0 every window answered, 1 a file or window failed, 2 usage, 3 unreachable.",
      {{"rpm", "R", "shaft speed, rpm (overrides the file's)"},
       {"nominal-rpm", "R",
        "no tachometer: the machine's nominal speed, rpm; the server estimates the speed "
        "within +/-10 % from the shaft and fault-line families (used when neither --rpm nor "
        "the file gives one)"},
       {"fs", "HZ", "sample rate when the file does not give one"},
       {"channel", "CH", "CWRU channel: DE (drive end, default), FE or BA"},
       {"variable", "NAME", ".mat: the variable holding the signal (default: CWRU's naming)"},
       {"fs-variable", "NAME", ".mat: the scalar variable holding the sample rate, Hz"},
       {"rpm-variable", "NAME", ".mat: the scalar variable holding the shaft speed, rpm"},
       {"window-s", "S", "window length, s (default 1)"},
       {"bearing", "B", "bearing designation (default 6205-2RS)"},
       {"db-version", "V", "database build to match against (default: the active one)"},
       {"mode", "M", "match on 'indices' (the paper) or 'indices+envelope' (default)"},
       {"asset", "ID", "registered asset (diagctl asset register): its baseline serves"},
       {"json", "", "JSON lines output"},
       {"plot", "DIR", "write PNG and SVG figures of the evidence to DIR"},
       {"plot-windows", "", "with --plot: figures of every window, not only one per file"}}};
  return kSpec;
}

}  // namespace

int RunDiagnose(const ClientOptions& options, const Args& args, std::ostream& out,
                std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, Spec(), out, err, &a, &code)) return code;
  RecordingOptions ropt;
  double window_s = 1;
  Status s = a.GetDouble("rpm", 0, 1e-9, 1e6, &ropt.shaft_speed_rpm);
  if (s.ok()) s = a.GetDouble("nominal-rpm", 0, 1e-9, 1e6, &ropt.nominal_shaft_speed_rpm);
  if (s.ok()) s = a.GetDouble("fs", 0, 1e-9, 1e9, &ropt.sample_rate_hz);
  if (s.ok()) s = a.GetDouble("window-s", 1, 1e-3, 600, &window_s);
  if (!s.ok()) {
    err << "diagctl: " << s.message() << "\n";
    return kExitUsage;
  }
  ropt.channel = a.Get("channel", "DE");
  ropt.variable = a.Get("variable");
  ropt.fs_variable = a.Get("fs-variable");
  ropt.rpm_variable = a.Get("rpm-variable");
  if (a.positionals().empty()) {
    err << "diagctl diagnose: no FILE given (see diagctl diagnose --help)\n";
    return kExitUsage;
  }
  WindowRequestTemplate tmpl;
  tmpl.bearing = a.Get("bearing");
  tmpl.database_version = a.Get("db-version");
  tmpl.asset_id = a.Get("asset");
  tmpl.nominal_shaft_speed_rpm = ropt.nominal_shaft_speed_rpm;
  const std::string mode = a.Get("mode", "indices+envelope");
  if (mode == "indices") {
    tmpl.match_mode = pb::MATCH_MODE_INDICES;
  } else if (mode == "indices+envelope") {
    tmpl.match_mode = pb::MATCH_MODE_INDICES_AND_ENVELOPE;
  } else {
    err << "diagctl: --mode must be 'indices' or 'indices+envelope', got '" << mode << "'\n";
    return kExitUsage;
  }
  const bool json = a.Has("json");
  PlotOptions plot;
  plot.dir = a.Get("plot");
  const bool plot_windows = a.Has("plot-windows");
  if (plot_windows && plot.dir.empty()) {
    err << "diagctl: --plot-windows needs --plot DIR\n";
    return kExitUsage;
  }
  tmpl.include_evidence = !plot.dir.empty();

  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);

  int exit_code = kExitOk;
  for (const std::string& file : a.positionals()) {
    Recording rec;
    if (Status ls = LoadRecording(file, ropt, &rec); !ls.ok()) {
      if (json) {
        out << JsonObject()
                   .Add("file", file)
                   .Add("error", ls.message())
                   .Add("code", std::string(StatusCodeToString(ls.code())))
                   .str()
            << "\n";
      } else {
        err << "diagctl: " << ls.message() << "\n";
      }
      exit_code = kExitFailure;
      continue;
    }
    const std::vector<WindowSpan> spans =
        CutWindows(rec.samples_g.size(), rec.sample_rate_hz, window_s);
    std::map<std::string, int> votes;
    std::map<std::string, std::vector<double>> widths_mm;  // per answered location
    std::map<std::string, std::vector<int>> codes;
    std::map<std::string, int> determined;  // per answered location: windows of known size
    int failed = 0;
    EvidenceFlagTally flags;
    OuterPositionTally outer_positions;
    std::string db_version;
    RepresentativeWindow shown;
    std::vector<std::string> plot_files;
    // Figures of one answer; a failure (an unwritable DIR) fails the command, not the window.
    auto draw = [&](const pb::DiagnoseResponse& r, const std::string& name,
                    const std::string& title) {
      plot.name = name;
      if (Status ps = PlotResponse(r, title, plot, &plot_files); !ps.ok()) {
        err << "diagctl: --plot: " << ps.message() << "\n";
        exit_code = kExitFailure;
      }
    };
    // Text mode: a run of windows failing with the same error (a bearing without a build, a
    // speed outside the database) is printed once, then summed up in one line.
    std::string repeated_error;
    size_t repeat_first = 0, repeats = 0;
    auto end_repeats = [&]() {
      if (repeats > 0) {
        out << file << " windows " << repeat_first << "-" << repeat_first + repeats - 1
            << ": the same error\n";
      }
      repeated_error.clear();
      repeats = 0;
    };
    grpc::Status st = DiagnoseWindows(
        stub.get(), options, rec, spans, tmpl, [&](size_t i, const pb::DiagnoseResponse& r) {
          const double start_s = spans[i].start / rec.sample_rate_hz;
          const grpc::Status ws(static_cast<grpc::StatusCode>(r.error_code()), r.error_message());
          const std::string error = r.error_code() != 0 ? FormatStatus(ws) : "";
          if (error.empty() || error != repeated_error) end_repeats();
          if (r.error_code() != 0) {
            ++failed;
            if (json) {
              out << JsonObject()
                         .Add("file", file)
                         .Add("window", static_cast<int64_t>(i))
                         .Add("start_s", start_s)
                         .Add("error", r.error_message())
                         .Add("code", FormatStatus(grpc::Status(ws.error_code(), "")))
                         .str()
                  << "\n";
            } else if (error == repeated_error) {
              if (repeats++ == 0) repeat_first = i;
            } else {
              out << file << " window " << i << ": error " << error << "\n";
              repeated_error = error;
            }
            return;
          }
          const std::string loc = LocationName(r.location());
          ++votes[loc];
          widths_mm[loc].push_back(r.width_mm());
          codes[loc].push_back(r.range_code());
          determined[loc] += r.size_determined();
          flags.Add(r);
          outer_positions.Add(r);
          db_version = r.database_version();
          if (tmpl.include_evidence) shown.Add(i, r);
          if (plot_windows) {
            char title[64];
            std::snprintf(title, sizeof title, " window %zu [%.2f s]: ", i, start_s);
            draw(r, PlotStem(file) + "-w" + std::to_string(i),
                 BaseName(file) + title + AnswerSummary(r));
          }
          if (json) {
            out << JsonObject()
                       .Add("file", file)
                       .Add("window", static_cast<int64_t>(i))
                       .Add("start_s", start_s)
                       .Add("duration_s", spans[i].length / rec.sample_rate_hz)
                       .Add("location", loc)
                       .Add("range_code", r.range_code())
                       .Add("width_mm", r.width_mm())
                       .Add("width_low_mm", r.width_low_mm())
                       .Add("width_high_mm", r.width_high_mm())
                       .Add("size_determined", r.size_determined())
                       .AddRaw("range_codes_spanned", CodesJson(r))
                       .Add("fit_ratio", r.has_fit_ratio() ? r.fit_ratio() : std::nan(""))
                       .Add("outer_position_deg", r.outer_position_deg())
                       .Add("range_min_mm", r.range_min_mm())
                       .Add("range_max_mm", r.range_max_mm())
                       .Add("distance", r.distance())
                       .Add("confidence", r.confidence())
                       .Add("basis", BasisName(r.decision_basis()))
                       .Add("evidence_disagrees", r.evidence_disagrees())
                       .Add("kurtosis_residual", r.kurtosis_residual())
                       .Add("db_version", r.database_version())
                       .Add("rpm", rec.shaft_speed_rpm)
                       .Add("fs_hz", rec.sample_rate_hz)
                       .Add("matched_rpm", r.matched_shaft_speed_rpm())
                       .Add("estimated_shaft_speed_rpm", r.estimated_shaft_speed_rpm())
                       .Add("speed_estimate_confidence", r.speed_estimate_confidence())
                       .Add("low_confidence", LowConfidence(r))
                       .Add("reason", ReasonText(r))
                       .Add("bpfo_hz", r.envelope().bpfo_hz())
                       .Add("bpfi_hz", r.envelope().bpfi_hz())
                       .Add("bsf_hz", r.envelope().bsf_hz())
                       .Add("ftf_hz", r.envelope().ftf_hz())
                       .Add("shaft_hz", r.envelope().shaft_hz())
                       .Add("bpfo_ratio", r.envelope().bpfo())
                       .Add("bpfi_ratio", r.envelope().bpfi())
                       .Add("bpfi_sideband_ratio", r.envelope().bpfi_sidebands())
                       .Add("bsf2_ratio", r.envelope().bsf2())
                       .Add("ftf_ratio", r.envelope().ftf())
                       .Add("shaft_ratio", r.envelope().shaft())
                       .Add("wideband_rate_hz", r.wideband().sample_rate_hz())
                       .Add("wideband_band_low_hz", r.wideband().band_low_hz())
                       .Add("wideband_band_high_hz", r.wideband().band_high_hz())
                       .Add("wideband_bpfo_ratio", r.wideband().bpfo())
                       .Add("wideband_bpfi_ratio", r.wideband().bpfi())
                       .Add("wideband_bsf2_ratio", r.wideband().bsf2())
                       .Add("wideband_kurtosis_residual", r.wideband().kurtosis_residual())
                       .Add("lines_from_wideband", r.lines_from_wideband())
                       .Add("impacts_at_shaft_rate", r.impacts_at_shaft_rate())
                       .Add("race_line_on_shaft_comb", r.race_line_on_shaft_comb())
                       .Add("inner_line_on_shaft_comb", r.inner_line_on_shaft_comb())
                       .Add("integer_order_comb", r.shaft_comb().integer_orders())
                       .Add("half_order_comb", r.shaft_comb().half_orders())
                       .Add("processing_ms", r.processing_ms())
                       .Add("asset_baseline_id", r.asset_baseline_id())
                       .str()
                << "\n";
          } else {
            char line[512];
            if (loc == "none") {
              std::snprintf(line, sizeof line,
                            "%s window %zu [%.2f s]: none (%s), distance %.3f, "
                            "confidence %.3f, by %s\n",
                            file.c_str(), i, start_s, NoneText(r), r.distance(), r.confidence(),
                            BasisName(r.decision_basis()).c_str());
            } else if (!r.size_determined()) {
              // The signatures do not tell the size apart, or the model does not describe
              // the window: no single confident code.
              const std::string why = r.range_codes_spanned_size() > 1
                                          ? "codes " + CodesText(r)
                                          : "outside the model, nearest code " + CodesText(r);
              std::snprintf(line, sizeof line,
                            "%s window %zu [%.2f s]: %s, size not determined: %s "
                            "(width %.3f-%.3f mm, median %.4f mm), distance %.3f, confidence "
                            "%.3f, by %s%s\n",
                            file.c_str(), i, start_s, loc.c_str(), why.c_str(), r.width_low_mm(),
                            r.width_high_mm(), r.width_mm(), r.distance(), r.confidence(),
                            BasisName(r.decision_basis()).c_str(),
                            r.evidence_disagrees() ? " (indices and envelope disagree)" : "");
            } else {
              std::snprintf(line, sizeof line,
                            "%s window %zu [%.2f s]: %s, code %d [%.3g-%.3g mm), width %.4f mm "
                            "(%.3f-%.3f), distance %.3f, confidence %.3f, by %s%s\n",
                            file.c_str(), i, start_s, loc.c_str(), r.range_code(), r.range_min_mm(),
                            r.range_max_mm(), r.width_mm(), r.width_low_mm(), r.width_high_mm(),
                            r.distance(), r.confidence(), BasisName(r.decision_basis()).c_str(),
                            r.evidence_disagrees() ? " (indices and envelope disagree)" : "");
            }
            out << line;
            out << "    "
                << (LowConfidence(r) ? "LOW CONFIDENCE (another location is nearly as "
                                       "close; confirm before acting). "
                                     : "")
                << ReasonText(r) << "\n    evidence: " << EvidenceText(r) << "\n";
            if (const std::string b = BaselineText(r); !b.empty())
              out << "    baseline: " << b << "\n";
            if (const std::string p = OuterPositionText(r); !p.empty()) out << "    " << p << "\n";
            if (const std::string f = ModelFitText(r); !f.empty()) out << "    " << f << "\n";
          }
        });
    end_repeats();
    std::string majority = "";
    int best = 0;
    for (const auto& [loc, n] : votes) {
      if (n > best) {
        best = n;
        majority = loc;
      }
    }
    // The recording's size: the median over the windows that gave the majority location.
    const MedianSize size = majority.empty() || majority == "none"
                                ? MedianSize()
                                : MedianOfWindows(widths_mm[majority], codes[majority]);
    if (!st.ok()) {
      err << "diagctl: " << file << ": " << FormatStatus(st) << "\n";
      exit_code = std::max(exit_code, ExitCodeForStatus(st));
    }
    if (failed > 0) exit_code = std::max(exit_code, static_cast<int>(kExitFailure));
    size_t shown_window = 0;
    if (const pb::DiagnoseResponse* r = shown.For(majority, &shown_window)) {
      draw(*r, PlotStem(file),
           BaseName(file) + " window " + std::to_string(shown_window) + ": " + AnswerSummary(*r));
    } else if (tmpl.include_evidence && best > 0) {
      err << "diagctl: --plot: " << file
          << ": the server returned no evidence (a diagd older than include_evidence?)\n";
      exit_code = kExitFailure;
    }
    if (json) {
      JsonObject vote_json;
      for (const auto& [loc, n] : votes) vote_json.Add(loc, n);
      JsonObject summary;
      summary.Add("file", file)
          .Add("summary", true)
          .Add("windows", static_cast<int64_t>(spans.size()))
          .Add("failed_windows", failed)
          .Add("location", majority.empty() ? "unknown" : majority)
          .AddRaw("votes", vote_json.str());
      if (size.windows > 0) {
        summary.Add("width_mm_median", size.width_mm)
            .Add("range_code_median", size.range_code)
            .Add("size_determined_windows", static_cast<int64_t>(determined[majority]));
      }
      if (majority == "outer" && !outer_positions.Text().empty()) {
        JsonObject placed;
        for (const auto& [clock, n] : outer_positions.placed()) placed.Add(clock, n);
        summary.AddRaw("outer_position_windows", placed.str())
            .Add("outer_position_undetermined_windows",
                 static_cast<int64_t>(outer_positions.undetermined()));
      }
      flags.AddJson(&summary);
      summary.Add("db_version", db_version)
          .Add("rpm", rec.shaft_speed_rpm)
          .Add("fs_hz", rec.sample_rate_hz);
      if (!st.ok()) summary.Add("error", FormatStatus(st));
      if (!plot_files.empty()) summary.Add("plot_dir", plot.dir).Add("plot_stem", PlotStem(file));
      out << summary.str() << "\n";
    } else {
      if (majority.empty()) {
        if (spans.empty()) {
          out << file << ": no window (the recording is shorter than one " << window_s
              << "-s window)\n";
        } else {
          out << file << ": no window answered (" << failed << " of " << spans.size()
              << " failed)\n";
        }
        continue;
      }
      out << file << ": " << majority << " in " << best << " of " << spans.size() << " windows";
      if (size.windows > 0) {
        // The windows' median size, said as firmly as the windows said it.
        char buf[160];
        if (determined[majority] == 0) {
          std::snprintf(buf, sizeof buf,
                        ", size not determined in any window (their median width %.4f mm, code %d)",
                        size.width_mm, size.range_code);
        } else {
          std::snprintf(buf, sizeof buf,
                        ", median width %.4f mm (code %d; size determined in %d of %zu windows)",
                        size.width_mm, size.range_code, determined[majority], size.windows);
        }
        out << buf;
      }
      if (majority == "outer") {
        if (const std::string p = outer_positions.Text(); !p.empty()) out << "; " << p;
      }
      if (failed) out << " (" << failed << " failed)";
      out << flags.Text(spans.size());
      if (votes.size() > 1) {
        out << "; votes:";
        for (const auto& [loc, n] : votes) out << " " << loc << " " << n;
      }
      out << "\n";
      if (!plot_files.empty()) {
        out << "    plots: " << plot_files.size() << " files in " << plot.dir << " ("
            << PlotStem(file) << "-envelope.png, ...; window " << shown_window << " shown)\n";
      }
    }
  }
  return exit_code;
}

}  // namespace bdx
