#include "server/diagnose_stream.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "server/diagnosis_service.h"
#include "server/grpc_status.h"
#include "server/token_bucket.h"

namespace bdx {

namespace pb = bearingdx::v1;
using Clock = std::chrono::steady_clock;

bool StreamHubOptions::IsValid(std::string* error) const {
  if (max_streams < 1 || max_streams > 1000000) {
    *error = "--max-streams must be in [1, 1000000]";
    return false;
  }
  if (!(idle_timeout_s >= 0) || idle_timeout_s > 86400) {
    *error = "--stream-idle-timeout-s must be in [0, 86400] (0: never)";
    return false;
  }
  if (threads < 1 || threads > 1024) {
    *error = "stream threads must be in [1, 1024]";
    return false;
  }
  if (!(max_windows_per_s >= 0) || max_windows_per_s > 1e9) {
    *error = "--max-stream-windows-per-s must be in [0, 1e9] (0: off)";
    return false;
  }
  return true;
}

// One stream. Its state machine: reading (a read is pending: idle, may be reaped) →
// analysing (on a hub thread) → writing → reading ... until the client half-closes, the
// stream breaks a limit, or it is cancelled. `finished_` makes Finish happen exactly once;
// Finish is always called without mu_ held, and nothing of the reactor is touched after it
// (OnDone may delete it at once).
class StreamReactor final : public StreamHub::Reactor {
 public:
  StreamReactor(StreamHub* hub, grpc::CallbackServerContext* context)
      : hub_(hub),
        context_(context),
        start_(Clock::now()),
        last_activity_(start_),
        bucket_(hub->options_.max_windows_per_s, std::max(1.0, hub->options_.max_windows_per_s),
                start_) {}

  // Auth, admission, then the first read.
  void Begin() {
    DiagnosisService* service = hub_->service_;
    if (grpc::Status auth = service->Authorize(context_, "DiagnoseStream"); !auth.ok()) {
      logged_ = true;  // Authorize recorded and logged the refusal
      FinishNow(auth);
      return;
    }
    std::string why;
    if (!hub_->Admit(this, &why)) {
      FinishNow(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, why));
      return;
    }
    admitted_ = true;
    service->metrics()->InFlightAdd(1);
    StartRead(&request_);
  }

  void OnReadDone(bool ok) override {
    std::unique_lock<std::mutex> lock(mu_);
    if (finished_) return;  // reaped while the read was pending
    if (!ok) {              // the client half-closed (or went away)
      lock.unlock();
      FinishOnce(grpc::Status::OK);
      return;
    }
    if (hub_->options_.max_windows_per_s > 0 && !bucket_.TryTake(Clock::now())) {
      std::ostringstream msg;
      msg << "DiagnoseStream sent windows faster than the server's limit of "
          << hub_->options_.max_windows_per_s
          << " windows/s (--max-stream-windows-per-s); slow down or open more streams";
      final_status_ = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, msg.str());
      hub_->service_->metrics()->Record("DiagnoseStream", GrpcCodeName(final_status_.error_code()),
                                        0);
      lock.unlock();
      FinishOnce(final_status_);
      return;
    }
    busy_ = true;
    lock.unlock();
    hub_->Submit([this] { Analyse(); });
  }

  void OnWriteDone(bool ok) override {
    std::unique_lock<std::mutex> lock(mu_);
    if (!ok) {
      lock.unlock();
      FinishOnce(grpc::Status(grpc::StatusCode::CANCELLED, "client went away"));
      return;
    }
    busy_ = false;
    last_activity_ = Clock::now();
    lock.unlock();
    StartRead(&request_);
  }

  void OnDone() override {
    if (admitted_) {
      hub_->Leave(this);
      hub_->service_->metrics()->InFlightAdd(-1);
    }
    if (!logged_) {
      const double ms = MsSince(start_);
      DiagnosisService::LogRpc(
          "DiagnoseStream", context_, final_status_, ms, last_version_,
          " windows=" + std::to_string(windows_) + " window_errors=" + std::to_string(errors_));
    }
    delete this;
  }

  // The reaper's test: marks the stream finished when it has waited for a window since
  // before `cutoff`; the caller then calls FinishIdle() (outside the hub's lock).
  bool MarkIdleSince(Clock::time_point cutoff) {
    std::lock_guard<std::mutex> lock(mu_);
    if (finished_ || busy_ || last_activity_ >= cutoff) return false;
    finished_ = true;
    std::ostringstream msg;
    msg << "DiagnoseStream closed after " << hub_->options_.idle_timeout_s
        << " s without a window (--stream-idle-timeout-s)";
    final_status_ = grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, msg.str());
    return true;
  }
  void FinishIdle() { Finish(final_status_); }

 private:
  // On a hub thread: one window, then its response is written.
  void Analyse() {
    DiagnosisService* service = hub_->service_;
    const Clock::time_point t0 = Clock::now();
    response_.Clear();
    grpc::Status s = service->DiagnoseOne(context_, request_, &response_);
    service->metrics()->Record("DiagnoseStream", GrpcCodeName(s.error_code()),
                               std::chrono::duration<double>(Clock::now() - t0).count());
    ++windows_;
    if (!s.ok()) {
      ++errors_;
      // Problems of the stream itself end it; a bad window only marks its response.
      if (s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED ||
          s.error_code() == grpc::StatusCode::CANCELLED ||
          s.error_code() == grpc::StatusCode::UNAVAILABLE) {
        FinishOnce(s);
        return;
      }
      response_.Clear();
      response_.set_sequence(request_.sequence());
      response_.set_error_code(static_cast<int>(s.error_code()));
      response_.set_error_message(s.error_message());
    } else {
      last_version_ = response_.database_version();
    }
    StartWrite(&response_);
  }

  // Finish unless someone did already; records the status for the log line.
  void FinishOnce(const grpc::Status& s) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (finished_) return;
      finished_ = true;
      final_status_ = s;
    }
    Finish(s);
  }
  void FinishNow(const grpc::Status& s) {
    finished_ = true;
    final_status_ = s;
    Finish(s);
  }

  StreamHub* hub_;
  grpc::CallbackServerContext* context_;
  const Clock::time_point start_;
  std::mutex mu_;
  bool finished_ = false;  // Finish was called or is about to be
  bool busy_ = false;      // a window is being analysed or written: no read is pending
  Clock::time_point last_activity_;
  TokenBucket bucket_;
  bool admitted_ = false;
  bool logged_ = false;
  pb::DiagnoseRequest request_;
  pb::DiagnoseResponse response_;
  int64_t windows_ = 0, errors_ = 0;
  std::string last_version_;
  grpc::Status final_status_;
};

