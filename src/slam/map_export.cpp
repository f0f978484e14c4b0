#include "slam/map_export.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.hpp"
#include "slam/map_file.hpp"
#include "slam/map_image.hpp"

namespace botlab {

namespace {

// Encodes in memory (OpenCV's imwrite reports neither a full disk nor a failed close), then writes
// atomically with every write checked (common/atomic_file.hpp).
void write_image(const std::string& path, const char* ext, const cv::Mat& img, const std::vector<int>& params) {
  std::vector<uint8_t> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, img, bytes, params);
  } catch (const cv::Exception& e) {
    throw MapFileError(path + ": cannot encode the image: " + e.what());
  }
  if (!ok || bytes.empty()) throw MapFileError(path + ": cannot encode the image");
  try {
    write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const FileWriteError& e) {
    throw MapFileError(e.what());
  }
}

}  // namespace

void save_map_png(const std::string& path, const OccupancyGrid& grid) {
  write_image(path, ".png", map_to_gray(grid), {});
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
  write_image(pgm_path, ".pgm", img, {cv::IMWRITE_PXM_BINARY, 1});
  const std::filesystem::path p(pgm_path);
  const std::string yaml_path = std::filesystem::path(p).replace_extension(".yaml").string();
  try {
    write_file_atomic(yaml_path, ros_map_yaml(p.filename().string(), grid));
  } catch (const FileWriteError& e) {
    throw MapFileError(e.what());
  }
  return yaml_path;
}

}  // namespace botlab
