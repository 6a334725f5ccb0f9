#pragma once
// `vsnet validate`'s check that a scenario can work, beyond its files being
// well formed (validate_setup): the start configuration is free of contact,
// and every task's goal can be reached without contact. Judged as a run
// judges (ConfigurationCheck: Bullet's narrowphase and the exact clearance),
// so that validate and run agree.

#include "vsnet/scenario/scenario.h"

namespace vsnet {

/// The IK sweep of the reach check: q7 every degree or so over its range
/// (5.79 rad / 360), the joint limits themselves (no margin: a goal a run may
/// reach at 0.01 rad from a limit is still reachable).
inline constexpr int kFeasibilityQ7Samples = 360;

/// Throws ScenarioError at the key:
/// - robot.initial_q when the start configuration has a contact (obstacle,
///   ground, or a self-collision pair) at t = 0, naming each pair and its
///   penetration: a run would end in a collision at its first tick;
/// - task.goal_q (tasks[k].goal_q) when a joint goal has a contact;
/// - task.goal (tasks[k].goal) when the goal pose is out of the Panda's
///   reach (no analytic IK solution within the joint limits, q7 swept), or
///   when every IK solution has a contact, naming the least deep one.
///   Against the static obstacles and the ground only: a moving obstacle
///   is elsewhere by the time the arm arrives. Robots other than the Panda
///   (PandaIk refuses them) get no reach check.
/// Both goal outcomes are errors (exit 2), not warnings: no pipeline can
/// end such a task reached and collision-free.
void check_feasible(const Scenario& scenario);

}  // namespace vsnet
