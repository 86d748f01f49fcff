// diagctl db info|list (db regenerate and jobs: client/jobs_command.cc)
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>

#include <cstdio>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/commands.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

std::string StateName(pb::DatabaseState s) {
  switch (s) {
    case pb::DATABASE_STATE_BUILDING:
      return "building";
    case pb::DATABASE_STATE_READY:
      return "ready";
    case pb::DATABASE_STATE_FAILED:
      return "failed";
    case pb::DATABASE_STATE_LOADED:
      return "loaded";
    default:
      return "unspecified";
  }
}

std::string Created(const pb::DatabaseStatus& d) {
  if (!d.has_created()) return "";
  return google::protobuf::util::TimeUtil::ToString(d.created());
}

// A JSON object's text as a Struct (empty when it does not parse).
google::protobuf::Struct ParseStruct(const std::string& json) {
  google::protobuf::Struct s;
  if (json.empty() || !google::protobuf::util::JsonStringToMessage(json, &s).ok()) s.Clear();
  return s;
}

double NumberField(const google::protobuf::Struct& s, const std::string& key) {
  auto it = s.fields().find(key);
  return it == s.fields().end() ? 0 : it->second.number_value();
}

std::string StringField(const google::protobuf::Struct& s, const std::string& key) {
  auto it = s.fields().find(key);
  return it == s.fields().end() ? "" : it->second.string_value();
}

// The values of a list field joined by commas (strings as they are, numbers with %g); "" when
// absent.
std::string JoinedList(const google::protobuf::Struct& s, const std::string& key) {
  std::string joined;
  auto it = s.fields().find(key);
  if (it == s.fields().end()) return joined;
  for (const auto& v : it->second.list_value().values()) {
    if (!joined.empty()) joined += ',';
    if (v.has_string_value()) {
      joined += v.string_value();
    } else {
      char n[32];
      std::snprintf(n, sizeof n, "%g", v.number_value());
      joined += n;
    }
  }
  return joined;
}

// One line of what the build was made from: locations, widths, depth, outer positions, speeds,
// record.
std::string RecipeLine(const pb::DatabaseStatus& d) {
  const google::protobuf::Struct spec = ParseStruct(d.spec_json());
  if (spec.fields().empty()) return "(not recorded)";
  const std::string locations = JoinedList(spec, "locations");
  const std::string speeds = JoinedList(spec, "shaft_speeds_rpm");
  // A build with several outer positions records them (a spec without the field has one).
  const std::string positions = JoinedList(spec, "outer_angles_deg");
  const std::string outer =
      positions.empty() ? "" : ", outer pits at " + positions + " deg from the load centre";
  google::protobuf::Struct widths;
  if (auto it = spec.fields().find("widths_mm"); it != spec.fields().end()) {
    widths = it->second.struct_value();
  }
  char line[640];
  std::snprintf(line, sizeof line,
                "%s at %g-%g mm in %g-mm steps, depth %g mm%s; %s rpm, +%g N; %g s at %g Hz; %g "
                "healthy rows; noise %.4g g; seed %g",
                locations.c_str(), NumberField(widths, "start"), NumberField(widths, "stop"),
                NumberField(widths, "step"), NumberField(spec, "depth_mm"), outer.c_str(),
                speeds.c_str(), NumberField(spec, "radial_load_n"), NumberField(spec, "duration_s"),
                NumberField(spec, "sample_rate_hz"), NumberField(spec, "healthy_rows"),
                NumberField(spec, "noise_g_rms"), NumberField(spec, "seed"));
  return line;
}

// The calibration a build was simulated with, in one line.
std::string CalibrationLine(const pb::DatabaseStatus& d) {
  const google::protobuf::Struct c = ParseStruct(d.calibration_json());
  if (c.fields().empty()) return "none (the simulator's defaults)";
  const std::string source = StringField(c, "source");
  char line[512];
  std::snprintf(line, sizeof line, "%s, fitted on %s; J-divergence %.3g -> %.3g",
                StringField(c, "kind").c_str(), source.empty() ? "?" : source.c_str(),
                NumberField(c, "j_divergence_start"), NumberField(c, "j_divergence"));
  return line;
}

