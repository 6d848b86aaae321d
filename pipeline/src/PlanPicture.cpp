#include "gantryplan/pipeline/PlanPicture.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>

#include "gantryplan/environments/TriangleMesh.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/environments/WorkcellMap.h"

namespace gantryplan {

namespace {
// Each tour's moves joined into one polyline; `move(from, to)` is a move's polyline, from -1 for a
// continued plan's start.
std::vector<std::vector<Point3>> chainTours(const Solution& solution, bool fromStart,
                                            const std::function<const std::vector<Point3>&(int, int)>& move) {
    std::vector<std::vector<Point3>> out;
    for (const Tour& tour : solution.tours) {
        std::vector<Point3> line;
        int at = out.empty() && fromStart ? -1 : 0;
        auto follow = [&](int to) {
            const auto& path = move(at, to);
            for (size_t k = line.empty() ? 0 : 1; k < path.size(); ++k) line.push_back(path[k]);
            at = to;
        };
        for (const Visit& v : tour.visits) follow(v.task);
        follow(0);
        out.push_back(std::move(line));
    }
    return out;
}
}  // namespace

std::vector<std::vector<Point3>> tourPaths(const PathCostMatrix& matrix, const Solution& solution) {
    return chainTours(solution, matrix.hasStart(), [&](int from, int to) -> const std::vector<Point3>& {
        return from < 0 ? matrix.startPath(to) : matrix.path(from, to);
    });
}

std::vector<std::vector<Point3>> tourPaths(const MoveTable& moves, const Solution& solution) {
    return chainTours(solution, false, [&](int from, int to) -> const std::vector<Point3>& { return moves.move(from, to).waypoints; });
}

std::string escapeMarkup(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '&') out += "&amp;";
        else if (c == '"') out += "&quot;";
        else if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') out += '?';  // not allowed in XML
        else out += c;
    }
    return out;
}

namespace {
constexpr double kPixelsPerMetre = 100.0, kMargin = 30.0, kLegendWidth = 230.0;
const char* kTourColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                              "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

// Grey by height: taller is darker.
std::string shade(double zMax, double ceiling) {
    const int g = static_cast<int>(225 - 150 * std::clamp(zMax / std::max(ceiling, 1e-9), 0.0, 1.0));
    std::ostringstream s;
    s << "rgb(" << g << "," << g << "," << g << ")";
    return s.str();
}
}  // namespace

