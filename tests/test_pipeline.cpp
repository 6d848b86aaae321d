// The pipeline library in-process: what `plan` and `compare` do, without starting the CLI.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <set>
#include <tuple>

#include "ExactCells.h"
#include "FrameHelpers.h"
#include "PlanFixture.h"
#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/pipeline/Compare.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/ExecutionState.h"
#include "gantryplan/pipeline/MapPlacement.h"
#include "gantryplan/pipeline/PlanFiles.h"
#include "gantryplan/pipeline/SizeSweep.h"
#include "gantryplan/pipeline/Solvers.h"
#include "gantryplan/pipeline/TrainingDistributions.h"

using namespace gantryplan;
namespace fs = std::filesystem;

namespace {
Workcell shipped(const std::string& name) { return readWorkcellFile(shippedScenario(name + "-s123-000.json")); }

PlanSettings oracleSettings(const std::string& solver) { return test::oraclePlanSettings(solver); }
}  // namespace

TEST(DataPaths, ShippedDataIsFoundBesideTheLibraryOrWhereTheEnvironmentSays) {
    EXPECT_TRUE(fs::exists(defaultScenarioFile())) << defaultScenarioFile();
    EXPECT_TRUE(fs::exists(defaultPolicyFile())) << defaultPolicyFile();
    EXPECT_EQ(defaultScenarioFile().filename(), "beams-s123-000.json");
    const fs::path dir = test::freshTempDir("datadir");
    ASSERT_EQ(setenv("GANTRYPLAN_DATA_DIR", dir.c_str(), 1), 0);
    EXPECT_EQ(shippedModel("x.pt"), dir / "models" / "x.pt");
    unsetenv("GANTRYPLAN_DATA_DIR");
    EXPECT_NE(shippedModel("x.pt").parent_path().parent_path(), dir);
}

TEST(DataPaths, TheFormatsDocumentNamesTheSchemaVersionsAndTheVersionTheCodeWrites) {
    // Each "## ... — `gantryplan.X`, version N" heading of docs/formats.md against the constant the
    // writer uses, and its example plan's gantryplan_version against this build's.
    const std::string doc = readTextFile(test::testDataDir().parent_path().parent_path() / "docs" / "formats.md");
    const std::vector<std::tuple<std::string, std::string, int>> expected{
        {"Instance", kInstanceSchema, kInstanceSchemaVersion},
        {"Solution", kSolutionSchema, kSolutionSchemaVersion},
        {"Plan", kPlanSchema, kPlanSchemaVersion},
        {"Element plan", kPlanSchema, kElementPlanSchemaVersion},
        {"Element state", kElementStateSchema, kElementStateSchemaVersion},
        {"Execution state", kExecutionStateSchema, kExecutionStateSchemaVersion},
    };
    for (const auto& [title, schema, version] : expected) {
        const std::string heading = "\n## " + title + " — `" + schema + "`, version " + std::to_string(version);
        EXPECT_NE(doc.find(heading), std::string::npos) << "docs/formats.md lacks: " << heading.substr(1);
    }
    EXPECT_NE(doc.find("\"gantryplan_version\": \"" + gantryplanVersion() + "\""), std::string::npos) << gantryplanVersion();
}

TEST(Plan, DefaultScenarioEndToEndIsValidAndMatchesItsSequence) {
    PlanSettings settings;
    settings.cache = "";
    const Plan plan = planWorkcell(readWorkcellFile(defaultScenarioFile()), settings);
    EXPECT_EQ(plan.workcell.name, "beams-s123-000");
    EXPECT_EQ(plan.matrix.builder(), "rrtstar");
    EXPECT_GT(plan.matrix.detourPairs(), 0);
    EXPECT_TRUE(validateSolution(plan.instance, plan.result.solution).valid());
    // The shortest cycle by default: 3D moves on the time objective, the sequence's seconds those
    // of the trajectory's moves.
    ASSERT_TRUE(plan.moves);
    EXPECT_EQ(plan.settings.motion.objective, Objective::Time);
    EXPECT_NEAR(plan.trajectory.secondsOf(SegmentKind::Travel), solutionCost(plan.instance, plan.result.solution),
                1e-6 * plan.result.cost);
    EXPECT_TRUE(plan.check.valid) << plan.check.problem;
    EXPECT_LE(plan.check.maxVelocityRatio, 1.0 + 1e-9);
    EXPECT_EQ(plan.model, defaultPathAwarePolicyFile());
    const fs::path out = test::freshTempDir("plan") / "plan-out";
    PlanFileOptions files;
    files.scenarioFile = defaultScenarioFile();
    writePlanFiles(plan, out, files);
    for (const char* f : {"plan.json", "trajectory.csv", "trajectory.json", "program.gcode", "plan.svg", "plan.html"})
        EXPECT_FALSE(readTextFile(out / f).empty()) << f;
    const nlohmann::json j = nlohmann::json::parse(readTextFile(out / "plan.json"));
    EXPECT_EQ(j.at("schema"), "gantryplan.plan");
    EXPECT_EQ(j.at("scenario").at("name"), "beams-s123-000");
    EXPECT_NEAR(j.at("trajectory").at("travel_m").get<double>(), plan.trajectory.travelLength(), 1e-9);
    EXPECT_EQ(j.at("settings").at("clearance_m").get<double>(), PlanSettings::kDefaultClearance);
    EXPECT_NE(readTextFile(out / "plan.svg").find("</svg>"), std::string::npos);
}

