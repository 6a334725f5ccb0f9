#include "edt_astar.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "k", .type = ParamType::Number, .default_value = "1.0", .unit = "",
     .min = 1e-9, .max = kInf, .doc = "weight of the traversal time t(n) = K / min(v_max, v_min + d_obj), eq. 4.1"},
    {.name = "c", .type = ParamType::Number, .default_value = "6.6666666666666667", .unit = "s/m",
     .min = 0.0, .max = kInf,
     .doc = "heuristic weight, eq. 4.2; c <= K / v_max is admissible (optimal), larger is weighted A*"},
    {.name = "v_max", .type = ParamType::Number, .default_value = "0.15", .unit = "m/s",
     .min = 1e-6, .max = kInf, .doc = "speed far from obstacles"},
    {.name = "v_min", .type = ParamType::Number, .default_value = "0.04", .unit = "m/s",
     .min = 1e-6, .max = kInf, .doc = "speed at an obstacle"},
    {.name = "min_clearance", .type = ParamType::Number, .default_value = "0.10", .unit = "m",
     .min = 0.0, .max = kInf,
     .doc = "voxels closer to an obstacle are not traversable (hand half-width 0.09 + 0.01)"},
    {.name = "heuristic", .type = ParamType::String, .default_value = "octile", .choices = "octile|euclidean",
     .doc = "h(n): the 26-connected grid distance (tighter) or the Euclidean distance"},
    {.name = "spacing", .type = ParamType::Number, .default_value = "0.05", .unit = "m", .min = 0.0,
     .max = kInf, .doc = "largest distance between output waypoints; 0 keeps only the corners"},
    {.name = "simplify", .type = ParamType::Bool, .default_value = "true",
     .doc = "pull the voxel staircase straight by line-of-sight checks keeping min_clearance"},
    {.name = "time_limit", .type = ParamType::Number, .default_value = "2.0", .unit = "s", .min = 1e-3,
     .max = 1e6, .doc = "wall time for the whole plan; beyond it the plan fails (NoPath)"},
};

// h inflated by this relative amount breaks ties between the many equal-cost
// 26-connected paths towards the goal (deepest first); its suboptimality
// bound is the same 1e-7, far below anything measurable
constexpr double kTieBreak = 1.0 + 1e-7;

std::string fmt(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g, %.4g)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace

EdtAstar::EdtAstar(const Params& params)
    : K_(params.number("k")),
      c_(params.number("c")),
      v_max_(params.number("v_max")),
      v_min_(params.number("v_min")),
      min_clearance_(params.number("min_clearance")),
      heuristic_(params.string("heuristic") == "euclidean" ? Heuristic::Euclidean : Heuristic::Octile),
      spacing_(params.number("spacing")),
      simplify_(params.boolean("simplify")),
      time_limit_(params.number("time_limit")) {
  if (v_min_ > v_max_) throw ParamError("v_min", "must not exceed v_max");
}

void EdtAstar::prepare(const DistanceField& field) {
  const double vs = field.grid().voxel_size();
  // traversable iff vs * sqrt(sq) >= min_clearance, i.e. sq >= (min_clearance / vs)^2
  const double c2 = (min_clearance_ / vs) * (min_clearance_ / vs);
  clear_sq_ = static_cast<std::int32_t>(std::min<double>(std::ceil(c2 - 1e-9), DistanceField::kFar));
  // t(n) depends on the squared distance only, and is constant beyond
  // v_min + d = v_max: a short table replaces a sqrt per neighbour
  free_cost_ = K_ / v_max_;
  const double saturate = (v_max_ - v_min_) / vs;
  const auto n = static_cast<std::size_t>(std::ceil(saturate * saturate)) + 1;
  step_cost_.resize(std::min<std::size_t>(n, 1u << 24));
  for (std::size_t sq = 0; sq < step_cost_.size(); ++sq)
    step_cost_[sq] = K_ / std::min(v_max_, v_min_ + vs * std::sqrt(double(sq)));
}

