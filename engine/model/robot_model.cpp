#include "vsnet/model/robot_model.h"

#include "vsnet/common/format_double.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

namespace vsnet {
namespace {

// urdfdom reports parse errors through console_bridge only, and on some of
// them (an <inertial> it cannot read, a bad <limit>) it still returns a model
// with that element's link half read: its collision shapes silently gone.
// So every error it logs is an error here, whether or not a model came back.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!errors.empty()) errors += "; ";
    errors += text;
  }
  std::string errors;
};

// console_bridge's handler and level are process-global: serialise parses.
std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

// urdf::parseURDF with console_bridge's errors collected (and nothing printed);
// the log level is forced to ERROR for the call so that a caller's
// setLogLevel(NONE) cannot hide them.
urdf::ModelInterfaceSharedPtr parse_collecting_errors(const std::string& xml, std::string& errors) {
  std::lock_guard lock(console_mutex());
  CollectingHandler handler;
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.errors += (handler.errors.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(level);
  errors = handler.errors;
  return model;
}

// TinyXML parses recursively: bound the element nesting before handing it the
// text, so that a file of 100 000 nested elements is an error, not a stack
// overflow. Counts start tags minus end tags, skipping comments, processing
// instructions, CDATA, declarations and quoted attribute values.
void check_xml_nesting(const std::string& xml, const std::string& source) {
  int depth = 0;
  std::size_t i = 0;
  auto skip_past = [&](std::string_view end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string::npos ? xml.size() : at + end.size();
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) { skip_past("-->"); continue; }
    if (xml.compare(i, 9, "<![CDATA[") == 0) { skip_past("]]>"); continue; }
    if (xml.compare(i, 2, "<?") == 0) { skip_past("?>"); continue; }
    if (xml.compare(i, 2, "<!") == 0) { skip_past(">"); continue; }
    const bool closing = xml.compare(i, 2, "</") == 0;
    // the tag runs to the first '>' outside quotes
    char quote = 0;
    std::size_t j = i + 1;
    for (; j < xml.size(); ++j) {
      const char c = xml[j];
      if (quote) { if (c == quote) quote = 0; }
      else if (c == '"' || c == '\'') quote = c;
      else if (c == '>') break;
    }
    const bool self_closing = j < xml.size() && xml[j - 1] == '/';
    if (closing) --depth;
    else if (!self_closing && ++depth > kMaxUrdfNesting)
      throw ModelError(source + ": expected XML nested at most " + std::to_string(kMaxUrdfNesting) +
                       " elements deep, got deeper (a URDF needs 5)");
    i = j;
  }
}

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const urdf::Pose& p) {
  return finite(p.position) && std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) &&
         std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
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
    // written as "not good" so that a NaN size is bad too: a NaN shape is
    // one every distance query would skip
    const bool good = (s.type == Shape::Type::Box)
                          ? (s.size.allFinite() && s.size.minCoeff() > 0.0 && s.size.maxCoeff() <= kMaxLinkShapeSize)
                          : (s.radius > 0.0 && s.radius <= kMaxLinkShapeSize && s.length >= 0.0 &&
                             s.length <= kMaxLinkShapeSize);
    if (!good) {
      throw ModelError(source + ": link '" + link + "' <" + element + ">: " + to_string(s.type) +
                       " size must be in (0, " + format_number(kMaxLinkShapeSize) + "] m");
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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ModelError(path + ": cannot open URDF file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kMaxUrdfBytes)
    throw ModelError(path + ": expected a URDF file of at most " + std::to_string(kMaxUrdfBytes) +
                     " bytes, got " + (ec ? std::string("an unreadable size") : std::to_string(bytes)));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::stringstream text;
  text << in.rdbuf();
  RobotModel model = parse_urdf(text.str(), path);
  const std::filesystem::path p(path);
  const auto limits = p.parent_path() / (p.stem().string() + "_limits.yaml");
  if (std::filesystem::exists(limits)) model.load_limits_yaml(limits.string());
  return model;
}

namespace {

// A joint's limits as vsnet uses them. URDF has no "unlimited": urdfdom reads
// a missing velocity or effort as 0, and 0 must not mean infinite (the
// monitors would never flag that joint), so both must be positive and finite.
JointLimits read_joint_limits(const urdf::Joint& joint, const std::string& where) {
  JointLimits lim;
  if (!joint.limits) {
    if (joint.type == urdf::Joint::CONTINUOUS) return lim;
    throw ModelError(where + ": <limit> is required for revolute and prismatic joints");
  }
  const urdf::JointLimits& u = *joint.limits;
  if (joint.type != urdf::Joint::CONTINUOUS) {
    lim.lower = u.lower;
    lim.upper = u.upper;
    if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper))
      throw ModelError(where + " <limit>: lower and upper must be finite");
    if (!(lim.lower <= lim.upper)) throw ModelError(where + " <limit>: lower must not exceed upper");
  }
  if (!(u.velocity > 0.0) || !std::isfinite(u.velocity))
    throw ModelError(where + " <limit>: velocity must be a positive finite number [rad/s or m/s], got " +
                     format_number(u.velocity));
  if (!(u.effort > 0.0) || !std::isfinite(u.effort))
    throw ModelError(where + " <limit>: effort must be a positive finite number [Nm or N], got " +
                     format_number(u.effort));
  lim.velocity = u.velocity;
  lim.effort = u.effort;
  return lim;
}

