#include "slam/map_export.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "slam/map_file.hpp"
#include "slam/map_image.hpp"

namespace botlab {

void save_map_png(const std::string& path, const OccupancyGrid& grid) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, map_to_gray(grid));
  } catch (const cv::Exception& e) {
    throw MapFileError(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw MapFileError(path + ": cannot write PNG");
}

std::string ros_map_yaml(const std::string& image_file, const OccupancyGrid& grid) {
  const auto& g = grid.geometry();
  std::ostringstream os;
  os << std::setprecision(9);
  os << "image: " << image_file << "\n"
     << "mode: trinary\n"
     << "resolution: " << g.meters_per_cell << "\n"
     << "origin: [" << g.origin_x << ", " << g.origin_y << ", 0]\n"
     << "negate: 0\n"
     << "occupied_thresh: 0.65\n"
     << "free_thresh: 0.196\n";
  return os.str();
}

std::string save_map_pgm_yaml(const std::string& pgm_path, const OccupancyGrid& grid) {
  cv::Mat img(grid.height(), grid.width(), CV_8UC1);
  for (int y = 0; y < grid.height(); ++y) {
    uint8_t* row = img.ptr<uint8_t>(grid.height() - 1 - y);
    for (int x = 0; x < grid.width(); ++x) {
      const int8_t v = grid(x, y);
      row[x] = static_cast<uint8_t>(v > 0 ? kPgmOccupied : (v < 0 ? kPgmFree : kPgmUnknown));
    }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(pgm_path, img, {cv::IMWRITE_PXM_BINARY, 1});
  } catch (const cv::Exception& e) {
    throw MapFileError(pgm_path + ": cannot write PGM: " + e.what());
  }
  if (!ok) throw MapFileError(pgm_path + ": cannot write PGM");
  const std::filesystem::path p(pgm_path);
  const std::string yaml_path = std::filesystem::path(p).replace_extension(".yaml").string();
  std::ofstream out(yaml_path);
  out << ros_map_yaml(p.filename().string(), grid);
  out.close();
  if (!out) throw MapFileError(yaml_path + ": cannot write YAML");
  return yaml_path;
}

}  // namespace botlab
