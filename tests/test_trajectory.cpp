// Trajectory stitching, time parameterisation, re-validation and the export formats.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "TourHelpers.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/OracleCostBuilder.h"
#include "gantryplan/costmap/RrtStarCostBuilder.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/lowlevel/ToolCollisionChecker.h"
#include "gantryplan/lowlevel/TrajectoryExport.h"
#include "gantryplan/lowlevel/TrajectoryStitcher.h"
#include "gantryplan/lowlevel/TrajectoryValidator.h"

using namespace gantryplan;

namespace {
double dist(const Point3& a, const Point3& b) { return std::sqrt(std::pow(a.x - b.x, 2) + std::pow(a.y - b.y, 2) + std::pow(a.z - b.z, 2)); }

// Tours that split task 3 between two visits and pass through task 1 once.
std::vector<std::vector<StitchStop>> splitTours(const Workcell& w) {
    std::vector<std::vector<StitchStop>> tours(2);
    const int n = static_cast<int>(w.tasks.size());
    const int d3 = w.tasks[2].demandNails;
    tours[0] = {{2, w.tasks[1].demandNails}, {3, d3 / 2}, {1, 0}};
    tours[1] = {{3, d3 - d3 / 2}, {1, w.tasks[0].demandNails}};
    for (int i = 4; i <= n; ++i) tours[1].push_back({i, w.tasks[static_cast<size_t>(i - 1)].demandNails});
    return tours;
}

struct Stitched {
    Workcell cell;
    PathCostMatrix matrix;
    std::vector<std::vector<StitchStop>> tours;
    Trajectory trajectory;
};

Stitched stitchedMixed(int index) {
    Workcell cell = WorkcellGenerator().generate(WorkcellFamily::Mixed, 123, index);
    PathCostMatrix matrix = OracleCostBuilder().build(cell, {});
    auto tours = splitTours(cell);
    Trajectory trajectory = stitchTrajectory(cell, tours, matrix.paths(), StitchSettings{});
    return Stitched{std::move(cell), std::move(matrix), std::move(tours), std::move(trajectory)};
}

std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    return cells;
}
}  // namespace

TEST(TimeParameterisation, RestToRestMovesMatchHandComputedProfiles) {
    AxisLimits limits;  // 1 m/s and 2 m/s^2 in x
    Trajectory t(Point3{0, 0, 0});
    t.appendMove(SegmentKind::Travel, 1, 0, {1.0, 0, 0}, limits, 0);
    // Trapezoid: 0.5 s ramp up (0.25 m), 0.5 s cruise, 0.5 s ramp down.
    ASSERT_EQ(t.segments().size(), 1u);
    EXPECT_NEAR(t.duration(), 1.5, 1e-12);
    EXPECT_NEAR(t.stateAt(0.5).position.x, 0.25, 1e-12);
    EXPECT_NEAR(t.stateAt(0.75).velocity.x, 1.0, 1e-12);
    // Triangle: 0.1 m never reaches 1 m/s: peak sqrt(0.1 * 2) after sqrt(0.1 / 2) s.
    t.appendMove(SegmentKind::Travel, 2, 0, {1.1, 0, 0}, limits, 0);
    EXPECT_NEAR(t.segments()[1].peakSpeed, std::sqrt(0.2), 1e-12);
    EXPECT_NEAR(t.segments()[1].duration, 2 * std::sqrt(0.05), 1e-12);
    // Diagonal in x and z: z (0.5 m/s, 1 m/s^2) binds; along the diagonal v = 0.5 * sqrt(2).
    t.appendMove(SegmentKind::Approach, 2, 0, {2.1, 0, 1.0}, limits, 0);
    EXPECT_NEAR(t.segments()[2].peakSpeed, 0.5 * std::sqrt(2.0), 1e-12);
    // The speed cap binds below the axis limits.
    t.appendMove(SegmentKind::Approach, 2, 0, {2.1, 0, 0.0}, limits, 0.1);
    EXPECT_NEAR(t.segments()[3].peakSpeed, 0.1, 1e-12);
    // A zero-length move adds nothing.
    t.appendMove(SegmentKind::Travel, 2, 0, {2.1, 0, 0.0}, limits, 0);
    EXPECT_EQ(t.segments().size(), 4u);
}

