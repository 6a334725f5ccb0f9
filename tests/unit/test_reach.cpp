// The reachability report (engine/planning/reach.h) and `vsnet reach`:
//  - every solution it lists reaches the pose (forward kinematics), lies
//    within the joint limits, and its "free" verdict and clearance agree with
//    independent checks (the clearance monitor's exact distances, a
//    scalar-kernel checker); free ones come first, then by clearance;
//  - a pose beyond the arm is out of reach, a pose inside a post has only
//    colliding solutions, the least blocked naming the post;
//  - the command: text and JSON, exit 0 / 1 / 2.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_harness.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/planning/reach.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/sim/monitors.h"

namespace {

using namespace vsnet;
using namespace vsnet::planning;
using cli_harness::run_vsnet;

const RobotModel& panda() {
  static const RobotModel model = RobotModel::load_urdf(bundled_urdf_path());
  return model;
}

Frame tcp() {  // the scenario default tool
  return Frame{panda().link_index("panda_link8"), make_pose(Eigen::Vector3d(0, 0, 0.1034), Eigen::Vector3d(0, 0, -0.7854))};
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

// A shelf board at 0.7 m, a post beside the goal (some IK solutions' elbows or wrists meet it).
std::vector<Obstacle> shelf() {
  return {{"board", {Shape::box({0.3, 0.8, 0.02}, at(0.6, 0.0, 0.7))}},
          {"post", {Shape::cylinder(0.05, 0.8, at(0.35, 0.3, 0.4))}}};
}

Eigen::Isometry3d pointing_down(double x, double y, double z) {
  return make_pose(Eigen::Vector3d(x, y, z), Eigen::Vector3d(M_PI, 0, 0));
}

TEST(Reach, EverySolutionReachesThePoseAndItsVerdictIsIndependentlyTrue) {
  const std::vector<Obstacle> scene = shelf();
  const Eigen::Isometry3d goal = pointing_down(0.45, 0.1, 0.2);
  ReachOptions options;
  options.margin = 0.01;
  const ReachReport report = reach(panda(), Eigen::Isometry3d::Identity(), tcp(), scene, goal, options);
  ASSERT_TRUE(report.reachable());
  ASSERT_GT(report.solutions.size(), 4u);
  ClearanceMonitor monitor(panda(), Eigen::Isometry3d::Identity(), scene);
  CheckerOptions scalar;
  scalar.kernel = "scalar";
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene, scalar);
  bool seen_blocked = false;
  for (std::size_t k = 0; k < report.solutions.size(); ++k) {
    const ReachSolution& s = report.solutions[k];
    const Eigen::VectorXd q = s.q;
    const Eigen::Isometry3d reached = panda().frame_pose(panda().forward_kinematics(q), tcp());
    EXPECT_LT((reached.translation() - goal.translation()).norm(), 1e-6) << k;
    EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * goal.linear()).angle(), 1e-6) << k;
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(q[i], panda().limits()[i].lower + 0.02 - 1e-12) << k;
      EXPECT_LE(q[i], panda().limits()[i].upper - 0.02 + 1e-12) << k;
    }
    // obstacles: the monitor's exact capsule distance; everything: the scalar checker
    const double obstacle_distance = monitor.update(panda().forward_kinematics(q)).distance;
    EXPECT_EQ(s.free, checker.config_free(q, options.margin)) << k;
    if (s.free) EXPECT_GE(obstacle_distance, options.margin - 1e-9) << k;
    EXPECT_LE(s.clearance_m, obstacle_distance + 1e-9) << "the nearest pair is the nearest of all " << k;
    if (k > 0) {
      const ReachSolution& before = report.solutions[k - 1];
      EXPECT_TRUE(before.free > s.free || (before.free == s.free && before.clearance_m >= s.clearance_m)) << k;
    }
    seen_blocked = seen_blocked || !s.free;
  }
  EXPECT_TRUE(seen_blocked) << "the scene blocks some solutions (the check compares both verdicts)";
  EXPECT_EQ(report.free_count > 0, report.collision_free());
  EXPECT_NE(report.verdict(options.ik).find("reachable: "), std::string::npos) << report.verdict(options.ik);
}

TEST(Reach, OutOfReachAndBlockedPosesAreSaidSo) {
  const ReachReport far = reach(panda(), Eigen::Isometry3d::Identity(), tcp(), shelf(), pointing_down(1.4, 0, 0.4));
  EXPECT_FALSE(far.reachable());
  EXPECT_EQ(far.verdict({}).rfind("out of reach", 0), 0u) << far.verdict({});
  // the tool inside the post
  const ReachReport inside = reach(panda(), Eigen::Isometry3d::Identity(), tcp(), shelf(), pointing_down(0.35, 0.3, 0.3));
  ASSERT_TRUE(inside.reachable());
  EXPECT_FALSE(inside.collision_free());
  for (const ReachSolution& s : inside.solutions) {
    EXPECT_FALSE(s.free);
    EXPECT_LT(s.clearance_m, 0.0);
  }
  EXPECT_NE(inside.verdict({}).find("every IK solution collides"), std::string::npos) << inside.verdict({});
  EXPECT_NE(inside.verdict({}).find("/ post"), std::string::npos) << inside.verdict({});
}

TEST(ReachCommand, ScenarioGoalsPosesJsonAndExitCodes) {
  const std::string box = cli_harness::kSource + "/assets/scenarios/whole_arm/box_reach.yaml";
  const auto ok = run_vsnet("reach " + box + " --rows 2");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("task 1 (0.540, 0.000, 0.280): reachable: "), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("more (--rows N)"), std::string::npos) << ok.out;

  const auto json = run_vsnet("reach " + box + " --json");
  EXPECT_EQ(json.code, 0) << json.err;
  EXPECT_NE(json.out.find("\"collision_free\": true"), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("\"nearest\": \"panda_"), std::string::npos) << json.out;

  const auto far = run_vsnet("reach --pose 1.5,0,0.5,3.14159,0,0");
  EXPECT_EQ(far.code, 1);
  EXPECT_NE(far.out.find("out of reach"), std::string::npos) << far.out;

  const std::string shelf_file = cli_harness::kSource + "/assets/scenarios/whole_arm/shelf_middle.yaml";
  const auto blocked = run_vsnet("reach " + shelf_file + " --pose 0.72,0.05,0.52,0,1.5707963,0");
  EXPECT_EQ(blocked.code, 1);
  EXPECT_NE(blocked.out.find("every IK solution collides"), std::string::npos) << blocked.out;
  EXPECT_NE(blocked.out.find("/ board_2"), std::string::npos) << blocked.out;

  EXPECT_EQ(run_vsnet("reach --pose 0.5,0,x,0,0,0").code, 2);
  EXPECT_EQ(run_vsnet("reach --pose 0.5,0,0.4").code, 2);
  EXPECT_EQ(run_vsnet("reach " + box + " --margin -0.1").code, 2);
  EXPECT_EQ(run_vsnet("reach").code, 2);
}

}  // namespace