TEST(Plan, PolishNeverTravelsMoreAndBadSettingsNameTheSetting) {
    const Workcell w = shipped("stacks");
    const Plan nn = planWorkcell(w, oracleSettings("nn"));
    PlanSettings polish = oracleSettings("nn");
    polish.polishSeconds = 1;
    const Plan polished = planWorkcell(w, polish);
    EXPECT_LT(polished.result.cost, nn.result.cost - 0.01);
    EXPECT_EQ(polished.solverLabel, "nn+ls");
    EXPECT_TRUE(polished.model.empty());  // nn reads no policy

    auto expectInput = [&](PlanSettings s, const std::string& words) {
        try {
            planWorkcell(w, s);
            FAIL() << "expected an InputError mentioning " << words;
        } catch (const Error& e) {
            EXPECT_EQ(e.category(), ErrorCategory::Input) << e.what();
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    PlanSettings slow = oracleSettings("nn");
    slow.stitch.limits.maxVelocity.y = 0;
    expectInput(slow, "velocity");
    expectInput(oracleSettings("nope"), "unknown solver 'nope'");
    PlanSettings builder = oracleSettings("nn");
    builder.costs = "teleport";
    expectInput(builder, "teleport");
    PlanSettings model = oracleSettings("policy");
    model.model = "/nonexistent/model.pt";
    expectInput(model, "/nonexistent/model.pt");
}

TEST(PlanFiles, AFolderNeverMixesTwoPlansAndForeignFilesSurvive) {
    const Workcell w = shipped("columns");
    const Plan first = planWorkcell(w, oracleSettings("nn"));
    const Plan second = planWorkcell(w, oracleSettings("ls"));
    const fs::path root = test::freshTempDir("planfiles");
    // A folder that holds only an earlier plan is swapped whole.
    writePlanFiles(first, root / "out", {});
    writePlanFiles(second, root / "out", {});
    const auto names = [](const fs::path& dir) {
        std::vector<std::string> out;
        for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
        std::sort(out.begin(), out.end());
        return out;
    };
    EXPECT_EQ(names(root / "out"),
              (std::vector<std::string>{"plan.html", "plan.json", "plan.svg", "program.gcode", "trajectory.csv", "trajectory.json",
                                        "workcell.json"}));
    const auto settings = nlohmann::json::parse(readTextFile(root / "out" / "plan.json")).at("settings");
    EXPECT_EQ(settings.at("solver"), "ls");
    EXPECT_EQ(names(root), std::vector<std::string>{"out"});  // no temporary left beside it
    // A folder with other files keeps them; the plan's files are replaced, plan.json last.
    fs::create_directories(root / "shared");
    std::ofstream(root / "shared" / "notes.txt") << "mine";
    writePlanFiles(first, root / "shared", {});
    writePlanFiles(second, root / "shared", {});
    EXPECT_EQ(readTextFile(root / "shared" / "notes.txt"), "mine");
    EXPECT_EQ(nlohmann::json::parse(readTextFile(root / "shared" / "plan.json")).at("settings").at("solver"), "ls");
    // Temporaries of a killed run (a process that no longer exists) are cleaned up.
    fs::create_directories(root / "out.tmp.999999999");
    writePlanFiles(first, root / "out", {});
    EXPECT_EQ(names(root), (std::vector<std::string>{"out", "shared"}));
    // A symbolic link to a folder is followed; one to nothing is refused by name.
    fs::create_symlink(root / "out", root / "link");
    writePlanFiles(second, root / "link", {});
    EXPECT_TRUE(fs::is_symlink(root / "link"));
    EXPECT_EQ(nlohmann::json::parse(readTextFile(root / "out" / "plan.json")).at("settings").at("solver"), "ls");
    fs::create_symlink(root / "nowhere", root / "dangling");
    EXPECT_THROW(writePlanFiles(first, root / "dangling", {}), InputError);
    fs::remove(root / "link"), fs::remove(root / "dangling");
    // '.' or a file are refused before anything is written.
    EXPECT_THROW(writePlanFiles(first, root / ".", {}), InputError);
    std::ofstream(root / "afile") << "x";
    EXPECT_THROW(writePlanFiles(first, root / "afile", {}), InputError);
    PlanFileOptions tiny;
    tiny.sampleSeconds = 1e-9;
    EXPECT_THROW(writePlanFiles(first, root / "tiny", tiny), InputError);
    EXPECT_FALSE(fs::exists(root / "tiny"));
}

TEST(Compare, EuclideanSequencingLosesOnTheBeamsCellAndNothingOnTheOpenOne) {
    // beams-s123-000: hold-down arms cut the straight moves between the two header rows, so the
    // Euclidean-optimal order pays long detours; the open cell has nothing to detour around.
    const std::vector<Workcell> cells{shipped("beams"), shipped("open")};
    std::vector<PathCostMatrix> matrices;
    for (const Workcell& w : cells) matrices.push_back(OracleCostBuilder().build(w, {}));
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    const Comparison c = compareSequencing(cells, matrices, benchEntries({"exact", "nn"}, registry));
    ASSERT_EQ(c.rows.size(), 4u);
    EXPECT_GT(c.rows[0].extra, 0.05);
    EXPECT_TRUE(c.rows[0].orderDiffers);
    EXPECT_NEAR(c.rows[1].extra, 0.0, 1e-9);
    EXPECT_FALSE(c.rows[1].orderDiffers);
    EXPECT_EQ(c.worst, 0);
    // Every path sequence is also priced against exact's Euclidean one: exact's own saving is its
    // extra, and nn's path sequence (rows 2 and 3), never shorter than the optimum, saves less.
    EXPECT_DOUBLE_EQ(c.rows[0].savingOverReference, c.rows[0].extra);
    EXPECT_DOUBLE_EQ(c.rows[2].savingOverReference, c.rows[0].euclideanSequenceOnPathCosts / c.rows[2].pathSequence - 1.0);
    EXPECT_LT(c.rows[2].savingOverReference, c.rows[0].savingOverReference);
    EXPECT_NE(c.rows[2].savingOverReference, c.rows[2].extra);
    EXPECT_NEAR(c.summaries[1].meanSavingOverReference, (c.rows[2].savingOverReference + c.rows[3].savingOverReference) / 2, 1e-12);
    const auto files = renderComparisonFiles(c, cells, matrices, "test");
    ASSERT_EQ(files.size(), 3u);
    EXPECT_NE(files[0].second.find("saving over exact's Euclidean sequence"), std::string::npos);
    EXPECT_NE(files[2].second.find("on path costs"), std::string::npos);
}

TEST(BenchBatch, GapsAreMeasuredAgainstTheProvenOptimum) {
    const auto batch = FloorFrameGenerator().batch(123, 3);
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    const auto entries = benchEntries({"exact", "nn"}, registry);
    int calls = 0;
    const auto summary = runBatch(batch, entries, 60, [&](int, int) { ++calls; });
    EXPECT_EQ(calls, 6);
    EXPECT_EQ(summary.at("exact").optimal, 3);
    EXPECT_DOUBLE_EQ(summary.at("exact").gap, 0.0);
    EXPECT_GT(summary.at("nn").gap, 0.0);
    EXPECT_GE(summary.at("nn").distance, summary.at("exact").distance);
    const SummaryTables tables = summaryTables(entries, summary, true);
    EXPECT_NE(tables.markdown.find("| nn |"), std::string::npos);
    EXPECT_THROW(benchEntries({"nope"}, registry), InputError);
}

TEST(BenchBatch, BatchedPolicySolversGiveTheSamePlansAsOneAtATime) {
    // Paper frames (decoded whole and in regions) and cassettes of 50 tasks (in regions only): one
    // batch of several sizes.
    std::vector<Instance> batch = FloorFrameGenerator().batch(123, 3);
    FrameRules rules;
    rules.floor.crossJoists = 25;
    for (const Instance& inst : FrameGenerator(rules).batch(7, 2)) batch.push_back(inst);
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    const auto entries = benchEntries({"policy", "policy-greedy8", "nn"}, registry);
    ASSERT_TRUE(entries[0].solver->solvesInBatches());
    ASSERT_FALSE(entries[2].solver->solvesInBatches());
    int calls = 0;
    const auto alone = runBatch(batch, entries, 60);
    const auto batched = runBatch(batch, entries, 60, [&](int, int) { ++calls; }, true);
    EXPECT_EQ(calls, 15);
    for (const BenchEntry& e : entries) {
        ASSERT_EQ(batched.at(e.label).costs.size(), batch.size());
        for (size_t i = 0; i < batch.size(); ++i)
            EXPECT_DOUBLE_EQ(batched.at(e.label).costs[i], alone.at(e.label).costs[i]) << e.label << " " << batch[i].name();
    }
    // The default solveBatch is one solve per instance.
    std::vector<const Instance*> all;
    for (const Instance& inst : batch) all.push_back(&inst);
    const auto nn = solveValidatedBatch(*entries[2].solver, all, {});
    ASSERT_EQ(nn.size(), batch.size());
    for (size_t i = 0; i < batch.size(); ++i) EXPECT_DOUBLE_EQ(nn[i].cost, alone.at("nn").costs[i]);
}

TEST(CostCache, DamagedEntriesAreReportedByFileAndRebuilt) {
    const Workcell w = shipped("mixed");
    const OracleCostBuilder oracle;
    const fs::path dir = test::freshTempDir("poisoned");
    const PathCostMatrix clean = buildCached(oracle, w, {}, dir);
    const fs::path entry = dir / (costMatrixCacheKey(oracle, w, {}) + ".json");
    ASSERT_TRUE(fs::exists(entry));
    const std::string good = readTextFile(entry);
    nlohmann::json doc = nlohmann::json::parse(good);
    std::vector<std::pair<std::string, std::string>> poisons;
    {
        nlohmann::json d = doc;
        d["paths"][0]["to"] = 999;  // a node the workcell does not have
        poisons.push_back({"node out of range", d.dump()});
    }
    {
        nlohmann::json d = doc;
        d["paths"] = nlohmann::json::array({d["paths"][0], d["paths"][1], d["paths"][2]});  // 3 of the pairs
        poisons.push_back({"missing pairs", d.dump()});
    }
    {
        nlohmann::json d = doc;
        d["paths"][4]["waypoints_m"][0][0] = 1e9;  // a path that does not start where its node is
        poisons.push_back({"wrong path", d.dump()});
    }
    {
        // A detour replaced by the straight move between its ends: a path through an obstacle.
        nlohmann::json d = doc;
        bool straightened = false;
        for (auto& p : d["paths"])
            if (!straightened && p["waypoints_m"].size() > 2) {
                p["waypoints_m"] = nlohmann::json::array({p["waypoints_m"].front(), p["waypoints_m"].back()});
                straightened = true;
            }
        ASSERT_TRUE(straightened);
        poisons.push_back({"path through an obstacle", d.dump()});
    }
    poisons.push_back({"truncated", good.substr(0, good.size() / 2)});
    poisons.push_back({"not json", "\x01\x02garbage"});
    for (const auto& [what, text] : poisons) {
        std::ofstream(entry) << text;
        std::vector<std::string> warnings;
        CostMapOptions o;
        o.warn = [&](const std::string& line) { warnings.push_back(line); };
        const PathCostMatrix rebuilt = buildCached(oracle, w, o, dir);
        EXPECT_FALSE(rebuilt.fromCache) << what;
        EXPECT_EQ(rebuilt.costs(), clean.costs()) << what;
        ASSERT_EQ(warnings.size(), 1u) << what;
        EXPECT_NE(warnings[0].find(entry.string()), std::string::npos) << what << ": " << warnings[0];
        EXPECT_TRUE(buildCached(oracle, w, o, dir).fromCache) << what;  // the rebuilt entry is good again
    }
}

TEST(MapPlacement, AWindowOutsideTheMapIsRefusedNotWrittenAsACellOfUnknownSpace) {
    const std::string map = std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/scenarios/maps/geb079.bt";
    const WorkcellGenerator generator;
    try {
        placeFrameInMap(generator, FrameKind::Floor, 123, 0, map, {100, 100, 105, 105});
        FAIL() << "a window outside the map was placed";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("the map window 100.00 100.00 105.00 105.00 m reaches outside the map"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(placeFrameInMap(generator, FrameKind::Floor, 123, 0, map, {-2, 1.7, 8, 6.9}).octomapFile.has_value(), true);
}

TEST(PlanSettings, AnApproachStandoffAboveTheTravelHeightIsRefusedBeforeAnyPathIsPlanned) {
    const Workcell w = shipped("mixed");
    PlanSettings s = test::oraclePlanSettings("nn");
    s.stitch.approachStandoff = 10;
    try {
        planWorkcell(w, s);
        FAIL() << "a 10 m standoff under a " << w.travelHeight << " m travel height was kept";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("approach standoff 10.000000 m reaches above the travel height"), std::string::npos) << e.what();
    }
    s.stitch.approachStandoff = 0.05;
    EXPECT_NO_THROW(planWorkcell(w, s));
}

TEST(AutoSolver, ProvesSmallInstancesAndIsNeverWorseThanTheLocalSearchAlone) {
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    const auto solver = registry.create("auto");
    const Instance paper = FloorFrameGenerator().instance(123, 0);
    const SolveResult proven = solveValidated(*solver, paper, {});
    EXPECT_EQ(proven.stats.status, SolveStatus::Optimal);
    EXPECT_EQ(proven.stats.solver, "auto: exact (proven)");
    EXPECT_NEAR(proven.cost, solveValidated(*registry.create("exact"), paper, {}).cost, 1e-9);
    // 50-task cassettes: beyond the exact solver, so the policy's decode and the local search.
    FrameRules rules;
    rules.floor.crossJoists = 25;
    const auto instances = FrameGenerator(rules).batch(7, 3);
    for (const Instance& inst : instances) {
        ASSERT_EQ(inst.numTasks(), 50);
        SolveOptions o;
        o.timeLimitSeconds = 2;
        const SolveResult a = solveValidated(*solver, inst, o);
        const SolveResult ls = solveValidated(*registry.create("ls"), inst, o);
        // ls alone ends its iteration budget well inside 2 s here, so auto runs exactly it first
        // and can only improve on it (a run cut by the clock, on a loaded machine, is not the same run).
        if (!ls.stats.hitTimeLimit) EXPECT_LE(a.cost, ls.cost + 1e-9) << inst.name();
        else EXPECT_LE(a.cost, ls.cost * 1.005) << inst.name();
        const bool decodeThenLs = a.stats.solver.find("-> ls") != std::string::npos;
        EXPECT_TRUE(decodeThenLs || a.stats.solver == "auto: ls alone") << a.stats.solver;
        EXPECT_LE(a.stats.seconds, 2.5);
    }
    // 200 tasks in 1 s: decoded one magazine's region at a time, the decode fits a fifth of it.
    const Instance large = FrameGenerator(sizeForTaskCount(FrameRules{}, 200).rules).instance(7, 0);
    ASSERT_GE(large.numTasks(), 195);  // decoded whole, 5.4e-6 s x nodes^2 would not fit 0.2 s
    SolveOptions second;
    second.timeLimitSeconds = 1;
    const SolveResult a = solveValidated(*solver, large, second);
    EXPECT_EQ(a.stats.solver.rfind("auto: policy", 0), 0u) << a.stats.solver;
}

TEST(AutoSolver, DecodesWithTheShippedPolicySolversAndExplainsItsStepsAsItTakesThem) {
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    const auto solver = registry.create("auto");
    SolveOptions minute;
    minute.timeLimitSeconds = 60;
    const std::string paper = solver->explain(FloorFrameGenerator().instance(123, 0), minute);
    EXPECT_EQ(paper.rfind("auto, 60 s:\n1. exact for up to 10 s", 0), 0u) << paper;
    EXPECT_NE(paper.find("2. policy-multistart"), std::string::npos) << paper;
    const Instance wall = test::frameOfAbout(FrameKind::Wall, 100, 7, 0);
    // With a minute: the fullest decode, greedy8's own plan, word for word.
    const std::string ample = solver->explain(wall, minute);
    const auto greedy8 = registry.create("policy-greedy8");
    const std::string greedy8Plan = dynamic_cast<const PolicySolver&>(*greedy8).plan(wall).describe();
    EXPECT_NE(ample.find("1. policy-greedy8"), std::string::npos) << ample;
    EXPECT_NE(ample.find(greedy8Plan), std::string::npos) << ample << greedy8Plan;
    // With 3 s: the decoder its explanation names is the one it decodes with.
    SolveOptions seconds;
    seconds.timeLimitSeconds = 3;
    const std::string tight = solver->explain(wall, seconds);
    const size_t from = tight.find("1. ") + 3, to = tight.find(' ', from);
    const std::string decoder = tight.substr(from, to - from);
    ASSERT_EQ(decoder.rfind("policy", 0), 0u) << tight;
    const SolveResult result = solveValidated(*solver, wall, seconds);
    EXPECT_EQ(result.stats.solver.rfind("auto: " + decoder + " -> ls", 0), 0u) << result.stats.solver << "\n" << tight;
    // A hundredth of a second fits no decode.
    SolveOptions instant;
    instant.timeLimitSeconds = 0.01;
    EXPECT_NE(solver->explain(wall, instant).find("1. no decode"), std::string::npos);
}

TEST(AutoSolver, SpendsNoShortLimitOnLoadingThePolicyLibrary) {
    // A replan's limit (under a second) would go on loading libtorch: until this process has
    // loaded the policy library, `auto` decodes only when the load takes at most half the time left.
    // (ctest runs each test in a process of its own, so the library starts unloaded.)
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    const auto solver = registry.create("auto");
    const Instance wall = test::frameOfAbout(FrameKind::Wall, 100, 7, 0);
    SolveOptions second;
    second.timeLimitSeconds = 1.0;
    if (!policyLibraryLoaded()) {
        const std::string before = solver->explain(wall, second);
        EXPECT_NE(before.find("1. no decode: loading the policy library"), std::string::npos) << before;
        EXPECT_EQ(solveValidated(*solver, wall, second).stats.solver.find("policy"), std::string::npos);
        EXPECT_FALSE(policyLibraryLoaded());
    }
    // Once loaded (any decode), the same limit decodes with the decoder its plan fits.
    registry.create("policy")->solve(FloorFrameGenerator().instance(123, 0), {});
    ASSERT_TRUE(policyLibraryLoaded());
    const std::string after = solver->explain(wall, second);
    EXPECT_EQ(after.find("no decode"), std::string::npos) << after;
    EXPECT_NE(solveValidated(*solver, wall, second).stats.solver.find("policy"), std::string::npos);
}

TEST(DataPaths, TheShippedModelsDecodeRegionsWithTheRegionsModelsAndAUsersModelItsOwn) {
    ASSERT_TRUE(std::filesystem::exists(shippedModel("regions.pt")));
    ASSERT_TRUE(std::filesystem::exists(shippedModel("regions-cluttered.pt")));
    ASSERT_TRUE(std::filesystem::exists(shippedModel("regions-walls.pt")));
    ASSERT_TRUE(std::filesystem::exists(shippedModel("regions-floors.pt")));
    const std::vector<std::filesystem::path> shipped = {shippedModel("regions.pt"), shippedModel("regions-cluttered.pt"),
                                                        shippedModel("regions-walls.pt"), shippedModel("regions-floors.pt")};
    EXPECT_EQ(regionPolicyFilesFor(shippedModel("paper-q100.pt")), shipped);
    EXPECT_EQ(regionPolicyFilesFor(shippedModel("path-aware.pt")), shipped);
    EXPECT_EQ(regionPolicyFilesFor(shippedModel("general.pt")), shipped);
    EXPECT_EQ(regionPolicyFilesFor("elsewhere/mine.pt"), std::vector<std::filesystem::path>{"elsewhere/mine.pt"});
    // A shipped model named by another path to the same file (a relative one, as `--model` takes).
    const std::filesystem::path otherSpelling =
        std::filesystem::relative(shippedModel("general.pt")).parent_path() / "." / "general.pt";
    ASSERT_NE(otherSpelling, shippedModel("general.pt"));
    EXPECT_EQ(regionPolicyFilesFor(otherSpelling), shipped);
    ::setenv("GANTRYPLAN_POLICY", shippedModel("paper-q100.pt").c_str(), 1);
    EXPECT_EQ(regionPolicyFilesFor(shippedModel("paper-q100.pt")), std::vector<std::filesystem::path>{shippedModel("paper-q100.pt")});
    ::unsetenv("GANTRYPLAN_POLICY");
}

TEST(TrainingDistributions, GeneralBatchesHaveOneSizeAndMixKindsAndClutter) {
    GeneralDistribution g;
    g.minTasks = 10;
    g.maxTasks = 40;
    g.clutteredShare = 0.5;
    const auto stream = trainingDistribution("general", FloorFrameRules{}, {WorkcellFamily::Columns, WorkcellFamily::Beams}, g);
    std::set<int> sizes;
    std::set<std::string> kinds;
    int cluttered = 0, total = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const auto batch = stream(seed, 0, 6);
        ASSERT_FALSE(batch.empty());
        for (const Instance& i : batch) {
            EXPECT_EQ(i.numTasks(), batch.front().numTasks());
            // Walls and tables vary around their target (docs/generator.md): within a quarter of the range.
            EXPECT_GE(i.numTasks(), 8);
            EXPECT_LE(i.numTasks(), 50);
            EXPECT_GE(i.capacity(), 50);
            EXPECT_LE(i.capacity(), 150);
            cluttered += i.costSource() == "oracle";
            ++total;
            kinds.insert(i.name().substr(0, i.name().find('-')));
        }
        sizes.insert(batch.front().numTasks());
        EXPECT_EQ(stream(seed, 0, 6).front().matrixRows(), batch.front().matrixRows());  // deterministic by seed
        // A slice (a training rank's share) is the same instances as in the whole batch.
        const auto slice = stream(seed, 2, 3);
        ASSERT_EQ(slice.size(), std::min<size_t>(3, batch.size() > 2 ? batch.size() - 2 : 0));
        for (size_t k = 0; k < slice.size(); ++k) EXPECT_EQ(slice[k].name(), batch[k + 2].name());
    }
    EXPECT_GE(sizes.size(), 3u);
    EXPECT_GE(kinds.size(), 2u);
    EXPECT_GT(cluttered, 0);
    EXPECT_LT(cluttered, total);
}

TEST(TrainingDistributions, RegionBatchesAreRunsOfOneSizeCutFromLargeOpenFrames) {
    GeneralDistribution g;
    g.minTasks = 45;
    g.maxTasks = 200;
    const auto stream = trainingDistribution("regions", FloorFrameRules{}, {WorkcellFamily::Columns}, g);
    std::set<int> sizes;
    std::set<std::string> kinds;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const auto batch = stream(seed, 0, 4);
        ASSERT_EQ(batch.size(), 4u);
        for (const Instance& i : batch) {
            EXPECT_EQ(i.numTasks(), batch.front().numTasks());
            EXPECT_GE(i.numTasks(), 22);
            EXPECT_LE(i.numTasks(), 40);
            EXPECT_GE(i.capacity(), 50);
            EXPECT_LE(i.capacity(), 150);
            EXPECT_GT(i.totalDemand(), 0);
            EXPECT_NE(i.name().find("/region-"), std::string::npos) << i.name();
            EXPECT_TRUE(i.hasCoordinates());
            // Open frames: the costs are the straight lines between the coordinates.
            EXPECT_NEAR(i.cost(0, 1), euclideanDistance(i.coordinates()[0], i.coordinates()[1], 2), 1e-9);
            kinds.insert(i.name().substr(0, i.name().find('-')));
        }
        sizes.insert(batch.front().numTasks());
    }
    EXPECT_GE(sizes.size(), 3u);
    EXPECT_GE(kinds.size(), 2u);
    // The smallest frames: walls and tables vary around their target, some below the region size.
    g.minTasks = g.maxTasks = 40;
    const auto small = trainingDistribution("regions", FloorFrameRules{}, {WorkcellFamily::Columns}, g);
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const auto batch = small(seed, 0, 8);
        for (const Instance& i : batch) EXPECT_EQ(i.numTasks(), batch.front().numTasks()) << "seed " << seed << " " << i.name();
    }
}