TEST(TimeParameterisation, StitchedTrajectoryRespectsAxisLimitsAtEverySample) {
    const Stitched s = stitchedMixed(0);
    const AxisLimits limits;
    const auto samples = s.trajectory.sample(0.01);
    ASSERT_GT(samples.size(), 1000u);
    double peak = 0;
    for (const TrajectorySample& q : samples) {
        EXPECT_LE(std::abs(q.velocity.x), limits.maxVelocity.x + 1e-9);
        EXPECT_LE(std::abs(q.velocity.y), limits.maxVelocity.y + 1e-9);
        EXPECT_LE(std::abs(q.velocity.z), limits.maxVelocity.z + 1e-9);
        EXPECT_LE(std::abs(q.acceleration.x), limits.maxAcceleration.x + 1e-9);
        EXPECT_LE(std::abs(q.acceleration.y), limits.maxAcceleration.y + 1e-9);
        EXPECT_LE(std::abs(q.acceleration.z), limits.maxAcceleration.z + 1e-9);
        peak = std::max(peak, std::abs(q.velocity.x));
    }
    EXPECT_GT(peak, 0.5 * limits.maxVelocity.x);  // it does move fast, not trivially slow
    // Finite differences of the positions agree with the reported velocities (no hidden jumps).
    const double h = 1e-4;
    for (double time = 0; time < s.trajectory.duration() - h; time += 0.37) {
        const TrajectoryState a = s.trajectory.stateAt(time), b = s.trajectory.stateAt(time + h);
        EXPECT_LE(dist(a.position, b.position) / h, std::hypot(std::hypot(limits.maxVelocity.x, limits.maxVelocity.y),
                                                               limits.maxVelocity.z) + 1e-6);
        EXPECT_NEAR((b.position.x - a.position.x) / h, 0.5 * (a.velocity.x + b.velocity.x), 1e-3);
    }
}

TEST(Stitching, PreservesTourOrderAndNailCounts) {
    const Stitched s = stitchedMixed(1);
    std::map<int, int> nails;
    std::vector<int> shotOrder;  // task of every visit's run of nail dwells
    int lastTour = -1;
    for (const TrajectorySegment& seg : s.trajectory.segments()) {
        if (seg.kind != SegmentKind::Nail) continue;
        ++nails[seg.node];
        if (shotOrder.empty() || shotOrder.back() != seg.node || lastTour != seg.tour) shotOrder.push_back(seg.node);
        lastTour = seg.tour;
        EXPECT_NEAR(dist(seg.to, s.cell.tasks[static_cast<size_t>(seg.node - 1)].position), 0.0, 1e-12);
    }
    for (size_t i = 0; i < s.cell.tasks.size(); ++i) EXPECT_EQ(nails[static_cast<int>(i) + 1], s.cell.tasks[i].demandNails) << i;
    std::vector<int> expected;
    for (const auto& tour : s.tours)
        for (const StitchStop& stop : tour)
            if (stop.nails > 0) expected.push_back(stop.node);
    EXPECT_EQ(shotOrder, expected);
    // One refill, before the second tour; the trajectory ends on the storage.
    int refills = 0;
    for (const TrajectorySegment& seg : s.trajectory.segments()) refills += seg.kind == SegmentKind::Refill;
    EXPECT_EQ(refills, 1);
    EXPECT_NEAR(dist(s.trajectory.endPosition(), s.cell.storage), 0.0, 1e-12);
    // Travel length equals the tours' cost on the matrix (a pass-through leg included).
    double cost = 0;
    for (const auto& tour : s.tours) {
        int at = 0;
        for (const StitchStop& stop : tour) cost += s.matrix.cost(at, stop.node), at = stop.node;
        cost += s.matrix.cost(at, 0);
    }
    EXPECT_NEAR(s.trajectory.travelLength(), cost, 1e-9);
}

