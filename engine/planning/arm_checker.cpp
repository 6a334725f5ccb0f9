#include "vsnet/planning/arm_checker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vsnet/sim/sim_world.h"

namespace vsnet::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Slack [m] given to the batch bounds for rounding: a lane counts as clear
// only when its bound exceeds the threshold by this much.
constexpr double kBoundSlack = 1e-9;
constexpr double kFar = 1e6;  // [m] where padding lanes sit
// The motion check's steps grow with the clearance it can prove; beyond this
// much [m] above the margin a cheap (looser) bound is good enough for a step.
constexpr double kLooseBeyond = 0.1;

int padded(int n) { return (n + kLaneBlock - 1) / kLaneBlock * kLaneBlock; }

// The ground-exempt links, as SimWorld decides them: the root, and links
// joined to an exempt parent by a fixed joint or a revolute joint about the
// world vertical (checked at q = 0; such a chain keeps its axes vertical).
std::vector<char> ground_exempt_links(const RobotModel& model, const Eigen::Isometry3d& base) {
  const std::vector<Link>& links = model.links();
  const Poses zero = model.forward_kinematics(Eigen::VectorXd::Zero(model.dof()));
  std::vector<char> exempt(links.size(), 0);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& link = links[i];
    if (link.parent < 0) {
      exempt[i] = 1;
      continue;
    }
    bool keeps_height = link.joint < 0;
    if (link.joint >= 0 && !link.prismatic) {
      const Eigen::Vector3d axis = base.linear() * zero[i].linear() * link.axis;
      keeps_height = std::abs(axis.normalized().z()) > 1.0 - 1e-9;
    }
    exempt[i] = exempt[link.parent] && keeps_height;
  }
  return exempt;
}

}  // namespace

ArmChecker::ArmChecker(const RobotModel& model, const Eigen::Isometry3d& base,
                       const std::vector<Obstacle>& obstacles, const CheckerOptions& options)
    : kin_(model, base), options_(options), kernels_(pick_kernels(options.kernel)) {
  for (const Link& link : model.links()) link_names_.push_back(link.name);
  for (const Obstacle& o : obstacles) obstacle_names_.push_back(o.name);
  poses_.resize(model.links().size());
  const int nc = kin_.capsule_count();
  for (std::vector<double>* v : {&frame_.ax, &frame_.ay, &frame_.az, &frame_.bx, &frame_.by, &frame_.bz})
    v->assign(nc, 0.0);
  capsules_.resize(nc);
  reach_scratch_.assign(nc, 0.0);
  const std::vector<char> exempt = ground_exempt_links(model, base);
  ground_checked_.resize(nc);
  for (int c = 0; c < nc; ++c) ground_checked_[c] = options_.ground && !exempt[kin_.capsules()[c].link];
  for (int c = nc - 1; c >= 0; --c) check_order_.push_back(c);
  build_obstacle_lanes(obstacles);
  build_self_pairs(model);
}