TEST(TrainingDistributions, MagazineBatchesAreOneFullMagazineOfConsecutiveTasks) {
    GeneralDistribution g;
    g.minTasks = 45;
    g.maxTasks = 200;
    const auto stream = trainingDistribution("magazines", FloorFrameRules{}, {WorkcellFamily::Columns}, g);
    std::set<int> sizes;
    int splitEnds = 0, total = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const auto batch = stream(seed, 0, 4);
        ASSERT_EQ(batch.size(), 4u);
        for (const Instance& i : batch) {
            EXPECT_EQ(i.numTasks(), batch.front().numTasks());
            EXPECT_GE(i.numTasks(), 15);
            EXPECT_LE(i.numTasks(), 50);
            // One magazine: a single tour serves the run.
            EXPECT_EQ(i.capacity(), i.totalDemand()) << i.name();
            EXPECT_EQ(i.minimumTours(), 1);
            for (int task = 1; task <= i.numTasks(); ++task) EXPECT_GT(i.demand(task), 0);
            EXPECT_TRUE(i.hasCoordinates());
            ++total;
            // The end tasks keep part of their nails: most runs have an end below the inner tasks' least.
            int inner = i.demand(2);
            for (int task = 2; task < i.numTasks(); ++task) inner = std::min(inner, i.demand(task));
            if (std::min(i.demand(1), i.demand(i.numTasks())) < inner) ++splitEnds;
        }
        sizes.insert(batch.front().numTasks());
    }
    EXPECT_GE(sizes.size(), 3u);
    EXPECT_GT(splitEnds, total / 2);
}

