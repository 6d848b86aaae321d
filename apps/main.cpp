// gantryplan: obstacle-aware hierarchical task planning for gantry nailing robots.
#include <CLI/CLI.hpp>

#include "CliSupport.h"
#include "gantryplan/pipeline/DataPaths.h"

int main(int argc, char** argv) {
    CLI::App app{"gantryplan: sequencing and planning for gantry robots doing nailing work (SDVRP)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "gantryplan " + gantryplan::gantryplanVersion());
    int exitCode = 0;
    gantryplan::cli::addGenerateCommand(app, exitCode);
    gantryplan::cli::addSolveCommand(app, exitCode);
    gantryplan::cli::addPlanCommand(app, exitCode);
    gantryplan::cli::addBenchCommand(app, exitCode);
    gantryplan::cli::addTrainCommand(app, exitCode);
    gantryplan::cli::addWorkcellCommands(app, exitCode);
    gantryplan::cli::addCompareCommand(app, exitCode);
    gantryplan::cli::addReportCommand(app, exitCode);
    gantryplan::cli::addStateCommand(app, exitCode);
    gantryplan::cli::addReplanCommand(app, exitCode);
    gantryplan::cli::addSimulateCommand(app, exitCode);
    gantryplan::cli::addInspectCommand(app, exitCode);
    return gantryplan::cli::runCommandLine(app, argc, argv, exitCode);
}
