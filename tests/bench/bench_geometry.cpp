// Closed-form capsule distances against Bullet's GJK, per pair.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "vsnet/geometry/distance.h"
#include "vsnet/geometry/gjk.h"

namespace {

using namespace vsnet;

struct Pairs {
  std::vector<Shape> capsules, others;
};

Pairs make_pairs(Shape::Type type) {
  std::mt19937 rng(7);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto pose = [&] {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(u(-1, 1), u(-1, 1), u(-1, 1), u(-1, 1)).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(u(-0.4, 0.4), u(-0.4, 0.4), u(-0.4, 0.4));
    return T;
  };
  Pairs p;
  for (int i = 0; i < 256; ++i) {
    p.capsules.push_back(Shape::capsule(u(0.02, 0.08), u(0.05, 0.3), pose()));
    switch (type) {
      case Shape::Type::Sphere: p.others.push_back(Shape::sphere(u(0.02, 0.1), pose())); break;
      case Shape::Type::Capsule: p.others.push_back(Shape::capsule(u(0.02, 0.08), u(0.05, 0.3), pose())); break;
      case Shape::Type::Box:
        p.others.push_back(Shape::box(Eigen::Vector3d(u(0.05, 0.3), u(0.05, 0.3), u(0.05, 0.3)), pose()));
        break;
      case Shape::Type::Cylinder: p.others.push_back(Shape::cylinder(u(0.02, 0.1), u(0.05, 0.4), pose())); break;
    }
  }
  return p;
}

void closed_form(benchmark::State& state, Shape::Type type) {
  const Pairs p = make_pairs(type);
  std::vector<Capsule> caps;
  for (const Shape& s : p.capsules) caps.push_back(to_capsule(s, Eigen::Isometry3d::Identity()));
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(capsule_shape(caps[i], p.others[i]));
    i = (i + 1) & 255;
  }
}

void gjk(benchmark::State& state, Shape::Type type) {
  const Pairs p = make_pairs(type);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gjk_distance(p.capsules[i], p.others[i]));
    i = (i + 1) & 255;
  }
}

// Capsule-cylinder by case: the pairs of make_pairs split by whether the
// closed form beside the cylinder applies (capsule_cylinder_side), and the
// iteration alone on the same pairs (what every pair cost before issue 19).
void cylinder_case(benchmark::State& state, bool beside, bool iterate) {
  const Pairs p = make_pairs(Shape::Type::Cylinder);
  std::vector<Capsule> caps;
  std::vector<Shape> cyls;
  for (std::size_t k = 0; k < p.capsules.size(); ++k) {
    const Capsule c = to_capsule(p.capsules[k], Eigen::Isometry3d::Identity());
    const Shape& s = p.others[k];
    const Eigen::Vector3d half = s.pose.linear().col(2) * (0.5 * s.length);
    DistanceResult r;
    bool exact = false;
    capsule_cylinder_side(c, s.pose.translation() - half, s.pose.translation() + half, s.radius, r, exact);
    if (exact != beside) continue;
    caps.push_back(c);
    cyls.push_back(s);
  }
  state.counters["pairs"] = static_cast<double>(caps.size());
  std::size_t i = 0;
  for (auto _ : state) {
    const Shape& s = cyls[i];
    benchmark::DoNotOptimize(iterate ? capsule_cylinder_iterative(caps[i], s.pose, s.radius, 0.5 * s.length)
                                     : capsule_cylinder(caps[i], s.pose, s.radius, 0.5 * s.length));
    if (++i == caps.size()) i = 0;
  }
}

BENCHMARK_CAPTURE(cylinder_case, beside_closed_form, true, false);
BENCHMARK_CAPTURE(cylinder_case, beside_iterated, true, true);
BENCHMARK_CAPTURE(cylinder_case, others_closed_form_tried, false, false);
BENCHMARK_CAPTURE(cylinder_case, others_iterated, false, true);
BENCHMARK_CAPTURE(closed_form, capsule_sphere, Shape::Type::Sphere);
BENCHMARK_CAPTURE(closed_form, capsule_capsule, Shape::Type::Capsule);
BENCHMARK_CAPTURE(closed_form, capsule_box, Shape::Type::Box);
BENCHMARK_CAPTURE(closed_form, capsule_cylinder, Shape::Type::Cylinder);
BENCHMARK_CAPTURE(gjk, capsule_sphere, Shape::Type::Sphere);
BENCHMARK_CAPTURE(gjk, capsule_capsule, Shape::Type::Capsule);
BENCHMARK_CAPTURE(gjk, capsule_box, Shape::Type::Box);
BENCHMARK_CAPTURE(gjk, capsule_cylinder, Shape::Type::Cylinder);

}  // namespace