TEST(Stitching, TrajectoryIsContinuousAndInsideTheWorkspace) {
    const Stitched s = stitchedMixed(2);
    const auto samples = s.trajectory.sample(0.02);
    const double vmax = std::sqrt(2.0 + 0.25);
    for (size_t k = 1; k < samples.size(); ++k) {
        const double dt = samples[k].time - samples[k - 1].time;
        ASSERT_GT(dt, 0.0);
        EXPECT_LE(dist(samples[k].position, samples[k - 1].position), vmax * dt + 1e-9) << "jump at " << samples[k].time;
        const Point3& p = samples[k].position;
        EXPECT_TRUE(p.x >= s.cell.workspaceMin.x - 1e-9 && p.x <= s.cell.workspaceMax.x + 1e-9);
        EXPECT_TRUE(p.y >= s.cell.workspaceMin.y - 1e-9 && p.y <= s.cell.workspaceMax.y + 1e-9);
        EXPECT_TRUE(p.z >= s.cell.workspaceMin.z - 1e-9 && p.z <= s.cell.workspaceMax.z + 1e-9);
    }
    EXPECT_NEAR(samples.back().time, s.trajectory.duration(), 1e-12);
}

TEST(Stitching, RejectsStopsAndPathsThatDoNotFit) {
    const Stitched s = stitchedMixed(0);
    EXPECT_THROW(stitchTrajectory(s.cell, {{{99, 1}}}, s.matrix.paths(), {}), InputError);
    auto broken = s.matrix.paths();
    broken[0][1] = {s.cell.travelPoint(0)};
    EXPECT_THROW(stitchTrajectory(s.cell, {{{1, 1}}}, broken, {}), InputError);
    StitchSettings bad;
    bad.limits.maxVelocity.z = 0;
    EXPECT_THROW(stitchTrajectory(s.cell, s.tours, s.matrix.paths(), bad), InputError);
}

