#pragma once
// Reads an X Window Dump (what `xwd` writes) into a BGR cv::Mat, for the viewer's window test: ZPixmap,
// 24 or 32 bits per pixel, either byte order, colour masks from the header.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace botlab::test {

inline bool read_xwd(const std::string& path, cv::Mat* out, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u32 = [&](std::size_t field) {
    const std::size_t o = field * 4;
    return (uint32_t(d[o]) << 24) | (uint32_t(d[o + 1]) << 16) | (uint32_t(d[o + 2]) << 8) | uint32_t(d[o + 3]);
  };
  if (d.size() < 100) return *error = path + ": too short for an XWD header", false;
  const uint32_t header_size = u32(0), version = u32(1), format = u32(2), width = u32(4), height = u32(5),
                 byte_order = u32(7), bpp = u32(11), bytes_per_line = u32(12), red_mask = u32(14),
                 green_mask = u32(15), blue_mask = u32(16), ncolors = u32(19);
  if (version != 7 || format != 2) return *error = path + ": not an XWD v7 ZPixmap", false;
  if (bpp != 24 && bpp != 32) return *error = path + ": " + std::to_string(bpp) + " bits per pixel", false;
  const std::size_t offset = header_size + std::size_t(ncolors) * 12;
  if (d.size() < offset + std::size_t(bytes_per_line) * height) return *error = path + ": truncated pixels", false;
  auto shift_of = [](uint32_t m) {
    int s = 0;
    while (m != 0 && (m & 1u) == 0) m >>= 1, ++s;
    return s;
  };
  const int rs = shift_of(red_mask), gs = shift_of(green_mask), bs = shift_of(blue_mask);
  const int bytes = static_cast<int>(bpp / 8);
  out->create(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
  for (uint32_t y = 0; y < height; ++y) {
    const uint8_t* row = d.data() + offset + std::size_t(y) * bytes_per_line;
    cv::Vec3b* dst = out->ptr<cv::Vec3b>(static_cast<int>(y));
    for (uint32_t x = 0; x < width; ++x) {
      uint32_t v = 0;
      for (int b = 0; b < bytes; ++b) {
        const uint8_t byte = row[x * bytes + b];
        v |= byte_order == 0 ? uint32_t(byte) << (8 * b) : uint32_t(byte) << (8 * (bytes - 1 - b));
      }
      dst[x] = cv::Vec3b(uint8_t((v & blue_mask) >> bs), uint8_t((v & green_mask) >> gs), uint8_t((v & red_mask) >> rs));
    }
  }
  return true;
}

}  // namespace botlab::test
