#include "gantryplan/environments/Frame.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/WorkspaceLayout.h"

namespace gantryplan {

std::string toString(FrameKind kind) {
    switch (kind) {
        case FrameKind::Floor: return "floor";
        case FrameKind::Wall: return "wall";
        case FrameKind::Multi: return "multi";
    }
    return "?";
}

FrameKind parseFrameKind(const std::string& text) {
    for (FrameKind k : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi})
        if (toString(k) == text) return k;
    throw InputError("frame kind (--frame) '" + text + "' is not one of floor, wall, multi");
}

std::string toString(MemberKind kind) {
    switch (kind) {
        case MemberKind::HeaderJoist: return "header-joist";
        case MemberKind::Joist: return "joist";
        case MemberKind::Blocking: return "blocking";
        case MemberKind::BottomPlate: return "bottom-plate";
        case MemberKind::TopPlate: return "top-plate";
        case MemberKind::CapPlate: return "cap-plate";
        case MemberKind::Stud: return "stud";
        case MemberKind::KingStud: return "king-stud";
        case MemberKind::JackStud: return "jack-stud";
        case MemberKind::Header: return "header";
        case MemberKind::Sill: return "sill";
        case MemberKind::Cripple: return "cripple";
        case MemberKind::Noggin: return "noggin";
    }
    return "?";
}

std::string toString(ConnectionType type) {
    switch (type) {
        case ConnectionType::JoistToHeader: return "joist-header";
        case ConnectionType::StrongJoistToHeader: return "strong-joist-header";
        case ConnectionType::BlockingToJoist: return "blocking-joist";
        case ConnectionType::JoistPlies: return "joist-plies";
        case ConnectionType::StudToPlate: return "stud-plate";
        case ConnectionType::KingToHeader: return "king-header";
        case ConnectionType::JackToKing: return "jack-king";
        case ConnectionType::CrippleToHeader: return "cripple-header";
        case ConnectionType::CrippleToSill: return "cripple-sill";
        case ConnectionType::SillToJack: return "sill-jack";
        case ConnectionType::NogginToStud: return "noggin-stud";
        case ConnectionType::CapToTopPlate: return "cap-top-plate";
    }
    return "?";
}

std::vector<ConnectionType> allConnectionTypes() {
    return {ConnectionType::JoistToHeader,   ConnectionType::StrongJoistToHeader, ConnectionType::BlockingToJoist,
            ConnectionType::JoistPlies,      ConnectionType::StudToPlate,         ConnectionType::KingToHeader,
            ConnectionType::JackToKing,      ConnectionType::CrippleToHeader,     ConnectionType::CrippleToSill,
            ConnectionType::SillToJack,      ConnectionType::NogginToStud,        ConnectionType::CapToTopPlate};
}

FrameBox Frame::bounds() const {
    if (frames.empty()) return {};
    if (frames.size() == 1) return frames.front();
    double x0 = frames[0].min.x, y0 = frames[0].min.y, x1 = frames[0].maxX(), y1 = frames[0].maxY();
    for (const FrameBox& b : frames) {
        x0 = std::min(x0, b.min.x), y0 = std::min(y0, b.min.y);
        x1 = std::max(x1, b.maxX()), y1 = std::max(y1, b.maxY());
    }
    return FrameBox{FrameKind::Multi, Point3{x0, y0, 0.0}, x1 - x0, y1 - y0};
}

void Frame::translate(double dx, double dy) {
    auto move = [&](Point3& p) { p.x += dx, p.y += dy; };
    for (FrameBox& b : frames) move(b.min);
    for (FrameMember& m : members) move(m.start), move(m.end);
    for (FrameConnection& t : tasks) move(t.position);
    for (FrameBay& bay : bays) {
        bay.x0 += dx, bay.x1 += dx, bay.y0 += dy, bay.y1 += dy;
        for (double& y : bay.crossings) y += dy;
    }
}

