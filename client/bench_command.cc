// diagctl bench: a closed-loop load generator (N concurrent callers of Diagnose).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "client/command_line.h"
#include "client/commands.h"
#include "client/json_writer.h"
#include "client/recording_diagnosis.h"
#include "client/synthetic_window.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

double Percentile(std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const size_t k = std::min(sorted.size() - 1, static_cast<size_t>(p * (sorted.size() - 1) + 0.5));
  return sorted[k];
}

}  // namespace

int RunBench(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err) {
  static const CommandSpec kSpec = {
      "bench",
      "[--concurrency N] [--duration-s S] [--file F] [--json]",
      "Keeps N Diagnose calls in flight for S seconds and reports windows/s, latency\n"
      "percentiles (p50/p90/p99, ms, client side) and errors by code. The window is the\n"
      "first --window-s of --file (rate and speed as for diagnose), else a synthetic 1 s,\n"
      "12 kHz window with outer-race-like bursts at 1797 rpm.",
      {{"concurrency", "N", "concurrent callers (default 4)"},
       {"duration-s", "S", "how long to run, s (default 10)"},
       {"file", "F", "recording to take the window from"},
       {"window-s", "S", "window length, s (default 1)"},
       {"rpm", "R", "shaft speed for --file, rpm"},
       {"fs", "HZ", "sample rate for --file when it does not give one"},
       {"json", "", "JSON output"}}};
  ParsedArgs a;
  if (Status s = ParseCommandArgs(args, kSpec, &a); !s.ok()) {
    err << "diagctl: " << s.message() << "\n";
    return kExitUsage;
  }
  if (a.help()) {
    out << CommandUsage(kSpec);
    return kExitOk;
  }
  int concurrency = 4;
  double duration_s = 10, window_s = 1;
  RecordingOptions ropt;
  Status s = a.GetInt("concurrency", 4, 1, 4096, &concurrency);
  if (s.ok()) s = a.GetDouble("duration-s", 10, 0.01, 86400, &duration_s);
  if (s.ok()) s = a.GetDouble("window-s", 1, 1e-3, 600, &window_s);
  if (s.ok()) s = a.GetDouble("rpm", 0, 1e-9, 1e6, &ropt.shaft_speed_rpm);
  if (s.ok()) s = a.GetDouble("fs", 0, 1e-9, 1e9, &ropt.sample_rate_hz);
  if (!s.ok()) {
    err << "diagctl: " << s.message() << "\n";
    return kExitUsage;
  }

  pb::DiagnoseRequest request;
  if (a.Has("file")) {
    Recording rec;
    if (Status ls = LoadRecording(a.Get("file"), ropt, &rec); !ls.ok()) {
      err << "diagctl bench: " << ls.message() << "\n";
      return kExitFailure;
    }
    auto spans = CutWindows(rec.samples_g.size(), rec.sample_rate_hz, window_s);
    if (spans.empty()) {
      err << "diagctl bench: " << a.Get("file") << " holds no samples\n";
      return kExitFailure;
    }
    FillWindow(rec, spans[0], WindowRequestTemplate{}, &request);
  } else {
    SyntheticWindowOptions so;
    so.duration_s = window_s;
    for (float v : MakeSyntheticWindow(so)) request.mutable_window()->add_samples(v);
    request.mutable_window()->set_sample_rate_hz(so.sample_rate_hz);
    request.mutable_window()->set_shaft_speed_rpm(so.shaft_speed_rpm);
  }

  auto channel = MakeChannel(options);
  if (!WaitReachable(channel.get(), options, err)) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const Clock::time_point end =
      start + std::chrono::milliseconds(static_cast<int64_t>(duration_s * 1000));
  std::mutex mu;
  std::vector<double> latencies_ms;
  std::map<std::string, int64_t> errors;
  std::vector<std::thread> threads;
  for (int t = 0; t < concurrency; ++t) {
    threads.emplace_back([&] {
      std::vector<double> mine;
      std::map<std::string, int64_t> my_errors;
      pb::DiagnoseResponse response;
      while (Clock::now() < end) {
        grpc::ClientContext context;
        PrepareContext(&context, options);
        const Clock::time_point t0 = Clock::now();
        grpc::Status st = stub->Diagnose(&context, request, &response);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (st.ok()) {
          mine.push_back(ms);
        } else {
          ++my_errors[FormatStatus(grpc::Status(st.error_code(), ""))];
        }
      }
      std::lock_guard<std::mutex> lock(mu);
      latencies_ms.insert(latencies_ms.end(), mine.begin(), mine.end());
      for (auto& [k, v] : my_errors) errors[k] += v;
    });
  }
  for (auto& t : threads) t.join();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::sort(latencies_ms.begin(), latencies_ms.end());
  int64_t error_count = 0;
  for (auto& [k, v] : errors) error_count += v;
  const double rate = latencies_ms.size() / elapsed_s;
  const double p50 = Percentile(latencies_ms, 0.50), p90 = Percentile(latencies_ms, 0.90),
               p99 = Percentile(latencies_ms, 0.99);
  if (a.Has("json")) {
    JsonObject e;
    for (auto& [k, v] : errors) e.Add(k, v);
    out << JsonObject()
               .Add("concurrency", concurrency)
               .Add("duration_s", elapsed_s)
               .Add("window_s", request.window().samples_size() / request.window().sample_rate_hz())
               .Add("ok", static_cast<int64_t>(latencies_ms.size()))
               .Add("windows_per_s", rate)
               .Add("p50_ms", p50)
               .Add("p90_ms", p90)
               .Add("p99_ms", p99)
               .Add("errors", error_count)
               .AddRaw("errors_by_code", e.str())
               .str()
        << "\n";
  } else {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%d callers, %.1f s: %zu windows ok, %.1f windows/s, latency p50 %.1f ms, "
                  "p90 %.1f ms, p99 %.1f ms, %lld errors\n",
                  concurrency, elapsed_s, latencies_ms.size(), rate, p50, p90, p99,
                  static_cast<long long>(error_count));
    out << line;
    for (auto& [k, v] : errors) out << "  " << k << ": " << v << "\n";
  }
  return error_count == 0 && !latencies_ms.empty() ? kExitOk : kExitFailure;
}

}  // namespace bdx
