#include "vsnet/geometry/shapes.h"

namespace vsnet {

namespace {

// The common part of every factory: a shape of `type` at `pose`, sizes zero.
Shape placed(Shape::Type type, const Eigen::Isometry3d& pose) {
  Shape s;
  s.type = type;
  s.pose = pose;
  return s;
}

}  // namespace

Shape Shape::sphere(double radius, const Eigen::Isometry3d& pose) {
  Shape s = placed(Type::Sphere, pose);
  s.radius = radius;
  return s;
}

Shape Shape::capsule(double radius, double length, const Eigen::Isometry3d& pose) {
  Shape s = placed(Type::Capsule, pose);
  s.radius = radius;
  s.length = length;
  return s;
}

Shape Shape::cylinder(double radius, double length, const Eigen::Isometry3d& pose) {
  Shape s = placed(Type::Cylinder, pose);
  s.radius = radius;
  s.length = length;
  return s;
}

Shape Shape::box(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose) {
  Shape s = placed(Type::Box, pose);
  s.size = size;
  return s;
}

const char* to_string(Shape::Type type) {
  switch (type) {
    case Shape::Type::Sphere: return "sphere";
    case Shape::Type::Capsule: return "capsule";
    case Shape::Type::Cylinder: return "cylinder";
    case Shape::Type::Box: return "box";
  }
  return "?";
}

}  // namespace vsnet