void ArmChecker::build_obstacle_lanes(const std::vector<Obstacle>& obstacles) {
  for (std::size_t o = 0; o < obstacles.size(); ++o)
    for (const Shape& s : obstacles[o].shapes) items_.push_back({s, world_aabb(s), static_cast<int>(o)});
  dense_ = static_cast<int>(items_.size()) <= options_.dense_limit;
  if (!dense_) {
    tree_.reserve(2 * items_.size());
    tree_.build(items_, 0, static_cast<int>(items_.size()));
    return;
  }
  std::vector<int> by_type[4];
  for (std::size_t i = 0; i < items_.size(); ++i) by_type[static_cast<int>(items_[i].shape.type)].push_back(static_cast<int>(i));
  const int spheres = padded(static_cast<int>(by_type[int(Shape::Type::Sphere)].size()));
  const int capsules = padded(static_cast<int>(by_type[int(Shape::Type::Capsule)].size()));
  const int boxes = padded(static_cast<int>(by_type[int(Shape::Type::Box)].size()));
  const int cylinders = padded(static_cast<int>(by_type[int(Shape::Type::Cylinder)].size()));
  // columns: 4 sphere, 8 capsule, 15 box, 8 cylinder fields
  lane_storage_.assign(4 * spheres + 8 * capsules + 15 * boxes + 8 * cylinders, 0.0);
  double* next = lane_storage_.data();
  auto column = [&next](int n, double fill) {
    double* c = next;
    std::fill(c, c + n, fill);
    next += n;
    return c;
  };
  auto fill = [&](Shape::Type type, int lanes, auto&& write) {
    const std::vector<int>& list = by_type[static_cast<int>(type)];
    for (int k = 0; k < lanes; ++k) {
      slot_item_.push_back(k < static_cast<int>(list.size()) ? list[k] : -1);
      if (k < static_cast<int>(list.size())) write(k, items_[list[k]].shape);
    }
  };
  ObstacleLanes& L = lanes_;
  double *sx = column(spheres, kFar), *sy = column(spheres, kFar), *sz = column(spheres, kFar), *sr = column(spheres, 0);
  L = {};
  L.sx = sx, L.sy = sy, L.sz = sz, L.sr = sr, L.spheres = spheres;
  fill(Shape::Type::Sphere, spheres, [&](int k, const Shape& s) {
    sx[k] = s.pose.translation().x(), sy[k] = s.pose.translation().y(), sz[k] = s.pose.translation().z();
    sr[k] = s.radius;
  });
  double* cap[8];
  for (int f = 0; f < 8; ++f) cap[f] = column(capsules, f < 6 ? kFar : 0.0);
  L.cex = cap[0], L.cey = cap[1], L.cez = cap[2], L.cfx = cap[3], L.cfy = cap[4], L.cfz = cap[5];
  L.cr = cap[6], L.cinv = cap[7], L.capsules = capsules;
  fill(Shape::Type::Capsule, capsules, [&](int k, const Shape& s) {
    const Capsule c = to_capsule(s, Eigen::Isometry3d::Identity());
    for (int i = 0; i < 3; ++i) cap[i][k] = c.a[i], cap[3 + i][k] = c.b[i];
    cap[6][k] = c.radius;
    const double len2 = (c.b - c.a).squaredNorm();
    cap[7][k] = len2 > 1e-30 ? 1.0 / len2 : 0.0;
  });
  double* box[15];
  for (int f = 0; f < 15; ++f) box[f] = column(boxes, f < 3 ? kFar : (f == 3 || f == 7 || f == 11 ? 1.0 : 0.0));
  L.bx = box[0], L.by = box[1], L.bz = box[2];
  L.u0x = box[3], L.u0y = box[4], L.u0z = box[5], L.u1x = box[6], L.u1y = box[7], L.u1z = box[8];
  L.u2x = box[9], L.u2y = box[10], L.u2z = box[11], L.hx = box[12], L.hy = box[13], L.hz = box[14];
  L.boxes = boxes;
  fill(Shape::Type::Box, boxes, [&](int k, const Shape& s) {
    for (int i = 0; i < 3; ++i) {
      box[i][k] = s.pose.translation()[i];
      for (int axis = 0; axis < 3; ++axis) box[3 + 3 * axis + i][k] = s.pose.linear()(i, axis);
      box[12 + i][k] = 0.5 * s.size[i];
    }
  });
  double* cyl[8];
  for (int f = 0; f < 8; ++f) cyl[f] = column(cylinders, f < 3 ? kFar : (f == 5 ? 1.0 : 0.0));
  L.yx = cyl[0], L.yy = cyl[1], L.yz = cyl[2], L.wx = cyl[3], L.wy = cyl[4], L.wz = cyl[5];
  L.yh = cyl[6], L.yr = cyl[7], L.cylinders = cylinders;
  fill(Shape::Type::Cylinder, cylinders, [&](int k, const Shape& s) {
    for (int i = 0; i < 3; ++i) cyl[i][k] = s.pose.translation()[i], cyl[3 + i][k] = s.pose.linear()(i, 2);
    cyl[6][k] = 0.5 * s.length;
    cyl[7][k] = s.radius;
  });
  row_.assign(L.total(), 0.0);
}

