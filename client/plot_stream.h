// One PLplot output file as an object: the stream is created in Open and ended in the
// destructor, so every figure has a stream of its own and none outlives its figure.
#ifndef BEARINGDX_CLIENT_PLOT_STREAM_H_
#define BEARINGDX_CLIENT_PLOT_STREAM_H_

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// Colours of cmap0 that the figures use (set by Open).
enum PlotColor {
  kPlotBackground = 0,
  kPlotInk = 1,  // axes, labels, the data
  kPlotBpfo = 2,
  kPlotBpfi = 3,
  kPlotSideband = 4,
  kPlotBsf = 5,
  kPlotFtf = 6,
  kPlotShaft = 7,
  kPlotBand = 8,  // the shaded band
  kPlotDetected = 9,
};

class PlotStream {
 public:
  PlotStream() = default;
  ~PlotStream();
  PlotStream(const PlotStream&) = delete;
  PlotStream& operator=(const PlotStream&) = delete;

  // device: "pngcairo" or "svg". Checks that `path` can be written (PLplot itself would exit
  // the process on failure): IoError naming it otherwise.
  Status Open(const std::string& device, const std::string& path, int width_px, int height_px);

  // A viewport (fractions of the page) with its world window and a framed, labelled box.
  // log_y: y values are log10 of the data (the ticks are labelled as powers of ten).
  // title and subtitle: two lines above the box (either may be empty).
  void Panel(double vx0, double vx1, double vy0, double vy1, double x0, double x1, double y0,
             double y1, bool log_y, const std::string& x_label, const std::string& y_label,
             const std::string& title, const std::string& subtitle);
  void Line(const std::vector<double>& x, const std::vector<double>& y, PlotColor color);
  // Filled circles at (x[i], y[i]).
  void Points(const std::vector<double>& x, const std::vector<double>& y, PlotColor color);
  // A vertical line from y0 to y1 (world), dashed when asked.
  void VerticalMark(double x, double y0, double y1, PlotColor color, bool dashed);
  // Text at world (x, y), justified 0 (left) ... 1 (right).
  void Text(double x, double y, double justify, const std::string& text, PlotColor color);
  // A filled rectangle (world coordinates).
  void FillRect(double x0, double x1, double y0, double y1, PlotColor color);

 private:
  bool open_ = false;
};

// `text` with PLplot's escape character '#' doubled, so that file names print as they are.
std::string PlotEscape(const std::string& text);

}  // namespace bdx

#endif  // BEARINGDX_CLIENT_PLOT_STREAM_H_
