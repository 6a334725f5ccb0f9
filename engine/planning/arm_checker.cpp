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
    : kin_(model, base, pick_kernels(options.kernel).sincos), options_(options), kernels_(pick_kernels(options.kernel)) {
  for (const Link& link : model.links()) link_names_.push_back(link.name);
  for (const Obstacle& o : obstacles) obstacle_names_.push_back(o.name);
  poses_.resize(model.links().size());
  const int nc = kin_.capsule_count();
  for (int c = 0; c < nc; ++c) {
    const LinkCapsule& cap = kin_.capsules()[c];
    const double len2 = (cap.b - cap.a).squaredNorm();
    inv_length2_.push_back(len2 > 1e-30 ? 1.0 / len2 : 0.0);
  }
  build_self_pairs(model);
  layout_lanes();
  const std::vector<char> exempt = ground_exempt_links(model, base);
  ground_checked_.resize(nc);
  for (int c = 0; c < nc; ++c) ground_checked_[c] = options_.ground && !exempt[kin_.capsules()[c].link];
  for (int c = nc - 1; c >= 0; --c) check_order_.push_back(c);
  for (int c : check_order_)
    if (ground_checked_[c]) ground_order_.push_back(c);
  build_obstacle_lanes(obstacles);
  build_self_storage();
}

// Lanes: the capsules that are no self pair's second member first, then (from
// a group boundary) those that are: the self rows then run over that last
// part only, where every lane is some row's partner.
void ArmChecker::layout_lanes() {
  const int nc = kin_.capsule_count();
  std::vector<char> partner(nc, 0);
  for (const SelfPair& p : self_pairs_) partner[p.second] = 1;
  lane_of_.assign(nc, 0);
  int lane = 0;
  for (int c = 0; c < nc; ++c)
    if (!partner[c]) lane_of_[c] = lane++;
  partner_start_ = padded(lane);
  lane = partner_start_;
  for (int c = 0; c < nc; ++c)
    if (partner[c]) lane_of_[c] = lane++;
  stride_ = padded(lane);
  capsule_storage_.assign(8 * stride_, kFar);
  double* col = capsule_storage_.data();
  // the kinematics writes the ends straight into the kernels' lanes
  frame_ = {col, col + stride_, col + 2 * stride_, col + 3 * stride_, col + 4 * stride_, col + 5 * stride_};
  capsule_lanes_ = {col, col + stride_, col + 2 * stride_, col + 3 * stride_, col + 4 * stride_, col + 5 * stride_,
                    col + 6 * stride_, col + 7 * stride_, stride_};
  std::fill(col + 6 * stride_, col + 8 * stride_, 0.0);  // padding: radius 0, a point
  for (int c = 0; c < nc; ++c) {
    col[6 * stride_ + lane_of_[c]] = kin_.capsules()[c].radius;
    col[7 * stride_ + lane_of_[c]] = inv_length2_[c];
  }
  const int groups = stride_ / kLaneBlock;
  group_bounds_.assign(6 * groups, 0.0);
  // the real lanes of a group come first in it (lanes are handed out in
  // order from 0 and from partner_start_, the rest is padding)
  group_real_lanes_.assign(groups, 0);
  for (int c = 0; c < nc; ++c) {
    const int g = lane_of_[c] / kLaneBlock;
    group_real_lanes_[g] = std::max(group_real_lanes_[g], lane_of_[c] - g * kLaneBlock + 1);
  }
  for (int g = 0; g < groups; ++g)
    for (int lane = g * kLaneBlock; lane < g * kLaneBlock + group_real_lanes_[g]; ++lane)
      if (std::find(lane_of_.begin(), lane_of_.end(), lane) == lane_of_.end())
        throw std::logic_error("ArmChecker: a padding lane inside a group's real lanes");
  capsule_lanes_.group_lo = group_bounds_.data();
  capsule_lanes_.group_hi = group_bounds_.data() + 3 * groups;
  // the self rows' view: the partner lanes only
  partner_lanes_ = capsule_lanes_;
  for (const double** column : {&partner_lanes_.ax, &partner_lanes_.ay, &partner_lanes_.az, &partner_lanes_.bx,
                                &partner_lanes_.by, &partner_lanes_.bz, &partner_lanes_.radius, &partner_lanes_.inv_length2})
    *column += partner_start_;
  partner_lanes_.count = stride_ - partner_start_;
  partner_lanes_.group_lo += 3 * (partner_start_ / kLaneBlock);
  partner_lanes_.group_hi += 3 * (partner_start_ / kLaneBlock);
}

