#include "gantryplan/highlevel/SolutionJson.h"

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Validator.h"

namespace gantryplan {

nlohmann::json solutionToJson(const Instance& instance, const SolveResult& result) {
    nlohmann::json doc;
    doc["schema"] = kSolutionSchema;
    doc["version"] = kSolutionSchemaVersion;
    doc["instance"] = instance.name();
    doc["solver"] = result.stats.solver;
    doc["status"] = toString(result.stats.status);
    doc["distance_m"] = result.cost;
    doc["time_s"] = result.stats.seconds;
    doc["lower_bound_m"] = result.stats.lowerBound ? nlohmann::json(*result.stats.lowerBound) : nlohmann::json();
    doc["hit_time_limit"] = result.stats.hitTimeLimit;
    nlohmann::json tours = nlohmann::json::array();
    for (size_t k = 0; k < result.solution.tours.size(); ++k) {
        const Tour& tour = result.solution.tours[k];
        nlohmann::json visits = nlohmann::json::array();
        for (const Visit& v : tour.visits) {
            if (v.passThrough) visits.push_back({{"task", v.task}, {"pass_through", true}});
            else visits.push_back({{"task", v.task}, {"nails", v.nails}});
        }
        nlohmann::json entry = {{"distance_m", tourCost(instance, result.solution, k)}, {"nails", tour.nailsLoaded()}, {"visits", visits}};
        if (k == 0 && instance.hasStart()) entry["from_start"] = true;
        tours.push_back(std::move(entry));
    }
    doc["tours"] = tours;
    return doc;
}

Solution solutionFromJson(const nlohmann::json& document, const std::string& file) {
    const JsonView root(document, file);
    root.requireSchema(kSolutionSchema, kSolutionSchemaVersion);
    Solution solution;
    const JsonView tours = root.at("tours");
    for (size_t k = 0; k < tours.size(); ++k) {
        const JsonView visits = tours.at(k).at("visits");
        Tour tour;
        for (size_t p = 0; p < visits.size(); ++p) {
            const JsonView v = visits.at(p);
            const long long task = v.integer("task");
            if (task < 1 || task > InstanceBounds::maxTasks)
                v.at("task").fail("must be a task id 1.." + std::to_string(InstanceBounds::maxTasks));
            if (v.has("pass_through") && v.at("pass_through").boolean()) {
                tour.visits.push_back(Visit::passingThrough(static_cast<int>(task)));
                continue;
            }
            const long long nails = v.integer("nails");
            if (nails < 0 || nails > InstanceBounds::maxCapacityNails)
                v.at("nails").fail("must be 0.." + std::to_string(InstanceBounds::maxCapacityNails) + " nails");
            tour.visits.push_back(Visit::delivery(static_cast<int>(task), static_cast<int>(nails)));
        }
        solution.tours.push_back(std::move(tour));
    }
    return solution;
}

Solution readSolutionFile(const std::filesystem::path& path) {
    return solutionFromJson(parseJsonText(readTextFile(path), path.string()), path.string());
}

Solution readWarmStartFile(const std::filesystem::path& path, const Instance& instance) {
    const std::string file = path.string();
    const nlohmann::json document = parseJsonText(readTextFile(path), file);
    const Solution solution = solutionFromJson(document, file);
    const JsonView root(document, file);
    if (const auto written = root.optionalString("instance"); written && *written != instance.name())
        root.at("instance").fail("is '" + *written + "': a solution of another instance cannot start '" + instance.name() + "'");
    const ValidationReport report = validateSolution(instance, solution);
    if (!report.valid())
        throw InputError(file + ": not a feasible solution of instance '" + instance.name() + "': " + report.errors.front() +
                         (report.errors.size() > 1 ? " (and " + std::to_string(report.errors.size() - 1) + " more)" : ""));
    return solution;
}

void writeSolutionFile(const std::filesystem::path& path, const Instance& instance, const SolveResult& result) {
    writeFileAtomically(path, solutionToJson(instance, result).dump(1) + "\n");
}

}  // namespace gantryplan
