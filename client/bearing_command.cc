// diagctl bearing add|list|show: the server's bearings table (DESIGN §3), and the lookup that
// lets local commands (simulate) use a bearing added on the server.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "cli/bearing_flags.h"
#include "cli/build_spec_flags.h"
#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/commands.h"
#include "engine/dsp/envelope.h"
#include "proto/bearing_convert.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

// The race lines whose slip search, and about a line's width, reaches a shaft order.
std::vector<ShaftOrderCoincidence> Coincidences(const BearingGeometry& g) {
  const EnvelopeOptions e;
  return ShaftOrderCoincidences(g, e.slip_tolerance + e.shaft_tolerance);
}

std::string BearingJson(const pb::Bearing& b) {
  BearingGeometry g;
  bool estimated = false;
  JsonArray near;
  if (BearingFromProto(b, &g, &estimated).ok()) {
    for (const ShaftOrderCoincidence& c : Coincidences(g)) {
      near.AddRaw(JsonObject()
                      .Add("line", c.line)
                      .Add("order", c.order)
                      .Add("shaft_order", c.shaft_order)
                      .Add("relative_gap", c.relative_gap)
                      .str());
    }
  }
  return JsonObject()
      .Add("designation", b.designation())
      .Add("num_balls", b.num_balls())
      .Add("ball_diameter_mm", b.ball_diameter_mm())
      .Add("pitch_diameter_mm", b.pitch_diameter_mm())
      .Add("contact_angle_deg", b.contact_angle_deg())
      .Add("bore_mm", b.bore_mm())
      .Add("outside_diameter_mm", b.outside_diameter_mm())
      .Add("width_mm", b.width_mm())
      .Add("ring_dimensions_estimated", b.ring_dimensions_estimated())
      .Add("builtin", b.builtin())
      .Add("added_utc", b.added_utc())
      .Add("active_database_version", b.active_database_version())
      .AddRaw("shaft_order_coincidences", near.str())
      .str();
}

void PrintBearing(const pb::Bearing& b, std::ostream& out) {
  BearingGeometry g;
  bool estimated = false;
  const bool valid = BearingFromProto(b, &g, &estimated).ok();
  char line[256];
  out << "designation: " << b.designation() << (b.builtin() ? " (built in)" : "") << "\n"
      << "geometry:    " << BearingGeometryLine(b) << "\n";
  std::snprintf(line, sizeof line, "rings:       bore %.3f mm, outside %.3f mm, width %.3f mm%s\n",
                b.bore_mm(), b.outside_diameter_mm(), b.width_mm(),
                b.ring_dimensions_estimated()
                    ? " (estimated from the ball set: (OD - bore)/2 = 1.70 d, width 1.83 d)"
                    : "");
  out << line;
  if (valid) {
    const FaultFrequencies f = ComputeFaultFrequencies(g, 60.0);  // f_r = 1 Hz: the orders
    std::snprintf(line, sizeof line,
                  "orders:      BPFO %.4f, BPFI %.4f, BSF %.4f (2xBSF %.4f), FTF %.4f x shaft\n",
                  f.bpfo_hz, f.bpfi_hz, f.bsf_hz, 2 * f.bsf_hz, f.ftf_hz);
    out << line;
    for (const ShaftOrderCoincidence& c : Coincidences(g)) {
      const bool half = c.shaft_order != std::floor(c.shaft_order);
      std::snprintf(line, sizeof line,
                    "note:        %s %.4fx lies %.1f %% from %gx shaft: %s puts a line there too "
                    "(longer windows tell them apart)\n",
                    c.line, c.order, 100 * c.relative_gap, c.shaft_order,
                    half ? "a looseness (a knock every second turn)" : "a knock or rub every turn");
      out << line;
    }
  }
  if (!b.added_utc().empty()) out << "added:       " << b.added_utc() << "\n";
  out << "active build: "
      << (b.active_database_version().empty()
              ? "none (diagctl db regenerate --bearing " + b.designation() + " ...)"
              : b.active_database_version())
      << "\n";
}

int RunBearingAdd(const ClientOptions& options, const Args& args, std::ostream& out,
                  std::ostream& err) {
  const CommandSpec spec = {
      "bearing add",
      "NAME --balls N --ball-diameter-mm D --pitch-diameter-mm P [--contact-angle-deg A]\n"
      "    [--bore-mm B --outside-diameter-mm O --width-mm W] [--json]",
      "Adds a bearing geometry to the server's bearings table under a new NAME (admin call).\n"
      "Ring dimensions not given are estimated from the ball set by the proportions of the\n"
      "62xx series ((OD - bore)/2 = 1.70 d about the pitch circle, width 1.83 d) and reported.\n"
      "A stored geometry never changes; give another geometry another NAME.",
      ConcatFlags(BearingGeometryFlags(), {{"json", "", "JSON output"}})};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, spec, out, err, &a, &code)) return code;
  auto usage = [&err](const std::string& msg) {
    err << "diagctl bearing add: " << msg << "\n(see diagctl bearing add --help)\n";
    return kExitUsage;
  };
  if (a.positionals().size() != 1) return usage("give exactly one NAME");
  BearingFlagValues v;
  if (Status s = BearingFlagValuesFromArgs(a, &v); !s.ok()) return usage(s.message());
  pb::AddBearingRequest request;
  pb::Bearing* b = request.mutable_bearing();
  b->set_designation(a.positionals()[0]);
  b->set_num_balls(v.num_balls);
  b->set_ball_diameter_mm(v.ball_diameter_mm);
  b->set_pitch_diameter_mm(v.pitch_diameter_mm);
  b->set_contact_angle_deg(v.contact_angle_deg);
  b->set_bore_mm(v.bore_mm);
  b->set_outside_diameter_mm(v.outside_diameter_mm);
  b->set_width_mm(v.width_mm);
  // The same checks as the server's, so a typo is a usage error before any connection.
  BearingGeometry g;
  bool estimated = false;
  if (Status check = BearingFromProto(*b, &g, &estimated); !check.ok()) {
    return usage(check.message());
  }
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::Bearing added;
  grpc::Status st = pb::DatabaseAdmin::NewStub(channel)->AddBearing(&context, request, &added);
  if (!st.ok()) {
    err << "diagctl bearing add: " << FormatStatus(st) << "\n";
    return ExitCodeForStatus(st);
  }
  if (a.Has("json")) {
    out << BearingJson(added) << "\n";
  } else {
    out << "bearing " << added.designation() << " added\n";
    PrintBearing(added, out);
  }
  return kExitOk;
}

