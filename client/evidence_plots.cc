#include "client/evidence_plots.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "client/answer_text.h"
#include "client/recording_diagnosis.h"
#include "proto/evidence_convert.h"
#include "proto/location_convert.h"

namespace bdx {

namespace pb = bearingdx::v1;

std::string AnswerSummary(const pb::DiagnoseResponse& r) {
  const std::string loc = LocationName(r.location());
  char buf[160];
  if (r.location() == pb::LOCATION_NONE) {
    std::snprintf(buf, sizeof buf, "none (%s), confidence %.2f", NoneText(r), r.confidence());
  } else if (!r.size_determined()) {
    std::snprintf(buf, sizeof buf, "%s, size not determined (%.3f-%.3f mm), confidence %.2f",
                  loc.c_str(), r.width_low_mm(), r.width_high_mm(), r.confidence());
  } else {
    std::snprintf(buf, sizeof buf, "%s, code %d [%.3g-%.3g mm), confidence %.2f", loc.c_str(),
                  r.range_code(), r.range_min_mm(), r.range_max_mm(), r.confidence());
  }
  return buf;
}

std::string PlotStem(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem) {
    const bool plain =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
    if (!plain) c = '_';
  }
  return stem.empty() ? "recording" : stem;
}

Status PlotResponse(const pb::DiagnoseResponse& r, const std::string& title,
                    const PlotOptions& options, std::vector<std::string>* written) {
  if (!r.has_evidence()) {
    return Status::FailedPrecondition("the answer carries no evidence (include_evidence not set)");
  }
  Evidence evidence;
  EvidenceFromProto(r.evidence(), &evidence);
  PlotAnswer answer;
  answer.title = title;
  if (!LocationFromProto(r.location(), &answer.location)) answer.location = Location::kNone;
  return WritePlots(evidence, answer, options, written);
}

void RepresentativeWindow::Add(size_t window, const pb::DiagnoseResponse& r) {
  if (r.error_code() != 0 || !r.has_evidence()) return;
  const std::string loc = LocationName(r.location());
  auto it = best_.find(loc);
  if (it != best_.end() && it->second.response.confidence() >= r.confidence()) return;
  best_[loc] = Best{window, r};
}

const pb::DiagnoseResponse* RepresentativeWindow::For(const std::string& location,
                                                      size_t* window) const {
  auto it = best_.find(location);
  if (it == best_.end()) return nullptr;
  if (window) *window = it->second.window;
  return &it->second.response;
}

}  // namespace bdx
