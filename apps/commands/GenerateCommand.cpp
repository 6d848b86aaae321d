#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "core/Error.h"
#include "highlevel/InstanceJson.h"

namespace gantryplan::cli {

void addGenerateCommand(CLI::App& app, int& exitCode) {
    struct Args {
        GeneratorOptions generator;
        int count = 100;
        std::string out;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("generate", "write paper §4.1 floor-frame instances as JSON files");
    args->generator.addTo(*cmd);
    cmd->add_option("--count", args->count, "number of instances")->capture_default_str();
    cmd->add_option("--out", args->out, "output folder (created if missing)")->required();
    cmd->callback([args, &exitCode] {
        exitCode = runGuarded([&] {
            if (args->count <= 0) throw InputError("--count must be positive");
            const FloorFrameGenerator generator(args->generator.rules());
            const std::filesystem::path out(args->out);
            for (int i = 0; i < args->count; ++i) {
                const Instance inst = generator.instance(args->generator.seed, i);
                writeInstanceFile(out / (inst.name() + ".json"), inst);
            }
            std::cout << "wrote " << args->count << " instances (seed " << args->generator.seed << ", Q "
                      << args->generator.capacity << ") to " << out.string() << "\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
