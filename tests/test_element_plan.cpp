// A real element planned end to end (pipeline/ElementPlan.h): every nail shot exactly once where it
// is, phases in order with their units and magazines, the trajectory re-validated, the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FrameElement.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/formats/WupReader.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/ElementSimulation.h"

using namespace gantryplan;

namespace {

std::filesystem::path testWall() { return test::testDataDir() / "wup" / "wall-latin1-crlf.wup"; }

const ElementPlan& wallPlan() {
    static const ElementPlan plan = [] {
        PlanSettings s;
        s.seed = 3;
        return planElementFile(testWall(), defaultMachine(), s);
    }();
    return plan;
}

std::vector<std::array<long long, 3>> micrometres(const std::vector<Point3>& points) {
    std::vector<std::array<long long, 3>> out;
    for (const Point3& p : points) out.push_back({std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6)});
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST(ElementPlan, ShootsEveryNailOfTheElementOnceWhereItIs) {
    const ElementPlan& plan = wallPlan();
    ASSERT_EQ(plan.phases.size(), 3u);
    EXPECT_EQ(plan.phases[0].name, "frame");
    EXPECT_EQ(plan.phases[1].name, "PLI1");
    EXPECT_EQ(plan.phases[2].name, "PLA1");
    EXPECT_FALSE(plan.phases[1].turned);
    EXPECT_TRUE(plan.phases[2].turned);
    EXPECT_EQ(plan.phases[1].unit.code, 10);
    EXPECT_EQ(plan.phases[2].unit.code, 20);
    int shots = 0;
    for (const PhasePlan& p : plan.phases) {
        // The trajectory's shots, recounted where the tool stands for each, are the phase's nails.
        std::vector<Point3> shot, owed;
        for (const TrajectorySegment& s : p.trajectory.segments())
            if (s.kind == SegmentKind::Nail) shot.push_back(s.from);
        for (const ElementTask& t : p.tasks) owed.insert(owed.end(), t.nails.begin(), t.nails.end());
        EXPECT_EQ(micrometres(shot), micrometres(owed)) << p.name;
        shots += static_cast<int>(shot.size());
        EXPECT_TRUE(validateSolution(*p.instance, p.result.solution).valid());
        EXPECT_TRUE(p.check.valid) << p.check.problem;
        EXPECT_GT(p.check.poses, 0);
        // What the trajectory moves is what the sequence priced; better than the baselines, above the bound.
        // What the trajectory takes but its shots is what the sequence priced.
        EXPECT_NEAR(p.trajectory.duration() - p.trajectory.secondsOf(SegmentKind::Nail), p.result.cost, 1e-6) << p.name;
        EXPECT_EQ(p.trajectory.secondsOf(SegmentKind::Refill), (static_cast<double>(p.result.solution.tours.size()) - 1) * p.stitch.refillSeconds);
        EXPECT_GT(p.baselines.unavoidable, 0);
        EXPECT_GE(p.baselines.movesLowerBound, p.baselines.unavoidable);
        const double moves = p.result.cost - p.passCost;
        EXPECT_LE(moves, p.baselines.nearestNeighbourMoves + 1e-9) << p.name;
        EXPECT_LE(moves, p.baselines.writtenMoves + 1e-9) << p.name;
        EXPECT_GE(moves, p.baselines.movesLowerBound - 1e-9) << p.name;
    }
    // The wall's 86 nails in lines, one in a blocked surface, and the frame's joints.
    EXPECT_EQ(plan.nailsBlocked, 1);
    EXPECT_EQ(shots, plan.nails());
    EXPECT_EQ(plan.phases[1].instance->totalNails() + plan.phases[2].instance->totalNails(), 85);
    // A unit's magazine carries over from phase to phase; a change of unit costs its change time.
    const PhasePlan &frame = plan.phases[0], &inside = plan.phases[1];
    EXPECT_EQ(frame.startMagazine, frame.unit.magazineNails);
    const int frameLeft = (frame.result.solution.tours.size() == 1 ? frame.startMagazine : frame.unit.magazineNails) -
                          frame.result.solution.tours.back().nailsLoaded();
    EXPECT_EQ(inside.startMagazine, frameLeft);
    EXPECT_EQ(inside.unitChangeSeconds, 0);
    EXPECT_EQ(plan.phases[2].unitChangeSeconds, plan.phases[2].unit.changeSeconds);
    EXPECT_NEAR(plan.cycleSeconds(), frame.trajectory.duration() + inside.trajectory.duration() + plan.phases[2].trajectory.duration() +
                                         plan.phases[2].unit.changeSeconds, 1e-9);
}

TEST(ElementPlan, TheTurnedPhaseIsMirroredAndItsProtectionZoneStands) {
    const ElementPlan& plan = wallPlan();
    const PhasePlan& outside = plan.phases[2];
    const Machine m = defaultMachine();
    // PLA1's line at x = 22 mm, y 20..2580 mm: turned over, its first nail lies at the far side.
    const ElementTask& first = outside.tasks.front();
    EXPECT_NEAR(first.nails.front().x, m.elementOrigin.x + 0.022, 1e-9);
    EXPECT_NEAR(first.nails.front().y, m.elementOrigin.y + 2.6 - 0.020, 1e-9);
    const bool zone = std::any_of(outside.workcell.boxes.begin(), outside.workcell.boxes.end(),
                                  [](const BoxObstacle& b) { return b.label.rfind("PSZ", 0) == 0; });
    EXPECT_TRUE(zone);
    EXPECT_GT(outside.workHeight, 0);
}

TEST(ElementPlan, WritesItsFiles) {
    const ElementPlan& plan = wallPlan();
    const std::filesystem::path out = test::freshTempDir("element-plan");
    writeElementPlanFiles(plan, out);
    const nlohmann::json doc = nlohmann::json::parse(readTextFile(out / "plan.json"));
    EXPECT_EQ(doc["version"], 3);
    EXPECT_EQ(doc["kind"], "element");
    ASSERT_EQ(doc["phases"].size(), plan.phases.size());
    for (size_t k = 0; k < plan.phases.size(); ++k) {
        int nails = 0;
        for (const auto& tour : doc["phases"][k]["tours"]) nails += tour["nails"].get<int>();
        EXPECT_EQ(nails, plan.phases[k].instance->totalNails());
        const std::string gcode = readTextFile(out / (plan.phases[k].name + ".gcode"));
        size_t shots = 0;
        for (size_t at = gcode.find("\nM100 "); at != std::string::npos; at = gcode.find("\nM100 ", at + 1)) ++shots;
        EXPECT_EQ(static_cast<int>(shots), nails) << plan.phases[k].name;
        EXPECT_TRUE(std::filesystem::exists(out / (plan.phases[k].name + ".csv")));
        const std::string page = readTextFile(out / (plan.phases[k].name + ".html"));
        EXPECT_NE(page.find("phase " + plan.phases[k].name), std::string::npos);
    }
    const std::string svg = readTextFile(out / "plan.svg");
    EXPECT_NE(svg.find("phase-PLA1"), std::string::npos);
    size_t laid = 0, polygons = 0;
    for (const PhasePlan& p : plan.phases) laid += p.laid.size();
    for (size_t at = svg.find("<polygon"); at != std::string::npos; at = svg.find("<polygon", at + 1)) ++polygons;
    EXPECT_EQ(polygons, laid);
}

TEST(ElementPlan, LaysTheBoardsBeingNailedWithTheirFaceAtTheNails) {
    // Each board layer's phase draws the frame and the boards laid so far; those it nails have their
    // upper face where the nail heads are, turned over or not, and lie under its nails.
    const ElementPlan& plan = wallPlan();
    const Machine m = defaultMachine();
    for (const PhasePlan& p : plan.phases) {
        const size_t members =
            static_cast<size_t>(std::count_if(p.laid.begin(), p.laid.end(), [](const LaidPart& l) { return !l.board; }));
        EXPECT_GT(members, 0u) << p.name;
        int nailed = 0;
        for (const LaidPart& l : p.laid) {
            EXPECT_GE(l.zMin, m.elementOrigin.z - 1e-9) << l.what;
            if (!l.nailedNow) continue;
            ++nailed;
            EXPECT_NEAR(l.zMax, m.elementOrigin.z + p.workHeight, 1e-9) << p.name << " " << l.what;
        }
        EXPECT_EQ(nailed > 0, p.name != "frame") << p.name;
        for (const ElementTask& t : p.tasks) {
            if (p.name == "frame") continue;
            for (const Point3& n : t.nails)
                EXPECT_TRUE(std::any_of(p.laid.begin(), p.laid.end(),
                                        [&](const LaidPart& l) { return l.nailedNow && containsPoint(l.outline, n.x, n.y); }))
                    << p.name << " " << t.what << " nail at " << n.x << ", " << n.y << " lies on no board it nails";
        }
    }
}

TEST(ElementPlan, RefusesAnElementOffTheTableAndAUnitTheMachineLacks) {
    Machine small = defaultMachine();
    small.tableMax.x = 2.0;  // the 2.4 m wall, placed at x = 1 m, reaches past it
    PlanSettings s;
    s.costs = "euclidean";
    EXPECT_THROW(planElementFile(testWall(), small, s), InputError);
    Machine oneUnit = defaultMachine();
    oneUnit.units.resize(1);
    EXPECT_THROW(planElementFile(testWall(), oneUnit, s), InputError);
}

TEST(ElementPlan, GoesAroundAProtectionZoneThatStraightMovesWouldCross) {
    FrameRules rules;
    rules.kind = FrameKind::Wall;
    Element e = elementFromFrame(FrameGenerator(rules).frame(7, 0), "wall with a box");
    // A flush box in the first bay, clear of every nail: a move from the foot of one stud to the
    // head of the next at travel height must go around it.
    ElementZone zone;
    zone.kind = ZoneKind::Protection;
    zone.layer = LayerId{ElementSide::Inside, 1};
    zone.outline = {{0.145, 0.3, 0}, {0.5225, 0.3, 0}, {0.5225, 2.2, 0}, {0.145, 2.2, 0}};
    for (const NailLine& l : e.nailLines)
        for (const Nail& n : l.nails) ASSERT_FALSE(containsPoint(zone.outline, n.position.x, n.position.y)) << n.position.x << ", " << n.position.y;
    e.zones.push_back(zone);
    PlanSettings s;
    s.costs = "oracle";
    const ElementPlan plan = planElement(e, defaultMachine(), s);
    const PhasePlan& layer = plan.phases.back();
    ASSERT_EQ(layer.name, "PLI1");
    EXPECT_GT(layer.matrix->detourPairs(), 0);
    EXPECT_TRUE(layer.check.valid);
    const std::vector<PhaseCostComparison> rows = compareStraightMoves(plan);
    ASSERT_EQ(rows.size(), plan.phases.size());
    EXPECT_NEAR(rows.back().pathCostMoves, layer.result.cost - layer.passCost, 1e-9);
    EXPECT_GT(rows.back().straightMoves, 0);
    EXPECT_NE(straightMovesMarkdown(plan, rows).find("| PLI1 |"), std::string::npos);
}

TEST(ElementPlan, ContinuesAfterAJamMidLineAndACancelledLineSettingEveryOwedNailOnce) {
    const ElementPlan& plan = wallPlan();
    const PhasePlan& inside = plan.phases[1];
    ElementDisruption d;
    d.phase = 1;
    d.time = 0.45 * inside.trajectory.duration();
    // Recounted from the trajectory: the shots begun by then, the first of them failed.
    std::vector<Point3> shotBefore;
    int failedTask = 0;
    for (const TrajectorySegment& s : inside.trajectory.segments())
        if (s.kind == SegmentKind::Nail && s.startTime < d.time) {
            if (shotBefore.empty()) failedTask = s.node;
            shotBefore.push_back(s.from);
        }
    ASSERT_GT(shotBefore.size(), 2u);
    const std::vector<Point3>& failedLine = inside.tasks[static_cast<size_t>(failedTask - 1)].nails;
    const int failedNail = static_cast<int>(std::find_if(failedLine.begin(), failedLine.end(), [&](const Point3& p) { return sameStitchPoint(p, shotBefore.front()); }) -
                                            failedLine.begin());
    d.failedNails = {{failedTask, failedNail}};
    // A task no nail of which was shot yet is cancelled.
    int cancelled = 0;
    for (int t = static_cast<int>(inside.tasks.size()); t >= 1 && !cancelled; --t) {
        bool untouched = true;
        for (const Point3& n : inside.tasks[static_cast<size_t>(t - 1)].nails)
            for (const Point3& s : shotBefore) untouched = untouched && !sameStitchPoint(n, s);
        if (untouched) cancelled = t;
    }
    ASSERT_GT(cancelled, 0);
    d.cancelledTasks = {cancelled};
    const ElementPlan continued = continueElementPlan(plan, d);
    ASSERT_EQ(continued.phases.size(), 2u);
    const PhasePlan& rest = continued.phases[0];
    EXPECT_EQ(rest.name, "PLI1");
    EXPECT_TRUE(rest.check.valid) << rest.check.problem;
    EXPECT_TRUE(rest.origin.has_value());
    // Shots before (but the failed one) and after are every nail of the phase but the cancelled task's, once each.
    std::vector<Point3> shot(shotBefore.begin() + 1, shotBefore.end()), owed;
    for (const TrajectorySegment& s : rest.trajectory.segments())
        if (s.kind == SegmentKind::Nail) shot.push_back(s.from);
    for (size_t t = 0; t < inside.tasks.size(); ++t)
        if (static_cast<int>(t) + 1 != cancelled) owed.insert(owed.end(), inside.tasks[t].nails.begin(), inside.tasks[t].nails.end());
    EXPECT_EQ(micrometres(shot), micrometres(owed));
    // It starts where the tool stopped, with no more nails than the magazine held, and the next phase follows.
    const Point3 start = rest.trajectory.startPosition();
    EXPECT_TRUE(std::any_of(inside.trajectory.segments().begin(), inside.trajectory.segments().end(),
                            [&](const TrajectorySegment& s) { return s.startTime < d.time && sameStitchPoint(s.to, start); }));
    EXPECT_LE(rest.result.solution.tours.front().nailsLoaded(), rest.startMagazine);
    EXPECT_LE(rest.startMagazine, rest.unit.magazineNails);
    // A line added at the same stop is nailed too, each of its nails once.
    ElementDisruption more = d;
    ElementTask added;
    added.what = "added line";
    const Point3 a = inside.tasks.front().nails.front();
    for (int k = 0; k < 4; ++k) added.nails.push_back({a.x + 0.3, a.y + 0.1 + 0.15 * k, a.z});
    more.addedTasks = {added};
    const ElementPlan withLine = continueElementPlan(plan, more);
    std::vector<Point3> after(shotBefore.begin() + 1, shotBefore.end());
    for (const TrajectorySegment& s : withLine.phases.front().trajectory.segments())
        if (s.kind == SegmentKind::Nail) after.push_back(s.from);
    std::vector<Point3> owedMore = owed;
    owedMore.insert(owedMore.end(), added.nails.begin(), added.nails.end());
    EXPECT_EQ(micrometres(after), micrometres(owedMore));
    EXPECT_EQ(continued.phases[1].name, "PLA1");
    EXPECT_EQ(continued.phases[1].instance->totalNails(), plan.phases[2].instance->totalNails());
}

TEST(ElementPlan, RefusesADisruptionThatDoesNotFit) {
    const ElementPlan& plan = wallPlan();
    ElementDisruption d;
    d.phase = 7;
    EXPECT_THROW(continueElementPlan(plan, d), InputError);
    d.phase = 1;
    d.time = 0;
    d.failedNails = {{1, 0}};  // nothing is shot at 0 s
    EXPECT_THROW(continueElementPlan(plan, d), InputError);
    d.failedNails.clear();
    d.cancelledTasks = {999};
    EXPECT_THROW(continueElementPlan(plan, d), InputError);
    d.cancelledTasks.clear();
    for (int t = 1; t <= plan.phases[1].instance->numTasks(); ++t) d.cancelledTasks.push_back(t);
    EXPECT_THROW(continueElementPlan(plan, d), InputError);
    d.time = -1;
    d.cancelledTasks.clear();
    EXPECT_THROW(continueElementPlan(plan, d), InputError);
}

TEST(ElementPlan, ContinuesAroundAStackSetDownOnTheTable) {
    const ElementPlan& plan = wallPlan();
    const PhasePlan& inside = plan.phases[1];
    ElementDisruption d;
    d.phase = 1;
    d.time = 0.3 * inside.trajectory.duration();
    // A stack set down beside the wall, between the storage and the element, reaching above the travel height.
    const Point3 storage = inside.workcell.storage;
    const double top = inside.workcell.travelHeight + 0.2;
    d.addedBoxes.push_back({{storage.x + 0.2, storage.y - 0.3, 0}, {storage.x + 0.35, storage.y + 0.9, top}, "stack"});
    const ElementPlan continued = continueElementPlan(plan, d);
    const PhasePlan& rest = continued.phases.front();
    EXPECT_TRUE(rest.check.valid) << rest.check.problem;
    ASSERT_EQ(rest.workcell.boxes.size(), inside.workcell.boxes.size() + 1);
    EXPECT_GT(rest.matrix->detourPairs(), 0);
    // A stack on an owed nail is refused by name.
    ElementDisruption over = d;
    const Point3 owed = inside.tasks.back().nails.back();
    over.addedBoxes = {{{owed.x - 0.05, owed.y - 0.05, 0}, {owed.x + 0.05, owed.y + 0.05, 1.5}, "box on a nail"}};
    EXPECT_THROW(continueElementPlan(plan, over), InputError);
}

TEST(ElementPlan, SeededDisruptionsLoseAndDoubleNoNail) {
    const ElementSimulationReport r = simulateElement(wallPlan(), 11, 24);
    EXPECT_EQ(r.disruptions, 24);
    EXPECT_LT(r.refused, 12);
    EXPECT_GT(r.nailsOwed, 300);
    EXPECT_EQ(r.nailsLost, 0);
    EXPECT_EQ(r.nailsDoubled, 0);
    EXPECT_EQ(r.invalidContinuations, 0);
    EXPECT_TRUE(r.passed()) << (r.problems.empty() ? "" : r.problems.front());
}

TEST(ElementPlan, AStopSaysWhichNailsAreSetWhereTheToolIsAndWhatTheMagazineHolds) {
    const ElementPlan& plan = wallPlan();
    const PhasePlan& inside = plan.phases[1];
    const double t = 0.6 * inside.trajectory.duration();
    const ElementStop stop = elementStopAt(plan, 1, t);
    int begun = 0, refills = 0, sinceRefill = 0;
    for (const TrajectorySegment& s : inside.trajectory.segments()) {
        if (!(s.startTime < t)) break;
        if (s.kind == SegmentKind::Nail) ++begun, ++sinceRefill;
        if (s.kind == SegmentKind::Refill) ++refills, sinceRefill = 0;
    }
    EXPECT_EQ(stop.nailsSet(), begun);
    EXPECT_EQ(stop.magazineNails, (refills ? inside.unit.magazineNails : inside.startMagazine) - sinceRefill);
    const nlohmann::json doc = nlohmann::json::parse(elementStopJsonText(plan, stop));
    EXPECT_EQ(doc["schema"], "gantryplan.element_state");
    EXPECT_EQ(doc["nails_set"], begun);
    EXPECT_EQ(doc["nails_owed"], inside.instance->totalNails() - begun);
    EXPECT_THROW(elementStopAt(plan, 1, inside.trajectory.duration() + 1), InputError);
}

TEST(ElementPlan, SaysWhenAUnitThatFiresOnTheFlyIsPlannedWithStops) {
    PlanSettings s;
    s.costs = "euclidean";
    std::vector<std::string> warnings;
    PlanCallbacks callbacks;
    callbacks.warn = [&](const std::string& line) { warnings.push_back(line); };
    planElementFile(testWall(), defaultMachine(), s, callbacks);
    EXPECT_TRUE(warnings.empty());
    Machine flying = defaultMachine();
    flying.units.front().firesOnTheFly = true;  // unit 10: the frame and PLI1
    planElementFile(testWall(), flying, s, callbacks);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("unit 10 fires on the fly"), std::string::npos) << warnings[0];
}
