#include "tests/png_pixels.h"

#include <zlib.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>

namespace bdx::testing {
namespace {

uint32_t BigEndian32(const std::string& s, size_t at) {
  return (static_cast<uint32_t>(static_cast<uint8_t>(s[at])) << 24) |
         (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<uint8_t>(s[at + 3]));
}

int Paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

}  // namespace

bool ReadPng(const std::string& path, PngImage* out, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  if (s.size() < 33 || s.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) != 0) {
    *error = path + ": not a PNG";
    return false;
  }
  std::string idat;
  int depth = 0, color = 0, interlace = 0;
  for (size_t at = 8; at + 8 <= s.size();) {
    const uint32_t length = BigEndian32(s, at);
    const std::string type = s.substr(at + 4, 4);
    if (at + 12 + length > s.size()) break;
    if (type == "IHDR") {
      out->width = static_cast<int>(BigEndian32(s, at + 8));
      out->height = static_cast<int>(BigEndian32(s, at + 12));
      depth = static_cast<uint8_t>(s[at + 16]);
      color = static_cast<uint8_t>(s[at + 17]);
      interlace = static_cast<uint8_t>(s[at + 20]);
    } else if (type == "IDAT") {
      idat += s.substr(at + 8, length);
    }
    at += 12 + length;
  }
  const int channels = color == 0 ? 1 : color == 2 ? 3 : color == 6 ? 4 : 0;
  if (depth != 8 || channels == 0 || interlace != 0 || out->width <= 0 || out->height <= 0) {
    *error = path + ": only 8-bit non-interlaced grey/RGB/RGBA PNGs are read";
    return false;
  }
  const size_t stride = static_cast<size_t>(out->width) * channels;
  std::vector<uint8_t> raw((stride + 1) * out->height);
  uLongf raw_size = raw.size();
  if (uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
          Z_OK ||
      raw_size != raw.size()) {
    *error = path + ": image data does not inflate to its size";
    return false;
  }
  std::vector<uint8_t> pixels(stride * out->height), previous(stride, 0);
  for (int y = 0; y < out->height; ++y) {
    const uint8_t filter = raw[y * (stride + 1)];
    const uint8_t* line = &raw[y * (stride + 1) + 1];
    uint8_t* row = &pixels[y * stride];
    for (size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<size_t>(channels) ? row[x - channels] : 0;
      const int b = previous[x];
      const int c = x >= static_cast<size_t>(channels) ? previous[x - channels] : 0;
      const int predictor = filter == 1   ? a
                            : filter == 2 ? b
                            : filter == 3 ? (a + b) / 2
                            : filter == 4 ? Paeth(a, b, c)
                                          : 0;
      row[x] = static_cast<uint8_t>(line[x] + predictor);
    }
    previous.assign(row, row + stride);
  }
  out->rgb.resize(static_cast<size_t>(out->width) * out->height * 3);
  for (size_t i = 0; i < static_cast<size_t>(out->width) * out->height; ++i) {
    for (int k = 0; k < 3; ++k) {
      out->rgb[3 * i + k] = pixels[i * channels + (channels == 1 ? 0 : k)];
    }
  }
  return true;
}

bool WritePng(const std::string& path, const PngImage& image) {
  auto be32 = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size());
    return be32(static_cast<uint32_t>(data.size())) + body + be32(static_cast<uint32_t>(crc));
  };
  std::string raw;
  const size_t stride = static_cast<size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    raw += '\0';  // filter: none
    raw.append(reinterpret_cast<const char*>(&image.rgb[y * stride]), stride);
  }
  std::string packed(compressBound(raw.size()), '\0');
  uLongf packed_size = packed.size();
  if (compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
               reinterpret_cast<const Bytef*>(raw.data()), raw.size()) != Z_OK) {
    return false;
  }
  packed.resize(packed_size);
  const std::string header =
      be32(image.width) + be32(image.height) + std::string("\x08\x02\0\0\0", 5);
  std::ofstream out(path, std::ios::binary);
  out << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", header) << chunk("IDAT", packed)
      << chunk("IEND", "");
  return static_cast<bool>(out);
}

double NonBackgroundFraction(const PngImage& image, int tolerance) {
  const size_t n = image.rgb.size() / 3;
  if (n == 0) return 0;
  std::map<uint32_t, size_t> counts;
  for (size_t i = 0; i < n; ++i) {
    ++counts[(image.rgb[3 * i] << 16) | (image.rgb[3 * i + 1] << 8) | image.rgb[3 * i + 2]];
  }
  uint32_t background = 0;
  size_t most = 0;
  for (const auto& [colour, count] : counts) {
    if (count > most) {
      most = count;
      background = colour;
    }
  }
  size_t differ = 0;
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int bg = static_cast<int>((background >> (16 - 8 * k)) & 0xFF);
      if (std::abs(image.rgb[3 * i + k] - bg) > tolerance) {
        ++differ;
        break;
      }
    }
  }
  return static_cast<double>(differ) / static_cast<double>(n);
}

}  // namespace bdx::testing
