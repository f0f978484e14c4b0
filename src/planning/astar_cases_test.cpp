#include "planning/astar_cases.hpp"

#include <filesystem>

#include <gtest/gtest.h>

namespace botlab {
namespace {

TEST(PosesFile, ReadsWellFormedPairs) {
  const PosesFile f = parse_poses("2\n0 0 1 1 1\n-0.5 2e-1 3 -4 0\n\n", "x.txt");
  EXPECT_TRUE(f.problems.empty());
  EXPECT_EQ(f.declared_count, 2);
  ASSERT_EQ(f.queries.size(), 2u);
  EXPECT_TRUE(f.queries[0].should_exist);
  EXPECT_EQ(f.queries[0].line, 2);
  EXPECT_DOUBLE_EQ(f.queries[1].start_x, -0.5);
  EXPECT_DOUBLE_EQ(f.queries[1].start_y, 0.2);
  EXPECT_DOUBLE_EQ(f.queries[1].goal_y, -4.0);
  EXPECT_FALSE(f.queries[1].should_exist);
  EXPECT_EQ(f.queries[1].line, 3);
}

TEST(PosesFile, ReportsAShortLineAndKeepsTheRest) {
  // botlab's convex_poses.txt as shipped: the third pair has four numbers. Reading by tokens would
  // take the next line's first number as its should_exist and shift everything after it.
  const PosesFile f = parse_poses("4\n0 0 0 1 1\n0 0 0 3 0\n0.5 0 0 0\n0 3 0 0 0", "convex_poses.txt");
  ASSERT_EQ(f.queries.size(), 3u);
  EXPECT_EQ(f.queries[2].line, 5);
  EXPECT_DOUBLE_EQ(f.queries[2].start_y, 3.0);
  EXPECT_FALSE(f.queries[2].should_exist);
  ASSERT_EQ(f.problems.size(), 1u);
  EXPECT_NE(f.problems[0].find("convex_poses.txt:4:"), std::string::npos) << f.problems[0];
  EXPECT_NE(f.problems[0].find("found 4"), std::string::npos) << f.problems[0];
}

TEST(PosesFile, ReportsEveryKindOfBadLine) {
  const PosesFile f = parse_poses("x\n1 2 3 4 5\n1 2 3 a 1\n1 2 3 4 1 6\n1 2 3 4 1\n", "p.txt");
  ASSERT_EQ(f.queries.size(), 1u);
  EXPECT_EQ(f.queries[0].line, 5);
  ASSERT_EQ(f.problems.size(), 4u);
  EXPECT_NE(f.problems[0].find("p.txt:1:"), std::string::npos);
  EXPECT_NE(f.problems[1].find("p.txt:2: should_exist"), std::string::npos) << f.problems[1];
  EXPECT_NE(f.problems[2].find("p.txt:3: non-numeric"), std::string::npos) << f.problems[2];
  EXPECT_NE(f.problems[3].find("p.txt:4:"), std::string::npos) << f.problems[3];
  const PosesFile mismatch = parse_poses("3\n0 0 1 1 1\n", "m.txt");
  ASSERT_EQ(mismatch.problems.size(), 1u);
  EXPECT_NE(mismatch.problems[0].find("declares 3 pairs, found 1"), std::string::npos);
  EXPECT_FALSE(parse_poses("", "e.txt").problems.empty());
  EXPECT_THROW(read_poses_file("/nonexistent/poses.txt"), PosesFileError);
}

TEST(PosesFile, RealConvexCaseIsReportedNotMisread) {
  const std::string path = std::string(BOTLAB_SHARED_DIR) + "/botlab/astar/convex_poses.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  const PosesFile f = read_poses_file(path);
  ASSERT_EQ(f.queries.size(), 3u);
  ASSERT_EQ(f.problems.size(), 1u);
  EXPECT_NE(f.problems[0].find("convex_poses.txt:4:"), std::string::npos) << f.problems[0];
}

TEST(AStarCases, FindsTheProjectsCases) {
  const std::vector<AStarCaseFiles> cases = find_cases(std::string(BOTLAB_DATA_DIR) + "/astar");
  ASSERT_GE(cases.size(), 4u);
  for (const AStarCaseFiles& c : cases) {
    EXPECT_TRUE(std::filesystem::exists(c.map_path));
    EXPECT_TRUE(std::filesystem::exists(c.poses_path));
    EXPECT_TRUE(read_poses_file(c.poses_path).problems.empty()) << c.poses_path;
  }
  EXPECT_THROW(find_cases("/nonexistent_dir"), PosesFileError);
}

}  // namespace
}  // namespace botlab