void ArmChecker::build_self_pairs(const RobotModel& model) {
  if (!options_.self_collision) return;
  const LinkPairs pairs = options_.self_pairs ? *options_.self_pairs : default_self_collision_pairs(model);
  const std::vector<LinkCapsule>& caps = kin_.capsules();
  const int n = kin_.dof();
  for (const auto& [a_name, b_name] : pairs) {
    const int a = model.link_index(a_name), b = model.link_index(b_name);
    if (a < 0 || b < 0)
      throw std::invalid_argument("self-collision pair " + a_name + " / " + b_name + ": no such link in " +
                                  model.name());
    for (int i = 0; i < kin_.capsule_count(); ++i) {
      if (caps[i].link != a) continue;
      for (int j = 0; j < kin_.capsule_count(); ++j) {
        if (caps[j].link != b) continue;
        // joints moving both capsules move them rigidly together: only the
        // joints that move one of them change their distance
        SelfPair p{i, j, std::vector<double>(n, 0.0)};
        for (int q = 0; q < n; ++q) {
          const bool mi = kin_.moves(q, a), mj = kin_.moves(q, b);
          if (mi != mj) p.reach[q] = mi ? kin_.reach(q, i) : kin_.reach(q, j);
        }
        self_pairs_.push_back(std::move(p));
      }
    }
  }
  const int lanes = padded(static_cast<int>(self_pairs_.size()));
  pair_storage_.assign(14 * lanes, kFar);
  double* col[14];
  for (int f = 0; f < 14; ++f) col[f] = pair_storage_.data() + f * lanes;
  std::fill(col[6], col[6] + lanes, 0.0);
  std::fill(col[13], col[13] + lanes, 0.0);
  for (int k = 0; k < lanes; ++k) col[7][k] = -kFar;  // padding pairs far apart
  for (std::size_t k = 0; k < self_pairs_.size(); ++k) {
    col[6][k] = caps[self_pairs_[k].first].radius;
    col[13][k] = caps[self_pairs_[k].second].radius;
  }
  pair_lanes_ = {col[0], col[1], col[2], col[3], col[4], col[5], col[6],
                 col[7], col[8], col[9], col[10], col[11], col[12], col[13], lanes};
  pair_out_.assign(lanes, 0.0);
}

void ArmChecker::place(const double* q) {
  ++stats_.configurations;
  kin_.capsule_ends(q, poses_, frame_);
  const std::vector<LinkCapsule>& caps = kin_.capsules();
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    KernelCapsule& k = capsules_[c];
    k = {frame_.ax[c], frame_.ay[c], frame_.az[c], frame_.bx[c], frame_.by[c], frame_.bz[c], caps[c].radius, 0.0, kInf};
    const double dx = k.bx - k.ax, dy = k.by - k.ay, dz = k.bz - k.az;
    const double len2 = dx * dx + dy * dy + dz * dz;
    k.inv_length2 = len2 > 1e-30 ? 1.0 / len2 : 0.0;
  }
  if (self_pairs_.empty()) return;
  const int lanes = pair_lanes_.count;
  double* col = pair_storage_.data();
  for (std::size_t k = 0; k < self_pairs_.size(); ++k) {
    const KernelCapsule& p = capsules_[self_pairs_[k].first];
    const KernelCapsule& r = capsules_[self_pairs_[k].second];
    const double v[12] = {p.ax, p.ay, p.az, p.bx, p.by, p.bz, r.ax, r.ay, r.az, r.bx, r.by, r.bz};
    for (int f = 0; f < 6; ++f) col[f * lanes + k] = v[f];
    for (int f = 0; f < 6; ++f) col[(7 + f) * lanes + k] = v[6 + f];
  }
}