void Frame::append(const Frame& other) {
    const int memberOffset = static_cast<int>(members.size()), frameOffset = static_cast<int>(frames.size());
    frames.insert(frames.end(), other.frames.begin(), other.frames.end());
    for (FrameMember m : other.members) {
        m.frame += frameOffset;
        members.push_back(m);
    }
    for (FrameConnection t : other.tasks) {
        for (int& id : t.members)
            if (id >= 0) id += memberOffset;
        t.frame += frameOffset;
        tasks.push_back(t);
    }
    bays.insert(bays.end(), other.bays.begin(), other.bays.end());
}

int Frame::totalDemand() const {
    int total = 0;
    for (const FrameConnection& t : tasks) total += t.demandNails;
    return total;
}

int Frame::count(ConnectionType type) const {
    return static_cast<int>(std::count_if(tasks.begin(), tasks.end(), [&](const FrameConnection& t) { return t.type == type; }));
}

Instance frameToInstance(const Frame& frame, const std::string& name) {
    std::vector<Point3> nodes{frame.storage};
    std::vector<int> demands;
    std::string strengthened;
    bool onlyJoistEnds = true;
    for (size_t i = 0; i < frame.tasks.size(); ++i) {
        nodes.push_back(frame.tasks[i].position);
        demands.push_back(frame.tasks[i].demandNails);
        if (frame.tasks[i].strengthened()) strengthened += (strengthened.empty() ? "" : ",") + std::to_string(i + 1);
        onlyJoistEnds &= frame.tasks[i].type == ConnectionType::JoistToHeader || frame.tasks[i].strengthened();
    }
    auto fmt = [](double v) {
        std::ostringstream os;
        os.precision(17);
        os << v;
        return os.str();
    };
    const FrameBox box = frame.bounds();
    std::map<std::string, std::string> meta{
        {"generator", frame.generator},
        {"workspace_m", fmt(frame.workspaceWidth) + "x" + fmt(frame.workspaceDepth)},
        {"frame_min_m", fmt(box.min.x) + "," + fmt(box.min.y)},
        {"frame_size_m", fmt(box.width) + "x" + fmt(box.depth)},
        {"strengthened_tasks", strengthened},
    };
    // Only frames beyond the paper's carry these: its instance files stay as they were.
    if (!onlyJoistEnds) {
        std::string counts;
        for (ConnectionType type : allConnectionTypes())
            if (const int n = frame.count(type)) counts += (counts.empty() ? "" : ",") + toString(type) + "=" + std::to_string(n);
        meta["connection_counts"] = counts;
        std::string types;
        for (const FrameConnection& t : frame.tasks) types += (types.empty() ? "" : ",") + toString(t.type);
        meta["connection_types"] = types;  // one per task, in task order
    }
    if (frame.frames.size() > 1) {
        std::string boxes;
        for (const FrameBox& b : frame.frames)
            boxes += (boxes.empty() ? "" : ";") + toString(b.kind) + ":" + fmt(b.min.x) + "," + fmt(b.min.y) + "," + fmt(b.width) + "x" + fmt(b.depth);
        meta["frame_boxes_m"] = boxes;
    }
    return Instance::fromCoordinates(name, nodes, demands, frame.capacityNails, 2).withMetadata(meta);
}

Instance generatedFrameInstance(const Frame& frame, const std::string& name, std::uint64_t seed, int index,
                                const WorkspaceRules& workspace, std::map<std::string, std::string> entries) {
    Instance inst = frameToInstance(frame, name);
    auto meta = inst.metadata();
    meta["seed"] = std::to_string(seed);
    meta["index"] = std::to_string(index);
    meta["frame_placement"] = toString(workspace.framePlacement);
    meta["storage_placement"] = toString(workspace.storagePlacement);
    for (auto& [key, value] : entries) meta[key] = std::move(value);
    return inst.withMetadata(std::move(meta));
}

}  // namespace gantryplan
