#include "gantryplan/pipeline/PaperReference.h"

#include <iomanip>
#include <sstream>

namespace gantryplan::paper {

const std::map<std::string, Table2Row>& table2() {
    static const std::map<std::string, Table2Row> rows{
        {"gurobi", {"Gurobi", 20.0429, 0.0, 1.374}},
        {"drl-greedy", {"DRL greedy", 20.4682, 0.0212, 0}},
        {"drl-sampling", {"DRL sampling", 20.4518, 0.0204, 0}},
        {"ga", {"GA", 20.4631, 0.0210, 9.1}},
        {"nn", {"NN", 21.9632, 0.0958, 0}},
    };
    return rows;
}

std::string table2Summary() {
    std::ostringstream os;
    os << std::fixed << "Paper (Table 2): ";
    bool first = true;
    for (const char* key : {"gurobi", "drl-greedy", "drl-sampling", "ga", "nn"}) {
        const Table2Row& r = table2().at(key);
        os << (first ? "" : "; ") << r.method << " " << std::setprecision(4) << r.distance;
        if (r.gap > 0) os << " (" << std::setprecision(2) << 100 * r.gap << " %" << (r.seconds > 0 ? ", " : ")");
        else if (r.seconds > 0) os << " m / ";
        if (r.seconds > 0) os << std::setprecision(r.seconds < 2 ? 3 : 1) << r.seconds << " s" << (r.gap > 0 ? ")" : "");
        first = false;
    }
    os << ".";
    return os.str();
}

const std::map<int, double>& table3Optimum() {
    static const std::map<int, double> rows{{150, 15.6065}, {140, 16.1545}, {130, 16.9889}, {120, 17.2348},
                                            {110, 18.9855}, {100, 20.0429}, {90, 21.0676},  {80, 22.8803},
                                            {70, 25.1728},  {60, 27.2099},  {50, 31.5817}};
    return rows;
}

}  // namespace gantryplan::paper
