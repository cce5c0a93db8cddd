// The doornav command line (DESIGN.md "Command line").

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <exception>
#include <map>

#include "app/command.h"
#include "core/error.h"
#include "core/file_util.h"

namespace doornav::app {

std::string Shipped(const std::string& relative) {
  if (const char* home = std::getenv("DOORNAV_HOME")) return std::string(home) + "/" + relative;
  if (std::filesystem::exists(relative)) return relative;
  return std::string(DOORNAV_SOURCE_DIR) + "/" + relative;
}

void WriteJsonReport(const std::string& path, const nlohmann::json& report) {
  if (path.empty()) return;
  WriteFileAtomic(path, report.dump(2) + "\n");
}

}  // namespace doornav::app

int main(int argc, char** argv) {
  using namespace doornav::app;
  CLI::App app{"doornav: door-aware indoor navigation (mapping, localization, planning)"};
  app.require_subcommand(1);
  app.fallthrough();  // --log-level may follow the subcommand too
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  Runner run;
  AddSimulateCommand(&app, &run);
  AddRenderCommand(&app, &run);
  AddMapCommand(&app, &run);
  AddLocalizeCommand(&app, &run);
  AddPlanCommand(&app, &run);
  AddNavigateCommand(&app, &run);
  AddExperimentCommand(&app, &run);
  AddServeCommand(&app, &run);
  AddCheckCommand(&app, &run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // Help and version are successes; every other parse error is bad input.
    return code == 0 ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  try {
    return run ? run() : 1;
  } catch (const doornav::InputError& e) {
    std::fprintf(stderr, "doornav: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "doornav: error: %s\n", e.what());
    return 1;
  }
}
