// The RPLIDAR protocol library: request packets, descriptors, responses, the SCAN and EXPRESS_SCAN
// decoders (with resynchronisation) and revolution assembly. Bytes are built here by hand from the
// protocol description.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robot/rplidar_msg.hpp"
#include "robot/rplidar_protocol.hpp"

using namespace botlab::rplidar;

namespace {

std::vector<uint8_t> scan_sample(int angle_q6, int distance_q2, int quality, bool start, bool check = true) {
  return {static_cast<uint8_t>(quality << 2 | (start ? 0 : 1) << 1 | (start ? 1 : 0)),
          static_cast<uint8_t>((angle_q6 & 0x7F) << 1 | (check ? 1 : 0)), static_cast<uint8_t>(angle_q6 >> 7),
          static_cast<uint8_t>(distance_q2 & 0xFF), static_cast<uint8_t>(distance_q2 >> 8)};
}

// n samples per revolution over `revs` revolutions, angles evenly spaced from 0.
struct ScanStream {
  std::vector<uint8_t> bytes;
  std::vector<int> angle_q6, distance_q2;
  std::vector<bool> start;
};
ScanStream make_scan_stream(int n, int revs, int first = 0) {
  ScanStream s;
  for (int r = 0; r < revs; ++r)
    for (int i = 0; i < n; ++i) {
      if (r == 0 && i < first) continue;
      const int a = i * kAngleQ6FullTurn / n + 3;
      const int d = (i % 7 == 0) ? 0 : 1000 + 37 * i + r;
      const auto b = scan_sample(a, d, d ? 47 : 0, i == 0);
      s.bytes.insert(s.bytes.end(), b.begin(), b.end());
      s.angle_q6.push_back(a);
      s.distance_q2.push_back(d);
      s.start.push_back(i == 0);
    }
  return s;
}

// One express capsule of 32 samples: start angle, distances (mm), offsets (q3, -32..31).
std::vector<uint8_t> express_capsule(int start_q6, bool s_flag, const std::vector<int>& dist_mm,
                                     const std::vector<int>& dtheta_q3) {
  std::vector<uint8_t> c(kExpressCapsuleBytes, 0);
  const int word = start_q6 | (s_flag ? 0x8000 : 0);
  c[2] = word & 0xFF;
  c[3] = static_cast<uint8_t>(word >> 8);
  for (int k = 0; k < 16; ++k) {
    const int o1 = dtheta_q3[2 * k] & 0x3F, o2 = dtheta_q3[2 * k + 1] & 0x3F;
    const int d1 = dist_mm[2 * k] << 2 | o1 >> 4, d2 = dist_mm[2 * k + 1] << 2 | o2 >> 4;
    uint8_t* cab = &c[4 + 5 * k];
    cab[0] = d1 & 0xFF;
    cab[1] = static_cast<uint8_t>(d1 >> 8);
    cab[2] = d2 & 0xFF;
    cab[3] = static_cast<uint8_t>(d2 >> 8);
    cab[4] = static_cast<uint8_t>((o1 & 0xF) | (o2 & 0xF) << 4);
  }
  uint8_t x = 0;
  for (std::size_t i = 2; i < c.size(); ++i) x ^= c[i];
  c[0] = static_cast<uint8_t>(0xA0 | (x & 0xF));
  c[1] = static_cast<uint8_t>(0x50 | (x >> 4));
  return c;
}

std::vector<Sample> decode_scan(ScanDecoder& d, const std::vector<uint8_t>& bytes, int64_t t = 1000000) {
  std::vector<Sample> out;
  d.feed(bytes.data(), bytes.size(), ChunkTiming{t, 0.0}, &out);
  return out;
}

}  // namespace

TEST(RplidarRequest, PacketsAndChecksum) {
  EXPECT_EQ(build_request(kCmdGetHealth), (std::vector<uint8_t>{0xA5, 0x52}));
  EXPECT_EQ(build_request(kCmdStop), (std::vector<uint8_t>{0xA5, 0x25}));
  // The protocol document's example: EXPRESS_SCAN in legacy mode.
  EXPECT_EQ(express_scan_request(), (std::vector<uint8_t>{0xA5, 0x82, 0x05, 0, 0, 0, 0, 0, 0x22}));
  const auto pwm = motor_pwm_request(660);
  ASSERT_EQ(pwm.size(), 6u);
  EXPECT_EQ(pwm[2], 2);
  EXPECT_EQ(pwm[3] | pwm[4] << 8, 660);
  EXPECT_EQ(pwm[5], 0xA5 ^ 0xF0 ^ 2 ^ pwm[3] ^ pwm[4]);
}