std::string StatusJson(const pb::DatabaseStatus& d) {
  JsonArray conditions;
  for (const pb::Condition& c : d.conditions()) {
    conditions.AddRaw(JsonObject()
                          .Add("shaft_speed_rpm", c.shaft_speed_rpm())
                          .Add("radial_load_n", c.radial_load_n())
                          .Add("rows", static_cast<int64_t>(c.rows()))
                          .str());
  }
  return JsonObject()
      .Add("version", d.version())
      .Add("state", StateName(d.state()))
      .Add("active", d.active())
      .Add("bearing", d.bearing())
      .Add("num_balls", d.bearing_geometry().num_balls())
      .Add("ball_diameter_mm", d.bearing_geometry().ball_diameter_mm())
      .Add("pitch_diameter_mm", d.bearing_geometry().pitch_diameter_mm())
      .Add("contact_angle_deg", d.bearing_geometry().contact_angle_deg())
      .Add("rows", static_cast<int64_t>(d.rows()))
      .AddRaw("conditions", conditions.str())
      .Add("created", Created(d))
      .Add("simulator_version", d.simulator_version())
      .Add("description", d.description())
      .Add("error", d.error())
      .Add("rows_checksum", d.rows_checksum())
      .AddRaw("spec", d.spec_json().empty() ? "null" : d.spec_json())
      .AddRaw("calibration", d.calibration_json().empty() ? "null" : d.calibration_json())
      .str();
}

void PrintStatus(const pb::DatabaseStatus& d, std::ostream& out) {
  out << "version:   " << d.version() << (d.active() ? " (active)" : "") << "\n"
      << "state:     " << StateName(d.state()) << "\n"
      << "bearing:   " << d.bearing()
      << (d.has_bearing_geometry() ? " (" + BearingGeometryLine(d.bearing_geometry()) + ")" : "")
      << "\n"
      << "rows:      " << d.rows() << "\n"
      << "created:   " << Created(d) << "\n"
      << "simulator: " << d.simulator_version() << "\n"
      << "recipe:    " << RecipeLine(d) << "\n"
      << "calibration: " << CalibrationLine(d) << "\n";
  if (!d.description().empty()) out << "description: " << d.description() << "\n";
  if (!d.error().empty()) out << "error:     " << d.error() << "\n";
  if (!d.rows_checksum().empty()) out << "checksum:  " << d.rows_checksum() << "\n";
  out << "conditions (" << d.conditions_size() << "):\n";
  for (const pb::Condition& c : d.conditions()) {
    char line[128];
    std::snprintf(line, sizeof line, "  %8.1f rpm  %8.1f N  %6lld rows\n", c.shaft_speed_rpm(),
                  c.radial_load_n(), static_cast<long long>(c.rows()));
    out << line;
  }
}

// The spec of db info (`info`) or db list.
CommandSpec InfoOrListSpec(bool info) {
  if (info) {
    return {"db info",
            "[--version V] [--json]",
            "Describes every active database build (one per bearing), or build V.",
            {{"version", "V", "build version (default: every active build)"},
             {"json", "", "JSON output"}}};
  }
  return {"db list",
          "[--json]",
          "Lists every database build the server knows.",
          {{"json", "", "JSON lines output"}}};
}

// db activate VERSION / db delete VERSION.
int RunDbActivateOrDelete(const std::string& sub, const ClientOptions& options, const Args& args,
                          std::ostream& out, std::ostream& err) {
  const bool activate = sub == "activate";
  const CommandSpec spec = {
      "db " + sub,
      "VERSION [--json]",
      activate ? "Makes the complete build VERSION the active one of its bearing (e.g. to roll\n"
                 "back a regeneration). Every diagd on the database file serves it from then on."
               : "Deletes the build VERSION (not an active one, nor one a job is writing) and\n"
                 "gives its space back to the file system.",
      {{"json", "", "JSON output"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, spec, out, err, &a, &code)) return code;
  if (a.positionals().size() != 1) {
    err << "diagctl db " << sub << ": give exactly one VERSION (diagctl db list shows them)\n";
    return kExitUsage;
  }
  const std::string version = a.positionals()[0];
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::DatabaseAdmin::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  grpc::Status st;
  if (activate) {
    pb::ActivateDatabaseRequest request;
    request.set_version(version);
    pb::DatabaseStatus status;
    st = stub->ActivateDatabase(&context, request, &status);
    if (st.ok()) {
      if (a.Has("json")) {
        out << StatusJson(status) << "\n";
      } else {
        out << "build " << status.version() << " active for " << status.bearing() << " ("
            << status.rows() << " rows)\n";
      }
    }
  } else {
    pb::DeleteDatabaseRequest request;
    request.set_version(version);
    pb::DeleteDatabaseResponse response;
    st = stub->DeleteDatabase(&context, request, &response);
    if (st.ok()) {
      if (a.Has("json")) {
        out << JsonObject()
                   .Add("version", response.version())
                   .Add("rows_deleted", static_cast<int64_t>(response.rows_deleted()))
                   .Add("bytes_reclaimed", static_cast<int64_t>(response.bytes_reclaimed()))
                   .str()
            << "\n";
      } else {
        out << "build " << response.version() << " deleted: " << response.rows_deleted()
            << " rows, " << response.bytes_reclaimed() << " bytes reclaimed\n";
      }
    }
  }
  if (!st.ok()) {
    err << "diagctl db " << sub << ": " << FormatStatus(st) << "\n";
    return ExitCodeForStatus(st);
  }
  return kExitOk;
}

}  // namespace

