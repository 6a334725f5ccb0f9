#include "vsnet/sim/monitors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "vsnet/geometry/gjk.h"

namespace vsnet {

// ================================================================= contacts

ContactMonitor::ContactMonitor(SimWorld& sim) : sim_(sim) { contacts_.reserve(32); }

void ContactMonitor::add(double t, int link, int other, bool self, int other_link, double depth,
                         const Eigen::Vector3d& position) {
  const int other_index = self ? other_link : other;
  for (Contact& c : contacts_) {
    if (c.link_index == link && c.obstacle_index == other_index && c.self == self) {
      if (depth > c.depth) {
        c.depth = depth;
        c.position = position;
      }
      return;
    }
  }
  Contact& c = contacts_.emplace_back();
  c.t = t;
  c.link = sim_.link_name(link);
  c.obstacle = self ? sim_.link_name(other_link) : sim_.obstacle_names()[other];
  c.depth = depth;
  c.self = self;
  c.link_index = link;
  c.obstacle_index = other_index;
  c.position = position;
}

const std::vector<Contact>& ContactMonitor::update(double t) {
  contacts_.clear();
  btDispatcher* dispatcher = sim_.bullet_world().getDispatcher();
  const int manifolds = dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    if (manifold->getNumContacts() == 0) continue;
    ObjectTag ta = SimWorld::tag(*manifold->getBody0());
    ObjectTag tb = SimWorld::tag(*manifold->getBody1());
    const bool swapped = ta.kind != ObjectTag::Kind::Robot;
    if (swapped) std::swap(ta, tb);
    if (ta.kind != ObjectTag::Kind::Robot) continue;
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& p = manifold->getContactPoint(k);
      const double distance = p.getDistance();  // [m] < 0 penetrating
      if (!(distance < 0.0)) continue;
      // compound child indices say which link's shape touches
      const int child_a = swapped ? p.m_index1 : p.m_index0;
      const int child_b = swapped ? p.m_index0 : p.m_index1;
      const btVector3& on_robot = swapped ? p.getPositionWorldOnB() : p.getPositionWorldOnA();
      const Eigen::Vector3d position(on_robot.x(), on_robot.y(), on_robot.z());
      const int link_a = sim_.shape_link(ta.index, std::max(child_a, 0));
      if (tb.kind == ObjectTag::Kind::Robot) {
        const int link_b = sim_.shape_link(tb.index, std::max(child_b, 0));
        if (!sim_.self_pair(link_a, link_b)) continue;
        add(t, link_a, -1, true, link_b, -distance, position);
      } else {
        add(t, link_a, tb.index, false, -1, -distance, position);
      }
    }
  }
  if (!contacts_.empty()) {
    ++contact_ticks_;
    if (!first_) first_ = contacts_.front();
  }
  return contacts_;
}

const std::vector<Contact>& ContactMonitor::check_configuration(const Eigen::VectorXd& q, double t) {
  sim_.set_configuration(q);
  return update(t);
}

// ================================================================ clearance

ClearanceMonitor::ClearanceMonitor(const RobotModel& model, const Eigen::Isometry3d& base,
                                   const std::vector<Obstacle>& obstacles, bool ground, double cutoff)
    : query_(model, base, obstacles, ground, cutoff) {
  for (const Obstacle& o : obstacles) obstacle_names_.push_back(o.name);
  const std::vector<Link>& links = model.links();
  per_link_.resize(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    per_link_[i].link = links[i].name;
    per_link_[i].link_index = static_cast<int>(i);
  }
}

const Clearance& ClearanceMonitor::update(const Poses& poses) {
  query_.update_nearest(poses, false);
  return collect();
}

const Clearance& ClearanceMonitor::update(const Poses& poses, std::vector<ProximityPair>& pairs) {
  query_.update(poses, pairs);
  return collect();
}

const Clearance& ClearanceMonitor::update_world(const Poses& world_poses) {
  query_.update_nearest(world_poses, true);
  return collect();
}

void ClearanceMonitor::set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement) {
  query_.set_obstacle_pose(obstacle, displacement);
}

const Clearance& ClearanceMonitor::collect() {
  const std::vector<ProximityQuery::LinkNearest>& nearest = query_.per_link();
  minimum_.distance = std::numeric_limits<double>::infinity();
  int best_link = -1;
  for (std::size_t i = 0; i < per_link_.size(); ++i) {
    Clearance& c = per_link_[i];
    const ProximityQuery::LinkNearest& n = nearest[i];
    c.distance = n.distance;
    if (n.obstacle < 0) continue;
    // the names are assigned only when they change: no allocation per tick
    if (c.obstacle_index != n.obstacle) {
      c.obstacle_index = n.obstacle;
      c.obstacle = obstacle_names_[n.obstacle];
    }
    c.point_robot = n.point_robot;
    c.point_obstacle = n.point_obstacle;
    if (c.distance < minimum_.distance) {
      minimum_.distance = c.distance;
      best_link = static_cast<int>(i);
    }
  }
  if (best_link >= 0) {
    const Clearance& c = per_link_[best_link];
    minimum_.link_index = c.link_index;
    if (minimum_.link != c.link) minimum_.link = c.link;
    minimum_.obstacle_index = c.obstacle_index;
    if (minimum_.obstacle != c.obstacle) minimum_.obstacle = c.obstacle;
    minimum_.point_robot = c.point_robot;
    minimum_.point_obstacle = c.point_obstacle;
  }
  return minimum_;
}

