#pragma once
// The scenario's world block as engine obstacles (world frame).

#include <vector>

#include "vsnet/scenario/scenario.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

/// One Obstacle per scenario obstacle; an octomap obstacle becomes one box per
/// occupied leaf. A file that cannot be read throws ScenarioError at its key.
std::vector<Obstacle> build_obstacles(const Scenario& scenario);

}  // namespace vsnet