void ArmChecker::build_obstacle_lanes(const std::vector<Obstacle>& obstacles) {
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    movable_.push_back(obstacles[o].movable);
    for (const Shape& s : obstacles[o].shapes) items_.push_back({s, world_aabb(s), static_cast<int>(o), s.pose});
  }
  dense_ = static_cast<int>(items_.size()) <= options_.dense_limit;
  if (!dense_) {
    tree_.reserve(2 * items_.size());
    tree_.build(items_, 0, static_cast<int>(items_.size()));
  }
  items_of_.resize(obstacles.size());
  for (std::size_t i = 0; i < items_.size(); ++i) items_of_[items_[i].obstacle].push_back(static_cast<int>(i));
  if (!dense_) return;
  std::vector<int> by_type[4];
  for (std::size_t i = 0; i < items_.size(); ++i) by_type[static_cast<int>(items_[i].shape.type)].push_back(static_cast<int>(i));
  const int spheres = static_cast<int>(by_type[int(Shape::Type::Sphere)].size());
  const int capsules = static_cast<int>(by_type[int(Shape::Type::Capsule)].size());
  const int boxes = static_cast<int>(by_type[int(Shape::Type::Box)].size());
  const int cylinders = static_cast<int>(by_type[int(Shape::Type::Cylinder)].size());
  // columns: 4 sphere, 8 capsule, 15 box, 8 cylinder fields, 6 of bounds
  const int total = spheres + capsules + boxes + cylinders;
  lane_storage_.assign(4 * spheres + 8 * capsules + 15 * boxes + 8 * cylinders + 6 * total, 0.0);
  double* next = lane_storage_.data();
  auto columns = [&next](int fields, int n, double** out) {
    for (int f = 0; f < fields; ++f, next += n) out[f] = next;
  };
  // the kernel order: spheres, capsules, boxes, cylinders
  for (Shape::Type type : {Shape::Type::Sphere, Shape::Type::Capsule, Shape::Type::Box, Shape::Type::Cylinder})
    for (int item : by_type[static_cast<int>(type)]) slot_item_.push_back(item);
  slot_of_item_.assign(items_.size(), -1);
  for (int k = 0; k < total; ++k) slot_of_item_[slot_item_[k]] = k;
  ObstacleLanes& L = lanes_;
  double* sph[4];
  columns(4, spheres, sph);
  L.sx = sph[0], L.sy = sph[1], L.sz = sph[2], L.sr = sph[3], L.spheres = spheres;
  double* cap[8];
  columns(8, capsules, cap);
  L.cex = cap[0], L.cey = cap[1], L.cez = cap[2], L.cfx = cap[3], L.cfy = cap[4], L.cfz = cap[5];
  L.cr = cap[6], L.cinv = cap[7], L.capsules = capsules;
  double* box[15];
  columns(15, boxes, box);
  L.bx = box[0], L.by = box[1], L.bz = box[2];
  L.u0x = box[3], L.u0y = box[4], L.u0z = box[5], L.u1x = box[6], L.u1y = box[7], L.u1z = box[8];
  L.u2x = box[9], L.u2y = box[10], L.u2z = box[11], L.hx = box[12], L.hy = box[13], L.hz = box[14];
  L.boxes = boxes;
  double* cyl[8];
  columns(8, cylinders, cyl);
  L.yx = cyl[0], L.yy = cyl[1], L.yz = cyl[2], L.wx = cyl[3], L.wy = cyl[4], L.wz = cyl[5];
  L.yh = cyl[6], L.yr = cyl[7], L.cylinders = cylinders;
  double* bounds[6];
  columns(6, total, bounds);
  for (int i = 0; i < 6; ++i) L.bounds[i] = bounds[i];
  for (int k = 0; k < total; ++k) write_slot(k);
  matrix_.assign(static_cast<std::size_t>(L.total()) * stride_, 0.0);
}

double* ArmChecker::writable(const double* column) {
  // every lane column points into lane_storage_, which the checker owns
  return lane_storage_.data() + (column - lane_storage_.data());
}

