#pragma once
// Reads the pixels of a PNG (8-bit RGB or RGBA, not interlaced: what Chromium's --screenshot
// writes) so a test can check what a browser actually rendered. Test support only.

#include <zlib.h>

#include <array>
#include <cstdlib>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::test {

struct Image {
  int width = 0, height = 0;
  std::vector<std::array<std::uint8_t, 3>> rgb;  // row-major
  [[nodiscard]] const std::array<std::uint8_t, 3>& at(int x, int y) const { return rgb[static_cast<std::size_t>(y) * width + x]; }
};

inline std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at])) << 24) | (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 2])) << 8) | static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 3]));
}

// Throws std::runtime_error saying what it cannot read.
inline Image read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (file.size() < 8 || file.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw std::runtime_error(path + ": not a PNG");
  Image img;
  int channels = 0;
  std::string idat;
  for (std::size_t at = 8; at + 8 <= file.size();) {
    const std::uint32_t length = be32(file, at);
    const std::string type = file.substr(at + 4, 4);
    if (at + 12 + length > file.size()) throw std::runtime_error(path + ": cut-off chunk " + type);
    const std::string data = file.substr(at + 8, length);
    if (type == "IHDR") {
      img.width = static_cast<int>(be32(data, 0));
      img.height = static_cast<int>(be32(data, 4));
      const int depth = static_cast<std::uint8_t>(data[8]), colour = static_cast<std::uint8_t>(data[9]), interlace = static_cast<std::uint8_t>(data[12]);
      if (depth != 8 || (colour != 2 && colour != 6) || interlace != 0)
        throw std::runtime_error(path + ": only 8-bit RGB/RGBA non-interlaced PNGs are read here");
      channels = colour == 6 ? 4 : 3;
    } else if (type == "IDAT") {
      idat += data;
    }
    at += 12 + length;
  }
  if (channels == 0 || img.width <= 0 || img.height <= 0) throw std::runtime_error(path + ": no image header");
  const std::size_t stride = static_cast<std::size_t>(img.width) * channels;
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(img.height));
  uLongf raw_size = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(idat.data()), static_cast<uLong>(idat.size())) != Z_OK || raw_size != raw.size())
    throw std::runtime_error(path + ": image data does not inflate to its size");
  // Undo the per-row filters (PNG spec section 9).
  std::vector<std::uint8_t> prev(stride, 0), row(stride);
  img.rgb.reserve(static_cast<std::size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* src = raw.data() + static_cast<std::size_t>(y) * (stride + 1);
    const int filter = src[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? row[i - channels] : 0, b = prev[i],
                c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
      int predictor = 0;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predictor = pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
          break;
        }
        default: throw std::runtime_error(path + ": unknown row filter");
      }
      row[i] = static_cast<std::uint8_t>(src[1 + i] + predictor);
    }
    for (int x = 0; x < img.width; ++x)
      img.rgb.push_back({row[static_cast<std::size_t>(x) * channels], row[static_cast<std::size_t>(x) * channels + 1], row[static_cast<std::size_t>(x) * channels + 2]});
    prev.swap(row);
  }
  return img;
}

}  // namespace swarm::test
