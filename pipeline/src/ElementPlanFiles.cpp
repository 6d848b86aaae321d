// The element plan's summary and files (docs/lines.md "Files").
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/environments/WorkcellMap.h"
#include "gantryplan/highlevel/LineInstance.h"
#include "gantryplan/lowlevel/TrajectoryExport.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/PlanFiles.h"
#include "gantryplan/pipeline/PlanPicture.h"
#include "gantryplan/pipeline/PlanViewer.h"

namespace gantryplan {

namespace {

constexpr double kCsvSampleSeconds = 0.1;
constexpr SegmentKind kKinds[] = {SegmentKind::Travel, SegmentKind::Pass, SegmentKind::Nail, SegmentKind::Approach, SegmentKind::Retract, SegmentKind::Refill};

std::string fileSafe(const std::string& name) {
    std::string out;
    for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
    return out;
}


nlohmann::json phaseJson(const PhasePlan& p) {
    nlohmann::json tasks = nlohmann::json::array(), tours = nlohmann::json::array(), seconds = nlohmann::json::object();
    for (const ElementTask& t : p.tasks) {
        nlohmann::json nails = nlohmann::json::array();
        for (const Point3& n : t.nails) nails.push_back(point3Json(n));
        tasks.push_back({{"what", t.what}, {"nails_m", nails}});
    }
    for (const Tour& tour : p.result.solution.tours) {
        nlohmann::json visits = nlohmann::json::array();
        for (const Visit& v : tour.visits)
            visits.push_back({{"task", v.task}, {"first_nail", v.station}, {"nails", v.nails}, {"toward_first", v.reversed}});
        tours.push_back({{"visits", visits}, {"nails", tour.nailsLoaded()}});
    }
    for (SegmentKind k : kKinds) seconds[toString(k)] = p.trajectory.secondsOf(k);
    seconds["unit_change"] = p.unitChangeSeconds;
    return {{"name", p.name},
            {"unit", {{"code", p.unit.code}, {"name", p.unit.name}}},
            {"turned", p.turned},
            {"work_height_m", p.workHeight},
            {"start_magazine_nails", p.startMagazine},
            {"nails", p.instance->totalNails()},
            {"tasks", tasks},
            {"solver", p.result.stats.solver},
            {"status", toString(p.result.stats.status)},
            {"tours", tours},
            {"cost_s", p.result.cost},
            {"pass_s", p.passCost},
            {"moves_s", p.result.cost - p.passCost},
            {"baselines_s",
             {{"written", p.baselines.written},
              {"written_moves", p.baselines.writtenMoves},
              {"nearest_neighbour", p.baselines.nearestNeighbour},
              {"nearest_neighbour_moves", p.baselines.nearestNeighbourMoves},
              {"moves_lower_bound", p.baselines.movesLowerBound},
              {"unavoidable", p.baselines.unavoidable}}},
            {"path_costs", p.matrix->builder()},
            {"cycle_s", p.trajectory.duration() + p.unitChangeSeconds},
            {"seconds_by_segment", seconds},
            {"check", {{"valid", p.check.valid}, {"poses", p.check.poses}}}};
}

// Each phase in its own panel: the members and boards on the table, the element's tasks as grey lines, each tour's moves dashed
// in its colour, each pass as an arrow in the direction it is nailed.
std::string planSvg(const ElementPlan& plan) {
    static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
    const Machine& m = plan.machine;
    const double tableW = m.tableMax.x - m.tableMin.x, tableH = m.tableMax.y - m.tableMin.y;
    const double width = 1000, scale = (width - 40) / tableW, panel = tableH * scale + 50;
    std::ostringstream os;
    os << std::fixed << std::setprecision(1);
    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << panel * static_cast<double>(plan.phases.size())
       << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    os << "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"5\" markerHeight=\"5\" orient=\"auto\"><path d=\"M0,0 L10,5 "
          "L0,10 z\" fill=\"context-stroke\"/></marker></defs>\n";
    for (size_t k = 0; k < plan.phases.size(); ++k) {
        const PhasePlan& p = plan.phases[k];
        const double top = panel * static_cast<double>(k);
        auto X = [&](double x) { return 20 + (x - m.tableMin.x) * scale; };
        auto Y = [&](double y) { return top + 35 + (m.tableMax.y - y) * scale; };
        os << "<g id=\"phase-" << fileSafe(p.name) << "\">\n<text x=\"20\" y=\"" << top + 20 << "\">"
           << escapeMarkup(plan.elementName) << " — phase " << escapeMarkup(p.name) << " (unit " << p.unit.code
           << "): " << p.result.solution.tours.size() << " tours, " << p.instance->totalNails() << " nails, moves "
           << p.result.cost - p.passCost << " s (as written " << p.baselines.writtenMoves << " s)";
        if (p.unitChangeSeconds > 0) os << "; unit change " << p.unitChangeSeconds << " s";
        os << "</text>\n";
        os << "<rect x=\"" << X(m.tableMin.x) << "\" y=\"" << Y(m.tableMax.y) << "\" width=\"" << tableW * scale << "\" height=\"" << tableH * scale
           << "\" fill=\"none\" stroke=\"#bbb\"/>\n";
        // What lies on the table: members, then the boards laid so far over them (this phase's darker).
        for (const LaidPart& part : p.laid) {
            os << "<polygon points=\"";
            for (const Point3& q : part.outline) os << X(q.x) << "," << Y(q.y) << " ";
            os << "\" fill=\""
               << (!part.board      ? "#d8b98a"
                   : part.nailedNow ? "#ecd9a8"
                                    : "#f4ead2")
               << "\" fill-opacity=\"" << (part.board ? 0.5 : 0.9) << "\" stroke=\"" << (part.board ? "#a08850" : "#8a6a3a")
               << "\" stroke-width=\"0.5\"><title>" << escapeMarkup(part.what) << "</title></polygon>\n";
        }
        for (const BoxObstacle& b : p.workcell.boxes)
            os << "<rect x=\"" << X(b.min.x) << "\" y=\"" << Y(b.max.y) << "\" width=\"" << (b.max.x - b.min.x) * scale << "\" height=\""
               << (b.max.y - b.min.y) * scale << "\" fill=\"#c00\" fill-opacity=\"0.15\" stroke=\"#c00\"><title>" << escapeMarkup(b.label) << "</title></rect>\n";
        for (const ElementTask& t : p.tasks)
            os << "<line x1=\"" << X(t.nails.front().x) << "\" y1=\"" << Y(t.nails.front().y) << "\" x2=\"" << X(t.nails.back().x) << "\" y2=\""
               << Y(t.nails.back().y) << "\" stroke=\"#ccc\" stroke-width=\"4\"><title>" << escapeMarkup(t.what) << "</title></line>\n";
        os << "<circle cx=\"" << X(m.refillStation.x) << "\" cy=\"" << Y(m.refillStation.y) << "\" r=\"5\" fill=\"black\"><title>refill station</title></circle>\n";
        for (size_t ti = 0; ti < p.result.solution.tours.size(); ++ti) {
            const char* colour = kColours[ti % std::size(kColours)];
            Point3 at = m.refillStation;
            std::ostringstream moves;
            moves << std::fixed << std::setprecision(1) << "M" << X(at.x) << "," << Y(at.y);
            for (const Visit& v : p.result.solution.tours[ti].visits) {
                const std::vector<int> st = visitStations(*p.instance, v.task, v.station, v.nails, v.reversed);
                const ElementTask& t = p.tasks[static_cast<size_t>(v.task - 1)];
                const Point3 a = t.nails[static_cast<size_t>(st.front())], b = t.nails[static_cast<size_t>(st.back())];
                moves << " L" << X(a.x) << "," << Y(a.y) << " M" << X(b.x) << "," << Y(b.y);
                os << "<line x1=\"" << X(a.x) << "\" y1=\"" << Y(a.y) << "\" x2=\"" << X(b.x) << "\" y2=\"" << Y(b.y) << "\" stroke=\"" << colour
                   << "\" stroke-width=\"2\" marker-end=\"url(#arrow)\"><title>tour " << ti + 1 << ": " << escapeMarkup(t.what) << ", " << v.nails
                   << " nails</title></line>\n";
                at = b;
            }
            moves << " L" << X(m.refillStation.x) << "," << Y(m.refillStation.y);
            os << "<path d=\"" << moves.str() << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>\n";
        }
        os << "</g>\n";
    }
    os << "</svg>\n";
    return os.str();
}

// The phase in the 3D viewer (docs/viewer.md "Elements"): the members and boards on the table, each
// nail line with its nails (yellow until shot, then their tour's colour) and an arrow per pass in the
// direction nailed, each tour's moves as the trajectory makes them.
std::string phaseHtml(const ElementPlan& plan, const PhasePlan& p) {
    Workcell view = p.workcell;
    view.tasks.clear();
    for (const ElementTask& t : p.tasks) view.tasks.push_back({t.nails[t.nails.size() / 2], static_cast<int>(t.nails.size())});
    std::vector<std::vector<Point3>> paths(p.result.solution.tours.size());
    for (const TrajectorySegment& s : p.trajectory.segments()) {
        if (s.isDwell() || s.tour < 0 || static_cast<size_t>(s.tour) >= paths.size()) continue;
        std::vector<Point3>& path = paths[static_cast<size_t>(s.tour)];
        if (path.empty()) path.push_back(s.from);
        path.push_back(s.to);
    }
    const auto map = buildOccupancyMap(view);
    std::ostringstream legend;
    legend << std::fixed << std::setprecision(1) << p.tasks.size() << " tasks, " << p.instance->totalNails() << " nails, "
           << p.result.solution.tours.size() << " tours; cycle " << p.trajectory.duration() << " s";
    std::vector<std::string> notes{legend.str()};
    if (p.unitChangeSeconds > 0)
        notes.push_back("unit " + std::to_string(p.unit.code) + " made active before it: " + std::to_string(p.unitChangeSeconds) +
                        " s");
    PlanViewScene scene =
        planViewScene(view, *map, paths, p.result.solution, p.trajectory,
                      plan.elementName + " — phase " + p.name + " (unit " + std::to_string(p.unit.code) + ")", notes);
    scene.tasks.clear();  // the lines below stand for them
    for (const LaidPart& part : p.laid)
        scene.solids.push_back({part.what, part.outline, part.zMin, part.zMax, part.board, part.nailedNow});
    for (const ElementTask& t : p.tasks)
        scene.lines.push_back(
            {t.what, t.nails, std::vector<double>(t.nails.size(), -1.0), std::vector<int>(t.nails.size(), -1), {}});
    const std::vector<TrajectorySegment>& segments = p.trajectory.segments();
    for (const PhaseShot& shot : phaseShots(p)) {
        PlanViewLine& line = scene.lines[static_cast<size_t>(shot.task - 1)];
        const TrajectorySegment& s = segments[shot.segment];
        line.shotTimes[static_cast<size_t>(shot.nail)] = s.startTime + s.duration;
        line.shotTours[static_cast<size_t>(shot.nail)] = s.tour;
    }
    for (size_t k = 0; k < p.result.solution.tours.size(); ++k)
        for (const Visit& v : p.result.solution.tours[k].visits) {
            const std::vector<int> st = visitStations(*p.instance, v.task, v.station, v.nails, v.reversed);
            scene.lines[static_cast<size_t>(v.task - 1)].passes.push_back({st.front(), st.back(), static_cast<int>(k)});
        }
    return planHtml(scene);
}

}  // namespace

std::string elementPlanSummary(const ElementPlan& plan) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(1);
    os << "element " << plan.elementName << " on " << plan.machine.describe() << ": " << plan.phases.size() << " phases, " << plan.nails() << " nails";
    if (plan.nailsBlocked) os << " (" << plan.nailsBlocked << " blocked by zones)";
    os << "\n";
    double seconds[std::size(kKinds)] = {};
    double change = 0;
    for (const PhasePlan& p : plan.phases) {
        os << "phase " << p.name << " (unit " << p.unit.code << " " << p.unit.name << "): " << p.tasks.size() << " tasks, " << p.instance->totalNails()
           << " nails, " << p.result.solution.tours.size() << " tours by " << p.result.stats.solver << "; moves " << p.result.cost - p.passCost
           << " s (as written " << p.baselines.writtenMoves << " s, nearest neighbour " << p.baselines.nearestNeighbourMoves << " s, lower bound "
           << p.baselines.movesLowerBound << " s; " << p.baselines.unavoidable << " s of them no order avoids); cycle "
           << p.trajectory.duration() + p.unitChangeSeconds << " s\n";
        for (size_t k = 0; k < std::size(kKinds); ++k) seconds[k] += p.trajectory.secondsOf(kKinds[k]);
        change += p.unitChangeSeconds;
    }
    os << "cycle " << plan.cycleSeconds() << " s:";
    for (size_t k = 0; k < std::size(kKinds); ++k) os << " " << toString(kKinds[k]) << " " << seconds[k] << " s,";
    os << " unit changes " << change << " s\n";
    os << std::setprecision(2) << "planned in " << plan.seconds.total << " s (path costs " << plan.seconds.costs << " s, solve " << plan.seconds.solve
       << " s, stitch " << plan.seconds.stitch << " s, check " << plan.seconds.validate << " s)\n";
    return os.str();
}