TEST(RplidarResponse, DescriptorsAndPayloads) {
  const uint8_t scan[] = {0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};
  Descriptor d;
  ASSERT_TRUE(parse_descriptor(scan, &d));
  EXPECT_EQ(d.length, 5u);
  EXPECT_EQ(d.send_mode, 1);
  EXPECT_EQ(d.data_type, kTypeScan);
  const uint8_t bad[] = {0xA5, 0x5B, 0x05, 0x00, 0x00, 0x40, 0x81};
  EXPECT_FALSE(parse_descriptor(bad, &d));

  // Garbage (a reset banner, a stray A5), then GET_HEALTH's answer split over three reads.
  std::vector<uint8_t> bytes = {'R', 'P', 0xA5, 0x11, 0xA5, 0x5A, 0x03, 0, 0, 0, kTypeHealth, 1, 0x34, 0x12, 0x99};
  ResponseReader r;
  std::size_t used = 0;
  EXPECT_FALSE(r.feed(bytes.data(), 5, &used));
  EXPECT_FALSE(r.feed(bytes.data() + 5, 7, &used));
  EXPECT_TRUE(r.feed(bytes.data() + 12, 3, &used));
  EXPECT_EQ(used, 2u);  // the byte after the response is left for the caller
  EXPECT_EQ(r.skipped_bytes(), 4u);
  Health h;
  ASSERT_TRUE(parse_health(r.payload(), &h));
  EXPECT_EQ(h.status, HealthStatus::kWarning);
  EXPECT_EQ(h.error_code, 0x1234);
  EXPECT_FALSE(parse_health({3, 0, 0}, &h));
  EXPECT_FALSE(parse_health({0, 0}, &h));

  std::vector<uint8_t> info = {0x18, 29, 1, 7};
  for (int i = 0; i < 16; ++i) info.push_back(static_cast<uint8_t>(i * 17));
  DeviceInfo di;
  ASSERT_TRUE(parse_info(info, &di));
  EXPECT_EQ(di.model_series(), 1);
  EXPECT_EQ(di.firmware_major, 1);
  EXPECT_EQ(di.firmware_minor, 29);
  EXPECT_TRUE(di.supports_express());
  EXPECT_FALSE(di.motor_by_pwm());
  EXPECT_EQ(di.serial_hex.substr(0, 6), "001122");
  info[1] = 16;
  ASSERT_TRUE(parse_info(info, &di));
  EXPECT_FALSE(di.supports_express());
  info.pop_back();
  EXPECT_FALSE(parse_info(info, &di));

  // A multiple-mode descriptor completes at once: the stream that follows stays with the caller.
  ResponseReader s;
  const uint8_t stream[] = {0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81, 0x3E, 0x01};
  EXPECT_TRUE(s.feed(stream, sizeof stream, &used));
  EXPECT_EQ(used, 7u);
}

TEST(RplidarTiming, BytesOfAChunkArriveAtTheLineRate) {
  const ChunkTiming t{1000000, byte_time_us_for_baud(115200)};
  EXPECT_NEAR(t.byte_time_us, 86.8, 0.1);
  EXPECT_EQ(t.byte_time(9, 10), 1000000);
  EXPECT_EQ(t.byte_time(0, 10), 1000000 - 781);
  // A burst after a stall is not dated back before the previous chunk.
  const ChunkTiming burst{1000000, byte_time_us_for_baud(115200), 999900};
  EXPECT_EQ(burst.byte_time(0, 10), 999900);
  EXPECT_EQ(burst.byte_time(9, 10), 1000000);
}

TEST(RplidarScanDecoder, DecodesSamplesWhateverTheChunking) {
  const ScanStream s = make_scan_stream(360, 2);
  ScanDecoder whole;
  const auto a = decode_scan(whole, s.bytes);
  ASSERT_EQ(a.size(), s.angle_q6.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].angle_deg, s.angle_q6[i] / 64.0);
    EXPECT_DOUBLE_EQ(a[i].distance_mm, s.distance_q2[i] / 4.0);
    EXPECT_EQ(a[i].start, s.start[i]);
    EXPECT_EQ(a[i].quality, s.distance_q2[i] ? 47 : 0);
    EXPECT_FALSE(a[i].gap_before);
  }
  EXPECT_EQ(whole.stats().errors, 0);
  // Byte by byte, each byte at its own time: the same samples, each stamped with its last byte's time.
  ScanDecoder bytewise;
  std::vector<Sample> b;
  for (std::size_t i = 0; i < s.bytes.size(); ++i)
    bytewise.feed(&s.bytes[i], 1, ChunkTiming{static_cast<int64_t>(i), 0.0}, &b);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i].angle_deg, a[i].angle_deg);
    EXPECT_EQ(b[i].time_us, static_cast<int64_t>(5 * i + 4));
  }
}