int RunDb(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err) {
  static const CommandSpec kGroup = {
      "db",
      "info|list|activate|delete|regenerate [...]",
      "db info [--version V] [--json]   every active build (or V): version, bearing, state,\n"
      "                                 recipe, calibration, conditions, rows, created\n"
      "db list [--json]                 every build in the server's database\n"
      "db activate VERSION              make a complete build the active one (rollback)\n"
      "db delete VERSION                delete an inactive build and reclaim its space\n"
      "db regenerate ...                start a regeneration job (db regenerate --help)",
      {}};
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << CommandUsage(kGroup);
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string& sub = args[0];
  const Args rest(args.begin() + 1, args.end());
  if (sub == "regenerate") return RunDbRegenerate(options, rest, out, err);
  if (sub == "activate" || sub == "delete")
    return RunDbActivateOrDelete(sub, options, rest, out, err);
  if (sub != "info" && sub != "list") {
    err << "diagctl db: unknown subcommand '" << sub << "'\n" << CommandUsage(kGroup);
    return kExitUsage;
  }
  const CommandSpec spec = InfoOrListSpec(sub == "info");
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(rest, spec, out, err, &a, &code)) return code;
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  if (sub == "info" && !a.Has("version")) {  // every bearing's active build
    pb::ListDatabasesResponse all;
    grpc::Status st = stub->ListDatabases(&context, pb::ListDatabasesRequest(), &all);
    if (!st.ok()) {
      err << "diagctl db info: " << FormatStatus(st) << "\n";
      return ExitCodeForStatus(st);
    }
    int shown = 0;
    for (const pb::DatabaseStatus& d : all.databases()) {
      if (!d.active()) continue;
      if (a.Has("json")) {
        out << StatusJson(d) << "\n";
      } else {
        if (shown > 0) out << "\n";
        PrintStatus(d, out);
      }
      ++shown;
    }
    if (shown == 0) {
      err << "diagctl db info: the server has no active build (diagctl db list shows them all)\n";
      return kExitFailure;
    }
    return kExitOk;
  }
  if (sub == "info") {
    pb::GetDatabaseStatusRequest request;
    request.set_version(a.Get("version"));
    pb::DatabaseStatus response;
    grpc::Status st = stub->GetDatabaseStatus(&context, request, &response);
    if (!st.ok()) {
      err << "diagctl db info: " << FormatStatus(st) << "\n";
      return ExitCodeForStatus(st);
    }
    if (a.Has("json")) {
      out << StatusJson(response) << "\n";
    } else {
      PrintStatus(response, out);
    }
    return kExitOk;
  }
  pb::ListDatabasesResponse response;
  grpc::Status st = stub->ListDatabases(&context, pb::ListDatabasesRequest(), &response);
  if (!st.ok()) {
    err << "diagctl db list: " << FormatStatus(st) << "\n";
    return ExitCodeForStatus(st);
  }
  for (const pb::DatabaseStatus& d : response.databases()) {
    if (a.Has("json")) {
      out << StatusJson(d) << "\n";
    } else {
      char line[256];
      std::snprintf(line, sizeof line, "%-36s %-8s %-10s %8lld rows  %s%s\n", d.version().c_str(),
                    StateName(d.state()).c_str(), d.bearing().c_str(),
                    static_cast<long long>(d.rows()), Created(d).c_str(),
                    d.active() ? "  (active)" : "");
      out << line;
    }
  }
  return kExitOk;
}

}  // namespace bdx
