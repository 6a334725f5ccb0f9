#include "vsnet/model/robot_model.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

namespace vsnet {
namespace {

// urdfdom reports parse errors through console_bridge only; collect them so the
// ModelError can say which element was wrong instead of printing to stderr.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

// console_bridge's handler is process-global: serialise parses.
std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

// Converts a link's URDF geometry list to shapes. A cylinder with a sphere of
// its radius at each end is a capsule, the way franka_description writes them.
std::vector<Shape> to_shapes(const std::vector<std::pair<Eigen::Isometry3d, urdf::GeometrySharedPtr>>& items,
                             const std::string& source, const std::string& link, const char* element,
                             bool meshes_are_errors) {
  struct Item {
    Shape shape;
    bool used = false;
  };
  std::vector<Item> parsed;
  for (const auto& [origin, geometry] : items) {
    if (!geometry) continue;
    switch (geometry->type) {
      case urdf::Geometry::SPHERE:
        parsed.push_back({Shape::sphere(static_cast<urdf::Sphere&>(*geometry).radius, origin)});
        break;
      case urdf::Geometry::BOX: {
        const auto& d = static_cast<urdf::Box&>(*geometry).dim;
        parsed.push_back({Shape::box(Eigen::Vector3d(d.x, d.y, d.z), origin)});
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<urdf::Cylinder&>(*geometry);
        parsed.push_back({Shape::cylinder(c.radius, c.length, origin)});
        break;
      }
      case urdf::Geometry::MESH:
        if (meshes_are_errors) {
          throw ModelError(source + ": link '" + link + "' <" + element +
                           ">: mesh geometry is not supported for collision; use box, cylinder, "
                           "sphere or capsule (cylinder + two end spheres)");
        }
        break;
    }
  }
  constexpr double kTol = 1e-6;
  std::vector<Shape> shapes;
  for (auto& cyl : parsed) {
    if (cyl.shape.type != Shape::Type::Cylinder) continue;
    const Eigen::Vector3d axis = cyl.shape.pose.linear().col(2);
    const Eigen::Vector3d centre = cyl.shape.pose.translation();
    Item* caps[2] = {nullptr, nullptr};
    for (int end = 0; end < 2; ++end) {
      const Eigen::Vector3d tip = centre + (end == 0 ? 0.5 : -0.5) * cyl.shape.length * axis;
      for (auto& sph : parsed) {
        if (sph.used || sph.shape.type != Shape::Type::Sphere) continue;
        if (std::abs(sph.shape.radius - cyl.shape.radius) < kTol &&
            (sph.shape.pose.translation() - tip).norm() < kTol) {
          caps[end] = &sph;
          break;
        }
      }
    }
    if (caps[0] && caps[1]) {
      caps[0]->used = caps[1]->used = cyl.used = true;
      shapes.push_back(Shape::capsule(cyl.shape.radius, cyl.shape.length, cyl.shape.pose));
    }
  }
  for (const auto& item : parsed) {
    if (!item.used) shapes.push_back(item.shape);
  }
  for (const auto& s : shapes) {
    const bool bad = (s.type == Shape::Type::Box) ? (s.size.minCoeff() <= 0.0)
                                                   : (s.radius <= 0.0 || s.length < 0.0);
    if (bad) {
      throw ModelError(source + ": link '" + link + "' <" + element + ">: " + to_string(s.type) +
                       " has a non-positive size");
    }
  }
  return shapes;
}

}  // namespace

Eigen::Matrix3d rpy_to_matrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d make_pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rpy_to_matrix(rpy);
  T.translation() = xyz;
  return T;
}

RobotModel RobotModel::load_urdf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::stringstream text;
  text << in.rdbuf();
  RobotModel model = parse_urdf(text.str(), path);
  const std::filesystem::path p(path);
  const auto limits = p.parent_path() / (p.stem().string() + "_limits.yaml");
  if (std::filesystem::exists(limits)) model.load_limits_yaml(limits.string());
  return model;
}

