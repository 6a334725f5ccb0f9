#pragma once
// The engine's own certification of what a joint-space trajectory will
// execute: its joint reference q(t) over [0, end], not only the planner's
// polyline (a trajectory may leave the certified edges, e.g. to sweep
// through a corner without stopping).
//
// Soundness. Over a chord of h seconds between two samples of q(t), a
// reference whose acceleration keeps the robot's limits a_i strays from the
// chord by at most a_i h^2 / 8 in joint i (the error of linear
// interpolation), and so no capsule point by more than
// sum_i a_i h^2 / 8 * max_c reach(i, c) (ArmKinematics::reach), no
// self-collision pair closer by more than twice that. Every chord is
// certified by the checker's sound motion check at `margin` plus that
// stray; where it fails the chord is halved (the stray falls by 4), a few
// times, before the reference is refused. The premise, the acceleration
// within the limits, is the trajectory's contract (a reference over them
// could not be tracked anyway); it is checked at every sample, and a
// reference found over it is refused.

#include <string>
#include <vector>

#include "vsnet/planning/arm_checker.h"
#include "vsnet/plugin/plugin_api.h"

namespace vsnet::planning {

struct ReferenceCheckOptions {
  double margin = 0.0;       // [m] the clearance the executed reference must keep
  double first_stray = 1e-4; // [m] the stray allowed on the first chords (sets their length)
  int splits = 4;            // halvings of a chord that fails before the reference is refused
};

/// "" when every q(t) of `reference` (parameter Time) is certified free
/// (ArmChecker::config_free at options.margin), else why not ("the joint
/// reference at t = 1.234 s is not certified free (nearest panda_hand /
/// shelf)"). `limits`: the robot's, dof() entries; a joint without a finite
/// acceleration limit makes the reference uncertifiable.
std::string uncertified_reference(ArmChecker& checker, const JointReference& reference,
                                  const std::vector<JointLimits>& limits, const ReferenceCheckOptions& options = {});

}  // namespace vsnet::planning
