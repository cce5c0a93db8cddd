#include "core/carmen_log.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace doornav {
namespace {

namespace fs = std::filesystem;

const char* kLog =
    "# CARMEN Logfile\n"
    "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
    "ODOM 1.0 2.0 0.1 0.3 0.0 0.0 10.0 pippo 10.0\n"
    "FLASER 4 1.0 2.0 50.0 3.5 1.0 2.0 0.1 1.0 2.0 0.1 10.5 pippo 10.5\n"
    "NEFF 14.99\n"
    "ROBOTLASER1 0 -1.5708 3.1416 1.5708 30.0 0.01 0 3 1.0 1.5 2.0 0 "
    "1.2 2.0 0.1 1.0 2.0 0.1 0.3 0.0 0.5 0.5 0.0 11.0 pippo 11.0\n";

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("doornav_carmen_" + std::to_string(::getpid()) + name))
      .string();
}

void CheckExample(const CarmenLog& log) {
  EXPECT_EQ(log.odom_lines, 1);
  EXPECT_EQ(log.skipped_lines, 3);  // comment, PARAM, NEFF
  ASSERT_EQ(log.records.size(), 2u);
  const LogRecord& f = log.records[0];
  EXPECT_DOUBLE_EQ(f.t_s, 10.5);
  EXPECT_DOUBLE_EQ(f.odom.x, 1.0);
  EXPECT_DOUBLE_EQ(f.odom.theta, 0.1);
  ASSERT_EQ(f.scan.size(), 4);
  EXPECT_DOUBLE_EQ(f.scan.angle_min_rad, -M_PI / 2);
  EXPECT_DOUBLE_EQ(f.scan.angle_increment_rad, M_PI / 4);  // 4 beams: pi / n
  EXPECT_TRUE(f.scan.IsMaxRange(2));                       // 50 m is "no return"
  EXPECT_TRUE(f.scan.IsValid(3));
  const LogRecord& r = log.records[1];
  EXPECT_DOUBLE_EQ(r.t_s, 11.0);
  EXPECT_DOUBLE_EQ(r.scan.angle_min_rad, -1.5708);
  EXPECT_DOUBLE_EQ(r.scan.range_max_m, 30.0);
  ASSERT_EQ(r.scan.size(), 3);
  EXPECT_NEAR(r.robot_T_laser.x, 0.2 * std::cos(0.1), 1e-9);
  EXPECT_NEAR(r.robot_T_laser.theta, 0.0, 1e-12);
}

TEST(CarmenLogTest, ReadsPlainLog) {
  const std::string path = TempPath(".log");
  std::ofstream(path) << kLog;
  CheckExample(ReadCarmenLog(path));
  fs::remove(path);
}

TEST(CarmenLogTest, ReadsGzipLog) {
  const std::string path = TempPath(".log.gz");
  gzFile gz = gzopen(path.c_str(), "wb");
  gzputs(gz, kLog);
  gzclose(gz);
  CheckExample(ReadCarmenLog(path));
  fs::remove(path);
}

TEST(CarmenLogTest, BrokenLineIsAnErrorWithItsNumber) {
  const std::string path = TempPath("_broken.log");
  std::ofstream(path) << "PARAM a b\nODOM 1 2 3 0 0 0 1 h 1\nFLASER 3 1.0 x 2.0\n";
  try {
    ReadCarmenLog(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: FLASER: field 3 is not a number ('x')");
  }
  std::ofstream(path) << "FLASER 3 1.0 2.0\n";
  try {
    ReadCarmenLog(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":1: FLASER: line ends early (field 4)");
  }
  fs::remove(path);
  EXPECT_THROW(ReadCarmenLog(TempPath("_none.log")), InputError);
}

TEST(CarmenLogTest, ReadsRealIntelLog) {
  const std::string path =
      std::string(DOORNAV_SHARED_DATA_DIR) + "/carmen_corrected_ple/intel-corrected.log.gz";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present";
  const CarmenLog log = ReadCarmenLog(path);
  // SOURCES.md: 910 FLASER lines of 180 beams and 14541 ODOM lines.
  EXPECT_EQ(log.records.size(), 910u);
  EXPECT_EQ(log.odom_lines, 14541);
  EXPECT_EQ(log.records.front().scan.size(), 180);
  EXPECT_NEAR(log.records.front().t_s, 32.9, 0.1);
  EXPECT_NEAR(log.records.back().t_s, 2683.8, 0.1);
}

}  // namespace
}  // namespace doornav
