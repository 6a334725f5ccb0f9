#include "vsnet/geometry/gjk.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <variant>

namespace vsnet {
namespace {

// Every primitive lives on the stack: one query allocates nothing.
using AnyShape = std::variant<btSphereShape, btCapsuleShapeZ, btBoxShape, btCylinderShapeZ>;

btConvexShape* make_shape(const Shape& s, AnyShape& storage) {
  switch (s.type) {
    case Shape::Type::Sphere: return &storage.emplace<btSphereShape>(s.radius);
    case Shape::Type::Capsule: return &storage.emplace<btCapsuleShapeZ>(s.radius, s.length);
    case Shape::Type::Box: {
      auto& box = storage.emplace<btBoxShape>(
          btVector3(0.5 * s.size.x(), 0.5 * s.size.y(), 0.5 * s.size.z()));
      box.setMargin(0.0);
      return &box;
    }
    case Shape::Type::Cylinder: {
      auto& cyl = storage.emplace<btCylinderShapeZ>(
          btVector3(s.radius, s.radius, 0.5 * s.length));
      cyl.setMargin(0.0);
      return &cyl;
    }
  }
  return nullptr;
}

btTransform to_bt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                 R(2, 1), R(2, 2)),
                     btVector3(T.translation().x(), T.translation().y(), T.translation().z()));
}

Eigen::Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

DistanceResult gjk_distance(const Shape& a, const Shape& b) {
  AnyShape storage_a{std::in_place_type<btSphereShape>, 1.0};
  AnyShape storage_b{std::in_place_type<btSphereShape>, 1.0};
  btConvexShape* shape_a = make_shape(a, storage_a);
  btConvexShape* shape_b = make_shape(b, storage_b);
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(shape_a, shape_b, &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = to_bt(a.pose);
  input.m_transformB = to_bt(b.pose);
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  DistanceResult r;
  r.distance = out.m_distance;
  r.normal = to_eigen(out.m_normalOnBInWorld);
  r.point_b = to_eigen(out.m_pointInWorld);
  r.point_a = r.point_b + r.distance * r.normal;
  return r;
}

}  // namespace vsnet
