#pragma once
// Forward kinematics of a robot's collision capsules for planning: the
// model's link chain flattened once (parents before children, every link
// origin as a rotation and a translation), so one configuration costs a
// handful of 3x3 products and no heap allocation.
//
// Also the motion bound of the whole-arm motion check: for a capsule c and an
// actuated joint i upstream of it, reach(i, c) [m] bounds the distance from
// joint i's axis to every point of c (radius included) over ALL
// configurations, so moving the joints by dq moves every point of c by at
// most sum_i |dq_i| reach(i, c) (each joint's contribution is a rotation
// about its axis; a prismatic joint moves every downstream point by |dq_i|).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/model/robot_model.h"
#include "vsnet/planning/arm_kernels.h"

namespace vsnet::planning {

/// The most actuated joints a planning model handles (fixed-size buffers).
constexpr int kMaxJoints = 16;  // a multiple of kLaneBlock (sincos runs in blocks)

/// A collision capsule of the robot in its link frame. Robot spheres are
/// capsules of length 0; cylinders and boxes are replaced by a capsule that
/// contains them (a cylinder: the capsule of its radius and length; a box:
/// its circumscribed sphere), so checks against it stay sound.
struct LinkCapsule {
  int link = 0;                                   // URDF link index
  Eigen::Vector3d a = Eigen::Vector3d::Zero();    // [m] core segment ends, link frame
  Eigen::Vector3d b = Eigen::Vector3d::Zero();    // [m]
  double radius = 0.0;                            // [m]
  bool exact = true;                              // false: a containing capsule of a cylinder or box
};

/// Where capsule_ends writes the world-frame ends (index = capsule): six
/// caller-owned arrays of at least capsule_count() doubles each.
struct CapsuleFrame {
  double *ax = nullptr, *ay = nullptr, *az = nullptr, *bx = nullptr, *by = nullptr, *bz = nullptr;  // [m]
};

class ArmKinematics {
 public:
  /// `base`: world <- the model's root link; `sincos` from pick_kernels.
  ArmKinematics(const RobotModel& model, const Eigen::Isometry3d& base, SincosKernel sincos = pick_kernels().sincos);

  int dof() const { return dof_; }
  int capsule_count() const { return static_cast<int>(capsules_.size()); }
  const std::vector<LinkCapsule>& capsules() const { return capsules_; }
  const Eigen::Isometry3d& base() const { return base_; }

  /// World pose at q of every link that carries a capsule, and of their
  /// ancestors, into `poses` (index as in the model; sized by the caller to
  /// the model's link count; other entries are left as they are).
  void link_poses(const double* q, Poses& poses) const;
  /// World-frame ends of every capsule at q; `poses` is scratch (link_poses).
  /// Capsule c goes to index slot[c] of `out` (slot null: index c).
  void capsule_ends(const double* q, Poses& poses, const CapsuleFrame& out, const int* slot = nullptr) const;

  /// reach(i, c) [m], see the file comment; 0 when joint i does not move c.
  double reach(int joint, int capsule) const { return reach_[capsule * dof_ + joint]; }
  /// True when joint i moves link `link` (it lies upstream of it).
  bool moves(int joint, int link) const { return upstream_[link * dof_ + joint] != 0; }
  int link_count() const { return static_cast<int>(steps_.size()); }

 private:
  struct Step {
    int parent = -1;   // link index, -1 for the root
    int joint = -1;    // actuated joint index, -1 fixed
    bool prismatic = false;
    bool z_axis = true;  // the joint axis is the joint frame's z (the fast path)
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // origin, parent -> joint frame
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // [m]
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    bool permutation = false;        // rotation is a signed permutation:
    int column_of[3] = {0, 1, 2};    // its column j = column_sign[j] * e_{column_of[j]}
    double column_sign[3] = {1, 1, 1};
  };
  void compute_reach(const std::vector<JointLimits>& limits);

  int dof_ = 0;
  Eigen::Isometry3d base_;
  SincosKernel sincos_;
  std::vector<Step> steps_;
  std::vector<int> needed_;  // links placed by link_poses: capsule carriers and their ancestors
  std::vector<LinkCapsule> capsules_;
  std::vector<double> reach_;     // capsule-major, dof_ per capsule
  std::vector<char> upstream_;    // link-major, dof_ per link
};

/// The capsule of a robot collision shape in its link frame (see LinkCapsule).
LinkCapsule link_capsule(int link, const Shape& shape);

}  // namespace vsnet::planning
