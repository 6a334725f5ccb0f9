#include "vsnet/planning/rrt_connect.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::planning {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr int kDirectGoals = 4;        // goals tried by a straight motion before growing trees
constexpr int kClockEvery = 64;        // iterations between looks at the wall clock

}  // namespace

const char* to_string(RrtResult::Status status) {
  switch (status) {
    case RrtResult::Status::Solved: return "solved";
    case RrtResult::Status::StartInCollision: return "start_in_collision";
    case RrtResult::Status::NoFreeGoal: return "no_free_goal";
    case RrtResult::Status::IterationLimit: return "iteration_limit";
    case RrtResult::Status::TimeLimit: return "time_limit";
  }
  return "?";
}

double path_length(const std::vector<Eigen::VectorXd>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

RrtConnect::RrtConnect(const WorldQuery& world, const std::vector<JointLimits>& limits)
    : world_(world), limits_(limits), dof_(static_cast<int>(limits.size())),
      from_(dof_), to_(dof_), sample_(dof_) {
  if (dof_ == 0) throw std::invalid_argument("RrtConnect: no joint limits");
}

int RrtConnect::nearest(const Tree& tree, const double* q) const {
  int best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  const double* node = tree.q.data();
  for (int n = 0; n < tree.size(); ++n, node += dof_) {
    double d2 = 0.0;
    for (int i = 0; i < dof_; ++i) d2 += (node[i] - q[i]) * (node[i] - q[i]);
    if (d2 < best_d2) best_d2 = d2, best = n;
  }
  return best;
}

RrtConnect::Extend RrtConnect::extend(Tree& tree, const double* target, const RrtOptions& options) {
  const int near = nearest(tree, target);
  const double* from = tree.q.data() + static_cast<std::size_t>(near) * dof_;
  double d2 = 0.0;
  for (int i = 0; i < dof_; ++i) d2 += (target[i] - from[i]) * (target[i] - from[i]);
  const double distance = std::sqrt(d2);
  const bool reaches = distance <= options.step_rad;
  const double scale = reaches ? 1.0 : options.step_rad / distance;
  for (int i = 0; i < dof_; ++i) {
    from_[i] = from[i];
    to_[i] = reaches ? target[i] : from[i] + scale * (target[i] - from[i]);
  }
  if (!world_.motion_free(from_, to_, options.margin)) return Extend::Trapped;
  const int root = tree.root[near];
  tree.q.insert(tree.q.end(), to_.data(), to_.data() + dof_);  // `from` is invalid from here
  tree.parent.push_back(near);
  tree.root.push_back(root);
  return reaches ? Extend::Reached : Extend::Advanced;
}

std::vector<Eigen::VectorXd> RrtConnect::join(const Tree& start_tree, int a, const Tree& goal_tree, int b) const {
  auto node = [&](const Tree& t, int n) {
    return Eigen::Map<const Eigen::VectorXd>(t.q.data() + static_cast<std::size_t>(n) * dof_, dof_);
  };
  std::vector<Eigen::VectorXd> path;
  for (int n = a; n >= 0; n = start_tree.parent[n]) path.emplace_back(node(start_tree, n));
  std::reverse(path.begin(), path.end());
  // b equals a's configuration (the connection reached it): skip the duplicate
  for (int n = goal_tree.parent[b]; n >= 0; n = goal_tree.parent[n]) path.emplace_back(node(goal_tree, n));
  return path;
}

void RrtConnect::simplify(std::vector<Eigen::VectorXd>& path, const RrtOptions& options) {
  // greedy: from each kept node, the farthest later node in straight sight
  std::vector<Eigen::VectorXd> kept{path.front()};
  for (std::size_t i = 0; i + 1 < path.size();) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !world_.motion_free(path[i], path[j], options.margin)) --j;
    kept.push_back(path[j]);
    i = j;
  }
  path = std::move(kept);
  // random shortcuts between points on two different edges
  std::mt19937_64 rng(options.seed ^ 0x5bd1e995ULL);
  for (int attempt = 0; attempt < options.shortcut_attempts && path.size() > 2; ++attempt) {
    std::uniform_int_distribution<std::size_t> edge(0, path.size() - 2);
    std::size_t e1 = edge(rng), e2 = edge(rng);
    if (e1 == e2) continue;
    if (e1 > e2) std::swap(e1, e2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Eigen::VectorXd p1 = path[e1] + u(rng) * (path[e1 + 1] - path[e1]);
    const Eigen::VectorXd p2 = path[e2] + u(rng) * (path[e2 + 1] - path[e2]);
    if (!world_.motion_free(p1, p2, options.margin)) continue;
    // path[e1] -> p1 and p2 -> path[e2 + 1] lie on checked edges
    std::vector<Eigen::VectorXd> shorter(path.begin(), path.begin() + e1 + 1);
    shorter.push_back(p1);
    shorter.push_back(p2);
    shorter.insert(shorter.end(), path.begin() + e2 + 1, path.end());
    if (path_length(shorter) < path_length(path)) path = std::move(shorter);
  }
}

