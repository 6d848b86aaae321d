#include "highlevel/SolutionJson.h"

#include "core/AtomicFile.h"
#include "highlevel/CostEvaluator.h"
#include "core/JsonView.h"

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
            const int task = static_cast<int>(v.integer("task"));
            if (v.has("pass_through") && v.at("pass_through").boolean()) tour.visits.push_back(Visit::passingThrough(task));
            else tour.visits.push_back(Visit::delivery(task, static_cast<int>(v.integer("nails"))));
        }
        solution.tours.push_back(std::move(tour));
    }
    return solution;
}

Solution readSolutionFile(const std::filesystem::path& path) {
    return solutionFromJson(parseJsonText(readTextFile(path), path.string()), path.string());
}

void writeSolutionFile(const std::filesystem::path& path, const Instance& instance, const SolveResult& result) {
    writeFileAtomically(path, solutionToJson(instance, result).dump(1) + "\n");
}

}  // namespace gantryplan