// The unit joint axis; the components must be finite and their norm too
// (an axis of 1e200 would normalise to NaN).
Eigen::Vector3d read_joint_axis(const urdf::Joint& joint, const std::string& where) {
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  const double norm = axis.norm();
  if (!axis.allFinite() || !std::isfinite(norm))
    throw ModelError(where + " <axis>: axis must be finite with a finite length");
  if (!(norm > 1e-9)) throw ModelError(where + " <axis>: axis must be non-zero");
  return axis / norm;
}

Inertial read_inertial(const urdf::Inertial& in, const std::string& where) {
  const double entries[] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  for (double x : entries)
    if (!std::isfinite(x)) throw ModelError(where + ": mass and inertia must be finite");
  if (!finite(in.origin)) throw ModelError(where + " <origin>: must be finite");
  if (!(in.mass >= 0.0)) throw ModelError(where + ": mass must be >= 0");
  Inertial out;
  const Eigen::Isometry3d T = to_isometry(in.origin);
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out.mass = in.mass;
  out.com = T.translation();
  out.inertia = T.linear() * I * T.linear().transpose();
  return out;
}

template <class Element>
std::vector<std::pair<Eigen::Isometry3d, urdf::GeometrySharedPtr>> placed_geometry(
    const std::vector<std::shared_ptr<Element>>& elements, const std::string& where) {
  std::vector<std::pair<Eigen::Isometry3d, urdf::GeometrySharedPtr>> out;
  for (const auto& e : elements) {
    if (!finite(e->origin)) throw ModelError(where + " <origin>: must be finite");
    out.emplace_back(to_isometry(e->origin), e->geometry);
  }
  return out;
}

}  // namespace

// Everything of one URDF link but its place in the tree.
void RobotModel::add_link(const urdf::Link& ulink, int parent, const std::string& source) {
  Link link;
  link.name = ulink.name;
  link.parent = parent;
  if (const auto& joint = ulink.parent_joint) {
    link.joint_name = joint->name;
    const std::string where = source + ": joint '" + joint->name + "'";
    if (!finite(joint->parent_to_joint_origin_transform))
      throw ModelError(where + " <origin>: must be finite");
    link.origin = to_isometry(joint->parent_to_joint_origin_transform);
    switch (joint->type) {
      case urdf::Joint::FIXED: break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        link.prismatic = joint->type == urdf::Joint::PRISMATIC;
        link.axis = read_joint_axis(*joint, where);
        link.joint = static_cast<int>(joint_links_.size());
        limits_.push_back(read_joint_limits(*joint, where));
        joint_links_.push_back(static_cast<int>(links_.size()));
        joint_names_.push_back(joint->name);
        break;
      default:
        throw ModelError(where + ": joint type is not supported (only fixed, revolute, "
                                 "continuous and prismatic)");
    }
  }
  const std::string where = source + ": link '" + link.name + "'";
  if (ulink.inertial) {
    link.has_inertial = true;
    link.inertial = read_inertial(*ulink.inertial, where + " <inertial>");
  }
  link.collision = to_shapes(placed_geometry(ulink.collision_array, where + " <collision>"), source,
                             link.name, "collision", true);
  link.visual = to_shapes(placed_geometry(ulink.visual_array, where + " <visual>"), source,
                          link.name, "visual", false);
  links_.push_back(std::move(link));
}

RobotModel RobotModel::parse_urdf(const std::string& xml, const std::string& source) {
  check_xml_nesting(xml, source);
  std::string errors;
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_collecting_errors(xml, errors);
  if (!urdf_model || !errors.empty())
    throw ModelError(source + ": not a valid URDF" + (errors.empty() ? std::string() : ": " + errors));
  if (!urdf_model->getRoot()) throw ModelError(source + ": URDF has no root link");

  RobotModel model;
  model.name_ = urdf_model->getName();
  // depth-first from the root, so parents precede children and joints get
  // tree order. Each link once: a link with two parents or a joint cycle
  // would otherwise be walked forever.
  std::set<const urdf::Link*> visited;
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack = {{urdf_model->getRoot(), -1}};
  while (!stack.empty()) {
    auto [ulink, parent] = stack.back();
    stack.pop_back();
    if (!visited.insert(ulink.get()).second)
      throw ModelError(source + ": link '" + ulink->name +
                       "' is reached twice from the root (two parents, or a joint cycle)");
    const int index = static_cast<int>(model.links_.size());
    model.add_link(*ulink, parent, source);
    // push children reversed so the first child is visited first
    for (auto it = ulink->child_links.rbegin(); it != ulink->child_links.rend(); ++it)
      stack.emplace_back(*it, index);
  }
  // a link the walk did not reach would silently have no collision shapes
  for (const auto& [name, ulink] : urdf_model->links_)
    if (!visited.count(ulink.get()))
      throw ModelError(source + ": link '" + name + "' is not connected to the root link '" +
                       urdf_model->getRoot()->name + "' (a joint cycle, or a second tree)");
  return model;
}

