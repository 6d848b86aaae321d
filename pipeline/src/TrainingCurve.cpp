#include "gantryplan/pipeline/TrainingCurve.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "gantryplan/core/Csv.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/pipeline/PlanPicture.h"

namespace gantryplan {

namespace {
struct Range {
    double lo = 0, hi = 0;
};

// An axis over [lo, hi] with ticks at 1, 2 or 5 times a power of ten, about `count` of them.
struct Axis {
    double lo = 0, hi = 1, step = 1;
    int decimals = 0;
    std::vector<double> ticks;
};

Axis niceAxis(Range r, int count) {
    if (!(r.hi > r.lo)) {  // one value: give it some room
        const double pad = r.lo == 0 ? 1.0 : 0.1 * std::fabs(r.lo);
        r.lo -= pad, r.hi += pad;
    }
    const double raw = (r.hi - r.lo) / count, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    Axis a;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if ((a.step = m * magnitude) >= raw) break;
    a.lo = std::floor(r.lo / a.step + 1e-9) * a.step;
    a.hi = std::ceil(r.hi / a.step - 1e-9) * a.step;
    a.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(a.step) + 1e-9)));
    for (long k = std::lround(a.lo / a.step); k <= std::lround(a.hi / a.step); ++k) a.ticks.push_back(k * a.step);
    return a;
}

std::string fixed(double value, int decimals) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(decimals) << (std::fabs(value) < 1e-12 ? 0.0 : value);
    return s.str();
}

struct Series {
    std::string name, label, colour;
    std::vector<std::pair<double, double>> points;  // (step, value), finite only
};

Range valueRange(const std::vector<std::pair<double, double>>& points) {
    Range r{points.front().second, points.front().second};
    for (const auto& p : points) r.lo = std::min(r.lo, p.second), r.hi = std::max(r.hi, p.second);
    return r;
}

constexpr double kWidth = 760, kLeft = 80, kRight = 24, kTop = 44, kPanelHeight = 200, kPanelGap = 56;

// One panel: frame, ticks with labels on both axes, the series' line and its best (lowest) point.
void drawPanel(std::ostringstream& s, const Series& series, const Axis& steps, double top, const std::string& emptyNote) {
    const double plotWidth = kWidth - kLeft - kRight, bottom = top + kPanelHeight;
    s << "<rect x=\"" << kLeft << "\" y=\"" << top << "\" width=\"" << plotWidth << "\" height=\"" << kPanelHeight
      << "\" fill=\"#fcfcfc\" stroke=\"#444\"/>\n";
    auto X = [&](double step) { return kLeft + (step - steps.lo) / (steps.hi - steps.lo) * plotWidth; };
    for (double t : steps.ticks)
        s << "<line x1=\"" << X(t) << "\" y1=\"" << bottom << "\" x2=\"" << X(t) << "\" y2=\"" << bottom + 5
          << "\" stroke=\"#444\"/><text x=\"" << X(t) << "\" y=\"" << bottom + 18 << "\" text-anchor=\"middle\">"
          << fixed(t, steps.decimals) << "</text>\n";
    s << "<text x=\"" << 18 << "\" y=\"" << top + kPanelHeight / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 "
      << top + kPanelHeight / 2 << ")\">" << escapeMarkup(series.label) << "</text>\n";
    if (series.points.empty()) {
        s << "<text x=\"" << kLeft + plotWidth / 2 << "\" y=\"" << top + kPanelHeight / 2 << "\" text-anchor=\"middle\" fill=\"#777\">"
          << escapeMarkup(emptyNote) << "</text>\n";
        return;
    }
    const Axis values = niceAxis(valueRange(series.points), 5);
    auto Y = [&](double v) { return bottom - (v - values.lo) / (values.hi - values.lo) * kPanelHeight; };
    for (double t : values.ticks)
        s << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << Y(t) << "\" x2=\"" << kLeft + plotWidth << "\" y2=\"" << Y(t)
          << "\" stroke=\"#e4e4e4\"/><text x=\"" << kLeft - 8 << "\" y=\"" << Y(t) + 4 << "\" text-anchor=\"end\">"
          << fixed(t, values.decimals) << "</text>\n";
    s << "<polyline class=\"series " << series.name << "\" fill=\"none\" stroke=\"" << series.colour
      << "\" stroke-width=\"1.5\" points=\"";
    for (size_t i = 0; i < series.points.size(); ++i)
        s << (i ? " " : "") << X(series.points[i].first) << "," << Y(series.points[i].second);
    s << "\"/>\n";
    const auto best = std::min_element(series.points.begin(), series.points.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    s << "<circle cx=\"" << X(best->first) << "\" cy=\"" << Y(best->second) << "\" r=\"3.5\" fill=\"" << series.colour
      << "\"/><text x=\"" << kLeft + plotWidth - 8 << "\" y=\"" << top + 16 << "\" text-anchor=\"end\" fill=\"#333\">lowest "
      << fixed(best->second, values.decimals + 1) << " at step " << fixed(best->first, 0) << "</text>\n";
}
}  // namespace

