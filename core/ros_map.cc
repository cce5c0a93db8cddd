#include "core/ros_map.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/file_util.h"
#include "core/pgm.h"

namespace doornav {
namespace {

template <typename T>
T Scalar(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node n = root[key];
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file + ": key '" + key + "' is not a valid value");
  }
}

YAML::Node Require(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node n = root[key];
  if (!n) throw InputError(file + ": missing key '" + key + "'");
  return n;
}

float CellLogOdds(double p, const RosMapInfo& info) {
  if (p > info.occupied_thresh) return OccupancyGrid::kOccupiedLogOdds;
  if (p < info.free_thresh) return OccupancyGrid::kFreeLogOdds;
  if (info.mode == MapMode::kTrinary) return 0.0f;
  return LogOddsFromProbability(p);
}

}  // namespace

const char* MapModeName(MapMode m) {
  switch (m) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

RosMap LoadRosMap(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw InputError(yaml_path + ": cannot open map YAML");
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path + ": not valid YAML: line " + std::to_string(e.mark.line + 1) +
                     ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(yaml_path + ": not a map YAML (expected key: value pairs)");

  RosMap map;
  RosMapInfo& info = map.info;
  Require(root, "image", yaml_path);
  info.image = Scalar<std::string>(root, "image", yaml_path);
  Require(root, "resolution", yaml_path);
  info.resolution_m = Scalar<double>(root, "resolution", yaml_path);
  if (!(info.resolution_m > 0.0) || !std::isfinite(info.resolution_m)) {
    throw InputError(yaml_path + ": key 'resolution' must be a positive number");
  }
  const YAML::Node origin = Require(root, "origin", yaml_path);
  if (!origin.IsSequence() || origin.size() != 3) {
    throw InputError(yaml_path + ": key 'origin' must be [x, y, yaw]");
  }
  try {
    info.origin = {origin[0].as<double>(), origin[1].as<double>(), origin[2].as<double>()};
  } catch (const YAML::Exception&) {
    throw InputError(yaml_path + ": key 'origin' must hold three numbers");
  }
  if (root["negate"]) {
    // ROS writes 0/1; accept true/false too.
    try {
      info.negate = root["negate"].as<int>() != 0;
    } catch (const YAML::Exception&) {
      info.negate = Scalar<bool>(root, "negate", yaml_path);
    }
  }
  if (root["occupied_thresh"]) info.occupied_thresh = Scalar<double>(root, "occupied_thresh", yaml_path);
  if (root["free_thresh"]) info.free_thresh = Scalar<double>(root, "free_thresh", yaml_path);
  if (!(info.occupied_thresh >= 0.0 && info.occupied_thresh <= 1.0)) {
    throw InputError(yaml_path + ": key 'occupied_thresh' must lie in [0, 1]");
  }
  if (!(info.free_thresh >= 0.0 && info.free_thresh < info.occupied_thresh)) {
    throw InputError(yaml_path + ": key 'free_thresh' must lie in [0, occupied_thresh)");
  }
  if (root["mode"]) {
    const std::string mode = Scalar<std::string>(root, "mode", yaml_path);
    if (mode == "trinary") {
      info.mode = MapMode::kTrinary;
    } else if (mode == "scale") {
      info.mode = MapMode::kScale;
    } else if (mode == "raw") {
      info.mode = MapMode::kRaw;
    } else {
      throw InputError(yaml_path + ": key 'mode' must be trinary, scale or raw (got '" + mode +
                       "')");
    }
  }

  std::string image_path = ResolveRelative(yaml_path, info.image);
  if (!std::filesystem::exists(image_path)) {
    // Maps copied off another machine often keep an absolute image path; the
    // image usually travelled with the YAML, so look beside it.
    const std::string beside =
        ResolveRelative(yaml_path, std::filesystem::path(info.image).filename().string());
    if (std::filesystem::path(info.image).is_absolute() && std::filesystem::exists(beside)) {
      spdlog::warn("{}: image '{}' not found; using {} beside the YAML", yaml_path, info.image,
                   beside);
      image_path = beside;
    }
  }
  if (!std::filesystem::exists(image_path)) {
    throw InputError(yaml_path + ": image '" + info.image + "' not found (looked at " +
                     image_path + ")");
  }
  // PGM is parsed by hand for precise errors (OpenCV only says "can't read");
  // other formats (PNG from image editors) go through OpenCV.
  const std::string bytes = ReadFile(image_path);
  cv::Mat image;
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    GreyImage pgm = ParsePgm(bytes, image_path);
    image = cv::Mat(pgm.height, pgm.width, CV_8UC1, pgm.pixels.data()).clone();
  } else {
    if (bytes.empty()) throw InputError(image_path + ": map image is empty");
    const std::vector<uchar> buffer(bytes.begin(), bytes.end());
    try {
      image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      // OpenCV asserts on some broken images (found by fuzzing).
      image.release();
    }
    if (image.empty()) {
      throw InputError(image_path + ": cannot decode map image (not a PGM or PNG file)");
    }
    if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
    if (image.depth() != CV_8U) throw InputError(image_path + ": unsupported pixel depth");
  }

  map.grid = OccupancyGrid(image.cols, image.rows, info.resolution_m, info.origin);
  map.grid.set_thresholds(info.occupied_thresh, info.free_thresh);
  const int channels = image.channels();
  // map_server averages the colour channels and ignores alpha.
  const int colour_channels = channels == 4 ? 3 : channels == 2 ? 1 : channels;
  for (int row = 0; row < image.rows; ++row) {
    const uint8_t* px = image.ptr<uint8_t>(row);
    const int y = image.rows - 1 - row;  // Row 0 of the image is the top (max y).
    for (int x = 0; x < image.cols; ++x) {
      int sum = 0;
      for (int c = 0; c < colour_channels; ++c) sum += px[x * channels + c];
      const double v = static_cast<double>(sum) / colour_channels;
      float l;
      if (info.mode == MapMode::kRaw) {
        const int raw = static_cast<int>(std::lround(v));
        if (raw == 0) {
          l = OccupancyGrid::kFreeLogOdds;
        } else if (raw == 100) {
          l = OccupancyGrid::kOccupiedLogOdds;
        } else if (raw < 100) {
          l = LogOddsFromProbability(raw / 100.0);
        } else {
          l = 0.0f;  // 101..255: unknown (-1 in a ROS OccupancyGrid).
        }
      } else {
        const double p = info.negate ? v / 255.0 : (255.0 - v) / 255.0;
        l = CellLogOdds(p, info);
      }
      map.grid.set_log_odds(CellIndex{x, y}, l);
    }
  }
  return map;
}