void ArmChecker::write_slot(int k) {
  const ObstacleLanes& L = lanes_;
  const Item& item = items_[slot_item_[k]];
  const Shape& s = item.shape;
  for (int i = 0; i < 3; ++i) {
    writable(L.bounds[i])[k] = item.box.min()[i];
    writable(L.bounds[3 + i])[k] = item.box.max()[i];
  }
  int j = k;  // the slot's index among its type's lanes
  if (j < L.spheres) {
    const double* sph[3] = {L.sx, L.sy, L.sz};
    for (int i = 0; i < 3; ++i) writable(sph[i])[j] = s.pose.translation()[i];
    writable(L.sr)[j] = s.radius;
    return;
  }
  if ((j -= L.spheres) < L.capsules) {
    const Capsule c = to_capsule(s, Eigen::Isometry3d::Identity());
    const double* e[3] = {L.cex, L.cey, L.cez};
    const double* f[3] = {L.cfx, L.cfy, L.cfz};
    for (int i = 0; i < 3; ++i) writable(e[i])[j] = c.a[i], writable(f[i])[j] = c.b[i];
    writable(L.cr)[j] = c.radius;
    const double len2 = (c.b - c.a).squaredNorm();
    writable(L.cinv)[j] = len2 > 1e-30 ? 1.0 / len2 : 0.0;
    return;
  }
  if ((j -= L.capsules) < L.boxes) {
    const double* centre[3] = {L.bx, L.by, L.bz};
    const double* axes[3][3] = {{L.u0x, L.u0y, L.u0z}, {L.u1x, L.u1y, L.u1z}, {L.u2x, L.u2y, L.u2z}};
    const double* half[3] = {L.hx, L.hy, L.hz};
    for (int i = 0; i < 3; ++i) {
      writable(centre[i])[j] = s.pose.translation()[i];
      for (int axis = 0; axis < 3; ++axis) writable(axes[axis][i])[j] = s.pose.linear()(i, axis);
      writable(half[i])[j] = 0.5 * s.size[i];
    }
    return;
  }
  j -= L.boxes;
  const double* centre[3] = {L.yx, L.yy, L.yz};
  const double* axis[3] = {L.wx, L.wy, L.wz};
  for (int i = 0; i < 3; ++i) writable(centre[i])[j] = s.pose.translation()[i], writable(axis[i])[j] = s.pose.linear()(i, 2);
  writable(L.yh)[j] = 0.5 * s.length;
  writable(L.yr)[j] = s.radius;
}

void ArmChecker::set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement) {
  if (obstacle < 0 || obstacle >= static_cast<int>(movable_.size()) || !movable_[obstacle]) return;
  for (int i : items_of_[obstacle]) {
    Item& item = items_[i];
    item.shape.pose = displacement * item.start_pose;
    item.box = world_aabb(item.shape);
    if (dense_) write_slot(slot_of_item_[i]);
  }
  if (!dense_ && !items_of_[obstacle].empty()) tree_.refit(0, items_);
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
        SelfPair p{std::min(i, j), std::max(i, j), 0, std::vector<double>(n, 0.0)};
        for (int q = 0; q < n; ++q) {
          const bool mi = kin_.moves(q, a), mj = kin_.moves(q, b);
          if (mi != mj) p.reach[q] = mi ? kin_.reach(q, i) : kin_.reach(q, j);
        }
        self_pairs_.push_back(std::move(p));
      }
    }
  }
}

void ArmChecker::build_self_storage() {
  const std::vector<LinkCapsule>& caps = kin_.capsules();
  for (SelfPair& p : self_pairs_) {
    auto row = std::find(self_rows_.begin(), self_rows_.end(), p.first);
    p.row = static_cast<int>(row - self_rows_.begin());
    if (row == self_rows_.end()) self_rows_.push_back(p.first);
  }
  const int rows = static_cast<int>(self_rows_.size());
  self_storage_.assign(14 * rows, 0.0);  // 8 capsule fields, 6 of bounds (per configuration)
  double* col = self_storage_.data();
  for (int i = 0; i < 6; ++i) self_lanes_.bounds[i] = col + (8 + i) * rows;
  self_lanes_.cex = col, self_lanes_.cey = col + rows, self_lanes_.cez = col + 2 * rows;
  self_lanes_.cfx = col + 3 * rows, self_lanes_.cfy = col + 4 * rows, self_lanes_.cfz = col + 5 * rows;
  self_lanes_.cr = col + 6 * rows, self_lanes_.cinv = col + 7 * rows, self_lanes_.capsules = rows;
  for (int r = 0; r < rows; ++r) {
    col[6 * rows + r] = caps[self_rows_[r]].radius;
    col[7 * rows + r] = inv_length2_[self_rows_[r]];
  }
  self_matrix_.assign(static_cast<std::size_t>(rows) * partner_lanes_.count, 0.0);
}

void ArmChecker::self_bounds(double loose_above) {
  if (!self_rows_.empty()) kernels_.row(partner_lanes_, self_lanes_, {loose_above, -kInf}, 0, self_matrix_.data());
}

