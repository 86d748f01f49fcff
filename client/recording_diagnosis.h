// Shared by diagnose, evaluate and bench: read a recording, settle its rate and speed, and
// send its windows through one DiagnoseStream.
#ifndef BEARINGDX_CLIENT_RECORDING_DIAGNOSIS_H_
#define BEARINGDX_CLIENT_RECORDING_DIAGNOSIS_H_

#include <functional>
#include <string>
#include <vector>

#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "client/rpc_client.h"
#include "client/windowing.h"
#include "engine/core/status.h"
#include "engine/io/signal_file.h"

namespace bdx {

struct RecordingOptions {
  std::string channel = "DE";  // CWRU channel suffix
  double sample_rate_hz = 0;   // --fs: used when the file does not say; 0 = none
  double shaft_speed_rpm = 0;  // --rpm: overrides the file's; 0 = take the file's
  // --nominal-rpm: when no speed is known, windows go with speed 0 and this nominal, and the
  // server estimates the speed (DiagnoseResponse.estimated_shaft_speed_rpm); 0 = none.
  double nominal_shaft_speed_rpm = 0;
  // .mat: --variable, --fs-variable, --rpm-variable (engine/io/signal_file.h, ReadOptions).
  std::string variable, fs_variable, rpm_variable;
};

// Reads `path`. The rate comes from the file, else options.sample_rate_hz, else the row of a
// MANIFEST.tsv beside the file that lists it (the CWRU layout: .mat files carry no rate),
// else an InvalidArgument saying to pass --fs. The speed: options.shaft_speed_rpm, else the
// file, else that manifest row, else 0 when a nominal speed is given (the server estimates
// it), else an InvalidArgument saying to pass --rpm (or --nominal-rpm).
Status LoadRecording(const std::string& path, const RecordingOptions& options, Recording* out);

// The request fields common to every window of a recording.
struct WindowRequestTemplate {
  std::string bearing;
  std::string asset_id;
  std::string database_version;
  bearingdx::v1::MatchMode match_mode = bearingdx::v1::MATCH_MODE_UNSPECIFIED;
  bool include_evidence = false;       // ask for DiagnoseResponse.evidence (--plot)
  double nominal_shaft_speed_rpm = 0;  // sent with windows of unknown speed (0)
};

// Sends every span as one request (sequence = window index) over a few DiagnoseStreams with
// up to two windows in flight on each (the server answers a stream's windows one at a time),
// and calls `on_response` for each answer, in window order, on the calling thread. A stream
// the server refuses at admission (RESOURCE_EXHAUSTED before any answer) leaves its windows
// to the others. Returns OK when every window was answered (an answer may carry a window
// error), else the status of the stream that failed the first unanswered window; with no
// spans, the status of one empty stream.
grpc::Status DiagnoseWindows(
    bearingdx::v1::Diagnosis::Stub* stub, const ClientOptions& options, const Recording& rec,
    const std::vector<WindowSpan>& spans, const WindowRequestTemplate& tmpl,
    const std::function<void(size_t index, const bearingdx::v1::DiagnoseResponse&)>& on_response);

// Fills request.window from samples [span.start, span.start + span.length).
void FillWindow(const Recording& rec, const WindowSpan& span, const WindowRequestTemplate& tmpl,
                bearingdx::v1::DiagnoseRequest* request);

// "none", "inner", "outer", "ball" ("unspecified" for 0).
std::string LocationName(bearingdx::v1::Location l);
// "signature", "envelope_line", "no_defect_evidence", "impulses_without_race_line",
// "impacts_every_second_turn"
// ("unspecified" for 0); the spelling of engine/match/matcher.h's DecisionBasisToString.
std::string BasisName(bearingdx::v1::DecisionBasis b);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_RECORDING_DIAGNOSIS_H_
