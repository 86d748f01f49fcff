// diagctl health: grpc.health.v1.Health/Check.
#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/commands.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace bdx {

int RunHealth(const ClientOptions& options, const Args& args, std::ostream& out,
              std::ostream& err) {
  static const CommandSpec kSpec = {
      "health",
      "[--service NAME] [--json]",
      "Asks diagd's standard health service. Prints SERVING (exit 0) or NOT_SERVING (exit 1:\n"
      "e.g. no database build loaded, or shutting down); exit 3 when unreachable.",
      {{"service", "NAME", "service to ask about (default: the whole server)"},
       {"json", "", "JSON output"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  if (!a.positionals().empty()) {
    err << "diagctl health: unexpected argument '" << a.positionals()[0] << "'\n";
    return kExitUsage;
  }
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(a.Get("service"));
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status st = stub->Check(&context, request, &response);
  if (!st.ok()) {
    err << "diagctl health: " << FormatStatus(st) << "\n";
    return ExitCodeForStatus(st);
  }
  const std::string status =
      grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  if (a.Has("json")) {
    out << JsonObject().Add("server", options.server).Add("status", status).str() << "\n";
  } else {
    out << status << "\n";
  }
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk
                                                                             : kExitFailure;
}

}  // namespace bdx
