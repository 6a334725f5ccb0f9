#include "vsnet/planning/panda_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vsnet::planning {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d rot_z(double angle) { return Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix(); }
Matrix3d rot_x(double angle) { return Eigen::AngleAxisd(angle, Vector3d::UnitX()).toRotationMatrix(); }

Vector3d any_perpendicular(const Vector3d& d) {
  const Vector3d other = std::abs(d.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return d.cross(other).normalized();
}

// The Panda's chain: joint origins as quarter turns about x, offsets only
// along the axes the geometry uses (the `free` entries may be anything).
void check_panda(const RobotModel& model) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("PandaIk: " + model.name() + " is not a Panda chain: " + what);
  };
  if (model.dof() != 7) fail(std::to_string(model.dof()) + " joints, not 7");
  const double turn[7] = {0.0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  // which translation components must be zero, per joint (x, y, z)
  const bool zero[7][3] = {{1, 1, 0}, {1, 1, 1}, {1, 0, 1}, {0, 1, 1}, {0, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int j = 0; j < 7; ++j) {
    const Link& link = model.links()[model.joint_links()[j]];
    const std::string name = model.joint_names()[j];
    if (link.prismatic) fail(name + " is prismatic");
    if ((link.axis - Vector3d::UnitZ()).norm() > 1e-9) fail(name + " does not turn about its z axis");
    if ((link.origin.linear() - rot_x(turn[j])).norm() > 1e-9) fail(name + " has another origin rotation");
    for (int i = 0; i < 3; ++i)
      if (zero[j][i] && std::abs(link.origin.translation()[i]) > 1e-9) fail(name + " has another origin offset");
    const int parent_joint = link.parent >= 0 ? model.links()[link.parent].joint : -1;
    if (j > 0 && link.parent != model.joint_links()[j - 1]) fail(name + " does not follow joint " + std::to_string(j));
    if (j == 0 && parent_joint >= 0) fail(name + " is not the first joint");
  }
}

}  // namespace

PandaIk::PandaIk(const RobotModel& model, const Eigen::Isometry3d& base, const Frame& tool) : base_(base) {
  check_panda(model);
  const std::vector<Link>& links = model.links();
  for (int j = 0; j < 7; ++j) {
    origin_[j] = links[model.joint_links()[j]].origin;
    lower_[j] = model.limits()[j].lower;
    upper_[j] = model.limits()[j].upper;
  }
  shoulder_height_ = origin_[0].translation().z();
  d3_ = -origin_[2].translation().y();
  a4_ = origin_[3].translation().x();
  x5_ = origin_[4].translation().x();
  y5_ = origin_[4].translation().y();
  a7_ = origin_[6].translation().x();
  // the tool must ride on link 7 through fixed joints only
  const int link7 = model.joint_links()[6];
  if (tool.link < 0 || tool.link >= static_cast<int>(links.size()))
    throw std::invalid_argument("PandaIk: the tool's link index is out of range");
  tool_in_link7_ = tool.offset;
  int k = tool.link;
  for (; k != link7; k = links[k].parent) {
    if (k < 0 || links[k].joint >= 0)
      throw std::invalid_argument("PandaIk: the tool's link " + links[tool.link].name + " is not fixed to " +
                                  links[link7].name);
    tool_in_link7_ = links[k].origin * tool_in_link7_;
  }
}

Eigen::Isometry3d PandaIk::forward(const JointVector7& q) const {
  Eigen::Isometry3d pose = base_;
  for (int j = 0; j < 7; ++j) pose = pose * origin_[j] * Eigen::AngleAxisd(q[j], Vector3d::UnitZ());
  return pose * tool_in_link7_;
}

bool PandaIk::within_limits(JointVector7& q, double margin) const {
  for (int j = 0; j < 7; ++j) {
    // the limits of joint 6 exceed pi: an angle may need a turn to lie within
    double v = std::remainder(q[j], 2 * M_PI);
    if (v < lower_[j] + margin) v += 2 * M_PI;
    if (v > upper_[j] - margin) v -= 2 * M_PI;
    if (v < lower_[j] + margin || v > upper_[j] - margin) return false;
    q[j] = v;
  }
  return true;
}