int RunBearingListOrShow(const std::string& sub, const ClientOptions& options, const Args& args,
                         std::ostream& out, std::ostream& err) {
  const bool show = sub == "show";
  const CommandSpec spec = {
      "bearing " + sub,
      show ? "NAME [--json]" : "[--json]",
      show ? "Shows a bearing's geometry, its fault-frequency orders and its active build."
           : "Lists the server's bearings: built-in entries first, then those users added.",
      {{"json", "", show ? "JSON output" : "JSON lines output"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, spec, out, err, &a, &code)) return code;
  if (a.positionals().size() != (show ? 1u : 0u)) {
    err << "diagctl bearing " << sub << ": " << (show ? "give exactly one NAME" : "takes no NAME")
        << "\n(see diagctl bearing " << sub << " --help)\n";
    return kExitUsage;
  }
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::ListBearingsResponse list;
  grpc::Status st;
  if (show) {
    pb::GetBearingRequest request;
    request.set_designation(a.positionals()[0]);
    st = stub->GetBearing(&context, request, list.add_bearings());
  } else {
    st = stub->ListBearings(&context, pb::ListBearingsRequest(), &list);
  }
  if (!st.ok()) {
    err << "diagctl bearing " << sub << ": " << FormatStatus(st) << "\n";
    return ExitCodeForStatus(st);
  }
  for (const pb::Bearing& b : list.bearings()) {
    if (a.Has("json")) {
      out << BearingJson(b) << "\n";
    } else if (show) {
      PrintBearing(b, out);
    } else {
      char line[256];
      std::snprintf(
          line, sizeof line, "%-16s %-9s %s  build: %s\n", b.designation().c_str(),
          b.builtin() ? "built-in" : "added", BearingGeometryLine(b).c_str(),
          b.active_database_version().empty() ? "none" : b.active_database_version().c_str());
      out << line;
    }
  }
  return kExitOk;
}

}  // namespace

std::string BearingGeometryLine(const pb::Bearing& b) {
  char line[160];
  std::snprintf(line, sizeof line, "%d balls of %.3f mm on a %.3f mm pitch, contact angle %.1f deg",
                b.num_balls(), b.ball_diameter_mm(), b.pitch_diameter_mm(), b.contact_angle_deg());
  return line;
}

Status FetchBearing(const ClientOptions& options, std::string_view designation,
                    BearingGeometry* out) {
  Status local = FindBearing(designation, out);
  if (local.ok()) return local;
  std::ostringstream quiet;
  auto channel = Connect(options, quiet);
  if (!channel) {
    return Status::NotFound(local.message() + "; and the server " + options.server +
                            " that might know it cannot be reached");
  }
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::GetBearingRequest request;
  request.set_designation(std::string(designation));
  pb::Bearing b;
  grpc::Status st = pb::Diagnosis::NewStub(channel)->GetBearing(&context, request, &b);
  if (!st.ok()) {
    return Status::NotFound("bearing '" + std::string(designation) +
                            "' is neither built in nor on " + options.server + ": " +
                            st.error_message());
  }
  bool estimated = false;
  return BearingFromProto(b, out, &estimated);
}

int RunBearing(const ClientOptions& options, const Args& args, std::ostream& out,
               std::ostream& err) {
  static const CommandSpec kGroup = {
      "bearing",
      "add|list|show [...]",
      "bearing add NAME --balls N --ball-diameter-mm D --pitch-diameter-mm P [...]\n"
      "                                 add a geometry (admin; bearing add --help)\n"
      "bearing list [--json]            every bearing the server knows, with its build\n"
      "bearing show NAME [--json]       one bearing: geometry, fault orders, active build",
      {}};
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << CommandUsage(kGroup);
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string& sub = args[0];
  const Args rest(args.begin() + 1, args.end());
  if (sub == "add") return RunBearingAdd(options, rest, out, err);
  if (sub == "list" || sub == "show") return RunBearingListOrShow(sub, options, rest, out, err);
  err << "diagctl bearing: unknown subcommand '" << sub << "'\n" << CommandUsage(kGroup);
  return kExitUsage;
}

}  // namespace bdx