StreamHub::StreamHub(DiagnosisService* service, StreamHubOptions options)
    : service_(service), options_(options) {
  for (int i = 0; i < options_.threads; ++i) workers_.emplace_back([this] { WorkLoop(); });
  reaper_ = std::thread([this] { ReapLoop(); });
}

StreamHub::~StreamHub() { Shutdown(); }

StreamHub::Reactor* StreamHub::Open(grpc::CallbackServerContext* context) {
  auto* reactor = new StreamReactor(this, context);
  reactor->Begin();
  return reactor;
}

bool StreamHub::Admit(StreamReactor* reactor, std::string* why) {
  std::lock_guard<std::mutex> lock(mu_);
  if (static_cast<int>(open_.size()) >= options_.max_streams) {
    *why = "too many open DiagnoseStreams: the server's limit is " +
           std::to_string(options_.max_streams) +
           " (--max-streams); close idle streams or retry with backoff";
    return false;
  }
  open_.insert(reactor);
  return true;
}

void StreamHub::Leave(StreamReactor* reactor) {
  std::lock_guard<std::mutex> lock(mu_);
  open_.erase(reactor);
}

int StreamHub::open_streams() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(open_.size());
}

void StreamHub::Submit(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    tasks_.push_back(std::move(task));
  }
  work_cv_.notify_one();
}

void StreamHub::WorkLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
    if (tasks_.empty()) return;  // stopping, and nothing left to run
    std::function<void()> task = std::move(tasks_.front());
    tasks_.pop_front();
    lock.unlock();
    task();
    lock.lock();
  }
}

void StreamHub::ReapLoop() {
  if (options_.idle_timeout_s <= 0) return;
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.idle_timeout_s));
  // Checked a few times per timeout (at most once a second), so a stream lives at most
  // ~1.25 × the timeout without a window.
  const auto period = std::min<Clock::duration>(std::chrono::seconds(1), timeout / 4);
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    reap_cv_.wait_for(lock, period, [this] { return stopping_; });
    if (stopping_) break;
    std::vector<StreamReactor*> idle;
    const Clock::time_point cutoff = Clock::now() - timeout;
    for (StreamReactor* r : open_) {
      if (r->MarkIdleSince(cutoff)) idle.push_back(r);
    }
    lock.unlock();
    // Marked finished, not yet Finish()ed: none of them can reach OnDone before this.
    for (StreamReactor* r : idle) r->FinishIdle();
    lock.lock();
  }
}

void StreamHub::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return;
    stopping_ = true;
  }
  work_cv_.notify_all();
  reap_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
  if (reaper_.joinable()) reaper_.join();
}

}  // namespace bdx
