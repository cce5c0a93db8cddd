#ifndef DOORNAV_APP_COMMAND_H_
#define DOORNAV_APP_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace doornav::app {

// Each subcommand registers itself on the top-level app and, when it is the
// one chosen, sets `run` to the work to do after parsing. `run` returns the
// exit code; InputError thrown from it becomes exit code 2.
using Runner = std::function<int()>;

void AddSimulateCommand(CLI::App* app, Runner* run);
void AddRenderCommand(CLI::App* app, Runner* run);
void AddMapCommand(CLI::App* app, Runner* run);
void AddLocalizeCommand(CLI::App* app, Runner* run);
void AddPlanCommand(CLI::App* app, Runner* run);
void AddNavigateCommand(CLI::App* app, Runner* run);
void AddExperimentCommand(CLI::App* app, Runner* run);
void AddServeCommand(CLI::App* app, Runner* run);
void AddCheckCommand(CLI::App* app, Runner* run);

inline bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A file the repository ships (maps/, web/): under $DOORNAV_HOME when set,
// else relative to the working directory when it is there, else in the
// source tree the binary was built from.
std::string Shipped(const std::string& relative);

// Writes a report atomically to `path` (no-op for an empty path).
void WriteJsonReport(const std::string& path, const nlohmann::json& report);

}  // namespace doornav::app

#endif  // DOORNAV_APP_COMMAND_H_
