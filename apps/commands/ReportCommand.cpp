// `gantryplan report`: pictures of what other commands logged; for now a training run's curve.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/pipeline/TrainingCurve.h"

namespace gantryplan::cli {

void addReportCommand(CLI::App& app, int& exitCode) {
    struct Args {
        std::string log, out = "training-curve.svg", title;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("report", "draw a training log (PREFIX.log.csv of `train`) as an SVG curve");
    cmd->add_option("--log", a->log, "training log, e.g. models/paper-q100.log.csv")->required();
    cmd->add_option("--out", a->out, "SVG file to write")->capture_default_str();
    cmd->add_option("--title", a->title, "picture title (default: the log's file name)");
    cmd->callback([a, &exitCode] {
        exitCode = runGuarded([&] {
            const TrainingLog log = readTrainingLog(a->log);
            const std::string title = a->title.empty() ? "training log " + std::filesystem::path(a->log).filename().string() : a->title;
            writeFileAtomically(a->out, trainingCurveSvg(log, title));
            const TrainingLogRow& last = log.rows.back();
            std::cout << std::fixed << std::setprecision(4) << log.file << ": " << log.rows.size() << " evaluations, steps "
                      << log.rows.front().step << ".." << last.step << "; last train cost " << last.trainCost << " m";
            if (!std::isnan(last.validationGap)) std::cout << std::setprecision(2) << ", validation gap " << 100 * last.validationGap << " %";
            std::cout << "\nwrote " << a->out << "\n";
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