PlanStatus EdtAstar::check_point(const DistanceField& field, const Eigen::Vector3d& p,
                                 const char* what, bool need_clearance) {
  const VoxelGrid& grid = field.grid();
  const Eigen::Vector3i v = grid.voxel_of(p);
  if (!grid.inside(v)) {
    reason_ = std::string(what) + " " + fmt(p) + " is outside the map";
    return PlanStatus::InvalidInput;
  }
  const std::int32_t sq = field.squared_voxels(v.x(), v.y(), v.z());
  if (sq == 0) {
    reason_ = std::string(what) + " " + fmt(p) + " is in an occupied voxel";
    return PlanStatus::InvalidInput;
  }
  if (need_clearance && sq < clear_sq_) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g m", field.distance_at(v));
    reason_ = std::string(what) + " " + fmt(p) + " is " + buf + " from an obstacle, closer than min_clearance";
    return PlanStatus::InvalidInput;
  }
  return PlanStatus::Ok;
}

double EdtAstar::grid_distance(const Eigen::Vector3i& v, const Eigen::Vector3i& goal) const {
  int a = std::abs(v.x() - goal.x()), b = std::abs(v.y() - goal.y()), e = std::abs(v.z() - goal.z());
  if (heuristic_ == Heuristic::Euclidean) return std::sqrt(double(a * a + b * b + e * e));
  // sort descending: a >= b >= e; octile-3D: sqrt3 e + sqrt2 (b - e) + (a - b)
  if (a < b) std::swap(a, b);
  if (b < e) std::swap(b, e);
  if (a < b) std::swap(a, b);
  return std::sqrt(3.0) * e + std::sqrt(2.0) * (b - e) + (a - b);
}

PlanStatus EdtAstar::search(const DistanceField& field, std::int64_t from, std::int64_t to,
                            std::vector<std::int64_t>& cells) {
  const VoxelGrid& grid = field.grid();
  const Eigen::Vector3i d = grid.dims();
  const std::int64_t nx = d.x(), nxy = std::int64_t(d.x()) * d.y();
  const double vs = grid.voxel_size();
  const std::int32_t* sq = field.squared_data().data();
  nodes_.begin(d);
  auto coords = [&](std::int64_t n) {
    return Eigen::Vector3i(int(n % nx), int((n / nx) % d.y()), int(n / nxy));
  };
  const Eigen::Vector3i goal = coords(to);
  // heuristic in metres of grid path, times c
  const double hw = c_ * vs * kTieBreak;
  auto h = [&](const Eigen::Vector3i& v) { return hw * grid_distance(v, goal); };
  static constexpr double kLen[4] = {0.0, 1.0, 1.4142135623730951, 1.7320508075688772};

  // a binary heap on open_ (std::priority_queue's own algorithm, on storage kept across searches)
  open_.clear();
  auto push = [&](double f, std::int64_t node) {
    open_.push_back({f, node});
    std::push_heap(open_.begin(), open_.end());
  };
  nodes_.open(nodes_.at(coords(from)), 0.0, -1);
  push(h(coords(from)), from);
  const double* lut = step_cost_.data();
  const std::int32_t lut_n = static_cast<std::int32_t>(step_cost_.size());
  std::int64_t expanded = 0;
  bool found = false;
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end());
    const std::int64_t n = open_.back().node;
    open_.pop_back();
    const Eigen::Vector3i v = coords(n);
    SearchNodes::Node& current = nodes_.at(v);
    if (SearchNodes::closed(current)) continue;  // a stale duplicate
    SearchNodes::close(current);
    if (n == to) {
      found = true;
      break;
    }
    if ((++expanded & 4095) == 0 && std::chrono::steady_clock::now() > deadline_) {
      expanded_ += expanded;
      reason_ = "time limit reached after " + std::to_string(expanded_) + " expansions";
      return PlanStatus::NoPath;
    }
    const double gn = current.g;
    // neighbour ranges clipped at the grid's faces
    const int x0 = v.x() > 0 ? -1 : 0, x1 = v.x() + 1 < d.x() ? 1 : 0;
    const int y0 = v.y() > 0 ? -1 : 0, y1 = v.y() + 1 < d.y() ? 1 : 0;
    const int z0 = v.z() > 0 ? -1 : 0, z1 = v.z() + 1 < d.z() ? 1 : 0;
    for (int dz = z0; dz <= z1; ++dz)
      for (int dy = y0; dy <= y1; ++dy)
        for (int dx = x0; dx <= x1; ++dx) {
          const int axes = (dx != 0) + (dy != 0) + (dz != 0);
          if (axes == 0) continue;
          const std::int64_t m = n + dx + dy * nx + dz * nxy;
          const std::int32_t s = sq[m];
          if (s < clear_sq_) continue;  // within min_clearance (or occupied)
          const Eigen::Vector3i w(v.x() + dx, v.y() + dy, v.z() + dz);
          SearchNodes::Node& next = nodes_.at(w);
          const bool fresh = nodes_.fresh(next);
          if (!fresh && SearchNodes::closed(next)) continue;
          // eq. 4.1-4.2: the edge's length times the time cost of the node entered
          const double per_m = s < lut_n ? lut[s] : free_cost_;
          const double gm = gn + kLen[axes] * vs * per_m;
          if (!fresh && gm >= next.g) continue;
          nodes_.open(next, gm, static_cast<std::int32_t>(n));
          push(gm + h(w), m);
        }
  }
  expanded_ += expanded;
  if (!found) {
    reason_ = "no path: the goal's component of free space (min_clearance " + std::to_string(min_clearance_) +
              " m) does not contain the start";
    return PlanStatus::NoPath;
  }
  cost_ += nodes_.at(coords(to)).g;
  const std::size_t first = cells.size();
  for (std::int64_t n = to; n != -1; n = nodes_.at(coords(n)).parent) cells.push_back(n);
  std::reverse(cells.begin() + static_cast<std::ptrdiff_t>(first), cells.end());
  return PlanStatus::Ok;
}

