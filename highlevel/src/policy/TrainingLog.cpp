#include "TrainingLog.h"

#include <cmath>
#include <sstream>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Csv.h"
#include "gantryplan/core/Error.h"

namespace gantryplan::policy {

std::ofstream openTrainingLog(const std::filesystem::path& path, long long startStep) {
    std::string kept = std::string(kTrainingLogHeader) + "\n";
    std::error_code ec;
    if (startStep > 0 && std::filesystem::exists(path, ec)) {
        const CsvTable log = CsvTable::read(path);
        std::ostringstream header;
        for (size_t c = 0; c < log.header().size(); ++c) header << (c ? "," : "") << log.header()[c];
        if (header.str() != kTrainingLogHeader)
            throw InputError(path.string() + ": not a training log (header '" + header.str() + "'); move it away to resume");
        const size_t stepColumn = log.requireColumn("step");
        for (size_t r = 0; r < log.rows(); ++r) {
            const double step = log.number(r, stepColumn);
            if (!(step >= 0 && step == std::floor(step)))
                throw InputError(path.string() + ": line " + std::to_string(log.lineOf(r)) + ", column 'step': not a step number");
            if (step > static_cast<double>(startStep)) continue;
            for (size_t c = 0; c < log.row(r).size(); ++c) kept += (c ? "," : "") + log.cell(r, c);
            kept += "\n";
        }
    }
    writeFileAtomically(path, kept);
    std::ofstream out(path, std::ios::app);
    if (!out) throw IoError(path.string() + ": cannot append to the training log");
    return out;
}

}  // namespace gantryplan::policy