TEST(Revalidation, ShippedScenariosPassAndAPathThroughAnObstacleFails) {
    for (const char* name : {"open", "columns", "stacks", "clamps", "mixed", "beams", "map-geb079"}) {
        const Workcell w = readWorkcellFile(std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/scenarios/" + name + "-s123-000.json");
        const bool map = w.octomapFile.has_value();
        const PathCostMatrix m = map ? RrtStarCostBuilder().build(w, {}) : OracleCostBuilder().build(w, {});
        const std::vector<std::vector<StitchStop>> tours = test::toursInTaskOrder(w);
        const Trajectory t = stitchTrajectory(w, tours, m.paths(), {});
        const ToolCollisionChecker realTool(buildOccupancyMap(w), w, 0.0);
        const TrajectoryCheck check = validateTrajectory(t, realTool, AxisLimits{}, 0.25 * realTool.mapResolution());
        EXPECT_TRUE(check.valid) << name << ": " << check.problem;
        EXPECT_GT(check.poses, 1000) << name;
    }
    // The straight line between two tasks of a cluttered cell, where the matrix detours, collides.
    const Workcell w = readWorkcellFile(std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/scenarios/beams-s123-000.json");
    const PathCostMatrix m = OracleCostBuilder().build(w, {});
    int a = -1, b = -1;
    for (int i = 1; i < m.nodes() && a < 0; ++i)
        for (int j = i + 1; j < m.nodes(); ++j)
            if (m.path(i, j).size() > 2) {
                a = i, b = j;
                break;
            }
    ASSERT_GT(a, 0);
    PathTable paths = m.paths();
    paths[static_cast<size_t>(a)][static_cast<size_t>(b)] = {w.travelPoint(a), w.travelPoint(b)};
    const Trajectory t = stitchTrajectory(w, {{{a, 1}, {b, 1}}}, paths, {});
    const ToolCollisionChecker realTool(buildOccupancyMap(w), w, 0.0);
    const TrajectoryCheck check = validateTrajectory(t, realTool, AxisLimits{}, 0.0125);
    EXPECT_FALSE(check.valid);
    EXPECT_NE(check.problem.find("collides"), std::string::npos) << check.problem;
    // Limits tighter than the ones it was timed with are caught too.
    AxisLimits slower;
    slower.maxVelocity = {0.5, 0.5, 0.25};
    const Trajectory ok = stitchTrajectory(w, {{{a, 1}}}, m.paths(), {});
    EXPECT_FALSE(validateTrajectory(ok, realTool, slower, 0.0125).valid);
}

TEST(Exports, CsvParsesBackToTheSamePathAndNailEvents) {
    const Stitched s = stitchedMixed(3);
    const std::string csv = trajectoryToCsv(s.trajectory, 0.05);
    std::stringstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,segment,event,task,tour");
    std::vector<Point3> rows;
    std::vector<double> times;
    std::map<int, int> nails;
    while (std::getline(in, line)) {
        const auto c = splitCsvLine(line);
        ASSERT_EQ(c.size(), 11u) << line;
        times.push_back(std::stod(c[0]));
        rows.push_back({std::stod(c[1]), std::stod(c[2]), std::stod(c[3])});
        if (c[8] == "nail") ++nails[std::stoi(c[9])];
    }
    for (size_t k = 1; k < times.size(); ++k) EXPECT_GE(times[k], times[k - 1]);
    for (size_t i = 0; i < s.cell.tasks.size(); ++i) EXPECT_EQ(nails[static_cast<int>(i) + 1], s.cell.tasks[i].demandNails);
    // Every segment's end point is a row, in order.
    size_t r = 0;
    for (const TrajectorySegment& seg : s.trajectory.segments()) {
        while (r < rows.size() && dist(rows[r], seg.to) > 1e-8) ++r;
        ASSERT_LT(r, rows.size()) << "segment end missing from the CSV";
    }
    EXPECT_NEAR(dist(rows.back(), s.cell.storage), 0.0, 1e-8);
    const nlohmann::json joint = trajectoryToJointTrajectoryJson(s.trajectory, 0.05, "workcell");
    EXPECT_EQ(joint["joint_names"], nlohmann::json({"x", "y", "z"}));
    EXPECT_EQ(joint["points"].size(), rows.size());
    const auto& last = joint["points"].back();
    EXPECT_NEAR(last["time_from_start"]["sec"].get<double>() + 1e-9 * last["time_from_start"]["nanosec"].get<double>(),
                s.trajectory.duration(), 1e-8);
}

TEST(Exports, GcodeParsesBackToTheSamePath) {
    const Stitched s = stitchedMixed(4);
    const std::string gcode = trajectoryToGcode(s.trajectory, "test");
    // A small reader: modal G0/G1 with X/Y/Z words in millimetres, M100 P<task>, M101, G4 P<s>.
    std::stringstream in(gcode);
    std::string line;
    Point3 at{std::nan(""), std::nan(""), std::nan("")};
    std::vector<Point3> moves;
    std::map<int, int> shots;
    int refills = 0;
    double dwell = 0;
    bool started = false;
    const std::regex word("([GXYZFMP])(-?[0-9.]+)");
    while (std::getline(in, line)) {
        line = std::regex_replace(line, std::regex("\\([^)]*\\)"), "");
        std::map<char, double> w;
        std::vector<double> g;
        for (auto it = std::sregex_iterator(line.begin(), line.end(), word); it != std::sregex_iterator(); ++it) {
            const char letter = (*it)[1].str()[0];
            const double value = std::stod((*it)[2].str());
            if (letter == 'G') g.push_back(value);
            else w[letter] = value;
        }
        const bool motion = std::find(g.begin(), g.end(), 0.0) != g.end() || std::find(g.begin(), g.end(), 1.0) != g.end();
        if (motion) {
            if (w.count('X')) at.x = w['X'] / 1000;
            if (w.count('Y')) at.y = w['Y'] / 1000;
            if (w.count('Z')) at.z = w['Z'] / 1000;
            if (started) moves.push_back(at);
            started = true;
        }
        if (std::find(g.begin(), g.end(), 4.0) != g.end()) dwell += w['P'];
        if (w.count('M') && w['M'] == kNailShotMCode) ++shots[static_cast<int>(w['P'])];
        if (w.count('M') && w['M'] == kRefillMCode) ++refills;
    }
    std::vector<Point3> expected;
    double expectedDwell = 0;
    for (const TrajectorySegment& seg : s.trajectory.segments()) {
        if (seg.isDwell()) expectedDwell += seg.duration;
        else expected.push_back(seg.to);
    }
    ASSERT_EQ(moves.size(), expected.size());
    for (size_t k = 0; k < moves.size(); ++k) EXPECT_LT(dist(moves[k], expected[k]), 1e-6) << k;
    for (size_t i = 0; i < s.cell.tasks.size(); ++i) EXPECT_EQ(shots[static_cast<int>(i) + 1], s.cell.tasks[i].demandNails);
    EXPECT_EQ(refills, 1);
    EXPECT_NEAR(dwell, expectedDwell, 1e-6);
}
