#ifndef DOORNAV_CORE_RUN_LOG_H_
#define DOORNAV_CORE_RUN_LOG_H_

#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/laser_scan.h"
#include "core/pose2.h"

namespace doornav {

// Ground truth the simulator knows at a step.
struct TruthRecord {
  Pose2 pose;                                         // map_T_robot
  std::vector<std::pair<std::string, double>> doors;  // id -> true opening angle
};

// One laser step of a run log (DESIGN.md "Run log").
struct LogRecord {
  double t_s = 0.0;
  Pose2 odom;                  // odom_T_robot, from the wheel odometry
  Pose2 robot_T_laser;         // key "laser_mount"; identity when absent
  LaserScan scan;
  std::optional<TruthRecord> truth;
};

// One JSON line (no newline). Ranges that are not finite are written as null.
std::string LogRecordToJsonLine(const LogRecord& record);
// Parses one JSON line; `where` ("run.jsonl:12") names it in errors.
LogRecord LogRecordFromJsonLine(const std::string& line, const std::string& where);

// Streams records to a JSONL file. Lines go to a temporary file beside the
// target, which Close() flushes, syncs and renames over the target: a crash
// mid-run leaves the old file (or none), never a torn one.
class RunLogWriter {
 public:
  explicit RunLogWriter(const std::string& path);
  ~RunLogWriter();
  RunLogWriter(const RunLogWriter&) = delete;
  RunLogWriter& operator=(const RunLogWriter&) = delete;

  void Write(const LogRecord& record);
  void Close();

 private:
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
};

// Reads a whole JSONL run log; a broken line is an InputError with its number.
std::vector<LogRecord> ReadRunLog(const std::string& path);

}  // namespace doornav

#endif  // DOORNAV_CORE_RUN_LOG_H_