TEST(TrainingDistributions, RunsOfSeveralMagazinesAreThatManyFullMagazines) {
    GeneralDistribution g;
    g.minTasks = 45;
    g.maxTasks = 200;
    g.runMagazines = 2;
    const auto stream = trainingDistribution("magazines", FloorFrameRules{}, {WorkcellFamily::Columns}, g);
    std::set<int> sizes;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const auto batch = stream(seed, 0, 3);
        ASSERT_EQ(batch.size(), 3u);
        for (const Instance& i : batch) {
            EXPECT_EQ(i.numTasks(), batch.front().numTasks());
            EXPECT_GE(i.numTasks(), 30);
            EXPECT_LE(i.numTasks(), 100);
            // Two magazines: Q is half the run's nails (rounded up), so two tours serve it.
            EXPECT_EQ(i.capacity(), (i.totalDemand() + 1) / 2) << i.name();
            EXPECT_EQ(i.minimumTours(), 2);
        }
        sizes.insert(batch.front().numTasks());
        const Instance slice = stream(seed, 1, 2).front();  // a slice draws the same runs
        EXPECT_EQ(slice.capacity(), batch[1].capacity());
        EXPECT_EQ(slice.totalDemand(), batch[1].totalDemand());
        EXPECT_EQ(slice.coordinates()[1].x, batch[1].coordinates()[1].x);
    }
    EXPECT_GE(sizes.size(), 3u);
    g.runMagazines = 5;
    EXPECT_THROW(trainingDistribution("magazines", FloorFrameRules{}, {WorkcellFamily::Columns}, g), InputError);
}

