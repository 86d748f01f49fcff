// diagctl asset register|list|show|history: assets' healthy baselines and their diagnosis
// history on diagd (bearingdx.v1.Assets).
#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bearingdx/v1/assets.grpc.pb.h"
#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/commands.h"
#include "client/recording_diagnosis.h"
#include "client/windowing.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

// A baseline request stays under diagd's default 16 MiB message limit.
constexpr size_t kMaxBaselineSamples = 3'000'000;

const char kAssetUsage[] =
    "usage: diagctl asset register ID --bearing B --baseline FILE [--rpm R] [--fs HZ]\n"
    "       diagctl asset list [--json]\n"
    "       diagctl asset show ID [--json]\n"
    "       diagctl asset history ID [--limit N] [--json]\n"
    "'diagctl asset SUBCOMMAND --help' describes each.\n";

const CommandSpec kRegisterSpec = {
    "asset register",
    "ID --bearing B --baseline FILE [--rpm R] [--fs HZ] [--window-s S] [--json]",
    "Registers a machine's healthy baseline: FILE (a recording of the machine in health, read\n"
    "as diagnose reads it) is cut into windows, and diagd fits the AR model that prewhitens\n"
    "every later window of ID, the distribution of the healthy indices and envelope ratios,\n"
    "and the asset's detection thresholds (max of the global ones and the healthy p99 times a\n"
    "margin). 'diagnose --asset ID' then uses them and adds each answer to 'asset history ID'.\n"
    "At least 3 windows are needed; at most 3,000,000 samples are sent (the rest is left out).\n"
    "Needs the admin token when diagd has one.",
    {{"bearing", "B", "bearing designation (default 6205-2RS)"},
     {"baseline", "FILE", "healthy recording (.mat/.csv/.wav)"},
     {"rpm", "R", "shaft speed, rpm (overrides the file's)"},
     {"fs", "HZ", "sample rate when the file does not give one"},
     {"channel", "CH", "CWRU channel: DE (drive end, default), FE or BA"},
     {"variable", "NAME", ".mat: the variable holding the signal"},
     {"window-s", "S", "window length, s (default 1, as diagnose)"},
     {"json", "", "print the stored baseline as one JSON object"}}};

const CommandSpec kShowSpec = {
    "asset show",
    "ID [--json]",
    "The asset's baseline: bearing, recording, AR model order, thresholds and the median,\n"
    "MAD and p99 of every healthy feature.",
    {{"json", "", "one JSON object"}}};

const CommandSpec kListSpec = {"asset list",
                               "[--json]",
                               "Every registered asset, one line (or JSON object) each.",
                               {{"json", "", "JSON lines output"}}};

const CommandSpec kHistorySpec = {
    "asset history",
    "ID [--limit N] [--json]",
    "The asset's past diagnoses, oldest first (diagd keeps the newest 1000): UTC time,\n"
    "location, range code, width, confidence and the window's RMS, a severity trend.\n"
    "--json prints one JSON object per diagnosis (time, location, range_code, width_mm,\n"
    "confidence, rms_g, db_version).",
    {{"limit", "N", "only the newest N"}, {"json", "", "JSON lines output"}}};

std::string Time(const google::protobuf::Timestamp& t) {
  return google::protobuf::util::TimeUtil::ToString(t);
}

int Fail(const grpc::Status& s, std::ostream& err) {
  err << "diagctl: " << FormatStatus(s) << "\n";
  return ExitCodeForStatus(s);
}

std::string AssetJson(const pb::Asset& a) {
  JsonArray ar;
  for (double v : a.ar_coefficients()) ar.Add(v);
  JsonObject features;
  for (const pb::FeatureSpread& f : a.features()) {
    features.AddRaw(
        f.feature(),
        JsonObject().Add("median", f.median()).Add("mad", f.mad()).Add("p99", f.p99()).str());
  }
  return JsonObject()
      .Add("id", a.id())
      .Add("bearing", a.bearing())
      .Add("db_version", a.database_version())
      .Add("fs_hz", a.sample_rate_hz())
      .Add("rpm", a.shaft_speed_rpm())
      .Add("window_s", a.window_s())
      .Add("windows", a.window_count())
      .Add("flagged_windows", a.flagged_windows())
      .Add("ar_order", a.ar_coefficients_size())
      .AddRaw("ar_coefficients", ar.str())
      .Add("detection_kurtosis", a.detection_kurtosis())
      .Add("envelope_line_min_ratio", a.envelope_line_min_ratio())
      .AddRaw("features", features.str())
      .Add("created", Time(a.created()))
      .str();
}

