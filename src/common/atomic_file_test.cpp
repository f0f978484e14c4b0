#include "common/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace botlab;

namespace {
std::string temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/atomic_file_test_" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}
std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
size_t entries(const std::string& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}
}  // namespace

TEST(AtomicFile, NothingUnderTheNameUntilCommitThenTheWholeFile) {
  const std::string d = temp_dir("commit");
  const std::string p = d + "/out.txt";
  write_file_atomic(p, "old\n");
  {
    AtomicFile f(p);
    f.write("new content\n");
    EXPECT_EQ(slurp(p), "old\n");  // the old file until the rename
    EXPECT_NE(f.temp_path().find(kPartialSuffix), std::string::npos);
    f.commit();
  }
  EXPECT_EQ(slurp(p), "new content\n");
  EXPECT_EQ(entries(d), 1u);  // no temporary left
}

TEST(AtomicFile, AnUncommittedFileLeavesNothing) {
  const std::string d = temp_dir("discard");
  {
    AtomicFile f(d + "/never.txt");
    f.write("half");
  }
  EXPECT_EQ(entries(d), 0u);
}

TEST(AtomicFile, AFullDeviceIsAnErrorNamingThePath) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full";
  try {
    write_file_atomic("/dev/full", std::string(1 << 16, 'x'));
    FAIL() << "no error on /dev/full";
  } catch (const FileWriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space"), std::string::npos) << e.what();
  }
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced";
}

TEST(AtomicFile, AMissingDirectoryOrADirectoryTargetIsAnError) {
  const std::string d = temp_dir("errors");
  EXPECT_THROW(write_file_atomic(d + "/no/such/dir/x.txt", "x"), FileWriteError);
  EXPECT_THROW(write_file_atomic(d, "x"), FileWriteError);
}

TEST(AtomicFile, ASymlinkedTargetReplacesTheFileItNames) {
  const std::string d = temp_dir("symlink");
  write_file_atomic(d + "/real.txt", "a");
  std::filesystem::create_symlink(d + "/real.txt", d + "/link.txt");
  write_file_atomic(d + "/link.txt", "b");
  EXPECT_TRUE(std::filesystem::is_symlink(d + "/link.txt"));
  EXPECT_EQ(slurp(d + "/real.txt"), "b");
}