TEST(TrainingDistributions, MagazineRunsOfClutteredFramesCarryTheirPathCosts) {
    GeneralDistribution g;
    g.minTasks = 45;
    g.maxTasks = 80;
    g.clutteredShare = 1.0;
    const std::vector<WorkcellFamily> families{WorkcellFamily::Beams, WorkcellFamily::Mixed};
    const auto stream = trainingDistribution("magazines", FloorFrameRules{}, families, g);
    int longer = 0, pairs = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const auto batch = stream(seed, 0, 3);
        ASSERT_EQ(batch.size(), 3u);
        for (const Instance& i : batch) {
            EXPECT_EQ(i.numTasks(), batch.front().numTasks());
            EXPECT_EQ(i.capacity(), i.totalDemand()) << i.name();
            ASSERT_TRUE(i.hasCoordinates());
            for (int a = 0; a < i.numNodes(); ++a)
                for (int b = a + 1; b < i.numNodes(); ++b) {
                    const double straight = euclideanDistance(i.coordinates()[a], i.coordinates()[b], 2);
                    EXPECT_GE(i.cost(a, b), straight - 1e-9) << i.name();
                    longer += i.cost(a, b) > straight + 1e-6;
                    ++pairs;
                }
        }
        // A slice is the same instances as the whole batch, obstacles and all.
        const auto tail = stream(seed, 1, 2);
        ASSERT_EQ(tail.size(), 2u);
        EXPECT_EQ(tail[1].matrixRows(), batch[2].matrixRows());
    }
    EXPECT_GT(longer, 0) << "no detour in " << pairs << " pairs: the runs are not cluttered";
    // Unset, the share of these distributions is 0: the open runs they were trained on.
    g.clutteredShare.reset();
    for (const Instance& i : trainingDistribution("magazines", FloorFrameRules{}, families, g)(1, 0, 3))
        for (int b = 1; b < i.numNodes(); ++b) EXPECT_NEAR(i.cost(0, b), euclideanDistance(i.coordinates()[0], i.coordinates()[b], 2), 1e-9);
    EXPECT_DOUBLE_EQ(g.clutteredShareFor("general"), 0.3);
    EXPECT_DOUBLE_EQ(g.clutteredShareFor("regions"), 0.0);
}