RrtResult RrtConnect::plan(const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& goals,
                           const RrtOptions& options) {
  const Clock::time_point t0 = Clock::now();
  RrtResult result;
  if (start.size() != dof_) throw std::invalid_argument("RrtConnect: the start has the wrong size");
  if (!world_.config_free(start, options.margin)) {
    result.status = RrtResult::Status::StartInCollision;
    result.message = "start in collision: " + world_.closest_pair(start);
    return result;
  }
  std::vector<int> free_goals;
  for (std::size_t g = 0; g < goals.size(); ++g)
    if (goals[g].size() == dof_ && world_.config_free(goals[g], options.margin)) free_goals.push_back(static_cast<int>(g));
  if (free_goals.empty()) {
    result.status = RrtResult::Status::NoFreeGoal;
    result.message = goals.empty() ? "no goal configuration"
                                   : "every goal configuration collides: " + world_.closest_pair(goals.front());
    return result;
  }
  // the nearest goals first, by a straight motion
  std::stable_sort(free_goals.begin(), free_goals.end(),
                   [&](int a, int b) { return (goals[a] - start).norm() < (goals[b] - start).norm(); });
  std::vector<Eigen::VectorXd> raw;
  for (int k = 0; k < std::min<int>(kDirectGoals, static_cast<int>(free_goals.size())) && raw.empty(); ++k)
    if (world_.motion_free(start, goals[free_goals[k]], options.margin)) {
      raw = {start, goals[free_goals[k]]};
      result.goal_index = free_goals[k];
    }

  Tree start_tree, goal_tree;
  start_tree.q.assign(start.data(), start.data() + dof_);
  start_tree.parent = {-1};
  start_tree.root = {0};
  for (int g : free_goals) {
    goal_tree.q.insert(goal_tree.q.end(), goals[g].data(), goals[g].data() + dof_);
    goal_tree.parent.push_back(-1);
    goal_tree.root.push_back(g);
  }
  std::mt19937_64 rng(options.seed);
  bool start_side = true;  // the tree `a` below is the start tree
  for (long long it = 0; raw.empty() && it < options.max_iterations; ++it) {
    result.iterations = it + 1;
    if (it % kClockEvery == 0 && seconds_since(t0) > options.max_seconds) {
      result.status = RrtResult::Status::TimeLimit;
      result.message = "no path within the wall-clock cap of " + std::to_string(options.max_seconds) + " s";
      return result;
    }
    for (int i = 0; i < dof_; ++i)
      sample_[i] = std::uniform_real_distribution<double>(limits_[i].lower + options.limit_margin,
                                                         limits_[i].upper - options.limit_margin)(rng);
    Tree& a = start_side ? start_tree : goal_tree;
    Tree& b = start_side ? goal_tree : start_tree;
    if (extend(a, sample_.data(), options) != Extend::Trapped) {
      const int fresh = a.size() - 1;
      const std::vector<double> target(a.q.begin() + static_cast<std::size_t>(fresh) * dof_,
                                       a.q.begin() + static_cast<std::size_t>(fresh + 1) * dof_);
      Extend step = Extend::Advanced;
      while (step == Extend::Advanced) step = extend(b, target.data(), options);
      if (step == Extend::Reached) {
        const int sa = start_side ? fresh : b.size() - 1, gb = start_side ? b.size() - 1 : fresh;
        raw = join(start_tree, sa, goal_tree, gb);
        result.goal_index = goal_tree.root[gb];
      }
    }
    start_side = !start_side;
  }
  if (raw.empty()) {
    result.status = RrtResult::Status::IterationLimit;
    result.message = "no path within " + std::to_string(options.max_iterations) + " iterations";
    return result;
  }
  result.planning_seconds = seconds_since(t0);
  result.raw_length_rad = path_length(raw);
  std::vector<Eigen::VectorXd> path = raw;
  simplify(path, options);
  // every returned edge once more, as a configuration-space claim must be
  auto all_free = [&](const std::vector<Eigen::VectorXd>& p) {
    for (std::size_t i = 1; i < p.size(); ++i)
      if (!world_.motion_free(p[i - 1], p[i], options.margin)) return false;
    return true;
  };
  if (!all_free(path)) path = raw;
  if (!all_free(path)) throw std::logic_error("RrtConnect: a certified edge failed its re-check");
  result.status = RrtResult::Status::Solved;
  result.path = std::move(path);
  result.length_rad = path_length(result.path);
  result.total_seconds = seconds_since(t0);
  return result;
}

}  // namespace vsnet::planning
