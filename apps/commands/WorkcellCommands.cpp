// `gantryplan workcells` (generate random workcells) and `gantryplan costs` (build a path-cost matrix).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/pipeline/MapPlacement.h"
#include "gantryplan/pipeline/Plan.h"

namespace gantryplan::cli {


void addWorkcellCommands(CLI::App& app, int& exitCode) {
    struct GenArgs {
        GeneratorOptions generator;
        FrameOptions frame;
        std::string family = "mixed", out, map, geometry = "exact";
        std::vector<double> window;
        int count = 10;
    };
    auto g = std::make_shared<GenArgs>();
    CLI::App* gen = app.add_subcommand("workcells", "write random cluttered workcells (" + workcellFamilyNames(", ") + ") around frames of any kind and size");
    g->generator.addTo(*gen);
    g->frame.addTo(*gen);
    gen->add_option("--family", g->family, workcellFamilyNames(" | "))->capture_default_str();
    gen->add_option("--count", g->count, "number of workcells")->capture_default_str()->check(integerIn(1, 100000));
    gen->add_option("--out", g->out, "output folder")->required();
    addGeometryOption(*gen, g->geometry);
    gen->add_option("--map", g->map, "place the frames in the free space of this OctoMap (.bt/.ot) instead of adding primitives");
    gen->add_option("--map-window", g->window, "x0 y0 x1 y1: the workspace inside the map, m")
        ->expected(4)
        ->check(numberIn(-WorkcellBounds::maxCoordinateMetres, WorkcellBounds::maxCoordinateMetres));
    gen->callback([g, &exitCode] {
        exitCode = runGuarded([&] {
            if (g->count <= 0) throw InputError("--count must be positive");
            WorkcellRules rules;
            rules.frame = g->frame.rules(g->generator).rules;
            rules.geometry = geometryOption(g->geometry);
            const WorkcellGenerator generator(rules);
            if (!g->map.empty()) {
                if (g->window.size() != 4) throw InputError("--map needs --map-window x0 y0 x1 y1");
                for (int i = 0; i < g->count; ++i) {
                    const Workcell w = placeFrameInMap(generator, rules.frame.kind, g->generator.seed, i, g->map, g->window);
                    writeWorkcellFile(std::filesystem::path(g->out) / (w.name + ".json"), w);
                }
            } else {
                const WorkcellFamily family = parseWorkcellFamily(g->family);
                for (int i = 0; i < g->count; ++i) {
                    const Workcell w = generator.generate(family, g->generator.seed, i);
                    writeWorkcellFile(std::filesystem::path(g->out) / (w.name + ".json"), w);
                }
            }
            std::cout << "wrote " << g->count << " " << (g->map.empty() ? g->family : std::string("map")) << " workcells to " << g->out << "\n";
            return 0;
        });
    });

    struct CostArgs {
        std::string workcell, builder = "rrtstar", compare, out, cache, machine;
        int threads = 2;
        std::uint64_t seed = 1;
        PlannerSettings planner;
        std::string objective = "distance", moves = "plane";
        double blendTolerance = 0;
        StitchSettings stitch;
    };
    auto c = std::make_shared<CostArgs>();
    CLI::App* costs = app.add_subcommand("costs", "build the travel-cost matrix of a workcell and report it");
    costs->add_option("--workcell", c->workcell, "workcell JSON file")->required();
    costs->add_option("--costs", c->builder, "euclidean | rrtstar | oracle")->capture_default_str();
    costs->add_option("--compare", c->compare, "second builder to compare against (e.g. oracle)");
    costs->add_option("--out", c->out, "write the SDVRP instance with this matrix (JSON)");
    costs->add_option("--cache", c->cache, "cache folder (empty: no cache)");
    costs->add_option("--threads", c->threads, "planner threads")->capture_default_str()->check(threadCount());
    costs->add_option("--seed", c->seed, "planner seed")->capture_default_str()->check(seedValue());
    costs->add_option("--rrt-iterations", c->planner.iterations, "RRT* iterations for a first solution")
        ->capture_default_str()
        ->check(integerIn(1, 10000000));
    costs->add_option("--rrt-after", c->planner.iterationsAfterSolution, "RRT* iterations after the first solution")
        ->capture_default_str()
        ->check(integerIn(0, 10000000));
    costs->add_option("--rrt-range", c->planner.range, "RRT* steering distance, m (0: 15 % of the diagonal)")
        ->capture_default_str()
        ->check(numberIn(0, 1e4));
    costs->add_option("--rrt-corner-bias", c->planner.cornerBias, "share of RRT* samples at the obstacles' convex corners")
        ->check(numberIn(0.0, 0.95))
        ->capture_default_str();
    addMotionOptions(*costs, c->objective, c->moves, c->blendTolerance);
    costs->add_option("--approach-standoff", c->stitch.approachStandoff, "height above the work where 3d moves start and end, m")
        ->capture_default_str()
        ->check(numberIn(0, 10));
    costs->add_option("--machine", c->machine, "machine file: its tool, magazine, travel height and axes replace the workcell's");
    costs->callback([c, &exitCode] {
        exitCode = runGuarded([&] {
            Workcell w = readWorkcellFile(c->workcell);
            StitchSettings stitch = c->stitch;
            if (!c->machine.empty()) {
                PlanSettings settings;
                settings.stitch = stitch;
                applyMachine(readMachineFile(c->machine), w, settings);
                settings.stitch.approachStandoff = c->stitch.approachStandoff;  // the option, as on plan
                stitch = settings.stitch;
            }
            CostMapOptions o;
            o.threads = c->threads;
            o.seed = c->seed;
            o.planner = c->planner;
            o.progress = progressPrinter("pairs");
            o.warn = printWarning;
            const auto builder = makeCostMatrixBuilder(c->builder);
            const PathCostMatrix m = buildCached(*builder, w, o, c->cache);
            const DetourSummary detours = detourSummary(m, w);
            std::cout << std::fixed << std::setprecision(3) << w.name << " [" << m.builder() << "]: " << detours.pairs << " pairs, "
                      << detours.blocked << " longer than straight (" << 100.0 * detours.blocked / detours.pairs
                      << " %), mean path/Euclidean of those " << detours.meanRatioBlocked << ", built in " << m.seconds << " s"
                      << (m.fromCache ? " (cache)" : "") << "\n";
            if (!c->compare.empty()) {
                const PathCostMatrix ref = makeCostMatrixBuilder(c->compare)->build(w, o);
                const MatrixDifference d = compareMatrices(m, ref);
                std::cout << "worst pair " << d.worstFrom << "-" << d.worstTo << ": " << m.cost(d.worstFrom, d.worstTo) << " m vs "
                          << ref.cost(d.worstFrom, d.worstTo) << " m\n";
                std::cout << "vs " << c->compare << ": mean " << 100 * d.mean << " %, max |diff| " << 100 * d.maxAbsolute << " % ("
                          << ref.seconds << " s)\n";
            }
            const MotionSettings motion = MotionSettings::fromNames(c->objective, c->moves, c->blendTolerance);
            if (motion.usesMoveTable()) {
                const auto table = buildMoveTable(w, buildOccupancyMap(w), m, motion, stitch, o);
                std::cout << "moves (" << motion.describe() << "): " << table->shapeSummary() << "; built in " << table->seconds
                          << " s\n";
                if (!c->out.empty()) writeInstanceFile(c->out, table->instance(w));
            } else if (!c->out.empty()) {
                writeInstanceFile(c->out, m.instance(w));
            }
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
