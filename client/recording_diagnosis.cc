#include "client/recording_diagnosis.h"

#include <algorithm>
#include <filesystem>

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
  } else if (!(out->shaft_speed_rpm > 0)) {
    return Status::InvalidArgument(path + ": the file does not give the shaft speed; pass --rpm R");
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
  request->set_database_version(tmpl.database_version);
  request->set_match_mode(tmpl.match_mode);
}

grpc::Status DiagnoseWindows(
    pb::Diagnosis::Stub* stub, const ClientOptions& options, const Recording& rec,
    const std::vector<WindowSpan>& spans, const WindowRequestTemplate& tmpl,
    const std::function<void(size_t index, const pb::DiagnoseResponse&)>& on_response) {
  grpc::ClientContext context;
  // The deadline covers the whole stream: the per-RPC timeout for each window.
  ClientOptions stream_options = options;
  stream_options.timeout_s = options.timeout_s * std::max<size_t>(1, spans.size());
  PrepareContext(&context, stream_options);
  auto stream = stub->DiagnoseStream(&context);
  pb::DiagnoseRequest request;
  pb::DiagnoseResponse response;
  // One window in flight at a time keeps memory flat; the server answers in order.
  for (size_t i = 0; i < spans.size(); ++i) {
    FillWindow(rec, spans[i], tmpl, &request);
    request.set_sequence(i);
    if (!stream->Write(request)) break;
    if (!stream->Read(&response)) break;
    on_response(i, response);
  }
  stream->WritesDone();
  while (stream->Read(&response)) {
  }
  return stream->Finish();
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
    default:
      return "unspecified";
  }
}

}  // namespace bdx