TEST(TrainingDistributions, FrameWeightsChooseTheKindsOfTheBatches) {
    GeneralDistribution g;
    g.minTasks = 45;
    g.maxTasks = 80;
    auto kindsOf = [&](const std::string& name, std::vector<double> weights) {
        g.frameWeights = std::move(weights);
        const auto stream = trainingDistribution(name, FloorFrameRules{}, {WorkcellFamily::Columns}, g);
        std::set<std::string> kinds;
        for (std::uint64_t seed = 1; seed <= 6; ++seed)
            for (const Instance& i : stream(seed, 0, 2)) kinds.insert(i.name().substr(0, i.name().find('-')));
        return kinds;
    };
    EXPECT_EQ(kindsOf("magazines", {0, 1, 0}), std::set<std::string>{"wall"});
    EXPECT_EQ(kindsOf("regions", {0, 0, 1}), std::set<std::string>{"multi"});
    EXPECT_GE(kindsOf("magazines", {1, 1, 1}).size(), 2u);
    for (const std::vector<double>& bad : std::vector<std::vector<double>>{{0, 0, 0}, {1, -1, 1}, {1, 1}}) {
        g.frameWeights = bad;
        EXPECT_THROW(trainingDistribution("magazines", FloorFrameRules{}, {WorkcellFamily::Columns}, g), InputError);
    }
}

