#include "gantryplan/lowlevel/TrajectoryExport.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace gantryplan {

namespace {
const char* eventAt(const Trajectory& trajectory, const TrajectorySample& s) {
    if (!s.segmentStart || s.segment < 0) return "";
    const SegmentKind kind = trajectory.segments()[static_cast<size_t>(s.segment)].kind;
    return kind == SegmentKind::Nail ? "nail" : kind == SegmentKind::Refill ? "refill" : "";
}
}  // namespace

std::string trajectoryToCsv(const Trajectory& trajectory, double dt) {
    std::ostringstream out;
    out << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,segment,event,task,tour\n" << std::setprecision(10);
    for (const TrajectorySample& s : trajectory.sample(dt)) {
        const TrajectorySegment* seg = s.segment >= 0 ? &trajectory.segments()[static_cast<size_t>(s.segment)] : nullptr;
        out << s.time << "," << s.position.x << "," << s.position.y << "," << s.position.z << "," << s.velocity.x << ","
            << s.velocity.y << "," << s.velocity.z << "," << (seg ? toString(seg->kind) : "") << "," << eventAt(trajectory, s)
            << "," << (seg ? seg->node : 0) << "," << (seg ? seg->tour + 1 : 0) << "\n";
    }
    return out.str();
}

nlohmann::json trajectoryToJointTrajectoryJson(const Trajectory& trajectory, double dt, const std::string& frameId) {
    nlohmann::json points = nlohmann::json::array(), events = nlohmann::json::array();
    for (const TrajectorySample& s : trajectory.sample(dt)) {
        const double sec = std::floor(s.time);
        points.push_back({{"positions", {s.position.x, s.position.y, s.position.z}},
                          {"velocities", {s.velocity.x, s.velocity.y, s.velocity.z}},
                          {"accelerations", {s.acceleration.x, s.acceleration.y, s.acceleration.z}},
                          {"effort", nlohmann::json::array()},
                          {"time_from_start",
                           {{"sec", static_cast<long long>(sec)},
                            {"nanosec", std::min(999999999LL, static_cast<long long>(std::llround((s.time - sec) * 1e9)))}}}});
        if (const std::string e = eventAt(trajectory, s); !e.empty())
            events.push_back({{"event", e}, {"time_s", s.time}, {"task", trajectory.segments()[static_cast<size_t>(s.segment)].node},
                              {"point", points.size() - 1}});
    }
    return {{"schema", kJointTrajectorySchema},
            {"version", kJointTrajectorySchemaVersion},
            {"header", {{"frame_id", frameId}, {"stamp", {{"sec", 0}, {"nanosec", 0}}}}},
            {"joint_names", {"x", "y", "z"}},
            {"points", points},
            {"events", events}};
}

std::string trajectoryToGcode(const Trajectory& trajectory, const std::string& title, bool fromToolPosition) {
    std::ostringstream g;
    g << std::fixed << std::setprecision(3);
    auto mm = [](double metres) { return metres * 1000.0; };
    g << "(gantryplan program: " << title << ")\n"
      << "(duration " << std::setprecision(1) << trajectory.duration() << " s, path " << trajectory.pathLength() << " m)\n"
      << std::setprecision(3) << "(M" << kNailShotMCode << " P<task> = fire one nail; M" << kRefillMCode
      << " = refill the magazine; G4 P<s> = dwell in seconds)\n"
      << "G21 G90 G94 G61 (mm, absolute, feed per minute, exact stop)\n";
    const Point3& s0 = trajectory.startPosition();
    if (fromToolPosition)
        g << "(continues from where the tool is: X" << mm(s0.x) << " Y" << mm(s0.y) << " Z" << mm(s0.z) << ")\n";
    else
        g << "G0 X" << mm(s0.x) << " Y" << mm(s0.y) << " Z" << mm(s0.z) << " (start at the storage)\n";
    int tour = -1, lastTask = -1;
    bool blending = false;
    for (const TrajectorySegment& s : trajectory.segments()) {
        if (s.tour != tour) {
            tour = s.tour;
            g << "(tour " << tour + 1 << ")\n";
        }
        switch (s.kind) {
            case SegmentKind::Refill: g << "M" << kRefillMCode << " (refill at the storage)\nG4 P" << s.duration << "\n"; break;
            case SegmentKind::Nail:
                if (lastTask != s.node) g << "(task " << s.node << ")\n";
                lastTask = s.node;
                g << "M" << kNailShotMCode << " P" << s.node << "\nG4 P" << s.duration << "\n";
                break;
            case SegmentKind::Retract:
                g << "G0 Z" << mm(s.to.z) << "\n";
                lastTask = -1;
                break;
            case SegmentKind::Approach:
            case SegmentKind::Pass:
            case SegmentKind::Halt:
            case SegmentKind::Travel: {
                if (s.profile == SegmentProfile::ConstantAcceleration) {
                    // A blended move is programmed as its polyline: each corner it rounds, then
                    // where it comes to rest; the controller blends within the stated tolerance.
                    const Point3 v = s.endVelocity();
                    const bool rests = std::abs(v.x) + std::abs(v.y) + std::abs(v.z) < 1e-9;
                    if (!s.corner && !rests) break;
                    const bool blends = s.blendTolerance > 0;
                    if (blends != blending) {
                        if (blends) g << "G64 P" << mm(s.blendTolerance) << " (blend corners)\n";
                        else g << "G61 (exact stop)\n";
                        blending = blends;
                    }
                    const Point3 target = s.corner ? *s.corner : s.to;
                    g << "G1 X" << mm(target.x) << " Y" << mm(target.y) << " Z" << mm(target.z) << " F" << std::setprecision(0)
                      << mm(std::max(s.peakSpeed, 1e-3)) * 60.0 << std::setprecision(3) << "\n";
                    break;
                }
                if (blending) g << "G61 (exact stop)\n", blending = false;
                g << "G1";
                if (std::abs(s.to.x - s.from.x) > 1e-12) g << " X" << mm(s.to.x);
                if (std::abs(s.to.y - s.from.y) > 1e-12) g << " Y" << mm(s.to.y);
                if (std::abs(s.to.z - s.from.z) > 1e-12) g << " Z" << mm(s.to.z);
                g << " F" << std::setprecision(0) << mm(s.peakSpeed) * 60.0 << std::setprecision(3);
                if (s.kind == SegmentKind::Approach) g << (s.node == 0 ? " (down to the storage)" : " (down to task " + std::to_string(s.node) + ")");
                if (s.kind == SegmentKind::Halt) g << " (halt: the move under way comes to rest here)";
                g << "\n";
                break;
            }
        }
    }
    g << "M2 (end)\n";
    return g.str();
}

}  // namespace gantryplan