void ArmChecker::place(const double* q) {
  ++stats_.configurations;
  kin_.capsule_ends(q, poses_, frame_, lane_of_.data());
  const double* ends[6] = {frame_.ax, frame_.ay, frame_.az, frame_.bx, frame_.by, frame_.bz};
  // the bounds of each group of kLaneBlock lanes (the kernels' first test)
  // over each group's real lanes, which run from its first lane (contiguous
  // columns, no per-capsule indirection)
  const int groups = stride_ / kLaneBlock;
  double* lo = group_bounds_.data();
  double* hi = lo + 3 * groups;
  const double* radii = capsule_lanes_.radius;
  for (int g = 0; g < groups; ++g) {
    const int first = g * kLaneBlock, end = first + group_real_lanes_[g];
    // the three axes in one pass: six independent min / max chains
    double group_lo[3] = {kInf, kInf, kInf}, group_hi[3] = {-kInf, -kInf, -kInf};
    for (int lane = first; lane < end; ++lane) {
      const double r = radii[lane];
      for (int i = 0; i < 3; ++i) {
        const double a = ends[i][lane], b = ends[3 + i][lane];
        group_lo[i] = std::min(group_lo[i], std::min(a, b) - r);
        group_hi[i] = std::max(group_hi[i], std::max(a, b) + r);
      }
    }
    for (int i = 0; i < 3; ++i) lo[3 * g + i] = group_lo[i], hi[3 * g + i] = group_hi[i];
  }
  const int rows = static_cast<int>(self_rows_.size());
  for (int r = 0; r < rows; ++r) {
    const int c = self_rows_[r], lane = lane_of_[c];
    const double radius = kin_.capsules()[c].radius;
    for (int f = 0; f < 6; ++f) self_storage_[f * rows + r] = ends[f][lane];
    for (int i = 0; i < 3; ++i) {
      self_storage_[(8 + i) * rows + r] = std::min(ends[i][lane], ends[3 + i][lane]) - radius;
      self_storage_[(11 + i) * rows + r] = std::max(ends[i][lane], ends[3 + i][lane]) + radius;
    }
  }
}

Capsule ArmChecker::capsule(int c) const {
  Capsule out;
  const int lane = lane_of_[c];
  out.a = Eigen::Vector3d(frame_.ax[lane], frame_.ay[lane], frame_.az[lane]);
  out.b = Eigen::Vector3d(frame_.bx[lane], frame_.by[lane], frame_.bz[lane]);
  out.radius = kin_.capsules()[c].radius;
  return out;
}

double ArmChecker::ground_distance(int c) const {
  const int lane = lane_of_[c];
  return std::min(frame_.az[lane], frame_.bz[lane]) - kin_.capsules()[c].radius;
}

