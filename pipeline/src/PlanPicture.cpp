#include "pipeline/PlanPicture.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "environments/Workcell.h"
#include "environments/WorkcellMap.h"

namespace gantryplan {

std::vector<std::vector<Point3>> tourPaths(const PathCostMatrix& matrix, const Solution& solution) {
    std::vector<std::vector<Point3>> out;
    for (const Tour& tour : solution.tours) {
        std::vector<Point3> line;
        int at = 0;
        auto follow = [&](int to) {
            const auto& path = matrix.path(at, to);
            for (size_t k = line.empty() ? 0 : 1; k < path.size(); ++k) line.push_back(path[k]);
            at = to;
        };
        for (const Visit& v : tour.visits) follow(v.task);
        follow(0);
        out.push_back(std::move(line));
    }
    return out;
}

std::string escapeMarkup(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '&') out += "&amp;";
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

std::string planSvg(const Workcell& w, const std::vector<PlanPanel>& panels) {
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
        for (size_t i = 0; i < w.tasks.size(); ++i) {
            const WorkcellTask& t = w.tasks[i];
            s << "<circle cx=\"" << X(t.position.x) << "\" cy=\"" << Y(t.position.y) << "\" r=\""
              << 3.0 + 1.2 * std::sqrt(std::max(0, t.demandNails)) << "\" fill=\"#f5c542\" stroke=\"black\"><title>task " << i + 1
              << ": " << t.demandNails << " nails</title></circle>\n<text x=\"" << X(t.position.x) + 6 << "\" y=\""
              << Y(t.position.y) - 6 << "\">" << i + 1 << "</text>\n";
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
        s << "</g>\n";
    }
    s << "</svg>\n";
    return s.str();
}

}  // namespace gantryplan
