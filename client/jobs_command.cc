// diagctl db regenerate and diagctl jobs list|get|watch|cancel: regeneration jobs on diagd
// (bearingdx.v1.DatabaseAdmin).
#include <google/protobuf/util/time_util.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "cli/build_spec_flags.h"
#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/commands.h"
#include "proto/location_convert.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

std::string JobStateName(pb::JobState s) {
  switch (s) {
    case pb::JOB_STATE_QUEUED:
      return "queued";
    case pb::JOB_STATE_RUNNING:
      return "running";
    case pb::JOB_STATE_SUCCEEDED:
      return "succeeded";
    case pb::JOB_STATE_FAILED:
      return "failed";
    case pb::JOB_STATE_CANCELLED:
      return "cancelled";
    default:
      return "unspecified";
  }
}

std::string Time(const google::protobuf::Timestamp& t, bool has) {
  return has ? google::protobuf::util::TimeUtil::ToString(t) : "";
}

std::string JobJson(const pb::Job& j) {
  return JsonObject()
      .Add("id", j.id())
      .Add("state", JobStateName(j.state()))
      .Add("rows_done", static_cast<int64_t>(j.rows_done()))
      .Add("rows_total", static_cast<int64_t>(j.rows_total()))
      .Add("rows_per_second", j.rows_per_second())
      .Add("eta_s", j.eta_s())
      .Add("database_version", j.database_version())
      .Add("bearing", j.request().bearing())
      .Add("error", j.error_message())
      .Add("created", Time(j.created(), j.has_created()))
      .Add("finished", Time(j.finished(), j.has_finished()))
      .str();
}

void PrintJob(const pb::Job& j, std::ostream& out) {
  out << "job:       " << j.id() << "\n"
      << "state:     " << JobStateName(j.state()) << "\n"
      << "rows:      " << j.rows_done() << " of " << j.rows_total() << "\n";
  if (j.state() == pb::JOB_STATE_RUNNING) {
    out << "rate:      " << JsonNumber(j.rows_per_second()) << " rows/s, ETA "
        << JsonNumber(j.eta_s()) << " s\n";
  }
  out << "build:     " << j.database_version() << "\n"
      << "bearing:   " << j.request().bearing() << "\n"
      << "created:   " << Time(j.created(), j.has_created()) << "\n";
  if (j.has_finished()) out << "finished:  " << Time(j.finished(), true) << "\n";
  if (!j.error_message().empty()) out << "error:     " << j.error_message() << "\n";
}

// "\r[#########...........]  12/40 rows  3.2 rows/s  ETA 9 s" on a terminal-like stream.
void PrintProgressBar(const pb::Job& j, std::ostream& err) {
  constexpr int kWidth = 30;
  const double f = j.rows_total() > 0
                       ? static_cast<double>(j.rows_done()) / static_cast<double>(j.rows_total())
                       : 0.0;
  const int filled = static_cast<int>(std::lround(f * kWidth));
  char line[200];
  std::snprintf(line, sizeof line, "\r[%s%s] %lld/%lld rows  %.2f rows/s  ETA %.0f s  %-9s",
                std::string(static_cast<size_t>(filled), '#').c_str(),
                std::string(static_cast<size_t>(kWidth - filled), '.').c_str(),
                static_cast<long long>(j.rows_done()), static_cast<long long>(j.rows_total()),
                j.rows_per_second(), j.eta_s(), JobStateName(j.state()).c_str());
  err << line << std::flush;
}

// Follows a job to its end: a progress bar on `err` (or one JSON line per update on `out`).
// Fills `last` with the final job. Returns the RPC status.
grpc::Status Follow(pb::DatabaseAdmin::Stub* stub, const ClientOptions& options,
                    const std::string& id, bool json, std::ostream& out, std::ostream& err,
                    pb::Job* last) {
  grpc::ClientContext context;
  // No deadline (so not PrepareContext): a job may run for hours; the stream ends when the
  // job does.
  if (!options.token.empty()) context.AddMetadata("authorization", "Bearer " + options.token);
  pb::WatchJobRequest request;
  request.set_id(id);
  auto reader = stub->WatchJob(&context, request);
  pb::Job job;
  bool any = false;
  while (reader->Read(&job)) {
    any = true;
    *last = job;
    if (json) {
      out << JobJson(job) << "\n" << std::flush;
    } else {
      PrintProgressBar(job, err);
    }
  }
  if (any && !json) err << "\n";
  return reader->Finish();
}