std::string planSvg(const Workcell& w, const std::vector<PlanPanel>& panels, const PlanProgressView* progress) {
    const double width = (w.workspaceMax.x - w.workspaceMin.x) * kPixelsPerMetre;
    const double height = (w.workspaceMax.y - w.workspaceMin.y) * kPixelsPerMetre;
    const double panelWidth = width + 2 * kMargin + kLegendWidth;
    const double totalHeight = std::max(height + 2 * kMargin + 20, 320.0);
    std::vector<FootprintCell> mapCells;  // a real map's cells in the tool's way
    if (w.octomapFile) mapCells = travelBlockingFootprint(*loadOctomapFile(*w.octomapFile), w);
    std::ostringstream s;
    s << std::fixed << std::setprecision(1);
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << panelWidth * panels.size() << "\" height=\"" << totalHeight
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (size_t p = 0; p < panels.size(); ++p) {
        const double ox = p * panelWidth + kMargin, oy = kMargin + 20;
        auto X = [&](double x) { return ox + (x - w.workspaceMin.x) * kPixelsPerMetre; };
        auto Y = [&](double y) { return oy + (w.workspaceMax.y - y) * kPixelsPerMetre; };  // y up
        const PlanPanel& panel = panels[p];
        s << "<g>\n<text x=\"" << ox << "\" y=\"" << kMargin << "\" font-size=\"14\" font-weight=\"bold\">" << escapeMarkup(panel.title)
          << "</text>\n";
        s << "<rect x=\"" << X(w.workspaceMin.x) << "\" y=\"" << Y(w.workspaceMax.y) << "\" width=\"" << width << "\" height=\""
          << height << "\" fill=\"#fbfbf7\" stroke=\"black\"/>\n";
        const double ceiling = w.workspaceMax.z;
        if (!mapCells.empty()) {
            s << "<g fill=\"#777\"><title>occupied map cells at travel height</title>\n";
            for (const FootprintCell& c : mapCells)
                s << "<rect x=\"" << X(c.x - 0.5 * c.size) << "\" y=\"" << Y(c.y + 0.5 * c.size) << "\" width=\""
                  << c.size * kPixelsPerMetre << "\" height=\"" << c.size * kPixelsPerMetre << "\"/>\n";
            s << "</g>\n";
        }
        for (const BoxObstacle& b : w.boxes) {
            const bool blocks = blocksTravel(w, b.min.z, b.max.z);
            s << "<rect x=\"" << X(b.min.x) << "\" y=\"" << Y(b.max.y) << "\" width=\"" << (b.max.x - b.min.x) * kPixelsPerMetre
              << "\" height=\"" << (b.max.y - b.min.y) * kPixelsPerMetre << "\" fill=\"" << shade(b.max.z, ceiling) << "\""
              << (blocks ? " stroke=\"#333\"" : " stroke=\"#888\" stroke-dasharray=\"4 3\" fill-opacity=\"0.5\"") << "><title>"
              << escapeMarkup(b.label) << " (top " << b.max.z << " m)</title></rect>\n";
        }
        for (const CylinderObstacle& c : w.cylinders) {
            const bool blocks = blocksTravel(w, c.zMin, c.zMax);
            s << "<circle cx=\"" << X(c.x) << "\" cy=\"" << Y(c.y) << "\" r=\"" << c.radius * kPixelsPerMetre << "\" fill=\""
              << shade(c.zMax, ceiling) << "\"" << (blocks ? " stroke=\"#333\"" : " stroke=\"#888\" stroke-dasharray=\"4 3\"")
              << "><title>" << escapeMarkup(c.label) << "</title></circle>\n";
        }
        for (const MeshObstacle& m : w.meshes) {  // its plan-view outline (convex hull)
            const bool blocks = blocksTravel(w, m.min.z, m.max.z);
            s << "<polygon points=\"";
            for (const auto& v : planViewHull(m, m.min.z, m.max.z)) s << X(v[0]) << "," << Y(v[1]) << " ";
            s << "\" fill=\"" << shade(m.max.z, ceiling) << "\"" << (blocks ? " stroke=\"#333\"" : " stroke=\"#888\" stroke-dasharray=\"4 3\"")
              << "><title>" << escapeMarkup(m.label) << " (mesh, top " << m.max.z << " m)</title></polygon>\n";
        }
        if (progress) {  // what appeared since the continued plan was made: outlined in red
            s << "<g fill=\"none\" stroke=\"#d00000\" stroke-width=\"2.5\"><title>new obstacles</title>\n";
            for (const BoxObstacle& b : progress->addedBoxes)
                s << "<rect x=\"" << X(b.min.x) << "\" y=\"" << Y(b.max.y) << "\" width=\"" << (b.max.x - b.min.x) * kPixelsPerMetre
                  << "\" height=\"" << (b.max.y - b.min.y) * kPixelsPerMetre << "\"><title>new: " << escapeMarkup(b.label) << "</title></rect>\n";
            for (const CylinderObstacle& c : progress->addedCylinders)
                s << "<circle cx=\"" << X(c.x) << "\" cy=\"" << Y(c.y) << "\" r=\"" << c.radius * kPixelsPerMetre << "\"><title>new: "
                  << escapeMarkup(c.label) << "</title></circle>\n";
            s << "</g>\n";
        }
        if (!w.tasks.empty()) {  // the frame: the box the connections span
            double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
            for (const WorkcellTask& t : w.tasks)
                x0 = std::min(x0, t.position.x), y0 = std::min(y0, t.position.y), x1 = std::max(x1, t.position.x),
                y1 = std::max(y1, t.position.y);
            s << "<rect x=\"" << X(x0) << "\" y=\"" << Y(y1) << "\" width=\"" << (x1 - x0) * kPixelsPerMetre << "\" height=\""
              << (y1 - y0) * kPixelsPerMetre << "\" fill=\"none\" stroke=\"#b08040\" stroke-width=\"3\" opacity=\"0.6\"/>\n";
        }
        for (size_t t = 0; t < panel.tourPaths.size(); ++t) {
            s << "<polyline fill=\"none\" stroke-width=\"2\" stroke-opacity=\"0.85\" stroke=\"" << kTourColours[t % 10] << "\" points=\"";
            for (const Point3& q : panel.tourPaths[t]) s << X(q.x) << "," << Y(q.y) << " ";
            s << "\"/>\n";
        }
        if (progress) {  // work done before this plan (grey, ticked) and cancelled (crossed)
            for (const auto& [id, p] : progress->doneTasks)
                s << "<g><title>task " << id << ": done</title><circle cx=\"" << X(p.x) << "\" cy=\"" << Y(p.y)
                  << "\" r=\"5\" fill=\"#cccccc\" stroke=\"#777\"/><path d=\"M" << X(p.x) - 3 << "," << Y(p.y) << " l2,3 l4,-6\" stroke=\"#333\" fill=\"none\"/></g>\n";
            for (const auto& [id, p] : progress->cancelledTasks)
                s << "<g><title>task " << id << ": cancelled</title><path d=\"M" << X(p.x) - 5 << "," << Y(p.y) - 5 << " l10,10 m0,-10 l-10,10\" stroke=\"#a00\" stroke-width=\"2\"/></g>\n";
        }
        for (size_t i = 0; i < w.tasks.size(); ++i) {
            const WorkcellTask& t = w.tasks[i];
            const int label = progress && i < progress->taskLabels.size() ? progress->taskLabels[i] : static_cast<int>(i) + 1;
            if (label <= 0) continue;  // a placeholder of a continuation with nothing owed
            s << "<circle cx=\"" << X(t.position.x) << "\" cy=\"" << Y(t.position.y) << "\" r=\""
              << 3.0 + 1.2 * std::sqrt(std::max(0, t.demandNails)) << "\" fill=\"#f5c542\" stroke=\"black\"><title>task " << label
              << ": " << t.demandNails << " nails" << (progress ? " owed" : "") << "</title></circle>\n<text x=\"" << X(t.position.x) + 6 << "\" y=\""
              << Y(t.position.y) - 6 << "\">" << label << "</text>\n";
        }
        if (progress && progress->tool) {
            const Point3& p = *progress->tool;
            s << "<g><title>the tool when the plan was continued</title><circle cx=\"" << X(p.x) << "\" cy=\"" << Y(p.y)
              << "\" r=\"7\" fill=\"#ffa500\" stroke=\"#6a4000\" stroke-width=\"2\"/></g>\n<text x=\"" << X(p.x) + 9 << "\" y=\"" << Y(p.y) + 14
              << "\">tool</text>\n";
        }
        s << "<rect x=\"" << X(w.storage.x) - 7 << "\" y=\"" << Y(w.storage.y) - 7
          << "\" width=\"14\" height=\"14\" fill=\"black\"/>\n<text x=\"" << X(w.storage.x) + 9 << "\" y=\"" << Y(w.storage.y) - 9
          << "\">storage</text>\n";
        double ly = oy + 10;
        const double lx = ox + width + 15;
        for (size_t t = 0; t < panel.tourPaths.size(); ++t, ly += 16)
            s << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 20 << "\" y2=\"" << ly - 4 << "\" stroke=\""
              << kTourColours[t % 10] << "\" stroke-width=\"3\"/><text x=\"" << lx + 26 << "\" y=\"" << ly << "\">tour " << t + 1
              << "</text>\n";
        for (const std::string& line : panel.legend) {
            s << "<text x=\"" << lx << "\" y=\"" << ly << "\">" << escapeMarkup(line) << "</text>\n";
            ly += 16;
        }
        s << "<text x=\"" << lx << "\" y=\"" << ly + 8 << "\" fill=\"#555\">grey: obstacles, darker = taller;</text>\n"
          << "<text x=\"" << lx << "\" y=\"" << ly + 22 << "\" fill=\"#555\">dashed: passed over at travel height</text>\n";
        if (progress)
            s << "<text x=\"" << lx << "\" y=\"" << ly + 36 << "\" fill=\"#555\">red: new obstacles; grey dots: done</text>\n"
              << "<text x=\"" << lx << "\" y=\"" << ly + 50 << "\" fill=\"#555\">orange: the tool; tour 1 starts there</text>\n";
        s << "</g>\n";
    }
    s << "</svg>\n";
    return s.str();
}

}  // namespace gantryplan
