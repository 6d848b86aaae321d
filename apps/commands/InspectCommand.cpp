// `gantryplan inspect`: what gantryplan reads of a plant's element file (WUP), printed and drawn
// (pipeline/ElementInspection.h, docs/elements.md).
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementInspection.h"

namespace gantryplan::cli {

void addInspectCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string element, machine, out = "inspect-out";
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "inspect", "read a CAD element (WUP file) and show what was read: members, layers, nail lines, zones; element.svg, element.json");
    cmd->add_option("element", a->element, "the element's WUP file")->required();
    addMachineOption(*cmd, a->machine);
    cmd->add_option("--out", a->out, "output folder for element.svg and element.json ('' = write nothing)")->capture_default_str();
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            const InspectedElement inspected = inspectElementFile(a->element, machineOption(a->machine));
            std::cout << elementSummary(inspected);
            if (!a->out.empty()) {
                writeElementFiles(inspected, a->out);
                std::cout << "wrote " << a->out << "/{element.svg, element.json}\n";
            }
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
