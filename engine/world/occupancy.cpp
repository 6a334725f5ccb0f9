#include "vsnet/world/occupancy.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "vsnet/world/octomap_quiet.h"

#include "vsnet/geometry/distance.h"
#include "vsnet/geometry/gjk.h"

namespace vsnet {

namespace {

using Eigen::Vector3d;

// Overlaps thinner than this do not count: a face shared with an obstacle
// (an OctoMap leaf on the grid's lattice) leaves the neighbour free.
constexpr double kTouch = 1e-9;  // [m]

// Separating-axis test of an oriented box (centre c, rotation R, half
// extents h) against an axis-aligned box (centre b, half extents e); closed
// boxes, so the caller shrinks one by kTouch (Ericson, RTCD 4.4.1).
bool obb_aabb_overlap(const Vector3d& c, const Eigen::Matrix3d& R, const Vector3d& h,
                      const Vector3d& b, const Vector3d& e) {
  const Vector3d t = c - b;  // world frame = the AABB's frame
  // |R| padded so that near-parallel edge pairs do not produce a false
  // separating axis from a cross product of almost zero length
  const Eigen::Matrix3d absR = R.cwiseAbs().array() + 1e-12;
  // the AABB's axes
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > e[i] + absR.row(i).dot(h)) return false;
  // the box's axes
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > e.dot(absR.col(j)) + h[j]) return false;
  // cross products of an AABB axis i and a box axis j
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      // axis = e_i x R_j; components along e_i1, e_i2
      const double dist = std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      const double ra = e[i1] * absR(i2, j) + e[i2] * absR(i1, j);
      const double rb = h[j1] * absR(i, j2) + h[j2] * absR(i, j1);
      if (dist > ra + rb) return false;
    }
  }
  return true;
}

// Signed distance of a point to a solid cylinder along its local z.
double cylinder_sdf(const Vector3d& p_local, double radius, double half_length) {
  const double radial = std::hypot(p_local.x(), p_local.y()) - radius;
  const double axial = std::abs(p_local.z()) - half_length;
  const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  return outside + std::min(std::max(radial, axial), 0.0);
}

// Outside a solid cylinder along local z (cylinder_sdf(p_local) > 0): the
// unit direction from the cylinder's closest point to p_local (local frame).
Vector3d cylinder_outward_normal(const Vector3d& p_local, double radius, double half_length) {
  const double rho = std::hypot(p_local.x(), p_local.y());
  const double radial = rho - radius, axial = std::abs(p_local.z()) - half_length;
  const Vector3d along(0, 0, p_local.z() >= 0.0 ? 1.0 : -1.0);
  if (radial <= 0.0) return along;  // beyond an end cap, within the radius
  const Vector3d across(p_local.x() / rho, p_local.y() / rho, 0.0);  // rho > radius > 0
  if (axial <= 0.0) return across;  // beside the mantle
  return (radial * across + axial * along).normalized();  // beyond the rim
}

bool cylinder_intersects(const Eigen::AlignedBox3d& voxel, const Shape& s) {
  const Vector3d centre = voxel.center();
  const Vector3d half = 0.5 * voxel.sizes();
  const Vector3d axis = s.pose.linear().col(2);
  const double hl = 0.5 * s.length;
  // an axis-aligned cylinder: an interval along its axis and a disc against
  // a rectangle across it, both exact
  for (int a = 0; a < 3; ++a) {
    if (std::abs(axis[a]) < 1.0 - 1e-12) continue;
    const Vector3d c = s.pose.translation();
    if (std::abs(c[a] - centre[a]) >= hl + half[a]) return false;
    double sq = 0.0;
    for (int o = 0; o < 3; ++o) {
      if (o == a) continue;
      const double excess = std::max(std::abs(c[o] - centre[o]) - half[o], 0.0);
      sq += excess * excess;
    }
    return sq < s.radius * s.radius;
  }
  // any other orientation: classify by the centre's signed distance and use
  // GJK only in the band where the cube may or may not reach the cylinder
  const Vector3d local = s.pose.inverse() * centre;
  const double sdf = cylinder_sdf(local, s.radius, hl);
  if (sdf <= 0.0) return true;
  if (sdf >= half.norm()) return false;
  // in the band, two exact tests decide most cubes before GJK (which costs
  // ~1.3 us a cube and was most of a map's time with a tilted pole): the
  // plane through the closest point, normal n, separates the cube when the
  // cube reaches less than sdf along n; a point of the cube inside the
  // cylinder proves contact. Calls closer than kDecided still go to GJK.
  constexpr double kDecided = 1e-6;  // [m]
  const Vector3d n = s.pose.linear() * cylinder_outward_normal(local, s.radius, hl);
  if (sdf > n.cwiseAbs().dot(half) + kDecided) return false;
  const Vector3d axis_point = s.pose * Vector3d(0, 0, std::clamp(local.z(), -hl, hl));
  const Vector3d witness = axis_point.cwiseMax(centre - half).cwiseMin(centre + half);
  if (cylinder_sdf(s.pose.inverse() * witness, s.radius, hl) < -kDecided) return true;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = centre;
  return gjk_distance(Shape::box(2.0 * half, pose), s).distance < 0.0;
}

}  // namespace

