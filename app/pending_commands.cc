// Subcommands whose modules have not landed yet. Each moves to its own file
// when its module is built.

#include "app/command.h"

namespace doornav::app {

void AddExperimentCommand(CLI::App* app, Runner* run) {
  AddPendingCommand(app, run, "experiment", "Rerun the paper's experiments", "issue 10");
}

}  // namespace doornav::app
