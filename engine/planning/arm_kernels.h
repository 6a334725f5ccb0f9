#pragma once
// The batch kernels of the whole-arm checker: one robot capsule against a
// block of obstacle primitives of one type, or a block of capsule pairs,
// several lanes per instruction. Each kernel writes a LOWER BOUND [m] of the
// signed distance of every lane:
//   - sphere and capsule obstacles, capsule pairs: the closed-form distance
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
// Arrays are structure-of-arrays, padded to a multiple of kLaneBlock with
// lanes far away (their bound is huge), so no kernel needs a mask.

#include <string_view>

namespace vsnet::planning {

constexpr int kLaneBlock = 8;  // padding of every lane array (the widest kernel)

/// One robot capsule, world frame. inv_length2 = 1 / |b - a|^2, 0 for a sphere.
/// Box and cylinder lanes first take a cheap bound (the gap of the segment's
/// bounds in the box frame; the capsule around the cylinder); a block of lanes
/// whose cheap bounds all reach `threshold` [m] keeps them (still lower bounds,
/// only looser): a caller deciding "at least the margin" passes the margin,
/// one that needs the tight bounds passes +inf.
struct KernelCapsule {
  double ax, ay, az, bx, by, bz;  // [m]
  double radius;                  // [m]
  double inv_length2;             // [1/m^2]
  double threshold;               // [m]
};

/// Obstacle primitives of each type as lane arrays (each count a multiple of kLaneBlock).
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
  int total() const { return spheres + capsules + boxes + cylinders; }
};

/// Capsule pairs (self-collision) as lane arrays; `count` a multiple of kLaneBlock.
struct PairLanes {
  const double *pax, *pay, *paz, *pbx, *pby, *pbz, *pr;  // first capsule: ends, radius
  const double *qax, *qay, *qaz, *qbx, *qby, *qbz, *qr;  // second capsule
  int count = 0;
};

/// Bounds of one capsule against every obstacle lane, written to out[0, total())
/// in the order spheres, capsules, boxes, cylinders.
using RowKernel = void (*)(const KernelCapsule& capsule, const ObstacleLanes& obstacles, double* out);
/// Distances of every pair lane, out[0, count).
using PairKernel = void (*)(const PairLanes& pairs, double* out);

struct Kernels {
  RowKernel row = nullptr;
  PairKernel pairs = nullptr;
  const char* name = "";
  int lanes = 1;  // doubles per instruction
};

/// The widest kernels the CPU runs: "avx512", "avx2" or "scalar". `forced`
/// ("scalar", "avx2", "avx512"; "" = the environment's VSNET_ARM_KERNEL, else
/// the widest) asks for a narrower one; a kernel the CPU lacks falls back to
/// the next narrower.
Kernels pick_kernels(std::string_view forced = "");

// One set per instruction set (arm_kernels_<isa>.cpp).
void row_scalar(const KernelCapsule&, const ObstacleLanes&, double*);
void pairs_scalar(const PairLanes&, double*);
void row_avx2(const KernelCapsule&, const ObstacleLanes&, double*);
void pairs_avx2(const PairLanes&, double*);
void row_avx512(const KernelCapsule&, const ObstacleLanes&, double*);
void pairs_avx512(const PairLanes&, double*);

}  // namespace vsnet::planning