Shape robot_base_column(const Eigen::Isometry3d& base) {
  Eigen::Isometry3d pose = base;
  pose.translate(Vector3d(0, 0, 0.5 * kBaseColumnHeight));  // cylinders are centred
  return Shape::cylinder(kBaseColumnRadius, kBaseColumnHeight, pose);
}

bool voxel_intersects(const Eigen::AlignedBox3d& voxel_in, const Shape& s) {
  // shrink the cube so that touching is not intersecting
  const Eigen::AlignedBox3d voxel(voxel_in.min().array() + kTouch, voxel_in.max().array() - kTouch);
  if ((voxel.min().array() > voxel.max().array()).any()) return false;
  const Vector3d centre = voxel.center();
  const Vector3d half = 0.5 * voxel.sizes();
  switch (s.type) {
    case Shape::Type::Sphere: {
      const Vector3d c = s.pose.translation();
      const Vector3d excess = ((c - centre).cwiseAbs() - half).cwiseMax(0.0);
      return excess.squaredNorm() < s.radius * s.radius;
    }
    case Shape::Type::Capsule: {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = centre;
      const Capsule c = to_capsule(s, Eigen::Isometry3d::Identity());
      return capsule_box(c, pose, half).distance < 0.0;
    }
    case Shape::Type::Box:
      return obb_aabb_overlap(s.pose.translation(), s.pose.linear(), 0.5 * s.size, centre, half);
    case Shape::Type::Cylinder:
      return cylinder_intersects(voxel, s);
  }
  return false;
}

namespace {

// What voxel_intersects() answers for a voxel of a rotated box or a tilted
// cylinder, known from a few dot products at the voxel's centre where it is
// clear by a margin: far outside (false) or deep inside (true); else Test.
// A tilted pole's or a yawed box's bounds hold 2-10 times its voxels, and
// the full test costs 50-100 ns a voxel (a pose inverse and two hypot for a
// cylinder, 15 axes for a box); the map is the same voxel for voxel
// (Occupancy.PrefilterSameAsTestingEveryVoxel).
class Prefilter {
 public:
  enum Verdict { Outside, Inside, Test };

  Prefilter(const Shape& s, double voxel_size) {
    // the margin dwarfs the rounding of either computation (~1e-15 m) and
    // the 1e-9 m the test shrinks the cube by; too small voxels: test all
    constexpr double kMargin = 1e-6;  // [m]
    const Eigen::Matrix3d& R = s.pose.linear();
    centre_ = s.pose.translation();
    const double e = 0.5 * voxel_size, diagonal = e * std::sqrt(3.0);  // the cube's half extent, half diagonal
    if (voxel_size < 1e3 * kMargin) return;
    if (s.type == Shape::Type::Box) {
      kind_ = Kind::Box;
      axes_ = R;
      for (int j = 0; j < 3; ++j) {
        const double h = 0.5 * s.size[j], reach = e * R.col(j).cwiseAbs().sum();  // the cube's reach along R_j
        // separated along R_j (SAT's box axis j) / the cube inside the slab
        outside_[j] = h + reach + kMargin;
        inside_[j] = h - reach - kMargin;
      }
    } else if (s.type == Shape::Type::Cylinder) {
      const Vector3d axis = R.col(2);
      // an axis-aligned cylinder has its own exact test, already cheap
      if ((axis.cwiseAbs().array() >= 1.0 - 1e-12).any()) return;
      kind_ = Kind::Cylinder;
      axes_.col(2) = axis;
      // the centre's signed distance is at least max(radial - r, |axial| - hl):
      // beyond the half diagonal, no point of the cube reaches the cylinder
      const double hl = 0.5 * s.length;
      outside_[0] = (s.radius + diagonal + kMargin) * (s.radius + diagonal + kMargin);
      outside_[2] = hl + diagonal + kMargin;
      // the centre inside the cylinder: the test's sdf <= 0
      inside_[0] = s.radius > kMargin ? (s.radius - kMargin) * (s.radius - kMargin) : -1.0;
      inside_[2] = hl - kMargin;
    }
  }

  Verdict operator()(const Vector3d& voxel_centre) const {
    const Vector3d w = voxel_centre - centre_;
    if (kind_ == Kind::Box) {
      bool inside = true;
      for (int j = 0; j < 3; ++j) {
        const double g = std::abs(w.dot(axes_.col(j)));
        if (g > outside_[j]) return Outside;
        inside = inside && g <= inside_[j];
      }
      return inside ? Inside : Test;
    }
    if (kind_ == Kind::Cylinder) {
      const double axial = w.dot(axes_.col(2)), radial_sq = w.squaredNorm() - axial * axial;
      if (std::abs(axial) >= outside_[2] || radial_sq >= outside_[0]) return Outside;
      if (std::abs(axial) <= inside_[2] && radial_sq <= inside_[0]) return Inside;
    }
    return Test;
  }

