#pragma once
// Bullet's GJK (btGjkPairDetector, Voronoi simplex, EPA for penetration)
// between two world-frame primitives: the oracle for the closed forms in
// distance.h, and the fallback for pairs they do not cover (box-box,
// box-cylinder, cylinder-cylinder).

#include "vsnet/geometry/distance.h"
#include "vsnet/geometry/shapes.h"

namespace vsnet {

/// Signed distance between `a` and `b`, both posed in the same frame. Boxes
/// and cylinders get a zero collision margin so their edges stay sharp (the
/// exact solid); spheres and capsules are exact through their margin.
/// `normal` points from b towards a, as in DistanceResult.
DistanceResult gjk_distance(const Shape& a, const Shape& b);

}  // namespace vsnet