TEST(RplidarScanDecoder, ResynchronisesAfterAStrayByteOrABadCheckBit) {
  ScanStream s = make_scan_stream(360, 3);
  std::vector<uint8_t> bytes = s.bytes;
  const std::size_t at = 5 * 500 + 2;  // inside sample 500
  bytes.insert(bytes.begin() + at, 0x5C);
  ScanDecoder d;
  const auto out = decode_scan(d, bytes);
  EXPECT_EQ(d.stats().errors, 1);
  // Everything before the damaged sample comes out, a few around it are lost, the rest come out exact.
  ASSERT_GT(out.size(), s.angle_q6.size() - 6);
  ASSERT_LE(out.size(), s.angle_q6.size());
  int gaps = 0;
  for (const auto& x : out) gaps += x.gap_before;
  EXPECT_EQ(gaps, 1);
  EXPECT_EQ(out.back().angle_deg, s.angle_q6.back() / 64.0);
  EXPECT_EQ(out[499].angle_deg, s.angle_q6[499] / 64.0);

  // A cleared check bit is an error too, and costs that one sample.
  std::vector<uint8_t> b2 = s.bytes;
  b2[5 * 200 + 1] &= 0xFE;
  ScanDecoder d2;
  const auto out2 = decode_scan(d2, b2);
  EXPECT_EQ(d2.stats().errors, 1);
  EXPECT_GE(out2.size(), s.angle_q6.size() - 3);
}

TEST(RplidarScanDecoder, RandomCorruptionNeverYieldsImplausibleSamples) {
  std::mt19937 rng(17);
  ScanStream s = make_scan_stream(400, 10);
  std::vector<uint8_t> bytes = s.bytes;
  for (int k = 0; k < 20; ++k) bytes[rng() % bytes.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
  ScanDecoder d;
  const auto out = decode_scan(d, bytes);
  EXPECT_GT(d.stats().errors, 0);
  EXPECT_GT(out.size(), s.angle_q6.size() / 2);
  for (const auto& x : out) {
    EXPECT_GE(x.angle_deg, 0.0);
    EXPECT_LT(x.angle_deg, 360.0);
  }
}

TEST(RplidarExpressDecoder, AnglesFromConsecutiveCapsules) {
  // Capsules 11.25 degrees apart (32 samples each, 1024 samples a turn), offsets cycling -2..+2 q3 and
  // -20 q3 on every 8th sample away from 0 degrees (2.5 degrees: angles then step back within a capsule).
  std::vector<std::vector<uint8_t>> caps;
  std::vector<double> want_angle;
  std::vector<int> want_dist;
  const int ncaps = 3 * 32 + 1;
  for (int c = 0; c < ncaps; ++c) {
    std::vector<int> dist(32), off(32);
    const int start_q6 = (c * 720) % kAngleQ6FullTurn;
    for (int k = 0; k < 32; ++k) {
      dist[k] = (k == 5) ? 0 : 500 + 13 * k + c;
      off[k] = (k % 8 == 3 && c % 32 > 4 && c % 32 < 28) ? -20 : k % 5 - 2;
      want_angle.push_back(std::fmod((start_q6 + 720.0 * k / 32 - 8.0 * off[k]) / 64.0 + 360.0, 360.0));
      want_dist.push_back(dist[k]);
    }
    caps.push_back(express_capsule(start_q6, c == 0, dist, off));
  }
  ExpressDecoder d;
  std::vector<Sample> out;
  for (int c = 0; c < ncaps; ++c)
    d.feed(caps[c].data(), caps[c].size(), ChunkTiming{1000000 + 8000 * c, 0.0}, &out);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(32 * (ncaps - 1)));  // the last waits for its successor
  int starts = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].angle_deg, want_angle[i], 1e-9) << i;
    EXPECT_EQ(out[i].distance_mm, want_dist[i]);
    if (i > 0) {
      EXPECT_GE(out[i].time_us, out[i - 1].time_us);
    }
    starts += out[i].start;
  }
  EXPECT_FALSE(out[0].start);  // S marks the stream's start, not a revolution's
  EXPECT_EQ(starts, 2);  // every wrap of the angle
  EXPECT_EQ(out[31].time_us, 1000000);  // a capsule's last sample: its arrival
  EXPECT_EQ(d.stats().errors, 0);

  // A bad checksum: one error, the damaged capsule and the one before it lost, the rest exact.
  std::vector<uint8_t> bytes;
  for (auto& c : caps) bytes.insert(bytes.end(), c.begin(), c.end());
  bytes[84 * 40 + 30] ^= 0x10;
  ExpressDecoder d2;
  std::vector<Sample> out2;
  d2.feed(bytes.data(), bytes.size(), ChunkTiming{0, 0.0}, &out2);
  EXPECT_EQ(d2.stats().errors, 1);
  EXPECT_EQ(out2.size(), out.size() - 64);
  EXPECT_NEAR(out2.back().angle_deg, out.back().angle_deg, 1e-9);
}

