#pragma once
// The batch kernels of the whole-arm checker: the robot's capsules (one per
// lane) against one obstacle primitive at a time, several lanes per
// instruction (the self-collision pairs run as capsule obstacles too). The
// kernel writes a LOWER BOUND [m] of the signed distance of every lane:
//   - sphere and capsule obstacles: the closed-form distance
//     (Ericson's segment-segment closest points), exact up to rounding;
//   - boxes and cylinders: a few alternating projections between the core
//     segment and the solid give a direction n, and the separation of the two
//     supports along n (a separating-axis bound: valid for ANY unit n) is the
//     bound; for boxes also the gap between the segment's bounds and the box.
//     It equals the distance when n is the direction of the closest pair, and
//     is below it otherwise; the checker decides near lanes with the exact
//     scalar functions of geometry/distance.h.
// The bodies are written once (arm_kernels_impl.h) over a lane type: double
// for the scalar kernel, GCC vector types compiled for AVX2 (4 lanes) and
// AVX-512 (8 lanes) in their own translation units, picked at run time.
//
// Lane arrays are structure-of-arrays, padded to a multiple of kLaneBlock
// with lanes far away (their bound is huge), so no kernel needs a mask.

#include <string_view>

namespace vsnet::planning {

constexpr int kLaneBlock = 8;  // padding of every lane array (the widest kernel)

/// The robot's capsules as lanes (world frame), `count` a multiple of
/// kLaneBlock (padding lanes far away). inv_length2 = 1 / |b - a|^2, 0 for a
/// sphere (constant per capsule: the links are rigid).
struct CapsuleLanes {
  const double *ax = nullptr, *ay = nullptr, *az = nullptr, *bx = nullptr, *by = nullptr, *bz = nullptr;
  const double *radius = nullptr, *inv_length2 = nullptr;
  int count = 0;
  // bounds [m] of each group of kLaneBlock lanes, radii included (count /
  // kLaneBlock groups, x y z each): the kernels compare them with each
  // obstacle's bounds first, and a group clear of an obstacle by its bounds
  // skips it. Null: no such test.
  const double* group_lo = nullptr;
  const double* group_hi = nullptr;
};

/// How much of the bounds a caller needs. Box, cylinder (and sphere and
/// capsule) lanes first take a cheap test (the gap of the segment's bounds in
/// the box frame; the capsule around the cylinder; squared distances); a
/// block of lanes all proven at least `loose_above` [m] stores `loose_above`
/// itself (a valid lower bound, only looser). `stop_below`: the kernel returns
/// after the first obstacle with a lane below it (an early exit for "is
/// everything at least the margin"); -inf computes every row.
struct BoundRequest {
  double loose_above;  // [m] +inf: tight bounds everywhere
  double stop_below;   // [m]
};

/// Obstacle primitives of each type as arrays, read one obstacle at a time
/// (broadcast against the capsule lanes); counts are exact (no padding).
struct ObstacleLanes {
  // spheres: centre, radius
  const double *sx = nullptr, *sy = nullptr, *sz = nullptr, *sr = nullptr;
  int spheres = 0;
  // capsules: ends e, f, radius, 1 / |f - e|^2 (0 for a point)
  const double *cex = nullptr, *cey = nullptr, *cez = nullptr, *cfx = nullptr, *cfy = nullptr,
               *cfz = nullptr, *cr = nullptr, *cinv = nullptr;
  int capsules = 0;
  // boxes: centre, the three unit axes u0, u1, u2 (columns of the rotation), half extents
  const double *bx = nullptr, *by = nullptr, *bz = nullptr;
  const double *u0x = nullptr, *u0y = nullptr, *u0z = nullptr, *u1x = nullptr, *u1y = nullptr,
               *u1z = nullptr, *u2x = nullptr, *u2y = nullptr, *u2z = nullptr;
  const double *hx = nullptr, *hy = nullptr, *hz = nullptr;
  int boxes = 0;
  // cylinders: centre, unit axis, half length, radius
  const double *yx = nullptr, *yy = nullptr, *yz = nullptr, *wx = nullptr, *wy = nullptr,
               *wz = nullptr, *yh = nullptr, *yr = nullptr;
  int cylinders = 0;
  // world-frame bounds of every obstacle in slot order (lo x, y, z, hi x, y, z);
  // null: no bounds test
  const double* bounds[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  int total() const { return spheres + capsules + boxes + cylinders; }
};

/// Bounds of every capsule lane against obstacles [first, total()) in the
/// order spheres, capsules, boxes, cylinders: obstacle o's row is
/// out[o * capsules.count, (o + 1) * capsules.count). Returns the obstacle
/// after the last row written: total(), or one past the first row with a
/// lane below request.stop_below.
using RowKernel = int (*)(const CapsuleLanes& capsules, const ObstacleLanes& obstacles,
                          const BoundRequest& request, int first, double* out);

/// sin and cos of kLaneBlock angles (|x| < 1e3 [rad]), within 2 ulp of the
/// standard library's (fdlibm's polynomials; 7 libm calls were a third of the
/// forward kinematics).
using SincosKernel = void (*)(const double* x, double* s, double* c);

struct Kernels {
  RowKernel row = nullptr;
  SincosKernel sincos = nullptr;
  const char* name = "";
  int lanes = 1;  // doubles per instruction
};

/// The widest kernels the CPU runs: "avx512", "avx2" or "scalar". `forced`
/// ("scalar", "avx2", "avx512"; "" = the environment's VSNET_ARM_KERNEL, else
/// the widest) asks for a narrower one; a kernel the CPU lacks falls back to
/// the next narrower.
Kernels pick_kernels(std::string_view forced = "");

// One set per instruction set (arm_kernels_<isa>.cpp); the AVX2 and AVX-512
// ones exist only where GCC targets x86-64 (pick_kernels asks for them there).
Kernels scalar_kernels();
Kernels avx2_kernels();
Kernels avx512_kernels();

}  // namespace vsnet::planning
