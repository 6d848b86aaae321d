#pragma once
// Metres as WUP writes lengths: mm to at most 3 decimals, trailing zeros dropped, no exponent
// ("2822.869", "45", "0"). The writer's numbers and the reader's messages both use it.
#include <cmath>
#include <sstream>
#include <string>

namespace gantryplan {

inline std::string millimetres(double metres) {
    const double v = std::round(metres * 1e6) / 1e3;
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(3);
    os << (v == 0 ? 0.0 : v);  // never "-0"
    std::string s = os.str();
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

}  // namespace gantryplan
