#pragma once
// Replanning a running Simulation, done one way for every front end (the GUI
// and the Python module): the new run continues from where the robot is now,
// at rest, with the tasks not yet reached, in the world and pipeline as the
// caller has edited them. A Simulation is never patched: the caller builds a
// new one from the scenario made here, then asks whether its start is free.
//
//   ReplanStart next = replan_start(*sim, first_task, edited);
//   auto fresh = std::make_unique<Simulation>(next.scenario, registry);
//   check_replan_start(*fresh);  // throws ReplanError: start in collision
//   sim = std::move(fresh), first_task = next.first_task;

#include <cstddef>
#include <stdexcept>
#include <string>

#include "vsnet/scenario/scenario.h"

namespace vsnet {

class Simulation;

/// A replan that cannot start: every task is reached, or the start pose is
/// in collision in the edited world. An invalid_argument (Python: ValueError)
/// because it is the request that is wrong, not the engine.
class ReplanError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ReplanStart {
  /// `edited` with robot.initial_q = the running robot's q clamped into the
  /// joint limits (physics can leave q a hair outside one) and only the tasks
  /// from `first_task` on.
  Scenario scenario;
  /// Index into `edited.tasks` of the new run's first task.
  std::size_t first_task = 0;
};

/// What a replan does once every task is reached.
enum class AfterLastTask {
  Refuse,     // ReplanError (Python: nothing is left to run)
  RepeatLast  // the last task again, to its goal as edited (the GUI: the goal was just moved)
};

/// The scenario of a replan of `running`. `running_first_task` is the index
/// into `edited.tasks` of `running`'s task 0 (0 unless it is itself a
/// replan); `edited` holds every task, as the first run had them. Throws
/// ReplanError when every task is reached and `after_last` is Refuse.
ReplanStart replan_start(const Simulation& running, std::size_t running_first_task, const Scenario& edited,
                         AfterLastTask after_last = AfterLastTask::Refuse);

/// The reason a freshly built Simulation's start pose is in collision (exact
/// clearance of the robot's shapes to the obstacles <= 0), or "" when free.
std::string start_collision(const Simulation& fresh);

/// Throws ReplanError with start_collision()'s reason when it is not "".
void check_replan_start(const Simulation& fresh);

}  // namespace vsnet