// =================================================================== limits

const char* to_string(LimitKind kind) {
  switch (kind) {
    case LimitKind::Position: return "position";
    case LimitKind::Velocity: return "velocity";
    case LimitKind::Acceleration: return "acceleration";
    case LimitKind::Jerk: return "jerk";
  }
  return "?";
}

LimitMonitor::LimitMonitor(const std::vector<JointLimits>& limits, double dt, double relative_tolerance)
    : limits_(limits), dt_(dt), tolerance_(relative_tolerance) {
  if (!(dt > 0.0)) throw std::invalid_argument("LimitMonitor: dt must be positive");
  reset();
}

void LimitMonitor::reset() {
  const auto n = static_cast<Eigen::Index>(limits_.size());
  prev_cmd_ = Eigen::VectorXd::Zero(n);
  prev_acc_ = Eigen::VectorXd::Zero(n);
  acc_ = Eigen::VectorXd::Zero(n);
  jerk_ = Eigen::VectorXd::Zero(n);
  counts_ = {0, 0, 0, 0};
  first_.reset();
}

int LimitMonitor::update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq_cmd) {
  int violations = 0;
  auto flag = [&](int joint, LimitKind kind, double value, double limit) {
    ++violations;
    ++counts_[static_cast<int>(kind)];
    if (!first_) first_ = LimitViolation{t, joint, kind, value, limit};
  };
  const double slack = 1.0 + tolerance_;
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    const JointLimits& lim = limits_[j];
    const int jj = static_cast<int>(j);
    const double v = dq_cmd[jj];
    const double a = (v - prev_cmd_[jj]) / dt_;
    const double jerk = (a - prev_acc_[jj]) / dt_;
    acc_[jj] = a;
    jerk_[jj] = jerk;
    const double pos_tol = tolerance_ * std::max(1.0, std::max(std::abs(lim.lower), std::abs(lim.upper)));
    // Past a limit counts when the last command drove the joint outward, or
    // by more than kPositionDrift whatever the command: a start exactly on a
    // limit, commanded inward, may still drift a few micro-radians past it in
    // Bullet's soft limit constraint, and that is not the controller's doing.
    const double drift_tol = std::max(pos_tol, kPositionDrift);
    const double last = prev_cmd_[jj];
    if (q[jj] > lim.upper + (last > 0.0 ? pos_tol : drift_tol)) flag(jj, LimitKind::Position, q[jj], lim.upper);
    else if (q[jj] < lim.lower - (last < 0.0 ? pos_tol : drift_tol)) flag(jj, LimitKind::Position, q[jj], lim.lower);
    if (std::abs(v) > lim.velocity * slack) flag(jj, LimitKind::Velocity, v, lim.velocity);
    if (std::abs(a) > lim.acceleration * slack) flag(jj, LimitKind::Acceleration, a, lim.acceleration);
    if (std::abs(jerk) > lim.jerk * slack) flag(jj, LimitKind::Jerk, jerk, lim.jerk);
  }
  prev_cmd_ = dq_cmd;
  prev_acc_ = acc_;
  return violations;
}

std::string LimitMonitor::first_violation_text() const {
  if (!first_) return "";
  static constexpr const char* kUnits[] = {"rad", "rad/s", "rad/s^2", "rad/s^3"};
  const LimitViolation& v = *first_;
  const bool below = v.kind == LimitKind::Position ? v.value < v.limit : false;
  char text[160];
  std::snprintf(text, sizeof text, "limit violation at t=%.3f s: joint %d %s %.6g %s %s%.6g %s", v.t,
                v.joint + 1, to_string(v.kind), v.value, below ? "<" : ">",
                v.kind == LimitKind::Position ? "" : "+-", v.limit, kUnits[static_cast<int>(v.kind)]);
  return text;
}

void add_clearance_contacts(double t, const ClearanceMonitor& clearance, std::vector<Contact>& contacts) {
  for (const Clearance& c : clearance.per_link()) {
    if (!(c.distance < 0.0)) continue;
    bool known = false;
    for (const Contact& k : contacts) known = known || (!k.self && k.link == c.link && k.obstacle == c.obstacle);
    if (known) continue;
    Contact contact;
    contact.t = t;
    contact.link = c.link;
    contact.obstacle = c.obstacle;
    contact.depth = -c.distance;
    contact.link_index = c.link_index;
    contact.obstacle_index = c.obstacle_index;
    contact.position = c.point_robot;
    contacts.push_back(contact);
  }
}

}  // namespace vsnet
