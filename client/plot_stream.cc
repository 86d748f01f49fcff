#include "client/plot_stream.h"

#include <plplot.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace bdx {
namespace {

struct Rgb {
  int r, g, b;
};

// Indexed by PlotColor.
constexpr Rgb kPalette[] = {
    {255, 255, 255},  // background
    {20, 20, 20},     // ink
    {214, 39, 40},    // BPFO: red
    {31, 119, 180},   // BPFI: blue
    {140, 190, 230},  // BPFI sidebands: light blue
    {44, 160, 44},    // 2×BSF: green
    {148, 103, 189},  // FTF: purple
    {127, 127, 127},  // shaft: grey
    {255, 236, 179},  // shaded band: pale amber
    {230, 120, 0},    // detected: orange
};

}  // namespace

// Fontconfig, under Cairo's text, keeps its font cache until the process exits, by design;
// LeakSanitizer (tools/asan-test.sh) is told so. Only sanitizer builds call this hook.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

std::string PlotEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

Status PlotStream::Open(const std::string& device, const std::string& path, int width_px,
                        int height_px) {
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fclose(f);
  } else {
    return Status::IoError("cannot write " + path + ": " + std::strerror(errno));
  }
  PLINT stream = 0;
  plmkstrm(&stream);
  open_ = true;
  plsdev(device.c_str());
  plsfnam(path.c_str());
  plspage(0, 0, width_px, height_px, 0, 0);
  for (size_t i = 0; i < sizeof(kPalette) / sizeof(kPalette[0]); ++i) {
    plscol0(static_cast<PLINT>(i), kPalette[i].r, kPalette[i].g, kPalette[i].b);
  }
  plinit();
  pladv(0);
  plschr(0, 0.8);
  return Status::Ok();
}

PlotStream::~PlotStream() {
  if (open_) plend1();
}

void PlotStream::Panel(double vx0, double vx1, double vy0, double vy1, double x0, double x1,
                       double y0, double y1, bool log_y, const std::string& x_label,
                       const std::string& y_label, const std::string& title,
                       const std::string& subtitle) {
  plvpor(vx0, vx1, vy0, vy1);
  plwind(x0, x1, y0, y1);
  plcol0(kPlotInk);
  plwidth(1);
  pllsty(1);
  plbox(x_label.empty() ? "bcst" : "bcnst", 0, 0, log_y ? "bcnstlv" : "bcnstv", 0, 0);
  pllab(PlotEscape(x_label).c_str(), PlotEscape(y_label).c_str(), "");
  if (!title.empty())
    plmtex("t", subtitle.empty() ? 1.2 : 2.6, 0.5, 0.5, PlotEscape(title).c_str());
  if (!subtitle.empty()) plmtex("t", 1.0, 0.5, 0.5, PlotEscape(subtitle).c_str());
}

void PlotStream::Line(const std::vector<double>& x, const std::vector<double>& y, PlotColor color) {
  plcol0(color);
  pllsty(1);
  plline(static_cast<PLINT>(std::min(x.size(), y.size())), x.data(), y.data());
}

void PlotStream::Points(const std::vector<double>& x, const std::vector<double>& y,
                        PlotColor color) {
  if (x.empty()) return;
  plcol0(color);
  plssym(0, 1.4);
  plpoin(static_cast<PLINT>(std::min(x.size(), y.size())), x.data(), y.data(), 17);
}

void PlotStream::VerticalMark(double x, double y0, double y1, PlotColor color, bool dashed) {
  PLFLT xs[2] = {x, x};
  PLFLT ys[2] = {y0, y1};
  plcol0(color);
  pllsty(dashed ? 2 : 1);
  plline(2, xs, ys);
  pllsty(1);
}

void PlotStream::Text(double x, double y, double justify, const std::string& text,
                      PlotColor color) {
  plcol0(color);
  plptex(x, y, 1, 0, justify, PlotEscape(text).c_str());
}

void PlotStream::FillRect(double x0, double x1, double y0, double y1, PlotColor color) {
  PLFLT xs[4] = {x0, x1, x1, x0};
  PLFLT ys[4] = {y0, y0, y1, y1};
  plcol0(color);
  plfill(4, xs, ys);
}

}  // namespace bdx
