// The analytic IK against the robot model's own forward kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <string>

#include "vsnet/model/robot_model.h"
#include "vsnet/planning/panda_ik.h"

#include "panda_fixture.h"
#include "scene_fixture.h"

namespace vsnet::planning {
namespace {

const RobotModel& panda() {
  static const RobotModel model = panda_fixture::panda();
  return model;
}

// The scenarios' default tool: panda_hand_tcp as an offset of panda_link8.
Frame default_tool() { return scene_fixture::hand_tcp(panda()); }

Eigen::Isometry3d some_base() {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  base.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return base;
}

// Tool pose in the world by the model's forward kinematics (not PandaIk's).
Eigen::Isometry3d model_tool_pose(const Eigen::Isometry3d& base, const Frame& tool, const JointVector7& q) {
  const Poses poses = panda().forward_kinematics(Eigen::VectorXd(q));
  return base * panda().frame_pose(poses, tool);
}

JointVector7 random_q(std::mt19937& rng, double inset) {
  JointVector7 q;
  for (int i = 0; i < 7; ++i) {
    const JointLimits& l = panda().limits()[i];
    q[i] = std::uniform_real_distribution<double>(l.lower + inset, l.upper - inset)(rng);
  }
  return q;
}

double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(PandaIk, EverySolutionReachesThePoseByTheModelsKinematics) {
  std::mt19937 rng(11);
  const Eigen::Isometry3d base = some_base();
  const PandaIk ik(panda(), base, default_tool());
  int solved = 0, solutions = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    const JointVector7 q_true = random_q(rng, 0.1);
    const Eigen::Isometry3d target = model_tool_pose(base, default_tool(), q_true);
    const std::vector<JointVector7> found = ik.solve(target);
    solved += !found.empty();
    solutions += static_cast<int>(found.size());
    for (const JointVector7& q : found) {
      const Eigen::Isometry3d reached = model_tool_pose(base, default_tool(), q);
      EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-6);
      EXPECT_LT(rotation_error(reached, target), 1e-6);
      for (int i = 0; i < 7; ++i) {
        EXPECT_GE(q[i], panda().limits()[i].lower + 0.02 - 1e-12);
        EXPECT_LE(q[i], panda().limits()[i].upper - 0.02 + 1e-12);
      }
    }
  }
  EXPECT_GE(solved, trials * 97 / 100);   // a q7 of the sweep admits a solution almost always
  EXPECT_GT(solutions, trials * 20);      // many per pose across the redundancy
}

TEST(PandaIk, TheGeneratingConfigurationIsAmongTheSolutionsOfItsQ7) {
  std::mt19937 rng(12);
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), default_tool());
  IkOptions options;
  options.limit_margin = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector7 q_true = random_q(rng, 0.01);
    const Eigen::Isometry3d target = model_tool_pose(Eigen::Isometry3d::Identity(), default_tool(), q_true);
    std::vector<JointVector7> found;
    ik.solve_with_q7(target, q_true[6], options, found);
    double nearest = 1e9;
    for (const JointVector7& q : found) nearest = std::min(nearest, (q - q_true).cwiseAbs().maxCoeff());
    EXPECT_LT(nearest, 1e-6) << "q_true " << q_true.transpose();
  }
}

TEST(PandaIk, TheReadyPoseHasSolutionsAcrossTheWholeQ7Range) {
  JointVector7 ready;
  ready << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), default_tool());
  const Eigen::Isometry3d target = ik.forward(ready);
  EXPECT_LT((target.translation() - Eigen::Vector3d(0.306891, 0, 0.486882)).norm(), 1e-6);
  const std::vector<JointVector7> found = ik.solve(target);
  std::set<long> q7_values;
  for (const JointVector7& q : found) q7_values.insert(std::lround(q[6] * 1000));
  // joint 6's limits cut the sweep: about half the q7 range keeps the hand down
  ASSERT_FALSE(q7_values.empty());
  std::cout << "ready pose: " << found.size() << " solutions over " << q7_values.size() << " q7 values in ["
            << *q7_values.begin() / 1000.0 << ", " << *q7_values.rbegin() / 1000.0 << "] rad\n";
  EXPECT_GE(q7_values.size(), 12u);
  EXPECT_GE(found.size(), 24u);
  EXPECT_GT((*q7_values.rbegin() - *q7_values.begin()) / 1000.0, 2.0);
}

TEST(PandaIk, UnreachablePosesHaveNoSolution) {
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), default_tool());
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1.5, 0.0, 0.5);
  EXPECT_TRUE(ik.solve(far).empty());
  Eigen::Isometry3d inside_base = Eigen::Isometry3d::Identity();
  inside_base.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);  // the tool in the base column, pointing up
  EXPECT_TRUE(ik.solve(inside_base).empty());
}

TEST(PandaIk, ModelsThatAreNotAPandaAreRefused) {
  const std::string urdf = R"(<robot name="two"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const RobotModel two = RobotModel::parse_urdf(urdf, "two.urdf");
  Frame tool;
  tool.link = 1;
  try {
    PandaIk ik(two, Eigen::Isometry3d::Identity(), tool);
    FAIL() << "accepted a 1-joint robot";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PandaIk: two is not a Panda chain: 1 joints, not 7");
  }
  Frame on_link3;
  on_link3.link = panda().link_index("panda_link3");
  EXPECT_THROW(PandaIk(panda(), Eigen::Isometry3d::Identity(), on_link3), std::invalid_argument);
}

}  // namespace
}  // namespace vsnet::planning
