#pragma once
// The scenario's world block as engine obstacles (world frame).

#include <vector>

#include "vsnet/scenario/scenario.h"
#include "vsnet/world/motion.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

/// One Obstacle per scenario obstacle; an octomap obstacle becomes one box per
/// occupied leaf. A file that cannot be read throws ScenarioError at its key.
/// An obstacle with a `motion` block is movable, its shapes at the t = 0 pose.
std::vector<Obstacle> build_obstacles(const Scenario& scenario);

/// One motion per scenario obstacle, in order (a static one: no keyframes,
/// displacement identity at every t).
std::vector<ObstacleMotion> build_motions(const Scenario& scenario);

/// Whether any obstacle of the scenario has a motion.
bool has_moving_obstacles(const Scenario& scenario);

}  // namespace vsnet
