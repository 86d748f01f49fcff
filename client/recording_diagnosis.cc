#include "client/recording_diagnosis.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "engine/io/manifest.h"

namespace bdx {

namespace pb = bearingdx::v1;

namespace {

// The row for `path` in a MANIFEST.tsv beside it (the CWRU layout), if there is one.
bool FindInSiblingManifest(const std::string& path, ManifestEntry* out) {
  const std::filesystem::path p(path);
  const std::filesystem::path manifest = p.parent_path() / "MANIFEST.tsv";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(manifest, ec)) return false;
  std::vector<ManifestEntry> entries;
  if (!ReadManifest(manifest.string(), &entries).ok()) return false;
  for (const ManifestEntry& e : entries) {
    if (e.file == p.filename().string()) {
      *out = e;
      return true;
    }
  }
  return false;
}

}  // namespace

Status LoadRecording(const std::string& path, const RecordingOptions& options, Recording* out) {
  ReadOptions read;
  read.channel = options.channel;
  read.sample_rate_hz = options.sample_rate_hz;
  read.variable = options.variable;
  read.fs_variable = options.fs_variable;
  read.rpm_variable = options.rpm_variable;
  BDX_RETURN_IF_ERROR(ReadSignalFile(path, read, out));
  ManifestEntry listed;
  const bool in_manifest = FindInSiblingManifest(path, &listed);
  if (!(out->sample_rate_hz > 0)) {
    if (options.sample_rate_hz > 0) {
      out->sample_rate_hz = options.sample_rate_hz;
    } else if (in_manifest && listed.sample_rate_hz > 0) {
      out->sample_rate_hz = listed.sample_rate_hz;
    } else {
      return Status::InvalidArgument(path +
                                     ": the file does not give its sample rate (and no "
                                     "MANIFEST.tsv beside it lists the file); pass --fs HZ");
    }
  }
  if (!(options.shaft_speed_rpm > 0) && !(out->shaft_speed_rpm > 0) && in_manifest &&
      listed.rpm > 0) {
    out->shaft_speed_rpm = listed.rpm;
  }
  if (options.shaft_speed_rpm > 0) {
    out->shaft_speed_rpm = options.shaft_speed_rpm;
  } else if (!(out->shaft_speed_rpm > 0) && !(options.nominal_shaft_speed_rpm > 0)) {
    return Status::InvalidArgument(path +
                                   ": the file does not give the shaft speed; pass --rpm R (or "
                                   "--nominal-rpm R to have it estimated from the signal)");
  }
  return Status::Ok();
}

void FillWindow(const Recording& rec, const WindowSpan& span, const WindowRequestTemplate& tmpl,
                pb::DiagnoseRequest* request) {
  pb::Window* w = request->mutable_window();
  w->mutable_samples()->Reserve(static_cast<int>(span.length));
  w->mutable_samples()->Clear();
  for (size_t i = 0; i < span.length; ++i) {
    w->add_samples(static_cast<float>(rec.samples_g[span.start + i]));
  }
  w->set_sample_rate_hz(rec.sample_rate_hz);
  w->set_shaft_speed_rpm(rec.shaft_speed_rpm);
  w->set_bearing(tmpl.bearing);
  w->set_asset_id(tmpl.asset_id);
  w->set_nominal_shaft_speed_rpm(tmpl.nominal_shaft_speed_rpm);
  request->set_database_version(tmpl.database_version);
  request->set_match_mode(tmpl.match_mode);
  request->set_include_evidence(tmpl.include_evidence);
}

namespace {

// Windows of one recording spread over a few DiagnoseStreams. The server answers each stream's
// windows one at a time, in order, so several streams keep its workers busy, and each stream
// has a second window already sent while the first is analysed. Each stream takes the next
// unsent window when it has room, so a slow or refused stream does not hold the others up.
class WindowPipeline {
 public:
  // Streams opened and windows each keeps in flight (one analysed, one queued behind it).
  static constexpr size_t kMaxStreams = 4;
  static constexpr size_t kDepth = 2;