// The asset as text (or one JSON object); returns kExitOk.
int PrintAsset(const pb::Asset& a, bool json, std::ostream& out) {
  if (json) {
    out << AssetJson(a) << "\n";
    return kExitOk;
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "asset:       %s\nbearing:     %s (database %s)\nbaseline:    %d windows of "
                "%.3g s at %.6g Hz, %.6g rpm\nAR model:    order %d (prewhitens every window)\n"
                "thresholds:  residual kurtosis %.3f, fault line ratio %.3f\n",
                a.id().c_str(), a.bearing().c_str(), a.database_version().c_str(), a.window_count(),
                a.window_s(), a.sample_rate_hz(), a.shaft_speed_rpm(), a.ar_coefficients_size(),
                a.detection_kurtosis(), a.envelope_line_min_ratio());
  out << line;
  if (a.flagged_windows() > 0) {
    out << "WARNING:     " << a.flagged_windows() << " of " << a.window_count()
        << " baseline windows look faulty under the global thresholds: was the machine "
           "healthy when recorded? (its thresholds are lifted over them)\n";
  }
  out << "registered:  " << Time(a.created()) << "\n"
      << "healthy features (median, MAD, p99):\n";
  for (const pb::FeatureSpread& f : a.features()) {
    std::snprintf(line, sizeof line, "  %-18s %10.4g %10.4g %10.4g\n", f.feature().c_str(),
                  f.median(), f.mad(), f.p99());
    out << line;
  }
  return kExitOk;
}

// Reads FILE and cuts it into the request's baseline windows.
int FillBaseline(const ParsedArgs& a, pb::RegisterAssetRequest* request, std::ostream& err) {
  RecordingOptions ropt;
  double window_s = 1;
  Status s = a.GetDouble("rpm", 0, 1e-9, 1e6, &ropt.shaft_speed_rpm);
  if (s.ok()) s = a.GetDouble("fs", 0, 1e-9, 1e9, &ropt.sample_rate_hz);
  if (s.ok()) s = a.GetDouble("window-s", 1, 1e-3, 600, &window_s);
  if (s.ok() && a.Get("baseline").empty())
    s = Status::InvalidArgument("--baseline FILE is required");
  if (!s.ok()) {
    err << "diagctl asset register: " << s.message() << " (see diagctl asset register --help)\n";
    return kExitUsage;
  }
  ropt.channel = a.Get("channel", "DE");
  ropt.variable = a.Get("variable");
  Recording rec;
  if (Status ls = LoadRecording(a.Get("baseline"), ropt, &rec); !ls.ok()) {
    err << "diagctl: " << ls.message() << "\n";
    return kExitFailure;
  }
  size_t sent = 0;
  for (const WindowSpan& span : CutWindows(rec.samples_g.size(), rec.sample_rate_hz, window_s)) {
    if (sent + span.length > kMaxBaselineSamples) {
      err << "diagctl: baseline: only the first " << request->baseline_size()
          << " windows are sent (a request holds at most " << kMaxBaselineSamples << " samples)\n";
      break;
    }
    pb::DiagnoseRequest one;
    FillWindow(rec, span, WindowRequestTemplate(), &one);
    *request->add_baseline() = std::move(*one.mutable_window());
    sent += span.length;
  }
  return kExitOk;
}

int Register(pb::Assets::Stub* stub, const ClientOptions& options, const Args& args,
             std::ostream& out, std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kRegisterSpec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl asset register: give exactly one ID (see diagctl asset register --help)\n";
    return kExitUsage;
  }
  pb::RegisterAssetRequest request;
  request.set_id(a.positionals()[0]);
  request.set_bearing(a.Get("bearing"));
  if (int code = FillBaseline(a, &request, err); code != kExitOk) return code;
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::Asset asset;
  if (grpc::Status s = stub->RegisterAsset(&context, request, &asset); !s.ok()) return Fail(s, err);
  return PrintAsset(asset, a.Has("json"), out);
}

