#include "vsnet/geometry/shapes.h"

namespace vsnet {

Shape Shape::sphere(double radius, const Eigen::Isometry3d& pose) {
  Shape s;
  s.type = Type::Sphere;
  s.radius = radius;
  s.pose = pose;
  return s;
}

Shape Shape::capsule(double radius, double length, const Eigen::Isometry3d& pose) {
  Shape s;
  s.type = Type::Capsule;
  s.radius = radius;
  s.length = length;
  s.pose = pose;
  return s;
}

Shape Shape::cylinder(double radius, double length, const Eigen::Isometry3d& pose) {
  Shape s;
  s.type = Type::Cylinder;
  s.radius = radius;
  s.length = length;
  s.pose = pose;
  return s;
}

Shape Shape::box(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose) {
  Shape s;
  s.type = Type::Box;
  s.size = size;
  s.pose = pose;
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