 private:
  enum class Kind { None, Box, Cylinder };
  Kind kind_ = Kind::None;
  Vector3d centre_;
  Eigen::Matrix3d axes_ = Eigen::Matrix3d::Zero();
  double outside_[3] = {0, 0, 0}, inside_[3] = {0, 0, 0};
};

// Calls visit(i, j, k) for each voxel of `grid` within the shape's bounds
// for which skip(i, j, k) is false and whose cube intersects the shape
// (voxel_intersects, where the prefilter does not know the answer).
template <class Skip, class Visit>
void for_each_voxel_of(const Shape& shape, const VoxelGrid& grid, Skip skip, Visit visit) {
  const Eigen::AlignedBox3d box = world_aabb(shape);
  if (!box.min().allFinite() || !box.max().allFinite()) return;
  // the voxel range the shape's bounds touch, clipped to the grid
  Eigen::Vector3i lo = grid.voxel_of(box.min()), hi = grid.voxel_of(box.max());
  lo = lo.cwiseMax(Eigen::Vector3i::Zero());
  hi = hi.cwiseMin(grid.dims() - Eigen::Vector3i::Ones());
  const double vs = grid.voxel_size();
  const Prefilter known(shape, vs);
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        if (skip(i, j, k)) continue;
        const Vector3d min = grid.origin() + vs * Vector3d(i, j, k);
        const Prefilter::Verdict v = known(min + Vector3d::Constant(0.5 * vs));
        if (v == Prefilter::Inside ||
            (v == Prefilter::Test && voxel_intersects(Eigen::AlignedBox3d(min, min + Vector3d::Constant(vs)), shape)))
          visit(i, j, k);
      }
}

}  // namespace

std::int64_t rasterise(const Shape& shape, VoxelGrid& grid) {
  std::int64_t marked = 0;
  for_each_voxel_of(
      shape, grid, [&](int i, int j, int k) { return grid.occupied(i, j, k); },
      [&](int i, int j, int k) {
        grid.set_occupied(i, j, k);
        ++marked;
      });
  return marked;
}

std::vector<std::int64_t> shape_voxels(const Shape& shape, const VoxelGrid& grid) {
  std::vector<std::int64_t> voxels;
  for_each_voxel_of(
      shape, grid, [](int, int, int) { return false; },
      [&](int i, int j, int k) { voxels.push_back(grid.index(i, j, k)); });
  return voxels;
}

VoxelGrid build_occupancy(const OccupancySpec& spec, const std::vector<Obstacle>& obstacles) {
  VoxelGrid grid(spec.bounds.min(), spec.bounds.max(), spec.voxel_size);
  for (const Obstacle& obstacle : obstacles)
    for (const Shape& shape : obstacle.shapes) rasterise(shape, grid);
  if (spec.robot_base) rasterise(robot_base_column(*spec.robot_base), grid);
  if (spec.ground) {
    // every layer whose voxels reach below z = 0 (by more than a hair)
    const double vs = grid.voxel_size();
    for (int k = 0; k < grid.dims().z() && grid.origin().z() + vs * k < -kTouch; ++k)
      for (int j = 0; j < grid.dims().y(); ++j)
        for (int i = 0; i < grid.dims().x(); ++i) grid.set_occupied(i, j, k);
    grid.set_floor_occupied(true);
  }
  return grid;
}

std::unique_ptr<octomap::OcTree> to_octree(const VoxelGrid& grid) {
  auto tree = std::make_unique<octomap::OcTree>(grid.voxel_size());
  const float occupied = tree->getClampingThresMaxLog();
  const Eigen::Vector3i& d = grid.dims();
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        if (!grid.occupied(i, j, k)) continue;
        const Vector3d c = grid.centre(Eigen::Vector3i(i, j, k));
        octomap::OcTreeKey key;
        if (!tree->coordToKeyChecked(octomap::point3d(float(c.x()), float(c.y()), float(c.z())), key))
          continue;  // beyond the octree's +-(2^15 voxels) range
        tree->setNodeValue(key, occupied, /*lazy_eval=*/true);
      }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

void write_octree(const VoxelGrid& grid, const std::string& bt_path) {
  const auto tree = to_octree(grid);
  std::ofstream file(bt_path, std::ios::binary);
  bool written = false;
  if (file) {
    const OctomapQuiet quiet;  // "Writing N nodes to output stream... done."
    written = tree->writeBinary(file) && file.flush();
  }
  if (!written)
    throw std::runtime_error(bt_path + ": cannot write the OctoMap file");
}

}  // namespace vsnet
