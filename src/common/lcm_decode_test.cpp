#include <gtest/gtest.h>

#include <vector>

#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_decode.hpp"

using namespace botlab;

namespace {

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

void set_be_int32(std::vector<uint8_t>& b, int offset, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[offset + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
}

lidar_t lidar(int n) {
  lidar_t m{};
  m.num_ranges = n;
  m.ranges.assign(n, 1.0f);
  m.thetas.assign(n, 0.5f);
  m.times.assign(n, 7);
  m.intensities.assign(n, 0.0f);
  return m;
}
occupancy_grid_t grid(int n) {
  occupancy_grid_t m{};
  m.width = n;
  m.height = 1;
  m.num_cells = n;
  m.cells.assign(n, 3);
  return m;
}
particles_t particles(int n) {
  particles_t m{};
  m.num_particles = n;
  m.particles.resize(n);
  return m;
}
robot_path_t path(int n) {
  robot_path_t m{};
  m.path_length = n;
  m.path.resize(n);
  return m;
}

// The layout table must describe what lcm-gen encodes: the length field where it says, sizes that add up.
template <class Msg, class Make>
void expect_layout_matches(Make make) {
  const auto& l = lcm_wire::Layout<Msg>::value;
  for (int n : {0, 1, 7}) {
    const auto bytes = encode(make(n));
    EXPECT_EQ(static_cast<int64_t>(bytes.size()), l.fixed_bytes + l.bytes_per_element * n) << Msg::getTypeName();
    EXPECT_EQ(lcm_wire::read_be_int32(bytes.data() + l.length_offset), n) << Msg::getTypeName();
    Msg back;
    EXPECT_TRUE(decode_message(bytes.data(), static_cast<int>(bytes.size()), &back)) << Msg::getTypeName();
  }
}

// A negative or huge length in a short buffer is refused without throwing or allocating.
template <class Msg, class Make>
void expect_bad_lengths_refused(Make make) {
  const int off = lcm_wire::Layout<Msg>::value.length_offset;
  for (int32_t bad : {-1, -2147483647 - 1, 8, 1000000, 2147483647}) {
    auto bytes = encode(make(3));
    set_be_int32(bytes, off, bad);
    Msg m;
    EXPECT_NO_THROW(EXPECT_FALSE(decode_message(bytes.data(), static_cast<int>(bytes.size()), &m)))
        << Msg::getTypeName() << " length " << bad;
  }
}

}  // namespace

TEST(LcmDecode, LayoutTableMatchesLcmGen) {
  expect_layout_matches<lidar_t>(lidar);
  expect_layout_matches<occupancy_grid_t>(grid);
  expect_layout_matches<particles_t>(particles);
  expect_layout_matches<robot_path_t>(path);
}

TEST(LcmDecode, RefusesNegativeAndHugeArrayLengths) {
  expect_bad_lengths_refused<lidar_t>(lidar);
  expect_bad_lengths_refused<occupancy_grid_t>(grid);
  expect_bad_lengths_refused<particles_t>(particles);
  expect_bad_lengths_refused<robot_path_t>(path);
}

TEST(LcmDecode, RawDecodeWouldThrowOnANegativeLength) {
  // Documents why decode_message exists: lcm-gen's decode resizes to the length before checking it.
  auto bytes = encode(lidar(3));
  set_be_int32(bytes, 16, -1);
  lidar_t m;
  EXPECT_ANY_THROW(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())));
}

TEST(LcmDecode, RefusesShortBuffersAndOtherFingerprints) {
  pose_xyt_t p{};
  p.x = 1.5f;
  const auto bytes = encode(p);
  pose_xyt_t back;
  EXPECT_TRUE(decode_message(bytes.data(), static_cast<int>(bytes.size()), &back));
  EXPECT_EQ(back.x, 1.5f);
  EXPECT_FALSE(decode_message(bytes.data(), static_cast<int>(bytes.size()) - 1, &back));
  EXPECT_FALSE(decode_message(bytes.data(), 4, &back));
  EXPECT_FALSE(decode_message(nullptr, 0, &back));
  lidar_t l;
  EXPECT_FALSE(decode_message(bytes.data(), static_cast<int>(bytes.size()), &l));
}

// A length field smaller than the arrays sent: lcm-gen's decode reads each array from the previous one's
// bytes (ranges as angles) and ignores what is left. The bytes left over give the lie away.
TEST(LcmDecode, RefusesALengthFieldSmallerThanTheArraysSent) {
  for (int32_t smaller : {0, 1, 100, 359}) {
    auto bytes = encode(lidar(360));
    set_be_int32(bytes, lcm_wire::Layout<lidar_t>::value.length_offset, smaller);
    lidar_t m;
    EXPECT_FALSE(decode_message(bytes.data(), static_cast<int>(bytes.size()), &m)) << smaller;
  }
  auto g = encode(grid(50));
  set_be_int32(g, lcm_wire::Layout<occupancy_grid_t>::value.length_offset, 10);
  occupancy_grid_t gm;
  EXPECT_FALSE(decode_message(g.data(), static_cast<int>(g.size()), &gm));
}

TEST(LcmDecode, RefusesTrailingBytes) {
  pose_xyt_t p{};
  auto bytes = encode(p);
  bytes.push_back(0);
  pose_xyt_t back;
  EXPECT_FALSE(decode_message(bytes.data(), static_cast<int>(bytes.size()), &back));
  auto l = encode(lidar(3));
  l.insert(l.end(), 24, 0);  // room for one more beam than num_ranges says
  lidar_t lm;
  EXPECT_FALSE(decode_message(l.data(), static_cast<int>(l.size()), &lm));
}
