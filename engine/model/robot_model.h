#pragma once
// A robot's kinematic tree loaded from URDF: forward kinematics of every link
// frame and geometric Jacobians of any point, with Eigen.

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/geometry/shapes.h"

namespace urdf {
class Link;
}

namespace vsnet {

/// Bounds on a URDF file: its size, and how deep its XML elements nest
/// (TinyXML recurses once per level; a URDF needs 5).
inline constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;  // [bytes]
inline constexpr int kMaxUrdfNesting = 64;
/// [m] the largest collision or visual shape dimension a link may have
/// (beyond it, bounding boxes overflow long before a shape means anything).
inline constexpr double kMaxLinkShapeSize = 100.0;
inline constexpr std::uintmax_t kMaxLimitsBytes = 1u << 20;  // [bytes] a limits YAML

/// Thrown while loading a model; the message names the file and the element.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Inertial {
  double mass = 0.0;                                      // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // [m] in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // [kg m^2] about the CoM, link axes
};

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();         // [rad]
  double upper = std::numeric_limits<double>::infinity();          // [rad]
  double velocity = std::numeric_limits<double>::infinity();       // [rad/s]
  double acceleration = std::numeric_limits<double>::infinity();   // [rad/s^2]
  double jerk = std::numeric_limits<double>::infinity();           // [rad/s^3]
  double effort = std::numeric_limits<double>::infinity();         // [Nm]
};

struct Link {
  std::string name;
  int parent = -1;          // parent link index; -1 for the root
  int joint = -1;           // actuated joint index 0..dof-1; -1 when fixed to its parent
  std::string joint_name;   // the URDF joint connecting it to its parent ("" for the root)
  bool prismatic = false;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent frame -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, in the joint frame
  bool has_inertial = false;
  Inertial inertial;
  std::vector<Shape> collision;  // in the link frame
  std::vector<Shape> visual;     // in the link frame
};

/// A frame rigidly attached to a link (the tool, the TCP).
struct Frame {
  int link = -1;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  // in the link frame
};

using Poses = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows: linear (3), angular (3)

class RobotModel {
 public:
  /// Loads a URDF file. A `<stem>_limits.yaml` beside it, when present, adds
  /// acceleration and jerk limits (URDF has no fields for them).
  /// Every error urdfdom logs is a ModelError (urdfdom returns a half-read
  /// model on some), and so is anything vsnet would misread: non-finite or
  /// non-positive sizes, limits, masses; a link reached twice or not at all.
  static RobotModel load_urdf(const std::string& path);
  /// Parses URDF text; `source` names it in error messages.
  static RobotModel parse_urdf(const std::string& xml, const std::string& source);
  /// Reads acceleration / jerk (and optionally velocity) limits from YAML:
  /// `joints: {panda_joint1: {acceleration: 15, jerk: 7500}, ...}`, and the
  /// optional position rows `lower` / `upper` [rad], which replace the URDF's.
  /// All or nothing: a refused file (ModelError, file:line:key) changes no limit.
  void load_limits_yaml(const std::string& path);

  const std::string& name() const { return name_; }
  int dof() const { return static_cast<int>(joint_links_.size()); }
  const std::vector<Link>& links() const { return links_; }
  /// Link index by name, or -1.
  int link_index(std::string_view name) const;
  /// Link index of each actuated joint, in joint order (the URDF's tree order).
  const std::vector<int>& joint_links() const { return joint_links_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<JointLimits>& limits() const { return limits_; }
  std::vector<JointLimits>& mutable_limits() { return limits_; }

  /// Pose of every link in the model's root frame; `poses` is resized once.
  void forward_kinematics(const Eigen::VectorXd& q, Poses& poses) const;
  Poses forward_kinematics(const Eigen::VectorXd& q) const;
  Eigen::Isometry3d frame_pose(const Poses& poses, const Frame& frame) const;

  /// Geometric Jacobian (root frame) of a point fixed in `link`, given at
  /// `point_in_link`; J is resized to 6 x dof. Rows 0-2 linear, 3-5 angular.
  void jacobian(const Poses& poses, int link, const Eigen::Vector3d& point_in_link,
                Jacobian& J) const;
  Jacobian jacobian(const Poses& poses, const Frame& frame) const;

  /// True when q has dof() finite entries, each within [lower, upper] (+tol).
  bool within_position_limits(const Eigen::VectorXd& q, double tol = 0.0) const;

 private:
  void add_link(const urdf::Link& link, int parent, const std::string& source);

  std::string name_;
  std::vector<Link> links_;            // parents before children
  std::vector<int> joint_links_;
  std::vector<std::string> joint_names_;
  std::vector<JointLimits> limits_;
};

/// Rotation from URDF roll-pitch-yaw (fixed axes x, y, z): R = Rz(y) Ry(p) Rx(r).
Eigen::Matrix3d rpy_to_matrix(const Eigen::Vector3d& rpy);
Eigen::Isometry3d make_pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace vsnet
