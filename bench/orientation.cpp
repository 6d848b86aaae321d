// How the policy's plans depend on a region's orientation (docs/experiments/policy-decoding.md, "Orientation"):
// every region of the cut of floor, wall and multi frames of 50, 100 and 200 tasks (SizeSweep.h)
// decoded greedily, whole, by MODEL under each of the 8 symmetries of its coordinates (bit 1: x
// mirrored, 2: y mirrored, 4: x and y swapped), each as an instance of its own read as given.
//   orientation MODEL.pt COUNT SEED open|cluttered > regions.csv
// One CSV row per region: cell, frame, region, tasks, task extents w and h, the storage's offset
// from the tasks' centre (dx, dy), and the eight costs c0..c7 in metres.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "gantryplan/highlevel/Regions.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/SizeSweep.h"

using namespace gantryplan;

int main(int argc, char** argv) {
    if (argc != 5 || (std::string(argv[4]) != "open" && std::string(argv[4]) != "cluttered")) {
        std::fprintf(stderr, "usage: %s MODEL.pt COUNT SEED open|cluttered\n", argv[0]);
        return 2;
    }
    const std::string model = argv[1];
    const int count = std::atoi(argv[2]);
    const std::uint64_t seed = std::strtoull(argv[3], nullptr, 10);
    const bool cluttered = std::string(argv[4]) == "cluttered";
    DecodeOptions one;
    one.turnRowsAlongX = false;  // every symmetry as given
    const PolicySolver solver("policy", model, one);
    const std::vector<WorkcellFamily> families = clutteredSweepFamilies();
    std::printf("cell,frame,region,tasks,w,h,dx,dy,c0,c1,c2,c3,c4,c5,c6,c7\n");
    for (const int tasks : {50, 100, 200})
        for (const FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi}) {
            SweepCell cell;
            cell.tasks = tasks;
            cell.kind = kind;
            cell.cluttered = cluttered;
            const std::vector<Instance> frames = sweepInstances(cell, seed, count, families);
            for (size_t f = 0; f < frames.size(); ++f) {
                const auto cut = cutRegions(frames[f], std::max(1, frames[f].minimumTours()));
                for (size_t r = 0; r < cut.size(); ++r) {
                    const Instance region = regionInstance(frames[f], cut[r], static_cast<int>(r));
                    const auto& p = region.coordinates();
                    double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;
                    for (size_t i = 1; i < p.size(); ++i)
                        minX = std::min(minX, p[i].x), maxX = std::max(maxX, p[i].x), minY = std::min(minY, p[i].y), maxY = std::max(maxY, p[i].y);
                    const double w = maxX - minX, h = maxY - minY;
                    const double dx = p[0].x - (minX + maxX) / 2, dy = p[0].y - (minY + maxY) / 2;
                    std::vector<std::vector<double>> matrix(static_cast<size_t>(region.numNodes()));
                    for (int i = 0; i < region.numNodes(); ++i)
                        for (int j = 0; j < region.numNodes(); ++j) matrix[static_cast<size_t>(i)].push_back(region.cost(i, j));
                    std::vector<int> demands;
                    for (int i = 1; i <= region.numTasks(); ++i) demands.push_back(region.demand(i));
                    std::printf("%s,%zu,%zu,%d,%.4f,%.4f,%.4f,%.4f", cell.label().c_str(), f, r, region.numTasks(), w, h, dx, dy);
                    for (int a = 0; a < 8; ++a) {
                        std::vector<Point3> q = p;
                        for (Point3& v : q) {
                            if (a & 1) v.x = -v.x;
                            if (a & 2) v.y = -v.y;
                            if (a & 4) std::swap(v.x, v.y);
                        }
                        const Instance t = Instance::fromMatrix(region.name(), matrix, demands, region.capacity(), q, region.dimensions());
                        std::printf(",%.5f", solver.solve(t, {}).cost);
                    }
                    std::printf("\n");
                }
            }
        }
}
