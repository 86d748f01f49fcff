// diagctl's pictures of a server's answers (diagnose --plot, evaluate --report): the figures of
// client/plot.h drawn from the DiagnoseResponse.evidence the server returned, so that a
// picture shows what that answer rested on.
#ifndef BEARINGDX_CLIENT_EVIDENCE_PLOTS_H_
#define BEARINGDX_CLIENT_EVIDENCE_PLOTS_H_

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "bearingdx/v1/diagnosis.pb.h"
#include "client/plot.h"
#include "engine/core/status.h"

namespace bdx {

// The answer in a few words: "outer, code 3 [0.356-0.533 mm), confidence 0.82", "inner, size
// not determined (codes 1-7), confidence 0.41", "none (no defect evidence)".
std::string AnswerSummary(const bearingdx::v1::DiagnoseResponse& r);

// A file stem for the figures of `path`: its name without folder and extension, characters
// other than letters, digits, '.', '-' and '_' replaced by '_'.
std::string PlotStem(const std::string& path);

// Draws r.evidence with `title` into options.dir under options.name (client/plot.h).
// FailedPrecondition when the response carries no evidence (the request did not ask).
Status PlotResponse(const bearingdx::v1::DiagnoseResponse& r, const std::string& title,
                    const PlotOptions& options, std::vector<std::string>* written);

// The window a recording's figures show: of the windows answered with the recording's
// majority location, the most confident one.
class RepresentativeWindow {
 public:
  void Add(size_t window, const bearingdx::v1::DiagnoseResponse& r);
  // For the majority `location` name ("outer", ...); null when no window had it.
  const bearingdx::v1::DiagnoseResponse* For(const std::string& location, size_t* window) const;

 private:
  struct Best {
    size_t window = 0;
    bearingdx::v1::DiagnoseResponse response;
  };
  std::map<std::string, Best> best_;  // per location name
};

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_EVIDENCE_PLOTS_H_
