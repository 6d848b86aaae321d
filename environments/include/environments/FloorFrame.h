#pragma once
// Plan-view geometry of the paper's floor frame (§4.1): a rectangular gantry workspace with its
// origin at the lower-left corner, two header pairs (bottom at y = frameMin.y, top at
// y = frameMin.y + joistLength) joined by cross joists, one connection task at each end of each
// cross joist, and the nail storage location on the workspace boundary. Metres throughout.
#include <vector>

#include "core/Point3.h"

namespace gantryplan {

struct ConnectionTask {
    Point3 position;           // z = 0 (the connection plane)
    int demandNails = 0;
    bool strengthened = false; // corner or mid-span joint: strengthenedFactor x the standard demand
    int joist = 0;             // 0-based cross-joist index, left to right
    bool topHeader = false;
};

struct FloorFrame {
    double workspaceWidth = 0.0;   // along x
    double workspaceDepth = 0.0;   // along y
    Point3 frameMin;               // lower-left of the frame's bounding box
    double frameWidth = 0.0;       // distance between the outermost cross joists
    double joistLength = 0.0;      // cross-joist length = distance between the headers
    std::vector<double> joistX;    // x of every cross joist
    Point3 storage;                // depot
    std::vector<ConnectionTask> tasks;  // bottom header left to right, then top header left to right
    int capacityNails = 0;
};

}  // namespace gantryplan
