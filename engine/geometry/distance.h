#pragma once
// Closed-form signed distances between a capsule and the primitives of the
// world (sphere, capsule, oriented box, cylinder, the ground plane z = 0),
// with closest points. Robot links are capsules (a sphere is a capsule of
// length 0), so these cover every robot-obstacle pair the monitors evaluate.
//
// Sign: positive when separated (the exact Euclidean distance), negative when
// penetrating. For penetration the value is minus the depth of the deepest
// point of the capsule's core segment inside the other shape, plus the radius:
//   depth = r - min_t sdf_B(segment(t)).
// This is the exact penetration depth (minimum translation distance) for
// sphere-sphere, capsule-sphere, capsule-plane and for capsule-capsule /
// capsule-box whenever the core segment itself does not cross the other
// shape's core; otherwise it is a lower bound of it.

#include <Eigen/Geometry>

#include "vsnet/geometry/shapes.h"

namespace vsnet {

/// A capsule in some common frame: the segment a-b swept by a ball of `radius`.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // [m]
  double radius = 0.0;                          // [m]
};

struct DistanceResult {
  double distance = 0.0;                             // [m] signed, < 0 penetrating
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // [m] witness on the capsule surface
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // [m] witness on the other surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, from the other shape towards the capsule
};

/// The capsule of a capsule or sphere `shape` whose parent frame is at `parent`.
/// Other shape types are not capsules: the result is a sphere of radius 0 at
/// the shape origin (callers check the type first).
Capsule to_capsule(const Shape& shape, const Eigen::Isometry3d& parent);

DistanceResult capsule_sphere(const Capsule& c, const Eigen::Vector3d& centre, double radius);
DistanceResult capsule_capsule(const Capsule& c, const Capsule& d);
/// Oriented box: `pose` is the box centre frame, `half` its half extents [m].
DistanceResult capsule_box(const Capsule& c, const Eigen::Isometry3d& pose,
                           const Eigen::Vector3d& half);
/// Solid cylinder along the local z axis of `pose`, centred on its origin.
/// Exact: capsule_cylinder_side's closed form where it applies (the common
/// case, the capsule beside the cylinder), else capsule_cylinder_iterative.
DistanceResult capsule_cylinder(const Capsule& c, const Eigen::Isometry3d& pose, double radius,
                                double half_length);
/// The capsule `c` against the capsule around a solid cylinder's axis segment
/// axis_a-axis_b with the cylinder's `radius`, which contains the cylinder:
/// returns that capsule-capsule distance, a lower bound of the cylinder's.
/// `exact` tells whether it is the cylinder's distance itself, and then
/// `result` holds it with its witnesses (else `result` is untouched): when the
/// segments' nearest points are separated by more than `radius` and the
/// axis's lies strictly inside its segment, the enclosing capsule's nearest
/// point is on the cylinder's side. Not exact: nearest at an end face or a
/// rim, penetrating, within 1e-7 rad of parallel, a flat cylinder.
double capsule_cylinder_side(const Capsule& c, const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b,
                             double radius, DistanceResult& result, bool& exact);
/// The general case: the signed distance of a solid cylinder is convex, so
/// its minimum along the segment is the root of a monotone derivative, found
/// by a bracketed Illinois (regula falsi) iteration to 1e-13 in the parameter.
DistanceResult capsule_cylinder_iterative(const Capsule& c, const Eigen::Isometry3d& pose, double radius,
                                          double half_length);
/// The ground: the half space z <= 0.
DistanceResult capsule_ground(const Capsule& c);

/// Dispatch on a world-frame shape (its `pose` is in the same frame as c).
DistanceResult capsule_shape(const Capsule& c, const Shape& world_shape);

/// Squared distance between two closed segments with their parameters in
/// [0, 1] (Ericson, Real-Time Collision Detection, 5.1.9).
double segment_segment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                       const Eigen::Vector3d& p2, const Eigen::Vector3d& q2, double& s,
                       double& t);

/// Axis-aligned bounds of a world-frame shape [m].
Eigen::AlignedBox3d world_aabb(const Shape& world_shape);
Eigen::AlignedBox3d capsule_aabb(const Capsule& c);

}  // namespace vsnet
