#include "vsnet/scenario/scenario_limits.h"

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "vsnet/common/format_double.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/yaml_reader.h"
#include "vsnet/world/distance_field.h"

namespace vsnet {
namespace {

using scenario_detail::index_path;
using scenario_detail::join_path;

[[noreturn]] void fail(const Scenario& s, const std::string& path, const std::string& what) {
  throw error_at(s, s.mark(path), path, what);
}

void check_count(const Scenario& s, const std::string& path, std::size_t count, std::size_t limit,
                 const char* what) {
  if (count > limit)
    fail(s, path, "expected at most " + std::to_string(limit) + " " + what + ", got " + std::to_string(count));
}

void check_magnitudes(const Scenario& s, const std::string& path, const Vec3& v, double limit,
                      const char* unit) {
  for (std::size_t i = 0; i < 3; ++i)
    if (!(std::abs(v[i]) <= limit))
      fail(s, index_path(path, i),
           "expected a value within +-" + format_double(limit) + " " + unit + ", got " + format_double(v[i]));
}

void check_pose(const Scenario& s, const std::string& path, const Pose& p) {
  check_magnitudes(s, join_path(path, "xyz"), p.xyz, kMaxCoordinate, "[m]");
  check_magnitudes(s, join_path(path, "rpy"), p.rpy, kMaxAngle, "[rad]");
}

void check_size(const Scenario& s, const std::string& path, double x) {
  if (!(x <= kMaxObstacleSize))
    fail(s, path, "expected at most " + format_double(kMaxObstacleSize) + " [m], got " + format_double(x));
}

void check_world(const Scenario& s) {
  check_count(s, "world.obstacles", s.world.obstacles.size(), kMaxObstacles, "obstacles");
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    const ObstacleConfig& o = s.world.obstacles[i];
    const std::string path = index_path("world.obstacles", i);
    check_pose(s, join_path(path, "pose"), o.pose);
    switch (o.kind) {
      case ObstacleConfig::Kind::Box:
        for (std::size_t a = 0; a < 3; ++a) check_size(s, index_path(join_path(path, "box"), a), o.size[a]);
        break;
      case ObstacleConfig::Kind::Cylinder:
        check_size(s, join_path(path, "cylinder.radius"), o.radius);
        check_size(s, join_path(path, "cylinder.length"), o.length);
        break;
      case ObstacleConfig::Kind::Sphere: check_size(s, join_path(path, "sphere"), o.radius); break;
      case ObstacleConfig::Kind::Capsule:
        check_size(s, join_path(path, "capsule.radius"), o.radius);
        check_size(s, join_path(path, "capsule.length"), o.length);
        break;
      case ObstacleConfig::Kind::Octomap: break;  // checked when the file is read
    }
  }
}

void check_tasks(const Scenario& s) {
  const bool one = s.marks.count("task") > 0;
  check_count(s, "tasks", s.tasks.size(), kMaxTasks, "tasks");
  double ticks = 0.0;
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    const TaskConfig& t = s.tasks[i];
    const std::string path = one ? std::string("task") : index_path("tasks", i);
    check_pose(s, join_path(path, "goal"), t.goal);
    check_count(s, join_path(path, "via"), t.via.size(), kMaxVia, "via points");
    for (std::size_t k = 0; k < t.via.size(); ++k)
      check_magnitudes(s, index_path(join_path(path, "via"), k), t.via[k], kMaxCoordinate, "[m]");
    ticks += t.timeout / s.sim.dt;
    if (ticks > static_cast<double>(kMaxSimTicks))
      fail(s, join_path(path, "timeout"),
           "expected at most " + std::to_string(kMaxSimTicks) + " simulated ticks over all tasks (timeout / sim.dt = " +
               format_double(std::ceil(ticks)) + " at dt " + format_double(s.sim.dt) + " s), got " +
               format_double(t.timeout) + " s");
  }
}

void check_map(const Scenario& s) {
  if (s.map.max_voxels > kMaxMapVoxels)
    fail(s, "map.max_voxels",
         "expected at most " + std::to_string(kMaxMapVoxels) + ", got " + std::to_string(s.map.max_voxels));
  // the voxel count is checked against max_voxels when read; here the shape
  // the distance transform can hold (32-bit squared distances)
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a)
    dims[a] = static_cast<int>(std::ceil((s.map.bounds.max[a] - s.map.bounds.min[a]) / s.map.voxel_size - 1e-9));
  if (!DistanceField::supports(dims))
    fail(s, "map.voxel_size",
         "expected a grid whose diagonal fits the distance transform (about 26 000 voxels), got " +
             std::to_string(dims.x()) + " x " + std::to_string(dims.y()) + " x " + std::to_string(dims.z()));
}

}  // namespace

void check_scenario_limits(const Scenario& s) {
  if (s.name.size() > kMaxNameLength)
    fail(s, "name", "expected a name of at most " + std::to_string(kMaxNameLength) + " characters, got " +
                        std::to_string(s.name.size()));
  for (const std::string& v : s.variant_names)
    if (v.size() > kMaxNameLength)
      fail(s, join_path("variants", v), "expected a variant name of at most " + std::to_string(kMaxNameLength) +
                                            " characters, got " + std::to_string(v.size()));
  if (!(s.sim.dt >= kMinDt && s.sim.dt <= kMaxDt))
    fail(s, "sim.dt", "expected a step within [" + format_double(kMinDt) + ", " + format_double(kMaxDt) +
                          "] s, got " + format_double(s.sim.dt));
  check_magnitudes(s, "sim.gravity", s.sim.gravity, kMaxGravity, "[m/s^2]");
  check_pose(s, "robot.base", s.robot.base);
  check_magnitudes(s, "robot.tool.xyz", s.robot.tool.xyz, kMaxCoordinate, "[m]");
  check_magnitudes(s, "robot.tool.rpy", s.robot.tool.rpy, kMaxAngle, "[rad]");
  check_world(s);
  check_tasks(s);
  check_map(s);
}

}  // namespace vsnet
