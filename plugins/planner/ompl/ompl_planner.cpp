#include "ompl_planner.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace vsnet::plugins {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// the OMPL planners by name (ParamSpec choices below lists the same names)
using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;
template <class P>
PlannerFactory factory() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}
const std::map<std::string, PlannerFactory>& planners() {
  static const std::map<std::string, PlannerFactory> table = {
      {"RRTConnect", factory<og::RRTConnect>()}, {"RRT", factory<og::RRT>()},
      {"RRTstar", factory<og::RRTstar>()},       {"InformedRRTstar", factory<og::InformedRRTstar>()},
      {"LazyRRT", factory<og::LazyRRT>()},       {"TRRT", factory<og::TRRT>()},
      {"BiTRRT", factory<og::BiTRRT>()},         {"BITstar", factory<og::BITstar>()},
      {"PRM", factory<og::PRM>()},               {"PRMstar", factory<og::PRMstar>()},
      {"LazyPRM", factory<og::LazyPRM>()},       {"KPIECE1", factory<og::KPIECE1>()},
      {"BKPIECE1", factory<og::BKPIECE1>()},     {"LBKPIECE1", factory<og::LBKPIECE1>()},
      {"EST", factory<og::EST>()},               {"BiEST", factory<og::BiEST>()},
      {"SBL", factory<og::SBL>()},               {"STRIDE", factory<og::STRIDE>()},
      {"FMT", factory<og::FMT>()},               {"BFMT", factory<og::BFMT>()},
  };
  return table;
}

constexpr const char* kPlannerChoices =
    "RRTConnect|RRT|RRTstar|InformedRRTstar|LazyRRT|TRRT|BiTRRT|BITstar|PRM|PRMstar|LazyPRM|KPIECE1|BKPIECE1|"
    "LBKPIECE1|EST|BiEST|SBL|STRIDE|FMT|BFMT";

constexpr ParamSpec kOwnParams[] = {
    {.name = "planner", .type = ParamType::String, .default_value = "RRTConnect", .choices = kPlannerChoices,
     .doc = "the OMPL geometric planner (step is its range where it has one)"},
    {.name = "simplify", .type = ParamType::Bool, .default_value = "true",
     .doc = "OMPL's path simplifier: reduceVertices, then shortcutPath (shortcut_attempts steps)"},
    {.name = "first_solution", .type = ParamType::Bool, .default_value = "true",
     .doc = "stop at the first exact solution (else optimizing planners use the whole budget)"},
    {.name = "goal_tolerance", .type = ParamType::Number, .default_value = "0.05", .unit = "rad", .min = 0.0,
     .max = 1.0, .doc = "a path ending this near a goal configuration is joined to it by a certified edge"},
};

// rrt_connect's parameters, then the ones of OMPL's
struct OmplParamList {
  ParamSpec list[std::size(kRrtConnectParams) + std::size(kOwnParams)];
};
constexpr OmplParamList all_params() {
  OmplParamList out{};
  std::size_t n = 0;
  for (const ParamSpec& p : kRrtConnectParams) out.list[n++] = p;
  for (const ParamSpec& p : kOwnParams) out.list[n++] = p;
  return out;
}
constexpr OmplParamList kParams = all_params();

// [iterations] between looks at the wall clock in the termination condition
constexpr long long kClockEvery = 64;

// The WorldQuery behind OMPL's checks, one call at a time (the engine's
// checker owns scratch buffers; PRM grows its roadmap in a second thread).
class GuardedWorld {
 public:
  GuardedWorld(const WorldQuery& world, int dof) : world_(world), qa_(dof), qb_(dof) {}
  bool config_free(const ob::State* s, double margin) {
    const std::lock_guard<std::mutex> lock(mutex_);
    load(s, qa_);
    return world_.config_free(qa_, margin);
  }
  bool motion_free(const ob::State* a, const ob::State* b, double margin) {
    const std::lock_guard<std::mutex> lock(mutex_);
    load(a, qa_);
    load(b, qb_);
    return world_.motion_free(qa_, qb_, margin);
  }

