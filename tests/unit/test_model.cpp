// Robot model: FK against an independent modified-DH implementation (thesis
// Table 1.2), the known poses of panda-facts.md, the Jacobian against finite
// differences, and clear errors for bad URDF files.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "vsnet/model/robot_model.h"

using namespace vsnet;

namespace {

const std::string kPandaUrdf = std::string(VSNET_SOURCE_DIR) + "/assets/robots/panda.urdf";

// Craig's modified DH: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
Eigen::Isometry3d dh(double a, double d, double alpha, double theta) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  T.translate(Eigen::Vector3d(a, 0, 0));
  T.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, d));
  return T;
}

// Frames 1..7 and the flange from the thesis's Table 1.2.
std::vector<Eigen::Isometry3d> dh_frames(const Eigen::VectorXd& q) {
  const double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[8] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, 0};
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    T = T * dh(a[i], d[i], alpha[i], i < 7 ? q[i] : 0.0);
    frames.push_back(T);
  }
  return frames;
}

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    std::uniform_real_distribution<double> u(m.limits()[i].lower, m.limits()[i].upper);
    q[i] = u(rng);
  }
  return q;
}

double rotation_error(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

}  // namespace

TEST(RobotModel, LoadsPandaWithLimitsAndGeometry) {
  const RobotModel m = RobotModel::load_urdf(kPandaUrdf);
  ASSERT_EQ(m.dof(), 7);
  EXPECT_EQ(m.joint_names()[0], "panda_joint1");
  EXPECT_DOUBLE_EQ(m.limits()[3].upper, -0.0698);
  EXPECT_DOUBLE_EQ(m.limits()[5].lower, -0.0175);
  EXPECT_DOUBLE_EQ(m.limits()[4].velocity, 2.61);
  EXPECT_DOUBLE_EQ(m.limits()[1].acceleration, 7.5);  // from panda_limits.yaml
  EXPECT_DOUBLE_EQ(m.limits()[6].jerk, 10000.0);
  EXPECT_DOUBLE_EQ(m.limits()[6].effort, 12.0);
  const Link& l5 = m.links()[m.link_index("panda_link5")];
  ASSERT_EQ(l5.collision.size(), 2u);  // two capsules, fused from cylinder + spheres
  for (const auto& s : l5.collision) EXPECT_EQ(s.type, Shape::Type::Capsule);
  const Link& l1 = m.links()[m.link_index("panda_link1")];
  EXPECT_NEAR(l1.inertial.mass, 4.970684, 1e-12);
  EXPECT_GE(m.link_index("panda_hand_tcp"), 0);
}

TEST(RobotModel, ForwardKinematicsMatchesModifiedDH) {
  const RobotModel m = RobotModel::load_urdf(kPandaUrdf);
  std::mt19937 rng(42);
  const char* names[8] = {"panda_link1", "panda_link2", "panda_link3", "panda_link4",
                          "panda_link5", "panda_link6", "panda_link7", "panda_link8"};
  double worst_pos = 0.0, worst_rot = 0.0;
  for (int trial = 0; trial < 250; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    const Poses poses = m.forward_kinematics(q);
    const auto frames = dh_frames(q);
    for (int i = 0; i < 8; ++i) {
      const auto& T = poses[m.link_index(names[i])];
      worst_pos = std::max(worst_pos, (T.translation() - frames[i].translation()).norm());
      worst_rot = std::max(worst_rot, rotation_error(T.linear(), frames[i].linear()));
    }
  }
  EXPECT_LE(worst_pos, 1e-9);
  EXPECT_LE(worst_rot, 1e-9);
}

