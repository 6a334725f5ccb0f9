#pragma once
// Analytic inverse kinematics of the Franka Emika Panda with q7 as the free
// parameter (the geometry of He and Liu, ICCMA 2021, derived here for the
// URDF's frames), swept over its range for the redundancy.
//
// Why analytic and not damped least squares from many seeds: it is exact
// (rounding only), needs no seeds or iteration limits, is deterministic, and
// returns every solution branch of each q7 (up to 8: elbow, swivel, shoulder)
// for a few microseconds, where a numeric solver finds one solution per seed
// and may miss branches.
//
// For a fixed q7 the pose of link 7 fixes link 6 and so the wrist point O6
// (= O5) and the axis z6. The shoulder O2 is fixed in the base. Joints 2..5
// keep O2, O3, O4 and O5 in one plane (normal z4), so |O2 O6| fixes q4 (two
// roots); the plane's turn about the line O2-O6 is fixed by z6 being normal
// to y4 (joint 5 turns about y4 = z5; two roots); then link 4's orientation
// gives q1..q3 as Z-Y-Z angles (two mirror branches) and q5, q6 follow.
// Every candidate is verified by forward kinematics and kept only within the
// joint limits less a margin.
//
// Part of the plugin SDK (plugin_api.h's kSdkHeaders): planner plugins ask it
// for goal configurations.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_kind.h"

namespace vsnet::planning {

using JointVector7 = Eigen::Matrix<double, 7, 1>;

struct IkOptions {
  int q7_samples = 32;          // q7 values, evenly over its range less the margin
  double limit_margin = 0.02;   // [rad] solutions keep this far inside every joint limit
  double tolerance_m = 1e-6;    // [m] verification of each solution by forward kinematics
  double tolerance_rad = 1e-6;  // [rad]
};

class VSNET_API PandaIk {
 public:
  /// `base`: world <- the model's root; `tool`: the controlled frame, on a
  /// link fixed to panda_link7 (the flange, the hand, the TCP). Throws
  /// std::invalid_argument naming what differs when the model is not a
  /// Panda's chain (7 revolute z joints with the Panda's quarter-turn origins)
  /// or the tool does not ride on link 7.
  PandaIk(const RobotModel& model, const Eigen::Isometry3d& base, const Frame& tool);

  /// Every verified solution for the tool pose (world frame), q7 swept.
  std::vector<JointVector7> solve(const Eigen::Isometry3d& tool_world, const IkOptions& options = {}) const;
  /// The solutions with this q7 (up to 8), appended to `out`; returns how many.
  int solve_with_q7(const Eigen::Isometry3d& tool_world, double q7, const IkOptions& options,
                    std::vector<JointVector7>& out) const;
  /// Tool pose (world) at q.
  Eigen::Isometry3d forward(const JointVector7& q) const;

 private:
  bool within_limits(JointVector7& q, double margin) const;  // also wraps by 2 pi into them
  void candidates(const Eigen::Isometry3d& link7, double q7, std::vector<JointVector7>& out) const;

  Eigen::Isometry3d base_;
  Eigen::Isometry3d tool_in_link7_;        // link 7 -> tool
  Eigen::Isometry3d origin_[7];            // joint origins, parent -> joint frame
  double lower_[7], upper_[7];             // [rad]
  double shoulder_height_ = 0.0;           // [m] O2 above the root
  double d3_ = 0.0, a4_ = 0.0, x5_ = 0.0, y5_ = 0.0, a7_ = 0.0;  // [m] the arm's offsets
};

}  // namespace vsnet::planning
