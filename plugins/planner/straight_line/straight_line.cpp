#include "straight_line.h"

#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "spacing", .type = ParamType::Number, .default_value = "0.02", .unit = "m",
     .min = 1e-4, .max = kInf, .doc = "largest distance between consecutive waypoints on a leg"},
};

}  // namespace

StraightLine::StraightLine(const Params& params) : spacing_(params.number("spacing")) {}

// A leg cut into more pieces than this is not a path anyone meant (and would
// overflow the int count).
constexpr double kMaxPiecesPerLeg = 1e6;

PlanStatus StraightLine::plan(const PlannerInput& input, Path& out) {
  out.waypoints.clear();
  const TaskSpec& task = input.task;
  const Eigen::Vector3d start = input.start_tool.translation();
  const Eigen::Vector3d goal = task.goal.translation();
  // finiteness is the engine's guarantee (PlannerInput)
  if (task.approach_distance < 0.0) {
    out.reason = "a negative approach distance";
    return PlanStatus::InvalidInput;
  }

  // the corners of the polyline, in order
  std::vector<Eigen::Vector3d> corners{start};
  for (const Eigen::Vector3d& via : task.via) corners.push_back(via);
  if (task.approach_distance > 0.0) {
    const double norm = task.approach_direction.norm();
    if (!std::isfinite(norm) || norm < 1e-9) {
      out.reason = "zero approach direction with a positive approach distance";
      return PlanStatus::InvalidInput;
    }
    // A lies back along the approach direction: the last leg is the approach
    corners.push_back(goal - task.approach_distance * task.approach_direction / norm);
  }
  corners.push_back(goal);

  out.waypoints.push_back(start);
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const Eigen::Vector3d& a = out.waypoints.back();
    const Eigen::Vector3d& b = corners[i];
    const double length = (b - a).norm();
    if (length < 1e-9) continue;  // coincident corners add nothing
    const double n = std::ceil(length / spacing_ - 1e-9);
    if (!(n <= kMaxPiecesPerLeg)) return PlanStatus::InvalidInput;  // no int overflow below
    const int pieces = std::max(1, static_cast<int>(n));
    const Eigen::Vector3d from = a;  // a is invalidated by push_back
    for (int k = 1; k <= pieces; ++k) {
      out.waypoints.push_back(k == pieces ? b : Eigen::Vector3d(from + (b - from) * (double(k) / pieces)));
    }
  }
  // even a zero-length task is a path: start and goal coincide
  if (out.waypoints.size() == 1) out.waypoints.push_back(goal);
  out.goal_orientation = Eigen::Quaterniond(task.goal.rotation()).normalized();
  return PlanStatus::Ok;
}

VSNET_DEFINE_PLUGIN(StraightLine, "straight_line", "1.0.0",
    "straight legs: tool start -> via points -> approach point -> goal; no obstacle avoidance", kParams)

}  // namespace vsnet::plugins
