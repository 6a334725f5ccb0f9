#pragma once
// Primitive shapes shared by the robot model, the world and the Bullet world.

#include <Eigen/Geometry>

namespace vsnet {

/// A convex primitive placed in some parent frame. Capsules and cylinders run
/// along their local z axis, centred on the frame origin.
struct Shape {
  enum class Type { Sphere, Capsule, Cylinder, Box };
  Type type = Type::Sphere;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // shape frame in parent frame
  double radius = 0.0;                                     // [m] sphere, capsule, cylinder
  double length = 0.0;  // [m] capsule: distance between the cap centres; cylinder: full length
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // [m] box full extents

  static Shape sphere(double radius, const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  static Shape capsule(double radius, double length,
                       const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  static Shape cylinder(double radius, double length,
                        const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  static Shape box(const Eigen::Vector3d& size,
                   const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
};

const char* to_string(Shape::Type type);

}  // namespace vsnet
