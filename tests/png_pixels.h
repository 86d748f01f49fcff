// Reads an 8-bit, non-interlaced PNG (grey, RGB or RGBA; what Chromium's screenshots and
// PLplot's pngcairo write) into RGB pixels, so that a test can tell a picture from a blank.
#ifndef BEARINGDX_TESTS_PNG_PIXELS_H_
#define BEARINGDX_TESTS_PNG_PIXELS_H_

#include <cstdint>
#include <string>
#include <vector>

namespace bdx::testing {

struct PngImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row by row
};

// False, with *error saying why, for a file that is not such a PNG.
bool ReadPng(const std::string& path, PngImage* out, std::string* error);

// Writes `image` as an 8-bit RGB PNG (for tests of the checks themselves).
bool WritePng(const std::string& path, const PngImage& image);

// Fraction of pixels that differ from the most common colour by more than `tolerance` in
// some channel: 0 for a blank page.
double NonBackgroundFraction(const PngImage& image, int tolerance = 24);

}  // namespace bdx::testing

#endif  // BEARINGDX_TESTS_PNG_PIXELS_H_