TEST(TrainingDistributions, ValidationBatchesShareTheKindsOutByTheirWeights) {
    GeneralDistribution g;
    g.minTasks = 45;
    g.maxTasks = 60;
    auto kindsOf = [&](const std::string& name, std::vector<double> weights, int batches) {
        g.frameWeights = std::move(weights);
        std::vector<std::string> kinds;
        for (const InstanceStream& stream : validationBatchStreams(name, FloorFrameRules{}, {WorkcellFamily::Columns}, g, batches)) {
            const std::string instance = stream(5, 0, 1).at(0).name();
            kinds.push_back(instance.substr(0, instance.find('-')));
        }
        return kinds;
    };
    using Kinds = std::vector<std::string>;
    EXPECT_EQ(kindsOf("magazines", {1, 2, 1}, 4), (Kinds{"frame", "wall", "wall", "multi"}));
    EXPECT_EQ(kindsOf("regions", {2, 1, 1}, 3), (Kinds{"frame", "wall", "multi"}));
    EXPECT_EQ(kindsOf("regions", {1, 1, 0}, 3), (Kinds{"frame", "frame", "wall"}));  // the remainders' tie: the earlier kind
    EXPECT_EQ(kindsOf("magazines", {0, 1, 3}, 5), (Kinds{"wall", "multi", "multi", "multi", "multi"}));
    EXPECT_EQ(kindsOf("magazines", {0, 0, 1}, 2), (Kinds{"multi", "multi"}));
    EXPECT_EQ(validationBatchStreams("paper", FloorFrameRules{}, {}, g, 3).size(), 3u);
    EXPECT_THROW(validationBatchStreams("magazines", FloorFrameRules{}, {}, g, 0), InputError);
    g.frameWeights = {0, 0, 0};
    EXPECT_THROW(validationBatchStreams("magazines", FloorFrameRules{}, {}, g, 2), InputError);
}

TEST(SizeSweep, ACellKeepsEveryInstancesCostBesideTheMeanGap) {
    SweepCell cell;
    cell.tasks = 20;
    cell.kind = FrameKind::Wall;
    const std::vector<Instance> instances = sweepInstances(cell, 3, 3, {});
    ASSERT_EQ(instances.size(), 3u);
    const auto solvers = budgetedSolvers({"nn", "ls@0.05"}, shippedSolvers(defaultPolicyFile()), 60.0);
    SweepReference reference;  // nn's own costs, scaled: nn's gap is known exactly
    for (const Instance& instance : instances) reference.cost.push_back(0.8 * NearestNeighbourSolver().solve(instance, {}).cost);
    const std::vector<SweepResult> results = runSweepCell(instances, reference, solvers);
    ASSERT_EQ(results.size(), 2u);
    for (const SweepResult& r : results) {
        ASSERT_EQ(r.cost.size(), instances.size()) << r.solver;
        ASSERT_EQ(r.seconds.size(), instances.size()) << r.solver;
        double meanGap = 0;
        for (size_t i = 0; i < instances.size(); ++i) meanGap += (r.cost[i] / reference.cost[i] - 1) / static_cast<double>(instances.size());
        EXPECT_NEAR(r.meanGap, meanGap, 1e-12) << r.solver;
    }
    EXPECT_NEAR(results[0].meanGap, 0.25, 1e-9);  // nn against 0.8 x nn
    for (size_t i = 0; i < instances.size(); ++i) EXPECT_LE(results[1].cost[i], results[0].cost[i] + 1e-9);  // ls starts from nn
}

