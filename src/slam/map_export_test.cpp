#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "slam/map_export.hpp"
#include "slam/map_file.hpp"

using namespace botlab;

namespace {
OccupancyGrid sample_grid() {
  OccupancyGrid g(GridGeometry{-1.5, 2.25, 0.05, 4, 3});
  g(0, 0) = 100;   // occupied, bottom-left
  g(3, 0) = -60;   // free, bottom-right
  g(1, 2) = 5;     // weakly occupied, top row
  g(2, 2) = -1;    // weakly free
  return g;
}
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(MapExport, PngIsTheGreyMapWithTheTopRowFirst) {
  const std::string path = ::testing::TempDir() + "/export.png";
  save_map_png(path, sample_grid());
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.rows, 3);
  ASSERT_EQ(img.cols, 4);
  EXPECT_EQ(img.type(), CV_8UC1);
  EXPECT_EQ(img.at<uint8_t>(2, 0), 127 - 100);  // map row 0 is the last image row
  EXPECT_EQ(img.at<uint8_t>(2, 3), 127 + 60);
  EXPECT_EQ(img.at<uint8_t>(0, 1), 127 - 5);
  EXPECT_EQ(img.at<uint8_t>(1, 1), 127);
}

TEST(MapExport, PgmIsTrinaryLikeMapSaverAndYamlIsMapServers) {
  const std::string pgm = ::testing::TempDir() + "/export.pgm";
  const std::string yaml = save_map_pgm_yaml(pgm, sample_grid());
  EXPECT_EQ(yaml, ::testing::TempDir() + "/export.yaml");
  const std::string raw = slurp(pgm);
  EXPECT_EQ(raw.substr(0, 2), "P5");
  const cv::Mat img = cv::imread(pgm, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.rows, 3);
  EXPECT_EQ(img.at<uint8_t>(2, 0), kPgmOccupied);
  EXPECT_EQ(img.at<uint8_t>(2, 3), kPgmFree);
  EXPECT_EQ(img.at<uint8_t>(0, 1), kPgmOccupied);
  EXPECT_EQ(img.at<uint8_t>(0, 2), kPgmFree);
  EXPECT_EQ(img.at<uint8_t>(1, 1), kPgmUnknown);
  // map_server's reading (trinary, negate 0): p = (255 - v) / 255; occupied if p > 0.65, free if p < 0.196.
  for (int v : {kPgmOccupied, kPgmFree, kPgmUnknown}) {
    const double p = (255.0 - v) / 255.0;
    EXPECT_EQ(p > 0.65, v == kPgmOccupied);
    EXPECT_EQ(p < 0.196, v == kPgmFree);
  }
  const std::string y = slurp(yaml);
  EXPECT_NE(y.find("image: export.pgm\n"), std::string::npos);
  EXPECT_NE(y.find("resolution: 0.05\n"), std::string::npos);
  EXPECT_NE(y.find("origin: [-1.5, 2.25, 0]\n"), std::string::npos);
  EXPECT_NE(y.find("negate: 0\n"), std::string::npos);
  EXPECT_NE(y.find("occupied_thresh: 0.65\n"), std::string::npos);
  EXPECT_NE(y.find("free_thresh: 0.196\n"), std::string::npos);
}

TEST(MapExport, UnwritablePathsAreNamed) {
  try {
    save_map_png("/no/such/dir/m.png", sample_grid());
    FAIL();
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/m.png"), std::string::npos);
  }
  EXPECT_THROW(save_map_pgm_yaml("/no/such/dir/m.pgm", sample_grid()), MapFileError);
}