TEST(RobotModel, KnownPoses) {
  const RobotModel m = RobotModel::load_urdf(kPandaUrdf);
  const int flange = m.link_index("panda_link8");
  const int tcp = m.link_index("panda_hand_tcp");
  {
    const Poses p = m.forward_kinematics(Eigen::VectorXd::Zero(7));
    EXPECT_LE((p[flange].translation() - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 1e-9);
    EXPECT_LE((p[flange].linear() - Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-9);
  }
  {
    Eigen::VectorXd ready(7);
    ready << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
    const Poses p = m.forward_kinematics(ready);
    EXPECT_LE((p[flange].translation() - Eigen::Vector3d(0.306891, 0, 0.590282)).norm(), 1e-6);
    EXPECT_LE((p[tcp].translation() - Eigen::Vector3d(0.306891, 0, 0.486882)).norm(), 1e-6);
    EXPECT_LE((p[tcp].linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  }
  {
    Eigen::VectorXd home(7);
    home << 0, 0, 0, -M_PI / 2, 0, M_PI / 2, -M_PI / 4;
    const Poses p = m.forward_kinematics(home);
    // panda-facts gives this pose to 6 digits, truncated (the chain gives x = 0.5545 exactly)
    EXPECT_LE((p[flange].translation() - Eigen::Vector3d(0.554499, 0, 0.624502)).norm(), 5e-6);
  }
}

TEST(RobotModel, JacobianMatchesCentralDifferences) {
  const RobotModel m = RobotModel::load_urdf(kPandaUrdf);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const double h = 1e-6;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    const int link = m.link_index(trial % 2 ? "panda_hand_tcp" : "panda_link5");
    const Eigen::Vector3d point(u(rng), u(rng), u(rng));
    const Poses poses = m.forward_kinematics(q);
    Jacobian J;
    m.jacobian(poses, link, point, J);
    for (int j = 0; j < m.dof(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const auto Tp = m.forward_kinematics(qp)[link];
      const auto Tm = m.forward_kinematics(qm)[link];
      const Eigen::Vector3d dp = (Tp * point - Tm * point) / (2 * h);
      // angular velocity from dR/dq R^T (skew-symmetric)
      const Eigen::Matrix3d W = (Tp.linear() - Tm.linear()) / (2 * h) * poses[link].linear().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      worst = std::max(worst, (J.block<3, 1>(0, j) - dp).cwiseAbs().maxCoeff());
      worst = std::max(worst, (J.block<3, 1>(3, j) - w).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst, 1e-6);
}

TEST(RobotModel, ToolFrameJacobianIsOfTheOffsetPoint) {
  const RobotModel m = RobotModel::load_urdf(kPandaUrdf);
  Frame tool{m.link_index("panda_link8"), make_pose({0, 0, 0.1034}, {0, 0, -M_PI / 4})};
  Eigen::VectorXd q(7);
  q << 0.1, -0.5, 0.2, -2.0, 0.1, 1.6, 0.7;
  const Poses poses = m.forward_kinematics(q);
  const Eigen::Isometry3d via_frame = m.frame_pose(poses, tool);
  const Eigen::Isometry3d tcp = poses[m.link_index("panda_hand_tcp")];
  EXPECT_LE((via_frame.translation() - tcp.translation()).norm(), 1e-12);
  EXPECT_LE(rotation_error(via_frame.linear(), tcp.linear()), 1e-9);
  Jacobian Jt = m.jacobian(poses, tool), Jh;
  m.jacobian(poses, m.link_index("panda_hand_tcp"), Eigen::Vector3d::Zero(), Jh);
  EXPECT_LE((Jt - Jh).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RobotModel, BadUrdfGivesClearErrors) {
  auto expect_error = [](const std::string& xml, const std::string& fragment) {
    try {
      RobotModel::parse_urdf(xml, "bad.urdf");
      ADD_FAILURE() << "no error for: " << fragment;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.urdf"), std::string::npos) << e.what();
    }
  };
  expect_error("<robot name='r'><link name='a'>", "not a valid URDF");
  expect_error("<robot name='r'><link name='a'/><link name='b'/>"
               "<joint name='j' type='floating'><parent link='a'/><child link='b'/></joint></robot>",
               "joint 'j': joint type is not supported");
  expect_error("<robot name='r'><link name='a'><collision><geometry><mesh filename='x.stl'/></geometry>"
               "</collision></link></robot>",
               "link 'a' <collision>: mesh geometry is not supported");
  expect_error("<robot name='r'><link name='a'/><link name='b'/>"
               "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 0'/>"
               "<limit lower='0' upper='1' effort='1' velocity='1'/></joint></robot>",
               "joint 'j' <axis>");
  try {
    RobotModel::load_urdf("/nonexistent/robot.urdf");
    ADD_FAILURE();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: cannot open"), std::string::npos);
  }
}