TEST(TrainingDistributions, EverySliceIsTheSameInstancesAsTheWholeBatch) {
    for (const std::string name : {"paper", "broad", "cluttered", "regions", "magazines"}) {
        const auto stream = trainingDistribution(name, FloorFrameRules{}, {WorkcellFamily::Columns, WorkcellFamily::Mixed});
        const auto whole = stream(11, 0, 5);
        const auto tail = stream(11, 3, 2);
        ASSERT_EQ(whole.size(), 5u) << name;
        ASSERT_EQ(tail.size(), 2u) << name;
        for (int k = 0; k < 2; ++k) {
            EXPECT_EQ(tail[k].capacity(), whole[3 + k].capacity()) << name;
            EXPECT_EQ(tail[k].demands(), whole[3 + k].demands()) << name;
            EXPECT_EQ(tail[k].matrixRows(), whole[3 + k].matrixRows()) << name;
        }
    }
}

TEST(PolicyOrientation, GeneratedFramesAreReadAsGivenAndTheSameFramesLaidAlongYGetTheirPlans) {
    // Every frame kind and size the models were trained on has its rows of connections along x;
    // turned a quarter on the table, the policy reads it turned back and returns the same plan.
    const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    std::vector<Instance> frames = FloorFrameGenerator().batch(123, 2);  // the paper's
    std::vector<Instance> walls;
    for (const FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi})
        for (const int tasks : {20, 60}) {
            SweepCell cell;
            cell.tasks = tasks;
            cell.kind = kind;
            for (Instance& frame : sweepInstances(cell, 5, 2, {})) {
                if (kind == FrameKind::Wall) walls.push_back(frame);
                frames.push_back(std::move(frame));
            }
        }
    const auto policy = registry.create("policy"), greedy8 = registry.create("policy-greedy8");
    int longerAlongY = 0;
    for (const Instance& frame : frames) {
        SCOPED_TRACE(frame.name() + " (" + std::to_string(frame.numTasks()) + " tasks)");
        EXPECT_FALSE(policyReadsTurned(frame));
        const Instance turned = frame.withAxesSwapped();
        EXPECT_TRUE(policyReadsTurned(turned));
        for (const Solver* solver : {policy.get(), greedy8.get()}) {
            const SolveResult asGiven = solveValidated(*solver, frame, {});
            const SolveResult laidAlongY = solveValidated(*solver, turned, {});
            EXPECT_EQ(laidAlongY.solution, asGiven.solution) << solver->name();
        }
        // The rule is not the longer side: short walls are taller than they are long.
        double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;
        for (int i = 1; i <= frame.numTasks(); ++i) {
            const Point3& p = frame.coordinates()[static_cast<size_t>(i)];
            minX = std::min(minX, p.x), maxX = std::max(maxX, p.x), minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
        }
        longerAlongY += maxY - minY > maxX - minX;
    }
    EXPECT_GT(longerAlongY, 0);
    // What it is for: read as given, walls laid along y get longer plans.
    DecodeOptions asGiven = shippedDecodeOptions();
    asGiven.turnRowsAlongX = false;
    const PolicySolver literal("policy", defaultPolicyFile(), asGiven, regionPolicyFilesFor(defaultPolicyFile()));
    double along = 0, across = 0;
    for (const Instance& wall : walls)
        along += solveValidated(*policy, wall, {}).cost, across += solveValidated(literal, wall.withAxesSwapped(), {}).cost;
    EXPECT_GT(across, 1.05 * along);
    // A matrix-only or scattered instance is read as given (no rows either way).
    Rng rng(3);
    EXPECT_FALSE(policyReadsTurned(test::randomInstance(rng, 30, 40, 9)));
}

TEST(Pipeline, EveryMoveKeepsTheClearanceFromTheObstacles) {
    // Around a column between the tasks the shortest moves touch it; the plan keeps the clearance
    // (checked with the tool grown by a little less), with plane moves, and with 3D moves, time and
    // blends, and the same plans made without one do not.
    Workcell w = test::exactCell();
    w.boxes.push_back({{1.8, 1.0, 0.0}, {2.2, 2.0, 2.0}, "column"});  // up to the ceiling: nothing lifts over it
    w.capacityNails = 10;
    const auto map = buildOccupancyMap(w);
    const ToolCollisionChecker grown(map, w, 0.0049, 0.0049);
    for (const bool threeD : {false, true}) {
        PlanSettings s;
        s.costs = "oracle";
        s.solver = "exact";
        s.motion = threeD ? MotionSettings::fromNames("time", "3d", 0.0) : MotionSettings{};
        ASSERT_EQ(s.clearance, PlanSettings::kDefaultClearance);
        const Plan kept = planWorkcell(w, s);
        EXPECT_TRUE(validateTrajectory(kept.trajectory, grown, s.stitch.limits, 1e-3).valid) << (threeD ? "3d" : "plane");
        s.clearance = 0;
        const Plan touching = planWorkcell(w, s);
        EXPECT_FALSE(validateTrajectory(touching.trajectory, grown, s.stitch.limits, 1e-3).valid) << (threeD ? "3d" : "plane");
        EXPECT_LT(touching.matrix.cost(1, 2), kept.matrix.cost(1, 2));  // the path around the column is longer by the clearance
    }
}