namespace {

// "PATH:LINE: " for a node of the limits file (a line is what an editor needs).
std::string at_line(const std::string& path, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  std::string at = path;  // appended piecewise: GCC 12 misreads the one-expression form (-Wrestrict)
  if (!m.is_null()) (at += ':') += std::to_string(m.line + 1);
  at += ": ";
  return at;
}

YAML::Node load_limits_file(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxLimitsBytes)
    throw ModelError(path + ": expected a limits file of at most " + std::to_string(kMaxLimitsBytes) +
                     " bytes, got " + std::to_string(bytes));
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": " + e.what());
  }
}

// One entry of a limits file's `joints:` map, read into `lim` (the URDF's
// limits of that joint, or what an earlier entry set). Velocity, acceleration
// and jerk are positive; the optional position rows `lower` and `upper` [rad]
// are any finite numbers that keep lower < upper.
void read_joint_limits(const std::string& path, const std::string& name, const YAML::Node& row, JointLimits& lim) {
  // copies (YAML::Node is a handle): the loop's pair does not outlive its iteration
  std::optional<YAML::Node> lower_node, upper_node;
  for (const auto& field : row) {
    const std::string key = field.first.IsScalar() ? field.first.Scalar() : "?";
    const std::string where = at_line(path, field.second) + "joints." + name + "." + key;
    double value = 0.0;
    try {
      value = field.second.as<double>();
    } catch (const YAML::Exception&) {
      throw ModelError(where + ": expected a number");
    }
    const bool position_row = key == "lower" || key == "upper";
    if (position_row && !std::isfinite(value)) throw ModelError(where + ": expected a finite number");
    if (!position_row && (!(value > 0.0) || !std::isfinite(value)))
      throw ModelError(where + ": expected a positive number");
    if (key == "acceleration") lim.acceleration = value;
    else if (key == "jerk") lim.jerk = value;
    else if (key == "velocity") lim.velocity = value;
    else if (key == "lower") {
      lim.lower = value;
      lower_node.emplace(field.second);  // emplace: Node::operator= would write through the handle
    } else if (key == "upper") {
      lim.upper = value;
      upper_node.emplace(field.second);
    } else throw ModelError(where + ": unknown key (expected acceleration, jerk, lower, upper or velocity)");
  }
  if ((lower_node || upper_node) && !(lim.lower < lim.upper)) {
    // name the row the file gave; a lone row is checked against the URDF's other bound
    const YAML::Node& at = upper_node ? *upper_node : *lower_node;
    throw ModelError(at_line(path, at) + "joints." + name + ": expected lower < upper, got lower " +
                     format_double(lim.lower) + " and upper " + format_double(lim.upper) + " rad" +
                     (!lower_node || !upper_node ? " (the other bound is the URDF's)" : ""));
  }
}

}  // namespace

void RobotModel::load_limits_yaml(const std::string& path) {
  const YAML::Node root = load_limits_file(path);
  // yaml-cpp throws on operator[] of a scalar: check each level's type first
  if (!root.IsMap()) throw ModelError(at_line(path, root) + "expected a mapping with key 'joints'");
  const YAML::Node joints = root["joints"];
  if (!joints || !joints.IsMap())
    throw ModelError(at_line(path, joints ? joints : root) + "joints: expected a mapping of joint name -> limits");
  std::vector<JointLimits> next = limits_;  // all or nothing: a refused file leaves the model as it was
  for (const auto& entry : joints) {
    if (!entry.first.IsScalar()) throw ModelError(at_line(path, entry.first) + "joints: expected joint names");
    const std::string name = entry.first.Scalar();
    int j = -1;
    for (int i = 0; i < dof(); ++i)
      if (joint_names_[i] == name) j = i;
    if (j < 0) throw ModelError(at_line(path, entry.first) + "joints." + name + ": no such actuated joint in the URDF");
    if (!entry.second.IsMap())
      throw ModelError(at_line(path, entry.second) + "joints." + name +
                       ": expected a mapping {acceleration, jerk, velocity, lower, upper}");
    read_joint_limits(path, name, entry.second, next[j]);
  }
  limits_ = std::move(next);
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