void ArmChecker::bound_matrix(double loose_above) {
  if (dense_ && !items_.empty()) kernels_.row(capsule_lanes_, lanes_, {loose_above, -kInf}, 0, matrix_.data());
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
  const int total = lanes_.total();
  const int lane = lane_of_[c];
  auto bound_of = [&](int slot) { return matrix_[static_cast<std::size_t>(slot) * stride_ + lane] - kBoundSlack; };
  int skip = -1;
  if (exact_min) {
    // the lowest bound first: its exact distance prunes most others
    skip = 0;
    for (int k = 1; k < total; ++k) skip = bound_of(k) < bound_of(skip) ? k : skip;
    best = exact(c, slot_item_[skip]), best_item = slot_item_[skip];
    refine_below = kInf;
  }
  double bound = kInf;  // of the lanes not decided exactly
  for (int k = 0; k < total; ++k) {
    if (k == skip) continue;
    const double lb = bound_of(k);
    if (lb >= std::min(refine_below, best)) {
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
  if (!dense_) {
    for (int c : check_order_) {
      // tree: any shape nearer than the margin; the search stops once one is found
      double bound = margin;
      tree_.search(0, items_, capsule_aabb(capsule(c)), bound, -1, [&](int i) {
        if (exact(c, i) < margin) bound = -kInf;
      });
      if (bound < margin) return false;
    }
    return true;
  }
  // every capsule at once, one obstacle row at a time; a row with a lane
  // below the margin is decided exactly before the kernel goes on
  const BoundRequest request{margin + kBoundSlack, margin + kBoundSlack};
  const int total = lanes_.total(), nc = kin_.capsule_count();
  for (int next = 0; next < total;) {
    next = kernels_.row(capsule_lanes_, lanes_, request, next, matrix_.data());
    const int slot = next - 1;
    const double* row = matrix_.data() + static_cast<std::size_t>(slot) * stride_;
    for (int c = 0; c < nc; ++c)
      if (row[lane_of_[c]] - kBoundSlack < margin && exact(c, slot_item_[slot]) < margin) return false;
  }
  return true;
}

double ArmChecker::self_distance(int p) {
  ++stats_.exact_calls;
  return capsule_capsule(capsule(self_pairs_[p].first), capsule(self_pairs_[p].second)).distance;
}

bool ArmChecker::self_clear(double margin) {
  if (self_pairs_.empty()) return true;
  self_bounds(margin + kBoundSlack);
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    if (self_bound(static_cast<int>(p)) - kBoundSlack >= margin) continue;
    if (self_distance(static_cast<int>(p)) < margin) return false;
  }
  return true;
}

bool ArmChecker::finite(const double* q) const {
  for (int i = 0; i < kin_.dof(); ++i)
    if (!std::isfinite(q[i])) return false;
  return true;
}

bool ArmChecker::config_free(const double* q, double margin) {
  // a NaN compares false with every bound: it must never pass as clear
  if (!finite(q) || std::isnan(margin)) return false;
  place(q);
  for (int c : ground_order_)
    if (ground_distance(c) < margin) return false;
  return obstacles_clear(margin) && self_clear(margin);
}

double ArmChecker::clearance(const double* q) {
  if (!finite(q)) return std::numeric_limits<double>::quiet_NaN();
  if (items_.empty()) return kInf;
  place(q);
  bound_matrix(kInf);
  double best = kInf;
  for (int c : check_order_) best = std::min(best, capsule_obstacle_distance(c, kInf, true, nullptr));
  return best;
}

NearestPair ArmChecker::nearest(const double* q) {
  place(q);
  bound_matrix(kInf);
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
  bound_matrix(need + kLooseBeyond);
  for (int c : check_order_) {
    double motion = 0.0;  // [m] per unit of s
    for (int i = 0; i < n; ++i) motion += dq_abs[i] * kin_.reach(i, c);
    double d = capsule_obstacle_distance(c, need, false, nullptr);
    if (ground_checked_[c]) d = std::min(d, ground_distance(c));
    if (d < need) return -1.0;
    if (motion > 0.0) step = std::min(step, (d - margin) / motion);
  }
  if (!self_pairs_.empty()) {
    self_bounds(need + kLooseBeyond);
    for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
      double motion = 0.0;
      for (int i = 0; i < n; ++i) motion += dq_abs[i] * self_pairs_[p].reach[i];
      double d = self_bound(static_cast<int>(p)) - kBoundSlack;
      if (d < need) d = self_distance(static_cast<int>(p));
      if (d < need) return -1.0;
      if (motion > 0.0) step = std::min(step, (d - margin) / motion);
    }
  }
  return step;
}

bool ArmChecker::motion_free(const double* qa, const double* qb, double margin) {
  ++stats_.motion_checks;
  if (!finite(qa) || !finite(qb) || std::isnan(margin)) return false;
  const int n = kin_.dof();
  // zeroed past n as well: GCC cannot see that certified_step reads only n
  // of them (-Wmaybe-uninitialized)
  double dq[kMaxJoints] = {}, dq_abs[kMaxJoints] = {}, q[kMaxJoints] = {};
  for (int i = 0; i < n; ++i) dq[i] = qb[i] - qa[i], dq_abs[i] = std::abs(dq[i]);
  // Uncovered parts of [0, 1], first in, first out: each is sampled at its
  // middle, whose certified interval covers it or leaves up to two smaller
  // parts. Breadth first, so a colliding motion is found at a coarse
  // resolution (the ends first: extensions often end in collision).
  auto certify = [&](double s) {
    for (int i = 0; i < n; ++i) q[i] = s == 1.0 ? qb[i] : qa[i] + s * dq[i];
    place(q);
    return certified_step(margin, dq_abs);
  };
  const double step_b = certify(1.0);
  if (step_b < 0.0) return false;
  const double step_a = certify(0.0);
  if (step_a < 0.0) return false;
  intervals_.clear();
  if (step_a < 1.0 - step_b) intervals_.push_back({step_a, 1.0 - step_b});
  long long samples = 2;
  for (std::size_t next = 0; next < intervals_.size(); ++next) {
    if (++samples > options_.max_motion_samples) return false;
    const auto [lo, hi] = intervals_[next];
    const double mid = 0.5 * (lo + hi);
    const double step = certify(mid);
    if (step < 0.0) return false;
    if (mid - step > lo) intervals_.push_back({lo, mid - step});
    if (mid + step < hi) intervals_.push_back({mid + step, hi});
  }
  return true;
}

}  // namespace vsnet::planning
