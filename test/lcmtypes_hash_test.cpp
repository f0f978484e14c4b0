// The message types are wire-compatible with botlab: same fingerprints (the values below were computed
// from the botlab definitions), and every type survives an encode/decode round trip.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include <botlab_ref/exploration_status_t.hpp>
#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_encoder_t.hpp>
#include <lcmtypes/mbot_imu_t.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/particle_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

namespace {

uint64_t hash_of(int64_t h) { return static_cast<uint64_t>(h); }

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

// Encodes, decodes, re-encodes: the bytes must be identical, and decoding consumes them all.
template <class Msg>
Msg round_trip(const Msg& m) {
  const std::vector<uint8_t> a = encode(m);
  Msg back{};
  EXPECT_EQ(back.decode(a.data(), 0, static_cast<int>(a.size())), static_cast<int>(a.size()));
  EXPECT_EQ(encode(back), a) << Msg::getTypeName();
  // A message cut short never decodes.
  Msg cut{};
  EXPECT_LT(cut.decode(a.data(), 0, static_cast<int>(a.size()) - 1), 0) << Msg::getTypeName();
  return back;
}

std::mt19937 rng(20240601);
float f() { return std::uniform_real_distribution<float>(-100.f, 100.f)(rng); }
int64_t t() { return std::uniform_int_distribution<int64_t>(0, int64_t{1} << 52)(rng); }
pose_xyt_t pose() { return {t(), f(), f(), f()}; }

}  // namespace

TEST(LcmTypes, FingerprintsEqualBotlabs) {
  EXPECT_EQ(hash_of(lidar_t::getHash()), 0x89dc5b879a5056cfULL);
  EXPECT_EQ(hash_of(pose_xyt_t::getHash()), 0x1f317af1246276acULL);
  EXPECT_EQ(hash_of(odometry_t::getHash()), 0x1f317af1246276acULL);
  EXPECT_EQ(hash_of(occupancy_grid_t::getHash()), 0xd5447e494a66cc92ULL);
  EXPECT_EQ(hash_of(particle_t::getHash()), 0xacc8b8b271c80480ULL);
  EXPECT_EQ(hash_of(particles_t::getHash()), 0xe2a767ec6d2ab420ULL);
  EXPECT_EQ(hash_of(robot_path_t::getHash()), 0xefadf583af374079ULL);
  EXPECT_EQ(hash_of(mbot_motor_command_t::getHash()), 0xe817386df0c405a3ULL);
  EXPECT_EQ(hash_of(mbot_encoder_t::getHash()), 0xa8b04e85ffa9d1d1ULL);
  EXPECT_EQ(hash_of(mbot_imu_t::getHash()), 0x5d3f1ec742142382ULL);
  EXPECT_EQ(hash_of(timestamp_t::getHash()), 0x4d0d41c1f105b12fULL);
}

TEST(LcmTypes, ExplorationStatusAddsTheTargetSoItsFingerprintDiffersFromBotlabs) {
  // botlab_ref::exploration_status_t is generated from botlab's definition (test/lcm/).
  EXPECT_NE(exploration_status_t::getHash(), botlab_ref::exploration_status_t::getHash());
  // The shared fields come first, in botlab's order, and the constants keep botlab's values.
  // (static_cast: compare the constants' values without odr-using them.)
  EXPECT_EQ(static_cast<int>(exploration_status_t::STATE_COMPLETED_EXPLORATION),
            static_cast<int>(botlab_ref::exploration_status_t::STATE_COMPLETED_EXPLORATION));
  EXPECT_EQ(static_cast<int>(exploration_status_t::STATUS_FAILED),
            static_cast<int>(botlab_ref::exploration_status_t::STATUS_FAILED));
  EXPECT_EQ(exploration_status_t{}.getEncodedSize(), botlab_ref::exploration_status_t{}.getEncodedSize() + 1 + 4 + 4);
}

TEST(LcmTypes, EveryTypeRoundTrips) {
  {
    lidar_t m;
    m.utime = t();
    m.num_ranges = 300;
    for (int i = 0; i < m.num_ranges; ++i) {
      m.ranges.push_back(f());
      m.thetas.push_back(f());
      m.times.push_back(t());
      m.intensities.push_back(f());
    }
    const lidar_t b = round_trip(m);
    EXPECT_EQ(b.times[299], m.times[299]);
    EXPECT_EQ(b.thetas[17], m.thetas[17]);
  }
  {
    const pose_xyt_t m = pose();
    EXPECT_EQ(round_trip(m).theta, m.theta);
    const odometry_t o{t(), f(), f(), f()};
    EXPECT_EQ(round_trip(o).y, o.y);
  }
  {
    occupancy_grid_t m;
    m.utime = t();
    m.origin_x = f();
    m.origin_y = f();
    m.meters_per_cell = 0.05f;
    m.width = 7;
    m.height = 5;
    m.num_cells = 35;
    for (int i = 0; i < 35; ++i) m.cells.push_back(static_cast<int8_t>(i * 7 - 120));
    EXPECT_EQ(round_trip(m).cells[34], m.cells[34]);
  }
  {
    particles_t m;
    m.utime = t();
    m.num_particles = 50;
    for (int i = 0; i < 50; ++i) m.particles.push_back({pose(), pose(), 1.0 / (i + 1)});
    const particles_t b = round_trip(m);
    EXPECT_EQ(b.particles[49].weight, m.particles[49].weight);
    EXPECT_EQ(b.particles[3].parent_pose.x, m.particles[3].parent_pose.x);
    EXPECT_EQ(round_trip(m.particles[0]).pose.utime, m.particles[0].pose.utime);
  }
  {
    robot_path_t m;
    m.utime = t();
    m.path_length = 12;
    for (int i = 0; i < 12; ++i) m.path.push_back(pose());
    EXPECT_EQ(round_trip(m).path[11].y, m.path[11].y);
  }
  {
    const mbot_motor_command_t m{t(), f(), f()};
    EXPECT_EQ(round_trip(m).angular_v, m.angular_v);
    const mbot_encoder_t e{t(), t(), -t(), -1234, 4321};
    const mbot_encoder_t eb = round_trip(e);
    EXPECT_EQ(eb.rightticks, e.rightticks);
    EXPECT_EQ(eb.left_delta, e.left_delta);
  }
  {
    mbot_imu_t m{};
    m.utime = t();
    for (int i = 0; i < 3; ++i) {
      m.gyro[i] = f();
      m.accel[i] = f();
      m.mag[i] = f();
      m.tb_angles[i] = f();
    }
    m.temp = f();
    const mbot_imu_t b = round_trip(m);
    EXPECT_EQ(b.mag[2], m.mag[2]);
    EXPECT_EQ(b.temp, m.temp);
  }
  {
    const timestamp_t m{t()};
    EXPECT_EQ(round_trip(m).utime, m.utime);
    exploration_status_t s{};
    s.utime = t();
    s.team_number = 7;
    s.state = exploration_status_t::STATE_RETURNING_HOME;
    s.status = exploration_status_t::STATUS_IN_PROGRESS;
    s.has_target = true;
    s.target_x = f();
    s.target_y = f();
    const exploration_status_t sb = round_trip(s);
    EXPECT_TRUE(sb.has_target);
    EXPECT_EQ(sb.target_y, s.target_y);
    EXPECT_EQ(sb.state, s.state);
  }
}
