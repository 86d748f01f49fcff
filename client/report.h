// diagctl evaluate --report DIR: the evaluation as DIR/index.html, a page a person reads in
// any browser without network or scripts: per-class accuracy, the confusion matrix, a scatter
// of true against estimated width (DIR/width_scatter.png), the per-file table, and each
// file's figures (client/plot.h; images under DIR, linked relatively). Every string from the
// manifest or the server is HTML-escaped.
#ifndef BEARINGDX_CLIENT_REPORT_H_
#define BEARINGDX_CLIENT_REPORT_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "client/evaluation.h"
#include "engine/core/location.h"
#include "engine/core/status.h"

namespace bdx {

// One manifest row as the report shows it.
struct ReportFile {
  std::string file;  // as the manifest names it
  Location truth = Location::kNone;
  double truth_width_mm = 0;
  int truth_code = 0;
  int64_t windows = 0;
  int64_t failed_windows = 0;
  std::array<int64_t, kLocationCount> votes{};  // windows answered none, inner, outer, ball
  MedianSize size;  // over the windows located as the truth (windows == 0: none)
  // The file's figures, paths relative to the report's folder (PNG), and the window shown.
  std::vector<std::string> plots;
  size_t plotted_window = 0;
};

struct ReportOptions {
  // Folder of index.html; created when missing. Required.
  std::string dir;
  // Heading of the page, e.g. the manifest's path. Escaped.
  std::string title = "bearingdx evaluation";
  // Shown under the heading: database build, match mode, window length. Escaped.
  std::string subtitle;

  bool IsValid(std::string* error) const;
};

// `text` with & < > " ' replaced by their character references.
std::string HtmlEscape(const std::string& text);

// Writes options.dir/index.html and options.dir/width_scatter.png (when some fault file has
// a size answer). InvalidArgument naming the field for invalid options; IoError naming the
// path when a file cannot be written.
Status WriteReport(const Evaluation& evaluation, const std::vector<ReportFile>& files,
                   const ReportOptions& options);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_REPORT_H_
