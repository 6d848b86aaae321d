// `gantryplan workcells` (generate random workcells) and `gantryplan costs` (build a path-cost matrix).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "costmap/CostMatrixCache.h"
#include "environments/WorkcellGenerator.h"
#include "environments/WorkcellMap.h"
#include "lowlevel/ToolCollisionChecker.h"
#include "highlevel/InputError.h"
#include "highlevel/InstanceJson.h"

namespace gantryplan::cli {

namespace {
// The open workcell of (seed, index) moved into a window of a real map: the frame keeps its
// place relative to the window, and every task or storage point where the tool would collide
// at travel height moves to the nearest free point (rings of 5 cm).
Workcell placeInMap(const WorkcellGenerator& generator, FrameKind kind, std::uint64_t seed, int index, const std::string& mapFile,
                    const std::vector<double>& window) {
    Workcell w = generator.generate(WorkcellFamily::Open, seed, index);
    const double sx = (window[2] - window[0]) / w.workspaceMax.x, sy = (window[3] - window[1]) / w.workspaceMax.y;
    if (sx <= 0 || sy <= 0) throw InputError("--map-window must have x1 > x0 and y1 > y0");
    const double scale = std::min({sx, sy, 1.0});
    const double ox = window[0] + 0.5 * ((window[2] - window[0]) - scale * w.workspaceMax.x);
    const double oy = window[1] + 0.5 * ((window[3] - window[1]) - scale * w.workspaceMax.y);
    auto move = [&](Point3 p) { return Point3{ox + scale * p.x, oy + scale * p.y, p.z}; };
    w.name = "map-" + std::filesystem::path(mapFile).stem().string() + "-" + WorkcellGenerator::name(WorkcellFamily::Open, kind, seed, index).substr(5);
    w.family = "map";
    w.storage = move(w.storage);
    for (WorkcellTask& t : w.tasks) t.position = move(t.position);
    w.workspaceMin = Point3{window[0], window[1], 0.1};
    w.workspaceMax = Point3{window[2], window[3], 2.2};
    w.travelHeight = 0.9;
    w.octomapFile = std::filesystem::absolute(mapFile);
    // Placed with a margin above the planners' (their RRT* trees grow the tool by 3.75 cm).
    const ToolCollisionChecker checker(buildOccupancyMap(w), w, 0.05);
    auto freeAt = [&](double x, double y) { return checker.isFree(Point3{x, y, w.travelHeight}); };
    // Free points reachable from the storage at travel height (flood fill on a 5 cm grid).
    const double step = 0.05;
    const int nx = static_cast<int>((window[2] - window[0]) / step), ny = static_cast<int>((window[3] - window[1]) / step);
    auto centre = [&](int i, int j) { return Point3{window[0] + (i + 0.5) * step, window[1] + (j + 0.5) * step, 0.0}; };
    auto nearestCell = [&](const Point3& p, const std::vector<char>& allowed) {
        int best = -1;
        double bestDistance = 1e300;
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) {
                if (!allowed[static_cast<size_t>(i) * ny + j]) continue;
                const Point3 c = centre(i, j);
                const double d = std::hypot(c.x - p.x, c.y - p.y);
                if (d < bestDistance) bestDistance = d, best = i * ny + j;
            }
        return best;
    };
    std::vector<char> free(static_cast<size_t>(nx) * ny), reachable(free.size(), 0);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) free[static_cast<size_t>(i) * ny + j] = freeAt(centre(i, j).x, centre(i, j).y);
    const int start = nearestCell(w.storage, free);
    if (start < 0) throw InputError(mapFile + ": the map window has no free point at travel height");
    std::vector<int> open{start};
    reachable[start] = 1;
    while (!open.empty()) {
        const int c = open.back();
        open.pop_back();
        const int i = c / ny, j = c % ny;
        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
            const size_t k = static_cast<size_t>(a) * ny + b;
            if (free[k] && !reachable[k]) reachable[k] = 1, open.push_back(static_cast<int>(k));
        }
    }
    auto nudge = [&](Point3& p) {
        const size_t here = static_cast<size_t>(std::clamp(static_cast<int>((p.x - window[0]) / step), 0, nx - 1)) * ny +
                            std::clamp(static_cast<int>((p.y - window[1]) / step), 0, ny - 1);
        if (reachable[here] && freeAt(p.x, p.y)) return;
        const Point3 c = centre(nearestCell(p, reachable) / ny, nearestCell(p, reachable) % ny);
        p = Point3{c.x, c.y, p.z};
    };
    nudge(w.storage);
    for (WorkcellTask& t : w.tasks) nudge(t.position);
    // One work height for the frame: the lowest (from the generator's connection height up, in
    // 5 cm steps) where the tool descends freely from travel height at the storage and every task.
    auto descendsFreely = [&](double z) {
        auto ok = [&](const Point3& p) {
            return checker.isSegmentFree(Point3{p.x, p.y, w.travelHeight}, Point3{p.x, p.y, z}, 0.5 * checker.mapResolution());
        };
        if (!ok(w.storage)) return false;
        for (const WorkcellTask& t : w.tasks)
            if (!ok(t.position)) return false;
        return true;
    };
    double z = w.storage.z;
    while (z < w.travelHeight && !descendsFreely(z)) z += 0.05;
    z = std::min(std::round(z * 100) / 100, w.travelHeight);
    w.storage.z = z;
    for (WorkcellTask& t : w.tasks) t.position.z = z;
    return w;
}
}  // namespace

