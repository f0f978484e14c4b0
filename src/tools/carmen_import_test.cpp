#include "tools/carmen_import.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include <zlib.h>

#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "tools/gzip_lines.hpp"

using namespace botlab;

namespace {
std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string flaser(double t, double x, double odom_x) {
  std::string s = "FLASER 3 1.0 2.0 3.0 " + std::to_string(x) + " 0 0 " + std::to_string(odom_x) + " 0 0 ";
  return s + std::to_string(t) + " host " + std::to_string(t);
}

struct Read {
  std::vector<lidar_t> scans;
  std::vector<TimedPose> odom, truth, slam;
};
Read read_back(const std::string& path) {
  Read r;
  LogReader reader(path);
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t) { r.scans.push_back(m); });
  reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t) { r.odom.push_back(timed_pose_from_msg(m)); });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t) { r.truth.push_back(timed_pose_from_msg(m)); });
  reader.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t& m, int64_t) { r.slam.push_back(timed_pose_from_msg(m)); });
  reader.run();
  return r;
}
}  // namespace

TEST(CarmenImporter, WritesScansPosesAndOdometrySkippingBadAndOutOfOrderLines) {
  const std::string path = temp_path("carmen_import.log");
  CarmenImportStats st;
  {
    LogWriter w(path);
    CarmenImporter imp({}, w);
    imp.add_line("# header", "f:1");
    imp.add_line(flaser(1.0, 0.0, 10.0), "f:2");
    imp.add_line("ODOM 5 5 0 0 0 0 1.05 h 1.05", "f:3");
    imp.add_line(flaser(2.0, 0.5, 10.5), "f:4");
    imp.add_line(flaser(1.5, 0.7, 10.7), "f:5");   // backwards in time
    imp.add_line("WHAT 1 2", "f:6");
    imp.add_line("FLASER 3 1 2", "f:7");            // short
    imp.add_line(flaser(3.0, 1.0, 11.0), "f:8");
    st = imp.stats();
  }
  EXPECT_EQ(st.lines, 8);
  EXPECT_EQ(st.scans, 3);
  EXPECT_EQ(st.scans_out_of_order, 1);
  EXPECT_EQ(st.unknown, 1);
  EXPECT_EQ(st.bad, 1);
  EXPECT_EQ(st.min_beams, 3);
  ASSERT_EQ(st.warnings.size(), 3u);
  EXPECT_EQ(st.warnings[0].rfind("f:5:", 0), 0u) << st.warnings[0];
  EXPECT_EQ(st.warnings[1].rfind("f:6:", 0), 0u) << st.warnings[1];
  EXPECT_EQ(st.warnings[2].rfind("f:7:", 0), 0u) << st.warnings[2];

  const Read r = read_back(path);
  ASSERT_EQ(r.scans.size(), 3u);
  ASSERT_EQ(r.truth.size(), 3u);
  ASSERT_EQ(r.slam.size(), 3u);
  ASSERT_EQ(r.odom.size(), 3u);  // from the laser lines by default; ODOM lines ignored
  EXPECT_EQ(r.scans[1].utime, 2000000);
  EXPECT_EQ(r.truth[1].utime, 2000000);
  EXPECT_DOUBLE_EQ(r.truth[1].pose.x, 0.5);
  EXPECT_DOUBLE_EQ(r.odom[1].pose.x, 10.5);
  EXPECT_EQ(r.scans[0].times.back(), r.scans[0].times.front());  // stamped at once by default
}

TEST(CarmenImporter, OdomLinesAndSyntheticOdometry) {
  const std::string a = temp_path("carmen_odom.log"), b = temp_path("carmen_synth.log");
  {
    CarmenImportOptions o;
    o.odometry_source = CarmenOdometrySource::kOdomLines;
    LogWriter w(a);
    CarmenImporter imp(o, w);
    imp.add_line("ODOM 5 5 0 0 0 0 0.5 h 0.5", "f:1");
    imp.add_line("ODOM 6 5 0 0 0 0 0 h 0", "f:2");  // time 0: out of order
    imp.add_line(flaser(1.0, 0.0, 10.0), "f:3");
    imp.add_line("ODOM 7 5 0 0 0 0 1.5 h 1.5", "f:4");
    EXPECT_EQ(imp.stats().odom_out_of_order, 1);
    EXPECT_EQ(imp.stats().odometry, 2);
  }
  const Read ra = read_back(a);
  ASSERT_EQ(ra.odom.size(), 2u);
  EXPECT_DOUBLE_EQ(ra.odom[1].pose.x, 7.0);
  {
    CarmenImportOptions o;
    OdometryNoiseParams n;
    n.alpha3 = 0.01;
    o.synthetic_odometry = n;
    o.seed = 5;
    LogWriter w(b);
    CarmenImporter imp(o, w);
    for (int i = 0; i < 20; ++i) imp.add_line(flaser(1.0 + i, 0.5 * i, 0.0), "f");
  }
  const Read rb = read_back(b);
  ASSERT_EQ(rb.odom.size(), 20u);
  EXPECT_DOUBLE_EQ(rb.odom[0].pose.x, 0.0);       // starts at the first true pose
  EXPECT_GT(std::abs(rb.odom[19].pose.x - 9.5), 1e-3);  // and departs from the truth
  EXPECT_NEAR(rb.odom[19].pose.x, 9.5, 1.5);
}

TEST(GzipLineReader, ReadsGzipAndPlainAndReportsTruncation) {
  const std::string gz = temp_path("lines.gz"), plain = temp_path("lines.txt"), cut = temp_path("cut.gz");
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "ODOM " + std::to_string(i) + " 0 0 0 0 0 1 h 1\n";
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
  std::FILE* p = std::fopen(plain.c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), p);
  std::fclose(p);
  for (const std::string& path : {gz, plain}) {
    GzipLineReader r(path);
    std::string line, last;
    long n = 0;
    while (r.next(&line)) {
      ++n;
      last = line;
    }
    EXPECT_EQ(n, 5000) << path;
    EXPECT_EQ(last, "ODOM 4999 0 0 0 0 0 1 h 1");
    EXPECT_EQ(r.line_number(), 5000);
  }
  // Half the compressed bytes: lines up to the cut, then an error naming the file and line.
  std::FILE* in = std::fopen(gz.c_str(), "rb");
  std::vector<char> bytes(1 << 20);
  const size_t n = std::fread(bytes.data(), 1, bytes.size(), in);
  std::fclose(in);
  std::FILE* out = std::fopen(cut.c_str(), "wb");
  std::fwrite(bytes.data(), 1, n / 2, out);
  std::fclose(out);
  GzipLineReader r(cut);
  std::string line;
  long lines = 0;
  try {
    while (r.next(&line)) ++lines;
    FAIL() << "no error on a truncated gzip file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(cut + ":" + std::to_string(lines + 1)), std::string::npos) << e.what();
  }
  EXPECT_GT(lines, 0);
  EXPECT_THROW(GzipLineReader("/nonexistent/x.gz"), std::runtime_error);
}
