// diagctl bench: a closed-loop load generator (N concurrent callers of Diagnose), optionally
// mixing in malformed windows that the server must refuse with INVALID_ARGUMENT.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "cli/command_line.h"
#include "cli/json_writer.h"
#include "client/commands.h"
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

// The ways a window is made malformed, in rotation; each must be INVALID_ARGUMENT.
constexpr int kMalformedKinds = 4;

pb::DiagnoseRequest Malformed(const pb::DiagnoseRequest& good, int kind) {
  pb::DiagnoseRequest r = good;
  pb::Window* w = r.mutable_window();
  switch (kind) {
    case 0:  // one NaN sample in the middle
      if (w->samples_size() > 0) w->set_samples(w->samples_size() / 2, std::nanf(""));
      break;
    case 1:
      w->set_sample_rate_hz(0);
      break;
    case 2:
      w->clear_samples();
      break;
    default:
      w->set_shaft_speed_rpm(-std::abs(w->shaft_speed_rpm()) - 1);
      break;
  }
  return r;
}

// Request `i` (0-based, counted over all callers) is malformed when it crosses a multiple of
// 1/fraction: exactly floor(n * fraction) of the first n, spread evenly, no randomness.
bool IsMalformed(int64_t i, double fraction) {
  return std::floor((i + 1) * fraction) > std::floor(i * fraction);
}

// What the callers saw, merged at the end.
struct BenchCounts {
  std::vector<double> good_latencies_ms;       // good windows answered OK
  std::vector<double> good_processing_ms;      // the server's processing_ms of those
  std::map<std::string, int64_t> good_errors;  // good windows that failed, by code
  int64_t malformed_sent = 0;
  int64_t malformed_invalid_argument = 0;
  std::map<std::string, int64_t> malformed_other;  // malformed windows not refused properly

  void Merge(const BenchCounts& o) {
    good_latencies_ms.insert(good_latencies_ms.end(), o.good_latencies_ms.begin(),
                             o.good_latencies_ms.end());
    good_processing_ms.insert(good_processing_ms.end(), o.good_processing_ms.begin(),
                              o.good_processing_ms.end());
    for (const auto& [k, v] : o.good_errors) good_errors[k] += v;
    malformed_sent += o.malformed_sent;
    malformed_invalid_argument += o.malformed_invalid_argument;
    for (const auto& [k, v] : o.malformed_other) malformed_other[k] += v;
  }
};

int64_t Sum(const std::map<std::string, int64_t>& m) {
  int64_t n = 0;
  for (const auto& [k, v] : m) n += v;
  return n;
}

std::string CodesJson(const std::map<std::string, int64_t>& m) {
  JsonObject o;
  for (const auto& [k, v] : m) o.Add(k, v);
  return o.str();
}

// DiagnoseStreams held open, idle, while the bench runs (--idle-streams): each has had one
// window answered before the load starts and must answer another after it.
class IdleStreams {
 public:
  // Opens `n` streams; the number that answered their first window.
  int Open(pb::Diagnosis::Stub* stub, const ClientOptions& options, int n,
           const pb::DiagnoseRequest& window) {
    int ok = 0;
    for (int i = 0; i < n; ++i) {
      auto s = std::make_unique<Stream>();
      PrepareContext(&s->context, options);
      s->context.set_deadline(std::chrono::system_clock::time_point::max());
      s->stream = stub->DiagnoseStream(&s->context);
      pb::DiagnoseResponse response;
      s->ok = s->stream->Write(window) && s->stream->Read(&response) && response.error_code() == 0;
      ok += s->ok;
      streams_.push_back(std::move(s));
    }
    return ok;
  }
  // Sends one more window on each, then closes them all; the number that answered it.
  int AnswerAgainAndClose(const pb::DiagnoseRequest& window) {
    int ok = 0;
    for (auto& s : streams_) {
      pb::DiagnoseResponse response;
      ok += s->ok && s->stream->Write(window) && s->stream->Read(&response) &&
            response.error_code() == 0;
      s->stream->WritesDone();
      while (s->stream->Read(&response)) {
      }
      s->stream->Finish();
    }
    streams_.clear();
    return ok;
  }