Capsule ArmChecker::capsule(int c) const {
  const KernelCapsule& k = capsules_[c];
  Capsule out;
  out.a = Eigen::Vector3d(k.ax, k.ay, k.az);
  out.b = Eigen::Vector3d(k.bx, k.by, k.bz);
  out.radius = k.radius;
  return out;
}

double ArmChecker::ground_distance(int c) const {
  const KernelCapsule& k = capsules_[c];
  return std::min(k.az, k.bz) - k.radius;
}

double ArmChecker::capsule_obstacle_distance(int c, double refine_below, bool exact_min, int* item) {
  double best = kInf;
  int best_item = -1;
  if (items_.empty()) return best;
  if (!dense_) {
    // tree: exact branch and bound (the boxes of OctoMap voxels are many)
    const Capsule cap = capsule(c);
    const Eigen::AlignedBox3d box = capsule_aabb(cap);
    tree_.search(0, items_, box, best, -1, [&](int i) {
      const double d = exact(c, i);
      if (d < best) best = d, best_item = i;
    });
    if (item) *item = best_item;
    return best;
  }
  // exact minimum: tight bounds everywhere; a bound refined below refine_below:
  // lanes clear of it may keep their cheap bounds
  capsules_[c].threshold = exact_min ? kInf : refine_below + kLooseBeyond;
  kernels_.row(capsules_[c], lanes_, row_.data());
  double bound = kInf;  // of the lanes not decided exactly
  const int total = lanes_.total();
  if (exact_min) {
    // the lowest bound first: its exact distance prunes most others
    int first = static_cast<int>(std::min_element(row_.begin(), row_.end()) - row_.begin());
    if (slot_item_[first] >= 0) best = exact(c, slot_item_[first]), best_item = slot_item_[first];
    row_[first] = kInf;
    refine_below = kInf;
  }
  for (int k = 0; k < total; ++k) {
    const double lb = row_[k] - kBoundSlack;
    if (lb >= std::min(refine_below, best) || slot_item_[k] < 0) {
      bound = std::min(bound, lb);
      continue;
    }
    const double d = exact(c, slot_item_[k]);
    if (d < best) best = d, best_item = slot_item_[k];
  }
  if (item) *item = best_item;
  return exact_min ? best : std::min(best, bound);
}

bool ArmChecker::obstacles_clear(double margin) {
  if (items_.empty()) return true;
  for (int c : check_order_) {
    if (!dense_) {
      // tree: any shape nearer than the margin; the search stops once one is found
      const Capsule cap = capsule(c);
      double bound = margin;
      tree_.search(0, items_, capsule_aabb(cap), bound, -1, [&](int i) {
        if (exact(c, i) < margin) bound = -kInf;
      });
      if (bound < margin) return false;
      continue;
    }
    capsules_[c].threshold = margin + kBoundSlack;
    kernels_.row(capsules_[c], lanes_, row_.data());
    const int total = lanes_.total();
    for (int k = 0; k < total; ++k) {
      if (row_[k] - kBoundSlack >= margin || slot_item_[k] < 0) continue;
      if (exact(c, slot_item_[k]) < margin) return false;
    }
  }
  return true;
}

double ArmChecker::self_distance(int p) {
  ++stats_.exact_calls;
  return capsule_capsule(capsule(self_pairs_[p].first), capsule(self_pairs_[p].second)).distance;
}

bool ArmChecker::self_clear(double margin) {
  if (self_pairs_.empty()) return true;
  kernels_.pairs(pair_lanes_, pair_out_.data());
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    if (pair_out_[p] - kBoundSlack >= margin) continue;
    if (self_distance(static_cast<int>(p)) < margin) return false;
  }
  return true;
}

bool ArmChecker::config_free(const double* q, double margin) {
  place(q);
  for (int c : check_order_)
    if (ground_checked_[c] && ground_distance(c) < margin) return false;
  return obstacles_clear(margin) && self_clear(margin);
}