const CommandSpec kRegenerateSpec = {
    "db regenerate",
    "--bearing B --widths START:STOP:STEP --rpm R1,R2,... [--locations inner,outer,ball]\n"
    "       [--depth-mm H] [--duration S] [--wait] [flags]",
    "Starts a regeneration job on diagd: simulates every (speed, location, width) point and\n"
    "builds a new damage database, which becomes active when the job completes (unless\n"
    "--no-activate). Prints the job id. With --wait, shows a progress bar on stderr until the\n"
    "job ends and exits 0 only if the new build is complete (and active, unless\n"
    "--no-activate). A flag given twice takes its last value, so flags after\n"
    "$(cat deploy/default-db.args) override the file's.",
    ConcatFlags(BuildSpecFlags(),
                {{"description", "TEXT", "free text kept with the job"},
                 {"no-activate", "", "leave the new build inactive (db activate it later)"},
                 {"wait", "", "follow the job to its end (progress on stderr)"},
                 {"json", "", "JSON output (the job; with --wait one line per update)"}})};

// The request that asks diagd for `spec` (every field set; the server checks it again).
pb::StartRegenerationRequest RegenerationRequestForSpec(const BuildSpec& spec) {
  pb::StartRegenerationRequest r;
  r.set_bearing(spec.bearing);
  for (Location l : spec.locations) r.add_locations(LocationToProto(l));
  r.mutable_widths()->set_start_mm(spec.widths.start_mm);
  r.mutable_widths()->set_stop_mm(spec.widths.stop_mm);
  r.mutable_widths()->set_step_mm(spec.widths.step_mm);
  for (double rpm : spec.shaft_speeds_rpm) r.add_shaft_speed_rpm(rpm);
  if (spec.radial_load_n != 0) r.add_radial_load_n(spec.radial_load_n);
  r.set_depth_mm(spec.depth_mm);
  for (double a : spec.outer_angles_deg) r.add_outer_angles_deg(a);
  r.set_duration_s(spec.duration_s);
  r.set_sample_rate_hz(spec.sample_rate_hz);
  r.set_noise_g_rms(spec.noise_g_rms);
  r.set_seed(spec.seed);
  r.set_healthy_rows(spec.healthy_rows);
  r.set_version(spec.version);
  r.set_calibration_json(spec.calibration_json);
  return r;
}

int Fail(const std::string& what, const grpc::Status& st, std::ostream& err) {
  err << "diagctl " << what << ": " << FormatStatus(st) << "\n";
  return ExitCodeForStatus(st);
}

}  // namespace

int RunDbRegenerate(const ClientOptions& options, const Args& args, std::ostream& out,
                    std::ostream& err) {
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kRegenerateSpec, out, err, &a, &code)) return code;
  BuildSpec spec;
  if (Status s = BuildSpecFromArgs(a, &spec); !s.ok()) {
    err << "diagctl db regenerate: " << s.message() << "\n";
    return kExitUsage;
  }
  pb::StartRegenerationRequest request = RegenerationRequestForSpec(spec);
  request.set_description(a.Get("description"));
  request.set_activate(true);
  request.set_no_activate(a.Has("no-activate"));
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::DatabaseAdmin::NewStub(channel);
  pb::Job job;
  {
    grpc::ClientContext context;
    PrepareContext(&context, options);
    grpc::Status st = stub->StartRegeneration(&context, request, &job);
    if (!st.ok()) return Fail("db regenerate", st, err);
  }
  const bool json = a.Has("json");
  if (!a.Has("wait")) {
    if (json) {
      out << JobJson(job) << "\n";
    } else {
      out << "job " << job.id() << " started: " << job.rows_total() << " rows\n";
    }
    return kExitOk;
  }
  if (!json) err << "job " << job.id() << ": " << job.rows_total() << " rows\n";
  pb::Job last = job;
  grpc::Status st = Follow(stub.get(), options, job.id(), json, out, err, &last);
  if (!st.ok()) return Fail("db regenerate (watching job " + job.id() + ")", st, err);
  if (last.state() != pb::JOB_STATE_SUCCEEDED) {
    err << "diagctl db regenerate: job " << last.id() << " " << JobStateName(last.state())
        << (last.error_message().empty() ? "" : ": " + last.error_message()) << "\n";
    return kExitFailure;
  }
  // Success means the new build is the active one.
  auto diag = pb::Diagnosis::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::GetDatabaseStatusRequest status_request;
  status_request.set_version(last.database_version());
  pb::DatabaseStatus status;
  st = diag->GetDatabaseStatus(&context, status_request, &status);
  if (!st.ok()) return Fail("db regenerate (checking the new build)", st, err);
  if (request.no_activate()) {
    if (!json) {
      out << "build " << last.database_version() << " complete (not active): " << status.rows()
          << " rows; diagctl db activate " << last.database_version() << " serves it\n";
    }
    return kExitOk;
  }
  if (!status.active()) {
    err << "diagctl db regenerate: job " << last.id() << " succeeded but build "
        << last.database_version() << " is not active\n";
    return kExitFailure;
  }
  if (!json) {
    out << "build " << last.database_version() << " active: " << status.rows() << " rows\n";
  }
  return kExitOk;
}