  WindowPipeline(pb::Diagnosis::Stub* stub, const ClientOptions& options, const Recording& rec,
                 const std::vector<WindowSpan>& spans, const WindowRequestTemplate& tmpl)
      : stub_(stub),
        options_(options),
        rec_(rec),
        spans_(spans),
        tmpl_(tmpl),
        answers_(spans.size()) {
    for (size_t i = 0; i < spans.size(); ++i) todo_.push_back(i);
  }

  grpc::Status Run(
      const std::function<void(size_t index, const pb::DiagnoseResponse&)>& on_response) {
    const size_t n = spans_.size();
    const size_t streams = std::clamp<size_t>(n, 1, kMaxStreams);
    live_ = streams;
    std::vector<std::thread> workers;
    for (size_t s = 0; s < streams; ++s) workers.emplace_back([this] { Stream(); });
    grpc::Status result = grpc::Status::OK;
    std::unique_lock<std::mutex> lock(mu_);
    for (size_t i = 0; i < n; ++i) {
      cv_.wait(lock, [&] { return answers_[i].state != Answer::kPending || live_ == 0; });
      if (answers_[i].state != Answer::kAnswered) {
        result = answers_[i].state == Answer::kFailed ? answers_[i].status : last_status_;
        break;
      }
      pb::DiagnoseResponse response = std::move(answers_[i].response);
      lock.unlock();
      on_response(i, response);
      lock.lock();
    }
    stop_ = true;
    for (grpc::ClientContext* c : contexts_) c->TryCancel();
    cv_.notify_all();
    lock.unlock();
    for (std::thread& t : workers) t.join();
    if (result.ok() && n == 0) result = last_status_;
    return result;
  }

 private:
  struct Answer {
    enum State { kPending, kAnswered, kFailed } state = kPending;
    pb::DiagnoseResponse response;
    grpc::Status status;  // why, when kFailed
  };

