// `doornav experiment KIND --quick` writes its CSV, plots and report.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "tests/test_util.h"

namespace doornav {
namespace {

using testing::RunDoornav;

class ExperimentTest : public testing::TempDirTest {};

TEST_F(ExperimentTest, QuickTrackingWritesCsvPlotsAndAReportWithTheDoorFilterAhead) {
  const auto r = RunDoornav("experiment tracking --quick --out " + Path("t") + " --json " + Path("t.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"tracking_runs.csv", "tracking_closed.csv", "tracking_open.csv",
                        "tracking_partial.csv", "report.md"}) {
    EXPECT_TRUE(std::filesystem::exists(Path("t/") + f)) << f;
  }
  const auto j = nlohmann::json::parse(ReadFile(Path("t.json")));
  for (const char* c : {"closed", "partial"}) {
    const auto& row = j["results"][c];
    EXPECT_LT(row["doors_mean_error_m"].get<double>(), row["mcl_mean_error_m"].get<double>()) << c;
    EXPECT_LT(row["doors_mean_error_m"].get<double>(), 0.06) << c;
  }
  // The plots exist when gnuplot is installed (scripts/setup.sh installs it).
  if (std::system("command -v gnuplot > /dev/null") == 0) {
    EXPECT_GT(std::filesystem::file_size(Path("t/tracking_closed.png")), 5000u);
  }
}

TEST_F(ExperimentTest, QuickGlobalNavigationAndMappingRun) {
  for (const char* kind : {"global", "navigation", "mapping"}) {
    const auto r = RunDoornav(std::string("experiment ") + kind + " --quick --out " + Path(kind) +
                              " --json " + Path(kind) + ".json");
    ASSERT_EQ(r.code, 0) << kind << ": " << r.out;  // the output says why
    EXPECT_TRUE(std::filesystem::exists(Path(kind) + "/report.md")) << kind;
  }
  const auto nav = nlohmann::json::parse(ReadFile(Path("navigation") + ".json"));
  EXPECT_TRUE(nav["results"]["doors"]["reached"].get<bool>()) << nav.dump();
  EXPECT_TRUE(nav["results"]["ignore_doors"]["reached"].get<bool>()) << nav.dump();
  EXPECT_GT(nav["results"]["ignore_doors"]["time_s"].get<double>(),
            nav["results"]["doors"]["time_s"].get<double>())
      << nav.dump();
  EXPECT_TRUE(std::filesystem::exists(Path("navigation/navigation.png")));
  const auto g = nlohmann::json::parse(ReadFile(Path("global") + ".json"));
  EXPECT_TRUE(g["results"]["partial"].contains("5000"));
  EXPECT_EQ(RunDoornav("experiment teleport --out " + Path("x")).code, 2);
}

}  // namespace
}  // namespace doornav
