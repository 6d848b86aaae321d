#include "gantryplan/pipeline/BenchBatch.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/Error.h"
#include "gantryplan/pipeline/Solvers.h"

namespace gantryplan {

std::vector<BenchEntry> benchEntries(const std::vector<std::string>& names, const SolverRegistry& registry) {
    std::vector<BenchEntry> out;
    for (const std::string& n : names) out.push_back({n, std::shared_ptr<const Solver>(registry.create(n))});
    return out;
}

SummaryTables summaryTables(const std::vector<BenchEntry>& entries, const std::map<std::string, SolverSummary>& summary,
                            bool withMaxTime, bool seconds) {
    std::ostringstream md, csv;
    md << "| solver | " << (seconds ? "moves (s)" : "distance (m)") << " | gap to optimum | equal to optimum | proven optimal | mean time (s) |"
       << (withMaxTime ? " max time (s) |" : "") << "\n| --- | --- | --- | --- | --- | --- |" << (withMaxTime ? " --- |" : "") << "\n";
    csv << "solver," << (seconds ? "mean_moves_s" : "mean_distance_m") << ",mean_gap,equal_to_optimum,proven_optimal,mean_time_s," << (withMaxTime ? "max_time_s," : "")
        << "instances\n";
    for (const BenchEntry& e : entries) {
        const SolverSummary& s = summary.at(e.label);
        md << std::fixed << "| " << e.label << " | " << std::setprecision(4) << s.distance << " | " << std::setprecision(3)
           << 100 * s.gap << " % | " << s.equalToOptimum << "/" << s.count << " | " << s.optimal << "/" << s.count << " | "
           << std::setprecision(4) << s.time << " |";
        if (withMaxTime) md << " " << s.maxTime << " |";
        md << "\n";
        csv << std::setprecision(6) << e.label << "," << s.distance << "," << s.gap << "," << s.equalToOptimum << "," << s.optimal
            << "," << s.time << ",";
        if (withMaxTime) csv << s.maxTime << ",";
        csv << s.count << "\n";
    }
    return {md.str(), csv.str()};
}

std::map<std::string, SolverSummary> runBatch(const std::vector<Instance>& batch, const std::vector<BenchEntry>& entries,
                                              double timeLimit, const std::function<void(int, int)>& progress, bool batched) {
    std::map<std::string, SolverSummary> summary;
    const int total = static_cast<int>(batch.size() * entries.size());
    int done = 0;
    SolveOptions options;
    options.timeLimitSeconds = timeLimit;
    options.seed = 1;
    for (const BenchEntry& e : entries) {
        SolverSummary& s = summary[e.label];
        std::vector<SolveResult> results;
        if (batched && e.solver->solvesInBatches()) results = solveValidatedBatch(*e.solver, batch, options);
        for (size_t i = 0; i < batch.size(); ++i) {
            const Instance& inst = batch[i];
            const SolveResult r = results.empty() ? solveValidated(*e.solver, inst, options) : std::move(results[i]);
            if (r.stats.status == SolveStatus::NoSolution) throw InfeasibleError(e.label + " found no solution for " + inst.name());
            s.costs.push_back(r.cost);
            s.distance += r.cost;
            s.time += r.stats.seconds;
            s.maxTime = std::max(s.maxTime, r.stats.seconds);
            s.optimal += r.stats.status == SolveStatus::Optimal;
            ++s.count;
            ++done;
            if (progress) progress(done, total);
        }
    }
    const auto exact = summary.find("exact");
    for (auto& [name, s] : summary) {
        if (exact != summary.end())
            for (size_t i = 0; i < batch.size(); ++i) {
                const double opt = exact->second.costs[i], c = s.costs[i];
                s.gap += (c - opt) / opt;
                s.equalToOptimum += c <= opt * (1 + 1e-9);
            }
        s.distance /= s.count;
        s.time /= s.count;
        s.gap /= s.count;
    }
    return summary;
}

}  // namespace gantryplan
