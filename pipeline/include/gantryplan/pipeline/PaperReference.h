#pragma once
// The seed paper's published numbers (attention-drl-sdvrp-gantry, Tables 2 and 3), which the
// bench tables print beside ours. Reference values only: nothing is tuned to them.
#include <map>
#include <string>

namespace gantryplan::paper {

// Table 2 on its 100 instances at Q = 100: mean distance (m), gap to Gurobi, time (s).
struct Table2Row {
    std::string method;
    double distance = 0, gap = 0, seconds = 0;  // seconds 0: not reported
};
const std::map<std::string, Table2Row>& table2();  // keys: gurobi, drl-greedy, drl-sampling, ga, nn
std::string table2Summary();                       // one line for the bench table's footer

// Table 3: Gurobi's mean optimum (m) per magazine capacity Q (nails).
const std::map<int, double>& table3Optimum();

}  // namespace gantryplan::paper