 private:
  static void load(const ob::State* s, Eigen::VectorXd& q) {
    const double* values = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = values[i];
  }
  const WorldQuery& world_;
  std::mutex mutex_;
  Eigen::VectorXd qa_, qb_;
};

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, std::shared_ptr<GuardedWorld> world, double margin)
      : ob::StateValidityChecker(si), world_(std::move(world)), margin_(margin) {}
  bool isValid(const ob::State* state) const override {
    return si_->satisfiesBounds(state) && world_->config_free(state, margin_);
  }

 private:
  std::shared_ptr<GuardedWorld> world_;
  double margin_;
};

// motion_free, the sound whole-arm check of the straight joint segment, in
// place of OMPL's discrete checks at a resolution.
class MotionValidator final : public ob::MotionValidator {
 public:
  MotionValidator(const ob::SpaceInformationPtr& si, std::shared_ptr<GuardedWorld> world, double margin)
      : ob::MotionValidator(si), world_(std::move(world)), margin_(margin) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool free = si_->satisfiesBounds(s2) && world_->motion_free(s1, s2, margin_);
    (free ? valid_ : invalid_)++;
    return free;
  }
  // The last free point by bisection: every fraction kept is the end of a
  // certified segment from s1, so lastValid is as sound as motion_free.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override {
    if (checkMotion(s1, s2)) return true;
    ob::State* probe = si_->allocState();
    double free_to = 0.0, blocked_at = 1.0;
    for (int k = 0; k < kBisections; ++k) {
      const double mid = 0.5 * (free_to + blocked_at);
      si_->getStateSpace()->interpolate(s1, s2, mid, probe);
      (world_->motion_free(s1, probe, margin_) ? free_to : blocked_at) = mid;
    }
    lastValid.second = free_to;
    if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, free_to, lastValid.first);
    si_->freeState(probe);
    return false;
  }

 private:
  static constexpr int kBisections = 10;  // the last free point to 1/1024 of the segment
  std::shared_ptr<GuardedWorld> world_;
  double margin_;
};

Eigen::VectorXd to_vector(const ob::State* s, int dof) {
  const double* values = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Eigen::VectorXd>(values, dof);
}

}  // namespace

OmplPlanner::OmplPlanner(const Params& params)
    : RrtConnectPlanner(params),
      planner_(params.string("planner")),
      simplify_(params.boolean("simplify")),
      first_solution_(params.boolean("first_solution")),
      goal_tolerance_rad_(params.number("goal_tolerance")) {
  if (!planners().count(planner_)) throw std::invalid_argument("unknown OMPL planner '" + planner_ + "'");
}

