#include "vsnet/planning/arm_kinematics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vsnet::planning {

using Eigen::Matrix3d;
using Eigen::Vector3d;

LinkCapsule link_capsule(int link, const Shape& shape) {
  LinkCapsule c;
  c.link = link;
  const Vector3d centre = shape.pose.translation();
  const Vector3d axis = shape.pose.linear().col(2);
  switch (shape.type) {
    case Shape::Type::Sphere:
      c.a = c.b = centre;
      c.radius = shape.radius;
      break;
    case Shape::Type::Capsule:
    case Shape::Type::Cylinder:
      // a cylinder lies inside the capsule of its radius and length
      c.a = centre - 0.5 * shape.length * axis;
      c.b = centre + 0.5 * shape.length * axis;
      c.radius = shape.radius;
      c.exact = shape.type == Shape::Type::Capsule;
      break;
    case Shape::Type::Box:
      c.a = c.b = centre;
      c.radius = 0.5 * shape.size.norm();
      c.exact = false;
      break;
  }
  return c;
}

ArmKinematics::ArmKinematics(const RobotModel& model, const Eigen::Isometry3d& base, SincosKernel sincos)
    : dof_(model.dof()), base_(base), sincos_(sincos) {
  if (dof_ > kMaxJoints)
    throw std::invalid_argument("ArmKinematics: " + std::to_string(dof_) + " joints, at most " +
                                std::to_string(kMaxJoints));
  const std::vector<Link>& links = model.links();
  steps_.resize(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& link = links[i];
    Step& s = steps_[i];
    if (link.parent >= static_cast<int>(i))
      throw std::invalid_argument("ArmKinematics: link " + link.name + " listed before its parent");
    s.parent = link.parent;
    s.joint = link.joint;
    s.prismatic = link.prismatic;
    s.rotation = link.origin.linear();
    s.translation = link.origin.translation();
    s.axis = link.axis.normalized();
    s.z_axis = (s.axis - Vector3d::UnitZ()).norm() < 1e-15;
    for (const Shape& shape : link.collision) capsules_.push_back(link_capsule(static_cast<int>(i), shape));
    // a signed permutation: every column a +-unit vector
    s.permutation = true;
    for (int j = 0; j < 3; ++j) {
      int axis = 0;
      s.rotation.col(j).cwiseAbs().maxCoeff(&axis);
      s.column_of[j] = axis;
      s.column_sign[j] = s.rotation(axis, j) > 0 ? 1.0 : -1.0;
      s.permutation = s.permutation && (s.rotation.col(j) - s.column_sign[j] * Vector3d::Unit(axis)).norm() < 1e-12;
    }
  }
  // only links that carry capsules, and their ancestors, are placed
  std::vector<char> needed(links.size(), 0);
  for (const LinkCapsule& c : capsules_)
    for (int k = c.link; k >= 0 && !needed[k]; k = steps_[k].parent) needed[k] = 1;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (needed[i]) needed_.push_back(static_cast<int>(i));
  upstream_.assign(links.size() * dof_, 0);
  for (std::size_t i = 0; i < links.size(); ++i)
    for (int k = static_cast<int>(i); k >= 0; k = steps_[k].parent)
      if (steps_[k].joint >= 0) upstream_[i * dof_ + steps_[k].joint] = 1;
  compute_reach(model.limits());
}

void ArmKinematics::compute_reach(const std::vector<JointLimits>& limits) {
  reach_.assign(capsules_.size() * dof_, 0.0);
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    const LinkCapsule& cap = capsules_[c];
    // walk up from the capsule's link; `far` bounds the distance from the
    // current link's origin to every capsule point (triangle inequality)
    double far = std::max(cap.a.norm(), cap.b.norm()) + cap.radius;
    int child = -1;
    for (int k = cap.link; k >= 0; child = k, k = steps_[k].parent) {
      const Step& s = steps_[k];
      if (s.joint >= 0) {
        double bound = 1.0;  // prismatic: every point moves by |dq|
        if (!s.prismatic && child < 0) {
          // the capsule is on the joint's own link: its ends across the axis
          const Vector3d ea = cap.a - cap.a.dot(s.axis) * s.axis;
          const Vector3d eb = cap.b - cap.b.dot(s.axis) * s.axis;
          bound = std::max(ea.norm(), eb.norm()) + cap.radius;
        } else if (!s.prismatic) {
          // the axis runs through this link's origin: of the child's offset
          // only its part across the axis counts, the rest of the chain in full
          const Vector3d& t = steps_[child].translation;
          bound = (t - t.dot(s.axis) * s.axis).norm() + (far - t.norm());
        }
        reach_[c * dof_ + s.joint] = bound;
        // a prismatic joint lengthens the chain above it by up to its travel
        if (s.prismatic) far += std::max(std::abs(limits[s.joint].lower), std::abs(limits[s.joint].upper));
      }
      far += s.translation.norm();
    }
  }
}

void ArmKinematics::link_poses(const double* q, Poses& poses) const {
  double angles[kMaxJoints] = {}, sines[kMaxJoints], cosines[kMaxJoints];
  std::copy(q, q + dof_, angles);
  for (int i = 0; i < dof_; i += kLaneBlock) sincos_(angles + i, sines + i, cosines + i);
  for (int i : needed_) {
    const Step& s = steps_[i];
    const Eigen::Isometry3d& parent = s.parent >= 0 ? poses[s.parent] : base_;
    const Matrix3d parent_r = parent.linear();
    const Vector3d parent_p = parent.translation();
    Matrix3d r;
    if (s.permutation) {
      // a quarter-turn origin (the Panda's every joint): columns swapped and negated
      for (int j = 0; j < 3; ++j) r.col(j) = s.column_sign[j] * parent_r.col(s.column_of[j]);
    } else {
      r = parent_r * s.rotation;
    }
    Vector3d p = parent_p + parent_r * s.translation;
    if (s.joint >= 0) {
      const double qi = q[s.joint];
      if (s.prismatic) {
        p += r * (qi * s.axis);
      } else if (s.z_axis) {
        const double c = cosines[s.joint], sn = sines[s.joint];
        const Vector3d x = r.col(0), y = r.col(1);
        r.col(0) = c * x + sn * y;
        r.col(1) = c * y - sn * x;
      } else {
        r = r * Eigen::AngleAxisd(qi, s.axis).toRotationMatrix();
      }
    }
    poses[i].linear() = r;
    poses[i].translation() = p;
  }
}

void ArmKinematics::capsule_ends(const double* q, Poses& poses, const CapsuleFrame& out, const int* slot) const {
  link_poses(q, poses);
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    const LinkCapsule& cap = capsules_[c];
    const Eigen::Isometry3d& pose = poses[cap.link];
    const Vector3d a = pose * cap.a, b = pose * cap.b;
    const std::size_t k = slot ? static_cast<std::size_t>(slot[c]) : c;
    out.ax[k] = a.x(), out.ay[k] = a.y(), out.az[k] = a.z();
    out.bx[k] = b.x(), out.by[k] = b.y(), out.bz[k] = b.z();
  }
}

}  // namespace vsnet::planning
