// DiagnoseStream on gRPC's callback API. An open stream holds no thread while it waits for
// the client's next window (on the synchronous API each stream held one of the server's
// threads, and ~80 idle streams starved every Diagnose). Windows are analysed on the hub's
// own threads, one window per stream at a time, answered in order.
//
// Bounds: at most max_streams open at once (one more is answered RESOURCE_EXHAUSTED at
// once), a per-stream window rate, and streams that send nothing for idle_timeout_s are
// closed (DEADLINE_EXCEEDED naming the flag).
#ifndef BEARINGDX_SERVER_DIAGNOSE_STREAM_H_
#define BEARINGDX_SERVER_DIAGNOSE_STREAM_H_

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/diagnosis.grpc.pb.h"

namespace bdx {

class DiagnosisService;
class StreamReactor;

struct StreamHubOptions {
  // DiagnoseStreams open at once; one more is refused with RESOURCE_EXHAUSTED.
  int max_streams = 1000;
  // A stream with no window for this long (and none in progress) is closed with
  // DEADLINE_EXCEEDED, s. 0: never.
  double idle_timeout_s = 300;
  // Threads analysing stream windows. Each waits for a worker's extractor, so a few more
  // than the workers keep them busy while others match or write.
  int threads = 4;
  // Windows one stream may send per second (a bucket holding one second's worth, at least
  // one window); faster ends the stream with RESOURCE_EXHAUSTED. 0: no limit.
  double max_windows_per_s = 1000;
  bool IsValid(std::string* error) const;
};

class StreamHub {
 public:
  using Reactor =
      grpc::ServerBidiReactor<bearingdx::v1::DiagnoseRequest, bearingdx::v1::DiagnoseResponse>;

  // `service` (not owned) analyses the windows and must outlive the hub.
  StreamHub(DiagnosisService* service, StreamHubOptions options);
  ~StreamHub();

  // The reactor for a new stream (gRPC deletes it through OnDone).
  Reactor* Open(grpc::CallbackServerContext* context);

  // Stops the threads after the last queued window; call once the gRPC server has ended
  // every call (Server::Wait returned). Safe to call twice.
  void Shutdown();

  int open_streams() const;

 private:
  friend class StreamReactor;
  // False (with the reason) when max_streams are open already.
  bool Admit(StreamReactor* reactor, std::string* why);
  void Leave(StreamReactor* reactor);
  void Submit(std::function<void()> task);
  void WorkLoop();
  void ReapLoop();

  DiagnosisService* service_;
  const StreamHubOptions options_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;
  std::condition_variable reap_cv_;
  std::deque<std::function<void()>> tasks_;
  std::set<StreamReactor*> open_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  std::thread reaper_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DIAGNOSE_STREAM_H_