void SaveRosMap(const OccupancyGrid& grid, const std::string& yaml_path,
                const RosMapSaveOptions& options) {
  const std::filesystem::path yaml(yaml_path);
  const std::string image_name = yaml.stem().string() + ".pgm";
  const std::string image_path = (yaml.parent_path() / image_name).string();

  GreyImage image{grid.width(), grid.height(), {}};
  image.pixels.resize(static_cast<size_t>(grid.width()) * grid.height());
  for (int y = 0; y < grid.height(); ++y) {
    uint8_t* px = &image.pixels[static_cast<size_t>(grid.height() - 1 - y) * grid.width()];
    for (int x = 0; x < grid.width(); ++x) {
      const CellIndex c{x, y};
      int v;
      if (options.mode == MapMode::kRaw) {
        v = static_cast<int>(std::lround(100.0 * grid.Probability(c)));
      } else {
        const CellState s = grid.State(c);
        if (s == CellState::kOccupied) {
          v = 0;
        } else if (s == CellState::kFree) {
          v = 254;
        } else if (options.mode == MapMode::kScale) {
          v = static_cast<int>(std::lround(255.0 * (1.0 - grid.Probability(c))));
        } else {
          v = 205;
        }
        if (options.negate) v = 255 - v;
      }
      px[x] = static_cast<uint8_t>(v);
    }
  }
  WriteFileAtomic(image_path, EncodePgm(image, options.ascii_pgm));

  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << image_name;
  out << YAML::Key << "mode" << YAML::Value << MapModeName(options.mode);
  out << YAML::Key << "resolution" << YAML::Value << grid.resolution();
  out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << grid.origin().x
      << grid.origin().y << grid.origin().theta << YAML::EndSeq;
  out << YAML::Key << "negate" << YAML::Value << (options.negate ? 1 : 0);
  out << YAML::Key << "occupied_thresh" << YAML::Value << grid.occupied_thresh();
  out << YAML::Key << "free_thresh" << YAML::Value << grid.free_thresh();
  out << YAML::EndMap;
  WriteFileAtomic(yaml_path, std::string(out.c_str()) + "\n");
}

}  // namespace doornav
