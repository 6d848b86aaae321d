#include "gantryplan/highlevel/Solution.h"

#include <sstream>

namespace gantryplan {

int Tour::nailsLoaded() const {
    int sum = 0;
    for (const Visit& v : visits) sum += v.nails;
    return sum;
}

std::string formatSolution(const Solution& solution, bool firstTourFromStart) {
    std::ostringstream os;
    for (size_t k = 0; k < solution.tours.size(); ++k) {
        os << "tour " << (k + 1) << ": " << (k == 0 && firstTourFromStart ? "start" : "0");
        for (const Visit& v : solution.tours[k].visits) {
            os << " -> " << v.task;
            if (v.passThrough) os << "(pass)";
            else os << "(" << v.nails << ")";
        }
        os << " -> 0   [" << solution.tours[k].nailsLoaded() << " nails]\n";
    }
    return os.str();
}

}  // namespace gantryplan