bool EdtAstar::clear(const DistanceField& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  // samples a quarter voxel apart: the interpolant is piecewise trilinear on
  // voxel cells, so this sees every cell the segment crosses
  const double step = 0.25 * field.grid().voxel_size();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int i = 0; i <= n; ++i)
    if (field.distance(a + (b - a) * (double(i) / n)) < min_clearance_) return false;
  return true;
}

PlanStatus EdtAstar::plan(const PlannerInput& input, Path& out) {
  const PlanStatus status = plan_impl(input, out);
  out.reason = status == PlanStatus::Ok ? std::string() : reason_;
  return status;
}

PlanStatus EdtAstar::plan_impl(const PlannerInput& input, Path& out) {
  out.waypoints.clear();
  reason_.clear();
  expanded_ = 0;
  cost_ = 0.0;
  deadline_ = std::chrono::steady_clock::now() +
              std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(time_limit_));
  const TaskSpec& task = input.task;
  const Eigen::Vector3d start = input.start_tool.translation();
  const Eigen::Vector3d goal = task.goal.translation();
  if (input.world.field == nullptr || input.world.field->empty()) {
    reason_ = "no distance field";
    return PlanStatus::InvalidInput;
  }
  // finiteness is the engine's guarantee (PlannerInput)
  if (task.approach_distance < 0.0) {
    reason_ = "a negative approach distance";
    return PlanStatus::InvalidInput;
  }
  const DistanceField& field = *input.world.field;
  if (field.grid().size() >= (std::int64_t(1) << 31)) {
    reason_ = "map too large for 32-bit node indices";
    return PlanStatus::InvalidInput;
  }
  prepare(field);

  // A: the approach point, where the grid path ends (6.1)
  Eigen::Vector3d approach = goal;
  if (task.approach_distance > 0.0) {
    const double norm = task.approach_direction.norm();
    if (!std::isfinite(norm) || norm < 1e-9) {
      reason_ = "zero approach direction with a positive approach distance";
      return PlanStatus::InvalidInput;
    }
    approach = goal - task.approach_distance * task.approach_direction / norm;
  }
  // the leg ends: start, via points (4.1.1), A
  std::vector<Eigen::Vector3d> ends{start};
  for (const Eigen::Vector3d& via : task.via) {
    if (!via.allFinite()) {
      reason_ = "non-finite via point";
      return PlanStatus::InvalidInput;
    }
    ends.push_back(via);
  }
  ends.push_back(approach);
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const char* what = i == 0 ? "start" : i + 1 == ends.size() ? (task.approach_distance > 0.0 ? "approach point A" : "goal") : "via point";
    if (PlanStatus s = check_point(field, ends[i], what, true); s != PlanStatus::Ok) return s;
  }
  if (task.approach_distance > 0.0) {
    if (PlanStatus s = check_point(field, goal, "goal", false); s != PlanStatus::Ok) return s;
    // the straight approach must not cross an occupied voxel (it may come
    // closer than min_clearance: the goal itself may sit on a surface)
    const VoxelGrid& grid = field.grid();
    const int n = std::max(1, static_cast<int>(std::ceil(task.approach_distance / (0.25 * grid.voxel_size()))));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = approach + (goal - approach) * (double(i) / n);
      const Eigen::Vector3i v = grid.voxel_of(p);
      if (!grid.inside(v) || field.squared_voxels(v.x(), v.y(), v.z()) == 0) {
        reason_ = "the approach line from A to the goal crosses an occupied voxel at " + fmt(p);
        return PlanStatus::InvalidInput;
      }
    }
  }

  const VoxelGrid& grid = field.grid();
  auto node = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3i v = grid.voxel_of(p);
    return grid.index(v.x(), v.y(), v.z());
  };
  std::vector<Eigen::Vector3d> corners{start};
  std::vector<std::int64_t> cells;
  for (std::size_t leg = 0; leg + 1 < ends.size(); ++leg) {
    cells.clear();
    if (PlanStatus s = search(field, node(ends[leg]), node(ends[leg + 1]), cells); s != PlanStatus::Ok) {
      reason_ = "leg " + std::to_string(leg + 1) + " " + fmt(ends[leg]) + " -> " + fmt(ends[leg + 1]) + ": " + reason_;
      return s;
    }
    // exact end points; voxel centres in between
    std::vector<Eigen::Vector3d> pts{ends[leg]};
    const Eigen::Vector3i d = grid.dims();
    for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
      const std::int64_t c = cells[i];
      pts.push_back(grid.centre(Eigen::Vector3i(int(c % d.x()), int((c / d.x()) % d.y()),
                                                int(c / (std::int64_t(d.x()) * d.y())))));
    }
    pts.push_back(ends[leg + 1]);
    // string pulling: from each kept point, go as far as the line of sight
    // reaches; an A* edge is kept even when the check is stricter than the
    // grid (both its ends are traversable voxels)
    std::size_t i = 0;
    while (i + 1 < pts.size()) {
      std::size_t j = i + 1;
      if (simplify_)
        while (j + 1 < pts.size() && clear(field, pts[i], pts[j + 1])) ++j;
      corners.push_back(pts[j]);
      i = j;
    }
  }
  corners.push_back(goal);

  // even spacing along each straight piece
  out.waypoints.push_back(start);
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const Eigen::Vector3d a = out.waypoints.back();
    const Eigen::Vector3d& b = corners[i];
    const double length = (b - a).norm();
    if (length < 1e-9) continue;  // coincident corners add nothing
    const int pieces = spacing_ > 0.0 ? std::max(1, static_cast<int>(std::ceil(length / spacing_ - 1e-9))) : 1;
    for (int k = 1; k <= pieces; ++k)
      out.waypoints.push_back(k == pieces ? b : Eigen::Vector3d(a + (b - a) * (double(k) / pieces)));
  }
  if (out.waypoints.size() == 1) out.waypoints.push_back(goal);
  out.goal_orientation = Eigen::Quaterniond(task.goal.rotation()).normalized();
  return PlanStatus::Ok;
}

VSNET_DEFINE_PLUGIN(EdtAstar, "edt_astar", "1.0.0",
    "A* on the distance field with the thesis's time cost (eq. 4.1-4.2), via points, approach point, "
    "line-of-sight simplification", kParams, /*needs_distance_field=*/true)

}  // namespace vsnet::plugins
