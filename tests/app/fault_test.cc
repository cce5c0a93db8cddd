// Faults: `doornav map` killed with SIGKILL at many points of its run leaves
// each output file as it was before or as a complete run writes it, never a
// torn one (every file is written to a temporary name, synced and renamed).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/test_util.h"

namespace doornav {
namespace {

using doornav::testing::RunDoornav;
using doornav::testing::SourcePath;

class FaultTest : public doornav::testing::TempDirTest {};

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_F(FaultTest, MapKilledAnywhereLeavesTheOldFilesOrTheNewOnesNeverATornOne) {
  const std::string log = Path("run.jsonl");
  ASSERT_EQ(RunDoornav("simulate " + SourcePath("maps/corridor-partial.scenario.json") + " --out " + log).code, 0);
  const std::vector<std::string> outputs = {"m.yaml", "m.pgm", "m.doors.json", "r.json"};
  auto map_into = [&](const std::string& dir, const std::string& extra) {
    std::filesystem::create_directories(Path(dir));
    return RunDoornav("map " + log + " --out " + Path(dir + "/m") + " --json " + Path(dir + "/r.json") +
                      " --truth " + SourcePath("maps/corridor-partial.scenario.json") + extra);
  };
  // "Old" files: a run with pose noise (other bytes); "new": a clean run.
  ASSERT_EQ(map_into("old", " --pose-noise 0.02").code, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(map_into("new", "").code, 0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The grid differs (the YAML beside it may not).
  ASSERT_NE(Slurp(Path("old/m.pgm")), Slurp(Path("new/m.pgm")));

  const int kills = 16;
  int saw_old = 0, saw_new = 0, kills_while_writing = 0;
  for (int k = 0; k < kills; ++k) {
    const std::string dir = Path("run" + std::to_string(k));
    std::filesystem::create_directories(dir);
    for (const std::string& f : outputs) std::filesystem::copy_file(Path("old/" + f), dir + "/" + f);
    const pid_t pid = doornav::testing::Spawn({DOORNAV_BINARY, "map", log, "--out", dir + "/m", "--json",
                                               dir + "/r.json", "--truth",
                                               SourcePath("maps/corridor-partial.scenario.json")},
                                              "/dev/null", "/dev/null");
    // Even kills: at times spread over the run. Odd kills: the moment a
    // temporary output file shows up, i.e. in the middle of the writes,
    // where a non-atomic writer would leave a torn file.
    double at = 0.0;
    const auto started = std::chrono::steady_clock::now();
    if (k % 2 == 0) {
      at = run_s * (0.2 + 0.9 * k / (kills - 1));
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
    } else {
      bool writing = false;
      int status = 0;
      while (!writing && waitpid(pid, &status, WNOHANG) == 0 &&
             std::chrono::steady_clock::now() - started < std::chrono::seconds(60)) {
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
          writing |= e.path().filename().string().find(".tmp.") != std::string::npos;
        }
        if (!writing) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      kills_while_writing += writing;
      at = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    for (const std::string& f : outputs) {
      const std::string got = Slurp(dir + "/" + f);
      const bool is_old = got == Slurp(Path("old/" + f));
      // The report holds timings, so a new one is any complete JSON document.
      const bool is_new = f == "r.json" ? !nlohmann::json::parse(got, nullptr, false).is_discarded()
                                        : got == Slurp(Path("new/" + f));
      EXPECT_TRUE(is_old || is_new) << f << " torn after a kill at " << at << " s (" << got.size() << " bytes)";
      saw_old += is_old;
      saw_new += is_new && !is_old;
    }
  }
  std::printf("map killed %d times over a %.2f s run (%d while writing): %d files old, %d new, 0 torn\n",
              kills, run_s, kills_while_writing, saw_old, saw_new);
  EXPECT_GT(saw_old, 0);
  // The kills that matter landed while the outputs were being written.
  EXPECT_GT(kills_while_writing, 0);
}

}  // namespace
}  // namespace doornav
