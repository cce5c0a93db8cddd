#include "core/ros_map.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"

namespace doornav {
namespace {

namespace fs = std::filesystem;

class RosMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("doornav_ros_map_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& content) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string ExpectError(const std::string& yaml) {
    try {
      LoadRosMap(yaml);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for " << yaml;
    return "";
  }
  fs::path dir_;
};

TEST_F(RosMapTest, LoadsHandMadeP2MapWithRowZeroAtTop) {
  const RosMap m = LoadRosMap(std::string(DOORNAV_SOURCE_DIR) + "/tests/data/tiny_map.yaml");
  const OccupancyGrid& g = m.grid;
  ASSERT_EQ(g.width(), 4);
  ASSERT_EQ(g.height(), 3);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(g.origin().x, -0.2);
  EXPECT_EQ(g.State({0, 2}), CellState::kOccupied);  // image row 0, col 0
  EXPECT_EQ(g.State({3, 2}), CellState::kUnknown);
  EXPECT_EQ(g.State({2, 1}), CellState::kOccupied);
  EXPECT_EQ(g.State({0, 0}), CellState::kUnknown);
  EXPECT_EQ(g.State({3, 0}), CellState::kOccupied);
  EXPECT_EQ(g.State({1, 0}), CellState::kFree);
  // The world point of the bottom-right cell maps to it.
  EXPECT_EQ(g.StateAt({-0.2 + 0.35, -0.1 + 0.05}), CellState::kOccupied);
}

TEST_F(RosMapTest, LoadsP5WithNegateAndImageInSubfolder) {
  fs::create_directories(dir_ / "img");
  std::string pgm = "P5\n3 1\n255\n";
  pgm += static_cast<char>(255);  // negate: 255 -> p = 1 -> occupied
  pgm += static_cast<char>(0);    // free
  pgm += static_cast<char>(128);  // unknown
  Write("img/m.pgm", pgm);
  const std::string yaml = Write("m.yaml",
                                 "image: img/m.pgm\nresolution: 0.05\norigin: [1.0, 2.0, 0.0]\n"
                                 "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RosMap m = LoadRosMap(yaml);
  EXPECT_TRUE(m.info.negate);
  EXPECT_EQ(m.grid.State({0, 0}), CellState::kOccupied);
  EXPECT_EQ(m.grid.State({1, 0}), CellState::kFree);
  EXPECT_EQ(m.grid.State({2, 0}), CellState::kUnknown);
}

TEST_F(RosMapTest, ScaleModeKeepsIntermediateProbabilities) {
  std::string pgm = "P5\n3 1\n255\n";
  pgm += static_cast<char>(0);
  pgm += static_cast<char>(127);  // p = 128/255 = 0.502
  pgm += static_cast<char>(254);
  Write("s.pgm", pgm);
  const std::string yaml = Write(
      "s.yaml", "image: s.pgm\nmode: scale\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RosMap m = LoadRosMap(yaml);
  EXPECT_EQ(m.info.mode, MapMode::kScale);
  EXPECT_NEAR(m.grid.Probability({1, 0}), 128.0 / 255.0, 1e-6);
  EXPECT_EQ(m.grid.State({0, 0}), CellState::kOccupied);
  EXPECT_EQ(m.grid.State({2, 0}), CellState::kFree);
}

TEST_F(RosMapTest, RawModeReadsPercent) {
  std::string pgm = "P5\n3 1\n255\n";
  pgm += static_cast<char>(100);
  pgm += static_cast<char>(30);
  pgm += static_cast<char>(255);
  Write("r.pgm", pgm);
  const std::string yaml = Write(
      "r.yaml", "image: r.pgm\nmode: raw\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RosMap m = LoadRosMap(yaml);
  EXPECT_EQ(m.grid.State({0, 0}), CellState::kOccupied);
  EXPECT_NEAR(m.grid.Probability({1, 0}), 0.30, 1e-6);
  EXPECT_EQ(m.grid.State({2, 0}), CellState::kUnknown);
}

TEST_F(RosMapTest, SavedAndLoadedAgainIsIdenticalInEveryMode) {
  const RosMap original =
      LoadRosMap(std::string(DOORNAV_SOURCE_DIR) + "/tests/data/tiny_map.yaml");
  OccupancyGrid g = original.grid;
  g.set_log_odds({1, 1}, LogOddsFromProbability(0.4));  // intermediate for scale/raw
  for (MapMode mode : {MapMode::kTrinary, MapMode::kScale, MapMode::kRaw}) {
    for (bool negate : {false, true}) {
      for (bool ascii : {false, true}) {
        if (mode == MapMode::kRaw && negate) continue;  // negate does not apply to raw
        const std::string yaml = (dir_ / "out.yaml").string();
        SaveRosMap(g, yaml, {mode, negate, ascii});
        const RosMap once = LoadRosMap(yaml);
        EXPECT_EQ(once.info.mode, mode);
        EXPECT_EQ(once.info.negate, negate);
        const std::string pgm_once = ReadFile((dir_ / "out.pgm").string());
        SaveRosMap(once.grid, yaml, {mode, negate, ascii});
        const RosMap twice = LoadRosMap(yaml);
        EXPECT_TRUE(once.grid == twice.grid) << MapModeName(mode) << negate << ascii;
        EXPECT_EQ(pgm_once, ReadFile((dir_ / "out.pgm").string()));
        EXPECT_EQ(ascii ? 'P' : 'P', pgm_once[0]);
        EXPECT_EQ(pgm_once[1], ascii ? '2' : '5');
        // The occupancy states survive the first save unchanged.
        for (int y = 0; y < g.height(); ++y) {
          for (int x = 0; x < g.width(); ++x) {
            if (CellIndex{x, y} == CellIndex{1, 1}) continue;
            EXPECT_EQ(once.grid.State({x, y}), g.State({x, y})) << x << "," << y;
          }
        }
        if (mode != MapMode::kTrinary) {
          EXPECT_NEAR(once.grid.Probability({1, 1}), 0.4, 0.01);
        }
      }
    }
  }
}

TEST_F(RosMapTest, ErrorsNameTheFileAndKey) {
  Write("ok.pgm", "P2\n1 1\n255\n0\n");
  const std::string base = "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n";
  EXPECT_EQ(ExpectError(Write("a.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n")),
            (dir_ / "a.yaml").string() + ": missing key 'image'");
  EXPECT_EQ(ExpectError(Write("b.yaml", "image: ok.pgm\nresolution: 0\norigin: [0, 0, 0]\n")),
            (dir_ / "b.yaml").string() + ": key 'resolution' must be a positive number");
  EXPECT_EQ(ExpectError(Write("c.yaml", "image: ok.pgm\nresolution: 0.1\norigin: [0, 0]\n")),
            (dir_ / "c.yaml").string() + ": key 'origin' must be [x, y, yaw]");
  EXPECT_EQ(ExpectError(Write("d.yaml", base + "mode: fancy\n")),
            (dir_ / "d.yaml").string() + ": key 'mode' must be trinary, scale or raw (got 'fancy')");
  EXPECT_EQ(ExpectError(Write("e.yaml", base + "occupied_thresh: 0.1\nfree_thresh: 0.2\n")),
            (dir_ / "e.yaml").string() + ": key 'free_thresh' must lie in [0, occupied_thresh)");
  EXPECT_NE(ExpectError(Write("f.yaml", "image: [unclosed\n")).find("not valid YAML"),
            std::string::npos);
  EXPECT_NE(ExpectError(Write("g.yaml", "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"))
                .find(": image 'none.pgm' not found"),
            std::string::npos);
  Write("bad.pgm", "P5\n100 100\n255\nshort");
  EXPECT_EQ(
      ExpectError(Write("h.yaml", "image: bad.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")),
      (dir_ / "bad.pgm").string() + ": bad PGM: truncated: 5 of 10000 pixels");
  Write("text.pgm", "hello, not an image");
  EXPECT_NE(ExpectError(Write("i.yaml", "image: text.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"))
                .find("not a PGM"),
            std::string::npos);
  EXPECT_EQ(ExpectError((dir_ / "missing.yaml").string()),
            (dir_ / "missing.yaml").string() + ": cannot open map YAML");
  // Found by fuzzing: an empty image made OpenCV throw its own exception.
  Write("empty.pgm", "");
  EXPECT_EQ(ExpectError(Write("j.yaml", "image: empty.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")),
            (dir_ / "empty.pgm").string() + ": map image is empty");
  // A P2 header promising more pixels than the file holds is refused before
  // anything is allocated.
  Write("huge.pgm", "P2\n20000 20000\n255\n0 0 0\n");
  EXPECT_NE(ExpectError(Write("k.yaml", "image: huge.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"))
                .find("truncated: 400000000 pixels promised"),
            std::string::npos);
}

TEST_F(RosMapTest, LoadsRealTurtlebotOfficeMap) {
  const std::string yaml =
      std::string(DOORNAV_SHARED_DATA_DIR) + "/map_turtlebot3_robotis_office/map_office_raw.yaml";
  if (!fs::exists(yaml)) GTEST_SKIP() << "shared data not present";
  const RosMap m = LoadRosMap(yaml);
  EXPECT_EQ(m.grid.width(), 384);
  EXPECT_EQ(m.grid.height(), 384);
  EXPECT_DOUBLE_EQ(m.grid.origin().x, -10.0);
  int occupied = 0, free = 0;
  for (int i = 0; i < m.grid.width() * m.grid.height(); ++i) {
    occupied += m.grid.State(i) == CellState::kOccupied;
    free += m.grid.State(i) == CellState::kFree;
  }
  EXPECT_GT(occupied, 500);
  EXPECT_GT(free, 5000);
}

}  // namespace
}  // namespace doornav
