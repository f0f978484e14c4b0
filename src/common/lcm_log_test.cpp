#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <unistd.h>

#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "common/lcm_log.hpp"

using namespace botlab;

namespace {
std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }
}  // namespace

TEST(LcmLog, WriteThenReadTyped) {
  const std::string path = temp_path("rw.log");
  {
    LogWriter w(path);
    for (int i = 0; i < 10; ++i) {
      pose_xyt_t p;
      p.utime = i;
      p.x = static_cast<float>(i);
      p.y = 0;
      p.theta = 0;
      w.write("TRUE_POSE", 1000 + i, p);
    }
  }
  LogReader r(path);
  int n = 0;
  r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& p, int64_t ts) {
    EXPECT_EQ(ts, 1000 + n);
    EXPECT_FLOAT_EQ(p.x, n);
    ++n;
  });
  const auto& st = r.run();
  EXPECT_EQ(n, 10);
  EXPECT_EQ(st.events, 10);
  EXPECT_FALSE(st.truncated);
}

TEST(LcmLog, SkipsATypeOfAnotherFingerprintWithOneWarning) {
  const std::string path = temp_path("wrongtype.log");
  {
    LogWriter w(path);
    timestamp_t t;
    t.utime = 5;
    for (int i = 0; i < 3; ++i) w.write("ODOMETRY", i, t);
  }
  LogReader r(path);
  std::vector<std::string> warnings;
  r.set_warning_sink([&](const std::string& w) { warnings.push_back(w); });
  int n = 0;
  r.on<odometry_t>("ODOMETRY", [&](const odometry_t&, int64_t) { ++n; });
  const auto& st = r.run();
  EXPECT_EQ(n, 0);
  EXPECT_EQ(st.wrong_type, 3);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("ODOMETRY"), std::string::npos);
}

TEST(LcmLog, ReportsTruncation) {
  const std::string path = temp_path("trunc.log");
  {
    LogWriter w(path);
    pose_xyt_t p{};
    for (int i = 0; i < 5; ++i) w.write("TRUE_POSE", i, p);
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = temp_path("trunc_cut.log");
  std::ofstream(cut, std::ios::binary).write(bytes.data(), bytes.size() - 7);
  LogReader r(cut);
  r.set_warning_sink([](const std::string&) {});
  int n = 0;
  r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t&, int64_t) { ++n; });
  EXPECT_TRUE(r.run().truncated);
  EXPECT_EQ(n, 4);
}

TEST(LcmLog, MissingFileNamesIt) {
  try {
    LogReader r("/nonexistent/dir/x.log");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.log"), std::string::npos);
  }
}

TEST(LcmLog, OnAnySeesEveryEventRawBeforeTypedHandlers) {
  const std::string path = temp_path("onany.log");
  {
    LogWriter w(path);
    pose_xyt_t p{};
    timestamp_t t{};
    w.write("TRUE_POSE", 10, p);
    w.write("MBOT_TIMESYNC", 20, t);
  }
  LogReader r(path);
  std::vector<std::string> seen;
  r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t&, int64_t) { seen.push_back("typed"); });
  r.on_any([&](const std::string& ch, const void*, int len, int64_t ts) {
    seen.push_back(ch + ":" + std::to_string(len) + "@" + std::to_string(ts));
  });
  r.run();
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], "TRUE_POSE:" + std::to_string(pose_xyt_t{}.getEncodedSize()) + "@10");
  EXPECT_EQ(seen[1], "typed");
  EXPECT_EQ(seen[2], "MBOT_TIMESYNC:" + std::to_string(timestamp_t{}.getEncodedSize()) + "@20");
}

TEST(LcmLog, ADeviceATextFileOrADirectoryIsNotALog) {
  for (const std::string p : {"/dev/zero", "/dev/null", "/"}) {
    try {
      LogReader r(p);
      FAIL() << p << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
  const std::string text = temp_path("text.log");
  std::ofstream(text) << "this is not a log\n";
  try {
    LogReader r(text);
    FAIL() << "a text file accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an LCM log"), std::string::npos) << e.what();
  }
}

TEST(LcmLog, AnAtomicWriterShowsTheLogOnlyWhenClosed) {
  const std::string path = temp_path("atomic.log");
  std::remove(path.c_str());
  {
    LogWriter w(path, LogWriteMode::kAtomic);
    timestamp_t t;
    t.utime = 1;
    w.write("T", 1, t);
    EXPECT_NE(::access(path.c_str(), F_OK), 0);
    w.close();
  }
  LogReader r(path);
  EXPECT_EQ(r.run().events, 1);
}

TEST(LcmLog, AWriteOntoAFullDeviceIsAnError) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full";
  std::vector<uint8_t> big(1 << 16);
  auto write_all = [&] {
    LogWriter w("/dev/full");
    for (int i = 0; i < 4; ++i) w.write_raw("X", i, big.data(), static_cast<int>(big.size()));
    w.close();
  };
  EXPECT_THROW(write_all(), FileWriteError);
}