bool OmplPlanner::connect(const PlannerInput& input, const Eigen::VectorXd& start,
                          const std::vector<Eigen::VectorXd>& goals, double margin,
                          std::vector<Eigen::VectorXd>& path, int& goal_index, std::string& reason) {
  const std::vector<JointLimits>& limits = input.robot.model.limits();
  const int dof = static_cast<int>(limits.size());
  // OMPL prints progress; the run's output is vsnet's
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  // every RNG OMPL creates from here on draws its seed from this sequence:
  // the same seed, the same path (for single-threaded planners; PRM's
  // roadmap thread races its queries)
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(rrt_.seed + path.size()) + 1u);

  auto space = std::make_shared<ob::RealVectorStateSpace>(dof);
  ob::RealVectorBounds bounds(dof);
  for (int i = 0; i < dof; ++i) bounds.setLow(i, limits[i].lower), bounds.setHigh(i, limits[i].upper);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto world = std::make_shared<GuardedWorld>(input.world.query, dof);
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, world, margin));
  si->setMotionValidator(std::make_shared<MotionValidator>(si, world, margin));
  si->setup();

  auto state_of = [&](const Eigen::VectorXd& q) {
    ob::ScopedState<ob::RealVectorStateSpace> s(space);
    for (int i = 0; i < dof; ++i) s[i] = q[i];
    return s;
  };
  if (!space->satisfiesBounds(state_of(start).get())) {
    reason = "the start is outside the joint limits";
    return false;
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(state_of(start));
  auto goal = std::make_shared<ob::GoalStates>(si);
  for (const Eigen::VectorXd& q : goals) goal->addState(state_of(q));
  goal->setThreshold(goal_tolerance_rad_);
  pdef->setGoal(goal);

  ob::PlannerPtr planner = planners().at(planner_)(si);
  // OMPL frees a planner's data structures in clear(), and not every
  // planner's destructor calls it: LazyPRM's (OMPL 1.5.2) leaves every state
  // of its roadmap allocated (LSan: 178 KB per plan on the elbow trap). So
  // the planner is cleared on every way out of here; the solution path the
  // problem definition holds owns copies of its states.
  struct ClearOnExit {
    ob::Planner& planner;
    ~ClearOnExit() { planner.clear(); }
  } clear_on_exit{*planner};
  if (planner->params().hasParam("range")) planner->params().setParam("range", std::to_string(rrt_.step_rad));
  planner->setProblemDefinition(pdef);
  planner->setup();
  // the budget: evaluations of the termination condition (once per
  // iteration of OMPL's tree planners), deterministic; the clock a guard
  const auto t0 = std::chrono::steady_clock::now();
  auto evaluations = std::make_shared<long long>(0);
  auto timed_out = std::make_shared<bool>(false);
  const long long budget = rrt_.max_iterations;
  const double cap_s = rrt_.max_seconds;
  ob::PlannerTerminationCondition ptc([evaluations, timed_out, budget, cap_s, t0] {
    const long long n = ++*evaluations;
    if (n % kClockEvery == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > cap_s)
      *timed_out = true;
    return n > budget || *timed_out;
  });
  if (first_solution_) ptc = ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(pdef));
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    reason = *timed_out ? "no path within the wall-clock cap of " + std::to_string(cap_s) + " s (OMPL " + planner_ + ")"
                        : "no path within " + std::to_string(budget) + " iterations (OMPL " + planner_ + ", " +
                              status.asString() + ")";
    return false;
  }
  auto& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
  if (simplify_) {
    og::PathSimplifier simplifier(si);
    simplifier.reduceVertices(solution);
    simplifier.shortcutPath(solution, static_cast<unsigned>(rrt_.shortcut_attempts));
  }
  std::vector<Eigen::VectorXd> found;
  for (std::size_t k = 0; k < solution.getStateCount(); ++k) found.push_back(to_vector(solution.getState(k), dof));
  // the goal configuration the path ends at (or within goal_tolerance of)
  goal_index = 0;
  for (std::size_t g = 1; g < goals.size(); ++g)
    if ((goals[g] - found.back()).squaredNorm() < (goals[goal_index] - found.back()).squaredNorm())
      goal_index = static_cast<int>(g);
  if ((goals[goal_index] - found.back()).squaredNorm() > 0.0) found.push_back(goals[goal_index]);
  // every edge once more with the sound check, the join to the goal included
  for (std::size_t k = 1; k < found.size(); ++k)
    if (!input.world.query.motion_free(found[k - 1], found[k], margin)) {
      reason = "OMPL " + planner_ + "'s path has an edge the whole-arm check does not certify (edge " +
               std::to_string(k) + " of " + std::to_string(found.size() - 1) + ")";
      return false;
    }
  path.insert(path.end(), found.begin() + 1, found.end());
  return true;
}

}  // namespace vsnet::plugins

namespace vsnet::plugins {
VSNET_DEFINE_PLUGIN(OmplPlanner, "ompl", "1.0.0",
    "whole-arm joint-space planning with an OMPL geometric planner on vsnet's checker, IK goals; joint-space path",
    kParams.list)
}  // namespace vsnet::plugins