int Show(pb::Assets::Stub* stub, const ClientOptions& options, const Args& args, std::ostream& out,
         std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kShowSpec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl asset show: give exactly one ID\n";
    return kExitUsage;
  }
  pb::GetAssetRequest request;
  request.set_id(a.positionals()[0]);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::Asset asset;
  if (grpc::Status s = stub->GetAsset(&context, request, &asset); !s.ok()) return Fail(s, err);
  return PrintAsset(asset, a.Has("json"), out);
}

int List(pb::Assets::Stub* stub, const ClientOptions& options, const Args& args, std::ostream& out,
         std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kListSpec, out, err, &a, &code)) return code;
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::ListAssetsResponse response;
  if (grpc::Status s = stub->ListAssets(&context, pb::ListAssetsRequest(), &response); !s.ok()) {
    return Fail(s, err);
  }
  for (const pb::Asset& asset : response.assets()) {
    if (a.Has("json")) {
      out << AssetJson(asset) << "\n";
      continue;
    }
    char line[256];
    std::snprintf(line, sizeof line, "%-20s %-12s %3d windows  %7.6g rpm  registered %s\n",
                  asset.id().c_str(), asset.bearing().c_str(), asset.window_count(),
                  asset.shaft_speed_rpm(), Time(asset.created()).c_str());
    out << line;
  }
  if (!a.Has("json") && response.assets().empty()) out << "no assets registered\n";
  return kExitOk;
}

int History(pb::Assets::Stub* stub, const ClientOptions& options, const Args& args,
            std::ostream& out, std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kHistorySpec, out, err, &a, &code)) return code;
  int limit = 0;
  if (Status s = a.GetInt("limit", 0, 1, 1000000, &limit); !s.ok() || a.positionals().size() != 1) {
    err << "diagctl asset history: " << (s.ok() ? "give exactly one ID" : s.message()) << "\n";
    return kExitUsage;
  }
  pb::GetAssetHistoryRequest request;
  request.set_id(a.positionals()[0]);
  request.set_limit(limit);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::AssetHistory history;
  if (grpc::Status s = stub->GetAssetHistory(&context, request, &history); !s.ok()) {
    return Fail(s, err);
  }
  for (const pb::AssetDiagnosis& d : history.diagnoses()) {
    const std::string location = LocationName(d.location());
    if (a.Has("json")) {
      out << JsonObject()
                 .Add("asset", history.id())
                 .Add("time", Time(d.time()))
                 .Add("location", location)
                 .Add("range_code", d.range_code())
                 .Add("width_mm", d.width_mm())
                 .Add("confidence", d.confidence())
                 .Add("rms_g", d.rms_g())
                 .Add("db_version", d.database_version())
                 .str()
          << "\n";
      continue;
    }
    char line[256];
    std::snprintf(line, sizeof line,
                  "%s  %-5s  code %d  width %.4f mm  confidence %.3f  rms %.4g g  db %s\n",
                  Time(d.time()).c_str(), location.c_str(), d.range_code(), d.width_mm(),
                  d.confidence(), d.rms_g(), d.database_version().c_str());
    out << line;
  }
  if (!a.Has("json") && history.diagnoses().empty()) out << "no diagnoses yet\n";
  if (history.dropped_since_start() > 0) {
    err << "diagctl: note: diagd could not record " << history.dropped_since_start()
        << " answer(s) since it started (see its log)\n";
  }
  return kExitOk;
}

}  // namespace

int RunAsset(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << kAssetUsage;
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string& sub = args[0];
  const Args rest(args.begin() + 1, args.end());
  using Handler =
      int (*)(pb::Assets::Stub*, const ClientOptions&, const Args&, std::ostream&, std::ostream&);
  Handler handler = sub == "register"  ? Register
                    : sub == "show"    ? Show
                    : sub == "list"    ? List
                    : sub == "history" ? History
                                       : nullptr;
  if (handler == nullptr) {
    err << "diagctl asset: unknown subcommand '" << sub << "'\n" << kAssetUsage;
    return kExitUsage;
  }
  if (std::find(rest.begin(), rest.end(), "--help") != rest.end() ||
      std::find(rest.begin(), rest.end(), "-h") != rest.end()) {
    return handler(nullptr, options, rest, out, err);  // prints the usage before any RPC
  }
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Assets::NewStub(channel);
  return handler(stub.get(), options, rest, out, err);
}

}  // namespace bdx
