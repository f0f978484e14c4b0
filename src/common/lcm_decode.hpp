#pragma once
// Decoding LCM messages from untrusted bytes (log files, the network).
//
// Why not msg.decode() directly: the code lcm-gen writes sizes each array from its length field
// *before* checking that the buffer holds it, so a negative length throws std::length_error out of
// decode() and a huge one allocates gigabytes for a few bytes of input. decode_message() checks every
// array length against the bytes present first, then decodes; it never throws for bad input.
//
// Live subscribers: subscribe with a raw handler (const lcm::ReceiveBuffer*, const std::string&) and
// call decode_message(rbuf->data, rbuf->data_size, &msg) instead of LCM's typed subscribe, whose
// decode runs inside lcm.handle().
#include <cstdint>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

namespace botlab {
namespace lcm_wire {

// The encoded layout of each type with a variable-length array: the byte offset of its int32 length
// field (counting the 8-byte fingerprint), the bytes before the arrays and the bytes per element.
// Checked against lcm-gen's getEncodedSize() in lcm_decode_test.cpp.
struct ArrayLayout {
  int length_offset = -1;   // -1: the type has no variable-length array
  int64_t fixed_bytes = 0;
  int64_t bytes_per_element = 0;
};

template <class Msg>
struct Layout {
  static constexpr ArrayLayout value{};
};
// lidar_t: hash, utime, num_ranges; then float ranges, float thetas, int64 times, float intensities.
template <>
struct Layout<lidar_t> {
  static constexpr ArrayLayout value{16, 20, 4 + 4 + 8 + 4};
};
// occupancy_grid_t: hash, utime, origin_x, origin_y, meters_per_cell, width, height, num_cells; int8 cells.
template <>
struct Layout<occupancy_grid_t> {
  static constexpr ArrayLayout value{36, 40, 1};
};
// particles_t: hash, utime, num_particles; particle_t = 2 x pose_xyt_t (20 bytes) + double weight.
template <>
struct Layout<particles_t> {
  static constexpr ArrayLayout value{16, 20, 20 + 20 + 8};
};
// robot_path_t: hash, utime, path_length; pose_xyt_t path (20 bytes each).
template <>
struct Layout<robot_path_t> {
  static constexpr ArrayLayout value{16, 20, 20};
};

inline int32_t read_be_int32(const uint8_t* p) {
  return static_cast<int32_t>((static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
                              (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]));
}

// True when the array the length field announces fits in `len` bytes (or the type has no array).
inline bool array_length_fits(const ArrayLayout& l, const uint8_t* data, int len) {
  if (l.length_offset < 0) return true;
  if (len < l.length_offset + 4) return false;  // too short to hold the length: decode would fail too
  const int64_t n = read_be_int32(data + l.length_offset);
  return n >= 0 && l.fixed_bytes + l.bytes_per_element * n <= len;
}

}  // namespace lcm_wire

// Decodes `len` bytes as Msg. Returns false (and leaves *out unspecified) when the fingerprint is not
// Msg's, an array length is negative or larger than the bytes present, or the body is short -- or
// longer than the message: an LCM message has no padding, so bytes left over mean the length field
// lies (a lidar_t whose num_ranges is smaller than the arrays sent would decode each array from the
// previous one's bytes: ranges read as angles, misaligned beams).
template <class Msg>
bool decode_message(const void* data, int len, Msg* out) {
  if (data == nullptr || len < 8) return false;
  if (!lcm_wire::array_length_fits(lcm_wire::Layout<Msg>::value, static_cast<const uint8_t*>(data), len))
    return false;
  return out->decode(data, 0, len) == len;
}

}  // namespace botlab
