#pragma once
// The trajectory's export formats (docs/trajectories.md):
// - CSV: one row per sample, columns t_s, x_m, y_m, z_m, vx_m_s, vy_m_s, vz_m_s, segment, event,
//   task, tour; `event` is "nail" on the row where each shot starts, "refill" where a refill starts.
// - JSON mirroring ROS trajectory_msgs/JointTrajectory (joint_names x, y, z; points with positions,
//   velocities, accelerations, time_from_start {sec, nanosec}), plus the nail/refill events.
// - G-code for CNC-style gantry controllers (millimetres, absolute, exact stop): G0 for the pure
//   Z retracts, G1 with a feed for every other move (multi-axis rapids may dogleg on some
//   controllers, which would leave the checked path), M100 P<task> fires one nail, M101 refills
//   the magazine, G4 P<seconds> dwells; comments name tours and tasks.
#include <nlohmann/json.hpp>
#include <string>

#include "gantryplan/lowlevel/Trajectory.h"

namespace gantryplan {

inline constexpr const char* kJointTrajectorySchema = "gantryplan.joint_trajectory";
inline constexpr int kJointTrajectorySchemaVersion = 1;

std::string trajectoryToCsv(const Trajectory& trajectory, double sampleSeconds);
nlohmann::json trajectoryToJointTrajectoryJson(const Trajectory& trajectory, double sampleSeconds, const std::string& frameId);
// `fromToolPosition`: a continued plan's program, which starts where the tool already is (no move
// to the start) and begins with its halt.
std::string trajectoryToGcode(const Trajectory& trajectory, const std::string& title, bool fromToolPosition = false);

// G-code words this module writes.
inline constexpr int kNailShotMCode = 100;
inline constexpr int kRefillMCode = 101;

}  // namespace gantryplan
