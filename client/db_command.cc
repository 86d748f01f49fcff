// diagctl db info|list (db regenerate and jobs: client/jobs_command.cc)
#include <google/protobuf/util/time_util.h>

#include <cstdio>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "client/command_line.h"
#include "client/commands.h"
#include "client/json_writer.h"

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

std::string StatusJson(const pb::DatabaseStatus& d) {
  std::string conditions = "[";
  for (const pb::Condition& c : d.conditions()) {
    if (conditions.size() > 1) conditions += ",";
    conditions += JsonObject()
                      .Add("shaft_speed_rpm", c.shaft_speed_rpm())
                      .Add("radial_load_n", c.radial_load_n())
                      .Add("rows", static_cast<int64_t>(c.rows()))
                      .str();
  }
  conditions += "]";
  return JsonObject()
      .Add("version", d.version())
      .Add("state", StateName(d.state()))
      .Add("active", d.active())
      .Add("bearing", d.bearing())
      .Add("rows", static_cast<int64_t>(d.rows()))
      .AddRaw("conditions", conditions)
      .Add("created", Created(d))
      .Add("simulator_version", d.simulator_version())
      .str();
}

void PrintStatus(const pb::DatabaseStatus& d, std::ostream& out) {
  out << "version:   " << d.version() << (d.active() ? " (active)" : "") << "\n"
      << "state:     " << StateName(d.state()) << "\n"
      << "bearing:   " << d.bearing() << "\n"
      << "rows:      " << d.rows() << "\n"
      << "created:   " << Created(d) << "\n"
      << "simulator: " << d.simulator_version() << "\n"
      << "conditions (" << d.conditions_size() << "):\n";
  for (const pb::Condition& c : d.conditions()) {
    char line[128];
    std::snprintf(line, sizeof line, "  %8.1f rpm  %8.1f N  %6lld rows\n", c.shaft_speed_rpm(),
                  c.radial_load_n(), static_cast<long long>(c.rows()));
    out << line;
  }
}

}  // namespace

int RunDb(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err) {
  static const CommandSpec kGroup = {
      "db",
      "info|list|regenerate [...]",
      "db info [--version V] [--json]   the active build (or V): version, bearing, state,\n"
      "                                 conditions, rows, created\n"
      "db list [--json]                 every build in the server's database\n"
      "db regenerate ...                start a regeneration job (db regenerate --help)",
      {}};
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << CommandUsage(kGroup);
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string sub = args[0];
  const Args rest(args.begin() + 1, args.end());
  if (sub == "regenerate") return RunDbRegenerate(options, rest, out, err);
  if (sub != "info" && sub != "list") {
    err << "diagctl db: unknown subcommand '" << sub << "'\n" << CommandUsage(kGroup);
    return kExitUsage;
  }
  const CommandSpec spec = {
      "db " + sub, sub == "info" ? "[--version V] [--json]" : "[--json]",
      sub == "info" ? "Describes the active database build (or build V)."
                    : "Lists every database build the server knows.",
      sub == "info" ? std::vector<FlagSpec>{{"version", "V", "build version (default: active)"},
                                            {"json", "", "JSON output"}}
                    : std::vector<FlagSpec>{{"json", "", "JSON lines output"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(rest, spec, out, err, &a, &code)) return code;
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(&context, options);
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