std::string elementStopJsonText(const ElementPlan& plan, const ElementStop& stop) {
    const PhasePlan& p = plan.phases.at(stop.phase);
    nlohmann::json tasks = nlohmann::json::array();
    int owed = 0;
    for (size_t t = 1; t < stop.set.size(); ++t) {
        nlohmann::json set = nlohmann::json::array();
        for (char s : stop.set[t]) set.push_back(s != 0), owed += s == 0;
        tasks.push_back({{"task", t}, {"what", p.tasks[t - 1].what}, {"nails_set", set}});
    }
    const nlohmann::json doc{{"schema", kElementStateSchema},
                             {"version", kElementStateSchemaVersion},
                             {"element", plan.elementName},
                             {"phase", p.name},
                             {"time_s", stop.time},
                             {"tool_m", point3Json(stop.tool)},
                             {"magazine_nails", stop.magazineNails},
                             {"nails_set", stop.nailsSet()},
                             {"nails_owed", owed},
                             {"tasks", tasks}};
    return doc.dump(1) + "\n";
}

void writeElementPlanFiles(const ElementPlan& plan, const std::filesystem::path& folder) {
    nlohmann::json phases = nlohmann::json::array();
    std::vector<NamedFile> files;
    for (const PhasePlan& p : plan.phases) {
        phases.push_back(phaseJson(p));
        const std::string stem = fileSafe(p.name);
        files.push_back({stem + ".gcode", trajectoryToGcode(p.trajectory, plan.elementName + " phase " + p.name)});
        files.push_back({stem + ".csv", trajectoryToCsv(p.trajectory, kCsvSampleSeconds)});
        files.push_back({stem + ".html", phaseHtml(plan, p)});
    }
    const nlohmann::json doc{{"schema", kPlanSchema},
                             {"version", kElementPlanSchemaVersion},
                             {"kind", "element"},
                             {"element", {{"file", plan.file}, {"name", plan.elementName}, {"nails_blocked", plan.nailsBlocked}}},
                             {"machine", plan.machine.describe()},
                             {"solver", plan.settings.solver},
                             {"cycle_s", plan.cycleSeconds()},
                             {"phases", phases}};
    files.push_back({"plan.svg", planSvg(plan)});
    files.push_back({"plan.json", doc.dump(1) + "\n"});
    writeFileSetAtomically(folder, files, "plan.json");
}

}  // namespace gantryplan