TEST(RplidarAssembler, RevolutionsFromTheStartFlag) {
  const ScanStream s = make_scan_stream(300, 4, 120);  // begins mid-revolution
  ScanDecoder d;
  const auto samples = decode_scan(d, s.bytes);
  RevolutionAssembler a;
  std::vector<Revolution> revs;
  for (auto x : samples) {
    x.time_us = 5000000 - static_cast<int64_t>(revs.size());  // times that jitter backwards: clamped
    if (auto r = a.push(x)) revs.push_back(*r);
  }
  ASSERT_EQ(revs.size(), 2u);  // the partial first dropped, the last still open
  EXPECT_EQ(a.stats().dropped_partial, 1);
  for (const auto& r : revs) {
    ASSERT_EQ(r.beams.size(), 300u);
    for (std::size_t i = 1; i < r.beams.size(); ++i) {
      EXPECT_GT(r.beams[i].angle_rad, r.beams[i - 1].angle_rad);  // clockwise order, as measured
      EXPECT_GE(r.beams[i].time_us, r.beams[i - 1].time_us);
    }
  }
  const lidar_t m = revolution_to_msg(revs[0]);
  EXPECT_EQ(m.num_ranges, 300);
  EXPECT_EQ(m.utime, m.times.front());
  EXPECT_FLOAT_EQ(m.ranges[0], 0.0f);  // distance 0: no return
  EXPECT_NEAR(m.ranges[1], (1000 + 37 + 1) / 4.0 * 1e-3, 1e-6);  // revolution 1
  EXPECT_NEAR(m.thetas[150], (150 * kAngleQ6FullTurn / 300 + 3) / 64.0 * M_PI / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(m.intensities[1], 47.0f);
}

TEST(RplidarAssembler, AnErrorCostsOnlyItsRevolution) {
  ScanStream s = make_scan_stream(300, 6);
  std::vector<uint8_t> bytes = s.bytes;
  bytes.insert(bytes.begin() + 5 * (2 * 300 + 150) + 1, 0x00);  // mid third revolution
  ScanDecoder d;
  RevolutionAssembler a;
  std::vector<Revolution> revs;
  for (const auto& x : decode_scan(d, bytes))
    if (auto r = a.push(x)) revs.push_back(*r);
  EXPECT_EQ(d.stats().errors, 1);
  EXPECT_EQ(a.stats().dropped_corrupt, 1);
  ASSERT_EQ(revs.size(), 4u);  // revolutions 0, 1, 3, 4 (5 is still open)
  for (const auto& r : revs) EXPECT_EQ(r.beams.size(), 300u);

  // Lost bytes that take the start flag with them: the wrap still cuts the revolutions, and the one it
  // begins is incomplete, so it is dropped too.
  bytes = s.bytes;
  bytes.erase(bytes.begin() + 5 * (3 * 300 - 2), bytes.begin() + 5 * (3 * 300 + 3) + 2);
  ScanDecoder d2;
  RevolutionAssembler a2;
  revs.clear();
  for (const auto& x : decode_scan(d2, bytes))
    if (auto r = a2.push(x)) revs.push_back(*r);
  EXPECT_EQ(d2.stats().errors, 1);
  ASSERT_EQ(revs.size(), 3u);  // 0, 1, 4
  for (const auto& r : revs) EXPECT_EQ(r.beams.size(), 300u);
}
