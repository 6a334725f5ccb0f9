#pragma once
// Random inputs shared by the whole-arm proximity tests and benchmark
// (test_proximity.cpp, test_plugin_qp_soft_damper.cpp,
// tests/bench/bench_damper.cpp): configurations inside the joint limits, and
// numbered primitive obstacles of every kind; and (test_plugin_dls.cpp,
// test_plugin_jacobian_transpose.cpp) a controller tick with no limit in play.
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "vsnet/geometry/shapes.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/world/obstacle.h"

namespace vsnet::test {

/// A configuration with every joint at a fraction of its range drawn
/// uniformly from [lo, hi] (0: the lower limit, 1: the upper one).
inline Eigen::VectorXd random_configuration(const RobotModel& model, std::mt19937& rng, double lo = 0.0,
                                            double hi = 1.0) {
  std::uniform_real_distribution<double> u(lo, hi);
  const int n = static_cast<int>(model.limits().size());
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) {
    const auto& l = model.limits()[i];
    q[i] = l.lower + (l.upper - l.lower) * u(rng);
  }
  return q;
}

/// The obstacle "o<k>": one primitive at `pose`, a box, sphere, cylinder or
/// capsule by k % 4, its sizes [m] drawn from `size`. A cylinder is
/// `cylinder_length` sizes long, a capsule's core two.
inline Obstacle numbered_primitive(int k, const Eigen::Isometry3d& pose, std::uniform_real_distribution<double>& size,
                                   std::mt19937& rng, double cylinder_length) {
  Obstacle o;
  o.name = "o" + std::to_string(k);
  switch (k % 4) {
    case 0: o.shapes.push_back(Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng)), pose)); break;
    case 1: o.shapes.push_back(Shape::sphere(size(rng), pose)); break;
    case 2: o.shapes.push_back(Shape::cylinder(0.5 * size(rng), cylinder_length * size(rng), pose)); break;
    case 3: o.shapes.push_back(Shape::capsule(0.5 * size(rng), 2 * size(rng), pose)); break;
  }
  return o;
}

}  // namespace vsnet::test

namespace vsnet::test {

/// One controller tick with no limit in play: a 6 x 7 Jacobian and a twist
/// reference (v [m/s], w [rad/s]) with entries uniform in [-1, 1], q = 0,
/// seven joints without bounds.
struct UnlimitedTick {
  Jacobian J;
  std::vector<JointLimits> limits = std::vector<JointLimits>(7);  // all infinite
  RobotState state;
  Reference ref;
};

inline UnlimitedTick random_unlimited_tick(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  UnlimitedTick tick;
  tick.J = Jacobian::NullaryExpr(6, 7, [&] { return u(rng); });
  tick.state.q = Eigen::VectorXd::Zero(7);
  tick.ref.v_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
  tick.ref.w_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return tick;
}

}  // namespace vsnet::test
