// Two regions models on the same frames and the same references (docs/experiments/policy-decoding.md, "A
// wall-heavy regions model"): how a candidate decodes the regions of region decoding against the
// shipped one, without the noise of two processes' time-limited references.
//   region_models A.pt B.pt [instances per cell (4)] [seed (7)] [ls seconds (2)] [open|cluttered (open)]
//                 [B's cuts (1)] [decoders (3)] [B's models for further cuts (0 = all)]
//                 [B's multistart starts a region (12)]
// Floor, wall and multi frames of 30, 40, 50, 100 and 200 tasks (SizeSweep.h), open or cluttered
// (oracle path costs, the families of `bench sizes` in turn); every frame is
// cut (30 tasks and more, whatever the shipped rule) and its regions decoded by A, then by B: greedy, greedy under the 8
// symmetries, multistart under them (24 starts, 12 a region where a frame has several, as
// `policy-multistart`). Gaps to one ls run per frame, mean per cell.
// A or B may name several models joined by '+' (X.pt+Y.pt): each region keeps the shortest of
// their decodes, as the shipped solvers do with the shipped regions models. B's cuts: B cuts every
// frame that many ways (DecodeOptions::cuts; A one); decoders: 1 greedy only, 2 also greedy8, 3
// also multistart; B's models for further cuts: DecodeOptions::furtherCutModels of B; B's
// multistart starts a region: its DecodeOptions::regionMaxStarts.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gantryplan/highlevel/LocalSearchSolver.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/SizeSweep.h"

using namespace gantryplan;

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr,
                     "usage: %s A.pt B.pt [instances per cell] [seed] [ls seconds] [open|cluttered] [B's cuts] [decoders] [B's "
                     "models for further cuts] [B's starts a region]\n",
                     argv[0]);
        return 2;
    }
    const int count = argc > 3 ? std::atoi(argv[3]) : 4;
    const std::uint64_t seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 7;
    const double lsSeconds = argc > 5 ? std::atof(argv[5]) : 2.0;
    const std::string clutter = argc > 6 ? argv[6] : "open";
    if (clutter != "open" && clutter != "cluttered") {
        std::fprintf(stderr, "%s: the sixth argument must be open or cluttered, not '%s'\n", argv[0], clutter.c_str());
        return 2;
    }
    const int cutsOfB = argc > 7 ? std::atoi(argv[7]) : 1;
    const int decoders = argc > 8 ? std::atoi(argv[8]) : 3;  // greedy, greedy8, multistart
    const int furtherCutModelsOfB = argc > 9 ? std::atoi(argv[9]) : 0;
    const int regionStartsOfB = argc > 10 ? std::atoi(argv[10]) : 12;
    if (cutsOfB < 1 || decoders < 1 || decoders > 3 || furtherCutModelsOfB < 0 || regionStartsOfB < 1) {
        std::fprintf(stderr,
                     "%s: B's cuts must be at least 1, the decoders 1, 2 or 3, B's models for further cuts at least 0, B's "
                     "starts a region at least 1\n",
                     argv[0]);
        return 2;
    }
    const std::vector<WorkcellFamily> families = clutteredSweepFamilies();
    auto filesOf = [](std::string rest) {
        std::vector<std::filesystem::path> files;
        for (;;) {
            const size_t plus = rest.find('+');
            files.emplace_back(rest.substr(0, plus));
            if (plus == std::string::npos) return files;
            rest = rest.substr(plus + 1);
        }
    };
    std::unique_ptr<PolicySolver> solvers[2][3];
    for (int m = 0; m < 2; ++m) {
        const std::vector<std::filesystem::path> files = filesOf(argv[1 + m]);
        for (int d = 0; d < decoders; ++d) {
            DecodeOptions options;
            options.regionsFromTasks = 30;  // every frame of the cells in regions only
            options.padRegions = true;  // the same tours, faster; greedy and greedy8 only (multistart ignores it)
            if (d >= 1) options.augmentations = 8;
            if (d == 2) options.multiStart = true, options.maxStarts = 24, options.regionMaxStarts = 12;  // as policy-multistart
            if (m == 1) {
                options.cuts = cutsOfB, options.furtherCutModels = furtherCutModelsOfB;
                if (d == 2) options.regionMaxStarts = regionStartsOfB;
            }
            solvers[m][d] = std::make_unique<PolicySolver>("policy", defaultPolicyFile(), options, files);
        }
    }
    const char* decoderNames[3] = {"greedy", "greedy8", "multistart"};
    std::printf("| cell |");
    for (int d = 0; d < decoders; ++d) std::printf(" %s A | %s B |", decoderNames[d], decoderNames[d]);
    std::printf("\n| --- |");
    for (int d = 0; d < decoders; ++d) std::printf(" --- | --- |");
    std::printf("\n");
    double total[2][3] = {};
    int cells = 0;
    for (const int tasks : {30, 40, 50, 100, 200}) {
        for (const FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi}) {
            SweepCell cell;
            cell.tasks = tasks;
            cell.kind = kind;
            cell.cluttered = clutter == "cluttered";
            const std::vector<Instance> frames = sweepInstances(cell, seed, count, families);
            double gap[2][3] = {};
            for (const Instance& frame : frames) {
                SolveOptions options;
                options.timeLimitSeconds = lsSeconds;
                options.iterationLimit = 1LL << 60;  // the time decides
                const double reference = LocalSearchSolver().solve(frame, options).cost;
                for (int m = 0; m < 2; ++m)
                    for (int d = 0; d < decoders; ++d) gap[m][d] += (solvers[m][d]->solve(frame, options).cost / reference - 1) / count;
            }
            std::printf("| %s |", cell.label().c_str());
            for (int d = 0; d < decoders; ++d)
                for (int m = 0; m < 2; ++m) std::printf(" %.2f %% |", 100 * gap[m][d]), total[m][d] += gap[m][d];
            std::printf("\n");
            std::fflush(stdout);
            ++cells;
        }
    }
    std::printf("| mean |");
    for (int d = 0; d < decoders; ++d)
        for (int m = 0; m < 2; ++m) std::printf(" %.2f %% |", 100 * total[m][d] / cells);
    std::printf("\n");
}
