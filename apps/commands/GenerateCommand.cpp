#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FrameElement.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/formats/WupWriter.h"
#include "gantryplan/highlevel/InstanceJson.h"

namespace gantryplan::cli {

void addGenerateCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        FrameOptions frame;
        int count = 100;
        std::string out;
        bool wup = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "generate", "write frame instances as JSON files: the paper's §4.1 floor frame by default, floor cassettes, wall panels, several frames on a table");
    args->generator.addTo(*cmd);
    args->frame.addTo(*cmd);
    cmd->add_option("--count", args->count, "number of instances")->capture_default_str()->check(integerIn(1, 100000));
    cmd->add_option("--out", args->out, "output folder (created if missing)")->required();
    cmd->add_flag("--wup", args->wup, "also write each frame as a CAD element, NAME.wup: members, a sheathing layer, nail lines");
    cmd->callback([args, &exitCode] {
        exitCode = runGuarded([&] {
            if (args->count <= 0) throw InputError("--count must be positive");
            const SizedFrameRules sized = args->frame.rules(args->generator);
            const FrameGenerator generator(sized.rules);
            const std::filesystem::path out(args->out);
            int tasksMin = 1 << 30, tasksMax = 0;
            for (int i = 0; i < args->count; ++i) {
                const Instance inst = generator.instance(args->generator.seed, i);
                writeInstanceFile(out / (inst.name() + ".json"), inst);
                if (args->wup) writeWupFile(out / (inst.name() + ".wup"), elementFromFrame(generator.frame(args->generator.seed, i), inst.name()));
                tasksMin = std::min(tasksMin, inst.numTasks()), tasksMax = std::max(tasksMax, inst.numTasks());
            }
            std::cout << "wrote " << args->count << " " << toString(sized.rules.kind) << " instances (seed "
                      << args->generator.seed << ", Q " << args->generator.capacity << ", " << tasksMin
                      << (tasksMin == tasksMax ? "" : ".." + std::to_string(tasksMax)) << " tasks" << (args->wup ? ", with .wup elements" : "")
                      << ") to " << out.string() << "\n";
            if (args->frame.tasks)
                std::cout << "--tasks " << args->frame.tasks << ": " << sized.description << " (mean " << sized.meanTasks
                          << " tasks over the calibration draws)\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
