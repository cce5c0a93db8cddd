#include "core/run_log.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_io.h"

namespace doornav {

using nlohmann::json;

std::string LogRecordToJsonLine(const LogRecord& r) {
  json ranges = json::array();
  for (float v : r.scan.ranges_m) {
    if (std::isfinite(v)) {
      ranges.push_back(v);
    } else {
      ranges.push_back(nullptr);
    }
  }
  json j = {{"t", r.t_s},
            {"odom", json_io::PoseToJson(r.odom)},
            {"scan",
             {{"angle_min", r.scan.angle_min_rad},
              {"angle_increment", r.scan.angle_increment_rad},
              {"range_max", r.scan.range_max_m},
              {"ranges", std::move(ranges)}}}};
  if (r.scan.range_min_m > 0.0) j["scan"]["range_min"] = r.scan.range_min_m;
  if (r.robot_T_laser.x != 0.0 || r.robot_T_laser.y != 0.0 || r.robot_T_laser.theta != 0.0) {
    j["laser_mount"] = json_io::PoseToJson(r.robot_T_laser);
  }
  if (r.truth) {
    json doors = json::object();
    for (const auto& [id, a] : r.truth->doors) doors[id] = a;
    j["truth"] = {{"pose", json_io::PoseToJson(r.truth->pose)}, {"doors", std::move(doors)}};
  }
  return j.dump();
}

LogRecord LogRecordFromJsonLine(const std::string& line, const std::string& where) {
  using namespace json_io;
  const json j = Parse(line, where);
  if (!j.is_object()) throw InputError(where + ": must be a JSON object");
  const std::string root = where + ":";
  LogRecord r;
  r.t_s = Number(j, "t", root, std::nullopt);
  r.odom = PoseValue(Require(j, "odom", root), Key(root, "odom"));
  if (j.contains("laser_mount")) {
    r.robot_T_laser = PoseValue(j["laser_mount"], Key(root, "laser_mount"));
  }
  const std::string ws = Key(root, "scan");
  const json& scan = Require(j, "scan", root);
  r.scan.angle_min_rad = Number(scan, "angle_min", ws, std::nullopt);
  r.scan.angle_increment_rad = Number(scan, "angle_increment", ws, std::nullopt);
  r.scan.range_max_m = Number(scan, "range_max", ws, std::nullopt);
  r.scan.range_min_m = Number(scan, "range_min", ws, 0.0);
  if (!(r.scan.range_max_m > 0.0)) throw InputError(Key(ws, "range_max") + ": must be > 0");
  const json& ranges = Require(scan, "ranges", ws);
  if (!ranges.is_array()) throw InputError(Key(ws, "ranges") + ": must be an array");
  r.scan.ranges_m.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (ranges[i].is_null()) {
      r.scan.ranges_m.push_back(NAN);
    } else if (ranges[i].is_number()) {
      r.scan.ranges_m.push_back(ranges[i].get<float>());
    } else {
      throw InputError(Key(ws, "ranges") + "[" + std::to_string(i) + "]: must be a number or null");
    }
  }
  if (j.contains("truth")) {
    const std::string wt = Key(root, "truth");
    const json& t = j["truth"];
    TruthRecord truth;
    truth.pose = PoseValue(Require(t, "pose", wt), Key(wt, "pose"));
    if (t.contains("doors")) {
      const json& doors = t["doors"];
      if (!doors.is_object()) throw InputError(Key(wt, "doors") + ": must be an object");
      for (auto it = doors.begin(); it != doors.end(); ++it) {
        truth.doors.emplace_back(it.key(), Number(it.value(), Key(Key(wt, "doors"), it.key())));
      }
    }
    r.truth = std::move(truth);
  }
  return r;
}

RunLogWriter::RunLogWriter(const std::string& path)
    : path_(path), tmp_path_(path + ".tmp." + std::to_string(::getpid())) {
  file_ = std::fopen(tmp_path_.c_str(), "w");
  if (!file_) throw InputError(path + ": cannot write: " + std::strerror(errno));
}

RunLogWriter::~RunLogWriter() {
  if (file_) {
    // Not closed: the run did not finish, so the target is left untouched.
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

void RunLogWriter::Write(const LogRecord& record) {
  const std::string line = LogRecordToJsonLine(record);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
      std::fputc('\n', file_) == EOF) {
    throw InputError(path_ + ": cannot write: " + std::strerror(errno));
  }
}

void RunLogWriter::Close() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok || std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    throw InputError(path_ + ": cannot write: " + std::strerror(errno));
  }
}

std::vector<LogRecord> ReadRunLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::vector<LogRecord> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out.push_back(LogRecordFromJsonLine(line, path + ":" + std::to_string(number)));
  }
  return out;
}

}  // namespace doornav