  // One stream: a writer thread sends windows while this thread reads the answers.
  void Stream() {
    grpc::ClientContext context;
    // The deadline covers the whole stream: the per-RPC timeout for each window it may carry.
    ClientOptions stream_options = options_;
    stream_options.timeout_s = options_.timeout_s * std::max<size_t>(1, spans_.size());
    PrepareContext(&context, stream_options);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (stop_) return Leave(grpc::Status::CANCELLED, {});
      contexts_.push_back(&context);
    }
    auto stream = stub_->DiagnoseStream(&context);
    // Guarded by mu_: sent, not yet answered; the writer has stopped; the reader has stopped.
    std::deque<size_t> in_flight;
    bool writer_done = false, broken = false;
    bool answered_any = false;  // until then the server may still refuse this stream
    std::thread writer([&] {
      pb::DiagnoseRequest request;
      for (;;) {
        size_t i;
        {
          std::unique_lock<std::mutex> lock(mu_);
          // Room for a window and one to send, or nothing left: no window unsent and no other
          // stream that may yet be refused and hand its windows back.
          auto nothing_left = [&] {
            return todo_.empty() && at_risk_ == (answered_any ? 0 : in_flight.size());
          };
          cv_.wait(lock, [&] {
            return stop_ || broken || (in_flight.size() < kDepth && !todo_.empty()) ||
                   nothing_left();
          });
          if (stop_ || broken || todo_.empty()) break;
          i = todo_.front();
          todo_.pop_front();
          in_flight.push_back(i);
          if (!answered_any) ++at_risk_;
          cv_.notify_all();
        }
        FillWindow(rec_, spans_[i], tmpl_, &request);
        request.set_sequence(i);
        if (!stream->Write(request)) break;
      }
      stream->WritesDone();
      std::lock_guard<std::mutex> lock(mu_);
      writer_done = true;
      cv_.notify_all();
    });
    pb::DiagnoseResponse response;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return stop_ || !in_flight.empty() || writer_done; });
        if (in_flight.empty()) break;
      }
      if (!stream->Read(&response)) break;
      std::lock_guard<std::mutex> lock(mu_);
      Answer& a = answers_[in_flight.front()];
      in_flight.pop_front();
      a.response = std::move(response);
      a.state = Answer::kAnswered;
      if (!answered_any) at_risk_ -= in_flight.size() + 1;
      answered_any = true;
      cv_.notify_all();
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      broken = true;
      cv_.notify_all();
    }
    // A Write still pending returns false once the call has ended (Run cancels the streams
    // it no longer needs); cancelling here would replace the server's status.
    while (stream->Read(&response)) {
    }
    writer.join();
    const grpc::Status status = stream->Finish();
    std::lock_guard<std::mutex> lock(mu_);
    contexts_.erase(std::find(contexts_.begin(), contexts_.end(), &context));
    // A stream the server refused before answering anything (its --max-streams) hands its
    // windows back to the others; otherwise they fail with its status.
    const bool refused =
        !answered_any && status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED && live_ > 1;
    if (!answered_any) at_risk_ -= in_flight.size();
    if (refused) {
      std::vector<size_t> back(in_flight.begin(), in_flight.end());
      todo_.insert(todo_.end(), back.begin(), back.end());
      std::sort(todo_.begin(), todo_.end());
      if (live_ > 0) --live_;
      cv_.notify_all();
      return;
    }
    Leave(status, in_flight);
  }

  // Under mu_ (or before the stream is known): the stream is done.
  void Leave(const grpc::Status& status, const std::deque<size_t>& lost) {
    for (size_t i : lost) {
      answers_[i].state = Answer::kFailed;
      answers_[i].status = status;
    }
    // A stream that ends early (cancelled by Run's own stop excepted) leaves its status for
    // the windows nobody will answer.
    if (!status.ok() && !(stop_ && status.error_code() == grpc::StatusCode::CANCELLED))
      last_status_ = status;
    if (live_ > 0) --live_;
    cv_.notify_all();
  }

  pb::Diagnosis::Stub* stub_;
  const ClientOptions& options_;
  const Recording& rec_;
  const std::vector<WindowSpan>& spans_;
  const WindowRequestTemplate& tmpl_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<size_t> todo_;  // windows not yet sent, lowest first
  std::vector<Answer> answers_;
  std::vector<grpc::ClientContext*> contexts_;  // of the streams open now
  size_t live_ = 0;                             // streams not yet done
  // Windows in flight on streams not yet answered: a refusal may still hand them back.
  size_t at_risk_ = 0;
  bool stop_ = false;
  grpc::Status last_status_;  // of the last stream that ended with an error
};

}  // namespace

grpc::Status DiagnoseWindows(
    pb::Diagnosis::Stub* stub, const ClientOptions& options, const Recording& rec,
    const std::vector<WindowSpan>& spans, const WindowRequestTemplate& tmpl,
    const std::function<void(size_t index, const pb::DiagnoseResponse&)>& on_response) {
  WindowPipeline pipeline(stub, options, rec, spans, tmpl);
  return pipeline.Run(on_response);
}

std::string LocationName(pb::Location l) {
  switch (l) {
    case pb::LOCATION_NONE:
      return "none";
    case pb::LOCATION_INNER_RACE:
      return "inner";
    case pb::LOCATION_OUTER_RACE:
      return "outer";
    case pb::LOCATION_BALL:
      return "ball";
    default:
      return "unspecified";
  }
}

std::string BasisName(pb::DecisionBasis b) {
  switch (b) {
    case pb::DECISION_BASIS_SIGNATURE:
      return "signature";
    case pb::DECISION_BASIS_ENVELOPE_LINE:
      return "envelope_line";
    case pb::DECISION_BASIS_NO_DEFECT_EVIDENCE:
      return "no_defect_evidence";
    case pb::DECISION_BASIS_IMPULSES_WITHOUT_RACE_LINE:
      return "impulses_without_race_line";
    case pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN:
      return "impacts_every_second_turn";
    default:
      return "unspecified";
  }
}

}  // namespace bdx