 private:
  struct Stream {
    grpc::ClientContext context;
    std::unique_ptr<grpc::ClientReaderWriter<pb::DiagnoseRequest, pb::DiagnoseResponse>> stream;
    bool ok = false;
  };
  std::vector<std::unique_ptr<Stream>> streams_;
};

}  // namespace

int RunBench(const ClientOptions& options, const Args& args, std::ostream& out, std::ostream& err) {
  static const CommandSpec kSpec = {
      "bench",
      "[--concurrency N] [--duration-s S] [--file F] [--malformed-fraction F] "
      "[--idle-streams N] [--server-cores N] [--json]",
      "Keeps N Diagnose calls in flight for S seconds and reports windows/s, latency\n"
      "percentiles (p50/p90/p99, ms, client side, good windows), p99/p50 and errors by code;\n"
      "and the ideal rate, --server-cores ÷ the server's cost per window, with the\n"
      "achieved/ideal ratio. That cost is the median processing_ms of --calibrate-windows\n"
      "windows sent one at a time before the load (under load processing_ms also holds the\n"
      "wait for a worker; its median is reported too). The window\n"
      "is the first --window-s of --file (rate and speed as for diagnose), else a synthetic 1 s,\n"
      "12 kHz window with outer-race-like bursts at 1797 rpm.\n"
      "--malformed-fraction F sends that fraction of the requests (evenly spread, no\n"
      "randomness) with a malformed window, in rotation: a NaN sample, sample rate 0, no\n"
      "samples, a negative shaft speed. Each must be answered INVALID_ARGUMENT.\n"
      "--idle-streams N first opens N DiagnoseStreams (one window answered on each) and keeps\n"
      "them open and idle during the run; after it each must answer one more window.\n"
      "Exit: 0 when every good window was answered OK, every malformed one\n"
      "INVALID_ARGUMENT and every idle stream answered twice; 1 otherwise; 3 unreachable.",
      {{"concurrency", "N", "concurrent callers (default 4)"},
       {"duration-s", "S", "how long to run, s (default 10)"},
       {"file", "F", "recording to take the window from"},
       {"window-s", "S", "window length, s (default 1)"},
       {"rpm", "R", "shaft speed for --file, rpm"},
       {"fs", "HZ", "sample rate for --file when it does not give one"},
       {"malformed-fraction", "F",
        "fraction of requests with a malformed window, 0..1 (default 0)"},
       {"idle-streams", "N", "DiagnoseStreams held open and idle during the run (default 0)"},
       {"server-cores", "N",
        "cores diagd computes on, for the ideal rate (default: this "
        "machine's)"},
       {"calibrate-windows", "N",
        "windows sent one at a time first, for the cost per window "
        "(default 20; 0: none, no ideal)"},
       {"json", "", "JSON output"}}};
  ParsedArgs a;
  if (int code; !ParseCommandArgsOrExit(args, kSpec, out, err, &a, &code)) return code;
  int concurrency = 4, idle_streams = 0;
  const int local_cores = std::max(1u, std::thread::hardware_concurrency());
  int server_cores = local_cores;
  int calibrate_windows = 20;
  double duration_s = 10, window_s = 1, malformed_fraction = 0;
  RecordingOptions ropt;
  Status s = a.GetInt("concurrency", 4, 1, 4096, &concurrency);
  if (s.ok()) s = a.GetDouble("duration-s", 10, 0.01, 86400, &duration_s);
  if (s.ok()) s = a.GetDouble("window-s", 1, 1e-3, 600, &window_s);
  if (s.ok()) s = a.GetDouble("rpm", 0, 1e-9, 1e6, &ropt.shaft_speed_rpm);
  if (s.ok()) s = a.GetDouble("fs", 0, 1e-9, 1e9, &ropt.sample_rate_hz);
  if (s.ok()) s = a.GetDouble("malformed-fraction", 0, 0, 1, &malformed_fraction);
  if (s.ok()) s = a.GetInt("idle-streams", 0, 0, 100000, &idle_streams);
  if (s.ok()) s = a.GetInt("server-cores", local_cores, 1, 65536, &server_cores);
  if (s.ok()) s = a.GetInt("calibrate-windows", 20, 0, 100000, &calibrate_windows);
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
  std::vector<pb::DiagnoseRequest> malformed;
  for (int k = 0; k < kMalformedKinds; ++k) malformed.push_back(Malformed(request, k));

  auto channel = Connect(options, err);
  if (!channel) return kExitUnreachable;
  auto stub = pb::Diagnosis::NewStub(channel);
  IdleStreams idle;
  const int idle_opened = idle.Open(stub.get(), options, idle_streams, request);

  // The server's cost per window with nothing else in flight: no wait for a worker in it.
  std::vector<double> calibration_ms;
  for (int i = 0; i < calibrate_windows; ++i) {
    grpc::ClientContext context;
    PrepareContext(&context, options);
    pb::DiagnoseResponse response;
    if (stub->Diagnose(&context, request, &response).ok())
      calibration_ms.push_back(response.processing_ms());
  }
  std::sort(calibration_ms.begin(), calibration_ms.end());
  const double cost_ms = Percentile(calibration_ms, 0.50);

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const Clock::time_point end =
      start + std::chrono::milliseconds(static_cast<int64_t>(duration_s * 1000));
  std::atomic<int64_t> next_request{0};
  std::mutex mu;
  BenchCounts total;
  std::vector<std::thread> threads;
  for (int t = 0; t < concurrency; ++t) {
    threads.emplace_back([&] {
      BenchCounts mine;
      pb::DiagnoseResponse response;
      while (Clock::now() < end) {
        const int64_t i = next_request.fetch_add(1);
        const bool bad = IsMalformed(i, malformed_fraction);
        const pb::DiagnoseRequest& req =
            bad ? malformed[mine.malformed_sent++ % kMalformedKinds] : request;
        grpc::ClientContext context;
        PrepareContext(&context, options);
        const Clock::time_point t0 = Clock::now();
        grpc::Status st = stub->Diagnose(&context, req, &response);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        const std::string code = FormatStatus(grpc::Status(st.error_code(), ""));
        if (bad && st.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
          ++mine.malformed_invalid_argument;
        } else if (bad) {
          ++mine.malformed_other[code];
        } else if (st.ok()) {
          mine.good_latencies_ms.push_back(ms);
          mine.good_processing_ms.push_back(response.processing_ms());
        } else {
          ++mine.good_errors[code];
        }
      }
      std::lock_guard<std::mutex> lock(mu);
      total.Merge(mine);
    });
  }
  for (auto& t : threads) t.join();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  const int idle_served = idle.AnswerAgainAndClose(request);
  std::vector<double>& latencies_ms = total.good_latencies_ms;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const int64_t good_ok = static_cast<int64_t>(latencies_ms.size());
  const int64_t good_errors = Sum(total.good_errors);
  const int64_t malformed_other = Sum(total.malformed_other);
  const int64_t requests = good_ok + good_errors + total.malformed_sent;
  const double rate = good_ok / elapsed_s;
  const double p50 = Percentile(latencies_ms, 0.50), p90 = Percentile(latencies_ms, 0.90),
               p99 = Percentile(latencies_ms, 0.99);
  // The ideal: every server core busy with nothing but the chain, at its in-process cost.
  std::vector<double>& processing_ms = total.good_processing_ms;
  std::sort(processing_ms.begin(), processing_ms.end());
  const double processing_p50 = Percentile(processing_ms, 0.50);
  const double ideal = cost_ms > 0 ? server_cores * 1000.0 / cost_ms : 0;
  const double ratio = ideal > 0 ? rate / ideal : 0;
  const double tail = p50 > 0 ? p99 / p50 : 0;
  if (a.Has("json")) {
    out << JsonObject()
               .Add("concurrency", concurrency)
               .Add("duration_s", elapsed_s)
               .Add("window_s", request.window().samples_size() / request.window().sample_rate_hz())
               .Add("requests", requests)
               .Add("requests_per_s", requests / elapsed_s)
               .Add("ok", good_ok)
               .Add("windows_per_s", rate)
               .Add("p50_ms", p50)
               .Add("p90_ms", p90)
               .Add("p99_ms", p99)
               .Add("p99_over_p50", tail)
               .Add("server_cost_ms", cost_ms)
               .Add("calibration_windows", static_cast<int64_t>(calibration_ms.size()))
               .Add("server_processing_ms_p50_under_load", processing_p50)
               .Add("server_cores", server_cores)
               .Add("ideal_windows_per_s", ideal)
               .Add("ratio_to_ideal", ratio)
               .Add("errors", good_errors)
               .AddRaw("errors_by_code", CodesJson(total.good_errors))
               .Add("malformed_fraction", malformed_fraction)
               .Add("malformed_sent", total.malformed_sent)
               .Add("malformed_invalid_argument", total.malformed_invalid_argument)
               .Add("malformed_other", malformed_other)
               .AddRaw("malformed_other_by_code", CodesJson(total.malformed_other))
               .Add("idle_streams", idle_streams)
               .Add("idle_streams_opened", idle_opened)
               .Add("idle_streams_served_after", idle_served)
               .str()
        << "\n";
  } else {
    char line[512];
    std::snprintf(line, sizeof line,
                  "%d callers, %.1f s: %lld good windows ok, %.1f windows/s, latency p50 %.1f ms, "
                  "p90 %.1f ms, p99 %.1f ms, %lld errors on good windows\n",
                  concurrency, elapsed_s, static_cast<long long>(good_ok), rate, p50, p90, p99,
                  static_cast<long long>(good_errors));
    out << line;
    std::snprintf(line, sizeof line,
                  "ideal %.1f windows/s (%d server cores / %.2f ms per window, the median "
                  "processing_ms of %zu windows sent alone): achieved %.2f of ideal; p99/p50 "
                  "%.2f; processing_ms under load: median %.1f ms (includes the wait for a "
                  "worker)\n",
                  ideal, server_cores, cost_ms, calibration_ms.size(), ratio, tail, processing_p50);
    out << line;
    for (auto& [k, v] : total.good_errors) out << "  " << k << ": " << v << "\n";
    if (total.malformed_sent > 0) {
      std::snprintf(
          line, sizeof line,
          "malformed windows: %lld sent, %lld INVALID_ARGUMENT, %lld answered otherwise\n",
          static_cast<long long>(total.malformed_sent),
          static_cast<long long>(total.malformed_invalid_argument),
          static_cast<long long>(malformed_other));
      out << line;
      for (auto& [k, v] : total.malformed_other) out << "  " << k << ": " << v << "\n";
    }
    if (idle_streams > 0) {
      std::snprintf(line, sizeof line,
                    "idle streams: %d opened, %d answered their first window, %d still served "
                    "after the run\n",
                    idle_streams, idle_opened, idle_served);
      out << line;
    }
  }
  // Every good window answered, every malformed one refused as it should be; and some good
  // window went through unless all were meant to be malformed.
  const bool good_seen = good_ok > 0 || malformed_fraction >= 1;
  const bool idle_ok = idle_opened == idle_streams && idle_served == idle_streams;
  return good_errors == 0 && malformed_other == 0 && good_seen && idle_ok ? kExitOk : kExitFailure;
}

}  // namespace bdx
