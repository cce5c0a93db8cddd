#include "core/run_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"

namespace doornav {
namespace {

namespace fs = std::filesystem;

LogRecord Example(double t) {
  LogRecord r;
  r.t_s = t;
  r.odom = {1.0, 2.0, 0.5};
  r.robot_T_laser = {0.2, 0.0, 0.0};
  r.scan.angle_min_rad = -1.0;
  r.scan.angle_increment_rad = 0.5;
  r.scan.range_max_m = 30.0;
  r.scan.ranges_m = {1.5f, NAN, 30.0f, 2.25f, INFINITY};
  r.truth = TruthRecord{{1.1, 2.1, 0.45}, {{"d1", 0.3}, {"d2", 0.0}}};
  return r;
}

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("doornav_" + std::to_string(::getpid()) + name)).string();
}

TEST(RunLogTest, WriteThenReadGivesSameRecords) {
  const std::string path = TempPath("_log.jsonl");
  {
    RunLogWriter w(path);
    w.Write(Example(0.0));
    w.Write(Example(0.1));
    w.Close();
  }
  const std::vector<LogRecord> back = ReadRunLog(path);
  ASSERT_EQ(back.size(), 2u);
  const LogRecord& r = back[1];
  EXPECT_DOUBLE_EQ(r.t_s, 0.1);
  EXPECT_DOUBLE_EQ(r.odom.theta, 0.5);
  EXPECT_DOUBLE_EQ(r.robot_T_laser.x, 0.2);
  ASSERT_EQ(r.scan.size(), 5);
  EXPECT_FLOAT_EQ(r.scan.ranges_m[0], 1.5f);
  EXPECT_TRUE(std::isnan(r.scan.ranges_m[1]));
  EXPECT_TRUE(std::isnan(r.scan.ranges_m[4]));  // non-finite values become null, then NaN
  EXPECT_TRUE(r.scan.IsMaxRange(2));
  ASSERT_TRUE(r.truth);
  EXPECT_DOUBLE_EQ(r.truth->pose.x, 1.1);
  ASSERT_EQ(r.truth->doors.size(), 2u);
  EXPECT_EQ(r.truth->doors[0].first, "d1");
  EXPECT_DOUBLE_EQ(r.truth->doors[0].second, 0.3);
  fs::remove(path);
}

TEST(RunLogTest, LineFollowsDesignFormat) {
  const nlohmann::json j = nlohmann::json::parse(LogRecordToJsonLine(Example(2.0)));
  EXPECT_TRUE(j.contains("t"));
  EXPECT_EQ(j["odom"].size(), 3u);
  EXPECT_TRUE(j["scan"].contains("angle_min"));
  EXPECT_TRUE(j["scan"].contains("angle_increment"));
  EXPECT_TRUE(j["scan"].contains("range_max"));
  EXPECT_TRUE(j["scan"]["ranges"][1].is_null());
  EXPECT_EQ(j["truth"]["doors"]["d1"].get<double>(), 0.3);
}

TEST(RunLogTest, UnclosedWriterLeavesOldFileUntouched) {
  const std::string path = TempPath("_keep.jsonl");
  WriteFileAtomic(path, "old\n");
  {
    RunLogWriter w(path);
    w.Write(Example(0.0));
    // Destroyed without Close(): as if the run had died.
  }
  EXPECT_EQ(ReadFile(path), "old\n");
  fs::remove(path);
}

TEST(RunLogTest, BrokenLineNamesItsNumber) {
  const std::string path = TempPath("_broken.jsonl");
  std::ofstream(path) << LogRecordToJsonLine(Example(0.0)) << "\n\n"
                      << R"({"t": 1, "odom": [0, 0], "scan": {}})" << "\n";
  try {
    ReadRunLog(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: odom: must be [x, y, theta]");
  }
  std::ofstream(path) << "{not json\n";
  try {
    ReadRunLog(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":1: not valid JSON: byte 3");
  }
  fs::remove(path);
}

}  // namespace
}  // namespace doornav