double ArmChecker::clearance(const double* q) {
  if (items_.empty()) return kInf;
  place(q);
  double best = kInf;
  for (int c : check_order_) best = std::min(best, capsule_obstacle_distance(c, kInf, true, nullptr));
  return best;
}

NearestPair ArmChecker::nearest(const double* q) {
  place(q);
  NearestPair n;
  const std::vector<LinkCapsule>& caps = kin_.capsules();
  for (int c : check_order_) {
    int item = -1;
    const double d = capsule_obstacle_distance(c, kInf, true, &item);
    if (item >= 0 && d < n.distance)
      n = {NearestPair::Kind::Obstacle, d, caps[c].link, items_[item].obstacle, ""};
    if (ground_checked_[c] && ground_distance(c) < n.distance)
      n = {NearestPair::Kind::Ground, ground_distance(c), caps[c].link, -1, ""};
  }
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    const double d = self_distance(static_cast<int>(p));
    if (d < n.distance)
      n = {NearestPair::Kind::Self, d, caps[self_pairs_[p].first].link, caps[self_pairs_[p].second].link, ""};
  }
  switch (n.kind) {
    case NearestPair::Kind::None: break;
    case NearestPair::Kind::Obstacle: n.text = link_names_[n.link] + " / " + obstacle_names_[n.other]; break;
    case NearestPair::Kind::Ground: n.text = link_names_[n.link] + " / ground"; break;
    case NearestPair::Kind::Self: n.text = link_names_[n.link] + " / " + link_names_[n.other]; break;
  }
  return n;
}

double ArmChecker::certified_step(double margin, const double* dq_abs) {
  const double need = margin + options_.certify_tolerance_m;
  const int n = kin_.dof();
  double step = kInf;
  for (int c : check_order_) {
    double motion = 0.0;  // [m] per unit of s
    for (int i = 0; i < n; ++i) motion += dq_abs[i] * kin_.reach(i, c);
    double d = capsule_obstacle_distance(c, need, false, nullptr);
    if (ground_checked_[c]) d = std::min(d, ground_distance(c));
    if (d < need) return -1.0;
    if (motion > 0.0) step = std::min(step, (d - margin) / motion);
  }
  if (!self_pairs_.empty()) {
    kernels_.pairs(pair_lanes_, pair_out_.data());
    for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
      double motion = 0.0;
      for (int i = 0; i < n; ++i) motion += dq_abs[i] * self_pairs_[p].reach[i];
      double d = pair_out_[p] - kBoundSlack;
      if (d < need) d = self_distance(static_cast<int>(p));
      if (d < need) return -1.0;
      if (motion > 0.0) step = std::min(step, (d - margin) / motion);
    }
  }
  return step;
}

bool ArmChecker::motion_free(const double* qa, const double* qb, double margin) {
  ++stats_.motion_checks;
  const int n = kin_.dof();
  double dq[kMaxJoints], dq_abs[kMaxJoints], q[kMaxJoints];
  for (int i = 0; i < n; ++i) dq[i] = qb[i] - qa[i], dq_abs[i] = std::abs(dq[i]);
  // both ends certify an interval around themselves; walk inwards from each
  // in turn until the certified intervals meet
  double lo = 0.0, hi = 1.0;
  bool from_low = false;  // the goal end first: extensions often end in collision
  for (long long samples = 0; samples < options_.max_motion_samples; ++samples) {
    const double s = from_low ? lo : hi;
    for (int i = 0; i < n; ++i) q[i] = qa[i] + s * dq[i];
    if (s == 1.0) for (int i = 0; i < n; ++i) q[i] = qb[i];  // the end exactly, not qa + 1 * dq
    place(q);
    const double step = certified_step(margin, dq_abs);
    if (step < 0.0) return false;
    if (from_low) lo = s + step;
    else hi = s - step;
    if (lo >= hi) return true;
    from_low = !from_low;
  }
  return false;
}

}  // namespace vsnet::planning
