#include "client/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "client/plot.h"
#include "engine/io/file_util.h"

namespace bdx {
namespace {

constexpr Location kLocations[kLocationCount] = {Location::kNone, Location::kInnerRace,
                                                 Location::kOuterRace, Location::kBall};

std::string Name(Location l) { return std::string(LocationToString(l)); }

// A fraction as "97.5 %", "-" when undefined (NaN).
std::string Percent(double fraction) {
  if (std::isnan(fraction)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100 * fraction);
  return buf;
}

std::string Fixed(double v, const char* format) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

const char kStyle[] =
    "body{font-family:sans-serif;margin:2em;color:#222}"
    "table{border-collapse:collapse;margin:1em 0}"
    "td,th{border:1px solid #999;padding:4px 8px;text-align:right}"
    "th{background:#eee}td.name{text-align:left}"
    "td.hit{background:#cfe8cf}img{max-width:100%;border:1px solid #ccc;margin:4px 0}"
    "section.file{margin:2em 0;border-top:2px solid #ccc}";

void AccuracyTable(const Evaluation& e, std::ostream& html) {
  html << "<h2>Per-class accuracy</h2>\n<table id=\"accuracy\">\n<tr><th>class</th><th>windows"
          "</th><th>window accuracy</th><th>files</th><th>file accuracy (majority)</th></tr>\n";
  for (Location l : kLocations) {
    const ClassStats& s = e.stats()[LocationIndex(l)];
    html << "<tr><td class=\"name\">" << Name(l) << "</td><td>" << s.windows << "</td><td>"
         << Percent(e.WindowAccuracy(l)) << "</td><td>" << s.files << "</td><td>"
         << Percent(e.FileAccuracy(l)) << "</td></tr>\n";
  }
  html << "</table>\n<p>All windows: " << Percent(e.OverallWindowAccuracy())
       << " located correctly; healthy false alarms " << Percent(e.HealthyFalseAlarmRate())
       << "; range code (correctly located fault windows) " << Percent(e.RangeCodeAccuracy())
       << "; mean |width error| " << Fixed(e.MeanWidthErrorMm(), "%.3f")
       << " mm; width interval holds the truth " << Percent(e.WidthIntervalCoverage())
       << "; median fit ratio " << Fixed(e.MedianFitRatio(), "%.2f")
       << " (at most 1: the model describes the window; " << Percent(e.WithinModelRate())
       << " of located fault windows); failed windows " << e.FailedWindows() << ".</p>\n";
}

void ConfusionTable(const Evaluation& e, std::ostream& html) {
  html << "<h2>Confusion matrix (windows)</h2>\n<table id=\"confusion\">\n"
          "<tr><th>truth \\ answer</th>";
  for (Location l : kLocations) html << "<th>" << Name(l) << "</th>";
  html << "</tr>\n";
  for (Location t : kLocations) {
    html << "<tr><th>" << Name(t) << "</th>";
    for (Location p : kLocations) {
      html << "<td" << (t == p ? " class=\"hit\"" : "") << ">"
           << e.confusion()[LocationIndex(t)][LocationIndex(p)] << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</table>\n";
}

void FileTable(const std::vector<ReportFile>& files, std::ostream& html) {
  html << "<h2>Files</h2>\n<table id=\"files\">\n<tr><th>file</th><th>truth</th><th>true width "
          "(mm)</th><th>code</th><th>windows</th><th>none</th><th>inner</th><th>outer</th>"
          "<th>ball</th><th>failed</th><th>median width (mm)</th><th>median code</th></tr>\n";
  for (size_t i = 0; i < files.size(); ++i) {
    const ReportFile& f = files[i];
    html << "<tr><td class=\"name\"><a href=\"#file-" << i << "\">" << HtmlEscape(f.file)
         << "</a></td><td class=\"name\">" << Name(f.truth) << "</td><td>"
         << Fixed(f.truth_width_mm, "%.4f") << "</td><td>" << f.truth_code << "</td><td>"
         << f.windows << "</td>";
    for (Location l : kLocations) {
      html << "<td" << (l == f.truth ? " class=\"hit\"" : "") << ">" << f.votes[LocationIndex(l)]
           << "</td>";
    }
    html << "<td>" << f.failed_windows << "</td><td>"
         << (f.size.windows ? Fixed(f.size.width_mm, "%.4f") : "-") << "</td><td>"
         << (f.size.windows ? std::to_string(f.size.range_code) : "-") << "</td></tr>\n";
  }
  html << "</table>\n";
}

void FileFigures(const std::vector<ReportFile>& files, std::ostream& html) {
  html << "<h2>Figures</h2>\n";
  for (size_t i = 0; i < files.size(); ++i) {
    const ReportFile& f = files[i];
    html << "<section class=\"file\" id=\"file-" << i << "\">\n<h3>" << HtmlEscape(f.file)
         << " (truth " << Name(f.truth) << ")</h3>\n";
    if (f.plots.empty()) html << "<p>No figures: no window was answered with evidence.</p>\n";
    if (!f.plots.empty()) html << "<p>Window " << f.plotted_window << ".</p>\n";
    for (const std::string& plot : f.plots) {
      html << "<img src=\"" << HtmlEscape(plot) << "\" alt=\"" << HtmlEscape(plot) << "\">\n";
    }
    html << "</section>\n";
  }
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool ReportOptions::IsValid(std::string* error) const {
  if (dir.empty()) {
    *error = "dir must be set";
    return false;
  }
  return true;
}

Status WriteReport(const Evaluation& evaluation, const std::vector<ReportFile>& files,
                   const ReportOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("report options: " + error);
  std::error_code ec;
  std::filesystem::create_directories(options.dir, ec);
  if (ec)
    return Status::IoError("cannot create report folder " + options.dir + ": " + ec.message());
  std::vector<WidthPoint> points;
  for (const ReportFile& f : files) {
    if (f.truth != Location::kNone && f.size.windows > 0) {
      points.push_back({f.truth_width_mm, f.size.width_mm, f.truth});
    }
  }
  const std::string scatter = "width_scatter.png";
  if (!points.empty()) {
    BDX_RETURN_IF_ERROR(WriteWidthScatter(points, "true vs estimated width",
                                          (std::filesystem::path(options.dir) / scatter).string()));
  }
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << HtmlEscape(options.title) << "</title>\n<style>" << kStyle
       << "</style>\n</head>\n<body>\n"
       << "<h1>" << HtmlEscape(options.title) << "</h1>\n";
  if (!options.subtitle.empty()) html << "<p>" << HtmlEscape(options.subtitle) << "</p>\n";
  AccuracyTable(evaluation, html);
  ConfusionTable(evaluation, html);
  html << "<h2>Width: truth against estimate</h2>\n";
  if (points.empty()) {
    html << "<p>No fault file has a size answer.</p>\n";
  } else {
    html << "<img id=\"width-scatter\" src=\"" << scatter
         << "\" alt=\"true vs estimated width\">\n";
  }
  FileTable(files, html);
  FileFigures(files, html);
  html << "</body>\n</html>\n";
  const std::string path = (std::filesystem::path(options.dir) / "index.html").string();
  return WriteFileAtomically(path, html.str());
}

}  // namespace bdx
