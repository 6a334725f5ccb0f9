#include "vsnet/runner/replan.h"

#include <algorithm>
#include <cstdio>

#include "vsnet/model/robot_model.h"
#include "vsnet/runner/simulation.h"

namespace vsnet {

ReplanStart replan_start(const Simulation& running, std::size_t running_first_task, const Scenario& edited,
                         AfterLastTask after_last) {
  std::size_t first = running_first_task + running.task_index();
  if (first >= edited.tasks.size() && after_last == AfterLastTask::RepeatLast && !edited.tasks.empty())
    first = edited.tasks.size() - 1;
  if (first >= edited.tasks.size())
    throw ReplanError("replan: every task is already reached (" + std::to_string(edited.tasks.size()) +
                      " of " + std::to_string(edited.tasks.size()) + ")");
  ReplanStart next;
  next.first_task = first;
  next.scenario = edited;
  next.scenario.tasks.assign(edited.tasks.begin() + static_cast<std::ptrdiff_t>(first), edited.tasks.end());
  const Eigen::VectorXd& q = running.state().q;
  const auto& limits = running.model().limits();
  next.scenario.robot.initial_q.resize(static_cast<std::size_t>(q.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const JointLimits& l = limits[static_cast<std::size_t>(i)];
    next.scenario.robot.initial_q[static_cast<std::size_t>(i)] = std::clamp(q[i], l.lower, l.upper);
  }
  return next;
}

std::string start_collision(const Simulation& fresh) {
  // the constructor measured the exact clearance of the start configuration
  const Clearance& c = fresh.clearance();
  if (c.distance > 0.0) return "";  // NaN is not free
  char depth[64];
  std::snprintf(depth, sizeof depth, "%.1f mm", -1000.0 * c.distance);
  return "replan: the start pose is in collision: " + c.link + " is inside " + c.obstacle + " by " + depth +
         " (move the obstacle away, or start again from initial_q)";
}

void check_replan_start(const Simulation& fresh) {
  const std::string why = start_collision(fresh);
  if (!why.empty()) throw ReplanError(why);
}

}  // namespace vsnet