// Up to 8 candidates for link 7's pose in the root frame and this q7
// (unverified; see the header for the geometry).
void PandaIk::candidates(const Eigen::Isometry3d& link7, double q7, std::vector<JointVector7>& out) const {
  const Matrix3d r6 = link7.linear() * rot_z(q7).transpose() * origin_[6].linear().transpose();
  const Vector3d wrist = link7.translation() - r6 * origin_[6].translation();  // O6 = O5
  const Vector3d z6 = r6.col(2);
  const Vector3d shoulder(0.0, 0.0, shoulder_height_);  // O2 = O1
  const Vector3d across = wrist - shoulder;
  const double reach = across.norm();
  if (reach < 1e-9) return;
  const Vector3d e1 = across / reach;
  // elbow: u = O2 - O4 and v = O5 - O4 in link 4's plane, u.v = alpha c4 + beta s4
  const double alpha = -a4_ * x5_ - d3_ * y5_, beta = a4_ * y5_ - d3_ * x5_;
  const double k = 0.5 * (a4_ * a4_ + d3_ * d3_ + x5_ * x5_ + y5_ * y5_ - reach * reach);
  const double rho = std::hypot(alpha, beta);
  if (std::abs(k) > rho) return;  // out of reach for this q7
  const double phi0 = std::atan2(beta, alpha), delta = std::acos(std::clamp(k / rho, -1.0, 1.0));
  const Vector3d n1 = any_perpendicular(e1), n2 = e1.cross(n1);
  for (double q4 : {phi0 + delta, phi0 - delta}) {
    const double c4 = std::cos(q4), s4 = std::sin(q4);
    const Vector3d u(-a4_ * c4 - d3_ * s4, a4_ * s4 - d3_ * c4, 0.0), v(x5_, y5_, 0.0);
    const Vector3d e1p = (v - u).normalized(), e2p(-e1p.y(), e1p.x(), 0.0);
    // swivel phi of the arm plane about O2-O6: y4 . z6 = 0, A cos + B sin = -C
    const double a = -e2p.y() * n2.dot(z6), b = e2p.y() * n1.dot(z6), c = e1p.y() * e1.dot(z6);
    const double r = std::hypot(a, b);
    if (r < 1e-12 || std::abs(c) > r * (1.0 + 1e-12)) continue;
    const double psi = std::atan2(b, a), gamma = std::acos(std::clamp(-c / r, -1.0, 1.0));
    for (double phi : {psi + gamma, psi - gamma}) {
      const Vector3d z4 = std::cos(phi) * n1 + std::sin(phi) * n2;
      const Vector3d e2 = std::sin(phi) * n1 - std::cos(phi) * n2;
      Matrix3d world, plane;
      world << e1, e2, z4;
      plane << e1p, e2p, Vector3d::UnitZ();
      const Matrix3d r4 = world * plane.transpose();
      const Matrix3d r3 = r4 * rot_z(q4).transpose() * origin_[3].linear().transpose();
      const Matrix3d m = r4.transpose() * r6;  // = Ry(q5) Rz(q6)
      const double q5 = std::atan2(m(0, 2), m(2, 2)), q6 = std::atan2(m(1, 0), m(1, 1));
      // r3 = Rz(q1) Ry(q2) Rz(q3), two mirror branches
      const double sb = std::hypot(r3(0, 2), r3(1, 2));
      for (double sign : {1.0, -1.0}) {
        JointVector7 q;
        if (sb > 1e-9) {
          q << std::atan2(sign * r3(1, 2), sign * r3(0, 2)), std::atan2(sign * sb, r3(2, 2)),
              std::atan2(sign * r3(2, 1), -sign * r3(2, 0)), q4, q5, q6, q7;
        } else if (sign > 0 && r3(2, 2) > 0) {
          // q2 = 0: only q1 + q3 is fixed; take q1 = 0 (q2 = pi is beyond the limits)
          q << 0.0, 0.0, std::atan2(r3(1, 0), r3(0, 0)), q4, q5, q6, q7;
        } else {
          continue;
        }
        out.push_back(q);
      }
    }
  }
}

int PandaIk::solve_with_q7(const Eigen::Isometry3d& tool_world, double q7, const IkOptions& options,
                           std::vector<JointVector7>& out) const {
  const Eigen::Isometry3d link7 = base_.inverse() * tool_world * tool_in_link7_.inverse();
  std::vector<JointVector7> found;
  found.reserve(8);
  candidates(link7, q7, found);
  int kept = 0;
  const std::size_t first = out.size();
  for (JointVector7 q : found) {
    if (!within_limits(q, options.limit_margin)) continue;
    const Eigen::Isometry3d pose = forward(q);
    const double position_error = (pose.translation() - tool_world.translation()).norm();
    const double rotation_error = Eigen::AngleAxisd(pose.linear().transpose() * tool_world.linear()).angle();
    if (position_error > options.tolerance_m || rotation_error > options.tolerance_rad) continue;
    bool repeated = false;  // coinciding branches (a double root)
    for (std::size_t i = first; i < out.size(); ++i) repeated = repeated || (out[i] - q).cwiseAbs().maxCoeff() < 1e-9;
    if (repeated) continue;
    out.push_back(q);
    ++kept;
  }
  return kept;
}

std::vector<JointVector7> PandaIk::solve(const Eigen::Isometry3d& tool_world, const IkOptions& options) const {
  std::vector<JointVector7> out;
  const double lo = lower_[6] + options.limit_margin, hi = upper_[6] - options.limit_margin;
  const int n = std::max(1, options.q7_samples);
  for (int i = 0; i < n; ++i) {
    const double q7 = n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1);
    solve_with_q7(tool_world, q7, options, out);
  }
  return out;
}

}  // namespace vsnet::planning