TrainingLog readTrainingLog(const std::filesystem::path& path) {
    const CsvTable table = CsvTable::read(path);
    TrainingLog log{path.string(), {}};
    const char* names[] = {"step", "instances", "elapsed_s", "instances_per_s", "train_cost", "baseline_cost", "val_greedy_cost", "val_gap"};
    size_t column[8];
    for (size_t c = 0; c < 8; ++c) column[c] = table.requireColumn(names[c]);
    for (size_t r = 0; r < table.rows(); ++r) {
        double value[8];
        for (size_t c = 0; c < 8; ++c) {
            value[c] = table.number(r, column[c]);
            const std::string where = log.file + ": line " + std::to_string(table.lineOf(r)) + ", column '" + names[c] + "': '" +
                                      table.cell(r, column[c]) + "'";
            if (std::isinf(value[c])) throw InputError(where + " is not a number");
            const bool count = c < 2;  // step and instances are whole, known counts
            if (count && (std::isnan(value[c]) || value[c] < 0 || value[c] != std::floor(value[c])))
                throw InputError(where + " is not a count");
        }
        log.rows.push_back({static_cast<long long>(value[0]), static_cast<long long>(value[1]), value[2], value[3], value[4], value[5],
                            value[6], value[7]});
    }
    if (log.rows.empty()) throw InputError(log.file + ": no data rows after the header");
    return log;
}

std::string trainingCurveSvg(const TrainingLog& log, const std::string& title) {
    Series train{"train", "train cost (m)", "#1f77b4", {}};
    Series gap{"validation", "validation gap (%)", "#d62728", {}};
    Series cost{"validation", "validation cost (m)", "#d62728", {}};
    Range steps{1e300, -1e300};
    for (const TrainingLogRow& r : log.rows) {
        const double step = static_cast<double>(r.step);
        steps.lo = std::min(steps.lo, step), steps.hi = std::max(steps.hi, step);
        if (std::isfinite(r.trainCost)) train.points.emplace_back(step, r.trainCost);
        if (std::isfinite(r.validationGap)) gap.points.emplace_back(step, 100 * r.validationGap);
        if (std::isfinite(r.validationCost)) cost.points.emplace_back(step, r.validationCost);
    }
    const Series& validation = gap.points.empty() ? cost : gap;
    const Axis stepAxis = niceAxis(steps, 6);
    const double height = kTop + 2 * kPanelHeight + kPanelGap + 50;
    std::ostringstream s;
    s << std::fixed << std::setprecision(1);
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    s << "<text x=\"" << kLeft << "\" y=\"24\" font-size=\"14\" font-weight=\"bold\">" << escapeMarkup(title) << "</text>\n";
    drawPanel(s, train, stepAxis, kTop, "no train cost in this log");
    drawPanel(s, validation, stepAxis, kTop + kPanelHeight + kPanelGap, "no validation in this log");
    s << "<text x=\"" << kLeft + (kWidth - kLeft - kRight) / 2 << "\" y=\"" << height - 10 << "\" text-anchor=\"middle\">step</text>\n";
    s << "</svg>\n";
    return s.str();
}

}  // namespace gantryplan