int RunJobs(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err) {
  static const CommandSpec kGroup = {
      "jobs",
      "list|get ID|watch ID|cancel ID [--json]",
      "Regeneration jobs on the server (started by 'diagctl db regenerate').\n"
      "  jobs list [--json]        every job, newest first\n"
      "  jobs get ID [--json]      one job: state, rows done/total, rate, ETA, build, error\n"
      "  jobs watch ID [--json]    follow a job until it ends (progress bar on stderr, or one\n"
      "                            JSON line per update); exit 0 only if it succeeded\n"
      "  jobs cancel ID [--json]   stop a running job (the active build stays as it is)",
      {}};
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << CommandUsage(kGroup);
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string sub = args[0];
  if (sub != "list" && sub != "get" && sub != "watch" && sub != "cancel") {
    err << "diagctl jobs: unknown subcommand '" << sub << "'\n" << CommandUsage(kGroup);
    return kExitUsage;
  }
  const CommandSpec spec = {"jobs " + sub,
                            sub == "list" ? "[--json]" : "ID [--json]",
                            sub == "list"    ? "Lists every regeneration job, newest first."
                            : sub == "get"   ? "Describes one regeneration job."
                            : sub == "watch" ? "Follows a job until it ends; exit 0 only if it "
                                               "succeeded."
                                             : "Cancels a running job.",
                            {{"json", "", "JSON output"}}};
  ParsedArgs a;
  if (int code;
      !ParseCommandArgsOrExit(Args(args.begin() + 1, args.end()), spec, out, err, &a, &code)) {
    return code;
  }
  const size_t want = sub == "list" ? 0 : 1;
  if (a.positionals().size() != want) {
    err << "diagctl jobs " << sub << ": " << (want ? "expected one job ID" : "takes no arguments")
        << "\n"
        << CommandUsage(spec);
    return kExitUsage;
  }
  const bool json = a.Has("json");
  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::DatabaseAdmin::NewStub(channel);
  if (sub == "list") {
    grpc::ClientContext context;
    PrepareContext(&context, options);
    pb::ListJobsResponse response;
    grpc::Status st = stub->ListJobs(&context, pb::ListJobsRequest(), &response);
    if (!st.ok()) return Fail("jobs list", st, err);
    for (const pb::Job& j : response.jobs()) {
      if (json) {
        out << JobJson(j) << "\n";
        continue;
      }
      char line[256];
      std::snprintf(line, sizeof line, "%-6s %-10s %7lld/%-7lld %-36s %s\n", j.id().c_str(),
                    JobStateName(j.state()).c_str(), static_cast<long long>(j.rows_done()),
                    static_cast<long long>(j.rows_total()), j.database_version().c_str(),
                    Time(j.created(), j.has_created()).c_str());
      out << line;
    }
    return kExitOk;
  }
  const std::string id = a.positionals()[0];
  if (sub == "watch") {
    pb::Job last;
    grpc::Status st = Follow(stub.get(), options, id, json, out, err, &last);
    if (!st.ok()) return Fail("jobs watch", st, err);
    if (!json) PrintJob(last, out);
    return last.state() == pb::JOB_STATE_SUCCEEDED ? kExitOk : kExitFailure;
  }
  grpc::ClientContext context;
  PrepareContext(&context, options);
  pb::Job job;
  grpc::Status st;
  if (sub == "get") {
    pb::GetJobRequest request;
    request.set_id(id);
    st = stub->GetJob(&context, request, &job);
  } else {
    pb::CancelJobRequest request;
    request.set_id(id);
    st = stub->CancelJob(&context, request, &job);
  }
  if (!st.ok()) return Fail("jobs " + sub, st, err);
  if (json) {
    out << JobJson(job) << "\n";
  } else {
    if (sub == "cancel") out << "cancel requested\n";
    PrintJob(job, out);
  }
  return kExitOk;
}

}  // namespace bdx