RobotModel RobotModel::parse_urdf(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    std::lock_guard lock(console_mutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf_model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf_model) {
      throw ModelError(source + ": not a valid URDF" +
                       (handler.messages.empty() ? std::string() : ": " + handler.messages));
    }
  }
  if (!urdf_model->getRoot()) throw ModelError(source + ": URDF has no root link");

  RobotModel model;
  model.name_ = urdf_model->getName();
  // depth-first from the root, so parents precede children and joints get tree order
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack = {{urdf_model->getRoot(), -1}};
  while (!stack.empty()) {
    auto [ulink, parent] = stack.back();
    stack.pop_back();
    Link link;
    link.name = ulink->name;
    link.parent = parent;
    if (const auto& joint = ulink->parent_joint) {
      link.joint_name = joint->name;
      link.origin = to_isometry(joint->parent_to_joint_origin_transform);
      const std::string where = source + ": joint '" + joint->name + "'";
      switch (joint->type) {
        case urdf::Joint::FIXED: break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          link.prismatic = joint->type == urdf::Joint::PRISMATIC;
          Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
          if (!(axis.norm() > 1e-9)) throw ModelError(where + " <axis>: axis must be non-zero");
          link.axis = axis.normalized();
          link.joint = static_cast<int>(model.joint_links_.size());
          model.joint_links_.push_back(static_cast<int>(model.links_.size()));
          model.joint_names_.push_back(joint->name);
          JointLimits lim;
          if (joint->limits) {
            if (joint->type != urdf::Joint::CONTINUOUS) {
              lim.lower = joint->limits->lower;
              lim.upper = joint->limits->upper;
              if (!(lim.lower <= lim.upper))
                throw ModelError(where + " <limit>: lower must not exceed upper");
            }
            if (joint->limits->velocity > 0) lim.velocity = joint->limits->velocity;
            if (joint->limits->effort > 0) lim.effort = joint->limits->effort;
          } else if (joint->type != urdf::Joint::CONTINUOUS) {
            throw ModelError(where + ": <limit> is required for revolute and prismatic joints");
          }
          model.limits_.push_back(lim);
          break;
        }
        default:
          throw ModelError(where + ": joint type is not supported (only fixed, revolute, "
                                   "continuous and prismatic)");
      }
    }
    if (const auto& in = ulink->inertial) {
      link.has_inertial = true;
      const Eigen::Isometry3d T = to_isometry(in->origin);
      Eigen::Matrix3d I;
      I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
      link.inertial.mass = in->mass;
      link.inertial.com = T.translation();
      link.inertial.inertia = T.linear() * I * T.linear().transpose();
      if (!(in->mass >= 0.0))
        throw ModelError(source + ": link '" + link.name + "' <inertial>: mass must be >= 0");
    }
    std::vector<std::pair<Eigen::Isometry3d, urdf::GeometrySharedPtr>> collisions, visuals;
    for (const auto& c : ulink->collision_array) collisions.emplace_back(to_isometry(c->origin), c->geometry);
    for (const auto& v : ulink->visual_array) visuals.emplace_back(to_isometry(v->origin), v->geometry);
    link.collision = to_shapes(collisions, source, link.name, "collision", true);
    link.visual = to_shapes(visuals, source, link.name, "visual", false);

    const int index = static_cast<int>(model.links_.size());
    model.links_.push_back(std::move(link));
    // push children reversed so the first child is visited first
    for (auto it = ulink->child_links.rbegin(); it != ulink->child_links.rend(); ++it)
      stack.emplace_back(*it, index);
  }
  return model;
}

void RobotModel::load_limits_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": " + e.what());
  }
  const YAML::Node joints = root["joints"];
  if (!joints || !joints.IsMap()) throw ModelError(path + ": expected a mapping 'joints'");
  for (const auto& entry : joints) {
    const std::string name = entry.first.as<std::string>();
    int j = -1;
    for (int i = 0; i < dof(); ++i)
      if (joint_names_[i] == name) j = i;
    if (j < 0) throw ModelError(path + ": joints." + name + ": no such actuated joint in the URDF");
    for (const auto& field : entry.second) {
      const std::string key = field.first.as<std::string>();
      double value = 0.0;
      try {
        value = field.second.as<double>();
      } catch (const YAML::Exception&) {
        throw ModelError(path + ":" + std::to_string(field.second.Mark().line + 1) + ": joints." +
                         name + "." + key + ": expected a number");
      }
      if (!(value > 0.0) || !std::isfinite(value))
        throw ModelError(path + ": joints." + name + "." + key + ": expected a positive number");
      if (key == "acceleration") limits_[j].acceleration = value;
      else if (key == "jerk") limits_[j].jerk = value;
      else if (key == "velocity") limits_[j].velocity = value;
      else
        throw ModelError(path + ": joints." + name + "." + key +
                         ": unknown key (expected acceleration, jerk or velocity)");
    }
  }
}

int RobotModel::link_index(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

void RobotModel::forward_kinematics(const Eigen::VectorXd& q, Poses& poses) const {
  poses.resize(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& link = links_[i];
    Eigen::Isometry3d T = link.parent < 0 ? Eigen::Isometry3d::Identity() : poses[link.parent] * link.origin;
    if (link.joint >= 0) {
      const double qi = q[link.joint];
      if (link.prismatic) {
        T.translation() += T.linear() * (link.axis * qi);
      } else {
        T.linear() = T.linear() * Eigen::AngleAxisd(qi, link.axis).toRotationMatrix();
      }
    }
    poses[i] = T;
  }
}

Poses RobotModel::forward_kinematics(const Eigen::VectorXd& q) const {
  Poses poses;
  forward_kinematics(q, poses);
  return poses;
}

Eigen::Isometry3d RobotModel::frame_pose(const Poses& poses, const Frame& frame) const {
  return poses[frame.link] * frame.offset;
}

void RobotModel::jacobian(const Poses& poses, int link, const Eigen::Vector3d& point_in_link,
                          Jacobian& J) const {
  J.setZero(6, dof());
  const Eigen::Vector3d p = poses[link] * point_in_link;
  for (int i = link; i >= 0; i = links_[i].parent) {
    const Link& l = links_[i];
    if (l.joint < 0) continue;
    const Eigen::Vector3d z = poses[i].linear() * l.axis;
    if (l.prismatic) {
      J.block<3, 1>(0, l.joint) = z;
    } else {
      J.block<3, 1>(0, l.joint) = z.cross(p - poses[i].translation());
      J.block<3, 1>(3, l.joint) = z;
    }
  }
}

Jacobian RobotModel::jacobian(const Poses& poses, const Frame& frame) const {
  Jacobian J;
  jacobian(poses, frame.link, frame.offset.translation(), J);
  return J;
}

bool RobotModel::within_position_limits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    if (!std::isfinite(q[i]) || q[i] < limits_[i].lower - tol || q[i] > limits_[i].upper + tol)
      return false;
  }
  return true;
}

}  // namespace vsnet
