#pragma once
// What a run may cost: the documented bounds on a scenario's values (README,
// "Limits on inputs"). Each is checked once, after the scenario is read, so
// that a value no run could survive (a timeout of 1e7 s, a dt of 1e-300, a
// 300-character name, a goal 1e300 m away) is an error naming its key and
// the limit, exit 2, instead of an allocation failure or an overflow later.

#include <cstddef>
#include <cstdint>

namespace vsnet {

struct Scenario;

inline constexpr double kMinDt = 1e-5;                  // [s] sim.dt
inline constexpr double kMaxDt = 1.0;                   // [s] sim.dt
inline constexpr std::int64_t kMaxSimTicks = 5'000'000; // sum over tasks of timeout / dt
inline constexpr double kMaxCoordinate = 100.0;         // [m] |x|, |y|, |z| of every position
inline constexpr double kMaxAngle = 100.0;              // [rad] |roll|, |pitch|, |yaw|
inline constexpr double kMaxGravity = 1000.0;           // [m/s^2] each component of sim.gravity
inline constexpr double kMaxObstacleSize = 100.0;       // [m] box side, radius, length
inline constexpr std::size_t kMaxObstacles = 10'000;    // world.obstacles
inline constexpr std::size_t kMaxTasks = 1'000;         // tasks
inline constexpr std::size_t kMaxVia = 10'000;          // via points per task
inline constexpr std::size_t kMaxNameLength = 64;       // name and variant names [characters]
inline constexpr std::int64_t kMaxMapVoxels = 2'000'000'000;  // map.max_voxels

/// Throws ScenarioError (file:line:col: key: expected ..., got ...) for the
/// first value beyond a limit above.
void check_scenario_limits(const Scenario& scenario);

}  // namespace vsnet