void addWorkcellCommands(CLI::App& app, int& exitCode) {
    struct GenArgs {
        GeneratorOptions generator;
        FrameOptions frame;
        std::string family = "mixed", out, map;
        std::vector<double> window;
        int count = 10;
    };
    auto g = std::make_shared<GenArgs>();
    CLI::App* gen = app.add_subcommand("workcells", "write random cluttered workcells (" + workcellFamilyNames(", ") + ") around frames of any kind and size");
    g->generator.addTo(*gen);
    g->frame.addTo(*gen);
    gen->add_option("--family", g->family, workcellFamilyNames(" | "))->capture_default_str();
    gen->add_option("--count", g->count, "number of workcells")->capture_default_str();
    gen->add_option("--out", g->out, "output folder")->required();
    gen->add_option("--map", g->map, "place the frames in the free space of this OctoMap (.bt/.ot) instead of adding primitives");
    gen->add_option("--map-window", g->window, "x0 y0 x1 y1: the workspace inside the map, m")->expected(4);
    gen->callback([g, &exitCode] {
        exitCode = runGuarded([&] {
            if (g->count <= 0) throw InputError("--count must be positive");
            WorkcellRules rules;
            rules.frame = g->frame.rules(g->generator).rules;
            const WorkcellGenerator generator(rules);
            if (!g->map.empty()) {
                if (g->window.size() != 4) throw InputError("--map needs --map-window x0 y0 x1 y1");
                for (int i = 0; i < g->count; ++i) {
                    const Workcell w = placeInMap(generator, rules.frame.kind, g->generator.seed, i, g->map, g->window);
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
        std::string workcell, builder = "rrtstar", compare, out, cache;
        int threads = 2;
        std::uint64_t seed = 1;
        PlannerSettings planner;
    };
    auto c = std::make_shared<CostArgs>();
    CLI::App* costs = app.add_subcommand("costs", "build the travel-cost matrix of a workcell and report it");
    costs->add_option("--workcell", c->workcell, "workcell JSON file")->required();
    costs->add_option("--costs", c->builder, "euclidean | rrtstar | oracle")->capture_default_str();
    costs->add_option("--compare", c->compare, "second builder to compare against (e.g. oracle)");
    costs->add_option("--out", c->out, "write the SDVRP instance with this matrix (JSON)");
    costs->add_option("--cache", c->cache, "cache folder (empty: no cache)");
    costs->add_option("--threads", c->threads, "planner threads")->capture_default_str();
    costs->add_option("--seed", c->seed, "planner seed")->capture_default_str();
    costs->add_option("--rrt-iterations", c->planner.iterations, "RRT* iterations for a first solution")->capture_default_str();
    costs->add_option("--rrt-after", c->planner.iterationsAfterSolution, "RRT* iterations after the first solution")
        ->capture_default_str();
    costs->add_option("--rrt-range", c->planner.range, "RRT* steering distance, m (0: 15 % of the diagonal)")->capture_default_str();
    costs->add_option("--rrt-corner-bias", c->planner.cornerBias, "share of RRT* samples at the obstacles' convex corners")
        ->check(CLI::Range(0.0, 0.95))
        ->capture_default_str();
    costs->callback([c, &exitCode] {
        exitCode = runGuarded([&] {
            const Workcell w = readWorkcellFile(c->workcell);
            CostMapOptions o;
            o.threads = c->threads;
            o.seed = c->seed;
            o.planner = c->planner;
            o.progress = [](int done, int total) { printProgress("pairs", done, total); };
            const auto builder = makeCostMatrixBuilder(c->builder);
            const PathCostMatrix m = buildCached(*builder, w, o, c->cache);
            const Instance euclid = w.euclideanInstance();
            int blocked = 0;
            double ratio = 0;
            for (int i = 0; i < m.nodes(); ++i)
                for (int j = i + 1; j < m.nodes(); ++j)
                    if (m.cost[i][j] > euclid.cost(i, j) * (1 + 1e-9)) ++blocked, ratio += m.cost[i][j] / euclid.cost(i, j);
            const int pairs = m.nodes() * (m.nodes() - 1) / 2;
            std::cout << std::fixed << std::setprecision(3) << w.name << " [" << m.builder << "]: " << pairs << " pairs, "
                      << blocked << " longer than straight (" << 100.0 * blocked / pairs << " %), mean path/Euclidean of those "
                      << (blocked ? ratio / blocked : 1.0) << ", built in " << m.seconds << " s"
                      << (m.fromCache ? " (cache)" : "") << "\n";
            if (!c->compare.empty()) {
                const PathCostMatrix ref = makeCostMatrixBuilder(c->compare)->build(w, o);
                double sum = 0, worst = 0;
                int wi = 0, wj = 0;
                for (int i = 0; i < m.nodes(); ++i)
                    for (int j = i + 1; j < m.nodes(); ++j) {
                        const double d = (m.cost[i][j] - ref.cost[i][j]) / ref.cost[i][j];
                        sum += d;
                        if (std::fabs(d) > worst) worst = std::fabs(d), wi = i, wj = j;
                    }
                std::cout << "worst pair " << wi << "-" << wj << ": " << m.cost[wi][wj] << " m vs " << ref.cost[wi][wj] << " m\n";
                std::cout << "vs " << c->compare << ": mean " << 100 * sum / pairs << " %, max |diff| " << 100 * worst
                          << " % (" << ref.seconds << " s)\n";
            }
            if (!c->out.empty()) writeInstanceFile(c->out, m.instance(w));
            return 0;
        });
    });
}

}  // namespace gantryplan::cli
